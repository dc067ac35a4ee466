// gatun_benchmark: sizes and speeds of .gtn against VTK XML .vtu (zlib, lz4, lzma), in one table.
//
//   gatun_benchmark [--combustor DIR] [--mesh NAME]... [--file PATH.vtu]... [--temp DIR]
//                   [--repeat N] [--quick]
//
// Without mesh arguments: the NASA combustor (if its files are there; default directory
// ../shared/data/nasa-combustor next to the source tree, set at configure time), tetgen_holed_bench
// (~430k tetrahedra) and curv_large_f32 (1.08M tetrahedra). --quick: two small meshes, one
// repetition (the ctest smoke run).
//
// Sizes come from gatun::encode's EncodeStats. Every decode/read is measured in a fresh child
// process (posix_spawn + exec of this program), so its peak resident set belongs to that
// measurement alone; "baseline" is a child that only loads the program and its libraries. The
// peak is the child's VmHWM (/proc/self/status: the RSS high-water mark of its own address
// space) read at its end. getrusage's ru_maxrss is not used: Linux carries the parent's
// high-water mark into a vfork/posix_spawn child across exec, so it would report the parent.
// Times are the best of N repetitions within the child, single thread.
// Nothing here asserts: the targets are printed next to the figures.
#include "ChildProcess.h"
#include "GatunTestUtilities.h"
#include "MeshGenerators.h"

#include "gatun/Gatun.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkGatunReader.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkStringArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <vector>

using namespace gatuntest;
using Clock = std::chrono::steady_clock;

