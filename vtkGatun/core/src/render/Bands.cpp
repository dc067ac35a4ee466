#include "Bands.h"

#include <algorithm>

namespace gatun {

BandRows::BandRows(int height, int row0, int row1, int block, int bands, int band)
    : Local(size_t(height), -1), Before(size_t(height) + 1, 0) {
  for (int j = row0; j < row1; ++j)
    if (((j - row0) / block) % bands == band) {
      Local[size_t(j)] = int(Rows.size());
      Rows.push_back(j);
    }
  for (int j = 0; j < height; ++j) Before[size_t(j) + 1] = Before[size_t(j)] + (Local[size_t(j)] >= 0 ? 1 : 0);
}

bool BandRows::any(int lo, int hi) const {
  const int n = int(Local.size());
  lo = std::max(lo, 0);
  hi = std::min(hi, n - 1);
  return lo <= hi && Before[size_t(hi) + 1] > Before[size_t(lo)];
}

void LiveTally::publish(size_t band, const uint64_t figures[kFigures]) {
  for (int f = 0; f < kFigures; ++f) now[band * kFigures + size_t(f)].store(figures[f], std::memory_order_relaxed);
  for (int f = 0; f < kFigures; ++f) {
    uint64_t sum = 0;
    for (size_t b = 0; b < now.size() / kFigures; ++b) sum += now[b * kFigures + size_t(f)].load(std::memory_order_relaxed);
    uint64_t seen = peaks[f].load(std::memory_order_relaxed);
    while (sum > seen && !peaks[f].compare_exchange_weak(seen, sum, std::memory_order_relaxed)) {
    }
  }
}

} // namespace gatun
