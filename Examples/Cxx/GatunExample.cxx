// Compress and decompress a tetrahedral mesh through the VTK classes of Gatun.
//
//   GatunExample [IN.vtu] OUT.gtn
//
// Without IN.vtu it makes a small curvilinear grid (a warped annulus split into tetrahedra) with
// a "density" point array. It writes OUT.gtn with vtkGatunWriter, reads it back with
// vtkGatunReader, prints the sizes and checks that coordinates and density came back bit for
// bit. Exit status 0 on success.
#include <vtkDataSetTriangleFilter.h>
#include <vtkFloatArray.h>
#include <vtkGatunReader.h>
#include <vtkGatunWriter.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkStructuredGrid.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <cmath>
#include <cstring>
#include <iostream>
#include <string>
#include <sys/stat.h>

namespace
{
vtkSmartPointer<vtkUnstructuredGrid> MakeGrid()
{
  const int ni = 30, nj = 40, nk = 20;
  vtkNew<vtkStructuredGrid> sg;
  sg->SetDimensions(ni, nj, nk);
  vtkNew<vtkPoints> points;
  vtkNew<vtkFloatArray> density;
  density->SetName("density");
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i)
      {
        const double theta = 4.7 * j / (nj - 1), r = 1.0 + double(i) / (ni - 1);
        const double x = r * std::cos(theta), y = r * std::sin(theta), z = 0.1 * k;
        points->InsertNextPoint(x, y, z);
        density->InsertNextValue(static_cast<float>(std::exp(-x * x - y * y) + z));
      }
  sg->SetPoints(points);
  sg->GetPointData()->SetScalars(density);
  vtkNew<vtkDataSetTriangleFilter> tetrahedralize; // 5 tetrahedra per hexahedron
  tetrahedralize->SetInputData(sg);
  tetrahedralize->Update();
  vtkSmartPointer<vtkUnstructuredGrid> grid = tetrahedralize->GetOutput();
  return grid;
}

long long FileSize(const std::string& path)
{
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 ? static_cast<long long>(st.st_size) : -1;
}
} // namespace

int main(int argc, char* argv[])
{
  if (argc < 2 || argc > 3)
  {
    std::cerr << "usage: GatunExample [IN.vtu] OUT.gtn\n";
    return 2;
  }
  const std::string out = argv[argc - 1];
  vtkSmartPointer<vtkUnstructuredGrid> grid;
  if (argc == 3)
  {
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    reader->SetFileName(argv[1]);
    reader->Update();
    grid = reader->GetOutput();
  }
  else
  {
    grid = MakeGrid();
  }

  // Compress.
  vtkNew<vtkGatunWriter> writer;
  writer->SetInputData(grid);
  writer->SetFileName(out.c_str());
  writer->SetKeepOriginalOrder(true); // the default: points and cells come back in their order
  if (writer->Write() != 1)
  {
    std::cerr << "writing " << out << " failed\n";
    return 1;
  }
  std::cout << grid->GetNumberOfPoints() << " points, " << grid->GetNumberOfCells()
            << " tetrahedra -> " << out << ": " << FileSize(out) << " bytes\n";

  // Decompress.
  vtkNew<vtkGatunReader> reader;
  if (!reader->CanReadFile(out.c_str()))
  {
    std::cerr << out << " is not a readable .gtn file\n";
    return 1;
  }
  reader->SetFileName(out.c_str());
  reader->Update();
  vtkUnstructuredGrid* back = reader->GetOutput();
  std::cout << "read back: " << back->GetNumberOfPoints() << " points, "
            << back->GetNumberOfCells() << " tetrahedra\n";

  // Lossless: the coordinates and every point array are the same bytes.
  bool same = back->GetNumberOfPoints() == grid->GetNumberOfPoints() &&
    back->GetNumberOfCells() == grid->GetNumberOfCells() &&
    back->GetPoints()->GetDataType() == grid->GetPoints()->GetDataType();
  if (same && grid->GetNumberOfPoints() > 0)
  {
    vtkDataArray* a = grid->GetPoints()->GetData();
    vtkDataArray* b = back->GetPoints()->GetData();
    same = std::memcmp(a->GetVoidPointer(0), b->GetVoidPointer(0),
             static_cast<size_t>(a->GetNumberOfValues()) * a->GetDataTypeSize()) == 0;
    for (int i = 0; same && i < grid->GetPointData()->GetNumberOfArrays(); ++i)
    {
      vtkDataArray* x = grid->GetPointData()->GetArray(i);
      vtkDataArray* y = x && x->GetName() ? back->GetPointData()->GetArray(x->GetName()) : nullptr;
      same = x == nullptr ||
        (y && y->GetDataType() == x->GetDataType() &&
          y->GetNumberOfValues() == x->GetNumberOfValues() &&
          std::memcmp(x->GetVoidPointer(0), y->GetVoidPointer(0),
            static_cast<size_t>(x->GetNumberOfValues()) * x->GetDataTypeSize()) == 0);
    }
  }
  std::cout << (same ? "bit-exact: yes\n" : "bit-exact: NO\n");
  return same ? 0 : 1;
}
