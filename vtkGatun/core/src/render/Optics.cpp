#include "Optics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace gatun {
namespace {

/// erfcx(x) = exp(x^2) erfc(x) for x >= 0.
double erfcx(double x) {
  if (x < 25.0) return std::exp(x * x) * std::erfc(x);
  const double x2 = x * x; // asymptotic series
  return (1.0 / (x * std::sqrt(M_PI))) * (1.0 - 1.0 / (2 * x2) + 3.0 / (4 * x2 * x2) - 15.0 / (8 * x2 * x2 * x2));
}

/// Dawson's integral F(x) = exp(-x^2) int_0^x exp(t^2) dt, x >= 0 (Rybicki's method, h = 0.2).
double dawson(double x) {
  if (x < 0.2) { // F(x) = sum_n (-2 x^2)^n x / (1 3 5 ... (2n+1))
    double term = x, sum = x;
    for (int n = 1; n < 30 && std::abs(term) > 1e-18 * std::abs(sum); ++n) {
      term *= -2 * x * x / (2 * n + 1);
      sum += term;
    }
    return sum;
  }
  if (x > 50.0) {
    const double x2 = x * x;
    return 0.5 / x * (1 + 1 / (2 * x2) + 3 / (4 * x2 * x2));
  }
  const double h = 0.2;
  const int n0 = 2 * int(0.5 * x / h + 0.5);
  const double xp = x - n0 * h;
  double e1 = std::exp(2 * xp * h), e2 = e1 * e1, d1 = n0 + 1, d2 = d1 - 2, sum = 0;
  double c[40];
  for (int i = 0; i < 40; ++i) c[i] = std::exp(-((2 * i + 1) * h) * ((2 * i + 1) * h));
  for (int i = 0; i < 40; ++i, d1 += 2, d2 -= 2, e1 *= e2) sum += c[i] * (e1 / d1 + 1.0 / (d2 * e1));
  return 0.5641895835477563 * std::copysign(std::exp(-xp * xp), x) * sum; // 1/sqrt(pi)
}

/// int_0^1 u^k e^{-b u} du for k = 0..K (K <= 10).
void moments(double b, int K, double* m) {
  if (b > double(K) + 1.0) {
    const double eb = std::exp(-b);
    m[0] = -std::expm1(-b) / b;
    for (int k = 1; k <= K; ++k) m[k] = (k * m[k - 1] - eb) / b; // stable for b > k
    return;
  }
  // Power series sum_n (-b)^n / n! / (k + n + 1), all k at once (b <= 11: no overflow, and the
  // alternating terms lose at most ~5 digits of 16 at b = 11).
  for (int k = 0; k <= K; ++k) m[k] = 0;
  double term = 1;
  for (int n = 0; n < 80; ++n) {
    for (int k = 0; k <= K; ++k) m[k] += term / (k + n + 1);
    term *= -b / (n + 1);
    if (std::abs(term) < 1e-18) break;
  }
}

/// The series of detail::middleSeries() (Optics.h) to more terms, for g1 <= 1 and |a| <= 1/2
/// (|X| <= 1/8, Y <= 1/4), i.e. both depths up to 1: the terms left out add up to under
/// 1.3e-18, and S >= exp(-5/8) there. Degree degree[l] in X at Y^l.
struct WideSeriesTerms {
  static constexpr int rows = 8, degree[rows] = {10, 10, 9, 8, 6, 5, 3, 1};
  static constexpr detail::CoshSeries<rows, 11> coef{};
};

/// Rows l on, Horner in Y (the rows do not depend on one another).
template <int l = 0> double wideSeries(double X, double Y) {
  using S = WideSeriesTerms;
  if constexpr (l == S::rows - 1) return detail::seriesRow<S, l>(X);
  else return detail::seriesRow<S, l>(X) + Y * wideSeries<l + 1>(X, Y);
}

} // namespace

