// Emission-absorption integration of one ray piece (VTK's unstructured model, see Render.h).
// The scalar is linear along the piece; the piece is split at every colour and opacity node, so
// colour and attenuation are linear on each sub-piece, where the integral is exact:
//   C = c_f (1 - Psi) + c_b (Psi - zeta),  A = 1 - zeta,  zeta = exp(-L (tau_f + tau_b) / 2),
// Psi the mean transmittance, in closed form through erfcx / Dawson's function with a series
// where front and back attenuation nearly match (where the closed form cancels).
#pragma once
#include "gatun/Render.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace gatun {

/// Premultiplied RGBA accumulated front to back.
struct Rgba {
  double r = 0, g = 0, b = 0, a = 0;
  /// this = this over (back): this is in front.
  void over(const Rgba& back) {
    const double t = 1.0 - a;
    r += t * back.r; g += t * back.g; b += t * back.b; a += t * back.a;
  }
  /// this = (front) over this: front is in front of what was accumulated.
  void under(const Rgba& front) {
    const double t = 1.0 - front.a;
    r = front.r + t * r; g = front.g + t * g; b = front.b + t * b; a = front.a + t * a;
  }
};

/// Mean transmittance over a piece with optical depths D = L tau_f and E = L tau_b at its ends.
/// The depths of nearly every piece take one of the two polynomials inline here, the others
/// meanTransmittanceFar().
inline double meanTransmittance(double D, double E);
double meanTransmittanceFar(double D, double E);

/// The transfer functions as linear pieces between the union of their nodes: a ray piece then
/// finds its interval once instead of searching each function at each end and for nodes between.
class LinearTransferFunction {
public:
  explicit LinearTransferFunction(const TransferFunction& tf);
  /// 0 for s <= the first node (and NaN), n for s >= the last of the n nodes, else the k with
  /// node[k - 1] <= s < node[k].
  int interval(double s) const {
    if (Nodes.size() > kFewNodes) return intervalOfMany(s);
    if (!(s > Few[0])) return 0; // also NaN, and no node at all: the first node's values
    // The usual few nodes: counting them has no branch to mispredict (the padding, NaN,
    // counts for nothing).
    int k = 0;
    for (int i = 0; i < kFewNodes; ++i) k += s >= Few[i] ? 1 : 0;
    return k;
  }
  /// Exact piece from sf (front) to sb (back), length L, both scalars in interval k.
  inline Rgba piece(int k, double sf, double sb, double L) const;
  const std::vector<double>& nodes() const { return Nodes; }

private:
  struct Linear {
    double x;              // where the values below are taken
    double rgb[3], dRgb[3]; // colour and its slope
    double tau, dTau;       // attenuation (opacity / unit distance) and its slope
  };
  int intervalOfMany(double s) const;
  size_t bucketOf(double s) const;
  static constexpr int kFewNodes = 8;
  std::vector<double> Nodes;
  double Few[kFewNodes];      // the nodes, when so few, padded with NaN (and +inf when none)
  std::vector<Linear> Pieces; // one per interval
  /// Many nodes: equal buckets of the scalar range, four per node, each with the number of
  /// nodes in the buckets before it, so that finding an interval is a lookup and a short scan.
  /// A binary search among ParaView's 51 colour nodes was 6% of a render there, and it runs for
  /// both ends of every piece and for every part of one that crosses nodes.
  std::vector<uint32_t> BucketStart;
  double BucketScale = 0; // buckets per unit of the scalar (0: one bucket)
};

/// Exact piece from s0 (at the front) to s1 (at the back), length L.
inline Rgba integrateExact(const LinearTransferFunction& tf, double s0, double s1, double L);
Rgba integrateExact(const TransferFunction& tf, double s0, double s1, double L);
/// The same for L > 0 and s0, s1 in different intervals k0, k1: split at the nodes between.
Rgba integrateAcrossNodes(const LinearTransferFunction& tf, double s0, double s1, double L, int k0, int k1);

/// Unit-distance sampling: samples at ray parameters (k + 1/2) step inside [t0, t1), scalar
/// linear from s0 at t0 to s1 at t1; each sample has opacity 1 - exp(-tau step) and colour rgb x
/// that.
Rgba integrateSampled(const TransferFunction& tf, double s0, double s1, double t0, double t1, double step);

// ---- inline: what every piece runs ----------------------------------------------------------

