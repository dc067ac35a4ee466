#include "RangeCoder.h"

namespace gatun {

// Emits the top byte of Low once no future carry can change it; a run of 0xFF bytes waits in
// CacheSize until the carry (bit 32 of Low) is known.
void RangeEncoder::shiftLow() {
  if (uint32_t(Low) < 0xFF000000u || (Low >> 32) != 0) {
    uint8_t carry = uint8_t(Low >> 32);
    uint8_t temp = Cache;
    do {
      Out.push_back(uint8_t(temp + carry));
      temp = 0xFF;
    } while (--CacheSize != 0);
    Cache = uint8_t(Low >> 24);
  }
  ++CacheSize;
  Low = (Low & 0x00FFFFFFu) << 8;
}

} // namespace gatun
