#include "Checksum.h"

#include <array>

namespace gatun {
namespace {

// Slicing-by-4 tables: checksums must not be a noticeable share of decode time.
struct CrcTables {
  std::array<std::array<uint32_t, 256>, 4> T;
  CrcTables() {
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      T[0][i] = c;
    }
    for (uint32_t i = 0; i < 256; ++i)
      for (int s = 1; s < 4; ++s) T[s][i] = (T[s - 1][i] >> 8) ^ T[0][T[s - 1][i] & 0xFF];
  }
};

const CrcTables& tables() {
  static const CrcTables t;
  return t;
}

} // namespace

uint32_t crc32(const uint8_t* p, size_t n, uint32_t crc) {
  const auto& T = tables().T;
  uint32_t c = ~crc;
  while (n >= 4) {
    c ^= uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
    c = T[3][c & 0xFF] ^ T[2][(c >> 8) & 0xFF] ^ T[1][(c >> 16) & 0xFF] ^ T[0][c >> 24];
    p += 4;
    n -= 4;
  }
  while (n--) c = T[0][(c ^ *p++) & 0xFF] ^ (c >> 8);
  return ~c;
}

} // namespace gatun