namespace
{
double Since(Clock::time_point t0)
{
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

long long FileBytes(const std::string& path)
{
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 ? (long long)st.st_size : -1;
}

// ------------------------------------------------------------------ vtkUnstructuredGrid -> Mesh
bool ScalarTypeOf(int vtkType, gatun::ScalarType& t)
{
  switch (vtkType)
  {
    case VTK_SIGNED_CHAR:
    case VTK_CHAR:
      t = gatun::ScalarType::Int8;
      return true;
    case VTK_UNSIGNED_CHAR:
      t = gatun::ScalarType::UInt8;
      return true;
    case VTK_SHORT:
      t = gatun::ScalarType::Int16;
      return true;
    case VTK_UNSIGNED_SHORT:
      t = gatun::ScalarType::UInt16;
      return true;
    case VTK_INT:
      t = gatun::ScalarType::Int32;
      return true;
    case VTK_UNSIGNED_INT:
      t = gatun::ScalarType::UInt32;
      return true;
    case VTK_LONG:
    case VTK_LONG_LONG:
    case VTK_ID_TYPE:
      t = gatun::ScalarType::Int64;
      return true;
    case VTK_UNSIGNED_LONG:
    case VTK_UNSIGNED_LONG_LONG:
      t = gatun::ScalarType::UInt64;
      return true;
    case VTK_FLOAT:
      t = gatun::ScalarType::Float32;
      return true;
    case VTK_DOUBLE:
      t = gatun::ScalarType::Float64;
      return true;
    default:
      return false;
  }
}

bool ToArray(vtkAbstractArray* a, gatun::DataArray& out)
{
  out.hasName = a->GetName() != nullptr;
  out.name = a->GetName() ? a->GetName() : "";
  out.components = uint32_t(a->GetNumberOfComponents());
  if (a->HasAComponentName())
    for (int c = 0; c < a->GetNumberOfComponents(); ++c)
      out.componentNames.push_back(a->GetComponentName(c) ? a->GetComponentName(c) : "");
  if (auto* s = vtkStringArray::SafeDownCast(a))
  {
    out.type = gatun::ScalarType::String;
    for (vtkIdType i = 0; i < s->GetNumberOfValues(); ++i)
      out.strings.push_back(s->GetValue(i));
    return true;
  }
  if (!ScalarTypeOf(a->GetDataType(), out.type))
    return false;
  out.bytes = RawBytes(a);
  return true;
}

bool ToAttributes(vtkDataSetAttributes* in, gatun::AttributeSet& out)
{
  int active[vtkDataSetAttributes::NUM_ATTRIBUTES];
  in->GetAttributeIndices(active);
  for (int i = 0; i < in->GetNumberOfArrays(); ++i)
  {
    gatun::DataArray a;
    if (!ToArray(in->GetAbstractArray(i), a) || a.type == gatun::ScalarType::String)
      return false;
    out.arrays.push_back(std::move(a));
  }
  for (int k = 0; k < vtkDataSetAttributes::NUM_ATTRIBUTES && k < gatun::kAttributeKinds; ++k)
    out.active[k] = active[k];
  return true;
}

bool ToMesh(vtkUnstructuredGrid* g, gatun::Mesh& m)
{
  if (!ToArray(g->GetPoints()->GetData(), m.points))
    return false;
  m.tets.reserve(size_t(g->GetNumberOfCells()) * 4);
  for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c)
  {
    if (g->GetCellType(c) != VTK_TETRA)
      return false;
    vtkIdType n;
    const vtkIdType* p;
    g->GetCells()->GetCellAtId(c, n, p);
    for (int k = 0; k < 4; ++k)
      m.tets.push_back(uint32_t(p[k]));
  }
  if (!ToAttributes(g->GetPointData(), m.pointData) || !ToAttributes(g->GetCellData(), m.cellData))
    return false;
  for (int i = 0; i < g->GetFieldData()->GetNumberOfArrays(); ++i)
  {
    gatun::DataArray a;
    if (!ToArray(g->GetFieldData()->GetAbstractArray(i), a))
      return false;
    m.fieldData.push_back(std::move(a));
  }
  return true;
}

// ------------------------------------------------------------------ child measurements
struct ChildResult
{
  bool Ok = false;
  double Seconds = 0;  // best of the repetitions
  double Tets = 0;     // tetrahedra produced
  double PeakMiB = 0;  // VmHWM of the child
  std::string Error;
};

/// Runs `self --child MODE FILE REPEAT` and collects its output line and peak RSS.
ChildResult Measure(const std::string& self, const std::string& mode, const std::string& file,
  int repeat)
{
  ChildResult r;
  const ChildRun run = RunChild({ self, "--child", mode, file, std::to_string(repeat) });
  r.Error = run.Error; // empty if it was started
  const std::string& out = run.Output;
  std::istringstream in(out);
  std::string word;
  while (in >> word)
  {
    if (word.rfind("seconds=", 0) == 0)
      r.Seconds = std::stod(word.substr(8));
    else if (word.rfind("tets=", 0) == 0)
      r.Tets = std::stod(word.substr(5));
    else if (word.rfind("hwm_kib=", 0) == 0)
      r.PeakMiB = std::stod(word.substr(8)) / 1024.0;
    else if (word.rfind("error=", 0) == 0)
      r.Error = out.substr(out.find("error=") + 6);
  }
  r.Ok = run.ExitedZero && r.Error.empty();
  if (!r.Ok && r.Error.empty())
    r.Error = "child exited abnormally (status " + std::to_string(run.Status) + ")";
  return r;
}

int Child(const std::string& mode, const std::string& file, int repeat)
{
  double best = 1e300, tets = 0;
  if (mode == "baseline")
  {
    std::cout << "seconds=0 tets=0 hwm_kib=" << HighWaterKiB() << "\n";
    return 0;
  }
  std::vector<uint8_t> bytes;
  if (mode == "gtn-full" || mode == "gtn-stream")
  {
    // The file is read once; what is timed is decoding from memory.
    if (!gatun::readFile(file, bytes))
    {
      std::cout << "error=cannot read " << file << "\n";
      return 1;
    }
  }
  for (int i = 0; i < repeat; ++i)
  {
    const auto t0 = Clock::now();
    if (mode == "gtn-full")
    {
      gatun::Mesh mesh;
      const gatun::Status st = gatun::decode(bytes.data(), bytes.size(), mesh);
      if (!st)
      {
        std::cout << "error=" << st.message() << "\n";
        return 1;
      }
      tets = double(mesh.tetCount());
    }
    else if (mode == "gtn-stream")
    {
      gatun::TetStream stream;
      const gatun::Status st = stream.open(bytes.data(), bytes.size());
      if (!st)
      {
        std::cout << "error=" << st.message() << "\n";
        return 1;
      }
      gatun::StreamTet t;
      uint64_t n = 0, sink = 0;
      while (stream.next(t))
      {
        ++n;
        sink += t.v[0];
      }
      if (!stream.status())
      {
        std::cout << "error=" << stream.status().message() << "\n";
        return 1;
      }
      tets = double(n) + 0 * double(sink);
    }
    else if (mode == "gtn-vtk")
    {
      vtkNew<vtkGatunReader> r;
      r->SetFileName(file.c_str());
      r->Update();
      if (r->GetErrorCode())
      {
        std::cout << "error=vtkGatunReader failed\n";
        return 1;
      }
      tets = double(r->GetOutput()->GetNumberOfCells());
    }
    else if (mode == "vtu")
    {
      vtkNew<vtkXMLUnstructuredGridReader> r;
      r->SetFileName(file.c_str());
      r->Update();
      tets = double(r->GetOutput()->GetNumberOfCells());
    }
    else
    {
      std::cout << "error=unknown mode " << mode << "\n";
      return 1;
    }
    best = std::min(best, Since(t0));
  }
  std::cout << "seconds=" << std::setprecision(9) << best << " tets=" << std::setprecision(15)
            << tets << " hwm_kib=" << HighWaterKiB() << "\n";
  return 0;
}

// ------------------------------------------------------------------ the table
struct Column
{
  std::string Name;
  std::map<std::string, std::string> Cells;
};

std::string Fmt(double v, int precision = 2)
{
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << v;
  return s.str();
}

std::string Count(double v)
{
  std::string digits = std::to_string((long long)std::llround(v));
  for (int i = int(digits.size()) - 3; i > 0; i -= 3)
    digits.insert(size_t(i), ",");
  return digits;
}

std::string Rate(double tets, double seconds)
{
  return seconds > 0 ? Fmt(tets / seconds / 1e6, 2) + " M/s" : "-";
}

uint64_t ArraySectionBytes(const gatun::EncodeStats& s, const std::string& prefix, const std::string& name)
{
  for (const auto& sec : s.sections)
    if (Lower(sec.name) == Lower(prefix + name))
      return sec.bytes;
  return 0;
}

const char* kRows[][2] = {
  { "points", "" },
  { "tetrahedra", "" },
  { "boundary faces", "" },
  { "boundary bytes", "" },
  { "tet-connectivity bytes", "" },
  { "total connectivity bytes", "boundary + tetrahedra" },
  { "bits/tet, tetrahedra only", "" },
  { "bits/tet, connectivity", "paper 2.18 (combustor), aim 1.5" },
  { "FACE order 0/1/2/>2 %", "paper 54.8/28.1/15.9/1.3" },
  { "geometry bytes/vertex", "" },
  { "density bytes/vertex", "" },
  { "geometry+density B/vertex", "< 8" },
  { "attribute bytes", "all point + cell arrays" },
  { "other bytes", "header, table, meta, field" },
  { ".gtn total, no order", "" },
  { "order bytes", "when the order is kept" },
  { ".gtn total, order kept", "" },
  { "encode s, no order", "" },
  { "encode s, order kept", "" },
  { "decode s (full, memory)", "" },
  { "decode tets/s (full)", ">= 10 M/s" },
  { "decode s (stream only)", "" },
  { "decode tets/s (stream)", ">= 10 M/s" },
  { "peak MiB, full decode", "" },
  { "peak MiB, stream decode", "" },
  { "vtkGatunReader read s", "file -> vtkUnstructuredGrid" },
  { "vtkGatunReader peak MiB", "" },
  { ".vtu raw bytes", "binary appended, uncompressed" },
  { ".vtu zlib bytes", "" },
  { ".vtu zlib write/read s", "" },
  { ".vtu zlib read peak MiB", "" },
  { ".vtu lz4 bytes", "" },
  { ".vtu lz4 write/read s", "" },
  { ".vtu lz4 read peak MiB", "" },
  { ".vtu lzma bytes", "" },
  { ".vtu lzma write/read s", "" },
  { ".vtu lzma read peak MiB", "" },
  { "gtn / lzma vtu", "< 0.5" },
  { "gtn / zlib vtu", "" },
  { "gtn / lz4 vtu", "" },
  { "gtn / raw vtu", "" },
  { "gtn(order) / lzma vtu", "" },
  { "vtu lzma read / gtn read", "speed-up of reading" },
};

} // namespace

