#include "Optics.h"

#include <algorithm>
#include <cmath>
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

} // namespace

double meanTransmittance(double D, double E) {
  // Psi = int_0^1 exp(-(D u + a u^2)) du with a = (E - D) / 2.
  const double a = 0.5 * (E - D);
  if (std::max(D, E) < 0.02) {
    // Small depths (most pieces of a fine mesh): Psi = sum_n (-1)^n / n! int_0^1 (D u + a u^2)^n du
    // to 4th order, error below 3e-11.
    const double D2 = D * D, a2 = a * a;
    const double i1 = D / 2 + a / 3;
    const double i2 = D2 / 3 + D * a / 2 + a2 / 5;
    const double i3 = D2 * D / 4 + 3 * D2 * a / 5 + D * a2 / 2 + a2 * a / 7;
    const double i4 = D2 * D2 / 5 + 2 * D2 * D * a / 3 + 6 * D2 * a2 / 7 + D * a2 * a / 2 + a2 * a2 / 9;
    return 1 - i1 + i2 / 2 - i3 / 6 + i4 / 24;
  }
  if (std::max(D, E) <= 1.0) {
    // Moderate depths (nearly every piece of a real mesh): 6-point Gauss-Legendre of the smooth
    // integrand; the error term (n!)^4 / ((2n+1) ((2n)!)^3) max|f^(12)| is below 2e-16 here.
    static const double x[6] = {0.033765242898423987, 0.16939530676686775, 0.38069040695840156,
                                0.61930959304159844,  0.83060469323313225, 0.96623475710157601};
    static const double w[6] = {0.085662246189585178, 0.18038078652406930, 0.23395696728634552,
                                0.23395696728634552,  0.18038078652406930, 0.085662246189585178};
    double sum = 0;
    for (int i = 0; i < 6; ++i) sum += w[i] * std::exp(-(D * x[i] + a * x[i] * x[i]));
    return sum;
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

namespace {

/// Whether a transfer-function node lies strictly between lo and hi (nodes are sorted).
bool nodeBetween(const std::vector<double>& xs, double lo, double hi) {
  auto it = std::upper_bound(xs.begin(), xs.end(), lo);
  return it != xs.end() && *it < hi;
}

/// Breakpoints of the transfer functions strictly between s0 and s1, ordered from s0 to s1.
void breakpoints(const TransferFunction& tf, double s0, double s1, std::vector<double>& out) {
  out.clear();
  const double lo = std::min(s0, s1), hi = std::max(s0, s1);
  for (const auto* xs : {&tf.colorX, &tf.opacityX})
    for (double x : *xs)
      if (x > lo && x < hi) out.push_back(x);
  if (s0 <= s1) std::sort(out.begin(), out.end());
  else std::sort(out.begin(), out.end(), std::greater<double>());
}

Rgba piece(const TransferFunction& tf, double sf, double sb, double L) {
  Rgba out;
  if (!(L > 0)) return out;
  const double tauF = tf.opacityAt(sf) / tf.unitDistance, tauB = tf.opacityAt(sb) / tf.unitDistance;
  const double D = L * tauF, E = L * tauB;
  if (D <= 0 && E <= 0) return out;
  const auto cf = tf.color(sf), cb = tf.color(sb);
  const double psi = meanTransmittance(D, E);
  const double alpha = -std::expm1(-0.5 * (D + E)); // 1 - zeta, exact for tiny depths
  const double zeta = 1.0 - alpha;
  // For optical depths near 1e-16 these differences lose relative digits, but their absolute
  // error stays ~1e-16, far below what any image can show.
  const double wf = 1.0 - psi, wb = psi - zeta;
  out.r = cf[0] * wf + cb[0] * wb;
  out.g = cf[1] * wf + cb[1] * wb;
  out.b = cf[2] * wf + cb[2] * wb;
  out.a = alpha;
  return out;
}

} // namespace

Rgba integrateExact(const TransferFunction& tf, double s0, double s1, double L) {
  Rgba acc;
  if (!(L > 0)) return acc;
  const double lo = std::min(s0, s1), hi = std::max(s0, s1);
  if (!nodeBetween(tf.colorX, lo, hi) && !nodeBetween(tf.opacityX, lo, hi)) return piece(tf, s0, s1, L);
  thread_local std::vector<double> bp;
  breakpoints(tf, s0, s1, bp);
  double prevS = s0, prevW = 0;
  const double ds = s1 - s0;
  for (size_t i = 0; i <= bp.size(); ++i) {
    const double s = i < bp.size() ? bp[i] : s1;
    const double w = i < bp.size() ? (s - s0) / ds : 1.0;
    acc.over(piece(tf, prevS, s, (w - prevW) * L));
    prevS = s;
    prevW = w;
  }
  return acc;
}

Rgba integrateSampled(const TransferFunction& tf, double s0, double s1, double t0, double t1, double step) {
  Rgba acc;
  if (!(t1 > t0) || !(step > 0)) return acc;
  double k = std::ceil(t0 / step);
  for (double t = k * step; t < t1; t = (++k) * step) {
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