double meanTransmittanceFar(double D, double E) {
  const double a = 0.5 * (E - D);
  if (std::max(D, E) <= 1.0) {
    // Moderate depths beyond the middle polynomial's (Optics.h): the same series about the
    // middle of the piece, to more terms. It replaced a recurrence in the series' coefficients,
    // (n + 1) c_(n+1) = -(g1 c_n + 2 a c_(n-1)), up to 20 dependent steps of a multiply-add
    // each: 16% of `gatun render` of a 40,000-tetrahedron grid at 1280x1024, whose pieces are long.
    const double g1 = 0.5 * (D + E);
    return std::exp(-(0.5 * D + 0.25 * a)) * wideSeries(-0.25 * a, 0.25 * g1 * g1);
  }
  if (std::abs(a) < 0.05) {
    // exp(-a u^2) = sum_n (-a)^n u^(2n) / n!, with only as many terms as |a| needs for 1e-13.
    const double aa = std::abs(a);
    const int terms = aa < 1e-13 ? 0 : aa < 1e-6 ? 2 : aa < 1e-3 ? 3 : aa < 1e-2 ? 4 : 5;
    double m[11];
    moments(D, 2 * terms, m);
    double sum = m[0], coef = 1;
    for (int n = 1; n <= terms; ++n) {
      coef *= -a / n;
      sum += coef * m[2 * n];
    }
    return sum;
  }
  const double zeta = std::exp(-0.5 * (D + E));
  if (a > 0) {
    const double s = std::sqrt(a);
    return 0.5 * std::sqrt(M_PI) / s * (erfcx(D / (2 * s)) - zeta * erfcx(E / (2 * s)));
  }
  const double s = std::sqrt(-a);
  return (dawson(D / (2 * s)) - zeta * dawson(E / (2 * s))) / s;
}

LinearTransferFunction::LinearTransferFunction(const TransferFunction& tf) {
  Nodes = tf.colorX;
  Nodes.insert(Nodes.end(), tf.opacityX.begin(), tf.opacityX.end());
  std::sort(Nodes.begin(), Nodes.end());
  Nodes.erase(std::unique(Nodes.begin(), Nodes.end()), Nodes.end());
  for (int i = 0; i < kFewNodes; ++i)
    Few[i] = size_t(i) < Nodes.size() ? Nodes[size_t(i)] : std::numeric_limits<double>::quiet_NaN();
  if (Nodes.empty()) Few[0] = std::numeric_limits<double>::infinity(); // every s in interval 0
  if (Nodes.size() > kFewNodes) {
    const size_t buckets = 4 * Nodes.size();
    const double scale = double(buckets) / (Nodes.back() - Nodes.front());
    BucketScale = std::isfinite(scale) ? scale : 0.0; // a range that overflows, or too narrow
    BucketStart.assign(buckets, 0);
    for (double x : Nodes)
      if (const size_t b = bucketOf(x); b + 1 < buckets) ++BucketStart[b + 1];
    for (size_t b = 1; b < buckets; ++b) BucketStart[b] += BucketStart[b - 1];
  }
  // Interval k runs from node k - 1 to node k; both functions are linear on each, constant on
  // the two unbounded ones. Values and slopes come from the functions themselves.
  const size_t n = Nodes.size();
  Pieces.resize(n + 1);
  for (size_t k = 0; k <= n; ++k) {
    Linear& p = Pieces[k];
    const bool bounded = k > 0 && k < n;
    p.x = n == 0 ? 0.0 : k == 0 ? Nodes[0] : Nodes[k - 1];
    const double x1 = bounded ? Nodes[k] : p.x, w = bounded ? x1 - p.x : 1.0;
    const auto c0 = tf.color(p.x), c1 = tf.color(x1);
    for (int i = 0; i < 3; ++i) {
      p.rgb[i] = c0[i];
      p.dRgb[i] = bounded ? (c1[i] - c0[i]) / w : 0.0;
    }
    p.tau = tf.opacityAt(p.x) / tf.unitDistance;
    p.dTau = bounded ? (tf.opacityAt(x1) / tf.unitDistance - p.tau) / w : 0.0;
  }
}

