// Multi-piece (version 2) files: lossless round trips for every piece count, piece subsets
// (the share of one rank), per-piece streams, visibility order, and hostile piece tables.
#include "Checksum.h"
#include "Container.h"
#include "PieceTable.h"
#include "PiecedFile.h"
#include "TestMeshes.h"
#include "gatun/Gatun.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <set>

using namespace gatun;
using namespace gatun::testing;

namespace {

std::vector<uint8_t> encodePieced(const Mesh& m, uint32_t pieces, bool keepOrder, unsigned threads = 2,
                                  bool generic = false) {
  std::vector<uint8_t> bytes;
  EncoderOptions o;
  o.tryGenericCompressors = generic; // keeps the tests fast (lzma per array per piece); one test turns it on
  o.keepOriginalOrder = keepOrder;
  o.pieces = pieces;
  o.threads = threads;
  Status s = encode(m, o, bytes);
  EXPECT_TRUE(s.isOk()) << s.message();
  return bytes;
}

/// Two components, a point no tetrahedron uses, every array kind, shuffled order.
Mesh hardMesh() {
  Mesh m = latticeMesh(7, 6, 5, false);
  append(m, latticeMesh(2, 2, 2, false, 9));
  const float lone[3] = {0.25f, -3.5f, 7.0f};
  const uint8_t* p = reinterpret_cast<const uint8_t*>(lone);
  m.points.bytes.insert(m.points.bytes.end(), p, p + sizeof(lone));
  for (DataArray& a : m.pointData.arrays) a.bytes.resize(a.bytes.size() + a.components * scalarSize(a.type), 0x5A);
  addAllArrayKinds(m);
  shuffleOrder(m);
  return m;
}

std::vector<uint32_t> allPieces(const FileInfo& info) {
  std::vector<uint32_t> all(info.pieceCount());
  for (uint32_t p = 0; p < all.size(); ++p) all[p] = p;
  return all;
}

FileInfo infoOf(const std::vector<uint8_t>& b) {
  FileInfo info;
  Status s = readInfo(b.data(), b.size(), info);
  EXPECT_TRUE(s.isOk()) << s.message();
  return info;
}

} // namespace

TEST(Pieces, RoundTripIsBitExactForEveryPieceCount) {
  const Mesh m = hardMesh();
  for (bool keep : {true, false})
    for (uint32_t n : {2u, 3u, 8u, 64u}) {
      SCOPED_TRACE("pieces " + std::to_string(n) + (keep ? " order kept" : " no order"));
      std::vector<uint8_t> b = encodePieced(m, n, keep, 2, n == 3);
      FileInfo info = infoOf(b);
      EXPECT_EQ(info.versionMajor, 2);
      EXPECT_EQ(info.pieceCount(), n);
      EXPECT_EQ(info.points, m.pointCount());
      EXPECT_EQ(info.tets, m.tetCount());
      Mesh out;
      Status s = decode(b.data(), b.size(), out);
      ASSERT_TRUE(s.isOk()) << s.message();
      if (keep) EXPECT_EQ(compareMeshes(m, out), "");
      else EXPECT_EQ(compareMeshes(canonical(m), canonical(out)), "");
    }
}

// Coordinates a bisection cannot order: NaN (quiet, signalling, negative) and infinite ones,
// in some tetrahedra or in all. The writer used to sort NaN centroids with a comparison that is
// not an ordering, and wrote NaN planes that its own reader refused ("the bisection tree is
// malformed"): the file was lost. Found by the round-trip fuzzer.
TEST(Pieces, NonFiniteCoordinatesRoundTrip) {
  const uint32_t nan32[] = {0x7FC00000u, 0x7F800001u, 0xFFC00001u, 0x7F800000u, 0xFF800000u};
  for (bool all : {false, true}) {
    Mesh m = latticeMesh(5, 4, 4, false);
    for (size_t p = 0; p < m.pointCount(); ++p)
      if (all || p % 7 == 3)
        for (int k = 0; k < 3; ++k) std::memcpy(&m.points.bytes[(3 * p + size_t(k)) * 4], &nan32[(p + size_t(k)) % 5], 4);
    for (bool keep : {true, false})
      for (uint32_t n : {2u, 3u, 5u}) {
        SCOPED_TRACE(std::string(all ? "every point" : "some points") + ", pieces " + std::to_string(n) +
                     (keep ? ", order kept" : ", no order"));
        std::vector<uint8_t> b = encodePieced(m, n, keep);
        EXPECT_EQ(infoOf(b).pieceCount(), n);
        Mesh out;
        Status s = decode(b.data(), b.size(), out);
        ASSERT_TRUE(s.isOk()) << s.message();
        if (keep) EXPECT_EQ(compareMeshes(m, out), "");
        else EXPECT_EQ(out.tetCount(), m.tetCount());
      }
  }
}

