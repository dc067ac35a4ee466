#include "PieceTable.h"

#include "ByteIO.h"

#include <sstream>

namespace gatun {

void writePieceTable(const PieceTable& t, std::vector<uint8_t>& out) {
  ByteWriter w(out);
  w.u32(uint32_t(t.pieces.size()));
  w.u32(t.flags);
  w.u64(t.points);
  w.u64(t.tets);
  for (double b : t.bounds) w.f64(b);
  for (const PieceEntry& p : t.pieces) {
    w.u64(p.info.offset);
    w.u64(p.info.size);
    w.u32(p.info.crc);
    w.u32(0);
    w.u64(p.info.points);
    w.u64(p.info.tets);
    w.u64(p.firstNewPoint);
    w.u64(p.firstCell);
    for (double b : p.info.bounds) w.f64(b);
  }
  for (const PieceSplit& s : t.splits) {
    w.u8(s.axis);
    w.u8(0);
    w.u16(0);
    w.u32(s.leftPieces);
    w.f64(s.plane);
  }
}

namespace {

Status corrupt(const std::string& m) { return {StatusCode::Corrupt, "piece table: " + m}; }

/// The splits must describe a binary tree over exactly `count` pieces, in preorder. Any plane
/// will do, NaN too: writers before 2026-12-18 wrote NaN for meshes with NaN coordinates, and
/// the plane only orders the pieces for rendering (a NaN one puts the right pieces first).
bool validTree(const std::vector<PieceSplit>& splits, size_t& next, uint32_t count) {
  if (count == 1) return true;
  if (next >= splits.size()) return false;
  const PieceSplit& s = splits[next++];
  if (s.axis > 2 || s.leftPieces == 0 || s.leftPieces >= count) return false;
  return validTree(splits, next, s.leftPieces) && validTree(splits, next, count - s.leftPieces);
}

Status parseTable(const SectionView& v, PieceTable& t) {
  ByteReader r(v.data, v.size);
  const uint32_t n = r.u32();
  t.flags = r.u32();
  t.points = r.u64();
  t.tets = r.u64();
  for (double& b : t.bounds) b = r.f64();
  if (!r.ok() || n < 2 || n > kMaxPieces) return corrupt("implausible number of pieces");
  if (t.flags & ~kPieceTableKeepOrder) return corrupt("unknown flags");
  constexpr size_t kEntryBytes = 8 * 2 + 4 * 2 + 8 * 4 + 8 * 6, kSplitBytes = 16;
  if (r.remaining() != n * kEntryBytes + (n - 1) * kSplitBytes) return corrupt("wrong size for its pieces");
  t.pieces.resize(n);
  for (PieceEntry& p : t.pieces) {
    p.info.offset = r.u64();
    p.info.size = r.u64();
    p.info.crc = r.u32();
    r.u32();
    p.info.points = r.u64();
    p.info.tets = r.u64();
    p.firstNewPoint = r.u64();
    p.firstCell = r.u64();
    for (double& b : p.info.bounds) b = r.f64();
  }
  t.splits.resize(n - 1);
  for (PieceSplit& s : t.splits) {
    s.axis = r.u8();
    r.u8();
    r.u16();
    s.leftPieces = r.u32();
    s.plane = r.f64();
  }
  size_t next = 0;
  if (!r.ok() || !validTree(t.splits, next, n)) return corrupt("the bisection tree is malformed");
  return Status::ok();
}

/// Counts and id bases: cells partition the mesh; without the order, point and cell bases
/// increase piece by piece.
Status checkCounts(const PieceTable& t) {
  uint64_t cells = 0;
  for (size_t i = 0; i < t.pieces.size(); ++i) {
    const PieceEntry& p = t.pieces[i];
    if (p.info.tets == 0 || p.info.points > t.points) return corrupt("a piece has no tetrahedra or too many points");
    if (!t.keepOrder()) {
      const uint64_t nextNew = i + 1 < t.pieces.size() ? t.pieces[i + 1].firstNewPoint : t.points;
      if (p.firstCell != cells || p.firstNewPoint > nextNew || nextNew > t.points)
        return corrupt("point or cell id bases out of order");
    } else if (p.firstNewPoint || p.firstCell) {
      return corrupt("id bases set in a file that keeps the order");
    }
    cells += p.info.tets;
    if (cells > t.tets) break;
  }
  if (cells != t.tets) return corrupt("the pieces do not add up to the mesh's tetrahedra");
  if (!t.keepOrder() && t.pieces[0].firstNewPoint != 0) return corrupt("the first piece does not start at point 0");
  return Status::ok();
}

} // namespace

Status readPieceTable(const std::vector<SectionView>& sections, const uint8_t* file, PieceTable& t,
                      std::vector<SectionView>& pieceData, std::vector<SectionView>& mapData) {
  if (sections.empty() || sections[0].kind != SectionKind::PieceTable)
    return {StatusCode::Corrupt, "the first section of a multi-piece file is not the piece table"};
  Status st = parseTable(sections[0], t);
  if (!st) return st;
  st = checkCounts(t);
  if (!st) return st;
  const size_t n = t.pieces.size();
  pieceData.assign(n, SectionView{SectionKind::Piece, Method::Raw, 0, nullptr, 0});
  mapData.assign(n, SectionView{SectionKind::PieceMap, Method::RangeCoded, 0, nullptr, 0});
  for (size_t i = 1; i < sections.size(); ++i) {
    const SectionView& v = sections[i];
    if (v.kind == SectionKind::PieceTable) return corrupt("appears twice");
    auto& slot = v.kind == SectionKind::Piece ? pieceData : mapData;
    if (v.index >= n || slot[v.index].data) return corrupt("a piece section is repeated or has no table entry");
    const Method expected = v.kind == SectionKind::Piece ? Method::Raw : Method::RangeCoded;
    if (v.method != expected) return corrupt("a piece section has the wrong method");
    slot[v.index] = v;
  }
  for (size_t i = 0; i < n; ++i) {
    std::ostringstream m;
    m << "piece " << i;
    if (!pieceData[i].data || !mapData[i].data) return corrupt(m.str() + " has no stream or no map");
    const PieceInfo& p = t.pieces[i].info;
    if (p.offset != uint64_t(pieceData[i].data - file) || p.size != pieceData[i].size ||
        p.crc != pieceData[i].crc)
      return corrupt(m.str() + ": byte range or checksum differs from the section table");
  }
  return Status::ok();
}

} // namespace gatun
