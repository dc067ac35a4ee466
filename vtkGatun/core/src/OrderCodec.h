// Coding of the original order (KeepOriginalOrder): the original id of each vertex and each
// tetrahedron as they appear in decode order, and each tetrahedron's original vertex order.
// Ids are sent as differences from a related, already known id; differences recur (a structured
// grid has a handful: +-1, +-ni, +-ni*nj ...), so a move-to-front cache of recent differences
// turns most into a 4-bit cache slot.
#pragma once
#include "RangeCoder.h"
#include "ResidualCoder.h"

#include <cstdint>

namespace gatun {

class DeltaCoder {
public:
  void encode(RangeEncoder& rc, int64_t delta);
  int64_t decode(RangeDecoder& rc);

private:
  void toFront(int slot, int64_t delta);
  static constexpr int kSlots = 16;
  int64_t Cache[kSlots] = {1, -1, 2, -2, 3, -3, 4, -4, 5, -5, 6, -6, 7, -7, 8, -8};
  BitModel Hit[2];
  BitTree<4> Slot[2];
  UIntModel Miss;
  int LastHit = 0;
};

/// The permutation (0..23) taking a tetrahedron's vertices, sorted by original point id, to its
/// original vertex order; in the context of the previous tetrahedron's permutation.
class TetPermutationCoder {
public:
  void encode(RangeEncoder& rc, uint32_t perm);
  uint32_t decode(RangeDecoder& rc); // may return up to 31 on corrupt input: caller checks < 24

private:
  BitTree<5> Model[25];
  uint32_t Prev = 24;
};

/// Index of the permutation p (p[k] = position in sorted order of original vertex k).
uint32_t permutationIndex(const uint8_t p[4]);
void permutationFromIndex(uint32_t index, uint8_t p[4]);

} // namespace gatun
