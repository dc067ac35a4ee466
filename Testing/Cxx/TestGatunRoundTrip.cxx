// Round trip through vtkGatunWriter and vtkGatunReader, compared bit for bit.
//
//   TestGatunRoundTrip (--mesh NAME | --file PATH | --combustor DIR) --temp DIR
//                      [--no-order] [--no-generic] [--quick] [--pieces N]
//
// With the original order kept (default) the grid read back must equal the input exactly:
// point type and coordinate bytes, cell types, connectivity and cell order, every array's name,
// type, components, component names and bytes, active attributes, field data. With --no-order it
// must be the same mesh up to a renumbering of points and cells and an even permutation of each
// tetrahedron's vertices (GatunTestUtilities.h: CompareUnordered).
//
// Unless --quick, it also checks: a second encode of the decoded grid gives the identical file
// (order kept); the reader's array selection (a disabled array is absent, the rest unchanged);
// piece requests (one piece in the file: piece 0 of 2 is the whole mesh, piece 1 is empty; N
// pieces: the shares of 2 and 3 processes partition the cells, each share's points are those
// its cells use, and the shares together hold every point); the reader's statistics.
#include "GatunTestDriverUtilities.h"
#include "GatunTestUtilities.h"
#include "MeshGenerators.h"

#include <vtkCellData.h>
#include <vtkDataArraySelection.h>
#include <vtkGatunReader.h>
#include <vtkInformation.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

using namespace gatuntest;

namespace
{
std::vector<char> Slurp(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  return std::vector<char>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

double Seconds(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// A multi-piece file read by 2 and 3 processes: the shares partition the cells, a share's
/// points are exactly those its cells use (so no process holds points it does not need), and
/// the shares together hold every point of the mesh and every array.
std::vector<char> UsedPoints(vtkUnstructuredGrid* grid)
{
  std::vector<char> used(static_cast<size_t>(grid->GetNumberOfPoints()), 0);
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    vtkIdType n;
    const vtkIdType* ids;
    grid->GetCellPoints(c, n, ids);
    for (vtkIdType k = 0; k < n; ++k)
      used[static_cast<size_t>(ids[k])] = 1;
  }
  return used;
}

void CheckShares(vtkGatunReader* reader, vtkUnstructuredGrid* input)
{
  const std::vector<char> inputUsed = UsedPoints(input);
  const bool inputHasUnused = std::count(inputUsed.begin(), inputUsed.end(), 0) > 0;
  for (int ranks : { 2, 3 })
  {
    vtkIdType cells = 0, points = 0;
    for (int r = 0; r < ranks; ++r)
    {
      reader->UpdatePiece(r, ranks, 0);
      vtkUnstructuredGrid* share = reader->GetOutput();
      cells += share->GetNumberOfCells();
      points += share->GetNumberOfPoints();
      const std::vector<char> used = UsedPoints(share);
      // The points no cell uses belong to the last piece, hence to the last share.
      Check((inputHasUnused && r == ranks - 1) || std::count(used.begin(), used.end(), 0) == 0,
        "share " + std::to_string(r) + " of " + std::to_string(ranks) +
          " holds only points its cells use");
      Check(share->GetPointData()->GetNumberOfArrays() == input->GetPointData()->GetNumberOfArrays(),
        "share " + std::to_string(r) + " of " + std::to_string(ranks) + " has every point array");
    }
    Check(cells == input->GetNumberOfCells(),
      "the shares of " + std::to_string(ranks) + " processes hold every cell once");
    Check(points >= input->GetNumberOfPoints(),
      "the shares of " + std::to_string(ranks) + " processes hold every point");
  }
}

/// Read `path` with `disabled` point (or cell) array switched off.
vtkSmartPointer<vtkUnstructuredGrid> ReadWithout(
  const std::string& path, const std::string& disabled, bool point, std::string* messages)
{
  OutputCapture capture;
  vtkNew<vtkGatunReader> reader;
  reader->SetFileName(path.c_str());
  reader->UpdateInformation();
  if (point)
    reader->SetPointArrayStatus(disabled.c_str(), 0);
  else
    reader->SetCellArrayStatus(disabled.c_str(), 0);
  reader->Update();
  *messages = capture.Errors();
  auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
  g->ShallowCopy(reader->GetOutput());
  return g;
}
} // namespace

int main(int argc, char* argv[])
{
  std::string kind, what, temp = ".";
  bool keepOrder = true, generic = true, quick = false;
  int pieces = 1;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if ((a == "--mesh" || a == "--file" || a == "--combustor") && i + 1 < argc)
    {
      kind = a;
      what = argv[++i];
    }
    else if (a == "--temp" && i + 1 < argc)
      temp = argv[++i];
    else if (a == "--no-order")
      keepOrder = false;
    else if (a == "--no-generic")
      generic = false;
    else if (a == "--quick")
      quick = true;
    else if (a == "--pieces" && i + 1 < argc)
      pieces = std::atoi(argv[++i]);
    else
    {
      std::cerr << "unknown argument " << a << "\n";
      return 2;
    }
  }
  bool skip = false;
  std::string error;
  const auto tGen = std::chrono::steady_clock::now();
  vtkSmartPointer<vtkUnstructuredGrid> input = ObtainMesh(kind, what, temp, &skip, &error);
  if (skip)
  {
    std::cout << "SKIP: " << error << "\n";
    return kSkipReturnCode;
  }
  if (!input)
  {
    std::cerr << "FAIL: no input mesh: " << error << "\n";
    return 1;
  }
  std::string base = what;
  if (kind != "--mesh")
  {
    base = kind == "--combustor" ? "combustor" : what.substr(what.find_last_of('/') + 1);
  }
  const std::string tag = base + (keepOrder ? "" : ".noorder") + (generic ? "" : ".nogeneric") +
    (pieces > 1 ? ".p" + std::to_string(pieces) : "");
  const std::string gtn = temp + "/" + tag + ".gtn";
  std::cout << "input " << base << ": " << input->GetNumberOfPoints() << " points, "
            << input->GetNumberOfCells() << " cells (" << Seconds(tGen) << " s)\n";

