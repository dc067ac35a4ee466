// Corrupted .gtn input must give an error, never a crash, a hang or a huge allocation.
//
//   TestGatunCorruption --mesh NAME --temp DIR [--no-order] [--positions N] [--spread M]
//
// The mesh is written with vtkGatunWriter; then, on that file's bytes:
//   truncation  every prefix (all of them for small files, else the first 256, every section
//               boundary +-2 and M more spread evenly): gatun::decode must fail, TetStream must not
//               finish successfully, readInfo must not crash;
//   byte flips  xor 0xFF at the same offsets (xor 0x01 at a sparser set): decode must fail (every
//               byte is covered by a CRC-32);
//   huge values u32/u64 values such as 2^32-1, 2^40, 2^63, 2^64-1 written over the header's
//               section count, every field of every section-table entry and the first N bytes of
//               every section, with the CRCs recomputed so that the decoder's own validation is
//               what is tested: no crash, no hang, no huge allocation (the address space is
//               capped), and a decode that reports success must give a well-formed mesh;
//   VTK reader  a sample of each kind as files: vtkGatunReader reports an error;
// and no single decode may take longer than 5 s.
//
// The container layout (header, 32-byte section entries, CRC-32/IEEE) is the one in
// vtkGatun/core/src/Container.cpp (FORMAT.md section 2); the test parses it on its own and
// first checks that its CRC agrees with the file's.
#include "GatunTestDriverUtilities.h"
#include "GatunTestUtilities.h"
#include "MeshGenerators.h"

#include "gatun/Gatun.h"

#include <vtkGatunReader.h>
#include <vtkNew.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <sys/resource.h>
#include <vector>

using namespace gatuntest;
using Bytes = std::vector<uint8_t>;

namespace
{
int failures = 0;
int reported = 0;
double slowest = 0;
std::string slowestWhat;
long long decodes = 0;

void Fail(const std::string& what)
{
  ++failures;
  if (++reported <= 40)
  {
    std::cerr << "FAIL: " << what << "\n";
  }
}

uint32_t Crc32(const uint8_t* p, size_t n)
{
  static uint32_t table[256];
  static bool ready = false;
  if (!ready)
  {
    for (uint32_t i = 0; i < 256; ++i)
    {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k)
        c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      table[i] = c;
    }
    ready = true;
  }
  uint32_t c = 0xFFFFFFFFu;
  while (n--)
    c = table[(c ^ *p++) & 0xFF] ^ (c >> 8);
  return ~c;
}

uint64_t Get(const Bytes& b, size_t at, int width)
{
  uint64_t v = 0;
  for (int i = 0; i < width; ++i)
    v |= uint64_t(b[at + i]) << (8 * i);
  return v;
}

void Put(Bytes& b, size_t at, int width, uint64_t v)
{
  for (int i = 0; i < width; ++i)
    b[at + i] = uint8_t(v >> (8 * i));
}

constexpr size_t kHeader = 24, kEntry = 32;

struct SectionInfo
{
  int Kind, Method;
  uint64_t Offset, Size;
  size_t Entry; // byte offset of its table entry
};

bool ParseSections(const Bytes& b, std::vector<SectionInfo>& out, std::string& why)
{
  if (b.size() < kHeader)
  {
    why = "shorter than the header";
    return false;
  }
  const uint32_t count = uint32_t(Get(b, 12, 4));
  if (kHeader + uint64_t(count) * kEntry > b.size())
  {
    why = "table larger than the file";
    return false;
  }
  for (uint32_t i = 0; i < count; ++i)
  {
    const size_t e = kHeader + i * kEntry;
    out.push_back({ b[e], b[e + 1], Get(b, e + 8, 8), Get(b, e + 16, 8), e });
  }
  return true;
}

/// Recompute every CRC (sections, then the header's) after a patch.
void FixCrcs(Bytes& b)
{
  std::vector<SectionInfo> s;
  std::string why;
  const uint32_t count = uint32_t(Get(b, 12, 4));
  if (kHeader + uint64_t(count) * kEntry > b.size())
    return; // the patch made the table itself implausible; nothing sensible to fix
  ParseSections(b, s, why);
  for (const auto& x : s)
  {
    if (x.Offset <= b.size() && x.Size <= b.size() - x.Offset)
      Put(b, x.Entry + 24, 4, Crc32(b.data() + x.Offset, size_t(x.Size)));
  }
  const size_t tableEnd = kHeader + size_t(count) * kEntry;
  Put(b, 20, 4, 0);
  Put(b, 20, 4, Crc32(b.data(), tableEnd));
}