TEST(Pieces, OnePieceIsAVersionOneFile) {
  const Mesh m = latticeMesh(5, 4, 4, false);
  std::vector<uint8_t> one = encodePieced(m, 1, true, 2, true), plain;
  ASSERT_TRUE(encode(m, EncoderOptions{}, plain).isOk());
  EXPECT_EQ(one, plain);
  EXPECT_EQ(infoOf(one).versionMajor, 1);
  EXPECT_EQ(infoOf(one).pieceCount(), 1u);
  // More pieces than tetrahedra: as many pieces as tetrahedra.
  std::vector<uint8_t> single = encodePieced(singleTet(), 8, true);
  EXPECT_EQ(infoOf(single).versionMajor, 1);
}

TEST(Pieces, TableDescribesThePieces) {
  const Mesh m = latticeMesh(9, 8, 7, true);
  std::vector<uint8_t> b = encodePieced(m, 8, true);
  FileInfo info = infoOf(b);
  uint64_t tets = 0, points = 0;
  for (const PieceInfo& p : info.pieces) {
    tets += p.tets;
    points += p.points;
    EXPECT_GT(p.tets, m.tetCount() / 8 - 1); // proportional split
    EXPECT_LE(p.tets, m.tetCount() / 8 + 1);
    EXPECT_EQ(crc32(b.data() + p.offset, p.size), p.crc);
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(p.bounds[2 * k], info.bounds[2 * k]);
      EXPECT_LE(p.bounds[2 * k + 1], info.bounds[2 * k + 1]);
    }
  }
  EXPECT_EQ(tets, m.tetCount());
  EXPECT_GT(points, m.pointCount()); // points on the cuts are stored by each piece that uses them
  // Compact pieces: together their boxes are not much more than the whole box.
  auto volume = [](const double* b) { return (b[1] - b[0]) * (b[3] - b[2]) * (b[5] - b[4]); };
  double sum = 0;
  for (const PieceInfo& p : info.pieces) sum += volume(p.bounds);
  EXPECT_LT(sum, 1.6 * volume(info.bounds));
  EXPECT_EQ(info.splits.size(), 7u);
}

TEST(Pieces, ThreadsDoNotChangeBytesOrResult) {
  const Mesh m = hardMesh();
  for (bool keep : {true, false}) {
    std::vector<uint8_t> a = encodePieced(m, 5, keep, 1), b = encodePieced(m, 5, keep, 2);
    EXPECT_EQ(a, b);
    Mesh x, y;
    DecoderOptions one, two;
    one.threads = 1;
    two.threads = 2;
    ASSERT_TRUE(decode(a.data(), a.size(), x, one).isOk());
    ASSERT_TRUE(decode(a.data(), a.size(), y, two).isOk());
    EXPECT_EQ(compareMeshes(x, y), "");
  }
}

TEST(Pieces, RankSharesPartitionTheMesh) {
  const Mesh m = hardMesh();
  for (bool keep : {true, false}) {
    std::vector<uint8_t> b = encodePieced(m, 7, keep);
    const FileInfo info = infoOf(b);
    for (uint32_t ranks : {1u, 2u, 3u, 7u, 9u}) {
      SCOPED_TRACE(std::to_string(ranks) + " ranks");
      uint64_t cells = 0;
      std::set<uint32_t> seen;
      for (uint32_t r = 0; r < ranks; ++r) {
        std::vector<uint32_t> mine = piecesForRank(info.pieceCount(), r, ranks);
        for (uint32_t p : mine) EXPECT_TRUE(seen.insert(p).second);
        Mesh part;
        Status s = decodePieces(b.data(), b.size(), mine, part);
        ASSERT_TRUE(s.isOk()) << s.message();
        cells += part.tetCount();
        // A share holds only the points its cells use (and, in the last piece, unused ones).
        std::vector<uint8_t> used(part.pointCount(), 0);
        for (uint32_t v : part.tets) {
          ASSERT_LT(v, part.pointCount());
          used[v] = 1;
        }
        const bool last = !mine.empty() && mine.back() == info.pieceCount() - 1;
        if (!last) EXPECT_EQ(std::count(used.begin(), used.end(), 0), 0);
        EXPECT_EQ(part.pointData.arrays.size(), m.pointData.arrays.size());
        EXPECT_EQ(part.fieldData.size(), !mine.empty() && mine[0] == 0 ? m.fieldData.size() : 0u);
      }
      EXPECT_EQ(seen.size(), info.pieceCount());
      EXPECT_EQ(cells, m.tetCount());
    }
  }
}

