// The Meta section: counts, flags, the point type, bounds and every array's descriptor
// (FORMAT.md §3). Written first in the file; readInfo() needs nothing else.
#pragma once
#include "ByteIO.h"
#include "gatun/Mesh.h"
#include "gatun/Status.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace gatun {

constexpr uint32_t kMetaKeepOrder = 1u << 0;     // order sections present
constexpr uint32_t kMetaSurfaceFlags = 1u << 1;  // surface stream codes a "has triangle" bit per edge
constexpr uint32_t kMetaTetFlags = 1u << 2;      // tetrahedron stream codes a "has tetrahedron" bit per face
constexpr uint32_t kMaxComponents = 1u << 12;
constexpr uint64_t kMaxPoints = 0xFFFFFFFEull;

struct ArrayDescriptor {
  std::string name;
  bool hasName = true;
  ScalarType type = ScalarType::Float32;
  uint8_t typeHint = 0;
  uint32_t components = 1;
  std::vector<std::string> componentNames;
};

struct Meta {
  uint64_t points = 0, tets = 0, boundaryFaces = 0, rawTets = 0;
  uint32_t flags = 0;
  ArrayDescriptor coordinates; // the coordinate array (name, type; 3 components)
  double bounds[6] = {0, 0, 0, 0, 0, 0};
  std::vector<ArrayDescriptor> pointArrays, cellArrays;
  std::array<int32_t, kAttributeKinds> pointActive, cellActive;
  uint32_t fieldArrays = 0;
  Meta() { pointActive.fill(-1); cellActive.fill(-1); }
  bool keepOrder() const { return flags & kMetaKeepOrder; }
};

ArrayDescriptor describe(const DataArray& a);
/// An array with the descriptor's name, type and components, and no values yet.
DataArray emptyArray(const ArrayDescriptor& d);
void writeMeta(const Meta& m, std::vector<uint8_t>& out);
Status parseMeta(const uint8_t* data, size_t size, Meta& m);

/// Field data: every array serialised whole (descriptor + values), then zstd.
void writeFieldData(const std::vector<DataArray>& arrays, std::vector<uint8_t>& out);
Status parseFieldData(const uint8_t* data, size_t size, uint32_t count, std::vector<DataArray>& arrays);

} // namespace gatun
