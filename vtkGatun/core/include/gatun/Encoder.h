// Gatun core: the .gtn encoder (public API). Mirrors Decoder.h.
#pragma once
#include "gatun/Mesh.h"
#include "gatun/Stats.h"
#include "gatun/Status.h"

#include <functional>
#include <vector>

namespace gatun {

/// Called with a fraction in [0,1]; return false to cancel (the call then fails cleanly).
using ProgressCallback = std::function<bool(double)>;

struct EncoderOptions {
  /// Store what it takes to restore the original point order, cell order and per-cell vertex
  /// order exactly. Off: points and cells come back in decode order (same set of tetrahedra,
  /// same orientation, every attribute value still bit-exact for its point/cell).
  bool keepOriginalOrder = true;
  /// Also try byte-shuffled zstd / lzma on every array and keep the smallest per array.
  bool tryGenericCompressors = true;
  /// Split the mesh into this many spatially compact pieces (recursive bisection of tetrahedron
  /// centroids), each coded independently, in a version-2 file (FORMAT.md §11). 1: one
  /// version-1 stream, as before. More pieces than tetrahedra are not made.
  uint32_t pieces = 1;
  /// Threads for coding pieces at once (0: all cores). One piece is always one thread.
  unsigned threads = 0;
  ProgressCallback progress;
};

/// Encode `mesh` into a complete .gtn byte stream appended to `out`.
Status encode(const Mesh& mesh, const EncoderOptions& options, std::vector<uint8_t>& out,
              EncodeStats* stats = nullptr);

} // namespace gatun