TEST(Pieces, EachPieceStreams) {
  const Mesh m = latticeMesh(8, 7, 6, false);
  std::vector<uint8_t> b = encodePieced(m, 4, false);
  const FileInfo info = infoOf(b);
  uint64_t total = 0;
  for (uint32_t p = 0; p < info.pieceCount(); ++p) {
    const uint8_t* begin = nullptr;
    size_t length = 0;
    ASSERT_TRUE(pieceStream(b.data(), b.size(), p, begin, length).isOk());
    TetStream s;
    ASSERT_TRUE(s.open(begin, length).isOk()) << s.status().message();
    StreamTet t;
    uint64_t n = 0;
    while (s.next(t)) ++n;
    EXPECT_TRUE(s.status().isOk()) << s.status().message();
    EXPECT_EQ(n, info.pieces[p].tets);
    total += n;
  }
  EXPECT_EQ(total, m.tetCount());
  const uint8_t* begin = nullptr;
  size_t length = 0;
  EXPECT_FALSE(pieceStream(b.data(), b.size(), 4, begin, length).isOk());
  // A whole-file stream of a multi-piece file is refused with a message saying why.
  TetStream whole;
  Status s = whole.open(b.data(), b.size());
  EXPECT_FALSE(s.isOk());
  EXPECT_NE(s.message().find("multi-piece"), std::string::npos) << s.message();
}

TEST(Pieces, VisibilityOrderPutsNearerPiecesFirst) {
  const Mesh m = latticeMesh(10, 9, 8, false);
  std::vector<uint8_t> b = encodePieced(m, 16, true);
  const FileInfo info = infoOf(b);
  const double centre[3] = {(info.bounds[0] + info.bounds[1]) / 2, (info.bounds[2] + info.bounds[3]) / 2,
                            (info.bounds[4] + info.bounds[5]) / 2};
  const double dirs[4][3] = {{1, 0, 0}, {0, -1, 0}, {0.3, 0.5, -0.8}, {-1, -1, -1}};
  for (const auto& d : dirs)
    for (bool parallel : {true, false}) {
      double eye[3];
      for (int k = 0; k < 3; ++k) eye[k] = centre[k] - 10 * d[k];
      std::vector<uint32_t> order = visibilityOrder(info, eye, d, parallel);
      std::vector<uint32_t> sorted = order;
      std::sort(sorted.begin(), sorted.end());
      ASSERT_EQ(sorted, allPieces(info));
      // No piece comes before one that lies entirely in front of it along the view.
      auto depthRange = [&](const double* bb, double& lo, double& hi) {
        lo = hi = 0;
        for (int k = 0; k < 3; ++k) {
          lo += std::min(bb[2 * k] * d[k], bb[2 * k + 1] * d[k]);
          hi += std::max(bb[2 * k] * d[k], bb[2 * k + 1] * d[k]);
        }
      };
      for (size_t i = 0; i < order.size(); ++i)
        for (size_t j = i + 1; j < order.size(); ++j) {
          double loI, hiI, loJ, hiJ;
          depthRange(info.pieces[order[i]].bounds, loI, hiI);
          depthRange(info.pieces[order[j]].bounds, loJ, hiJ);
          EXPECT_FALSE(hiJ < loI) << "piece " << order[j] << " is in front of " << order[i];
        }
    }
}

TEST(Pieces, BadPieceListsAreRefused) {
  const Mesh m = latticeMesh(5, 4, 4, false);
  std::vector<uint8_t> b = encodePieced(m, 3, true);
  Mesh out;
  EXPECT_FALSE(decodePieces(b.data(), b.size(), {0, 0}, out).isOk());
  EXPECT_FALSE(decodePieces(b.data(), b.size(), {3}, out).isOk());
  std::vector<uint8_t> plain;
  ASSERT_TRUE(encode(m, EncoderOptions{}, plain).isOk());
  EXPECT_TRUE(decodePieces(plain.data(), plain.size(), {0}, out).isOk());
  EXPECT_EQ(compareMeshes(m, out), "");
  EXPECT_FALSE(decodePieces(plain.data(), plain.size(), {1}, out).isOk());
}

TEST(PiecesCorruption, TruncationsAndFlipsFail) {
  const Mesh m = latticeMesh(5, 4, 4, false);
  std::vector<uint8_t> b = encodePieced(m, 3, false);
  for (size_t n = 0; n < b.size(); n += std::max<size_t>(1, b.size() / 300)) {
    Mesh out;
    EXPECT_FALSE(decode(b.data(), n, out).isOk()) << "truncated at " << n;
  }
  for (size_t i = 0; i < b.size(); i += 7) {
    std::vector<uint8_t> c = b;
    c[i] ^= 0x20;
    Mesh out;
    EXPECT_FALSE(decode(c.data(), c.size(), out).isOk()) << "flip at " << i;
    DecoderOptions noCrc;
    noCrc.verifyChecksums = false;
    (void)decode(c.data(), c.size(), out, noCrc); // must not crash (ASan in CI)
  }
}