/// A decode that says it succeeded must hand out a mesh that is safe to use.
std::string WellFormed(const gatun::Mesh& m)
{
  const uint64_t n = m.pointCount();
  if (m.points.components != 3)
    return "points do not have 3 components";
  if (m.points.bytes.size() != n * 3 * gatun::scalarSize(m.points.type))
    return "point bytes do not match the point count";
  for (uint32_t v : m.tets)
    if (v >= n)
      return "a tetrahedron names point " + std::to_string(v) + " of " + std::to_string(n);
  for (const auto& a : m.pointData.arrays)
    if (a.type != gatun::ScalarType::String && a.tupleCount() != n)
      return "point array '" + a.name + "' has the wrong length";
  for (const auto& a : m.cellData.arrays)
    if (a.type != gatun::ScalarType::String && a.tupleCount() != m.tetCount())
      return "cell array '" + a.name + "' has the wrong length";
  return "";
}

enum class Expect
{
  Failure,   // the input is certainly invalid
  NoHarm     // the input may happen to be valid: success is allowed if the mesh is well formed
};

void Probe(const Bytes& b, const std::string& what, Expect expect, uint64_t tets)
{
  ++decodes;
  const auto t0 = std::chrono::steady_clock::now();
  {
    gatun::FileInfo info;
    (void)gatun::readInfo(b.data(), b.size(), info);
  }
  gatun::Mesh mesh;
  const gatun::Status st = gatun::decode(b.data(), b.size(), mesh);
  if (st.isOk())
  {
    if (expect == Expect::Failure)
      Fail(what + ": decode reported success");
    const std::string wf = WellFormed(mesh);
    if (!wf.empty())
      Fail(what + ": decode succeeded with a malformed mesh: " + wf);
  }
  else if (st.message().empty())
  {
    Fail(what + ": error without a message");
  }
  {
    gatun::TetStream stream;
    uint64_t n = 0;
    if (stream.open(b.data(), b.size()))
    {
      gatun::StreamTet t;
      const uint64_t cap = std::max<uint64_t>(tets, stream.info().tets) + 16;
      while (stream.next(t))
      {
        for (uint32_t v : t.v)
          if (v >= stream.vertexCount())
          {
            Fail(what + ": stream tetrahedron names a vertex not yet decoded");
            break;
          }
        if (++n > cap)
        {
          Fail(what + ": stream gives more tetrahedra than the file declares");
          break;
        }
      }
      if (expect == Expect::Failure && stream.finished() && stream.status().isOk())
        Fail(what + ": stream finished without an error");
    }
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (s > slowest)
  {
    slowest = s;
    slowestWhat = what;
  }
  if (s > 5.0)
    Fail(what + ": took " + std::to_string(s) + " s");
}

std::vector<size_t> Offsets(size_t size, const std::vector<SectionInfo>& sections, size_t spread)
{
  std::set<size_t> o;
  if (size <= 4096)
  {
    for (size_t i = 0; i < size; ++i)
      o.insert(i);
  }
  else
  {
    for (size_t i = 0; i < 256; ++i)
      o.insert(i);
    for (const auto& s : sections)
      for (long d = -2; d <= 2; ++d)
      {
        const long p = long(s.Offset) + d;
        if (p >= 0 && size_t(p) < size)
          o.insert(size_t(p));
        const long q = long(s.Offset + s.Size) + d;
        if (q >= 0 && size_t(q) < size)
          o.insert(size_t(q));
      }
    for (size_t k = 0; k < spread; ++k)
      o.insert(size_t((size - 1) * double(k) / double(spread - 1)));
  }
  return std::vector<size_t>(o.begin(), o.end());
}

std::string KindName(int k)
{
  static const char* names[] = { "?", "meta", "surface", "tets", "geometry", "point-array",
    "cell-array", "field-data", "point-order", "cell-order", "tet-vertex-order" };
  return k >= 1 && k <= 10 ? names[k] : "kind" + std::to_string(k);
}

bool ReaderReportsError(const Bytes& b, const std::string& path, std::string& messages)
{
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
  }
  OutputCapture capture;
  vtkNew<vtkGatunReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  messages = capture.Errors();
  return !messages.empty() || reader->GetErrorCode() != 0;
}
} // namespace

