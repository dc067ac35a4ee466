// Gatun tests: shared helpers. Reading/writing grids, bit-exact and order-free comparison of
// vtkUnstructuredGrids, and capture of VTK error output.
//
// The comparisons here are written independently of the codec (they do not call
// gatun::compareMeshes), so a bug in the codec's own comparison cannot hide a bug in the codec.
#pragma once

#include <vtkSmartPointer.h>

#include <cstdint>
#include <string>
#include <vector>

class vtkAbstractArray;
class vtkDataSetAttributes;
class vtkFieldData;
class vtkUnstructuredGrid;

namespace gatuntest
{

/// Read a .vtu (XML) or .vtk (legacy) unstructured grid. Returns nullptr and sets `error` on failure.
vtkSmartPointer<vtkUnstructuredGrid> ReadGrid(const std::string& path, std::string* error = nullptr);

enum class VTUCompressor
{
  None,
  ZLib,
  LZ4,
  LZMA
};

/// Write a .vtu in binary appended mode (raw, not base64). Returns false on failure.
bool WriteVTU(vtkUnstructuredGrid* grid, const std::string& path,
  VTUCompressor compressor = VTUCompressor::None);

/// Bit-for-bit comparison: point type and coordinates' bytes, cell types, connectivity and cell
/// order, every point/cell/field array (name, type, components, component names, raw bytes),
/// active attributes. Returns "" when equal, else a description of the first difference.
std::string CompareExact(vtkUnstructuredGrid* expected, vtkUnstructuredGrid* actual);

/// Order-free comparison (what KeepOriginalOrder=0 promises): the same multiset of points (each
/// identified by its coordinates' bytes plus all its point-data bytes), the same multiset of cells
/// (type, vertices as such points, orientation: vertex lists equal up to an even permutation,
/// plus the cell's cell-data bytes), the same array metadata, active attributes and field data.
std::string CompareUnordered(vtkUnstructuredGrid* expected, vtkUnstructuredGrid* actual);

/// Compare two arrays' metadata and contents bit for bit. `where` prefixes the message.
std::string CompareArrays(vtkAbstractArray* expected, vtkAbstractArray* actual,
  const std::string& where, bool compareValues = true);
std::string CompareAttributeMetadata(vtkDataSetAttributes* expected, vtkDataSetAttributes* actual,
  const std::string& where, bool compareValues);
std::string CompareFieldData(vtkFieldData* expected, vtkFieldData* actual, const std::string& where);

/// Raw bytes of a numeric array (tuple-major), empty for non-numeric arrays.
std::vector<uint8_t> RawBytes(vtkAbstractArray* array);

/// Signed volume of every cell that is a tetrahedron (6 * volume / 6: the true volume).
double TetVolume(const double a[3], const double b[3], const double c[3], const double d[3]);

/// Captures everything VTK prints through vtkOutputWindow (errors, warnings) while alive.
class OutputCapture
{
public:
  OutputCapture();
  ~OutputCapture();
  OutputCapture(const OutputCapture&) = delete;
  OutputCapture& operator=(const OutputCapture&) = delete;
  std::string Text() const;     // everything
  std::string Errors() const;   // vtkErrorMacro & co. only
  std::string Warnings() const; // vtkWarningMacro & co. only
  void Clear();

private:
  struct Impl;
  Impl* P;
};

/// Lower-case copy.
std::string Lower(std::string s);
bool Contains(const std::string& haystack, const std::string& needle); // case-insensitive

} // namespace gatuntest
