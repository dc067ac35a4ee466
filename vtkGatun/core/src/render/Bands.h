// How the image is shared between the casting threads: which rows each band casts, and what
// all bands hold at once.
#pragma once
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace gatun {

/// The image rows of one band: blocks of rows dealt round-robin to the bands. Contiguous bands
/// took turns being busy, since the decoder sweeps the mesh region by region, and one waited on
/// the other; interleaved blocks keep both busy.
class BandRows {
public:
  /// Rows [row0, row1) of an image `height` rows high, in blocks of `block` rows, every
  /// `bands`-th block from block `band` on.
  BandRows(int height, int row0, int row1, int block, int bands, int band);
  const std::vector<int>& rows() const { return Rows; }
  /// The row's index among the band's rows, or -1.
  int local(int j) const { return Local[size_t(j)]; }
  /// Whether one of rows [lo, hi] (any integers) is the band's.
  bool any(int lo, int hi) const;
  int first() const { return Rows.empty() ? 0 : Rows.front(); }
  int last() const { return Rows.empty() ? -1 : Rows.back(); }

private:
  std::vector<int> Rows, Local;
  std::vector<uint32_t> Before; // per image row j, 0 .. height: the band's rows below j
};

/// What the bands hold at once, with several bands: each band publishes its own figures now
/// and then (every 1024 tetrahedra it consumes) and raises the peaks of their sum. A band's own
/// peaks are exact, but the sum of them would overstate what was held at once: the bands need
/// not peak together.
struct LiveTally {
  static constexpr int kFigures = 4; // live tetrahedra, live faces, rays in flight, bytes
  explicit LiveTally(size_t bands) : now(bands * kFigures) {}
  void publish(size_t band, const uint64_t figures[kFigures]);
  uint64_t peak(int figure) const { return peaks[figure].load(); }

private:
  std::vector<std::atomic<uint64_t>> now;
  std::atomic<uint64_t> peaks[kFigures] = {};
};

} // namespace gatun
