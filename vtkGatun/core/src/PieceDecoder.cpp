// Reading multi-piece (version 2) files: the piece table, one piece's stream, and decoding a
// set of pieces into one mesh with the points on the cuts merged (FORMAT.md §11).
#include "gatun/Pieces.h"

#include "Container.h"
#include "PieceTable.h"
#include "PiecedFile.h"
#include "StatsReport.h"

#include <algorithm>
#include <cstring>
#include <sstream>

namespace gatun {

Status openPiecedFile(const uint8_t* data, size_t size, bool verifyChecksums, PiecedFile& f) {
  std::vector<SectionView> sections;
  f.major = 0;
  Status st = parseContainer(data, size, verifyChecksums, sections, &f.major);
  if (!st || f.major != kPiecedVersionMajor) return st;
  return readPieceTable(sections, data, f.table, f.pieces, f.maps);
}

bool isPiecedFile(const uint8_t* data, size_t size) {
  return hasMagic(data, size) && size >= 10 && (data[8] | (data[9] << 8)) == kPiecedVersionMajor;
}

Status readPiecedInfo(const uint8_t* data, size_t size, FileInfo& info) {
  PiecedFile f;
  Status st = openPiecedFile(data, size, true, f);
  if (!st) return st;
  std::vector<SectionSize> sections;
  uint64_t boundary = 0, maps = 0;
  for (uint32_t p = 0; p < f.pieces.size(); ++p) {
    FileInfo piece;
    if (isPiecedFile(f.pieces[p].data, f.pieces[p].size))
      return {StatusCode::Corrupt, pieceName(p) + " is itself a multi-piece file"};
    st = readInfo(f.pieces[p].data, f.pieces[p].size, piece);
    if (!st) return pieceError(p, st);
    if (piece.versionMajor != kVersionMajor || piece.points != f.table.pieces[p].info.points ||
        piece.tets != f.table.pieces[p].info.tets || piece.keepsOriginalOrder != f.table.keepOrder())
      return {StatusCode::Corrupt, pieceName(p) + " does not match its entry in the piece table"};
    if (p == 0) info = piece;
    boundary += piece.boundaryFaces;
    maps += f.maps[p].size;
    // The pieces' sections summed by name: what the whole file spends on connectivity, ...
    for (const SectionSize& sec : piece.sections) addSectionSize(sections, sec);
  }
  info.versionMajor = f.major;
  info.versionMinor = uint16_t(data[10] | (data[11] << 8));
  info.points = f.table.points;
  info.tets = f.table.tets;
  info.boundaryFaces = boundary; // including the faces cut between pieces
  std::memcpy(info.bounds, f.table.bounds, sizeof(info.bounds));
  sections.push_back({"piece-maps", maps, "range"});
  info.sections = std::move(sections);
  info.fileBytes = size;
  info.pieces.clear();
  for (const PieceEntry& e : f.table.pieces) info.pieces.push_back(e.info);
  info.splits = f.table.splits;
  return Status::ok();
}

Status openPieceStreams(const uint8_t* data, size_t size, FileInfo& layout, std::vector<PieceStreamView>& streams) {
  PiecedFile f;
  Status st = openPiecedFile(data, size, true, f);
  if (!st) return st;
  layout = FileInfo{};
  streams.clear();
  if (f.major != kPiecedVersionMajor) {
    streams.push_back({data, size});
    return Status::ok();
  }
  layout.versionMajor = f.major;
  layout.points = f.table.points;
  layout.tets = f.table.tets;
  std::memcpy(layout.bounds, f.table.bounds, sizeof(layout.bounds));
  for (const PieceEntry& e : f.table.pieces) layout.pieces.push_back(e.info);
  layout.splits = f.table.splits;
  for (const SectionView& v : f.pieces) streams.push_back({v.data, v.size});
  return Status::ok();
}

Status pieceStream(const uint8_t* data, size_t size, uint32_t piece, const uint8_t*& begin, size_t& length) {
  PiecedFile f;
  Status st = openPiecedFile(data, size, true, f);
  if (!st) return st;
  const uint32_t count = f.major == kPiecedVersionMajor ? uint32_t(f.pieces.size()) : 1;
  if (piece >= count) {
    std::ostringstream m;
    m << "there is no piece " << piece << " (the file has " << count << ")";
    return {StatusCode::InvalidArgument, m.str()};
  }
  begin = f.major == kPiecedVersionMajor ? f.pieces[piece].data : data;
  length = f.major == kPiecedVersionMajor ? f.pieces[piece].size : size;
  return Status::ok();
}

std::vector<uint32_t> piecesForRank(uint32_t pieceCount, uint32_t rank, uint32_t ranks) {
  std::vector<uint32_t> mine;
  if (ranks == 0 || rank >= ranks) return mine;
  const uint64_t lo = uint64_t(pieceCount) * rank / ranks, hi = uint64_t(pieceCount) * (rank + 1) / ranks;
  for (uint64_t p = lo; p < hi; ++p) mine.push_back(uint32_t(p));
  return mine;
}

namespace {

void visit(const std::vector<PieceSplit>& splits, size_t& node, uint32_t first, uint32_t count, const double eye[3],
           const double dir[3], bool parallel, std::vector<uint32_t>& order) {
  if (count == 1) {
    order.push_back(first);
    return;
  }
  const PieceSplit s = splits[node++];
  const size_t leftNode = node, rightNode = node + (s.leftPieces - 1);
  // The side of the plane the viewer is on comes first (the "below" side holds the left pieces).
  const bool leftFirst = parallel ? dir[s.axis] >= 0 : eye[s.axis] < s.plane;
  size_t a = leftFirst ? leftNode : rightNode, b = leftFirst ? rightNode : leftNode;
  const uint32_t rightCount = count - s.leftPieces;
  if (leftFirst) {
    visit(splits, a, first, s.leftPieces, eye, dir, parallel, order);
    visit(splits, b, first + s.leftPieces, rightCount, eye, dir, parallel, order);
  } else {
    visit(splits, a, first + s.leftPieces, rightCount, eye, dir, parallel, order);
    visit(splits, b, first, s.leftPieces, eye, dir, parallel, order);
  }
  node = rightNode + (rightCount - 1);
}

} // namespace

std::vector<uint32_t> visibilityOrder(const FileInfo& info, const double eye[3], const double dir[3], bool parallel) {
  std::vector<uint32_t> order;
  size_t node = 0;
  if (info.pieces.empty() || info.splits.size() + 1 != info.pieces.size()) {
    for (uint32_t p = 0; p < info.pieceCount(); ++p) order.push_back(p);
    return order;
  }
  visit(info.splits, node, 0, uint32_t(info.pieces.size()), eye, dir, parallel, order);
  return order;
}

} // namespace gatun
