// Decoding several pieces into one mesh. Pieces decode independently (in parallel); the merge
// places every point and cell at its whole-mesh id (restricted to the pieces asked for) and
// checks that points stored by several pieces agree bit for bit.
#include "gatun/Pieces.h"

#include "ParallelFor.h"
#include "PieceMap.h"
#include "PiecedFile.h"

#include <algorithm>
#include <cstring>
#include <sstream>

namespace gatun {
namespace {

struct DecodedPiece {
  uint32_t index = 0;
  Mesh mesh;
  PieceIds ids;
};

Status decodeOne(const PiecedFile& f, uint32_t p, const DecoderOptions& opt, DecodedPiece& out) {
  DecoderOptions inner = opt;
  inner.progress = nullptr;
  out.index = p;
  if (isPiecedFile(f.pieces[p].data, f.pieces[p].size))
    return {StatusCode::Corrupt, pieceName(p) + " is itself a multi-piece file"};
  Status st = decode(f.pieces[p].data, f.pieces[p].size, out.mesh, inner);
  if (!st) return pieceError(p, st);
  const PieceEntry& e = f.table.pieces[p];
  if (out.mesh.pointCount() != e.info.points || out.mesh.tetCount() != e.info.tets)
    return {StatusCode::Corrupt, pieceName(p) + " does not match its entry in the piece table"};
  PieceMapBounds b;
  b.keepOrder = f.table.keepOrder();
  b.points = e.info.points;
  b.tets = e.info.tets;
  b.meshPoints = f.table.points;
  b.meshTets = f.table.tets;
  b.firstNewPoint = e.firstNewPoint;
  b.nextNewPoint = p + 1 < f.table.pieces.size() ? f.table.pieces[p + 1].firstNewPoint : f.table.points;
  b.firstCell = e.firstCell;
  // The map's length is bounded by the piece just decoded (its counts were checked above).
  st = decodePieceMap(f.maps[p].data, f.maps[p].size, b, out.ids);
  if (!st) return pieceError(p, st);
  return Status::ok();
}

bool sameLayout(const DataArray& a, const DataArray& b) {
  return a.name == b.name && a.hasName == b.hasName && a.type == b.type && a.components == b.components &&
         a.typeHint == b.typeHint && a.componentNames == b.componentNames;
}

bool sameLayout(const AttributeSet& a, const AttributeSet& b) {
  if (a.arrays.size() != b.arrays.size() || a.active != b.active) return false;
  for (size_t i = 0; i < a.arrays.size(); ++i)
    if (!sameLayout(a.arrays[i], b.arrays[i])) return false;
  return true;
}

/// Output slot of each whole-mesh id: the rank among the ids the decoded pieces hold. For the
/// whole file every id is its own slot (coverage is checked after the merge), which spares a
/// sort and a search per point and cell.
class Slots {
public:
  void build(const std::vector<DecodedPiece>& pieces, bool points, bool whole, uint64_t total) {
    Identity = whole;
    if (whole) {
      Count = size_t(total);
      return;
    }
    for (const auto& p : pieces) {
      const auto& ids = points ? p.ids.points : p.ids.cells;
      Ids.insert(Ids.end(), ids.begin(), ids.end());
    }
    std::sort(Ids.begin(), Ids.end());
    Ids.erase(std::unique(Ids.begin(), Ids.end()), Ids.end());
    Count = Ids.size();
  }
  size_t size() const { return Count; }
  uint32_t operator[](uint32_t id) const {
    return Identity ? id : uint32_t(std::lower_bound(Ids.begin(), Ids.end(), id) - Ids.begin());
  }

private:
  bool Identity = false;
  size_t Count = 0;
  std::vector<uint32_t> Ids;
};

void copyTuple(const DataArray& from, size_t i, DataArray& to, size_t j) {
  const size_t t = from.components * scalarSize(from.type);
  std::memcpy(&to.bytes[j * t], &from.bytes[i * t], t);
}

bool sameTuple(const DataArray& from, size_t i, const DataArray& to, size_t j) {
  const size_t t = from.components * scalarSize(from.type);
  return std::memcmp(&to.bytes[j * t], &from.bytes[i * t], t) == 0;
}

DataArray emptyLike(const DataArray& a, size_t tuples) {
  DataArray out = a;
  out.bytes.assign(tuples * a.components * scalarSize(a.type), 0);
  return out;
}

void prepare(const Mesh& like, size_t points, size_t cells, Mesh& out) {
  out = Mesh{};
  out.points = emptyLike(like.points, points);
  out.tets.assign(cells * 4, 0);
  out.pointData.active = like.pointData.active;
  out.cellData.active = like.cellData.active;
  for (const auto& a : like.pointData.arrays) out.pointData.arrays.push_back(emptyLike(a, points));
  for (const auto& a : like.cellData.arrays) out.cellData.arrays.push_back(emptyLike(a, cells));
}

/// Writes a piece's points; a point another piece already wrote must be identical there.
Status mergePoints(const DecodedPiece& p, const Slots& slots, std::vector<uint32_t>& writer, Mesh& out) {
  const Mesh& m = p.mesh;
  for (size_t k = 0; k < p.ids.points.size(); ++k) {
    const uint32_t s = slots[p.ids.points[k]];
    if (writer[s] == p.index) return {StatusCode::Corrupt, pieceName(p.index) + " lists a point twice in its map"};
    bool same = true;
    if (writer[s] == UINT32_MAX) {
      copyTuple(m.points, k, out.points, s);
      for (size_t a = 0; a < m.pointData.arrays.size(); ++a) copyTuple(m.pointData.arrays[a], k, out.pointData.arrays[a], s);
    } else {
      same = sameTuple(m.points, k, out.points, s);
      for (size_t a = 0; same && a < m.pointData.arrays.size(); ++a) same = sameTuple(m.pointData.arrays[a], k, out.pointData.arrays[a], s);
    }
    if (!same) {
      std::ostringstream msg;
      msg << "pieces " << writer[s] << " and " << p.index << " disagree on point " << p.ids.points[k];
      return {StatusCode::Corrupt, msg.str()};
    }
    writer[s] = p.index;
  }
  return Status::ok();
}

Status mergeCells(const DecodedPiece& p, const Slots& points, const Slots& cells, std::vector<uint8_t>& written, Mesh& out) {
  const Mesh& m = p.mesh;
  for (size_t c = 0; c < p.ids.cells.size(); ++c) {
    const uint32_t s = cells[p.ids.cells[c]];
    if (written[s]) return {StatusCode::Corrupt, "two pieces hold cell " + std::to_string(p.ids.cells[c])};
    written[s] = 1;
    for (int k = 0; k < 4; ++k) out.tets[4 * size_t(s) + k] = points[p.ids.points[m.tets[4 * c + k]]];
    for (size_t a = 0; a < m.cellData.arrays.size(); ++a) copyTuple(m.cellData.arrays[a], c, out.cellData.arrays[a], s);
  }
  return Status::ok();
}

Status merge(std::vector<DecodedPiece>& pieces, bool whole, const PieceTable& table, Mesh& out) {
  for (const auto& p : pieces)
    if (!sameLayout(p.mesh.points, pieces[0].mesh.points) || !sameLayout(p.mesh.pointData, pieces[0].mesh.pointData) ||
        !sameLayout(p.mesh.cellData, pieces[0].mesh.cellData))
      return {StatusCode::Corrupt, pieceName(p.index) + " has other arrays than " + pieceName(pieces[0].index)};
  // Whole file: the ids must cover the mesh; the pieces' points add up to at least the mesh's
  // (each point is stored once or more), which also bounds the allocation below by real data.
  uint64_t stored = 0;
  for (const auto& p : pieces) stored += p.ids.points.size();
  if (whole && stored < table.points) return {StatusCode::Corrupt, "the pieces do not cover every point of the mesh"};
  Slots points, cells;
  points.build(pieces, true, whole, table.points);
  cells.build(pieces, false, whole, table.tets);
  prepare(pieces[0].mesh, points.size(), cells.size(), out);
  std::vector<uint32_t> writer(points.size(), UINT32_MAX);
  std::vector<uint8_t> written(cells.size(), 0);
  for (auto& p : pieces) {
    Status st = mergePoints(p, points, writer, out);
    if (st) st = mergeCells(p, points, cells, written, out);
    if (!st) return st;
    if (p.index == 0) out.fieldData = std::move(p.mesh.fieldData);
    p.mesh = Mesh{}; // done with it: free before the next
  }
  if (std::find(writer.begin(), writer.end(), UINT32_MAX) != writer.end() ||
      std::find(written.begin(), written.end(), 0) != written.end())
    return {StatusCode::Corrupt, "the pieces do not cover every point and cell of the mesh"};
  return Status::ok();
}

} // namespace

Status decodePieces(const uint8_t* data, size_t size, const std::vector<uint32_t>& list, Mesh& mesh,
                    const DecoderOptions& options) {
  PiecedFile f;
  Status st = openPiecedFile(data, size, options.verifyChecksums, f);
  if (!st) return st;
  const uint32_t count = f.major == kPiecedVersionMajor ? uint32_t(f.pieces.size()) : 1;
  std::vector<uint32_t> sorted = list;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
    return {StatusCode::InvalidArgument, "a piece is listed twice"};
  if (!sorted.empty() && sorted.back() >= count) {
    std::ostringstream m;
    m << "there is no piece " << sorted.back() << " (the file has " << count << ")";
    return {StatusCode::InvalidArgument, m.str()};
  }
  const bool pieced = f.major == kPiecedVersionMajor;
  if (sorted.empty())
    return pieced ? decodeLayout(f.pieces[0].data, f.pieces[0].size, options, mesh) : decodeLayout(data, size, options, mesh);
  if (!pieced) return decode(data, size, mesh, options);
  std::vector<DecodedPiece> pieces(sorted.size());
  st = parallelFor(
      sorted.size(), options.threads, [&](size_t i) { return decodeOne(f, sorted[i], options, pieces[i]); },
      [&](size_t done) { return !options.progress || options.progress(0.9 * double(done) / double(sorted.size())); });
  if (!st) return st;
  st = merge(pieces, sorted.size() == count, f.table, mesh);
  if (st && options.progress) options.progress(1.0);
  return st;
}

} // namespace gatun
