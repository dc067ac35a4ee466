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
  ProgressCallback progress;
};

/// Encode `mesh` into a complete .gtn byte stream appended to `out`.
Status encode(const Mesh& mesh, const EncoderOptions& options, std::vector<uint8_t>& out,
              EncodeStats* stats = nullptr);

} // namespace gatun
