// libFuzzer target for the lossless promise: the input is read as a small mesh and encoder
// options, and whatever encodes must decode to the same bits. DecodeFuzzer.cpp throws arbitrary
// bytes at the decoder; this one only makes valid files, so it explores what the encoder and
// decoder must agree on: predictions from NaNs of every kind, infinities, denormals and -0,
// every array type and width (field data's strings too), degenerate, inverted, duplicated and
// non-manifold tetrahedra, raw ones, unused points, several pieces. A difference traps (the
// input is then a reproducer). Found at once: NaN coordinates in a file of several pieces
// (PiecesTest NonFiniteCoordinatesRoundTrip).
#include "../test/TestMeshes.h"
#include "gatun/Gatun.h"

#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

namespace {

using gatun::DataArray;
using gatun::Mesh;
using gatun::ScalarType;

[[noreturn]] void fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "round trip: %s: %s\n", what, detail.c_str());
  __builtin_trap();
}

/// Raw bytes from the input, zeros once it runs out (so short inputs still make whole arrays).
std::vector<uint8_t> takeBytes(FuzzedDataProvider& in, size_t n) {
  std::vector<uint8_t> b = in.ConsumeBytes<uint8_t>(n);
  b.resize(n, 0);
  return b;
}

/// Coordinates: raw bit patterns, or a jittered lattice (sane geometry, so the peeling has
/// neighbours to find) whose low bits come from the input.
void makePoints(FuzzedDataProvider& in, Mesh& m, uint32_t points, bool doubles, bool raw) {
  m.points.name = "Points";
  m.points.type = doubles ? ScalarType::Float64 : ScalarType::Float32;
  m.points.components = 3;
  if (raw) {
    m.points.bytes = takeBytes(in, size_t(points) * 3 * scalarSize(m.points.type));
    return;
  }
  for (uint32_t p = 0; p < points; ++p)
    for (int k = 0; k < 3; ++k) {
      const double base = double((p >> (2 * k)) & 3) + double(in.ConsumeIntegralInRange<int>(-8, 8)) / 64.0;
      if (doubles) {
        const uint8_t* b = reinterpret_cast<const uint8_t*>(&base);
        m.points.bytes.insert(m.points.bytes.end(), b, b + 8);
      } else {
        const float f = float(base);
        const uint8_t* b = reinterpret_cast<const uint8_t*>(&f);
        m.points.bytes.insert(m.points.bytes.end(), b, b + 4);
      }
    }
}

/// Tetrahedra: a soup of arbitrary indices (mostly raw, non-manifold), or the cells of a small
/// lattice split in five (a manifold mesh the peeling walks), a subset of them, some inverted,
/// in an order of the input's choosing.
void makeTets(FuzzedDataProvider& in, Mesh& m, uint32_t points, bool soup) {
  if (soup) {
    const int n = in.ConsumeIntegralInRange<int>(0, 48);
    for (int t = 0; t < 4 * n; ++t) m.tets.push_back(in.ConsumeIntegralInRange<uint32_t>(0, points - 1));
    return;
  }
  // Points p = i + 4 j + 16 k of a 4 x 4 x 4 lattice (makePoints), as far as there are points.
  static const int split[2][5][4] = {{{0, 1, 3, 4}, {1, 2, 3, 6}, {1, 4, 5, 6}, {3, 4, 6, 7}, {1, 3, 4, 6}},
                                     {{0, 1, 2, 5}, {0, 2, 3, 7}, {0, 4, 5, 7}, {2, 5, 6, 7}, {0, 2, 5, 7}}};
  std::vector<std::array<uint32_t, 4>> cells;
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) {
        auto id = [&](int a, int b, int c) { return uint32_t((i + a) + 4 * (j + b) + 16 * (k + c)); };
        const uint32_t c[8] = {id(0, 0, 0), id(1, 0, 0), id(1, 1, 0), id(0, 1, 0),
                               id(0, 0, 1), id(1, 0, 1), id(1, 1, 1), id(0, 1, 1)};
        if (c[6] >= points) continue;
        for (const auto& t : split[(i + j + k) & 1]) {
          const uint8_t choice = in.ConsumeIntegral<uint8_t>();
          if (choice & 1) continue; // left out
          std::array<uint32_t, 4> v{c[t[0]], c[t[1]], c[t[2]], c[t[3]]};
          if (choice & 2) std::swap(v[2], v[3]); // inverted
          if (choice & 4) std::rotate(v.begin(), v.begin() + 1, v.begin() + 3); // same orientation
          cells.push_back(v);
          if ((choice & 0xF0) == 0xF0) cells.push_back(v); // duplicated
        }
      }
  for (size_t t = cells.size(); t > 1; --t) std::swap(cells[t - 1], cells[in.ConsumeIntegralInRange<size_t>(0, t - 1)]);
  for (const auto& v : cells) m.tets.insert(m.tets.end(), v.begin(), v.end());
}

