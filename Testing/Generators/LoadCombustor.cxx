// gatunLoadCombustor: the NASA combustion chamber as a tetrahedral .vtu (for the CLI tests and
// by hand). Exits 77 (ctest: skipped) when the PLOT3D files are not there.
//
//   gatunLoadCombustor DATA_DIR OUT.vtu
#include "GatunTestUtilities.h"
#include "MeshGenerators.h"

#include <vtkUnstructuredGrid.h>

#include <iostream>

int main(int argc, char* argv[])
{
  if (argc != 3)
  {
    std::cerr << "usage: gatunLoadCombustor DATA_DIR OUT.vtu\n";
    return 2;
  }
  bool missing = false;
  std::string error;
  vtkSmartPointer<vtkUnstructuredGrid> g = gatuntest::LoadCombustor(argv[1], &missing, &error);
  if (!g)
  {
    std::cerr << (missing ? "SKIP: " : "FAILED: ") << error << "\n";
    return missing ? gatuntest::kSkipReturnCode : 1;
  }
  if (!gatuntest::WriteVTU(g, argv[2]))
  {
    std::cerr << "FAILED: cannot write " << argv[2] << "\n";
    return 1;
  }
  std::cout << "combustor: " << g->GetNumberOfPoints() << " points, " << g->GetNumberOfCells()
            << " tetrahedra -> " << argv[2] << "\n";
  return 0;
}
