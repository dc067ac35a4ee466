// The closed-form integrator against brute-force quadrature, on the hard cases: tiny and huge
// optical depths, front and back attenuation nearly equal, opacity nodes that are not colour nodes.
#include "render/Optics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

using namespace gatun;

namespace {
// Composite Simpson on [0,1] with n intervals, in long double.
long double psiBrute(long double D, long double E, int n = 20000) {
  auto f = [&](long double u) { return std::exp(-(D * u + 0.5L * (E - D) * u * u)); };
  long double h = 1.0L / n, s = f(0) + f(1);
  for (int i = 1; i < n; ++i) s += f(i * h) * (i % 2 ? 4 : 2);
  return s * h / 3;
}
} // namespace

TEST(Optics, MeanTransmittanceMatchesQuadrature) {
  const double depths[] = {0, 1e-9, 1e-6, 1e-3, 0.1, 0.5, 1, 2, 5, 10, 30, 100};
  for (double D : depths)
    for (double E : depths) {
      for (double eps : {0.0, 1e-12, 1e-7, 1e-3, 0.09, 0.11}) {
        double e = E + eps;
        double got = meanTransmittance(D, e);
        double ref = double(psiBrute(D, e));
        EXPECT_NEAR(got, ref, 1e-9 * std::max(1.0, ref) + 1e-12) << "D=" << D << " E=" << e;
        EXPECT_TRUE(std::isfinite(got));
      }
    }
}

TEST(Optics, MeanTransmittanceModerateDepthsToRounding) {
  // The range nearly every piece of a real mesh falls in (the larger depth from 0.02 to 1),
  // where the series about the middle is used: it must be as good as double rounding, not just 1e-9.
  for (double D = 0; D <= 1.0; D += 0.0625)
    for (double E = 0; E <= 1.0; E += 0.0625)
      for (double eps : {0.0, 1e-9, 0.017}) {
        const double e = std::min(1.0, E + eps);
        if (std::max(D, e) < 0.02) continue; // the 4th-order expansion (3e-11), tested above
        const double ref = double(psiBrute(D, e));
        EXPECT_NEAR(meanTransmittance(D, e), ref, 4e-15 * ref) << "D=" << D << " E=" << e;
      }
}

TEST(Optics, MeanTransmittanceAtTheEdgesOfTheMiddlePolynomial) {
  // Mean depth g = (D + E) / 2 up to 1/4 and |E - D| / 2 up to 1/8 take a fixed polynomial (its
  // truncation is worst at the corners of that range); just outside, the recurrence. Both must be
  // quadrature to rounding on either side of every edge.
  for (double g : {0.01, 0.1, 0.2499999, 0.25, 0.2500001, 0.3})
    for (double a : {-0.1250001, -0.125, -0.1249999, -0.06, 0.0, 1e-9, 0.06, 0.1249999, 0.125, 0.1250001}) {
      const double D = g - a, E = g + a;
      if (D < 0 || E < 0 || std::max(D, E) < 0.02) continue;
      const double ref = double(psiBrute(D, E));
      EXPECT_NEAR(meanTransmittance(D, E), ref, 4e-15 * ref) << "D=" << D << " E=" << E;
    }
}

TEST(Optics, MeanTransmittanceAtTheEdgesOfTheWidePolynomial) {
  // Both depths up to 1 take the wider polynomial (its truncation is worst where the mean depth
  // is 1 or the depths differ by 1); just above, a series in the moments or the closed forms.
  // Quadrature to rounding on either side of the edge, and at random points inside.
  const double up = std::nextafter(1.0, 2.0), down = std::nextafter(1.0, 0.0);
  std::vector<std::pair<double, double>> cases;
  for (double edge : {down, 1.0, up})
    for (double other : {0.0, 1e-9, 0.02, 0.5, 0.9, down, 1.0, up}) {
      cases.push_back({edge, other});
      cases.push_back({other, edge});
    }
  std::mt19937_64 rng(7); // (the same points every run, as the other tests' generators)
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int i = 0; i < 200; ++i) cases.push_back({uniform(rng), uniform(rng)});
  for (const auto& [D, E] : cases) {
    if (std::max(D, E) < 0.02) continue;
    const double ref = double(psiBrute(D, E));
    EXPECT_NEAR(meanTransmittance(D, E), ref, 4e-15 * ref) << "D=" << D << " E=" << E;
  }
}

