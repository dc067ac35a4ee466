// Round trips through encode/decode, compared bit for bit.
#include "ScalarKeys.h"
#include "TestMeshes.h"
#include "gatun/Gatun.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

using namespace gatun;
using namespace gatun::testing;

namespace {

std::vector<uint8_t> encodeOrDie(const Mesh& m, bool keepOrder, EncodeStats* stats = nullptr) {
  std::vector<uint8_t> bytes;
  EncoderOptions o;
  o.keepOriginalOrder = keepOrder;
  Status s = encode(m, o, bytes, stats);
  EXPECT_TRUE(s.isOk()) << s.message();
  return bytes;
}

void expectRoundTrip(const Mesh& m, bool keepOrder) {
  std::vector<uint8_t> bytes = encodeOrDie(m, keepOrder);
  Mesh out;
  Status s = decode(bytes.data(), bytes.size(), out);
  ASSERT_TRUE(s.isOk()) << s.message();
  if (keepOrder) {
    EXPECT_EQ(compareMeshes(m, out), "");
  } else {
    EXPECT_EQ(compareMeshes(canonical(m), canonical(out)), "");
  }
}

} // namespace

TEST(RoundTrip, LatticeFloat32) {
  Mesh m = latticeMesh(6, 5, 4, false);
  expectRoundTrip(m, true);
  expectRoundTrip(m, false);
}

TEST(RoundTrip, LatticeFloat64) {
  Mesh m = latticeMesh(5, 7, 3, true);
  expectRoundTrip(m, true);
  expectRoundTrip(m, false);
}

// FORMAT.md §8: a prediction is converted to the array's type with NaN -> +0, floats included:
// the bits of a NaN computed in double are not the same in every build (a signalling NaN may or
// may not be quieted), and a decoder built otherwise than the encoder must predict the same.
TEST(ScalarKeys, NaNPredictionIsPositiveZero) {
  const uint32_t signalling = 0x7f800001u;
  float s;
  std::memcpy(&s, &signalling, 4);
  for (double x : {std::nan(""), -std::nan(""), double(s)}) {
    const float f = KeyTraits<float>::fromDouble(x);
    const double d = KeyTraits<double>::fromDouble(x);
    uint32_t fb;
    uint64_t db;
    std::memcpy(&fb, &f, 4);
    std::memcpy(&db, &d, 8);
    EXPECT_EQ(fb, 0u);
    EXPECT_EQ(db, 0u);
    EXPECT_EQ(KeyTraits<int32_t>::fromDouble(x), 0);
  }
  // Everything else as before: round to nearest, overflow to infinity, -0 kept.
  EXPECT_EQ(KeyTraits<float>::fromDouble(1e300), INFINITY);
  EXPECT_TRUE(std::signbit(KeyTraits<float>::fromDouble(-0.0)));
  EXPECT_EQ(KeyTraits<float>::fromDouble(0.1), 0.1f);
}

TEST(RoundTrip, EveryArrayKind) {
  Mesh m = latticeMesh(5, 4, 4, false);
  addAllArrayKinds(m);
  expectRoundTrip(m, true);
  expectRoundTrip(m, false);
}

TEST(RoundTrip, ShuffledOrderIsRestored) {
  Mesh m = latticeMesh(6, 6, 5, false);
  addAllArrayKinds(m);
  shuffleOrder(m);
  expectRoundTrip(m, true);
  expectRoundTrip(m, false);
}

TEST(RoundTrip, EmptyAndSingle) {
  expectRoundTrip(emptyMesh(), true);
  expectRoundTrip(emptyMesh(), false);
  expectRoundTrip(singleTet(), true);
  expectRoundTrip(singleTet(), false);
}

TEST(RoundTrip, PointsOnly) {
  Mesh m = latticeMesh(3, 3, 3, false);
  m.tets.clear();
  expectRoundTrip(m, true);
  expectRoundTrip(m, false);
}

TEST(RoundTrip, DisconnectedComponents) {
  Mesh m = latticeMesh(4, 4, 3, false);
  Mesh b = latticeMesh(3, 5, 4, false, 7);
  append(m, b);
  append(m, singleTet());
  m.pointData.arrays.clear();
  m.pointData.active.fill(-1);
  expectRoundTrip(m, true);
  expectRoundTrip(m, false);
}

TEST(RoundTrip, InnerCavity) {
  // A 5x5x5 lattice of cells with the central cell's 5 tetrahedra removed: two boundary shells.
  Mesh m = latticeMesh(6, 6, 6, false);
  std::vector<uint32_t> kept;
  const int n = 5;
  for (size_t c = 0; c < m.tetCount(); ++c) {
    size_t cell = c / 5;
    int i = int(cell % n), j = int((cell / n) % n), k = int(cell / (n * n));
    if (i == 2 && j == 2 && k == 2) continue;
    kept.insert(kept.end(), &m.tets[4 * c], &m.tets[4 * c] + 4);
  }
  m.tets = kept;
  expectRoundTrip(m, true);
  expectRoundTrip(m, false);
}

