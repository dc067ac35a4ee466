// Plain (not entropy-coded) bitstreams for the low bits of residuals, which are close to
// uniformly random: range coding them costs time and saves nothing.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace gatun {

class BitWriter {
public:
  /// Appends the low n bits of v (n <= 57), least significant first.
  void put(uint64_t v, int n) {
    Acc |= (v & ((uint64_t(1) << n) - 1)) << Fill;
    Fill += n;
    while (Fill >= 8) {
      Out.push_back(uint8_t(Acc));
      Acc >>= 8;
      Fill -= 8;
    }
  }
  void putLong(uint64_t v, int n) { // n <= 64
    if (n > 32) {
      put(v & 0xFFFFFFFFu, 32);
      put(v >> 32, n - 32);
    } else {
      put(v, n);
    }
  }
  std::vector<uint8_t>& finish() {
    if (Fill) Out.push_back(uint8_t(Acc));
    Acc = 0;
    Fill = 0;
    return Out;
  }

private:
  std::vector<uint8_t> Out;
  uint64_t Acc = 0;
  int Fill = 0;
};

class BitReader {
public:
  BitReader() = default;
  BitReader(const uint8_t* p, size_t n) : P(p), End(p + n) {}
  /// Reads n bits (n <= 57); past the end yields zeros and marks the stream overrun.
  uint64_t get(int n) {
    while (Fill < n) {
      uint64_t byte = 0;
      if (P < End) byte = *P++;
      else Overrun = true;
      Acc |= byte << Fill;
      Fill += 8;
    }
    uint64_t v = Acc & ((uint64_t(1) << n) - 1);
    Acc >>= n;
    Fill -= n;
    return v;
  }
  uint64_t getLong(int n) { // n <= 64
    if (n <= 32) return get(n);
    uint64_t lo = get(32);
    return (get(n - 32) << 32) | lo;
  }
  bool overrun() const { return Overrun; }

private:
  const uint8_t* P = nullptr;
  const uint8_t* End = nullptr;
  uint64_t Acc = 0;
  int Fill = 0;
  bool Overrun = false;
};

} // namespace gatun
