// Adaptive coding of unsigned integers of up to 64 bits, and of signed residuals through zigzag.
// The value is sent as its bit length (adaptive, 65 symbols) then the two bits below the leading
// one (adaptive: they carry most of the remaining skew) and the rest as raw bits. This is the
// Elias-gamma shape with learned statistics; it suits prediction residuals of float bit patterns,
// whose magnitudes vary over many octaves.
#pragma once
#include "BitStream.h"
#include "RangeCoder.h"

#include <cstdint>

namespace gatun {

inline int bitLength(uint64_t v) { return v ? 64 - __builtin_clzll(v) : 0; }
inline uint64_t zigzag(int64_t v) { return (uint64_t(v) << 1) ^ uint64_t(v >> 63); }
inline int64_t unzigzag(uint64_t v) { return int64_t(v >> 1) ^ -int64_t(v & 1); }

class UIntModel {
public:
  /// Bits past the adaptive ones go to `raw` when given, else through the range coder.
  void encode(RangeEncoder& rc, uint64_t v, BitWriter* raw = nullptr);
  uint64_t decode(RangeDecoder& rc, BitReader* raw = nullptr);

private:
  BitTree<7> Length;       // 0..64
  BitModel High[65][3];    // 2-bit tree below the leading one, per length
};

/// Residual contexts: a few per component, split by the size of the previous residual of that
/// component (residual magnitudes are locally correlated).
class ResidualModel {
public:
  static constexpr int kComponents = 4, kBuckets = 8;
  void encode(RangeEncoder& rc, BitWriter& raw, uint32_t component, uint64_t zz);
  uint64_t decode(RangeDecoder& rc, BitReader& raw, uint32_t component);

private:
  static int bucket(int len);
  UIntModel Models[kComponents][kBuckets];
  int PrevLen[kComponents] = {0, 0, 0, 0};
};

} // namespace gatun