TEST(RoundTrip, NonManifoldEdgeAndVertex) {
  // Two tetrahedra sharing only an edge, two sharing only a vertex.
  Mesh m;
  m.points.type = ScalarType::Float64;
  m.points.components = 3;
  const double p[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 1, 1, 1, 2, 1, 1, 1, 2, 1};
  m.points.bytes.assign(reinterpret_cast<const uint8_t*>(p), reinterpret_cast<const uint8_t*>(p) + sizeof p);
  m.tets = {0, 1, 2, 3, 0, 1, 4, 5, 3, 6, 7, 8};
  expectRoundTrip(m, true);
  expectRoundTrip(m, false);
}

TEST(RoundTrip, DegenerateInvertedDuplicate) {
  Mesh m = latticeMesh(4, 4, 4, false);
  const uint32_t extra[] = {
      0, 1, 2, 3,     // coplanar points (zero volume)
      5, 5, 6, 7,     // repeated vertex
      9, 9, 9, 9,     // one point four times
      1, 0, 2, 16,    // inverted copy of a lattice tetrahedron's vertices
  };
  m.tets.insert(m.tets.end(), m.tets.begin(), m.tets.begin() + 8); // duplicate tetrahedra
  m.tets.insert(m.tets.end(), std::begin(extra), std::end(extra));
  // Duplicate points: copy point 0 as a new point and use it.
  const size_t pb = 12;
  m.points.bytes.insert(m.points.bytes.end(), m.points.bytes.begin(), m.points.bytes.begin() + pb);
  m.pointData.arrays[0].bytes.insert(m.pointData.arrays[0].bytes.end(), m.pointData.arrays[0].bytes.begin(),
                                     m.pointData.arrays[0].bytes.begin() + 4);
  uint32_t dup = uint32_t(m.pointCount() - 1);
  const uint32_t usesDup[] = {dup, 1, 2, 17};
  m.tets.insert(m.tets.end(), std::begin(usesDup), std::end(usesDup));
  expectRoundTrip(m, true);
}

TEST(Stream, AdjacencyIsConsistent) {
  Mesh m = latticeMesh(7, 6, 5, false);
  std::vector<uint8_t> bytes = encodeOrDie(m, true);
  TetStream s;
  ASSERT_TRUE(s.open(bytes.data(), bytes.size()).isOk());
  const size_t nb = s.boundaryFaces().size() / 3;
  std::vector<int> boundarySeen(nb, 0);
  std::vector<std::array<FaceLink, 4>> links;
  std::vector<std::array<uint32_t, 4>> verts;
  size_t laterFaces = 0, earlierFaces = 0;
  StreamTet t;
  while (s.next(t)) {
    ASSERT_EQ(t.index, links.size());
    std::array<FaceLink, 4> l;
    std::array<uint32_t, 4> v;
    for (int k = 0; k < 4; ++k) {
      l[k] = t.face[k];
      v[k] = t.v[k];
      ASSERT_LT(t.v[k], s.vertexCount());
      if (t.face[k].kind == FaceKind::Boundary) {
        ASSERT_LT(t.face[k].id, nb);
        ++boundarySeen[t.face[k].id];
      } else if (t.face[k].kind == FaceKind::Earlier) {
        ASSERT_LT(t.face[k].id, t.index);
        ++earlierFaces;
        // The earlier tetrahedron shares exactly these three vertices.
        std::array<uint32_t, 3> mine;
        int n = 0;
        for (int j = 0; j < 4; ++j)
          if (j != k) mine[n++] = t.v[j];
        const auto& other = verts[t.face[k].id];
        for (uint32_t w : mine) EXPECT_NE(std::find(other.begin(), other.end(), w), other.end());
      } else {
        EXPECT_EQ(t.face[k].kind, FaceKind::Later);
        ++laterFaces;
      }
    }
    links.push_back(l);
    verts.push_back(v);
  }
  ASSERT_TRUE(s.status().isOk()) << s.status().message();
  EXPECT_TRUE(s.finished());
  EXPECT_EQ(links.size(), m.tetCount());
  for (int c : boundarySeen) EXPECT_EQ(c, 1);
  EXPECT_EQ(laterFaces, earlierFaces); // every interior face: once Later, once Earlier
  EXPECT_GT(s.peakWorkingSetBytes(), 0u);
  EXPECT_LT(s.peakCutBorderFaces(), m.tetCount());
}