/// An array of `tuples` tuples of any numeric type and width, its values raw input bytes, or
/// (for float types) a pattern of NaNs, infinities, zeros of both signs and denormals beside
/// ordinary values, which is where predictions go wrong.
DataArray makeArray(FuzzedDataProvider& in, uint64_t tuples, int index) {
  DataArray a;
  a.type = ScalarType(in.ConsumeIntegralInRange<uint8_t>(1, 10));
  a.components = in.ConsumeIntegralInRange<uint32_t>(1, 9);
  a.hasName = in.ConsumeBool();
  a.name = a.hasName ? "a" + std::to_string(index) : "";
  a.typeHint = in.ConsumeIntegral<uint8_t>();
  if (in.ConsumeBool())
    for (uint32_t c = 0; c < a.components; ++c) a.componentNames.push_back("c" + std::to_string(c));
  const size_t n = size_t(tuples) * a.components, width = scalarSize(a.type);
  const bool special = (a.type == ScalarType::Float32 || a.type == ScalarType::Float64) && in.ConsumeBool();
  if (!special) {
    a.bytes = takeBytes(in, n * width);
    return a;
  }
  static const uint32_t f32[] = {0x7FC00000u, 0x7F800001u, 0xFFC00001u, 0x7FBFFFFFu, 0x7F800000u, 0xFF800000u,
                                 0x00000000u, 0x80000000u, 0x00000001u, 0x807FFFFFu, 0x3F800000u, 0x7F7FFFFFu};
  static const uint64_t f64[] = {0x7FF8000000000000ull, 0x7FF0000000000001ull, 0xFFF8000000000001ull,
                                 0x7FF7FFFFFFFFFFFFull, 0x7FF0000000000000ull, 0xFFF0000000000000ull, 0, 0x8000000000000000ull,
                                 1, 0x800FFFFFFFFFFFFFull, 0x3FF0000000000000ull, 0x7FEFFFFFFFFFFFFFull};
  for (size_t i = 0; i < n; ++i) {
    const uint8_t pick = in.ConsumeIntegral<uint8_t>();
    if (a.type == ScalarType::Float32) {
      const uint32_t v = pick < 12 * 16 ? f32[pick % 12] : in.ConsumeIntegral<uint32_t>();
      const uint8_t* b = reinterpret_cast<const uint8_t*>(&v);
      a.bytes.insert(a.bytes.end(), b, b + 4);
    } else {
      const uint64_t v = pick < 12 * 16 ? f64[pick % 12] : in.ConsumeIntegral<uint64_t>();
      const uint8_t* b = reinterpret_cast<const uint8_t*>(&v);
      a.bytes.insert(a.bytes.end(), b, b + 8);
    }
  }
  return a;
}

void makeAttributes(FuzzedDataProvider& in, gatun::AttributeSet& set, uint64_t tuples, int& index) {
  const int n = in.ConsumeIntegralInRange<int>(0, 3);
  for (int i = 0; i < n; ++i) set.arrays.push_back(makeArray(in, tuples, index++));
  for (int kind = 0; kind < 3 && n > 0; ++kind)
    if (in.ConsumeBool()) set.active[size_t(kind)] = in.ConsumeIntegralInRange<int32_t>(0, n - 1);
}

/// Without the order, points and cells come back in decode order: compared after sorting both
/// (TestMeshes canonical()), which is only a fair test where no two points and no two cells are
/// alike (otherwise equal meshes can sort differently).
bool canonicalIsUnique(const Mesh& c) {
  std::map<std::vector<uint8_t>, int> keys;
  for (size_t p = 0; p < c.pointCount(); ++p)
    if (++keys[gatun::testing::pointKey(c, p)] > 1) return false;
  for (size_t t = 1; t < c.tetCount(); ++t)
    if (std::equal(&c.tets[4 * t - 4], &c.tets[4 * t], &c.tets[4 * t])) return false;
  return true;
}

template <typename T> double read(const DataArray& a, size_t i) {
  T x;
  std::memcpy(&x, &a.bytes[i * sizeof(T)], sizeof(T));
  return double(x);
}