namespace detail {

/// 1 - exp(-x) for x >= 0, to the last digits also for tiny x. Below 0.02 (where the depths of
/// nearly every piece of a fine mesh lie) a Taylor polynomial: its first neglected term is under
/// 3e-17 of the result (expm1 there was 4% of a frame at 512^2 on 1.08M tetrahedra).
inline double oneMinusExp(double x) {
  if (!(x < 0.02)) return -std::expm1(-x);
  constexpr double k3 = 1.0 / 3, k5 = 1.0 / 5, k6 = 1.0 / 6, k7 = 1.0 / 7;
  return x * (1 - x * 0.5 * (1 - x * k3 * (1 - x * 0.25 * (1 - x * k5 * (1 - x * k6 * (1 - x * k7))))));
}

/// S = int_{-1/2}^{1/2} exp(-(g1 v + a v^2)) dv, where Psi = exp(-g0) S (see
/// meanTransmittance). The odd part of exp(-g1 v) integrates to 0, so
///   S = int exp(-a v^2) cosh(g1 v) dv = sum_(l,m) X^m Y^l / (m! (2l)! (2(m + l) + 1))
/// with X = -a/4, Y = g1^2/4: a fixed polynomial, with no chain of dependent steps as long as
/// a recurrence's. The coefficients of rows l < Rows, powers m < Cols:
template <int Rows, int Cols> struct CoshSeries {
  double c[Rows][Cols] = {};
  constexpr CoshSeries() {
    for (int l = 0; l < Rows; ++l)
      for (int m = 0; m < Cols; ++m) {
        double d = 2.0 * (m + l) + 1;
        for (int k = 2; k <= m; ++k) d *= k;
        for (int k = 2; k <= 2 * l; ++k) d *= k;
        c[l][m] = 1.0 / d;
      }
  }
};
/// For g1 <= 1/4, |a| <= 1/8 (|X| <= 1/32 and Y <= 1/64): each term left out is under 1.5e-17;
/// degree degree[l] in X at Y^l. (Wider depths: Optics.cpp.)
struct MiddleSeriesTerms {
  static constexpr int rows = 6, degree[rows] = {7, 6, 5, 3, 2, 0};
  static constexpr CoshSeries<rows, 8> coef{};
};

/// Horner in X of row l of the series S (its rows, degrees and coefficients), from degree m up
/// (unrolled: the compiler kept the loops). S is a type, not a reference to a table: with a
/// reference as the template argument the inliner's estimate of meanTransmittance() grew and
/// integrateExact() stopped being inlined into the casting loop (frames 2% slower).
template <typename S, int l, int m = 0> inline double seriesRow(double X) {
  if constexpr (m == S::degree[l]) return S::coef.c[l][m];
  else return S::coef.c[l][m] + X * seriesRow<S, l, m + 1>(X);
}

inline double middleSeries(double a, double g1) {
  const double X = -0.25 * a, Y = 0.25 * g1 * g1;
  using S = MiddleSeriesTerms;
  static_assert(S::rows == 6, "one row per power of Y");
  // The six rows are independent of each other; then Horner in Y.
  const double p0 = seriesRow<S, 0>(X), p1 = seriesRow<S, 1>(X), p2 = seriesRow<S, 2>(X), p3 = seriesRow<S, 3>(X),
               p4 = seriesRow<S, 4>(X), p5 = seriesRow<S, 5>(X);
  return p0 + Y * (p1 + Y * (p2 + Y * (p3 + Y * (p4 + Y * p5))));
}

} // namespace detail

double meanTransmittance(double D, double E) {
  // Psi = int_0^1 exp(-(D u + a u^2)) du with a = (E - D) / 2.
  const double a = 0.5 * (E - D);
  if (std::max(D, E) < 0.02) {
    // Small depths (most pieces of a fine mesh): Psi = sum_n (-1)^n / n! int_0^1 (D u + a u^2)^n du
    // to 4th order, error below 3e-11.
    // Multiplications by the reciprocals: divisions by the constants took most of its time.
    constexpr double k3 = 1.0 / 3, k5 = 1.0 / 5, k7 = 1.0 / 7, k9 = 1.0 / 9, k6 = 1.0 / 6, k24 = 1.0 / 24;
    const double D2 = D * D, a2 = a * a;
    const double i1 = D * 0.5 + a * k3;
    const double i2 = D2 * k3 + D * a * 0.5 + a2 * k5;
    const double i3 = D2 * D * 0.25 + D2 * a * (3 * k5) + D * a2 * 0.5 + a2 * a * k7;
    const double i4 = D2 * D2 * k5 + D2 * D * a * (2 * k3) + D2 * a2 * (6 * k7) + D * a2 * a * 0.5 + a2 * a2 * k9;
    return 1 - i1 + i2 * 0.5 - i3 * k6 + i4 * k24;
  }
  const double g1 = 0.5 * (D + E); // the mean depth
  if (g1 <= 0.25 && std::abs(a) <= 0.125) return std::exp(-(0.5 * D + 0.25 * a)) * detail::middleSeries(a, g1);
  return meanTransmittanceFar(D, E);
}

Rgba LinearTransferFunction::piece(int k, double sf, double sb, double L) const {
  Rgba out;
  if (!(L > 0)) return out;
  const Linear& p = Pieces[size_t(k)];
  // Offsets into the interval; none on the two unbounded ones, which are constant (and where a
  // NaN scalar lands: it takes the first node's values, as TransferFunction does).
  const bool bounded = k > 0 && size_t(k) < Nodes.size();
  const double df = bounded ? sf - p.x : 0.0, db = bounded ? sb - p.x : 0.0;
  const double tauF = std::max(0.0, p.tau + p.dTau * df), tauB = std::max(0.0, p.tau + p.dTau * db);
  const double D = L * tauF, E = L * tauB;
  if (D <= 0 && E <= 0) return out;
  const double psi = meanTransmittance(D, E);
  const double alpha = detail::oneMinusExp(0.5 * (D + E)); // 1 - zeta, exact for tiny depths
  const double zeta = 1.0 - alpha;
  // For optical depths near 1e-16 these differences lose relative digits, but their absolute
  // error stays ~1e-16, far below what any image can show.
  const double wf = 1.0 - psi, wb = psi - zeta;
  out.r = (p.rgb[0] + p.dRgb[0] * df) * wf + (p.rgb[0] + p.dRgb[0] * db) * wb;
  out.g = (p.rgb[1] + p.dRgb[1] * df) * wf + (p.rgb[1] + p.dRgb[1] * db) * wb;
  out.b = (p.rgb[2] + p.dRgb[2] * df) * wf + (p.rgb[2] + p.dRgb[2] * db) * wb;
  out.a = alpha;
  return out;
}

Rgba integrateExact(const LinearTransferFunction& tf, double s0, double s1, double L) {
  if (!(L > 0)) return Rgba{};
  const int k0 = tf.interval(s0), k1 = tf.interval(s1);
  if (k0 == k1) return tf.piece(k0, s0, s1, L); // no node between: nearly every piece
  return integrateAcrossNodes(tf, s0, s1, L, k0, k1);
}

} // namespace gatun