int main(int argc, char* argv[])
{
  if (argc >= 5 && std::string(argv[1]) == "--child")
    return Child(argv[2], argv[3], std::atoi(argv[4]));

  std::string combustor, temp = ".";
  std::vector<std::string> meshes, files;
  int repeat = 3;
  bool quick = false, explicitCombustor = false;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--combustor" && i + 1 < argc)
    {
      combustor = argv[++i];
      explicitCombustor = true;
    }
    else if (a == "--mesh" && i + 1 < argc)
      meshes.push_back(argv[++i]);
    else if (a == "--file" && i + 1 < argc)
      files.push_back(argv[++i]);
    else if (a == "--temp" && i + 1 < argc)
      temp = argv[++i];
    else if (a == "--repeat" && i + 1 < argc)
      repeat = std::max(1, std::atoi(argv[++i]));
    else if (a == "--quick")
      quick = true;
    else
    {
      std::cerr << "usage: gatun_benchmark [--combustor DIR] [--mesh NAME]... [--file PATH]... "
                   "[--temp DIR] [--repeat N] [--quick]\n";
      return 2;
    }
  }
  if (quick)
  {
    repeat = 1;
    if (meshes.empty() && files.empty())
      meshes = { "curv_small_f32", "tetgen_cavity" };
  }
  else if (meshes.empty() && files.empty())
  {
    meshes = { "tetgen_holed_bench", "curv_large_f32" };
    if (!explicitCombustor)
      combustor = GATUN_DEFAULT_COMBUSTOR_DIR;
  }
  ::mkdir(temp.c_str(), 0755);
  const std::string self = SelfPath();
  if (self.empty())
  {
    std::cerr << "cannot find /proc/self/exe\n";
    return 1;
  }

  struct Input
  {
    std::string Name;
    vtkSmartPointer<vtkUnstructuredGrid> Grid;
  };
  std::vector<Input> inputs;
  if (!combustor.empty())
  {
    bool missing = false;
    std::string error;
    auto g = LoadCombustor(combustor, &missing, &error);
    if (g)
      inputs.push_back({ "combustor", g });
    else
      std::cout << "(combustor left out: " << error << ")\n";
  }
  for (const auto& m : meshes)
  {
    std::string error;
    auto g = MakeMesh(m, temp, &error);
    if (!g)
    {
      std::cerr << "cannot make " << m << ": " << error << "\n";
      return 1;
    }
    inputs.push_back({ m, g });
  }
  for (const auto& f : files)
  {
    std::string error;
    auto g = ReadGrid(f, &error);
    if (!g)
    {
      std::cerr << error << "\n";
      return 1;
    }
    inputs.push_back({ f.substr(f.find_last_of('/') + 1), g });
  }

  const ChildResult baseline = Measure(self, "baseline", "-", 1);
  std::vector<Column> columns;
  int problems = 0;
  for (const auto& in : inputs)
  {
    Column col;
    col.Name = in.Name;
    auto& C = col.Cells;
    std::cout << "benchmarking " << in.Name << " ..." << std::endl;
    gatun::Mesh mesh;
    if (!ToMesh(in.Grid, mesh))
    {
      std::cerr << in.Name << ": not a tetrahedral grid of numeric arrays\n";
      return 1;
    }
    // encode, both ways
    gatun::EncodeStats st, stOrder;
    std::vector<uint8_t> gtn, gtnOrder;
    double encode = 1e300, encodeOrder = 1e300;
    for (int r = 0; r < repeat; ++r)
    {
      gatun::EncoderOptions o;
      o.keepOriginalOrder = false;
      gtn.clear();
      auto t0 = Clock::now();
      gatun::Status s = gatun::encode(mesh, o, gtn, &st);
      encode = std::min(encode, Since(t0));
      o.keepOriginalOrder = true;
      gtnOrder.clear();
      t0 = Clock::now();
      gatun::Status s2 = gatun::encode(mesh, o, gtnOrder, &stOrder);
      encodeOrder = std::min(encodeOrder, Since(t0));
      if (!s || !s2)
      {
        std::cerr << in.Name << ": encode failed: " << s.message() << s2.message() << "\n";
        return 1;
      }
    }
    const std::string gtnPath = temp + "/bench_" + in.Name + ".gtn";
    const std::string gtnOrderPath = temp + "/bench_" + in.Name + ".order.gtn";
    gatun::writeFile(gtnPath, gtn);
    gatun::writeFile(gtnOrderPath, gtnOrder);
    const double T = double(st.tets), P = double(st.points);
    C["points"] = Count(P);
    C["tetrahedra"] = Count(T);
    C["boundary faces"] = Count(double(st.boundaryFaces));
    C["boundary bytes"] = Count(double(st.boundaryBytes));
    C["tet-connectivity bytes"] = Count(double(st.connectivityBytes));
    C["total connectivity bytes"] = Count(double(st.boundaryBytes + st.connectivityBytes));
    C["bits/tet, tetrahedra only"] = Fmt(8.0 * st.connectivityBytes / T, 3);
    C["bits/tet, connectivity"] = Fmt(8.0 * (st.boundaryBytes + st.connectivityBytes) / T, 3);
    {
      double f = 0;
      for (uint64_t v : st.faceOrders)
        f += double(v);
      std::ostringstream s;
      for (size_t i = 0; i < st.faceOrders.size(); ++i)
        s << (i ? "/" : "") << Fmt(f > 0 ? 100.0 * st.faceOrders[i] / f : 0, 1);
      C["FACE order 0/1/2/>2 %"] = s.str();
    }
    uint64_t density = 0;
    for (const auto& a : mesh.pointData.arrays)
      if (Lower(a.name) == "density")
        density = ArraySectionBytes(st, "point:", a.name);
    C["geometry bytes/vertex"] = Fmt(st.geometryBytes / P, 3);
    C["density bytes/vertex"] = density ? Fmt(density / P, 3) : "-";
    C["geometry+density B/vertex"] = density ? Fmt((st.geometryBytes + density) / P, 3) : "-";
    C["attribute bytes"] = Count(double(st.pointDataBytes + st.cellDataBytes));
    C["other bytes"] = Count(double(st.otherBytes));
    C[".gtn total, no order"] = Count(double(gtn.size()));
    C["order bytes"] = Count(double(stOrder.orderBytes));
    C[".gtn total, order kept"] = Count(double(gtnOrder.size()));
    C["encode s, no order"] = Fmt(encode, 3);
    C["encode s, order kept"] = Fmt(encodeOrder, 3);
    if (st.totalBytes != gtn.size())
    {
      std::cerr << in.Name << ": EncodeStats.totalBytes " << st.totalBytes << " != " << gtn.size()
                << "\n";
      ++problems;
    }
    const ChildResult full = Measure(self, "gtn-full", gtnPath, repeat);
    const ChildResult stream = Measure(self, "gtn-stream", gtnPath, repeat);
    const ChildResult vtkRead = Measure(self, "gtn-vtk", gtnOrderPath, repeat);
    for (const ChildResult* r : { &full, &stream, &vtkRead })
      if (!r->Ok)
      {
        std::cerr << in.Name << ": measurement failed: " << r->Error << "\n";
        ++problems;
      }
    C["decode s (full, memory)"] = Fmt(full.Seconds, 4);
    C["decode tets/s (full)"] = Rate(full.Tets, full.Seconds);
    C["decode s (stream only)"] = Fmt(stream.Seconds, 4);
    C["decode tets/s (stream)"] = Rate(stream.Tets, stream.Seconds);
    C["peak MiB, full decode"] = Fmt(full.PeakMiB, 1);
    C["peak MiB, stream decode"] = Fmt(stream.PeakMiB, 1);
    C["vtkGatunReader read s"] = Fmt(vtkRead.Seconds, 4);
    C["vtkGatunReader peak MiB"] = Fmt(vtkRead.PeakMiB, 1);
    // VTK XML for comparison
    std::map<std::string, double> vtuBytes, vtuRead;
    const std::pair<const char*, VTUCompressor> kinds[] = { { "raw", VTUCompressor::None },
      { "zlib", VTUCompressor::ZLib }, { "lz4", VTUCompressor::LZ4 },
      { "lzma", VTUCompressor::LZMA } };
    for (const auto& k : kinds)
    {
      const std::string path = temp + "/bench_" + in.Name + "." + k.first + ".vtu";
      double write = 1e300;
      for (int r = 0; r < (k.second == VTUCompressor::LZMA ? 1 : repeat); ++r)
      {
        const auto t0 = Clock::now();
        WriteVTU(in.Grid, path, k.second);
        write = std::min(write, Since(t0));
      }
      vtuBytes[k.first] = double(FileBytes(path));
      const std::string label = std::string(".vtu ") + k.first;
      C[label + " bytes"] = Count(vtuBytes[k.first]);
      if (k.second == VTUCompressor::None)
      {
        std::remove(path.c_str());
        continue;
      }
      const ChildResult r = Measure(self, "vtu", path, repeat);
      if (!r.Ok)
        ++problems;
      vtuRead[k.first] = r.Seconds;
      C[label + " write/read s"] = Fmt(write, 3) + " / " + Fmt(r.Seconds, 3);
      C[label + " read peak MiB"] = Fmt(r.PeakMiB, 1);
      std::remove(path.c_str());
    }
    const double g = double(gtn.size());
    C["gtn / lzma vtu"] = Fmt(g / vtuBytes["lzma"], 3);
    C["gtn / zlib vtu"] = Fmt(g / vtuBytes["zlib"], 3);
    C["gtn / lz4 vtu"] = Fmt(g / vtuBytes["lz4"], 3);
    C["gtn / raw vtu"] = Fmt(g / vtuBytes["raw"], 3);
    C["gtn(order) / lzma vtu"] = Fmt(double(gtnOrder.size()) / vtuBytes["lzma"], 3);
    C["vtu lzma read / gtn read"] =
      vtkRead.Seconds > 0 ? Fmt(vtuRead["lzma"] / vtkRead.Seconds, 2) + "x" : "-";
    std::remove(gtnPath.c_str());
    std::remove(gtnOrderPath.c_str());
    columns.push_back(col);
  }

  // print
  size_t w0 = 28, wc = 22;
  for (const auto& c : columns)
    wc = std::max(wc, c.Name.size() + 2);
  std::cout << "\nGatun benchmark (times: best of " << repeat
            << ", one thread; peak MiB: VmHWM of a fresh child process; baseline child "
            << Fmt(baseline.PeakMiB, 1) << " MiB)\n\n";
  std::cout << std::left << std::setw(int(w0)) << "";
  for (const auto& c : columns)
    std::cout << std::right << std::setw(int(wc)) << c.Name;
  std::cout << "   target / note\n";
  for (const auto& row : kRows)
  {
    std::cout << std::left << std::setw(int(w0)) << row[0];
    for (const auto& c : columns)
    {
      auto it = c.Cells.find(row[0]);
      std::cout << std::right << std::setw(int(wc)) << (it == c.Cells.end() ? "-" : it->second);
    }
    std::cout << "   " << row[1] << "\n";
  }
  std::cout << "\nbits/tet: 8 * bytes / tetrahedra; connectivity = boundary surface + tetrahedron "
               "commands (the paper's Table 2 'Total Cost'). Sizes are without the original order "
               "(as in the paper) unless the row says otherwise.\n";
  if (problems)
    std::cerr << problems << " measurement problem(s)\n";
  return problems ? 1 : 0;
}