  WriteOptions wo;
  wo.KeepOriginalOrder = keepOrder;
  wo.TryGenericCompressors = generic;
  wo.NumberOfPieces = pieces;
  auto t0 = std::chrono::steady_clock::now();
  const WriteResult wr = WriteGatun(input, gtn, wo);
  const double tWrite = Seconds(t0);
  if (!wr.Ok)
  {
    std::cerr << "FAIL: writing " << gtn << ": Write() returned " << wr.ReturnValue
              << ", error code " << wr.ErrorCode << ", messages: " << wr.Messages << "\n";
    return 1;
  }
  Check(FileSize(gtn) > 0, gtn + " exists and is not empty");
  Check(!PathExists(gtn + ".tmp"), "no temporary file left behind");

  {
    vtkNew<vtkGatunReader> probe;
    Check(probe->CanReadFile(gtn.c_str()) == 1, "CanReadFile(" + gtn + ") == 1");
  }
  t0 = std::chrono::steady_clock::now();
  const ReadResult rr = ReadGatun(gtn);
  const double tRead = Seconds(t0);
  if (!rr.Ok)
  {
    std::cerr << "FAIL: reading " << gtn << ": error code " << rr.ErrorCode
              << ", messages: " << rr.Messages << "\n";
    return 1;
  }
  const long long bytes = FileSize(gtn);
  std::cout << "wrote " << gtn << ": " << bytes << " bytes";
  if (input->GetNumberOfCells() > 0)
  {
    std::cout << " (" << 8.0 * bytes / input->GetNumberOfCells() << " bits/cell)";
  }
  std::cout << ", write " << tWrite << " s, read " << tRead << " s\n";

  const std::string diff =
    keepOrder ? CompareExact(input, rr.Grid) : CompareUnordered(input, rr.Grid);
  Check(diff.empty(),
    std::string(keepOrder ? "exact" : "order-free") + " comparison: " + diff);
  if (!keepOrder && input->GetNumberOfCells() > 1)
  {
    // Not a requirement, only information: did the codec actually reorder?
    std::cout << "order-free output is " << (CompareExact(input, rr.Grid).empty() ? "" : "not ")
              << "in the original order\n";
  }

