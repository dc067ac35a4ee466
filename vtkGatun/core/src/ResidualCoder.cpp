#include "ResidualCoder.h"

#include <algorithm>

namespace gatun {

void UIntModel::encode(RangeEncoder& rc, uint64_t v, BitWriter* raw) {
  int n = bitLength(v);
  Length.encode(rc, uint32_t(n));
  if (n <= 1) return;
  int rest = n - 1;            // bits below the leading one
  int k = std::min(rest, 2);   // of which adaptive
  uint32_t node = 1;
  for (int i = 0; i < k; ++i) {
    unsigned b = unsigned(v >> (rest - 1 - i)) & 1;
    rc.encode(High[n][node - 1], b);
    node = (node << 1) | b;
  }
  int low = rest - k;
  if (raw && low) {
    raw->putLong(v, low);
    return;
  }
  while (low > 0) {
    int chunk = std::min(low, 24);
    low -= chunk;
    rc.encodeDirect(uint32_t(v >> low) & ((1u << chunk) - 1), chunk);
  }
}

uint64_t UIntModel::decode(RangeDecoder& rc, BitReader* raw) {
  int n = int(Length.decode(rc));
  if (n > 64) n = 64; // unreachable with 7-bit symbols <= 127 only if corrupt; clamp keeps it defined
  if (n <= 1) return uint64_t(n);
  int rest = n - 1;
  int k = std::min(rest, 2);
  uint64_t v = 1;
  uint32_t node = 1;
  for (int i = 0; i < k; ++i) {
    unsigned b = rc.decode(High[n][node - 1]);
    node = (node << 1) | b;
    v = (v << 1) | b;
  }
  int low = rest - k;
  if (raw && low) return (v << low) | raw->getLong(low);
  while (low > 0) {
    int chunk = std::min(low, 24);
    low -= chunk;
    v = (v << chunk) | rc.decodeDirect(chunk);
  }
  return v;
}

int ResidualModel::bucket(int len) {
  static const int8_t table[65] = {0, 1, 1, 2, 2, 3, 3, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4,
                                   5, 5, 5, 5, 5, 5, 5, 5, 6, 6, 6, 6, 6, 6, 6, 6,
                                   7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7,
                                   7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7};
  return table[len];
}

void ResidualModel::encode(RangeEncoder& rc, BitWriter& raw, uint32_t component, uint64_t zz) {
  int c = int(std::min<uint32_t>(component, kComponents - 1));
  Models[c][bucket(PrevLen[c])].encode(rc, zz, &raw);
  PrevLen[c] = bitLength(zz);
}

uint64_t ResidualModel::decode(RangeDecoder& rc, BitReader& raw, uint32_t component) {
  int c = int(std::min<uint32_t>(component, kComponents - 1));
  uint64_t zz = Models[c][bucket(PrevLen[c])].decode(rc, &raw);
  PrevLen[c] = bitLength(zz);
  return zz;
}

} // namespace gatun