TEST(Stream, WithoutVertexOrderTheSameTetrahedra) {
  // vertexOrder = false skips the section of the tetrahedra's vertex orders: the same
  // tetrahedra in the same order, each with the same vertices and, opposite each vertex, the
  // same face link; only the order of the four may differ. With and without the original order.
  const Mesh m = latticeMesh(6, 5, 4, false);
  for (bool keepOrder : {true, false}) {
    SCOPED_TRACE(keepOrder ? "order kept" : "order not kept");
    std::vector<uint8_t> bytes = encodeOrDie(m, keepOrder);
    StreamOptions ordered, any;
    ordered.pointArrays = any.pointArrays = {"Density"};
    any.vertexOrder = false;
    TetStream a, b;
    ASSERT_TRUE(a.open(bytes.data(), bytes.size(), ordered).isOk());
    ASSERT_TRUE(b.open(bytes.data(), bytes.size(), any).isOk());
    StreamTet ta, tb;
    size_t n = 0, reordered = 0;
    while (a.next(ta)) {
      ASSERT_TRUE(b.next(tb));
      ASSERT_EQ(ta.index, tb.index);
      bool same = true;
      for (int k = 0; k < 4; ++k) {
        const int j = int(std::find(tb.v, tb.v + 4, ta.v[k]) - tb.v);
        ASSERT_LT(j, 4) << "tetrahedron " << ta.index << " lost a vertex";
        EXPECT_EQ(tb.face[j].kind, ta.face[k].kind);
        EXPECT_EQ(tb.face[j].id, ta.face[k].id);
        EXPECT_EQ(tb.face[j].slot, ta.face[k].slot);
        EXPECT_EQ(b.pointValue(0, tb.v[j], 0), a.pointValue(0, ta.v[k], 0));
        same = same && j == k;
      }
      reordered += same ? 0 : 1;
      ++n;
    }
    EXPECT_FALSE(b.next(tb));
    ASSERT_TRUE(a.status().isOk() && b.status().isOk()) << b.status().message();
    EXPECT_EQ(n, m.tetCount());
    EXPECT_GT(reordered, 0u); // the option did skip something
  }
}

TEST(Stream, SelectedArraysMatchMesh) {
  // Without the order the decoded mesh is in stream order (points by first appearance, cells
  // as emitted), so the stream must hand out exactly its tetrahedra, positions and values.
  Mesh m = latticeMesh(5, 5, 5, false);
  addAllArrayKinds(m);
  std::vector<uint8_t> bytes = encodeOrDie(m, false);
  Mesh full;
  ASSERT_TRUE(decode(bytes.data(), bytes.size(), full).isOk());
  auto arrayNamed = [](const AttributeSet& set, const std::string& name) -> const DataArray* {
    for (const DataArray& a : set.arrays)
      if (a.name == name) return &a;
    return nullptr;
  };
  const DataArray* dens = arrayNamed(full.pointData, "Density");
  const DataArray* cell = arrayNamed(full.cellData, "c_float64_1");
  ASSERT_TRUE(dens && cell);
  ASSERT_EQ(dens->type, ScalarType::Float32);
  ASSERT_EQ(cell->type, ScalarType::Float64);
  TetStream s;
  StreamOptions so;
  so.pointArrays = {"Density"};
  so.cellArrays = {"c_float64_1"};
  ASSERT_TRUE(s.open(bytes.data(), bytes.size(), so).isOk());
  auto same = [](double a, double b) { return (std::isnan(a) && std::isnan(b)) || std::memcmp(&a, &b, sizeof a) == 0; };
  StreamTet t;
  size_t n = 0, mismatches = 0;
  while (s.next(t)) {
    ASSERT_LT(n, full.tetCount());
    for (int k = 0; k < 4; ++k) {
      const uint32_t v = t.v[k];
      ASSERT_EQ(v, full.tets[4 * n + size_t(k)]) << "tetrahedron " << n;
      double p[3];
      s.position(v, p);
      for (int c = 0; c < 3; ++c) mismatches += same(p[c], double(full.points.data<float>()[3 * v + size_t(c)])) ? 0 : 1;
      mismatches += same(s.pointValue(0, v), double(dens->data<float>()[v])) ? 0 : 1;
    }
    mismatches += same(s.cellValue(0), cell->data<double>()[n]) ? 0 : 1;
    ++n;
  }
  ASSERT_TRUE(s.status().isOk()) << s.status().message();
  EXPECT_EQ(n, m.tetCount());
  EXPECT_EQ(mismatches, 0u);
}

TEST(Stats, ReportsSizesAndCommands) {
  Mesh m = latticeMesh(10, 10, 10, false);
  EncodeStats st;
  std::vector<uint8_t> bytes = encodeOrDie(m, true, &st);
  EXPECT_EQ(st.totalBytes, bytes.size());
  EXPECT_EQ(st.tets, m.tetCount());
  uint64_t cmds = 0;
  for (auto c : st.commands) cmds += c;
  EXPECT_EQ(cmds, m.tetCount());
  EXPECT_GT(st.connectivityBytes, 0u);
  EXPECT_EQ(st.boundaryBytes + st.connectivityBytes + st.geometryBytes + st.pointDataBytes + st.cellDataBytes +
                st.orderBytes + st.otherBytes,
            st.totalBytes);
}
