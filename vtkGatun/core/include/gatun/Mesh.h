// Gatun core: the in-memory tetrahedral mesh the codec reads and writes.
// Plain C++ on purpose: no VTK types, so unit tests, fuzzers and benchmarks drive the codec directly.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace gatun {

/// Element type of a data array. Values are part of the file format: never renumber.
enum class ScalarType : uint8_t {
  Int8 = 1, UInt8 = 2, Int16 = 3, UInt16 = 4, Int32 = 5, UInt32 = 6,
  Int64 = 7, UInt64 = 8, Float32 = 9, Float64 = 10,
  String = 11 // only in field data: one std::string per value
};

/// Bytes per value (0 for String).
size_t scalarSize(ScalarType t);
const char* scalarTypeName(ScalarType t);
bool isValidScalarType(uint8_t raw);

/// A named array of tuples. Numeric values live in `bytes` in native (little-endian) layout,
/// tuple-major, exactly as vtkDataArray::GetVoidPointer(0) holds them.
struct DataArray {
  std::string name;
  ScalarType type = ScalarType::Float32;
  uint32_t components = 1;
  std::vector<std::string> componentNames; // empty, or one per component
  std::vector<uint8_t> bytes;               // numeric types
  std::vector<std::string> strings;         // ScalarType::String only
  bool hasName = true;                      // VTK arrays may be unnamed
  /// The producing library's own type id, kept and restored but not interpreted by the codec:
  /// VTK's data type (VTK_CHAR vs VTK_SIGNED_CHAR, VTK_LONG vs VTK_LONG_LONG, VTK_ID_TYPE, ...)
  /// so an array comes back as the same class. 0: none.
  uint8_t typeHint = 0;

  uint64_t valueCount() const;              // tuples * components
  uint64_t tupleCount() const;
  template <typename T> T* data() { return reinterpret_cast<T*>(bytes.data()); }
  template <typename T> const T* data() const { return reinterpret_cast<const T*>(bytes.data()); }
};

/// vtkDataSetAttributes::AttributeTypes has 11 kinds in VTK 9.1; the format keeps room for 16.
constexpr int kAttributeKinds = 16;

/// Point data or cell data: the arrays plus which of them is the active scalars, vectors, ...
struct AttributeSet {
  std::vector<DataArray> arrays;
  std::array<int32_t, kAttributeKinds> active; // index into arrays, or -1
  AttributeSet() { active.fill(-1); }
};

/// A tetrahedral unstructured grid. `tets` holds 4 point indices per tetrahedron, in the
/// original order and orientation; `points` is a 3-component numeric array (normally Float32/64).
struct Mesh {
  DataArray points;
  std::vector<uint32_t> tets;
  AttributeSet pointData;
  AttributeSet cellData;
  std::vector<DataArray> fieldData;

  uint64_t pointCount() const { return points.tupleCount(); }
  uint64_t tetCount() const { return tets.size() / 4; }
};

/// Bit-for-bit comparison of two meshes. Returns "" when equal, else a description of the first
/// difference found (used by `gatun verify` and the tests).
std::string compareMeshes(const Mesh& expected, const Mesh& actual);

} // namespace gatun
