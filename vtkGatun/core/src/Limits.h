// Bounds the decoder enforces on untrusted input, and the encoder on itself so that every file
// it writes decodes.
#pragma once
#include <cstdint>

namespace gatun {

/// Cut-border list scanning allowed per coded element. Real meshes need tens of steps per
/// tetrahedron; crafted files that pile every face onto one vertex hit this instead of going
/// quadratic.
inline uint64_t workBudget(uint64_t tets, uint64_t boundaryFaces) {
  return 2048 * (tets + boundaryFaces + 1) + (uint64_t(1) << 24);
}

/// An adaptive binary decision costs at least -log2(2017/2048) ~ 0.022 bits, so a range-coded
/// section of n bytes holds fewer than 64 * (n + 16) decisions. Counts beyond that are lies.
inline uint64_t maxDecisions(uint64_t sectionBytes) { return 64 * (sectionBytes + 16); }

} // namespace gatun
