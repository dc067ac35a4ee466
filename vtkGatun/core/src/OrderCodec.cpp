#include "OrderCodec.h"

#include <cstring>

namespace gatun {

void DeltaCoder::toFront(int slot, int64_t delta) {
  for (int i = slot; i > 0; --i) Cache[i] = Cache[i - 1];
  Cache[0] = delta;
}

void DeltaCoder::encode(RangeEncoder& rc, int64_t delta) {
  int slot = -1;
  for (int i = 0; i < kSlots; ++i)
    if (Cache[i] == delta) {
      slot = i;
      break;
    }
  rc.encode(Hit[LastHit], slot >= 0);
  if (slot >= 0) {
    Slot[LastHit].encode(rc, uint32_t(slot));
  } else {
    Miss.encode(rc, zigzag(delta));
    slot = kSlots - 1;
  }
  LastHit = slot >= 0 && slot < kSlots - 1 ? 1 : 0;
  toFront(slot, delta);
}

int64_t DeltaCoder::decode(RangeDecoder& rc) {
  int slot;
  int64_t delta;
  if (rc.decode(Hit[LastHit])) {
    slot = int(Slot[LastHit].decode(rc));
    delta = Cache[slot];
  } else {
    delta = unzigzag(Miss.decode(rc));
    slot = kSlots - 1;
  }
  LastHit = slot < kSlots - 1 ? 1 : 0;
  toFront(slot, delta);
  return delta;
}

void TetPermutationCoder::encode(RangeEncoder& rc, uint32_t perm) {
  Model[Prev].encode(rc, perm);
  Prev = perm;
}

uint32_t TetPermutationCoder::decode(RangeDecoder& rc) {
  uint32_t p = Model[Prev].decode(rc);
  Prev = p < 24 ? p : 24;
  return p;
}

uint32_t permutationIndex(const uint8_t p[4]) {
  // Lehmer code.
  uint32_t idx = 0;
  for (int i = 0; i < 4; ++i) {
    uint32_t smaller = 0;
    for (int j = i + 1; j < 4; ++j) smaller += p[j] < p[i];
    idx = idx * (4 - i) + smaller;
  }
  return idx;
}

namespace {

struct PermutationTable {
  uint8_t p[24][4];
};

// The inverse of permutationIndex() (digits of the factorial base, the k-th unused value).
constexpr PermutationTable makePermutationTable() {
  PermutationTable t{};
  for (uint32_t index = 0; index < 24; ++index) {
    uint32_t idx = index, digits[4] = {0, 0, 0, 0};
    for (int i = 3; i >= 0; --i) {
      const uint32_t base = uint32_t(4 - i);
      digits[i] = idx % base;
      idx /= base;
    }
    bool used[4] = {false, false, false, false};
    for (int i = 0; i < 4; ++i) {
      uint32_t k = digits[i];
      for (uint8_t v = 0; v < 4; ++v)
        if (!used[v] && k-- == 0) {
          t.p[index][i] = v;
          used[v] = true;
          break;
        }
    }
  }
  return t;
}

// A table, not the digit loops, per decoded tetrahedron: 60 instructions per tetrahedron less.
constexpr PermutationTable kPermutations = makePermutationTable();

} // namespace

void permutationFromIndex(uint32_t idx, uint8_t p[4]) {
  // The digits above index 23 wrap around (the top digit is taken mod 4): index mod 24.
  std::memcpy(p, kPermutations.p[idx % 24], 4);
}

} // namespace gatun