int main(int argc, char* argv[])
{
  std::string name, temp = ".";
  bool keepOrder = true;
  size_t positions = 64, spread = 1500;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--mesh" && i + 1 < argc)
      name = argv[++i];
    else if (a == "--temp" && i + 1 < argc)
      temp = argv[++i];
    else if (a == "--no-order")
      keepOrder = false;
    else if (a == "--positions" && i + 1 < argc)
      positions = std::stoul(argv[++i]);
    else if (a == "--spread" && i + 1 < argc)
      spread = std::stoul(argv[++i]);
    else
    {
      std::cerr << "unknown argument " << a << "\n";
      return 2;
    }
  }
  // A decoder that trusts a count and allocates for it runs out of address space here (and
  // std::bad_alloc escaping the codec is a crash) instead of taking the machine down. Not under
  // AddressSanitizer, whose shadow memory alone is far larger than the limit: it reports an
  // allocation beyond the machine's memory itself.
#if !defined(__SANITIZE_ADDRESS__)
  struct rlimit lim;
  lim.rlim_cur = lim.rlim_max = rlim_t(6) << 30;
  setrlimit(RLIMIT_AS, &lim);
#endif

  std::string error;
  vtkSmartPointer<vtkUnstructuredGrid> grid = MakeMesh(name, temp, &error);
  if (!grid)
  {
    std::cerr << "FAIL: " << error << "\n";
    return 1;
  }
  const std::string gtn = temp + "/" + name + (keepOrder ? "" : ".noorder") + ".corrupt-src.gtn";
  WriteOptions wo;
  wo.KeepOriginalOrder = keepOrder;
  const WriteResult wr = WriteGatun(grid, gtn, wo);
  if (!wr.Ok)
  {
    std::cerr << "FAIL: write: " << wr.Messages << "\n";
    return 1;
  }
  Bytes good;
  {
    std::ifstream in(gtn, std::ios::binary);
    good.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const uint64_t tets = uint64_t(grid->GetNumberOfCells());
  {
    gatun::Mesh m;
    const gatun::Status st = gatun::decode(good.data(), good.size(), m);
    if (!st.isOk() || m.tetCount() != tets)
    {
      std::cerr << "FAIL: the uncorrupted file does not decode: " << st.message() << "\n";
      return 1;
    }
  }
  std::vector<SectionInfo> sections;
  if (!ParseSections(good, sections, error))
  {
    std::cerr << "FAIL: cannot parse the container: " << error << "\n";
    return 1;
  }
  {
    Bytes copy = good;
    FixCrcs(copy);
    if (copy != good)
    {
      std::cerr << "FAIL: this test's CRC-32 disagrees with the file's (the layout changed?)\n";
      return 1;
    }
  }
  std::cout << name << ": " << good.size() << " bytes, " << sections.size() << " sections:";
  for (const auto& s : sections)
    std::cout << " " << KindName(s.Kind) << "@" << s.Offset << "+" << s.Size;
  std::cout << "\n";

  const std::vector<size_t> offsets = Offsets(good.size(), sections, spread);
  // 1. truncation
  for (size_t n : offsets)
  {
    Bytes b(good.begin(), good.begin() + long(n));
    Probe(b, "truncated to " + std::to_string(n) + " bytes", Expect::Failure, tets);
  }
  const int afterTruncation = failures;
  // 2. flips
  for (size_t i = 0; i < offsets.size(); ++i)
  {
    Bytes b = good;
    b[offsets[i]] ^= 0xFF;
    Probe(b, "byte " + std::to_string(offsets[i]) + " xor 0xFF", Expect::Failure, tets);
    if (i % 7 == 0)
    {
      Bytes c = good;
      c[offsets[i]] ^= 0x01;
      Probe(c, "byte " + std::to_string(offsets[i]) + " xor 0x01", Expect::Failure, tets);
    }
  }
  const int afterFlips = failures;
  // 3. huge values, CRCs fixed
  const uint64_t huge32[] = { 0xFFFFFFFFull, 0x7FFFFFFFull, 0x80000000ull, 0x00010000ull,
    0xFFFFFFFEull };
  const uint64_t huge64[] = { ~0ull, 1ull << 63, 1ull << 62, 1ull << 40, 1ull << 32,
    0xFFFFFFFFull };
  auto patched = [&](size_t at, int width, uint64_t v, const std::string& what) {
    if (at + width > good.size())
      return;
    Bytes b = good;
    Put(b, at, width, v);
    if (b == good)
      return;
    FixCrcs(b);
    std::ostringstream w;
    w << what << " = 0x" << std::hex << v << " (CRCs fixed)";
    Probe(b, w.str(), Expect::NoHarm, tets);
  };
  for (uint64_t v : huge32)
    patched(12, 4, v, "section count");
  patched(12, 4, 0, "section count");
  patched(12, 4, sections.size() + 1, "section count");
  for (size_t i = 0; i < sections.size(); ++i)
  {
    const size_t e = sections[i].Entry;
    const std::string s = "section " + std::to_string(i) + " (" + KindName(sections[i].Kind) + ")";
    for (uint64_t v : { 0ull, 11ull, 255ull })
      patched(e, 1, v, s + " kind");
    for (uint64_t v : { 6ull, 255ull })
      patched(e + 1, 1, v, s + " method");
    for (uint64_t v : huge32)
      patched(e + 4, 4, v, s + " array index");
    for (uint64_t v : huge64)
    {
      patched(e + 8, 8, v, s + " offset");
      patched(e + 16, 8, v, s + " size");
    }
    patched(e + 16, 8, sections[i].Size + 1, s + " size");
    if (sections[i].Size > 0)
      patched(e + 16, 8, sections[i].Size - 1, s + " size");
    const size_t limit = std::min<uint64_t>(sections[i].Size, positions);
    for (size_t p = 0; p < limit; ++p)
    {
      const size_t at = size_t(sections[i].Offset) + p;
      const std::string where = s + " byte " + std::to_string(p);
      for (uint64_t v : huge32)
        patched(at, 4, v, where + " u32");
      for (uint64_t v : huge64)
        patched(at, 8, v, where + " u64");
    }
  }
  const int afterHuge = failures;
  // 4. the VTK reader on a sample, as files
  int readerCases = 0;
  const std::string bad = temp + "/" + name + ".corrupt.gtn";
  auto readerCheck = [&](const Bytes& b, const std::string& what) {
    std::string messages;
    ++readerCases;
    if (!ReaderReportsError(b, bad, messages))
      Fail("vtkGatunReader, " + what + ": no error reported");
    else if (messages.find(bad) == std::string::npos)
      Fail("vtkGatunReader, " + what + ": the error does not name the file: " + messages);
  };
  for (size_t k = 0; k < 24; ++k)
  {
    const size_t n = size_t((good.size() - 1) * double(k) / 23.0);
    readerCheck(Bytes(good.begin(), good.begin() + long(n)), "truncated to " + std::to_string(n));
    Bytes b = good;
    b[n] ^= 0x5A;
    readerCheck(b, "byte " + std::to_string(n) + " xor 0x5A");
  }
  readerCheck(Bytes(), "empty file");
  std::remove(bad.c_str());

  std::cout << decodes << " corrupted inputs decoded; slowest " << slowest << " s (" << slowestWhat
            << "); " << readerCases << " through vtkGatunReader\n";
  std::cout << "failures: truncation " << afterTruncation << ", flips " << afterFlips - afterTruncation
            << ", huge values " << afterHuge - afterFlips << ", reader " << failures - afterHuge
            << "\n";
  if (failures)
  {
    std::cerr << failures << " failure(s)" << (failures > 40 ? " (first 40 shown)" : "") << "\n";
    return 1;
  }
  std::remove(gtn.c_str());
  std::cout << "PASS\n";
  return 0;
}
