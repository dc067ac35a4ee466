// gatunMeshCheck: the test suite's independent checker for files the CLI writes.
//
//   gatunMeshCheck compare EXPECTED ACTUAL [--unordered]   exit 0 equal, 1 different, 2 error
//   gatunMeshCheck convert IN OUT                          .vtu/.vtk -> .vtu (raw), .vtk or .exo
//   gatunMeshCheck geometry EXPECTED ACTUAL                same points (coordinates as doubles)
//       and the same tetrahedra (as coordinate sets), whatever the order and the arrays: for
//       formats that do not keep VTK's arrays (ExodusII)
//   gatunMeshCheck summary IN                              "points N cells M tetra K"
//   gatunMeshCheck tetonly IN                              exit 0 if every cell is a tetrahedron
//
// Comparisons are GatunTestUtilities' CompareExact / CompareUnordered (not the codec's own).
#include "GatunTestUtilities.h"
#include "MeshGenerators.h"

#include <vtkCellArray.h>
#include <vtkExodusIIWriter.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkUnstructuredGridWriter.h>

#include <algorithm>
#include <array>
#include <iostream>
#include <string>
#include <vector>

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
    if (out.size() > 4 && out.substr(out.size() - 4) == ".exo")
    {
      vtkNew<vtkExodusIIWriter> w;
      w->SetInputData(a);
      w->SetFileName(out.c_str());
      w->SetStoreDoubles(1);
      w->WriteAllTimeStepsOff();
      w->SetIgnoreMetaDataWarning(true);
      return w->Write() == 1 ? 0 : 2;
    }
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
  if (cmd == "geometry")
  {
    vtkSmartPointer<vtkUnstructuredGrid> b = ReadGrid(argv[3], &error);
    if (!b)
    {
      std::cerr << "gatunMeshCheck: " << error << "\n";
      return 2;
    }
    using P = std::array<double, 3>;
    auto points = [](vtkUnstructuredGrid* g) {
      std::vector<P> v(size_t(g->GetNumberOfPoints()));
      for (vtkIdType i = 0; i < g->GetNumberOfPoints(); ++i)
        g->GetPoint(i, v[size_t(i)].data());
      return v;
    };
    auto tets = [&points](vtkUnstructuredGrid* g) {
      const std::vector<P> p = points(g);
      std::vector<std::array<P, 4>> t;
      for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c)
      {
        vtkIdType n;
        const vtkIdType* ids;
        g->GetCells()->GetCellAtId(c, n, ids);
        std::array<P, 4> x{};
        for (int k = 0; k < 4 && k < n; ++k)
          x[k] = p[size_t(ids[k])];
        std::sort(x.begin(), x.end());
        t.push_back(x);
      }
      std::sort(t.begin(), t.end());
      return t;
    };
    std::vector<P> pa = points(a), pb = points(b);
    std::sort(pa.begin(), pa.end());
    std::sort(pb.begin(), pb.end());
    if (pa != pb)
    {
      std::cerr << "DIFFERENT: the point coordinates differ (" << pa.size() << " vs " << pb.size()
                << " points)\n";
      return 1;
    }
    if (tets(a) != tets(b))
    {
      std::cerr << "DIFFERENT: the tetrahedra differ (" << a->GetNumberOfCells() << " vs "
                << b->GetNumberOfCells() << " cells)\n";
      return 1;
    }
    std::cout << "same geometry: " << pa.size() << " points, " << b->GetNumberOfCells() << " cells\n";
    return 0;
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
