// Non-tetrahedral input.
//
//   TestGatunNonTetrahedral refuse      (--mesh NAME | --file PATH) --temp DIR
//   TestGatunNonTetrahedral tetrahedralize (--mesh NAME | --file PATH) --temp DIR
//
// refuse: with TetrahedralizeOnWrite off (the default) writing must fail with an error that
// names the cell type ("hexahedron"), leave no file (and no .tmp) behind, and not touch an
// older file at the same path.
//
// tetrahedralize: with TetrahedralizeOnWrite on, the file must read back as tetrahedra only such
// that every output point is an input point (same coordinate bytes, same point-data bytes), every
// tetrahedron lies in one input cell (its vertices are that cell's vertices), carries that
// cell's cell-data bytes, has positive volume, and the tetrahedra of each input cell fill its
// volume. A grid of tetrahedra only must come back exactly as it was.
#include "GatunTestDriverUtilities.h"
#include "GatunTestUtilities.h"
#include "MeshGenerators.h"

#include <vtkCellData.h>
#include <vtkCellSizeFilter.h>
#include <vtkCellTypes.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <vector>

using namespace gatuntest;

namespace
{
std::string Slurp(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::string TupleBytes(vtkDataSetAttributes* attrs, vtkIdType i)
{
  std::string s;
  for (int a = 0; a < attrs->GetNumberOfArrays(); ++a)
  {
    vtkDataArray* da = vtkArrayDownCast<vtkDataArray>(attrs->GetAbstractArray(a));
    if (!da)
      continue;
    const size_t w = static_cast<size_t>(da->GetDataTypeSize()) * da->GetNumberOfComponents();
    s.append(static_cast<const char*>(da->GetVoidPointer(0)) + w * i, w);
  }
  return s;
}

std::string CoordBytes(vtkUnstructuredGrid* g, vtkIdType i)
{
  vtkDataArray* p = g->GetPoints()->GetData();
  const size_t w = static_cast<size_t>(p->GetDataTypeSize()) * 3;
  return std::string(static_cast<const char*>(p->GetVoidPointer(0)) + w * i, w);
}

std::vector<vtkIdType> CellPoints(vtkUnstructuredGrid* g, vtkIdType c)
{
  vtkIdType n;
  const vtkIdType* p;
  g->GetCells()->GetCellAtId(c, n, p);
  return std::vector<vtkIdType>(p, p + n);
}

int Refuse(vtkUnstructuredGrid* input, const std::string& gtn)
{
  // An older file at the same path must survive the failed write.
  std::string err;
  vtkSmartPointer<vtkUnstructuredGrid> tet = MakeMesh("edge_single_tet", ".", &err);
  const WriteResult older = WriteGatun(tet, gtn, WriteOptions());
  Check(older.Ok, "writing the older file: " + older.Messages);
  const std::string olderBytes = Slurp(gtn);

  const WriteResult wr = WriteGatun(input, gtn, WriteOptions());
  std::cout << "Write() returned " << wr.ReturnValue << ", error code " << wr.ErrorCode
            << "; messages:\n" << wr.Messages << "\n";
  Check(wr.ReturnValue != 1 || wr.ErrorCode != 0, "Write() reports failure");
  Check(!wr.Errors.empty(), "an error message is printed");
  std::string firstType;
  for (vtkIdType c = 0; c < input->GetNumberOfCells() && firstType.empty(); ++c)
  {
    if (input->GetCellType(c) != VTK_TETRA)
    {
      // "vtkHexahedron" -> "hexahedron"
      firstType = Lower(vtkCellTypes::GetClassNameFromTypeId(input->GetCellType(c))).substr(3);
    }
  }
  Check(!firstType.empty(), "the input holds a non-tetrahedral cell");
  Check(Contains(wr.Errors, firstType),
    "the error names the cell type '" + firstType + "': " + wr.Messages);
  Check(!PathExists(gtn + ".tmp"), "no temporary file left behind");
  Check(Slurp(gtn) == olderBytes, "the older file at the same path is untouched");
  std::remove(gtn.c_str());
  return CheckFailures() ? 1 : 0;
}

int Tetrahedralize(vtkUnstructuredGrid* input, const std::string& gtn)
{
  WriteOptions wo;
  wo.TetrahedralizeOnWrite = true;
  const WriteResult wr = WriteGatun(input, gtn, wo);
  if (!wr.Ok)
  {
    std::cerr << "FAIL: write with TetrahedralizeOnWrite: " << wr.Messages << "\n";
    return 1;
  }
  const ReadResult rr = ReadGatun(gtn);
  if (!rr.Ok)
  {
    std::cerr << "FAIL: read: " << rr.Messages << "\n";
    return 1;
  }
  vtkUnstructuredGrid* out = rr.Grid;
  bool allTets = true;
  for (vtkIdType c = 0; c < input->GetNumberOfCells(); ++c)
  {
    allTets = allTets && input->GetCellType(c) == VTK_TETRA;
  }
  if (allTets)
  {
    const std::string d = CompareExact(input, out);
    Check(d.empty(), "a tetrahedral grid is written unchanged: " + d);
    std::remove(gtn.c_str());
    return CheckFailures() ? 1 : 0;
  }
  std::cout << input->GetNumberOfCells() << " input cells -> " << out->GetNumberOfCells()
            << " tetrahedra, " << input->GetNumberOfPoints() << " -> " << out->GetNumberOfPoints()
            << " points\n";
  for (vtkIdType c = 0; c < out->GetNumberOfCells(); ++c)
  {
    if (out->GetCellType(c) != VTK_TETRA)
    {
      Check(false, "output cell " + std::to_string(c) + " is a tetrahedron");
      return 1;
    }
  }
  // Output points are input points.
  Check(out->GetNumberOfPoints() <= input->GetNumberOfPoints(), "no points added");
  std::map<std::string, vtkIdType> byCoords;
  for (vtkIdType i = 0; i < input->GetNumberOfPoints(); ++i)
  {
    byCoords.emplace(CoordBytes(input, i), i);
  }
  Check(out->GetPoints()->GetDataType() == input->GetPoints()->GetDataType(),
    "point type preserved");
  std::vector<vtkIdType> source(out->GetNumberOfPoints(), -1);
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    auto it = byCoords.find(CoordBytes(out, i));
    if (it == byCoords.end())
    {
      Check(false, "output point " + std::to_string(i) + " is an input point");
      return 1;
    }
    source[i] = it->second;
    Check(TupleBytes(out->GetPointData(), i) == TupleBytes(input->GetPointData(), it->second),
      "point data of output point " + std::to_string(i) + " equals its input point's");
  }
  Check(out->GetPointData()->GetNumberOfArrays() == input->GetPointData()->GetNumberOfArrays(),
    "same number of point arrays");
  Check(out->GetCellData()->GetNumberOfArrays() == input->GetCellData()->GetNumberOfArrays(),
    "same number of cell arrays");
  // Every tetrahedron lies in one input cell.
  std::vector<std::set<vtkIdType>> cellSets;
  for (vtkIdType c = 0; c < input->GetNumberOfCells(); ++c)
  {
    auto p = CellPoints(input, c);
    cellSets.emplace_back(p.begin(), p.end());
  }
  std::vector<double> filled(input->GetNumberOfCells(), 0.0);
  std::vector<int> pieces(input->GetNumberOfCells(), 0);
  for (vtkIdType t = 0; t < out->GetNumberOfCells(); ++t)
  {
    const auto p = CellPoints(out, t);
    vtkIdType parent = -1;
    for (vtkIdType c = 0; c < input->GetNumberOfCells() && parent < 0; ++c)
    {
      bool inside = true;
      for (vtkIdType v : p)
      {
        inside = inside && cellSets[c].count(source[v]) > 0;
      }
      if (inside)
        parent = c;
    }
    if (parent < 0)
    {
      Check(false, "tetrahedron " + std::to_string(t) + " lies in an input cell");
      continue;
    }
    Check(TupleBytes(out->GetCellData(), t) == TupleBytes(input->GetCellData(), parent),
      "cell data of tetrahedron " + std::to_string(t) + " equals its input cell's");
    double x[4][3];
    for (int k = 0; k < 4; ++k)
    {
      out->GetPoint(p[k], x[k]);
    }
    const double v = TetVolume(x[0], x[1], x[2], x[3]);
    Check(v > 0, "tetrahedron " + std::to_string(t) + " has positive volume (" +
        std::to_string(v) + ")");
    filled[parent] += std::fabs(v);
    ++pieces[parent];
  }
  vtkNew<vtkCellSizeFilter> size;
  size->SetInputData(input);
  size->ComputeVertexCountOff();
  size->ComputeLengthOff();
  size->ComputeAreaOff();
  size->ComputeVolumeOn();
  size->Update();
  vtkDataArray* volume =
    vtkDataSet::SafeDownCast(size->GetOutputDataObject(0))->GetCellData()->GetArray("Volume");
  for (vtkIdType c = 0; c < input->GetNumberOfCells(); ++c)
  {
    const double expected = volume->GetTuple1(c);
    Check(std::fabs(filled[c] - expected) <= 1e-6 * std::fabs(expected),
      "the tetrahedra of input cell " + std::to_string(c) + " fill its volume: " +
        std::to_string(filled[c]) + " vs " + std::to_string(expected));
    const int type = input->GetCellType(c);
    const int minimum = type == VTK_HEXAHEDRON ? 5 : type == VTK_WEDGE ? 3 : type == VTK_PYRAMID ? 2 : 1;
    Check(pieces[c] >= minimum, "input cell " + std::to_string(c) + " is split into at least " +
        std::to_string(minimum) + " tetrahedra (got " + std::to_string(pieces[c]) + ")");
  }
  if (CheckFailures() == 0)
    std::remove(gtn.c_str());
  return CheckFailures() ? 1 : 0;
}
} // namespace

int main(int argc, char* argv[])
{
  if (argc < 5)
  {
    std::cerr << "usage: TestGatunNonTetrahedral refuse|tetrahedralize (--mesh NAME | --file PATH) --temp DIR\n";
    return 2;
  }
  const std::string mode = argv[1];
  std::string temp = ".";
  for (int i = 4; i + 1 < argc; ++i)
  {
    if (std::string(argv[i]) == "--temp")
      temp = argv[i + 1];
  }
  bool skip = false;
  std::string error;
  vtkSmartPointer<vtkUnstructuredGrid> input = ObtainMesh(argv[2], argv[3], temp, &skip, &error);
  if (!input)
  {
    std::cerr << "FAIL: no input: " << error << "\n";
    return 1;
  }
  std::string name = argv[3];
  name = name.substr(name.find_last_of('/') + 1);
  const std::string gtn = temp + "/" + name + "." + mode + ".gtn";
  const int rc = mode == "refuse" ? Refuse(input, gtn) : Tetrahedralize(input, gtn);
  std::cout << (rc == 0 ? "PASS\n" : "FAILED\n");
  return rc;
}
