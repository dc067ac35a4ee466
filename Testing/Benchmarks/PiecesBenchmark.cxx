// gatun_pieces_benchmark: what pieces cost in size and buy in decode speed (issue: .gtn pieces).
//
//   gatun_pieces_benchmark [--combustor DIR] [--mesh NAME]... [--pieces N,N,...] [--repeat R]
//                          [--temp DIR]
//
// For every mesh and piece count: file size (order kept and not) and its ratio to one piece,
// points repeated on the cuts, piece-map bytes, encode time on 2 threads, and whole-file decode
// time on 1 and on 2 threads with the speed-up, each decode checked bit for bit against the
// mesh (the error column: "exact" or the first difference). Baseline: one piece (version 1)
// in the same run. Times are the best of R runs. Nothing is asserted.
#include "GatunTestDriverUtilities.h"
#include "GatunTestUtilities.h"

#include "gatun/Gatun.h"

#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace
{
using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t0)
{
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// The mesh as the core sees it: written by vtkGatunWriter (one piece, order kept), decoded.
bool LoadMesh(const std::string& kind, const std::string& what, const std::string& temp,
  gatun::Mesh& mesh, std::string& name)
{
  bool skip = false;
  std::string error;
  vtkSmartPointer<vtkUnstructuredGrid> grid = gatuntest::ObtainMesh(kind, what, temp, &skip, &error);
  if (!grid)
  {
    std::cerr << what << ": " << (skip ? "skipped: " : "") << error << "\n";
    return false;
  }
  name = kind == "--combustor" ? "combustor" : what;
  const std::string path = temp + "/pieces_bench_" + name + ".gtn";
  gatuntest::WriteOptions wo;
  wo.TryGenericCompressors = false;
  if (!gatuntest::WriteGatun(grid, path, wo).Ok)
    return false;
  std::vector<uint8_t> bytes;
  const bool ok = gatun::readFile(path, bytes) && gatun::decode(bytes.data(), bytes.size(), mesh);
  std::remove(path.c_str());
  return ok;
}

struct Row
{
  uint32_t pieces = 1;
  size_t bytesOrder = 0, bytesNoOrder = 0;
  uint64_t repeated = 0, mapBytes = 0;
  double encode = 0, decode1 = 1e300, decode2 = 1e300;
  std::string error = "exact";
};

Row Measure(const gatun::Mesh& mesh, uint32_t pieces, int repeat)
{
  Row r;
  r.pieces = pieces;
  gatun::EncoderOptions o;
  o.pieces = pieces;
  o.threads = 2;
  std::vector<uint8_t> order, noOrder;
  gatun::EncodeStats stats;
  auto t0 = Clock::now();
  gatun::Status s = gatun::encode(mesh, o, order, &stats);
  r.encode = Since(t0);
  o.keepOriginalOrder = false;
  if (s)
    s = gatun::encode(mesh, o, noOrder);
  if (!s)
  {
    r.error = "encode: " + s.message();
    return r;
  }
  r.bytesOrder = order.size();
  r.bytesNoOrder = noOrder.size();
  r.repeated = stats.repeatedPoints;
  r.mapBytes = stats.pieceMapBytes;
  for (int k = 0; k < repeat; ++k)
    for (unsigned threads : { 1u, 2u })
    {
      gatun::DecoderOptions d;
      d.threads = threads;
      gatun::Mesh out;
      t0 = Clock::now();
      s = gatun::decode(order.data(), order.size(), out, d);
      const double t = Since(t0);
      (threads == 1 ? r.decode1 : r.decode2) = std::min(threads == 1 ? r.decode1 : r.decode2, t);
      const std::string diff = s ? gatun::compareMeshes(mesh, out) : "decode: " + s.message();
      if (!diff.empty())
        r.error = diff;
    }
  return r;
}

std::string Fixed(double v, int digits)
{
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

void Print(const std::string& name, const gatun::Mesh& mesh, const std::vector<Row>& rows)
{
  const Row& base = rows.front();
  std::cout << "\n" << name << ": " << mesh.pointCount() << " points, " << mesh.tetCount()
            << " tetrahedra\n"
            << std::setw(7) << "pieces" << std::setw(12) << "bytes" << std::setw(8) << "x1"
            << std::setw(12) << "no-order" << std::setw(8) << "x1" << std::setw(10) << "repeat%"
            << std::setw(10) << "map B" << std::setw(10) << "enc s" << std::setw(10) << "dec 1t"
            << std::setw(10) << "dec 2t" << std::setw(9) << "2t/1t" << std::setw(9) << "vs x1"
            << "  decoded\n";
  for (const Row& r : rows)
  {
    std::cout << std::setw(7) << r.pieces << std::setw(12) << r.bytesOrder << std::setw(8)
              << Fixed(double(r.bytesOrder) / double(base.bytesOrder), 3) << std::setw(12)
              << r.bytesNoOrder << std::setw(8)
              << Fixed(double(r.bytesNoOrder) / double(base.bytesNoOrder), 3) << std::setw(10)
              << Fixed(100.0 * double(r.repeated) / double(mesh.pointCount()), 1) << std::setw(10)
              << r.mapBytes << std::setw(10) << Fixed(r.encode, 2) << std::setw(10)
              << Fixed(r.decode1, 3) << std::setw(10) << Fixed(r.decode2, 3) << std::setw(9)
              << Fixed(r.decode1 / r.decode2, 2) << std::setw(9)
              << Fixed(base.decode1 / r.decode2, 2) << "  " << r.error << "\n";
  }
}

std::vector<uint32_t> ParseList(const std::string& s)
{
  std::vector<uint32_t> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');)
    out.push_back(uint32_t(std::max(1, std::atoi(item.c_str()))));
  return out;
}
} // namespace

int main(int argc, char* argv[])
{
  std::vector<std::pair<std::string, std::string>> meshes;
  std::vector<uint32_t> counts = { 1, 2, 8, 64 };
  std::string temp = ".";
  int repeat = 3;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if ((a == "--combustor" || a == "--mesh") && i + 1 < argc)
      meshes.emplace_back(a, argv[++i]);
    else if (a == "--pieces" && i + 1 < argc)
      counts = ParseList(argv[++i]);
    else if (a == "--repeat" && i + 1 < argc)
      repeat = std::max(1, std::atoi(argv[++i]));
    else if (a == "--temp" && i + 1 < argc)
      temp = argv[++i];
    else
    {
      std::cerr << "usage: gatun_pieces_benchmark [--combustor DIR] [--mesh NAME]... "
                   "[--pieces N,N,...] [--repeat R] [--temp DIR]\n";
      return 2;
    }
  }
  if (counts.empty() || counts.front() != 1)
    counts.insert(counts.begin(), 1); // the baseline
  std::cout << "Gatun pieces benchmark: sizes vs one piece (x1) in the same run; decode = whole "
               "file into memory, best of "
            << repeat << ", on 1 and 2 threads; 'vs x1' = one-piece 1-thread time / this 2-thread "
                         "time; every decode compared bit for bit\n";
  int problems = 0;
  for (const auto& m : meshes)
  {
    gatun::Mesh mesh;
    std::string name;
    if (!LoadMesh(m.first, m.second, temp, mesh, name))
    {
      ++problems;
      continue;
    }
    std::vector<Row> rows;
    for (uint32_t n : counts)
    {
      rows.push_back(Measure(mesh, n, repeat));
      problems += rows.back().error != "exact";
    }
    Print(name, mesh, rows);
  }
  return problems ? 1 : 0;
}