TEST(Optics, OpacityOfAPieceToRounding) {
  // A piece's opacity is 1 - exp(-L (tau_f + tau_b) / 2): below a depth of 0.02 from a Taylor
  // polynomial, above from expm1; on both sides of the switch it must be expm1 to rounding,
  // relative, also for depths near 1e-300 (where 1 - exp would give 0).
  TransferFunction tf;
  tf.colorX = {0, 1};
  tf.colorRGB = {{1, 1, 1}, {1, 1, 1}};
  tf.opacityX = {0, 1};
  tf.opacity = {1, 1};
  tf.unitDistance = 1;
  const LinearTransferFunction linear(tf);
  for (double L : {1e-300, 1e-20, 1e-9, 1e-4, 0.0199, 0.019999999, 0.02, 0.020000001, 0.03, 0.5, 3.0}) {
    const double ref = -std::expm1(-L);
    const Rgba c = linear.piece(linear.interval(0.5), 0.5, 0.5, L);
    EXPECT_NEAR(c.a, ref, 4e-16 * ref) << "L=" << L;
  }
}

TEST(Optics, IntervalOfAScalar) {
  // interval(s): 0 at or below the first node (and for NaN), n at or above the last of the n
  // nodes, else k with node[k - 1] <= s < node[k]; the same for few nodes (counted) and many
  // (searched), at the nodes themselves and between them.
  for (int n : {1, 2, 5, 16, 17, 40}) {
    TransferFunction tf;
    for (int i = 0; i < n; ++i) {
      tf.colorX.push_back(i * 0.5);
      tf.colorRGB.push_back({1, 1, 1});
    }
    tf.opacityX = {tf.colorX.front()};
    tf.opacity = {1};
    const LinearTransferFunction linear(tf);
    ASSERT_EQ(linear.nodes().size(), size_t(n));
    auto expected = [&](double v) {
      if (!(v > linear.nodes().front())) return 0;
      int k = 0;
      while (k < n && linear.nodes()[size_t(k)] <= v) ++k;
      return k;
    };
    for (double v = -1.0; v <= 0.5 * n + 1; v += 0.125) EXPECT_EQ(linear.interval(v), expected(v)) << n << " nodes, s=" << v;
    EXPECT_EQ(linear.interval(std::nan("")), 0);
    EXPECT_EQ(linear.interval(0.0), 0);
    EXPECT_EQ(linear.interval(1e300), n);
  }
}

TEST(Optics, HugeDepthsStayFinite) {
  for (double D : {1e3, 1e5, 1e7})
    for (double E : {0.0, 1.0, 1e3, 1e7}) {
      double p = meanTransmittance(D, E);
      EXPECT_TRUE(std::isfinite(p));
      EXPECT_GT(p, 0);
      EXPECT_LE(p, 1.0 / std::min(D, E > 0 ? E : D) * 2.5 + 1e-300);
    }
}

namespace {
TransferFunction makeTf() {
  TransferFunction tf;
  tf.colorX = {0, 1};
  tf.colorRGB = {{1, 0, 0}, {0, 0, 1}};
  tf.opacityX = {0, 0.3, 0.35, 1}; // opacity breakpoints that are not colour breakpoints
  tf.opacity = {0, 0.9, 0.05, 0.5};
  tf.unitDistance = 0.5;
  return tf;
}

// Brute force: fine Riemann sum of the emission-absorption integral.
Rgba bruteForce(const TransferFunction& tf, double s0, double s1, double L, int n = 400000) {
  Rgba acc;
  double T = 1;
  double dt = L / n;
  for (int i = 0; i < n; ++i) {
    double s = s0 + (s1 - s0) * (i + 0.5) / n;
    double tau = tf.opacityAt(s) / tf.unitDistance;
    auto c = tf.color(s);
    double a = -std::expm1(-tau * dt);
    acc.r += T * c[0] * a; acc.g += T * c[1] * a; acc.b += T * c[2] * a;
    T *= 1 - a;
  }
  acc.a = 1 - T;
  return acc;
}
} // namespace

