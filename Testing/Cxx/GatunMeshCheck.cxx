// gatunMeshCheck: the test suite's independent checker for files the CLI writes.
//
//   gatunMeshCheck compare EXPECTED ACTUAL [--unordered]   exit 0 equal, 1 different, 2 error
//   gatunMeshCheck convert IN OUT                          .vtu/.vtk -> .vtu (raw) or .vtk
//   gatunMeshCheck summary IN                              "points N cells M tetra K"
//   gatunMeshCheck tetonly IN                              exit 0 if every cell is a tetrahedron
//
// Comparisons are GatunTestUtilities' CompareExact / CompareUnordered (not the codec's own).
#include "GatunTestUtilities.h"
#include "MeshGenerators.h"

#include <vtkNew.h>
#include <vtkUnstructuredGrid.h>
#include <vtkUnstructuredGridWriter.h>

#include <iostream>
#include <string>

using namespace gatuntest;

int main(int argc, char* argv[])
{
  if (argc < 3)
  {
    std::cerr << "usage: gatunMeshCheck compare|convert|summary|tetonly ...\n";
    return 2;
  }
  const std::string cmd = argv[1];
  std::string error;
  vtkSmartPointer<vtkUnstructuredGrid> a = ReadGrid(argv[2], &error);
  if (!a)
  {
    std::cerr << "gatunMeshCheck: " << error << "\n";
    return 2;
  }
  if (cmd == "summary")
  {
    long long tets = 0;
    for (vtkIdType c = 0; c < a->GetNumberOfCells(); ++c)
      tets += a->GetCellType(c) == VTK_TETRA;
    std::cout << "points " << a->GetNumberOfPoints() << " cells " << a->GetNumberOfCells()
              << " tetra " << tets << "\n";
    return 0;
  }
  if (cmd == "tetonly")
  {
    for (vtkIdType c = 0; c < a->GetNumberOfCells(); ++c)
    {
      if (a->GetCellType(c) != VTK_TETRA)
      {
        std::cerr << "cell " << c << " has type " << a->GetCellType(c) << "\n";
        return 1;
      }
    }
    return 0;
  }
  if (argc < 4)
  {
    std::cerr << "gatunMeshCheck " << cmd << ": missing argument\n";
    return 2;
  }
  if (cmd == "convert")
  {
    const std::string out = argv[3];
    if (out.size() > 4 && out.substr(out.size() - 4) == ".vtk")
    {
      vtkNew<vtkUnstructuredGridWriter> w;
      w->SetInputData(a);
      w->SetFileName(out.c_str());
      w->SetFileTypeToBinary();
      return w->Write() == 1 ? 0 : 2;
    }
    return WriteVTU(a, out) ? 0 : 2;
  }
  if (cmd == "compare")
  {
    vtkSmartPointer<vtkUnstructuredGrid> b = ReadGrid(argv[3], &error);
    if (!b)
    {
      std::cerr << "gatunMeshCheck: " << error << "\n";
      return 2;
    }
    const bool unordered = argc > 4 && std::string(argv[4]) == "--unordered";
    const std::string d = unordered ? CompareUnordered(a, b) : CompareExact(a, b);
    if (!d.empty())
    {
      std::cerr << "DIFFERENT (" << (unordered ? "order-free" : "exact") << "): " << argv[2]
                << " vs " << argv[3] << ": " << d << "\n";
      return 1;
    }
    std::cout << "equal (" << (unordered ? "order-free" : "exact") << "): " << a->GetNumberOfPoints()
              << " points, " << a->GetNumberOfCells() << " cells\n";
    return 0;
  }
  std::cerr << "gatunMeshCheck: unknown command " << cmd << "\n";
  return 2;
}
