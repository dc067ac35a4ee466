// Byte-shuffled zstd / lzma for arrays: the baseline every predictive coding must beat to be kept.
#pragma once
#include "Container.h"
#include "gatun/Status.h"

#include <cstdint>
#include <vector>

namespace gatun {

/// Transpose bytes so byte k of every value is contiguous (exponents together, mantissas apart).
void shuffleBytes(const uint8_t* in, size_t values, size_t width, uint8_t* out);
void unshuffleBytes(const uint8_t* in, size_t values, size_t width, uint8_t* out);

bool compressGeneric(Method m, const std::vector<uint8_t>& in, std::vector<uint8_t>& out);
/// Decompresses exactly `expectedSize` bytes; anything else is an error (never over-allocates).
Status decompressGeneric(Method m, const uint8_t* in, size_t size, size_t expectedSize,
                         std::vector<uint8_t>& out);

} // namespace gatun