TEST(Optics, ExactPieceMatchesBruteForce) {
  TransferFunction tf = makeTf();
  for (double L : {1e-4, 0.1, 1.0, 5.0})
    for (auto se : std::vector<std::pair<double, double>>{{0, 1}, {1, 0}, {0.31, 0.34}, {0.2, 0.2}, {-1, 2}}) {
      Rgba got = integrateExact(tf, se.first, se.second, L);
      Rgba ref = bruteForce(tf, se.first, se.second, L);
      EXPECT_NEAR(got.r, ref.r, 2e-6) << L << " " << se.first << " " << se.second;
      EXPECT_NEAR(got.b, ref.b, 2e-6);
      EXPECT_NEAR(got.a, ref.a, 2e-6);
    }
}

TEST(Optics, SplittingAPieceChangesNothing) {
  // Integrating [s0, s1] at once equals compositing its two halves: pieces compose exactly.
  TransferFunction tf = makeTf();
  Rgba whole = integrateExact(tf, 0.1, 0.9, 2.0);
  Rgba front = integrateExact(tf, 0.1, 0.5, 1.0);
  front.over(integrateExact(tf, 0.5, 0.9, 1.0));
  EXPECT_NEAR(whole.r, front.r, 1e-12);
  EXPECT_NEAR(whole.a, front.a, 1e-12);
  // And the back-to-front accumulation ("under") gives the same.
  Rgba back = integrateExact(tf, 0.5, 0.9, 1.0);
  back.under(integrateExact(tf, 0.1, 0.5, 1.0));
  EXPECT_NEAR(whole.b, back.b, 1e-12);
  EXPECT_NEAR(whole.a, back.a, 1e-12);
}

namespace {
// The largest distance, over every sample and channel, between the samples and the linear
// interpolant of the kept ones.
double thinningError(const std::vector<double>& x, const std::vector<double>& y, int channels,
                     const std::vector<size_t>& keep) {
  double worst = 0;
  for (size_t k = 0; k + 1 < keep.size(); ++k)
    for (size_t i = keep[k]; i <= keep[k + 1]; ++i) {
      const size_t a = keep[k], b = keep[k + 1];
      const double w = (x[i] - x[a]) / (x[b] - x[a]);
      for (int c = 0; c < channels; ++c) {
        const double ya = y[a * size_t(channels) + size_t(c)], yb = y[b * size_t(channels) + size_t(c)];
        worst = std::max(worst, std::abs(ya + (yb - ya) * w - y[i * size_t(channels) + size_t(c)]));
      }
    }
  return worst;
}
} // namespace

TEST(TransferFunctionThinning, KeepsExactlyTheKinksOfAPiecewiseLinearFunction) {
  // Dense samples of a function linear between x = 0, 0.3, 0.55, 1 (its kinks on samples).
  std::vector<double> x, y;
  for (int i = 0; i <= 100; ++i) {
    const double s = i / 100.0;
    x.push_back(s);
    y.push_back(s < 0.3 ? 2 * s : s < 0.55 ? 0.6 - 1.5 * (s - 0.3) : 0.225 + 0.5 * (s - 0.55));
  }
  const std::vector<size_t> keep = thinSamples(x, y, 1, 1e-9);
  EXPECT_EQ(keep, (std::vector<size_t>{0, 30, 55, 100}));
}

TEST(TransferFunctionThinning, SmoothColoursStayWithinTheTolerance) {
  // Three smooth channels (curved like a diverging colour map), densely sampled.
  std::vector<double> x, y;
  const int n = 4096;
  for (int i = 0; i < n; ++i) {
    const double s = double(i) / (n - 1);
    x.push_back(s);
    y.push_back(0.5 + 0.4 * std::sin(3 * s));
    y.push_back(std::exp(-8 * (s - 0.5) * (s - 0.5)));
    y.push_back(0.2 + 0.6 * s * s);
  }
  size_t previous = 0;
  for (double tol : {1e-2, 1e-3, 0.1 / 255, 1e-5}) {
    const std::vector<size_t> keep = thinSamples(x, y, 3, tol);
    ASSERT_GE(keep.size(), 2u);
    EXPECT_EQ(keep.front(), 0u);
    EXPECT_EQ(keep.back(), size_t(n - 1));
    EXPECT_LE(thinningError(x, y, 3, keep), tol) << tol;
    EXPECT_LT(keep.size(), size_t(n / 10)) << tol; // the point of it
    EXPECT_GE(keep.size(), previous) << tol;       // tighter: never fewer
    previous = keep.size();
  }
}

