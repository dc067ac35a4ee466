// The piece maps of a version-2 file (FORMAT.md §11.3): for each piece, the whole-mesh id of
// every point its stream decodes (and, with the order kept, of every cell), so pieces merge
// back into the original mesh and points on the cuts between pieces appear once.
#pragma once
#include "gatun/Status.h"

#include <cstdint>
#include <vector>

namespace gatun {

struct PieceIds {
  std::vector<uint32_t> points; // per point of the piece, in the order its stream returns them
  std::vector<uint32_t> cells;  // per cell of the piece, likewise
};

/// What a piece map is checked against when it is decoded.
struct PieceMapBounds {
  bool keepOrder = false;
  uint64_t points = 0, tets = 0;           // of this piece
  uint64_t meshPoints = 0, meshTets = 0;   // of the whole mesh
  uint64_t firstNewPoint = 0, nextNewPoint = 0, firstCell = 0; // without the order
};

/// With the order kept, ids increase within a piece (a piece lists its points and cells in
/// whole-mesh order) and are sent as gaps. Without it, points are numbered by first
/// appearance, piece after piece: each point is "new" (the next number) or repeats one of an
/// earlier piece; cells are numbered consecutively and need no map.
void encodePieceMap(const PieceIds& ids, const PieceMapBounds& b, std::vector<uint8_t>& out);
Status decodePieceMap(const uint8_t* data, size_t size, const PieceMapBounds& b, PieceIds& ids);

} // namespace gatun
