// Adaptive binary range coder (the LZMA construction: 32-bit range, 11-bit probabilities,
// carry propagation through a cached byte). Chosen over Huffman because the commands are highly
// skewed (one symbol often > 90%), where Huffman cannot go below 1 bit per symbol, and over a
// multi-symbol rANS because binary contexts adapt per decision and decode without tables.
// Written here rather than taken from a library: it is ~100 lines, and the decoder must be
// hardened (reads past the end yield zeros and are counted, never faulting).
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace gatun {

constexpr int kProbBits = 11;
constexpr uint16_t kProbInit = 1u << (kProbBits - 1);
constexpr int kAdaptShift = 5;

/// Probability (of a 0 bit) in units of 2^-11.
struct BitModel {
  uint16_t p = kProbInit;
};

class RangeEncoder {
public:
  explicit RangeEncoder(std::vector<uint8_t>& out) : Out(out) {}
  void encode(BitModel& m, unsigned bit) {
    uint32_t bound = (Range >> kProbBits) * m.p;
    if (!bit) {
      Range = bound;
      m.p += ((1u << kProbBits) - m.p) >> kAdaptShift;
    } else {
      Low += bound;
      Range -= bound;
      m.p -= m.p >> kAdaptShift;
    }
    while (Range < (1u << 24)) {
      Range <<= 8;
      shiftLow();
    }
  }
  /// Equiprobable bits, most significant first (n <= 32).
  void encodeDirect(uint32_t value, int n) {
    for (int i = n - 1; i >= 0; --i) {
      Range >>= 1;
      if ((value >> i) & 1) Low += Range;
      while (Range < (1u << 24)) {
        Range <<= 8;
        shiftLow();
      }
    }
  }
  void finish() {
    for (int i = 0; i < 5; ++i) shiftLow();
  }

private:
  void shiftLow();
  std::vector<uint8_t>& Out;
  uint64_t Low = 0;
  uint32_t Range = 0xFFFFFFFFu;
  uint8_t Cache = 0;
  uint64_t CacheSize = 1;
};

class RangeDecoder {
public:
  RangeDecoder() = default;
  RangeDecoder(const uint8_t* p, size_t n) { reset(p, n); }
  void reset(const uint8_t* p, size_t n) {
    P = p;
    End = p + n;
    Overrun = 0;
    Range = 0xFFFFFFFFu;
    Code = 0;
    for (int i = 0; i < 5; ++i) Code = (Code << 8) | next();
  }
  unsigned decode(BitModel& m) {
    uint32_t bound = (Range >> kProbBits) * m.p;
    unsigned bit;
    if (Code < bound) {
      Range = bound;
      m.p += ((1u << kProbBits) - m.p) >> kAdaptShift;
      bit = 0;
    } else {
      Code -= bound;
      Range -= bound;
      m.p -= m.p >> kAdaptShift;
      bit = 1;
    }
    normalize();
    return bit;
  }
  uint32_t decodeDirect(int n) {
    uint32_t v = 0;
    for (int i = 0; i < n; ++i) {
      Range >>= 1;
      uint32_t bit = Code >= Range;
      if (bit) Code -= Range;
      v = (v << 1) | bit;
      normalize();
    }
    return v;
  }
  /// True once the decoder has consumed more than the few padding bytes past the end: the stream
  /// was truncated or is not what it claims to be.
  bool overrun() const { return Overrun > 4; }

private:
  void normalize() {
    while (Range < (1u << 24)) {
      Range <<= 8;
      Code = (Code << 8) | next();
    }
  }
  uint8_t next() {
    if (P < End) return *P++;
    ++Overrun;
    return 0;
  }
  const uint8_t* P = nullptr;
  const uint8_t* End = nullptr;
  uint32_t Range = 0xFFFFFFFFu;
  uint32_t Code = 0;
  uint32_t Overrun = 0;
};

/// A binary tree of models coding an n-bit symbol MSB first, each bit in the context of the
/// bits above it (LZMA's "bit tree").
template <int NBits> struct BitTree {
  BitModel m[1 << NBits];
  void encode(RangeEncoder& rc, uint32_t sym) {
    uint32_t node = 1;
    for (int i = NBits - 1; i >= 0; --i) {
      unsigned b = (sym >> i) & 1;
      rc.encode(m[node], b);
      node = (node << 1) | b;
    }
  }
  uint32_t decode(RangeDecoder& rc) {
    uint32_t node = 1;
    for (int i = 0; i < NBits; ++i) node = (node << 1) | rc.decode(m[node]);
    return node - (1u << NBits);
  }
};

} // namespace gatun
