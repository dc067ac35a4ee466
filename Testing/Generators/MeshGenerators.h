// Gatun tests: the meshes every test and the benchmark run on. All are generated (deterministic,
// same bits on every run); none is stored in the repository.
//
//   curv_*      curvilinear grids (a warped annular sector, vtkStructuredGrid) split into 5
//               tetrahedra per hexahedron by vtkDataSetTriangleFilter, like the paper's data sets
//   tetgen_*    TetGen quality meshes of piecewise linear complexes written here (.poly)
//   delaunay_*  vtkDelaunay3D of random points, tetrahedra only
//   edge_*      edge cases (topology, degenerate geometry, array types, non-tetrahedral cells)
//   combustor   the NASA combustion chamber (PLOT3D), only when the data files are present
#pragma once

#include <vtkSmartPointer.h>

#include <string>
#include <vector>

class vtkUnstructuredGrid;

namespace gatuntest
{

struct MeshSpec
{
  std::string Name;
  std::string Description;
  bool TetOnly = true; // false: holds non-tetrahedral cells (the writer must refuse it by default)
  bool Large = false;  // benchmark-sized: benchmark and the "large" test label only
  bool VtuFaithful = true; // false: a .vtu cannot hold it exactly (only generated in memory)
};

/// Every mesh MakeMesh knows, in a stable order.
const std::vector<MeshSpec>& MeshSpecs();

/// Build mesh `name`. `workDir` is a scratch directory (TetGen's files go there). Returns nullptr
/// and sets `error` on failure.
vtkSmartPointer<vtkUnstructuredGrid> MakeMesh(
  const std::string& name, const std::string& workDir, std::string* error);

/// A curvilinear tetrahedral grid with ni x nj x nk points: 5*(ni-1)(nj-1)(nk-1) tetrahedra.
/// Point arrays "density" (float32, active scalars) and "velocity" (3 components, float32 or
/// float64 like the points, active vectors); cell array "block" (int32, the source hexahedron).
vtkSmartPointer<vtkUnstructuredGrid> MakeCurvilinear(int ni, int nj, int nk, bool doublePrecision);

/// A grid of hexahedra with planar faces (sheared, unevenly spaced), for the tetrahedralize tests.
vtkSmartPointer<vtkUnstructuredGrid> MakeHexahedra(int ni, int nj, int nk);

/// Exit code that ctest's SKIP_RETURN_CODE is set to.
constexpr int kSkipReturnCode = 77;

/// The NASA combustor: vtkMultiBlockPLOT3DReader (combxyz.bin, combq.bin in `dataDir`,
/// AutoDetectFormat on, default functions: Density scalars, Momentum vectors) then
/// vtkDataSetTriangleFilter. Checks 47,025 points and 215,040 tetrahedra. Returns nullptr with
/// `missing` = true when the files are not there, or with `error` set when anything else fails.
vtkSmartPointer<vtkUnstructuredGrid> LoadCombustor(
  const std::string& dataDir, bool* missing, std::string* error);
constexpr long long kCombustorPoints = 47025;
constexpr long long kCombustorTets = 215040;

} // namespace gatuntest