TEST(TransferFunctionThinning, DegenerateInputs) {
  EXPECT_TRUE(thinSamples({}, {}, 1, 1e-3).empty());
  EXPECT_EQ(thinSamples({0.5}, {1.0}, 1, 1e-3), (std::vector<size_t>{0}));
  EXPECT_EQ(thinSamples({0, 1}, {0, 1}, 1, 1e-3), (std::vector<size_t>{0, 1}));
  EXPECT_TRUE(thinSamples({0, 1}, {0, 1, 2}, 1, 1e-3).empty()); // y of the wrong size
  // A NaN sample never lies on a chord: it is kept, with its neighbours.
  const std::vector<size_t> keep = thinSamples({0, 1, 2, 3, 4}, {0, 1, std::nan(""), 3, 4}, 1, 1e-3);
  EXPECT_EQ(keep, (std::vector<size_t>{0, 1, 2, 3, 4}));
}

TEST(Optics, IntervalOfManyNodesMatchesTheDefinition) {
  // interval(s): 0 for s <= the first node (and NaN), n for s >= the last, else the number of
  // nodes <= s, whichever way it is found (up to 8 nodes by counting, more by a search): also
  // exactly on nodes, one ulp either side of them, with clustered nodes and at a large offset.
  auto reference = [](const std::vector<double>& x, double s) {
    if (!(s > x.front())) return 0;
    if (s >= x.back()) return int(x.size());
    return int(std::upper_bound(x.begin(), x.end(), s) - x.begin());
  };
  std::vector<std::vector<double>> sets;
  std::vector<double> uniform, clustered, offset, nine, huge, tiny, fromMinusInf, toInf;
  for (int i = 0; i < 51; ++i) uniform.push_back(37.35 + 4.79 * i);
  for (int i = 0; i < 40; ++i) clustered.push_back(i < 30 ? 1e-6 * i : 1.0 + i);
  for (int i = 0; i < 20; ++i) offset.push_back(1e9 + 1e-6 * i * i);
  for (int i = 0; i < 9; ++i) nine.push_back(i * 0.125);
  // A range that overflows a double, and one of a few denormals (their buckets' scale would
  // overflow): every scalar then lands in one bucket, found by the scan alone.
  for (int i = 0; i < 12; ++i) huge.push_back((i - 5.5) * 2.7e307);
  for (int i = 0; i < 12; ++i) tiny.push_back(i * 5e-324);
  // Infinite end nodes (the scale is 0 then, and some buckets NaN).
  for (int i = 0; i < 12; ++i) fromMinusInf.push_back(i == 0 ? -INFINITY : 0.5 * i);
  for (int i = 0; i < 12; ++i) toInf.push_back(i == 11 ? INFINITY : 0.5 * i);
  for (const auto& x : {uniform, clustered, offset, nine, huge, tiny, fromMinusInf, toInf}) {
    TransferFunction tf;
    tf.colorX = x;
    tf.colorRGB.assign(x.size(), {0.5, 0.5, 0.5});
    tf.opacityX = {x.front(), x.back()};
    tf.opacity = {0.1, 0.2};
    const LinearTransferFunction f(tf);
    ASSERT_EQ(f.nodes(), x);
    std::vector<double> probes = {std::nan(""), -INFINITY, INFINITY, x.front() - 1, x.back() + 1};
    for (double v : x) {
      probes.push_back(v);
      probes.push_back(std::nextafter(v, -INFINITY));
      probes.push_back(std::nextafter(v, INFINITY));
    }
    for (size_t i = 0; i + 1 < x.size(); ++i)
      for (int q = 1; q < 8; ++q) probes.push_back(x[i] + (x[i + 1] - x[i]) * q / 8);
    for (double s : probes) EXPECT_EQ(f.interval(s), reference(x, s)) << "s = " << s << " of " << x.size() << " nodes";
  }
}
