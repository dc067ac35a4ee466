// Piecewise-linear transfer functions, clamped at the ends (as VTK's with Clamping on).
#include "gatun/Render.h"

#include <algorithm>
#include <cmath>

namespace gatun {
namespace {
template <typename Y, typename Lerp>
Y evaluate(const std::vector<double>& xs, const std::vector<Y>& ys, double s, Lerp lerp, Y empty) {
  if (xs.empty()) return empty;
  if (!(s > xs.front())) return ys.front(); // also NaN: the first node
  if (s >= xs.back()) return ys.back();
  size_t hi = size_t(std::upper_bound(xs.begin(), xs.end(), s) - xs.begin());
  size_t lo = hi - 1;
  double w = xs[hi] > xs[lo] ? (s - xs[lo]) / (xs[hi] - xs[lo]) : 0.0;
  return lerp(ys[lo], ys[hi], w);
}
} // namespace

std::array<double, 3> TransferFunction::color(double s) const {
  return evaluate<std::array<double, 3>>(
      colorX, colorRGB, s,
      [](const std::array<double, 3>& a, const std::array<double, 3>& b, double w) {
        return std::array<double, 3>{a[0] + (b[0] - a[0]) * w, a[1] + (b[1] - a[1]) * w, a[2] + (b[2] - a[2]) * w};
      },
      std::array<double, 3>{1, 1, 1});
}

double TransferFunction::opacityAt(double s) const {
  return evaluate<double>(opacityX, opacity, s, [](double a, double b, double w) { return a + (b - a) * w; }, 0.0);
}

bool TransferFunction::transparentOver(double lo, double hi) const {
  if (!(lo <= hi) || opacityAt(lo) != 0.0 || opacityAt(hi) != 0.0) return false;
  for (size_t k = 0; k < opacityX.size(); ++k)
    if (opacityX[k] > lo && opacityX[k] < hi && opacity[k] != 0.0) return false;
  return true;
}

namespace {
/// Whether every sample strictly between a and b lies within `tolerance` of the chord (a, b).
bool chordFits(const std::vector<double>& x, const std::vector<double>& y, int channels, double tolerance, size_t a,
               size_t b) {
  const double span = x[b] - x[a];
  for (size_t i = a + 1; i < b; ++i) {
    const double w = span > 0 ? (x[i] - x[a]) / span : 0.0;
    for (int c = 0; c < channels; ++c) {
      const double ya = y[a * size_t(channels) + size_t(c)], yb = y[b * size_t(channels) + size_t(c)];
      if (!(std::abs(ya + (yb - ya) * w - y[i * size_t(channels) + size_t(c)]) <= tolerance)) return false;
    }
  }
  return true;
}
} // namespace

std::vector<size_t> thinSamples(const std::vector<double>& x, const std::vector<double>& y, int channels,
                                double tolerance) {
  std::vector<size_t> keep;
  const size_t n = x.size();
  if (n == 0 || channels <= 0 || y.size() != n * size_t(channels)) return keep;
  keep.push_back(0);
  size_t a = 0;
  while (a + 1 < n) {
    // Extended while the chord fits: stopping at the first chord that does not (a longer one
    // might fit again, rarely) keeps the work at the sum of the segments' squared lengths.
    size_t b = a + 1;
    while (b + 1 < n && chordFits(x, y, channels, tolerance, a, b + 1)) ++b;
    keep.push_back(b);
    a = b;
  }
  return keep;
}

} // namespace gatun