/// A scalar's bucket: rounded subtraction and multiplication are monotone, so a node in an
/// earlier bucket than s is below s, one in a later bucket above it, whatever the rounding.
size_t LinearTransferFunction::bucketOf(double s) const {
  const double b = (s - Nodes.front()) * BucketScale;
  const size_t last = BucketStart.size() - 1;
  // (b >= 0 here, or NaN where a node is infinite and the scale 0: with a first node at -inf
  // every scalar lands in the last bucket, with a last one at +inf only that node does; either
  // way the buckets keep the order of the scalars.)
  return b < double(last) ? size_t(b) : last;
}

int LinearTransferFunction::intervalOfMany(double s) const {
  if (!(s > Nodes.front())) return 0; // also NaN
  if (s >= Nodes.back()) return int(Nodes.size());
  // The nodes before s's bucket are all below s; those of its own bucket are counted (the scan
  // stops at the last node at the latest, which is above s).
  size_t k = BucketStart[bucketOf(s)];
  while (Nodes[k] <= s) ++k;
  return int(k);
}

Rgba integrateAcrossNodes(const LinearTransferFunction& tf, double s0, double s1, double L, int k0, int k1) {
  // Split at the nodes strictly between s0 and s1, from s0 towards s1; each part lies in one
  // interval, found from its middle.
  const std::vector<double>& x = tf.nodes();
  const int step = k1 > k0 ? 1 : -1;
  Rgba acc;
  double prevS = s0, prevW = 0;
  const double ds = s1 - s0;
  for (int j = k1 > k0 ? k0 : k0 - 1;; j += step) {
    const bool last = k1 > k0 ? j >= k1 : j < k1;
    const double s = last ? s1 : x[size_t(j)];
    if (!last && !(k1 > k0 ? (s > s0 && s < s1) : (s < s0 && s > s1))) continue;
    const double w = last ? 1.0 : (s - s0) / ds;
    acc.over(tf.piece(tf.interval(0.5 * (prevS + s)), prevS, s, (w - prevW) * L));
    prevS = s;
    prevW = w;
    if (last) break;
  }
  return acc;
}

Rgba integrateExact(const TransferFunction& tf, double s0, double s1, double L) {
  return integrateExact(LinearTransferFunction(tf), s0, s1, L);
}

Rgba integrateSampled(const TransferFunction& tf, double s0, double s1, double t0, double t1, double step) {
  Rgba acc;
  if (!(t1 > t0) || !(step > 0)) return acc;
  // Samples at the middles of the steps, (k + 1/2) step, not at their starts: none at t = 0, the
  // near plane, where segments it clips start and segments just behind it end, at rounding's
  // length (a sample there was taken or not by an ulp: the render fuzzer, 1.25 levels). A
  // sample then also stands for its step's middle. The first is the first at or after t0,
  // whatever the division rounded to, so adjacent pieces share no sample and lose none. The
  // tests' oracle (samplePieces) repeats these three lines on purpose: it reads no engine code.
  double k = std::ceil(t0 / step - 0.5);
  if ((k + 0.5) * step < t0) ++k;
  else if ((k - 0.5) * step >= t0) --k;
  for (double t = (k + 0.5) * step; t < t1; t = (++k + 0.5) * step) {
    const double s = s0 + (s1 - s0) * (t - t0) / (t1 - t0);
    const double tau = tf.opacityAt(s) / tf.unitDistance;
    const double alpha = -std::expm1(-tau * step);
    const auto c = tf.color(s);
    Rgba smp{c[0] * alpha, c[1] * alpha, c[2] * alpha, alpha};
    acc.over(smp);
  }
  return acc;
}

} // namespace gatun