/// Value `i` of a numeric array as the stream hands it out (a double).
double valueAt(const DataArray& a, size_t i) {
  switch (a.type) {
    case ScalarType::Int8: return read<int8_t>(a, i);
    case ScalarType::UInt8: return read<uint8_t>(a, i);
    case ScalarType::Int16: return read<int16_t>(a, i);
    case ScalarType::UInt16: return read<uint16_t>(a, i);
    case ScalarType::Int32: return read<int32_t>(a, i);
    case ScalarType::UInt32: return read<uint32_t>(a, i);
    case ScalarType::Int64: return read<int64_t>(a, i);
    case ScalarType::UInt64: return read<uint64_t>(a, i);
    case ScalarType::Float32: return read<float>(a, i);
    case ScalarType::Float64: return read<double>(a, i);
    default: fail("stream", "an array of no numeric type");
  }
}

/// The same double, NaNs alike whatever their payload (float to double conversion may quiet them).
bool sameValue(double a, double b) { return (std::isnan(a) && std::isnan(b)) || std::memcmp(&a, &b, sizeof a) == 0; }

/// Every tetrahedron has four distinct vertices and no face belongs to more than two.
bool isManifold(const Mesh& m) {
  std::map<std::array<uint32_t, 3>, int> faces;
  for (size_t t = 0; t < m.tetCount(); ++t) {
    std::array<uint32_t, 4> v{m.tets[4 * t], m.tets[4 * t + 1], m.tets[4 * t + 2], m.tets[4 * t + 3]};
    std::sort(v.begin(), v.end());
    if (std::adjacent_find(v.begin(), v.end()) != v.end()) return false;
    for (int k = 0; k < 4; ++k) {
      std::array<uint32_t, 3> f;
      for (int j = 0, n = 0; j < 4; ++j)
        if (j != k) f[size_t(n++)] = v[size_t(j)];
      if (++faces[f] > 2) return false;
    }
  }
  return true;
}