  if (!quick && diff.empty())
  {
    // The encoder is deterministic: encoding what was decoded gives the same file again.
    if (keepOrder)
    {
      const std::string again = temp + "/" + tag + ".again.gtn";
      const WriteResult w2 = WriteGatun(rr.Grid, again, wo);
      Check(w2.Ok, "re-encoding the decoded grid: " + w2.Messages);
      Check(Slurp(again) == Slurp(gtn), "re-encoding the decoded grid gives identical bytes");
      std::remove(again.c_str());
    }
    // Statistics.
    {
      OutputCapture capture;
      vtkNew<vtkGatunReader> reader;
      reader->SetFileName(gtn.c_str());
      reader->Update();
      Check(reader->GetLastNumberOfPoints() ==
          static_cast<vtkTypeUInt64>(input->GetNumberOfPoints()),
        "reader statistics: points");
      Check(reader->GetLastNumberOfTetrahedra() ==
          static_cast<vtkTypeUInt64>(input->GetNumberOfCells()),
        "reader statistics: tetrahedra");
      // Array lists from the header alone.
      Check(reader->GetNumberOfPointArrays() <= input->GetPointData()->GetNumberOfArrays(),
        "reader lists no more point arrays than the input has");
      for (int i = 0; i < input->GetPointData()->GetNumberOfArrays(); ++i)
      {
        const char* n = input->GetPointData()->GetArrayName(i);
        if (n)
        {
          Check(reader->GetPointArrayStatus(n) == 1,
            std::string("point array '") + n + "' listed and enabled");
        }
      }
      for (int i = 0; i < input->GetCellData()->GetNumberOfArrays(); ++i)
      {
        const char* n = input->GetCellData()->GetArrayName(i);
        if (n)
        {
          Check(reader->GetCellArrayStatus(n) == 1,
            std::string("cell array '") + n + "' listed and enabled");
        }
      }
      if (pieces > 1)
      {
        CheckShares(reader, input);
      }
      else
      {
        // Piece requests: piece 0 of 2 is the whole mesh, piece 1 of 2 is empty.
        reader->UpdatePiece(1, 2, 0);
        Check(reader->GetOutput()->GetNumberOfCells() == 0 &&
            reader->GetOutput()->GetNumberOfPoints() == 0,
          "piece 1 of 2 is empty");
      }
      reader->UpdatePiece(0, 1, 0);
      const std::string d0 = keepOrder ? CompareExact(input, reader->GetOutput())
                                       : CompareUnordered(input, reader->GetOutput());
      Check(d0.empty(), "piece 0 of 1 is the whole mesh: " + d0);
      Check(capture.Errors().empty(), "no errors during piece requests: " + capture.Errors());
    }
    // Array selection: switch off the first named point array, then the first named cell array.
    for (int pass = 0; pass < 2; ++pass)
    {
      const bool point = pass == 0;
      vtkDataSetAttributes* attrs = point ? static_cast<vtkDataSetAttributes*>(input->GetPointData())
                                          : static_cast<vtkDataSetAttributes*>(input->GetCellData());
      std::string name;
      for (int i = 0; i < attrs->GetNumberOfArrays() && name.empty(); ++i)
      {
        if (attrs->GetAbstractArray(i)->GetName() && *attrs->GetAbstractArray(i)->GetName())
        {
          name = attrs->GetAbstractArray(i)->GetName();
        }
      }
      if (name.empty())
      {
        continue;
      }
      std::string messages;
      vtkSmartPointer<vtkUnstructuredGrid> partial = ReadWithout(gtn, name, point, &messages);
      Check(messages.empty(), "no errors reading with '" + name + "' disabled: " + messages);
      vtkNew<vtkUnstructuredGrid> expected;
      expected->DeepCopy(input);
      if (point)
        expected->GetPointData()->RemoveArray(name.c_str());
      else
        expected->GetCellData()->RemoveArray(name.c_str());
      const std::string d =
        keepOrder ? CompareExact(expected, partial) : CompareUnordered(expected, partial);
      Check(d.empty(),
        std::string(point ? "point" : "cell") + " array '" + name +
          "' disabled: the rest is unchanged and it is absent: " + d);
    }
  }
  if (CheckFailures() == 0)
  {
    std::remove(gtn.c_str());
    std::cout << "PASS\n";
    return 0;
  }
  std::cerr << CheckFailures() << " check(s) failed; the file is kept: " << gtn << "\n";
  return 1;
}