namespace {

/// Rebuilds a version-2 file from a table and streams/maps (the tests splice pieces of two
/// files and write lying tables behind valid checksums).
std::vector<uint8_t> rebuild(PieceTable table, const std::vector<std::vector<uint8_t>>& streams,
                             const std::vector<std::vector<uint8_t>>& maps) {
  std::vector<uint8_t> sizing;
  writePieceTable(table, sizing);
  uint64_t offset = kHeaderBytes + kSectionEntryBytes * (1 + 2 * streams.size()) + sizing.size();
  std::vector<Section> sections{{SectionKind::PieceTable, Method::Raw, 0, {}}};
  for (size_t p = 0; p < streams.size(); ++p) {
    table.pieces[p].info.offset = offset;
    table.pieces[p].info.size = streams[p].size();
    table.pieces[p].info.crc = crc32(streams[p].data(), streams[p].size());
    offset += streams[p].size() + maps[p].size();
    sections.push_back({SectionKind::Piece, Method::Raw, uint32_t(p), streams[p]});
    sections.push_back({SectionKind::PieceMap, Method::RangeCoded, uint32_t(p), maps[p]});
  }
  writePieceTable(table, sections[0].payload);
  std::vector<uint8_t> out;
  writeContainer(sections, out, kPiecedVersionMajor, kPiecedVersionMinor);
  return out;
}

struct Parts {
  PieceTable table;
  std::vector<std::vector<uint8_t>> streams, maps;
};

Parts split(const std::vector<uint8_t>& b) {
  PiecedFile f;
  EXPECT_TRUE(openPiecedFile(b.data(), b.size(), true, f).isOk());
  Parts p{f.table, {}, {}};
  for (size_t i = 0; i < f.pieces.size(); ++i) {
    p.streams.emplace_back(f.pieces[i].data, f.pieces[i].data + f.pieces[i].size);
    p.maps.emplace_back(f.maps[i].data, f.maps[i].data + f.maps[i].size);
  }
  return p;
}

std::string decodeError(const std::vector<uint8_t>& b) {
  Mesh out;
  Status s = decode(b.data(), b.size(), out);
  return s.isOk() ? "" : s.message();
}

} // namespace

TEST(PiecesCorruption, RebuiltFileDecodes) {
  const Mesh m = latticeMesh(6, 5, 4, false);
  Parts p = split(encodePieced(m, 2, true));
  EXPECT_EQ(decodeError(rebuild(p.table, p.streams, p.maps)), "");
}

TEST(PiecesCorruption, PiecesThatDisagreeOnAPointAreRejected) {
  Mesh m = latticeMesh(6, 5, 4, false);
  Parts a = split(encodePieced(m, 2, true));
  // The same mesh with every coordinate nudged: piece 1 of it has other values for the points
  // on the cut than piece 0 of the original.
  for (size_t i = 0; i < m.points.bytes.size(); i += 4) m.points.bytes[i] ^= 1;
  Parts b = split(encodePieced(m, 2, true));
  std::string e = decodeError(rebuild(a.table, {a.streams[0], b.streams[1]}, {a.maps[0], b.maps[1]}));
  EXPECT_NE(e.find("disagree on point"), std::string::npos) << e;
}

TEST(PiecesCorruption, LyingTablesAreRejected) {
  const Mesh m = latticeMesh(6, 5, 4, false);
  for (bool keep : {true, false}) {
    Parts p = split(encodePieced(m, 3, keep));
    auto expectError = [&](PieceTable t, const char* what) {
      EXPECT_NE(decodeError(rebuild(t, p.streams, p.maps)), "") << what;
    };
    PieceTable t = p.table;
    t.tets += 1;
    expectError(t, "more tetrahedra than the pieces hold");
    t = p.table;
    t.points += 1;
    expectError(t, "a point no piece holds");
    t = p.table;
    t.pieces[1].info.tets += 1;
    expectError(t, "a piece count that does not match its stream");
    t = p.table;
    t.splits[0].leftPieces = 7;
    expectError(t, "a malformed bisection tree");
    t = p.table;
    std::swap(t.pieces[0], t.pieces[1]);
    expectError(t, "entries swapped");
    // Maps swapped between pieces.
    EXPECT_NE(decodeError(rebuild(p.table, p.streams, {p.maps[1], p.maps[0], p.maps[2]})), "");
    // A piece that is itself a multi-piece file.
    std::vector<std::vector<uint8_t>> nested = p.streams;
    nested[2] = rebuild(p.table, p.streams, p.maps);
    PieceTable n = p.table;
    EXPECT_NE(decodeError(rebuild(n, nested, p.maps)), "");
  }
}
