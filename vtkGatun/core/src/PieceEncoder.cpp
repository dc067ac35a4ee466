// The multi-piece encoder (FORMAT.md §11): bisect the mesh, code every piece as an independent
// version-1 stream (its own boundary surface, which includes the faces cut between pieces),
// then the piece maps that glue the pieces back into the original mesh.
#include "Checksum.h"
#include "Container.h"
#include "EncoderInternal.h"
#include "ParallelFor.h"
#include "PieceMap.h"
#include "PieceSplit.h"
#include "PieceTable.h"
#include "StatsReport.h"
#include "TetGeometry.h"

#include <algorithm>
#include <cstring>

namespace gatun {
namespace {

/// Which cells and points of the whole mesh make up each piece, in whole-mesh order.
struct PieceMembers {
  std::vector<uint32_t> cells, points;
};

std::vector<PieceMembers> collectMembers(const Mesh& mesh, const std::vector<uint32_t>& pieceOf, uint32_t n) {
  std::vector<PieceMembers> members(n);
  std::vector<uint32_t> stamp(mesh.pointCount(), UINT32_MAX), used(mesh.pointCount(), 0);
  for (size_t t = 0; t < pieceOf.size(); ++t) members[pieceOf[t]].cells.push_back(uint32_t(t));
  for (uint32_t p = 0; p < n; ++p) {
    for (uint32_t t : members[p].cells)
      for (int k = 0; k < 4; ++k) {
        const uint32_t v = mesh.tets[4 * size_t(t) + k];
        if (stamp[v] != p) members[p].points.push_back(v);
        stamp[v] = p;
        used[v] = 1;
      }
  }
  // Points no tetrahedron uses still belong to the mesh: the last piece keeps them.
  for (size_t v = 0; v < used.size(); ++v)
    if (!used[v]) members[n - 1].points.push_back(uint32_t(v));
  for (auto& m : members) std::sort(m.points.begin(), m.points.end());
  return members;
}

/// Tuples `ids` of `a` (one tuple = components values), in that order.
DataArray subsetArray(const DataArray& a, const std::vector<uint32_t>& ids) {
  DataArray out = a;
  const size_t tuple = a.components * scalarSize(a.type);
  out.bytes.resize(ids.size() * tuple);
  for (size_t i = 0; i < ids.size(); ++i) std::memcpy(&out.bytes[i * tuple], &a.bytes[size_t(ids[i]) * tuple], tuple);
  return out;
}

void subsetAttributes(const AttributeSet& in, const std::vector<uint32_t>& ids, AttributeSet& out) {
  out.active = in.active;
  out.arrays.clear();
  for (const DataArray& a : in.arrays) out.arrays.push_back(subsetArray(a, ids));
}

Mesh pieceMesh(const Mesh& mesh, const PieceMembers& m, bool withFieldData) {
  Mesh piece;
  piece.points = subsetArray(mesh.points, m.points);
  piece.tets.resize(m.cells.size() * 4);
  for (size_t i = 0; i < m.cells.size(); ++i)
    for (int k = 0; k < 4; ++k) {
      const uint32_t v = mesh.tets[4 * size_t(m.cells[i]) + k];
      piece.tets[4 * i + k] = uint32_t(std::lower_bound(m.points.begin(), m.points.end(), v) - m.points.begin());
    }
  subsetAttributes(mesh.pointData, m.points, piece.pointData);
  subsetAttributes(mesh.cellData, m.cells, piece.cellData);
  if (withFieldData) piece.fieldData = mesh.fieldData;
  return piece;
}

void meshBounds(const Mesh& piece, double bounds[6]) {
  std::vector<uint32_t> all(piece.pointCount());
  for (size_t i = 0; i < all.size(); ++i) all[i] = uint32_t(i);
  std::vector<double> pos;
  dispatchPositions(piece.points, all, pos);
  computeBounds(pos, bounds);
}

struct CodedPiece {
  std::vector<uint8_t> stream, map;
  std::vector<uint32_t> decodeOrder; // without the order: piece point of each decoded point
  EncodeStats stats;
  PieceEntry entry;
};

Status codePiece(const Mesh& mesh, const PieceMembers& m, bool first, const EncoderOptions& opt, CodedPiece& out) {
  Mesh piece = pieceMesh(mesh, m, first);
  EncoderOptions single = opt;
  single.pieces = 1;
  single.progress = nullptr;
  out.entry.info.points = piece.pointCount();
  out.entry.info.tets = piece.tetCount();
  meshBounds(piece, out.entry.info.bounds);
  return encodeSinglePiece(piece, single, out.stream, &out.stats, opt.keepOriginalOrder ? nullptr : &out.decodeOrder);
}

/// Whole-mesh ids in the order a decoder returns each piece's points and cells. Without the
/// order, points are numbered by first appearance, piece after piece.
void buildMaps(const std::vector<PieceMembers>& members, bool keep, uint64_t meshPoints, std::vector<CodedPiece>& coded) {
  std::vector<uint32_t> number(keep ? 0 : meshPoints, UINT32_MAX);
  uint32_t next = 0;
  uint64_t firstCell = 0;
  for (size_t p = 0; p < coded.size(); ++p) {
    PieceIds ids;
    PieceMapBounds b;
    b.keepOrder = keep;
    if (keep) {
      ids.points = members[p].points;
      ids.cells = members[p].cells;
    } else {
      b.firstNewPoint = coded[p].entry.firstNewPoint = next;
      b.firstCell = coded[p].entry.firstCell = firstCell;
      for (uint32_t local : coded[p].decodeOrder) {
        uint32_t& n = number[members[p].points[local]];
        if (n == UINT32_MAX) n = next++;
        ids.points.push_back(n);
      }
      firstCell += members[p].cells.size();
    }
    encodePieceMap(ids, b, coded[p].map);
  }
}

void addStats(const EncodeStats& piece, EncodeStats& total) {
  total.boundaryFaces += piece.boundaryFaces;
  total.isolatedPoints += piece.isolatedPoints;
  total.seedTets += piece.seedTets;
  total.rawTets += piece.rawTets;
  total.boundaryBytes += piece.boundaryBytes;
  total.connectivityBytes += piece.connectivityBytes;
  total.geometryBytes += piece.geometryBytes;
  total.pointDataBytes += piece.pointDataBytes;
  total.cellDataBytes += piece.cellDataBytes;
  total.orderBytes += piece.orderBytes;
  for (int c = 0; c < kCommandKinds; ++c) total.commands[c] += piece.commands[c];
  for (int k = 0; k < 4; ++k) total.faceOrders[k] += piece.faceOrders[k];
  for (const SectionSize& s : piece.sections) addSectionSize(total.sections, s);
}

} // namespace

Status encodePieces(const Mesh& mesh, const EncoderOptions& options, std::vector<uint8_t>& out, EncodeStats* stats) {
  Status st = validateMesh(mesh);
  if (!st) return st;
  const uint32_t n = uint32_t(std::min<uint64_t>({options.pieces, mesh.tetCount(), kMaxPieces}));
  if (n <= 1) return encodeSinglePiece(mesh, options, out, stats, nullptr);
  if (options.progress && !options.progress(0.0)) return {StatusCode::InvalidArgument, "cancelled"};

  PieceTable table;
  std::vector<uint32_t> pieceOf;
  bisectMesh(mesh, n, pieceOf, table.splits);
  const std::vector<PieceMembers> members = collectMembers(mesh, pieceOf, n);
  pieceOf.clear();
  std::vector<CodedPiece> coded(n);
  st = parallelFor(
      n, options.threads, [&](size_t p) { return codePiece(mesh, members[p], p == 0, options, coded[p]); },
      [&](size_t done) { return !options.progress || options.progress(0.95 * double(done) / n); });
  if (!st) return st;
  buildMaps(members, options.keepOriginalOrder, mesh.pointCount(), coded);

  table.flags = options.keepOriginalOrder ? kPieceTableKeepOrder : 0;
  table.points = mesh.pointCount();
  table.tets = mesh.tetCount();
  meshBounds(mesh, table.bounds);
  // The table has a fixed size per piece, so every piece's offset is known before it is written.
  std::vector<uint8_t> sizing;
  for (auto& c : coded) table.pieces.push_back(c.entry);
  writePieceTable(table, sizing);
  uint64_t offset = kHeaderBytes + kSectionEntryBytes * (1 + 2 * uint64_t(n)) + sizing.size();
  for (uint32_t p = 0; p < n; ++p) {
    PieceInfo& info = table.pieces[p].info;
    info.offset = offset;
    info.size = coded[p].stream.size();
    info.crc = crc32(coded[p].stream.data(), coded[p].stream.size());
    offset += coded[p].stream.size() + coded[p].map.size();
  }
  std::vector<Section> sections(1 + 2 * size_t(n));
  sections[0] = {SectionKind::PieceTable, Method::Raw, 0, {}};
  writePieceTable(table, sections[0].payload);
  for (uint32_t p = 0; p < n; ++p) {
    sections[1 + 2 * p] = {SectionKind::Piece, Method::Raw, p, std::move(coded[p].stream)};
    sections[2 + 2 * p] = {SectionKind::PieceMap, Method::RangeCoded, p, std::move(coded[p].map)};
  }
  const size_t start = out.size();
  writeContainer(sections, out, kPiecedVersionMajor, kPiecedVersionMinor);

  if (stats) {
    *stats = EncodeStats{};
    stats->points = mesh.pointCount();
    stats->tets = mesh.tetCount();
    stats->pieces = n;
    uint64_t stored = 0;
    for (uint32_t p = 0; p < n; ++p) {
      addStats(coded[p].stats, *stats);
      stored += coded[p].entry.info.points;
      stats->pieceMapBytes += sections[2 + 2 * p].payload.size();
    }
    stats->repeatedPoints = stored - mesh.pointCount();
    stats->sections.push_back({"piece-maps", stats->pieceMapBytes, "range"});
    stats->totalBytes = out.size() - start;
    stats->otherBytes = stats->totalBytes - stats->boundaryBytes - stats->connectivityBytes - stats->geometryBytes -
                        stats->pointDataBytes - stats->cellDataBytes - stats->orderBytes - stats->pieceMapBytes;
  }
  if (options.progress) options.progress(1.0);
  return Status::ok();
}

} // namespace gatun
