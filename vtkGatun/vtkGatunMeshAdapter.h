/**
 * @class   vtkGatunMeshAdapter
 * @brief   converts between vtkUnstructuredGrid and gatun::Mesh, bit for bit
 *
 * The codec core knows nothing of VTK; this class is the only place where the two meet. Both
 * directions are lossless for what a .gtn file can hold: points of any numeric type, tetrahedra,
 * every numeric point and cell array (name or no name, component count, component names), the
 * active attributes, and field data (numeric arrays and vtkStringArray).
 *
 * Limits (each reported as an error, never silently dropped):
 * - only VTK_TETRA cells (vtkGatunWriter can tetrahedralize first, on request);
 * - point and cell arrays must be numeric (vtkDataArray, not vtkBitArray);
 * - point ids must fit in 32 bits.
 *
 * The format records width and signedness, not the C type, so VTK types that share a width come
 * back as one VTK type (the values are the same bits): char as signed char, long as long long,
 * unsigned long as unsigned long long. A 64-bit signed array that is the active global or
 * pedigree ids comes back as vtkIdTypeArray (VTK requires that of global ids); any other as
 * vtkTypeInt64Array, so a vtkIdTypeArray that is not an id attribute comes back as long long.
 *
 * This class is private to the module (not wrapped for Python): its interface is gatun::Mesh.
 */

#ifndef vtkGatunMeshAdapter_h
#define vtkGatunMeshAdapter_h

#include "vtkGatunModule.h" // for export macro

#include "gatun/Mesh.h"   // for gatun::Mesh
#include "gatun/Status.h" // for gatun::StatusCode

#include <string> // for std::string

class vtkAbstractArray;
class vtkDataSetAttributes;
class vtkFieldData;
class vtkUnstructuredGrid;

class VTKGATUN_EXPORT vtkGatunMeshAdapter
{
public:
  /**
   * Fill `mesh` from `grid`. On failure return false and put a complete sentence in `error`
   * (it names the offending cell or array).
   */
  static bool ToMesh(vtkUnstructuredGrid* grid, gatun::Mesh& mesh, std::string& error);

  /**
   * Replace the contents of `grid` with `mesh`. Returns false (with `error`) only for a mesh
   * the core should never produce, e.g. points without 3 components.
   */
  static bool FromMesh(const gatun::Mesh& mesh, vtkUnstructuredGrid* grid, std::string& error);

  /**
   * Index of the first cell that is not a VTK_TETRA, or -1 when all are tetrahedra.
   */
  static long long FirstNonTetrahedron(vtkUnstructuredGrid* grid);

  /**
   * The vtkErrorCode::ErrorIds value that best describes a core status code.
   */
  static unsigned long ErrorCodeFor(gatun::StatusCode code);

private:
  static bool ArrayToGatun(vtkAbstractArray* array, bool allowStrings, gatun::DataArray& out,
    std::string& error);
  static bool AttributesToGatun(vtkDataSetAttributes* attributes, const char* where,
    long long expectedTuples, gatun::AttributeSet& out, std::string& error);
  static bool FieldDataToGatun(vtkFieldData* fields, gatun::Mesh& mesh, std::string& error);
  static bool PointsToGatun(vtkUnstructuredGrid* grid, gatun::Mesh& mesh, std::string& error);
  static bool CellsToGatun(vtkUnstructuredGrid* grid, gatun::Mesh& mesh, std::string& error);

  static vtkAbstractArray* ArrayFromGatun(
    const gatun::DataArray& array, bool isIds, std::string& error);
  static bool AttributesFromGatun(const gatun::AttributeSet& in, const char* where,
    vtkDataSetAttributes* attributes, std::string& error);
  static bool PointsFromGatun(const gatun::Mesh& mesh, vtkUnstructuredGrid* grid,
    std::string& error);
  static void CellsFromGatun(const gatun::Mesh& mesh, vtkUnstructuredGrid* grid);
};

#endif
// VTK-HeaderTest-Exclude: vtkGatunMeshAdapter.h