/// A file without the order, in one piece, streamed (what the ray caster and ParaView's
/// streaming read): the stream's vertex ids and tetrahedra are the decoded mesh's points and
/// cells, so every streamed tetrahedron, position and selected value must be the decoded one,
/// and the face links consistent: boundary faces met once each, an Earlier face shared with an
/// earlier tetrahedron, as many Later faces as Earlier ones (in a manifold mesh).
void checkStream(const std::vector<uint8_t>& bytes, const Mesh& out) {
  gatun::StreamOptions so;
  std::vector<size_t> pointArrays, cellArrays; // indices in out, of the arrays streamed
  auto select = [](const gatun::AttributeSet& set, std::vector<std::string>& names, std::vector<size_t>& which) {
    for (size_t i = 0; i < set.arrays.size(); ++i) {
      const std::string& n = set.arrays[i].name;
      if (n.empty() || std::count(names.begin(), names.end(), n)) continue;
      names.push_back(n);
      which.push_back(i);
    }
  };
  select(out.pointData, so.pointArrays, pointArrays);
  select(out.cellData, so.cellArrays, cellArrays);
  gatun::TetStream stream;
  const gatun::Status opened = stream.open(bytes.data(), bytes.size(), so);
  if (!opened.isOk()) fail("a file the encoder wrote does not stream", opened.message());
  const size_t boundary = stream.boundaryFaces().size() / 3;
  std::vector<int> boundarySeen(boundary, 0);
  size_t earlier = 0, later = 0;
  gatun::StreamTet t;
  uint64_t n = 0;
  while (stream.next(t)) {
    if (t.index != n || n >= out.tetCount()) fail("stream", "tetrahedron index or count");
    for (int k = 0; k < 4; ++k) {
      const uint32_t v = t.v[k];
      if (v != out.tets[4 * n + size_t(k)] || v >= stream.vertexCount()) fail("stream", "a tetrahedron's vertex");
      double p[3];
      stream.position(v, p);
      for (int c = 0; c < 3; ++c)
        if (!sameValue(p[c], valueAt(out.points, 3 * size_t(v) + size_t(c)))) fail("stream", "a position");
      for (size_t w = 0; w < pointArrays.size(); ++w) {
        const DataArray& a = out.pointData.arrays[pointArrays[w]];
        for (uint32_t c = 0; c < a.components; ++c)
          if (!sameValue(stream.pointValue(w, v, c), valueAt(a, size_t(v) * a.components + c))) fail("stream", "a point value");
      }
      const gatun::FaceLink& f = t.face[k];
      if (f.kind == gatun::FaceKind::Boundary) {
        if (f.id >= boundary || ++boundarySeen[f.id] > 1) fail("stream", "a boundary face link");
      } else if (f.kind == gatun::FaceKind::Earlier) {
        ++earlier;
        if (f.id >= n) fail("stream", "an Earlier link to a later tetrahedron");
        for (int j = 0; j < 4; ++j) // the earlier one holds the face's three vertices
          if (j != k && !std::count(&out.tets[4 * f.id], &out.tets[4 * f.id + 4], t.v[j])) fail("stream", "an Earlier link");
      } else if (f.kind == gatun::FaceKind::Later) {
        ++later;
      }
    }
    for (size_t w = 0; w < cellArrays.size(); ++w) {
      const DataArray& a = out.cellData.arrays[cellArrays[w]];
      for (uint32_t c = 0; c < a.components; ++c)
        if (!sameValue(stream.cellValue(w, c), valueAt(a, size_t(n) * a.components + c))) fail("stream", "a cell value");
    }
    ++n;
  }
  if (!stream.status().isOk()) fail("the stream failed", stream.status().message());
  if (n != out.tetCount()) fail("stream", "fewer tetrahedra than decoded");
  // A face of three or more tetrahedra (duplicated ones, non-manifold input) is Later for more
  // than one of them; otherwise every Later face is named Earlier once.
  if (earlier > later || (earlier < later && isManifold(out))) fail("stream", "Earlier and Later faces unmatched");
  for (int seen : boundarySeen)
    if (seen != 1) fail("stream", "a boundary face not met");
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  gatun::EncoderOptions options;
  options.keepOriginalOrder = in.ConsumeBool();
  // Never the generic compressors (bytes shuffled, then zstd or lzma, kept where smaller):
  // lzma's set-up for every array took most of the time of the runs that had them, so the
  // fuzzer kept choosing those for their coverage and ran 20 inputs a second. They are a plain
  // byte round trip, tested by the unit tests; the predictive coder is what can go wrong.
  options.tryGenericCompressors = false;
  options.pieces = in.ConsumeIntegralInRange<uint32_t>(1, 4);
  options.threads = 1;
  const bool doubles = in.ConsumeBool(), rawPoints = in.ConsumeBool(), soup = in.ConsumeBool();
  const uint32_t points = in.ConsumeIntegralInRange<uint32_t>(1, 64);
  Mesh mesh;
  makePoints(in, mesh, points, doubles, rawPoints);
  makeTets(in, mesh, points, soup);
  int index = 0;
  makeAttributes(in, mesh.pointData, mesh.pointCount(), index);
  makeAttributes(in, mesh.cellData, mesh.tetCount(), index);
  // Field data: numeric arrays of any length, and strings (empty ones, NULs, any bytes).
  for (int f = in.ConsumeIntegralInRange<int>(0, 2); f > 0; --f) {
    const uint64_t tuples = in.ConsumeIntegralInRange<uint64_t>(0, 5);
    if (in.ConsumeBool()) {
      DataArray a;
      a.type = ScalarType::String;
      a.name = "f" + std::to_string(index++);
      for (uint64_t t = 0; t < tuples; ++t) {
        const std::vector<uint8_t> b = in.ConsumeBytes<uint8_t>(in.ConsumeIntegralInRange<size_t>(0, 40));
        a.strings.emplace_back(b.begin(), b.end());
      }
      mesh.fieldData.push_back(std::move(a));
    } else {
      mesh.fieldData.push_back(makeArray(in, tuples, index++));
    }
  }
  std::vector<uint8_t> bytes;
  const gatun::Status encoded = gatun::encode(mesh, options, bytes);
  if (!encoded.isOk()) return 0; // refused cleanly: not this target's business
  Mesh out;
  const gatun::Status decoded = gatun::decode(bytes.data(), bytes.size(), out);
  if (!decoded.isOk()) fail("a file the encoder wrote does not decode", decoded.message());
  if (options.keepOriginalOrder) {
    const std::string d = gatun::compareMeshes(mesh, out);
    if (!d.empty()) fail("differs", d);
    return 0;
  }
  if (out.pointCount() != mesh.pointCount() || out.tetCount() != mesh.tetCount())
    fail("differs", "point or cell count (without the order)");
  if (options.pieces == 1) checkStream(bytes, out);
  const Mesh a = gatun::testing::canonical(mesh), b = gatun::testing::canonical(out);
  if (canonicalIsUnique(a)) {
    const std::string d = gatun::compareMeshes(a, b);
    if (!d.empty()) fail("differs without the order", d);
  }
  return 0;
}
