// CRC-32 (IEEE 802.3, the zlib/PNG polynomial) for per-section checksums.
#pragma once
#include <cstddef>
#include <cstdint>

namespace gatun {
uint32_t crc32(const uint8_t* data, size_t size, uint32_t crc = 0);
} // namespace gatun
