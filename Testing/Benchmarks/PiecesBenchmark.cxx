// gatun_pieces_benchmark: what pieces cost in size and buy in decode speed (issue: .gtn pieces).
//
//   gatun_pieces_benchmark [--combustor DIR] [--mesh NAME]... [--pieces N,N,...] [--repeat R]
//                          [--temp DIR]
//
// For every mesh and piece count: file size (order kept and not) and its ratio to one piece,
// points repeated on the cuts, piece-map bytes, encode time on 2 threads, and whole-file decode
// time on 1 and on 2 threads with the speed-up, each decode checked bit for bit against the
// mesh (the error column: "exact" or the first difference). Baseline: one piece (version 1)
// in the same run. Times are the best of R runs. Then partial decode: a zoomed view of one
// corner rendered from the multi-piece file with the pieces outside the view skipped, against
// the same render decoding every piece (time, tetrahedra decoded, renderer peak bytes, and the
// image difference, which must be 0). Nothing is asserted.
#include "GatunTestDriverUtilities.h"
#include "GatunTestUtilities.h"

#include "gatun/Gatun.h"

#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <cmath>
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

/// A camera above the mesh zoomed onto the column at its (xmax, ymax) corner: it sees a few
/// percent of the x-y extent, through the whole depth.
gatun::Camera CornerCamera(const double b[6], int size)
{
  gatun::Camera c;
  const double d[3] = { b[1] - b[0], b[3] - b[2], b[5] - b[4] };
  const double diag = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  for (int k = 0; k < 2; ++k)
  {
    c.focalPoint[k] = c.position[k] = b[2 * k] + 0.9 * d[k];
  }
  c.focalPoint[2] = b[4] + 0.5 * d[2];
  c.position[2] = b[5] + diag;
  c.viewUp[0] = 0;
  c.viewUp[1] = 1;
  c.viewUp[2] = 0;
  c.viewAngle = 6;
  c.nearClip = 1e-3 * diag;
  c.farClip = 10 * diag;
  c.width = c.height = size;
  return c;
}

struct ZoomRow
{
  uint32_t pieces = 0, culled = 0;
  double culledSeconds = 0, allSeconds = 0, maxDiff = 0;
  uint64_t culledTets = 0, allTets = 0, culledPeak = 0, allPeak = 0;
  std::string error;
};

ZoomRow Zoom(const gatun::Mesh& mesh, uint32_t pieces)
{
  ZoomRow z;
  z.pieces = pieces;
  if (mesh.pointData.arrays.empty())
  {
    z.error = "no point array";
    return z;
  }
  gatun::EncoderOptions o;
  o.pieces = pieces;
  o.keepOriginalOrder = false;
  o.tryGenericCompressors = false;
  std::vector<uint8_t> bytes;
  gatun::FileInfo info;
  gatun::Status s = gatun::encode(mesh, o, bytes);
  s = s ? gatun::readInfo(bytes.data(), bytes.size(), info) : s;
  gatun::StreamOptions so;
  so.pointArrays = { mesh.pointData.arrays[0].name };
  double range[2] = { 0, 1 };
  bool found = false;
  s = s ? gatun::scalarRange(bytes.data(), bytes.size(), so, false, {}, range, found) : s;
  if (!s)
  {
    z.error = s.message();
    return z;
  }
  gatun::TransferFunction tf;
  tf.colorX = { range[0], range[1] };
  tf.colorRGB = { { { 0.2, 0.3, 1.0 } }, { { 1.0, 0.3, 0.1 } } };
  tf.opacityX = { range[0], range[1] };
  tf.opacity = { 0.0, 0.5 };
  tf.unitDistance = (info.bounds[1] - info.bounds[0]) / 50;
  const gatun::Camera cam = CornerCamera(info.bounds, 256);
  gatun::Image images[2];
  for (int pass = 0; pass < 2; ++pass)
  {
    gatun::FileRenderOptions ro;
    ro.cullPieces = pass == 0;
    gatun::FileRenderCounters c;
    const auto t0 = Clock::now();
    s = gatun::renderFile(bytes.data(), bytes.size(), so, gatun::ScalarSelection{}, cam, tf, ro,
      images[pass], &c);
    const double t = Since(t0);
    if (!s)
    {
      z.error = s.message();
      return z;
    }
    (pass == 0 ? z.culledSeconds : z.allSeconds) = t;
    (pass == 0 ? z.culledTets : z.allTets) = c.total.tetsDecoded;
    (pass == 0 ? z.culledPeak : z.allPeak) = c.total.peakBytes;
    if (pass == 0)
      z.culled = c.piecesCulled;
  }
  for (size_t i = 0; i < images[0].rgba.size(); ++i)
    z.maxDiff = std::max(z.maxDiff, double(std::abs(images[0].rgba[i] - images[1].rgba[i])));
  return z;
}

void PrintZoom(const std::vector<ZoomRow>& rows)
{
  std::cout << "  zoomed view (256^2, the column at one corner, from above): partial decode vs decoding every piece\n"
            << std::setw(7) << "pieces" << std::setw(8) << "culled" << std::setw(12) << "tets"
            << std::setw(12) << "all tets" << std::setw(9) << "s" << std::setw(9) << "all s"
            << std::setw(9) << "speedup" << std::setw(11) << "peak MB" << std::setw(11)
            << "all peak" << "  max |diff|\n";
  for (const ZoomRow& z : rows)
  {
    if (!z.error.empty())
    {
      std::cout << std::setw(7) << z.pieces << "  " << z.error << "\n";
      continue;
    }
    std::cout << std::setw(7) << z.pieces << std::setw(8) << z.culled << std::setw(12)
              << z.culledTets << std::setw(12) << z.allTets << std::setw(9)
              << Fixed(z.culledSeconds, 3) << std::setw(9) << Fixed(z.allSeconds, 3)
              << std::setw(9) << Fixed(z.allSeconds / z.culledSeconds, 2) << std::setw(11)
              << Fixed(z.culledPeak / 1e6, 1) << std::setw(11) << Fixed(z.allPeak / 1e6, 1)
              << "  " << z.maxDiff << "\n";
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
    std::vector<ZoomRow> zoom;
    for (uint32_t n : counts)
      if (n > 1)
      {
        zoom.push_back(Zoom(mesh, n));
        problems += !zoom.back().error.empty() || zoom.back().maxDiff != 0;
      }
    PrintZoom(zoom);
  }
  return problems ? 1 : 0;
}
