// The piece table of a version-2 file (FORMAT.md §11.2): the whole mesh's counts and bounds,
// every piece's byte range, checksum, counts, bounds and id bases, and the bisection tree.
#pragma once
#include "Container.h"
#include "gatun/Decoder.h"

#include <cstdint>
#include <vector>

namespace gatun {

constexpr uint32_t kMaxPieces = 1u << 15; // 2 sections per piece + the table fit in 2^16
constexpr uint32_t kPieceTableKeepOrder = 1;

struct PieceEntry {
  PieceInfo info;
  /// Without the original order: the first whole-mesh point id this piece introduces (points
  /// are numbered by first appearance, piece by piece) and its first cell id. 0 otherwise.
  uint64_t firstNewPoint = 0, firstCell = 0;
};

struct PieceTable {
  uint32_t flags = 0;
  uint64_t points = 0, tets = 0;
  double bounds[6] = {0, 0, 0, 0, 0, 0};
  std::vector<PieceEntry> pieces;
  std::vector<PieceSplit> splits; // pieces - 1 nodes, preorder
  bool keepOrder() const { return flags & kPieceTableKeepOrder; }
};

void writePieceTable(const PieceTable& table, std::vector<uint8_t>& out);

/// Parses and checks the table against the file's sections: one Piece and one PieceMap per
/// piece, byte ranges and CRCs equal to the section table's, counts and id bases consistent.
/// `pieceData[i]` / `mapData[i]` receive the sections of piece i.
Status readPieceTable(const std::vector<SectionView>& sections, const uint8_t* file, PieceTable& table,
                      std::vector<SectionView>& pieceData, std::vector<SectionView>& mapData);

} // namespace gatun
