// Renderer tests. Two groups:
//  * ReferenceRenderer.* / ImageCompare.*: the float64 oracle (ReferenceRenderer.h) checked against
//    closed forms and hand values, and the comparison tools; they need no engine.
//  * RenderStream.*: gatun::renderStream (both integrators) against the oracle on the hard cases
//    of RenderMeshes.h. Built when a gatun_core source defines renderStream (CMake option
//    GATUN_RENDER_ENGINE_TESTS=AUTO, the default); otherwise one skipped placeholder test.
// Set GATUN_RENDER_TEST_DUMP=<dir> to write PPM / PFM images of every engine comparison.
#include "ImageCompare.h"
#include "ReferenceRenderer.h"
#include "RenderMeshes.h"
#include "TetGenShapes.h"
#include "gatun/Gatun.h"
#include "gatun/Render.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <vector>

using namespace gatun;
using namespace gatun::testing;

namespace {

constexpr double kLevel = 1.0 / 255;

// ---------------------------------------------------------------------------------------------
// Independent closed forms and brute force used to validate the oracle.

// Ray / axis-aligned box [lo, hi] clipping (slab method), restricted to [0, tMax].
bool slabClip(const Ray& r, const double lo[3], const double hi[3], double& t0, double& t1) {
  t0 = 0;
  t1 = r.tMax;
  for (int k = 0; k < 3; ++k) {
    if (r.direction[k] == 0) {
      if (r.origin[k] < lo[k] || r.origin[k] > hi[k]) return false;
      continue;
    }
    double a = (lo[k] - r.origin[k]) / r.direction[k], b = (hi[k] - r.origin[k]) / r.direction[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  return t1 > t0;
}

// int_0^L exp(-(p t + q t^2)) dt by composite Simpson in long double (smooth, moderate exponents).
long double gaussianIntegral(long double p, long double q, long double L, int n = 2000) {
  auto f = [&](long double t) { return std::exp(-(p * t + q * t * t)); };
  const long double h = L / n;
  long double s = f(0) + f(L);
  for (int i = 1; i < n; ++i) s += f(i * h) * (i % 2 ? 4 : 2);
  return s * h / 3;
}

// (1 - exp(-D)) / D - exp(-D), accurate for tiny D.
long double linearColourWeight(long double D) {
  if (D < 0.5L) {
    long double sum = 0, pw = D, fact = 2; // term n: (-1)^(n+1) n D^n / (n+1)!
    for (int n = 1; n < 40; ++n) {
      sum += ((n % 2) ? 1 : -1) * n * pw / fact;
      pw *= D;
      fact *= n + 2;
    }
    return sum;
  }
  return -std::expm1(-D) / D - std::exp(-D);
}

TransferFunction linearTf(double maxOpacity, double unitDistance) {
  // red = s, green = 0.5, blue = 1 - s; opacity = maxOpacity * s on [0, 1].
  TransferFunction tf;
  tf.colorX = {0, 1};
  tf.colorRGB = {{0, 0.5, 1}, {1, 0.5, 0}};
  tf.opacityX = {0, 1};
  tf.opacity = {0, maxOpacity};
  tf.unitDistance = unitDistance;
  return tf;
}

TransferFunction constantTf(std::array<double, 3> rgb, double opacity, double unitDistance) {
  TransferFunction tf;
  tf.colorX = {0};
  tf.colorRGB = {rgb};
  tf.opacityX = {0};
  tf.opacity = {opacity};
  tf.unitDistance = unitDistance;
  return tf;
}

double rel(double got, double want) { return std::abs(got - want) / std::max(std::abs(want), 1e-300); }

Mesh singleTetMesh(const double p[4][3], const std::vector<uint32_t>& tets = {0, 1, 2, 3}) {
  Mesh m;
  m.points.type = ScalarType::Float64;
  m.points.components = 3;
  m.points.bytes.resize(4 * 3 * 8);
  std::memcpy(m.points.bytes.data(), p, 4 * 3 * 8);
  m.tets = tets;
  return m;
}

[[maybe_unused]] double elapsed(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

} // namespace

// =============================================================================================
// The oracle's own tests (no engine needed).

TEST(ReferenceRenderer, GaussLegendreSubPieceMatchesClosedForms) {
  // Constant attenuation, colour linear from c0 to c1: C = c0 A + (c1 - c0) ((1 - e^-D) / D - e^-D).
  for (double D : {1e-6, 1e-4, 1e-2, 0.3, 1.0, 3.0, 17.0, 100.0, 1e4, 1e7}) {
    TransferFunction tf = linearTf(1.0, 1.0);
    tf.opacity = {0.5, 0.5}; // tau = 0.5 per unit
    const double L = D / 0.5;
    const RefRgba q = quadratureSubPiece(tf, 0, 1, L);
    const RefRgba p = integratePiece(tf, 0, 1, L);
    const long double A = -std::expm1(-(long double)D), w = linearColourWeight(D);
    EXPECT_LT(rel(double(q.a), double(A)), 1e-11) << "D=" << D; // quadrature of tau exp(-Phi)
    EXPECT_LT(rel(double(p.a), double(A)), 1e-15) << "D=" << D;
    EXPECT_LT(rel(double(p.r), double(w)), 1e-10) << "D=" << D;           // red 0 -> 1
    EXPECT_LT(rel(double(p.g), double(0.5L * A)), 1e-10) << "D=" << D;    // green constant
    EXPECT_LT(rel(double(p.b), double(A - w)), 1e-10) << "D=" << D;       // blue 1 -> 0
  }
  // Linear attenuation (0 -> tau1), constant colour: A = 1 - exp(-tau1 L / 2), C = c A.
  for (double D : {1e-6, 1e-3, 0.5, 2.0, 40.0, 1e3, 1e7}) {
    TransferFunction tf = constantTf({0.25, 0.5, 1.0}, 0, 1.0);
    tf.opacityX = {0, 1};
    tf.opacity = {0, 2.0};
    const double L = D; // Phi(L) = 2 L / 2
    const RefRgba p = integratePiece(tf, 0, 1, L);
    const long double A = -std::expm1(-(long double)D);
    EXPECT_LT(rel(double(p.a), double(A)), 1e-15) << "D=" << D;
    EXPECT_LT(rel(double(p.b), double(A)), 1e-10) << "D=" << D;
    EXPECT_LT(rel(double(p.r), double(0.25L * A)), 1e-10) << "D=" << D;
    const RefRgba back = integratePiece(tf, 1, 0, L); // the other way round: same alpha and colour
    EXPECT_LT(rel(double(back.a), double(A)), 1e-15);
    EXPECT_LT(rel(double(back.g), double(0.5L * A)), 1e-10);
  }
}

TEST(ReferenceRenderer, QuadratureNextToAZeroOfTheOpacity) {
  // tau(s) evaluated next to the node where the opacity reaches 0 has few correct digits; the
  // quadrature must neither chase that noise nor lose the (tiny) contribution.
  const TransferFunction tf = testTransferFunction(0.25);
  const RefRgba p = integratePiece(tf, 0.79999692698178704, 0.80000000000000004, 7.2029632194844281e-06);
  const long double tauA = tf.opacityAt(0.79999692698178704) / tf.unitDistance;
  EXPECT_NEAR(double(p.a), double(-std::expm1(-tauA * 7.2029632194844281e-06L / 2)), 1e-24);
  EXPECT_GT(double(p.r), 0);
  EXPECT_LT(double(p.r), double(p.a));
}

TEST(ReferenceRenderer, PieceSplitAndNodesComposeExactly) {
  const TransferFunction tf = testTransferFunction(0.3);
  for (double L : {1e-5, 0.2, 1.0, 7.0}) {
    const RefRgba whole = integratePiece(tf, -0.1, 1.2, L);
    // The same ray as two pieces meeting at s = 0.47 (not a node).
    std::vector<RefPiece> two(2);
    const double u = (0.47 + 0.1) / 1.3;
    two[0] = {0, u * L, -0.1, 0.47, 0};
    two[1] = {u * L, L, 0.47, 1.2, 1};
    const RefRgba split = integratePieces(tf, two);
    EXPECT_NEAR(double(whole.r), double(split.r), 1e-12);
    EXPECT_NEAR(double(whole.g), double(split.g), 1e-12);
    EXPECT_NEAR(double(whole.b), double(split.b), 1e-12);
    EXPECT_NEAR(double(whole.a), double(split.a), 1e-14);
  }
  // Against a fine Riemann sum of the model (midpoint, 1e6 steps), opacity nodes off colour nodes.
  const double L = 1.7;
  const RefRgba got = integratePiece(tf, 0.05, 0.95, L);
  long double T = 1, r = 0, g = 0, b = 0;
  const int n = 1000000;
  for (int i = 0; i < n; ++i) {
    const double s = 0.05 + 0.9 * (i + 0.5) / n;
    const long double a = -std::expm1(-(long double)tf.opacityAt(s) / tf.unitDistance * (L / n));
    const auto c = tf.color(s);
    r += T * c[0] * a; g += T * c[1] * a; b += T * c[2] * a;
    T *= 1 - a;
  }
  EXPECT_NEAR(double(got.r), double(r), 1e-6);
  EXPECT_NEAR(double(got.g), double(g), 1e-6);
  EXPECT_NEAR(double(got.b), double(b), 1e-6);
  EXPECT_NEAR(double(got.a), double(1 - T), 1e-6);
}

TEST(ReferenceRenderer, SampledModelByHand) {
  // Samples at the middles of the steps, each in the piece that holds it ([t0, t1)): pieces of
  // constant colour [0.6h, 3h) and [3h, 4h) hold the samples at 1.5h, 2.5h and at 3.5h; one at
  // 0.5h would be outside both.
  const double h = 0.1, tau = 0.8, alpha = -std::expm1(-tau * h);
  TransferFunction tf = linearTf(0.4, 0.5); // opacity 0.4 s per 0.5: tau = 0.8 at s = 1
  std::vector<RefPiece> pieces(2);
  pieces[0] = {0.6 * h, 3 * h, 1, 1, 0};
  pieces[1] = {3 * h, 4 * h, 1, 1, 1};
  const RefRgba c = samplePieces(tf, pieces, h);
  const double a = 1 - std::pow(1 - alpha, 3);
  EXPECT_NEAR(double(c.a), a, 1e-15);
  EXPECT_NEAR(double(c.r), a, 1e-15); // red = s = 1
  EXPECT_NEAR(double(c.g), 0.5 * a, 1e-15);
  EXPECT_NEAR(double(c.b), 0, 1e-15);
  // Two colours, front one first: s = 0.5 then s = 1, two samples then one.
  pieces[0].s0 = pieces[0].s1 = 0.5;
  const double a0 = -std::expm1(-0.5 * tau * h), front = 1 - std::pow(1 - a0, 2);
  const RefRgba two = samplePieces(tf, pieces, h);
  EXPECT_NEAR(double(two.r), 0.5 * front + (1 - front) * alpha, 1e-15);
  EXPECT_NEAR(double(two.a), 1 - (1 - front) * (1 - alpha), 1e-15);
}

TEST(ReferenceRenderer, SingleTetrahedronByHand) {
  const double p[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const std::array<double, 3> rgb{0.3, 0.6, 0.9};
  for (bool inverted : {false, true})
    for (double unit : {1e5, 0.25, 1e-6}) {
      Mesh m = singleTetMesh(p, inverted ? std::vector<uint32_t>{1, 0, 2, 3} : std::vector<uint32_t>{0, 1, 2, 3});
      const TransferFunction tf = constantTf(rgb, 0.5, unit);
      const double tau = 0.5 / unit;
      struct Case { Camera cam; double chord; };
      std::vector<Case> cases = {
          // Along -z through (0.25, 0.25): z from 0.5 down to 0.
          {makeCamera({0.25, 0.25, 5}, {0.25, 0.25, 0}, {0, 1, 0}, true, 1, 1, 1), 0.5},
          // Along +x through (y, z) = (0.1, 0.2): x from 0 to 0.7.
          {makeCamera({-3, 0.1, 0.2}, {0, 0.1, 0.2}, {0, 0, 1}, true, 1, 1, 1), 0.7},
          // Perspective, 1 pixel: from (1, 1, 1) towards (0.1, 0.1, 0.1): enters at x+y+z = 1.
          {makeCamera({1, 1, 1}, {0.1, 0.1, 0.1}, {0, 0, 1}, false, 30, 1, 1), std::sqrt(3.0) * (1.0 / 3 - 0.0)},
      };
      for (const Case& c : cases) {
        const std::vector<double> s(4, 0.4);
        const Image im = renderReference(m, s, c.cam, tf);
        const double A = -std::expm1(-tau * c.chord);
        ASSERT_EQ(im.rgba.size(), 4u);
        EXPECT_LT(rel(im.rgba[3], A), 1e-6) << "unit " << unit;
        for (int k = 0; k < 3; ++k) EXPECT_LT(rel(im.rgba[k], rgb[size_t(k)] * A), 1e-6);
        const Image ic = renderReferenceCells(m, {0.4}, c.cam, tf);
        EXPECT_EQ(ic.rgba, im.rgba);
      }
    }
}

TEST(ReferenceRenderer, ClippingMatchesBruteForceInsideTest) {
  // Random tetrahedra and rays: entry / exit against bisection on a barycentric inside test, and the
  // scalar at both ends against direct barycentric interpolation.
  uint64_t state = 12345;
  auto rnd = [&]() { state = state * 6364136223846793005ULL + 1442695040888963407ULL; return double(state >> 11) / 9007199254740992.0; };
  int hits = 0;
  for (int trial = 0; trial < 400; ++trial) {
    double p[4][3];
    for (auto& v : p)
      for (double& x : v) x = rnd() * 2 - 1;
    Mesh m = singleTetMesh(p);
    const std::vector<double> s = {rnd(), rnd(), rnd(), rnd()};
    ReferenceScene scene(m, s, ScalarLocation::Points);
    if (scene.zeroVolumeTets()) continue;
    Ray ray;
    double d[3] = {rnd() - 0.5, rnd() - 0.5, rnd() - 0.5}, n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (int k = 0; k < 3; ++k) { ray.direction[k] = d[k] / n; ray.origin[k] = -1.5 * ray.direction[k] + 0.3 * (rnd() - 0.5); }
    ray.tMax = trial % 3 == 0 ? 1.6 : 4.0; // sometimes the ray ends inside
    if (trial % 5 == 0) for (int k = 0; k < 3; ++k) ray.origin[k] = 0.25 * (p[0][k] + p[1][k] + p[2][k] + p[3][k]); // starts inside
    // Barycentric coordinates by Cramer's rule.
    auto bary = [&](const double x[3], double l[4]) {
      auto det = [](const double a[3], const double b[3], const double c[3]) {
        return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
      };
      double e[3][3], q[3];
      for (int k = 0; k < 3; ++k) { e[0][k] = p[1][k] - p[0][k]; e[1][k] = p[2][k] - p[0][k]; e[2][k] = p[3][k] - p[0][k]; q[k] = x[k] - p[0][k]; }
      const double D = det(e[0], e[1], e[2]);
      l[1] = det(q, e[1], e[2]) / D; l[2] = det(e[0], q, e[2]) / D; l[3] = det(e[0], e[1], q) / D;
      l[0] = 1 - l[1] - l[2] - l[3];
    };
    auto at = [&](double t, double x[3]) { for (int k = 0; k < 3; ++k) x[k] = ray.origin[k] + t * ray.direction[k]; };
    auto inside = [&](double t) {
      double x[3], l[4];
      at(t, x);
      bary(x, l);
      return l[0] >= 0 && l[1] >= 0 && l[2] >= 0 && l[3] >= 0;
    };
    const int N = 4000;
    double t0 = -1, t1 = -1;
    for (int i = 0; i <= N; ++i) {
      const double t = ray.tMax * i / N;
      if (inside(t)) { if (t0 < 0) t0 = t; t1 = t; }
    }
    const std::vector<RefPiece> ps = scene.pieces(ray);
    if (t0 < 0) { EXPECT_TRUE(ps.empty() || ps[0].t1 - ps[0].t0 < 2 * ray.tMax / N); continue; }
    ASSERT_EQ(ps.size(), 1u) << trial;
    auto refine = [&](double a, double b) { // a inside status differs from b
      const bool ia = inside(a);
      for (int it = 0; it < 200; ++it) { const double mm = 0.5 * (a + b); (inside(mm) == ia ? a : b) = mm; }
      return 0.5 * (a + b);
    };
    const double step = ray.tMax / N;
    const double in = t0 == 0 ? 0 : refine(t0 - step, t0), out = t1 >= ray.tMax ? ray.tMax : refine(t1, t1 + step);
    EXPECT_NEAR(ps[0].t0, in, 1e-9) << trial;
    EXPECT_NEAR(ps[0].t1, out, 1e-9) << trial;
    for (int e = 0; e < 2; ++e) {
      double x[3], l[4];
      at(e ? ps[0].t1 : ps[0].t0, x);
      bary(x, l);
      double want = 0;
      for (int k = 0; k < 4; ++k) want += l[k] * s[size_t(k)];
      EXPECT_NEAR(e ? ps[0].s1 : ps[0].s0, want, 1e-9) << trial;
    }
    ++hits;
  }
  EXPECT_GT(hits, 100);
}

TEST(ReferenceRenderer, BoxSxAlongXClosedForm) {
  // s = x, opacity = a s, red = s: along +x, Phi(x) = k x^2 / 2 with k = a / unitDistance, and
  //   A = 1 - exp(-k/2),  red = sqrt(pi / (2k)) erf(sqrt(k/2)) - exp(-k/2),  green = A / 2,
  //   blue = A - red. Along -x: the same A, green = A / 2, red + blue = A.
  for (int n : {2, 16}) {
    const Mesh m = boxSx(n);
    const std::vector<double> s = pointValues(m, "s");
    ReferenceScene scene(m, s, ScalarLocation::Points);
    for (double k : {0.01, 1.0, 6.0}) {
      const TransferFunction tf = linearTf(0.8, 0.8 / k);
      const double A = -std::expm1(-k / 2);
      const double red = std::sqrt(M_PI / (2 * k)) * std::erf(std::sqrt(k / 2)) - std::exp(-k / 2);
      for (bool aligned : {false, true})
        for (int dir : {+1, -1}) {
          // Generic: 24 x 24 pixels, centres at 0.5 + (i - 11.5) 0.05 (never on a face or the
          // silhouette). Aligned: 32 x 32, centres at i / 32 (rays along faces and edges; the
          // first row and column lie on the silhouette).
          const int W = aligned ? 32 : 24;
          const double c = aligned ? 31.0 / 64 : 0.5, scale = aligned ? 0.5 : 0.6;
          const Camera cam = makeCamera({dir > 0 ? -2.0 : 3.0, c, c}, {0.5, c, c}, {0, 0, 1}, true, scale, W, W);
          const ReferenceImage im = renderReferenceFull(scene, cam, tf);
          int inside = 0;
          for (int j = 0; j < W; ++j)
            for (int i = 0; i < W; ++i) {
              const Ray r = rayForPixel(cam, i, j);
              const double* v = &im.rgba[4 * (size_t(j) * W + i)];
              const bool in = r.origin[1] > 0 && r.origin[1] < 1 && r.origin[2] > 0 && r.origin[2] < 1;
              const bool edge = r.origin[1] == 0 || r.origin[2] == 0;
              if (edge) { // silhouette: either answer, and one segment at most
                EXPECT_TRUE(v[3] == 0 || std::abs(v[3] - A) < 1e-10) << i << "," << j;
                continue;
              }
              if (!in) { EXPECT_EQ(v[3], 0.0); continue; }
              ++inside;
              EXPECT_EQ(im.stats[size_t(j) * W + i].segments, 1u);
              EXPECT_NEAR(im.stats[size_t(j) * W + i].length, 1.0, 1e-12);
              EXPECT_NEAR(v[3], A, 1e-11) << n << " " << i << "," << j;
              EXPECT_NEAR(v[1], A / 2, 1e-11);
              if (dir > 0) {
                EXPECT_NEAR(v[0], red, 1e-10) << n << " k=" << k << " " << i << "," << j;
                EXPECT_NEAR(v[2], A - red, 1e-10);
              } else {
                EXPECT_NEAR(v[0] + v[2], A, 1e-10);
                EXPECT_GT(v[0], red); // seen from the dense red end first
              }
            }
          EXPECT_GT(inside, aligned ? 900 : 300);
        }
    }
  }
}

TEST(ReferenceRenderer, BoxSxAnyViewClosedForm) {
  // s = x on the box, opacity = a s, red = s. Along any ray: chord [t0, t1] by slab clipping,
  // s(t) = s0 + g t, Phi = k (s0 t + g t^2 / 2), A = 1 - exp(-Phi(L)), green = A / 2, and
  // red = s0 - s1 exp(-Phi(L)) + g int_0^L exp(-Phi) (integration by parts).
  const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
  const double k = 2.5;
  const TransferFunction tf = linearTf(0.5, 0.5 / k);
  struct View { const char* name; Camera cam; };
  std::vector<View> views = {
      {"parallel oblique", makeCamera({2.5, 3.5, 4.5}, {0.5, 0.5, 0.5}, {0, 0, 1}, true, 1.0, 24, 20)},
      {"perspective 60", makeCamera({2.2, 1.7, 1.9}, {0.5, 0.5, 0.5}, {0, 0, 1}, false, 60, 24, 24)},
      {"perspective inside", makeCamera({0.4, 0.55, 0.45}, {1.4, 0.85, 0.25}, {0, 0, 1}, false, 60, 24, 24)},
      {"perspective inside along -z", makeCamera({0.5, 0.5, 0.7}, {0.5, 0.5, 0}, {0, 1, 0}, false, 60, 25, 25)},
      {"parallel near plane cuts x=0.3", makeCamera({-1, 0.5, 0.5}, {0, 0.5, 0.5}, {0, 0, 1}, true, 0.6, 24, 24, 1.3, 10)},
      {"perspective axis -y, odd width", makeCamera({0.5, 3, 0.5}, {0.5, 0, 0.5}, {0, 0, 1}, false, 30, 25, 25)},
      {"perspective far plane cuts", makeCamera({0.5, 0.5, 3}, {0.5, 0.5, 0}, {0, 1, 0}, false, 40, 24, 24, 1e-3, 2.6)},
  };
  for (int n : {1, 4}) {
    const Mesh m = boxSx(n);
    ReferenceScene scene(m, pointValues(m, "s"), ScalarLocation::Points);
    for (const View& v : views) {
      const ReferenceImage im = renderReferenceFull(scene, v.cam, tf);
      int inside = 0;
      for (int j = 0; j < v.cam.height; ++j)
        for (int i = 0; i < v.cam.width; ++i) {
          const Ray r = rayForPixel(v.cam, i, j);
          const size_t pix = size_t(j) * v.cam.width + i;
          double t0, t1;
          if (!slabClip(r, lo, hi, t0, t1)) { EXPECT_EQ(im.rgba[4 * pix + 3], 0.0) << v.name; continue; }
          ++inside;
          const double L = t1 - t0, s0 = r.origin[0] + t0 * r.direction[0], g = r.direction[0], s1 = s0 + g * L;
          const long double phiL = k * (s0 * L + g * L * L / 2);
          const double A = double(-std::expm1(-phiL));
          const double red = double(s0 - s1 * std::exp(-phiL) + g * gaussianIntegral(k * s0, k * g / 2, L));
          EXPECT_NEAR(im.stats[pix].length, L, 1e-12) << v.name << " " << i << "," << j;
          EXPECT_EQ(im.stats[pix].segments, 1u) << v.name;
          EXPECT_NEAR(im.rgba[4 * pix + 3], A, 1e-11) << v.name << " " << i << "," << j;
          EXPECT_NEAR(im.rgba[4 * pix + 1], A / 2, 1e-11) << v.name;
          EXPECT_NEAR(im.rgba[4 * pix + 0], red, 1e-9) << v.name << " " << i << "," << j;
          EXPECT_NEAR(im.rgba[4 * pix + 0] + im.rgba[4 * pix + 2], A, 1e-11) << v.name;
        }
      EXPECT_GT(inside, 40) << v.name;
    }
  }
}

TEST(ReferenceRenderer, PixelAlignedRaysCountEveryPieceOnce) {
  // Rays through vertices and along edges and faces (exact dyadic arithmetic): the pieces of every
  // ray tile its chord exactly once. The chord is 1 (the lattice depth) for every pixel.
  for (int axis = 0; axis < 3; ++axis) {
    const AlignedLattice al = pixelAlignedLattice(axis);
    ReferenceScene scene(al.mesh, pointValues(al.mesh, "s"), ScalarLocation::Points);
    for (int j = 0; j < al.camera.height; ++j)
      for (int i = 0; i < al.camera.width; ++i) {
        const Ray r = rayForPixel(al.camera, i, j);
        const std::vector<RefPiece> ps = scene.pieces(r);
        double len = 0, end = ps.empty() ? -1 : ps[0].t0;
        for (const RefPiece& p : ps) {
          EXPECT_EQ(p.t0, end) << "gap or overlap at pixel " << i << "," << j; // exact arithmetic
          end = p.t1;
          len += p.t1 - p.t0;
        }
        EXPECT_EQ(len, 1.0) << "axis " << axis << " pixel " << i << "," << j;
        // The scalar is continuous from piece to piece.
        for (size_t q = 1; q < ps.size(); ++q) EXPECT_NEAR(ps[q].s0, ps[q - 1].s1, 1e-12);
      }
  }
}

TEST(ReferenceRenderer, NonConvexChordsAndSegments) {
  // Along z with generic pixel centres: the in-mesh length and the number of segments of each ray
  // follow from which cells of the ray's column exist.
  struct Shape { const char* name; Mesh mesh; int n; std::function<bool(int, int, int)> keep; };
  const int a8 = 3, b8 = 5;
  std::vector<Shape> shapes;
  shapes.push_back({"tunnel", boxWithTunnel(8), 8, [=](int i, int j, int) { return !(i >= a8 && i < b8 && j >= a8 && j < b8); }});
  shapes.push_back({"cavity", boxWithCavity(8), 8, [=](int i, int j, int k) {
                      return !(i >= a8 && i < b8 && j >= a8 && j < b8 && k >= a8 && k < b8); }});
  shapes.push_back({"shells", nestedShells(10), 10, [](int i, int j, int k) {
                      const int layer = std::min({i, j, k, 9 - i, 9 - j, 9 - k});
                      return layer == 0 || layer == 2; }});
  for (const Shape& sh : shapes) {
    ReferenceScene scene(sh.mesh, pointValues(sh.mesh, "s"), ScalarLocation::Points);
    int multi = 0; // rays with several segments
    for (int axis : {2, 0}) {
      std::array<double, 3> eye{0.5, 0.5, 0.5}, focal{0.5, 0.5, 0.5};
      eye[size_t(axis)] = 3;
      focal[size_t(axis)] = 0;
      const Camera cam = makeCamera(eye, focal, axis == 2 ? std::array<double, 3>{0, 1, 0} : std::array<double, 3>{0, 0, 1},
                                    true, 0.5 * 1.02, 28, 28);
      const ReferenceImage im = renderReferenceFull(scene, cam, testTransferFunction());
      for (int j = 0; j < cam.height; ++j)
        for (int i = 0; i < cam.width; ++i) {
          const Ray r = rayForPixel(cam, i, j);
          const int u = axis == 2 ? 0 : 1, v = axis == 2 ? 1 : 2; // lateral axes
          const double x = r.origin[u], y = r.origin[v];
          if (x <= 0 || x >= 1 || y <= 0 || y >= 1) continue;
          const int ci = int(x * sh.n), cj = int(y * sh.n);
          double len = 0;
          uint32_t segs = 0;
          bool prev = false;
          for (int c = sh.n - 1; c >= 0; --c) { // front to back (the camera is on the + side)
            int cell[3];
            cell[u] = ci; cell[v] = cj; cell[axis] = c;
            const bool kept = sh.keep(cell[0], cell[1], cell[2]);
            if (kept) len += 1.0 / sh.n;
            if (kept && !prev) ++segs;
            prev = kept;
          }
          const auto& st = im.stats[size_t(j) * cam.width + i];
          EXPECT_NEAR(st.length, len, 1e-12) << sh.name << " axis " << axis << " " << i << "," << j;
          EXPECT_EQ(st.segments, segs) << sh.name << " axis " << axis << " " << i << "," << j;
          if (segs > 1) ++multi;
        }
    }
    EXPECT_GT(multi, 0) << sh.name;
  }
}

TEST(ReferenceRenderer, BadTetrahedraChangeNothingForALinearField) {
  BadTetInfo info;
  const Mesh bad = badTetBox(&info);
  size_t inverted = 0;
  EXPECT_NEAR(totalVolume(bad, &inverted), 1.0, 1e-12); // the pieces tile the box: no overlaps
  EXPECT_GE(info.flat, 4u);
  EXPECT_EQ(info.sliver, 1u);
  EXPECT_GT(info.needle, 0u);
  EXPECT_GT(info.thinSlab, 0u);
  ReferenceScene scene(bad, pointValues(bad, "s"), ScalarLocation::Points);
  EXPECT_EQ(scene.zeroVolumeTets(), info.flat + info.repeated);
  EXPECT_GT(scene.invertedTets(), 0u);
  LatticeSpec plainSpec;
  plainSpec.xs = plainSpec.ys = plainSpec.zs = uniformAxis(0, 1, 4);
  Mesh plain = axisLattice(plainSpec);
  addPointScalar(plain, "s", badTetField);
  ReferenceScene plainScene(plain, pointValues(plain, "s"), ScalarLocation::Points);
  const TransferFunction tf = testTransferFunction(0.2);
  const std::vector<Camera> cams = {
      makeCamera({2.3, -1.4, 1.8}, {0.5, 0.5, 0.5}, {0, 0, 1}, false, 60, 32, 32),
      // Along x with pixel centres on the planes z = k / 8 and y = k / 8: rays in the planes of
      // the flat fillers (z = 0.25, 0.5) and along the thin slabs' faces (y = 0.5).
      makeCamera({3, 0.5 - 1.0 / 16, 0.5 - 1.0 / 16}, {0, 0.5 - 1.0 / 16, 0.5 - 1.0 / 16}, {0, 0, 1}, true, 0.5, 8, 8),
      makeCamera({0.43, 0.57, 4}, {0.43, 0.57, 0}, {0, 1, 0}, true, 0.45, 32, 32),
      makeCamera({0.5001, 0.5001, 0.52}, {0.9, 0.1, 0.3}, {0, 0, 1}, false, 60, 32, 32), // inside, near the needles
  };
  for (const Camera& cam : cams) {
    const ReferenceImage a = renderReferenceFull(scene, cam, tf), b = renderReferenceFull(plainScene, cam, tf);
    double worst = 0;
    for (size_t q = 0; q < a.rgba.size(); ++q) worst = std::max(worst, std::abs(a.rgba[q] - b.rgba[q]));
    EXPECT_LT(worst, 1e-9);
  }
}

TEST(ReferenceRenderer, InvertedOrderAndStreamedMeshGiveTheSameImage) {
  const Mesh m = boxWithTunnel(8);
  const std::vector<double> s = pointValues(m, "s");
  const Camera cam = makeCamera({2.1, 1.3, 2.7}, {0.5, 0.5, 0.5}, {0, 0, 1}, false, 45, 32, 32);
  const TransferFunction tf = testTransferFunction();
  const ReferenceImage base = renderReferenceFull(ReferenceScene(m, s, ScalarLocation::Points), cam, tf);
  Mesh flipped = m;
  for (size_t t = 0; t < flipped.tetCount(); ++t) std::swap(flipped.tets[4 * t + 2], flipped.tets[4 * t + 3]);
  ReferenceScene scene(m, s, ScalarLocation::Points), flippedScene(flipped, s, ScalarLocation::Points);
  EXPECT_EQ(flippedScene.invertedTets() + scene.invertedTets(), m.tetCount());
  const ReferenceImage flippedImage = renderReferenceFull(flippedScene, cam, tf);
  double worstFlip = 0;
  for (size_t q = 0; q < base.rgba.size(); ++q) worstFlip = std::max(worstFlip, std::abs(base.rgba[q] - flippedImage.rgba[q]));
  EXPECT_LT(worstFlip, 1e-13);
  // Through the codec: the stream's tetrahedra, positions and values give the same image.
  std::vector<uint8_t> bytes;
  EncoderOptions eo;
  eo.keepOriginalOrder = false;
  ASSERT_TRUE(encode(m, eo, bytes).isOk());
  TetStream ts;
  StreamOptions so;
  so.pointArrays = {"s"};
  ASSERT_TRUE(ts.open(bytes.data(), bytes.size(), so).isOk());
  Mesh streamed;
  streamed.points.type = ScalarType::Float64;
  streamed.points.components = 3;
  StreamTet t;
  while (ts.next(t)) streamed.tets.insert(streamed.tets.end(), t.v, t.v + 4);
  ASSERT_TRUE(ts.status().isOk()) << ts.status().message();
  std::vector<double> ss(ts.vertexCount());
  streamed.points.bytes.resize(size_t(ts.vertexCount()) * 24);
  for (uint32_t v = 0; v < ts.vertexCount(); ++v) {
    double xyz[3];
    ts.position(v, xyz);
    std::memcpy(&streamed.points.bytes[size_t(v) * 24], xyz, 24);
    ss[v] = ts.pointValue(0, v);
  }
  EXPECT_EQ(streamed.tetCount(), m.tetCount());
  const ReferenceImage viaStream = renderReferenceFull(ReferenceScene(streamed, ss, ScalarLocation::Points), cam, tf);
  double worst = 0;
  for (size_t q = 0; q < base.rgba.size(); ++q) worst = std::max(worst, std::abs(base.rgba[q] - viaStream.rgba[q]));
  EXPECT_LT(worst, 1e-12);
}

TEST(ReferenceRenderer, LargeOffsetsChangeNothing) {
  const TransferFunction tf = testTransferFunction(0.1);
  const Mesh m0 = offsetLattice(0);
  ReferenceScene s0(m0, pointValues(m0, "s"), ScalarLocation::Points);
  // Dyadic cameras, so that adding the offset changes no direction.
  const std::vector<Camera> cams = {
      makeCamera({1.5, -0.75, 1.25}, {0.25, 0.25, 0.25}, {0, 0, 1}, false, 60, 32, 32),
      makeCamera({0.25 + 2, 0.25 + 1, 0.25 + 1.5}, {0.25, 0.25, 0.25}, {0, 0, 1}, true, 0.375, 32, 32),
  };
  for (double offset : {1e6, 1e9}) {
    const Mesh m = offsetLattice(offset);
    ReferenceScene s(m, pointValues(m, "s"), ScalarLocation::Points);
    for (const Camera& c : cams) {
      const ReferenceImage a = renderReferenceFull(s0, c, tf);
      const ReferenceImage b = renderReferenceFull(s, translateCamera(c, {offset, offset, offset}), tf);
      double worst = 0;
      for (size_t q = 0; q < a.rgba.size(); ++q) worst = std::max(worst, std::abs(a.rgba[q] - b.rgba[q]));
      EXPECT_LT(worst, offset > 1e8 ? 1e-4 : 1e-7) << "offset " << offset;
      std::printf("[reference] offset %.0e: max |image - un-offset image| = %.3g\n", offset, worst);
    }
  }
}

TEST(ReferenceRenderer, BinningMatchesBruteForceAndEnvelopeBracketsSilhouettes) {
  const Mesh m = nestedShells(10);
  ReferenceScene scene(m, pointValues(m, "s"), ScalarLocation::Points);
  const TransferFunction tf = testTransferFunction();
  ReferenceOptions all;
  all.binning = false;
  for (const Camera& cam : {makeCamera({2.4, 1.1, -1.3}, {0.5, 0.5, 0.5}, {0, 0, 1}, false, 60, 20, 16),
                            makeCamera({0.31, 0.52, 0.48}, {0.8, 0.9, 0.1}, {0, 0, 1}, false, 60, 20, 20),
                            makeCamera({0.5, 0.5, 3}, {0.5, 0.5, 0}, {0, 1, 0}, true, 0.7, 18, 18)}) {
    EXPECT_EQ(renderReferenceFull(scene, cam, tf).rgba, renderReferenceFull(scene, cam, tf, all).rgba);
  }
  // Pixel centres on the walls x = 0.1 k (silhouettes of the shells): the envelope is wide there
  // and both sides are in it; elsewhere it is tight.
  const Camera cam = makeCamera({0.45, 0.45, 3}, {0.45, 0.45, 0}, {0, 1, 0}, true, 0.5, 10, 10);
  ReferenceOptions env;
  env.envelopeShift = envelopeShiftOf(cam);
  const ReferenceImage im = renderReferenceFull(scene, cam, tf, env);
  int wide = 0;
  for (size_t q = 0; q < im.rgba.size(); ++q) {
    EXPECT_LE(im.lo[q], im.rgba[q]);
    EXPECT_GE(im.hi[q], im.rgba[q]);
    if (im.hi[q] - im.lo[q] > 1e-3) ++wide;
  }
  EXPECT_GT(wide, 0);
}

TEST(ImageCompare, FiguresAndWriters) {
  Image a, b;
  a.width = b.width = 4;
  a.height = b.height = 2;
  a.rgba.assign(32, 0.5f);
  b = a;
  ImageErrors e = compareImages(a, b);
  EXPECT_EQ(e.maxAbsAll, 0);
  EXPECT_EQ(e.rms, 0);
  EXPECT_TRUE(std::isinf(e.psnr));
  b.rgba[5] = 0.5f + 2.0f / 255; // pixel 1, green
  b.rgba[30] = NAN;              // pixel 7, blue
  e = compareImages(b, a);
  EXPECT_EQ(e.nonFinite, 1u);
  EXPECT_NEAR(e.maxAbs[1], 2.0 / 255, 1e-7);
  EXPECT_TRUE(std::isinf(e.maxAbs[2]));
  EXPECT_NEAR(e.shareOff, 2.0 / 8, 1e-12);
  EXPECT_NEAR(e.rms, 2.0 / 255 / std::sqrt(31.0), 1e-7);
  EXPECT_EQ(countNonFinite(b), 1u);
  std::vector<double> lo(32, 0.4), hi(32, 0.6);
  EXPECT_EQ(compareToRange(a, lo, hi).maxAbsAll, 0);
  const std::string dir = ::testing::TempDir();
  EXPECT_TRUE(writePPM(dir + "gatun_compare.ppm", a));
  EXPECT_TRUE(writePFM(dir + "gatun_compare.pfm", a));
  EXPECT_TRUE(writePFM(dir + "gatun_compare_alpha.pfm", differenceImage(a, b), true));
  FILE* f = std::fopen((dir + "gatun_compare.pfm").c_str(), "rb");
  ASSERT_TRUE(f);
  std::fseek(f, 0, SEEK_END);
  EXPECT_EQ(std::ftell(f), long(std::string("PF\n4 2\n-1.0\n").size() + 8 * 3 * 4));
  std::fclose(f);
}

// =============================================================================================
// The engine against the oracle.

#ifdef GATUN_HAVE_RENDER_ENGINE

namespace {

/// The mesh in `pieces` pieces, with the encoder's defaults (the original order kept: the
/// pieces tests were found that way).
std::vector<uint8_t> encodeInPieces(const Mesh& m, uint32_t pieces) {
  std::vector<uint8_t> bytes;
  EncoderOptions o;
  o.pieces = pieces;
  const Status s = encode(m, o, bytes);
  EXPECT_TRUE(s.isOk()) << s.message();
  return bytes;
}

std::vector<uint8_t> encodeMesh(const Mesh& m) {
  std::vector<uint8_t> bytes;
  EncoderOptions o;
  o.keepOriginalOrder = false;
  o.tryGenericCompressors = false;
  const Status s = encode(m, o, bytes);
  EXPECT_TRUE(s.isOk()) << s.message();
  return bytes;
}

struct EngineRun {
  Status status;
  Image image;
  RenderCounters counters;
  double seconds = 0;
};

EngineRun runEngine(const std::vector<uint8_t>& bytes, const std::string& array, bool cell, const Camera& cam,
                    const TransferFunction& tf, Integrator integrator, double step) {
  EngineRun run;
  TetStream stream;
  StreamOptions so;
  (cell ? so.cellArrays : so.pointArrays) = {array};
  run.status = stream.open(bytes.data(), bytes.size(), so);
  if (!run.status.isOk()) return run;
  ScalarSelection sel;
  sel.cellData = cell;
  sel.which = 0;
  sel.component = 0;
  RenderOptions ro;
  ro.integrator = integrator;
  ro.sampleDistance = step;
  ro.threads = 2;
  const auto t0 = std::chrono::steady_clock::now();
  run.status = renderStream(stream, sel, cam, tf, ro, run.image, &run.counters);
  run.seconds = elapsed(t0);
  return run;
}

// A prepared scene: mesh, its bytes, and the oracle's scene, for one scalar array.
struct Case {
  std::string name;
  Mesh mesh;
  bool cell = false;
  std::vector<uint8_t> bytes;
  std::unique_ptr<ReferenceScene> scene;
  double gradient = 0; // max |grad s| (point scalars)
};

Case prepare(const std::string& name, Mesh mesh, bool cell = false) {
  Case c;
  c.name = name;
  c.cell = cell;
  c.mesh = std::move(mesh);
  c.bytes = encodeMesh(c.mesh);
  const std::vector<double> v = cell ? cellValues(c.mesh, "c") : pointValues(c.mesh, "s");
  c.scene.reset(new ReferenceScene(c.mesh, v, cell ? ScalarLocation::Cells : ScalarLocation::Points));
  if (!cell) c.gradient = maxGradient(c.mesh, v);
  return c;
}

// Bounds on the transfer function: max attenuation, max |d tau / ds|, max colour, max |dc / ds|.
struct TfBounds { double tauMax = 0, tauSlope = 0, cMax = 0, cSlope = 0; };
TfBounds tfBounds(const TransferFunction& tf) {
  TfBounds b;
  for (size_t i = 0; i < tf.opacity.size(); ++i) {
    b.tauMax = std::max(b.tauMax, tf.opacity[i] / tf.unitDistance);
    if (i) b.tauSlope = std::max(b.tauSlope, std::abs(tf.opacity[i] - tf.opacity[i - 1]) / (tf.opacityX[i] - tf.opacityX[i - 1]) / tf.unitDistance);
  }
  for (size_t i = 0; i < tf.colorRGB.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      b.cMax = std::max(b.cMax, tf.colorRGB[i][size_t(c)]);
      if (i) b.cSlope = std::max(b.cSlope, std::abs(tf.colorRGB[i][size_t(c)] - tf.colorRGB[i - 1][size_t(c)]) / (tf.colorX[i] - tf.colorX[i - 1]));
    }
  return b;
}

// A bound on |sampled - exact| for one pixel, from the step h alone. The sampled model is exact for
// attenuation and colour constant over each step, so its error is that of replacing tau and c tau
// by step functions: delta = int |tau - tau_h| <= h (2 TV(tau) + 4 m tau_max) over m segments
// (TV doubled and 4 end effects per segment, whatever the sample placement); then
// |dA| <= delta and |dC| <= int |c tau - (c tau)_h| + delta e^delta.
std::array<double, 2> sampledBound(const TfBounds& b, double h, const Case& c, const ReferencePixelStats& st) {
  const double m = st.segments;
  const double tvTau = c.cell ? st.pieces * b.tauMax : b.tauSlope * c.gradient * st.length;
  const double tvG = c.cell ? st.pieces * b.tauMax * b.cMax : (b.cSlope * b.tauMax + b.cMax * b.tauSlope) * c.gradient * st.length;
  const double delta = h * (2 * tvTau + 4 * m * b.tauMax);
  const double eg = h * (2 * tvG + 4 * m * b.tauMax * b.cMax);
  return {eg + delta * std::exp(std::min(delta, 50.0)), delta};
}

void dump(const std::string& tag, const Image& engine, const ReferenceImage& ref) {
  const char* dir = std::getenv("GATUN_RENDER_TEST_DUMP");
  if (!dir || !*dir) return;
  std::string base = std::string(dir) + "/";
  for (char ch : tag) base += std::isalnum((unsigned char)ch) ? ch : '_';
  const Image r = ref.toImage();
  writePPM(base + "_engine.ppm", engine);
  writePPM(base + "_reference.ppm", r);
  writePFM(base + "_engine.pfm", engine);
  writePFM(base + "_reference.pfm", r);
  writePPM(base + "_diff_x64.ppm", differenceImage(engine, r), 64);
}

struct CheckOptions {
  bool envelope = false;      // pixel centres on silhouettes: compare against the envelope
  double sampleStep = 0;      // Sampled step in world units (0: 1/512)
  double exactMax = kLevel, exactRms = 0.25 * kLevel;
  double relative = 0;        // > 0: also require max error <= relative x max |reference|
};

// Renders one view with the oracle and both integrators; prints and checks the figures.
void checkView(const Case& c, const std::string& view, const Camera& cam, const TransferFunction& tf,
               const CheckOptions& opt = {}) {
  const std::string tag = c.name + (c.cell ? " [cell]" : "") + " / " + view;
  SCOPED_TRACE(tag);
  ReferenceOptions ro;
  if (opt.envelope) ro.envelopeShift = envelopeShiftOf(cam);
  const auto t0 = std::chrono::steady_clock::now();
  const ReferenceImage ref = renderReferenceFull(*c.scene, cam, tf, ro);
  const double refSeconds = elapsed(t0);
  double refMax = 0;
  for (double v : ref.rgba) refMax = std::max(refMax, std::abs(v));
  for (Integrator integ : {Integrator::Exact, Integrator::Sampled}) {
    const bool exact = integ == Integrator::Exact;
    const double step = opt.sampleStep > 0 ? opt.sampleStep : 1.0 / 512;
    const EngineRun run = runEngine(c.bytes, c.cell ? "c" : "s", c.cell, cam, tf, integ, exact ? 0 : step);
    ASSERT_TRUE(run.status.isOk()) << run.status.message();
    ASSERT_EQ(run.image.width, cam.width);
    ASSERT_EQ(run.image.height, cam.height);
    EXPECT_EQ(countNonFinite(run.image), 0u);
    const ImageErrors e = opt.envelope ? compareToRange(run.image, ref.lo, ref.hi) : compareImages(run.image, ref.rgba);
    const RenderCounters& k = run.counters;
    std::printf("[render] %-58s %-7s %s | tets %llu touched %llu skipped %llu forced %llu peak live %llu | %.3fs (ref %.2fs)\n",
                tag.c_str(), exact ? "exact" : "sampled", e.levels().c_str(), (unsigned long long)k.tetsDecoded,
                (unsigned long long)k.tetsTouched, (unsigned long long)k.tetsSkipped, (unsigned long long)k.tetsForced,
                (unsigned long long)k.peakLiveTets, run.seconds, refSeconds);
    // Counters.
    EXPECT_EQ(k.tetsDecoded, c.mesh.tetCount());
    EXPECT_EQ(k.tetsTouched + k.tetsSkipped, k.tetsDecoded);
    EXPECT_EQ(k.raysDropped, 0u) << "every walker must be continued to its end";
    if (c.mesh.tetCount() > 500) {
      EXPECT_LT(k.peakLiveTets, k.tetsDecoded) << "tetrahedra are not freed early";
    }
    if (exact) {
      EXPECT_LE(e.maxAbsAll, opt.exactMax) << e.str();
      EXPECT_LE(e.rms, opt.exactRms) << e.str();
      if (opt.relative > 0) {
        EXPECT_LE(e.maxAbsAll, opt.relative * refMax) << e.str() << " reference max " << refMax;
      }
      if (e.maxAbsAll > opt.exactMax || e.rms > opt.exactRms) dump(tag + " exact", run.image, ref);
    } else {
      const TfBounds b = tfBounds(tf);
      const std::vector<double>& lo = opt.envelope ? ref.lo : ref.rgba;
      const std::vector<double>& hi = opt.envelope ? ref.hi : ref.rgba;
      int over = 0, worstI = -1, worstJ = -1;
      double worstRatio = 0;
      for (int j = 0; j < cam.height; ++j)
        for (int i = 0; i < cam.width; ++i) {
          const size_t pix = size_t(j) * cam.width + i;
          const std::array<double, 2> bound = sampledBound(b, step, c, ref.stats[pix]);
          for (int ch = 0; ch < 4; ++ch) {
            const double v = run.image.rgba[4 * pix + ch];
            const double err = v < lo[4 * pix + ch] ? lo[4 * pix + ch] - v : std::max(0.0, v - hi[4 * pix + ch]);
            const double allowed = (ch < 3 ? bound[0] : bound[1]) + 1e-6;
            if (!(err <= allowed)) ++over;
            if (err / allowed > worstRatio) { worstRatio = err / allowed; worstI = i; worstJ = j; }
          }
        }
      std::printf("[render] %-58s sampled step %.4g: worst error / step bound = %.3g at (%d,%d)\n", tag.c_str(), step,
                  worstRatio, worstI, worstJ);
      EXPECT_EQ(over, 0) << "sampled errors beyond the step bound; " << e.str();
      if (over) dump(tag + " sampled", run.image, ref);
    }
  }
}

const TransferFunction kTf = testTransferFunction(0.25);

} // namespace

TEST(RenderStream, BoxSxViews) {
  for (int n : {2, 16}) {
    const Case c = prepare("box s=x n=" + std::to_string(n), boxSx(n));
    // Pixel centres avoid the silhouettes (see BoxSxAlongXClosedForm); 64 x 64.
    checkView(c, "parallel along -x", makeCamera({3, 0.5, 0.5}, {0, 0.5, 0.5}, {0, 0, 1}, true, 0.75, 64, 64), kTf);
    checkView(c, "parallel along +z", makeCamera({0.5, 0.5, -3}, {0.5, 0.5, 0}, {0, 1, 0}, true, 0.75, 64, 64), kTf);
    checkView(c, "parallel oblique", makeCamera({2.5, 3.5, 4.5}, {0.5, 0.5, 0.5}, {0, 0, 1}, true, 1.0, 64, 48), kTf);
    checkView(c, "perspective 60 oblique", makeCamera({2.2, 1.7, 1.9}, {0.5, 0.5, 0.5}, {0, 0, 1}, false, 60, 64, 64), kTf);
    checkView(c, "perspective 30 along -y", makeCamera({0.5, 3.2, 0.5}, {0.5, 0, 0.5}, {0, 0, 1}, false, 30, 63, 63), kTf);
  }
}

TEST(RenderStream, PixelAlignedLattice) {
  for (int axis = 0; axis < 3; ++axis) {
    const AlignedLattice al = pixelAlignedLattice(axis);
    const Case c = prepare(std::string("pixel-aligned lattice along ") + "xyz"[axis], al.mesh);
    checkView(c, "rays through vertices, edges, faces", al.camera, kTf);
  }
}

TEST(RenderStream, NonConvexShapes) {
  const Case cases[] = {prepare("tunnel", boxWithTunnel(8)), prepare("cavity", boxWithCavity(8)),
                        prepare("nested shells", nestedShells(10))};
  for (const Case& c : cases) {
    checkView(c, "perspective 60 oblique", makeCamera({2.4, 1.1, -1.3}, {0.5, 0.5, 0.5}, {0, 0, 1}, false, 60, 64, 64), kTf);
    checkView(c, "parallel along -z", makeCamera({0.5, 0.5, 3}, {0.5, 0.5, 0}, {0, 1, 0}, true, 0.51, 64, 64), kTf);
    checkView(c, "parallel along -x", makeCamera({3, 0.5, 0.5}, {0, 0.5, 0.5}, {0, 0, 1}, true, 0.51, 64, 64), kTf);
    CheckOptions env;
    env.envelope = true;
    // Pixel centres at i / 32: on every wall of the tunnel, cavity and shells (silhouettes).
    checkView(c, "parallel along -z, walls on pixel centres",
              makeCamera({31.0 / 64, 31.0 / 64, 3}, {31.0 / 64, 31.0 / 64, 0}, {0, 1, 0}, true, 0.5, 32, 32), kTf, env);
  }
}

// TetGen's quality meshes (irregular cells, unlike the lattices above) of the two non-convex
// shapes: rays through the slab's hole and across the notch of its L leave and re-enter the
// mesh, and rays through the box cross its cavity (two segments, nested boundary shells). Also
// a perspective eye exactly on one of the irregular mesh's vertices.
TEST(RenderStream, TetGenMeshes) {
  const std::string dir = ::testing::TempDir();
  std::string error;
  // The slab, [0,4]^2 x [0,1.5], and the box, [0,3]^3, scaled to about the unit box (0.25 is
  // exact; a third is not, and need not be: the oracle reads the same doubles).
  Mesh slab = tetgenMesh(holedSlabPoly(), "pq1.4a0.004", 0.25, dir, "gatun_tetgen_slab", &error);
  ASSERT_GT(slab.tetCount(), 0u) << error;
  Mesh box = tetgenMesh(cavityBoxPoly(), "pq1.4a0.01", 1.0 / 3, dir, "gatun_tetgen_cavity", &error);
  ASSERT_GT(box.tetCount(), 0u) << error;
  const Case holed = prepare("tetgen holed L slab", std::move(slab));
  const Case cavity = prepare("tetgen box with cavity", std::move(box));
  std::printf("[render] tetgen meshes: holed slab %llu tetrahedra, box with cavity %llu\n",
              (unsigned long long)holed.mesh.tetCount(), (unsigned long long)cavity.mesh.tetCount());
  // The hole is [0.15, 0.35]^2 across z in [0, 0.375]; the L's notch is [0.5, 1]^2.
  checkView(holed, "perspective 60 oblique, across the notch", makeCamera({1.6, 1.5, 0.9}, {0.35, 0.4, 0.1}, {0, 0, 1}, false, 60, 48, 48), kTf);
  checkView(holed, "parallel along -z, through the hole", makeCamera({0.5, 0.5, 3}, {0.5, 0.5, 0}, {0, 1, 0}, true, 0.55, 48, 48), kTf);
  checkView(holed, "parallel along -x, in and out of the hole", makeCamera({3, 0.25, 0.19}, {0, 0.25, 0.19}, {0, 0, 1}, true, 0.3, 48, 48), kTf);
  checkView(cavity, "parallel along -y, across the cavity", makeCamera({0.5, 3, 0.5}, {0.5, 0, 0.5}, {0, 0, 1}, true, 0.55, 48, 48), kTf);
  checkView(cavity, "perspective 60 from inside the cavity", makeCamera({0.45, 0.52, 0.49}, {0.9, 0.1, 0.2}, {0, 0, 1}, false, 60, 48, 48), kTf);
  // The eye on the slab's vertex nearest a point inside its material.
  const std::array<double, 3> inside{0.7, 0.25, 0.19};
  std::array<double, 3> eye{0, 0, 0};
  double best = 1e300;
  for (uint32_t p = 0; p < holed.mesh.pointCount(); ++p) {
    const std::array<double, 3> q = pointOf(holed.mesh, p);
    const double d = std::hypot(q[0] - inside[0], q[1] - inside[1], q[2] - inside[2]);
    if (d < best) {
      best = d;
      eye = q;
    }
  }
  checkView(holed, "eye on a vertex inside the slab", makeCamera(eye, {0.2, 0.9, 0.1}, {0, 0, 1}, false, 60, 48, 48), kTf);
}

TEST(RenderStream, BadTetrahedra) {
  BadTetInfo info;
  const Case c = prepare("slivers, needles, flat, inverted", badTetBox(&info));
  checkView(c, "perspective 60 oblique", makeCamera({2.3, -1.4, 1.8}, {0.5, 0.5, 0.5}, {0, 0, 1}, false, 60, 64, 64), kTf);
  CheckOptions env; // the first pixel row and column lie on the silhouette
  env.envelope = true;
  checkView(c, "parallel along -x, rays in filler planes",
            makeCamera({3, 0.5 - 1.0 / 32, 0.5 - 1.0 / 32}, {0, 0.5 - 1.0 / 32, 0.5 - 1.0 / 32}, {0, 0, 1}, true, 0.5, 16, 16),
            kTf, env);
  checkView(c, "parallel along -z", makeCamera({0.43, 0.57, 4}, {0.43, 0.57, 0}, {0, 1, 0}, true, 0.45, 64, 64), kTf);
}

TEST(RenderStream, LargeOffsets) {
  const TransferFunction tf = testTransferFunction(0.1);
  const Case base = prepare("offset 0", offsetLattice(0));
  const std::vector<std::pair<std::string, Camera>> cams = {
      {"perspective 60", makeCamera({1.5, -0.75, 1.25}, {0.25, 0.25, 0.25}, {0, 0, 1}, false, 60, 64, 64)},
      {"parallel oblique", makeCamera({2.25, 1.25, 1.75}, {0.25, 0.25, 0.25}, {0, 0, 1}, true, 0.375, 64, 64)},
  };
  for (const auto& v : cams) {
    checkView(base, v.first, v.second, tf);
    const EngineRun ref0 = runEngine(base.bytes, "s", false, v.second, tf, Integrator::Exact, 0);
    for (double offset : {1e6, 1e9}) {
      char name[64];
      std::snprintf(name, sizeof name, "offset %.0e", offset);
      const Case c = prepare(name, offsetLattice(offset));
      const Camera cam = translateCamera(v.second, {offset, offset, offset});
      checkView(c, v.first, cam, tf);
      const EngineRun run = runEngine(c.bytes, "s", false, cam, tf, Integrator::Exact, 0);
      ASSERT_TRUE(run.status.isOk() && ref0.status.isOk());
      const ImageErrors e = compareImages(run.image, ref0.image);
      std::printf("[render] %-58s exact   vs un-offset engine image: %s\n", (std::string(name) + " / " + v.first).c_str(),
                  e.levels().c_str());
      EXPECT_LE(e.maxAbsAll, kLevel) << e.str();
    }
  }
}

TEST(RenderStream, EyeOnAVertexAnEdgeOrAFace) {
  // A perspective eye exactly on a mesh element sees the faces through it edge-on from every
  // ray, and the order of the tetrahedra around it is undefined from there (walkers were
  // dropped, the image stayed exact): the caster displaces the eye by ~1e-8 of the view. The
  // n = 8 box has vertices, edges and faces on every multiple of 1/8 (faces: the planes x, y or
  // z = k/8, each square cut in two triangles).
  const Case box = prepare("box s=x n=8", boxSx(8));
  const std::pair<const char*, std::array<double, 3>> eyes[] = {
      {"eye on a vertex", {0.5, 0.5, 0.625}},
      {"eye on an edge", {0.5, 0.5, 0.7}},         // on the lattice line x = y = 1/2
      {"eye on a face", {0.5, 0.5625, 0.7109375}}, // in the plane x = 1/2, off the squares' diagonals
  };
  for (const auto& e : eyes) {
    checkView(box, std::string(e.first) + ", oblique", makeCamera(e.second, {1.4, 0.85, 0.25}, {0, 0, 1}, false, 60, 48, 48), kTf);
    checkView(box, std::string(e.first) + ", along -z", makeCamera(e.second, {e.second[0], e.second[1], 0}, {0, 1, 0}, false, 60, 47, 47),
              kTf);
    checkView(box, std::string(e.first) + ", along +x", makeCamera(e.second, {2, e.second[1], e.second[2]}, {0, 0, 1}, false, 60, 47, 47),
              kTf);
  }
  // And on the vertex of the slivers, needles, flat and inverted tetrahedra nearest the middle
  // of their box: an irregular mesh, where a vertex is shared by every kind of bad cell.
  const Case bad = prepare("slivers, needles, flat, inverted", badTetBox());
  const DataArray& pts = bad.mesh.points;
  ASSERT_EQ(pts.components, 3u);
  auto coordinate = [&](uint64_t i, int k) {
    return pts.type == ScalarType::Float64 ? pts.data<double>()[3 * i + uint64_t(k)] : double(pts.data<float>()[3 * i + uint64_t(k)]);
  };
  std::array<double, 3> vertex{0, 0, 0};
  double best = 1e300;
  for (uint64_t i = 0; i < pts.tupleCount(); ++i) {
    const double d = std::hypot(coordinate(i, 0) - 0.5, coordinate(i, 1) - 0.5, coordinate(i, 2) - 0.5);
    if (d < best) {
      best = d;
      vertex = {coordinate(i, 0), coordinate(i, 1), coordinate(i, 2)};
    }
  }
  checkView(bad, "eye on the vertex nearest the middle", makeCamera(vertex, {0.9, 0.1, 0.3}, {0, 0, 1}, false, 60, 48, 48), kTf);
}

TEST(RenderStream, CameraInsideAndNearPlaneCut) {
  const Case box = prepare("box s=x n=8", boxSx(8));
  checkView(box, "perspective 60 inside", makeCamera({0.4, 0.55, 0.45}, {1.4, 0.85, 0.25}, {0, 0, 1}, false, 60, 64, 64), kTf);
  checkView(box, "perspective 60 inside along -z", makeCamera({0.5, 0.5, 0.7}, {0.5, 0.5, 0}, {0, 1, 0}, false, 60, 63, 63), kTf);
  checkView(box, "parallel, near plane cuts at x=0.3",
            makeCamera({-1, 0.5, 0.5}, {0, 0.5, 0.5}, {0, 0, 1}, true, 0.6, 64, 64, 1.3, 10), kTf);
  checkView(box, "perspective 50, near plane cuts",
            makeCamera({2.2, 1.7, 1.9}, {0.5, 0.5, 0.5}, {0, 0, 1}, false, 50, 64, 64, 2.3, 10), kTf);
  checkView(box, "perspective 40, far plane cuts",
            makeCamera({0.5, 0.5, 3}, {0.5, 0.5, 0}, {0, 1, 0}, false, 40, 64, 64, 1e-3, 2.6), kTf);
  const Case bad = prepare("slivers, needles, flat, inverted", badTetBox());
  checkView(bad, "perspective 60 inside near the needles",
            makeCamera({0.5001, 0.5001, 0.52}, {0.9, 0.1, 0.3}, {0, 0, 1}, false, 60, 48, 48), kTf);
  const Case shells = prepare("nested shells", nestedShells(10));
  checkView(shells, "perspective 60 from the central cavity",
            makeCamera({0.47, 0.52, 0.49}, {0.1, 0.9, 0.8}, {0, 0, 1}, false, 60, 64, 64), kTf);
  checkView(shells, "perspective 60 from the gap between shells",
            makeCamera({0.15, 0.5, 0.5}, {0.9, 0.6, 0.45}, {0, 0, 1}, false, 60, 64, 64), kTf);
}

TEST(RenderStream, OpticalDepthRange) {
  // Per-segment optical depth about 0.4 / unitDistance: from 1e-6 to 1e7.
  const Case c = prepare("box s=x n=4", boxSx(4));
  const Camera cam = makeCamera({2.2, 1.7, 1.9}, {0.5, 0.5, 0.5}, {0, 0, 1}, false, 60, 48, 48);
  for (double unit : {4e5, 4e3, 40.0, 0.4, 4e-3, 4e-5, 4e-8}) {
    char name[64];
    std::snprintf(name, sizeof name, "depth ~%.0e per segment", 0.4 / unit);
    CheckOptions o;
    if (unit > 1) o.relative = 1e-3; // tiny depths: the image is tiny, so also a relative bound
    checkView(c, name, cam, testTransferFunction(unit), o);
  }
}

TEST(RenderStream, OpacityNodesOffColourNodes) {
  // Narrow opacity spikes between colour nodes: ignoring opacity nodes (VTK 9.1) costs 30+ levels.
  TransferFunction tf;
  tf.colorX = {0, 1};
  tf.colorRGB = {{1, 0.2, 0}, {0, 0.4, 1}};
  tf.opacityX = {0, 0.2, 0.22, 0.24, 0.6, 0.61, 0.62, 1};
  tf.opacity = {0, 0, 1, 0, 0, 0.9, 0, 0};
  tf.unitDistance = 0.02;
  const Case c = prepare("box s=x n=2", boxSx(2));
  checkView(c, "perspective 60 oblique", makeCamera({2.2, 1.7, 1.9}, {0.5, 0.5, 0.5}, {0, 0, 1}, false, 60, 64, 64), tf);
  checkView(c, "parallel along -x", makeCamera({3, 0.5, 0.5}, {0, 0.5, 0.5}, {0, 0, 1}, true, 0.75, 64, 64), tf);
}

TEST(RenderStream, TransparentTetrahedra) {
  // Opacity 0 over s in [0, 0.4]: the tetrahedra of the box with every vertex at x <= 0.4 are
  // transparent; they are never kept, rays end and start again on their faces, and the image
  // must not change.
  TransferFunction tf;
  tf.colorX = {0, 0.4, 0.7, 1};
  tf.colorRGB = {{1, 0, 0}, {0.2, 0.9, 0.1}, {0.1, 0.3, 1}, {1, 1, 0.2}};
  tf.opacityX = tf.colorX;
  tf.opacity = {0, 0, 0.8, 0.3};
  tf.unitDistance = 0.25;
  const Case c = prepare("box s=x n=8", boxSx(8));
  const Camera cam = makeCamera({2.2, 1.7, 1.9}, {0.5, 0.5, 0.5}, {0, 0, 1}, false, 60, 64, 64);
  checkView(c, "perspective 60 oblique, transparent below 0.4", cam, tf);
  const std::vector<double> v = pointValues(c.mesh, "s");
  uint64_t expected = 0;
  for (size_t t = 0; t < c.mesh.tetCount(); ++t) {
    double hi = -1e300;
    for (int k = 0; k < 4; ++k) hi = std::max(hi, v[c.mesh.tets[4 * t + k]]);
    expected += hi <= 0.4 ? 1 : 0;
  }
  ASSERT_GT(expected, 0u);
  const EngineRun run = runEngine(c.bytes, "s", false, cam, tf, Integrator::Exact, 0);
  ASSERT_TRUE(run.status.isOk()) << run.status.message();
  EXPECT_EQ(run.counters.tetsTransparent, expected);
  // Everything transparent: every tetrahedron counted, a blank image, still no dropped ray.
  TransferFunction none = tf;
  none.opacity = {0, 0, 0, 0};
  const EngineRun blank = runEngine(c.bytes, "s", false, cam, none, Integrator::Exact, 0);
  ASSERT_TRUE(blank.status.isOk()) << blank.status.message();
  EXPECT_EQ(blank.counters.tetsTransparent, c.mesh.tetCount());
  EXPECT_EQ(blank.counters.raysDropped, 0u);
  EXPECT_EQ(*std::max_element(blank.image.rgba.begin(), blank.image.rgba.end()), 0.0f);
}

TEST(RenderStream, TransparentRegionsInside) {
  // Opacity 0 over a middle band of a smooth, non-monotonic field: along a ray, visible runs
  // alternate with transparent regions, so walkers end and new ones start on the faces between
  // (spawned when a transparent tetrahedron meets one not yet processed); seen from outside,
  // from inside and across the shells' gaps.
  TransferFunction tf;
  tf.colorX = {0, 0.5, 1};
  tf.colorRGB = {{0.9, 0.15, 0.1}, {0.1, 0.85, 0.25}, {0.2, 0.3, 1.0}};
  tf.opacityX = {0, 0.3, 0.4, 0.55, 0.62, 1};
  tf.opacity = {0.5, 0.6, 0, 0, 0.8, 0.3};
  tf.unitDistance = 0.2;
  Mesh box = boxSx(10), shells = nestedShells(10);
  for (Mesh* m : {&box, &shells}) {
    m->pointData = AttributeSet{};
    addPointScalar(*m, "s", smoothField);
  }
  const Case cases[] = {prepare("box, smooth s", std::move(box)), prepare("nested shells, smooth s", std::move(shells))};
  const Camera views[] = {makeCamera({2.2, 1.7, 1.9}, {0.5, 0.5, 0.5}, {0, 0, 1}, false, 60, 64, 64),
                          makeCamera({2.5, 3.5, 4.5}, {0.5, 0.5, 0.5}, {0, 0, 1}, true, 1.0, 64, 64),
                          makeCamera({0.47, 0.52, 0.49}, {0.1, 0.9, 0.8}, {0, 0, 1}, false, 60, 64, 64)};
  const char* names[] = {"perspective 60 oblique, transparent band", "parallel oblique, transparent band",
                         "perspective 60 inside, transparent band"};
  for (const Case& c : cases)
    for (int v = 0; v < 3; ++v) {
      checkView(c, names[v], views[v], tf);
      const EngineRun run = runEngine(c.bytes, "s", false, views[v], tf, Integrator::Exact, 0);
      ASSERT_TRUE(run.status.isOk()) << run.status.message();
      EXPECT_GT(run.counters.tetsTransparent, 0u);
      EXPECT_LT(run.counters.tetsTransparent, c.mesh.tetCount());
      EXPECT_GT(run.counters.raysSpawned, 0u) << names[v];
      EXPECT_EQ(run.counters.raysDropped, 0u);
      // Transparent tetrahedra are never kept: the peak of live ones stays below the others.
      EXPECT_LE(run.counters.peakLiveTets, c.mesh.tetCount() - run.counters.tetsTransparent + 0u);
    }
}

// The fuzzers' scenes below: a lattice with one Float64 scalar "s" (points) or "c" (cells).
Mesh latticeWith(const std::vector<double>& xs, const std::vector<double>& ys, const std::vector<double>& zs,
                 const std::vector<double>& values, bool cell,
                 const std::function<bool(int, int, int)>& flipSplit = {}) {
  LatticeSpec spec;
  spec.xs = xs;
  spec.ys = ys;
  spec.zs = zs;
  spec.flipSplit = flipSplit;
  Mesh m = axisLattice(spec);
  EXPECT_EQ(values.size(), cell ? m.tetCount() : m.pointCount());
  DataArray a;
  a.name = cell ? "c" : "s";
  a.type = ScalarType::Float64;
  a.bytes.resize(values.size() * sizeof(double));
  std::memcpy(a.bytes.data(), values.data(), a.bytes.size());
  (cell ? m.cellData : m.pointData).arrays.push_back(a);
  return m;
}

// checkView with the silhouette envelope (two threads; it asserts that no ray is dropped), then
// the same render on one thread: its counters.
RenderCounters checkOnTwoThreadsAndOne(const Case& c, const std::string& view, const Camera& cam, const TransferFunction& tf) {
  CheckOptions env;
  env.envelope = true;
  checkView(c, view, cam, tf, env);
  TetStream stream;
  StreamOptions so;
  (c.cell ? so.cellArrays : so.pointArrays) = {c.cell ? "c" : "s"};
  RenderCounters counters;
  EXPECT_TRUE(stream.open(c.bytes.data(), c.bytes.size(), so).isOk());
  ScalarSelection sel;
  sel.cellData = c.cell;
  RenderOptions ro;
  ro.threads = 1;
  Image image;
  EXPECT_TRUE(renderStream(stream, sel, cam, tf, ro, image, &counters).isOk());
  return counters;
}

TEST(RenderStream, TransparentRegionsBehindTheEye) {
  // Found by the render fuzzer: the eye just outside a bottom face, looking away at 80 degrees,
  // its plane cutting the mesh, most of it transparent. Walkers were spawned on the faces of
  // transparent tetrahedra behind the eye, on segments where the setup starts none; 44 of them
  // were dropped (the image was right: nothing behind the eye is integrated). No walker is
  // spawned on such a segment any more.
  const Case c = prepare("transparent lattice cut by the eye's plane",
                         latticeWith({0, 0.99999995529719854},
                                     {0, 0.99999105930328103, 1.249991059303321, 2.2499910145998374, 2.4999910145998374},
                                     {0, 0.25},
                                     {3.55266e-15, 0.999954, 0.403922, 0.403922, 0.403922, 0.403922, 0.403922,
                                      0.403922, 0, 0, 1.52588e-05, 1, 0.231373, 0.231373, 0.231373, 0.231373,
                                      0.996096, 0.159225, 0, 0},
                                     false));
  TransferFunction tf;
  tf.colorX = {0, 1};
  tf.colorRGB = {{0, 2.3283064359965952e-10, 1}, {0.99617004394621844, 1.3790878595077837e-08, 0.23137254901960785}};
  tf.opacityX = {0, 0.23137254901960785, 1};
  tf.opacity = {0.23137254901960785, 0, 0};
  tf.unitDistance = 0.027041551330636231;
  const Camera cam = makeCamera({0.32804591107877018, 1.0897172774257435, -0.035279243949576468},
                                {0.29718834266882777, 1.0471838723201472, -0.077811634979771477},
                                {-0.59241183827271104, 0.59241176769514869, -0.54598215297815034}, false,
                                79.999996493570507, 14, 11, 0.001352077566560262, 4.1238365779220203);
  const RenderCounters k = checkOnTwoThreadsAndOne(c, "perspective 80, eye just outside, looking away", cam, tf);
  EXPECT_GT(k.tetsTransparent, 0u);
  EXPECT_EQ(k.raysDropped, 0u);
}

TEST(RenderStream, TransparentRegionsBehindTheOrigin) {
  // Found by the render fuzzer: a parallel view from inside one cell (cell scalars, one of its
  // five tetrahedra transparent, the others all but). Pixel lines whose segment lies wholly
  // behind the rays' origin get no walkers from the setup, but walkers were spawned on them at
  // the transparent tetrahedron's faces; with no walker coming from the segment's far end they
  // walked into tetrahedra processed from there, and 17 were dropped. No walker is spawned on
  // a segment the setup left out (behind the origin, or beyond the far plane or opaque depth).
  const Case c = prepare("one cell, one tetrahedron transparent",
                         latticeWith({0, 0.69705882352941173}, {0, 0.25}, {0, 0.279296875},
                                     {0.86274509803856914, 3.5855919122695923e-08, 5.9604644775390625e-08, 0,
                                      3.552904316020053e-08},
                                     true),
                         true);
  TransferFunction tf;
  tf.colorX = {0, 0.59606993198394775, 0.99999999999999956, 1};
  tf.colorRGB = {{0.86274509803921573, 0.86274509803921573, 0.86273193359375},
                 {0, 0, 0},
                 {5.142361510029024e-08, 0, 0},
                 {0, 8.2198787706988519e-16, 0.23137254901960702}};
  tf.opacityX = {0, 1};
  tf.opacity = {0, 1.3790878595077837e-08};
  tf.unitDistance = 0.19103501227754718;
  const Camera cam = makeCamera({0.27151426499598597, 0.071956012792734655, 0.086604450292734655},
                                {0.28917044166221861, 0.065641029897512762, 0.080289467397512762},
                                {-0.57735026918920862, -0.57735026918983434, -0.57735026918983434}, true,
                                0.11871794020497448, 14, 11, 0.00039572646734991495, 1.2069657254172406);
  const RenderCounters k = checkOnTwoThreadsAndOne(c, "parallel from inside", cam, tf);
  EXPECT_EQ(k.tetsTransparent, 1u);
  EXPECT_EQ(k.raysDropped, 0u);
}

TEST(RenderStream, TransparentRegionsAcrossTheOrigin) {
  // Found by the render fuzzer (against a first fix of the two tests above, which spawned no
  // walker that could deliver nothing): a parallel view from inside, a segment from behind the
  // rays' origin to just past it, cut by transparent tetrahedra. The run behind the origin
  // needs its spawned back walker although it delivers nothing: without it the front walker
  // from the boundary walked on into tetrahedra processed from the other end, and was dropped.
  const Case c = prepare("two cells, seven tetrahedra transparent",
                         latticeWith({0, 0.25011444091796875, 1.2471961082774214}, {0, 0.25001130998134613},
                                     {0, 0.9970703125},
                                     {0, 0, 2.3101520696400257e-10, 0.0039062500008988366, 3.0517578125e-05, 0, 0, 0,
                                      0, 0},
                                     true),
                         true);
  TransferFunction tf;
  tf.colorX = {0, 1};
  tf.colorRGB = {{0, 0, 0}, {0, 3.3040237212844659e-13, 0}};
  tf.opacityX = {0, 1};
  tf.opacity = {0, 1.0591394761029374e-05};
  tf.unitDistance = 1.1395842893171009;
  const Camera cam = makeCamera({0.47905381774852773, 0.027117545347947452, 0.40064704660727435},
                                {0.50238188112225624, 0.003789481974218592, 0.37731898323354551},
                                {-0.57434330803698075, -0.57884789215869914, -0.57884789215869914}, true,
                                0.24243234603290895, 14, 11, 0.00080810782010969648, 2.4647288513345744);
  const RenderCounters k = checkOnTwoThreadsAndOne(c, "parallel from inside", cam, tf);
  EXPECT_EQ(k.tetsTransparent, 7u);
  EXPECT_GT(k.raysSpawned, 0u);
  EXPECT_EQ(k.raysDropped, 0u);
}

TEST(RenderStream, LargeOffsetGrazingPixel) {
  // Found by the render fuzzer: one cell at an offset of 1e9, nearly opaque, a pixel whose ray
  // grazes a corner (0.000125 of a 0.25 edge inside the mesh). The caster displaced the eye's
  // own coordinates, by 64 units in their last place there (1e-5 of this view), and that pixel
  // came out 2 levels off the reference's envelope. The move is now applied to positions
  // relative to the eye, 2^-26 of the view at any offset.
  Mesh m = latticeWith({0, 0.28235293924808502}, {0, 0.28235294117644116}, {0, 0.25},
                       {9.0949464756281961e-13, 1, 1, 1, 0.99999618530273438}, true);
  translateMesh(m, {1e9, 1e9, -1e9});
  const Case c = prepare("one cell at 1e9, nearly opaque", std::move(m), true);
  TransferFunction tf;
  tf.colorX = {0, 1};
  tf.colorRGB = {{0.99998887986878915, 0.39624747363218465, 0.42339130426188798},
                 {0.41165742102783787, 5.7333832668461648e-11, 0.031872031754573982}};
  tf.opacityX = {0, 1};
  tf.opacity = {0.9999852180480957, 0.99999999999999656};
  tf.unitDistance = 0.0047111183989917574;
  const Camera cam = makeCamera({1000000000.760867, 999999999.52168632, -999999999.67867386},
                                {1000000000.1058431, 1000000000.1765099, -999999999.9072969},
                                {0.31297117519110679, 0.31297117532702018, 0.89671516487339564}, false, 22.588235294117649,
                                14, 11, 0.0012516794962022574, 1.6606692066859985);
  CheckOptions env;
  env.envelope = true;
  checkView(c, "perspective 23, a corner grazed", cam, tf, env);
  // And an eye exactly on a vertex at 1e9 (the lattice's vertices are exact there: multiples of
  // 1/16): 314 walkers were dropped with the 64-unit move (the image was right).
  const double o = 1e9;
  const Case lattice = prepare("offset 1e9", offsetLattice(o));
  checkView(lattice, "eye on a vertex at 1e9",
            makeCamera({o + 0.25, o + 0.25, o + 0.3125}, {o + 0.45, o + 0.1, o + 0.05}, {0, 0, 1}, false, 60, 32, 32),
            testTransferFunction(0.1));
}

TEST(RenderStream, ConstantFieldOnAColourStep) {
  // A constant field (labels) exactly on a colour node, the next node an ulp above with another
  // colour: every ray must see the first node's colour. Interpolated as a weighted sum of equal
  // values the scalar came out an ulp above in most pixels (the render fuzzer's case: 244 levels
  // off in 70% of them); from one value by differences it is exact.
  for (double v : {0.76078431372549016, 0.1, 2.0 / 3}) {
    Mesh m = boxSx(2);
    m.pointData = AttributeSet{};
    addPointScalar(m, "s", [v](double, double, double) { return v; });
    const Case c = prepare("box, constant s on a colour step", std::move(m));
    TransferFunction tf;
    tf.colorX = {0, v, std::nextafter(v, 2.0), 1};
    tf.colorRGB = {{1, 1, 1}, {1, 0.2, 1}, {0, 1, 0.15}, {0.1, 0.1, 1}};
    tf.opacityX = {0, 1};
    tf.opacity = {1, 1};
    tf.unitDistance = 0.28;
    checkView(c, "perspective 60 oblique", makeCamera({2.2, 1.7, 1.9}, {0.5, 0.5, 0.5}, {0, 0, 1}, false, 60, 32, 32), tf);
    checkView(c, "perspective 24 inside", makeCamera({0.666, 0.666, 0.605}, {0.63, 0.63, 0.63}, {-0.67, -0.32, -0.67}, false, 24, 14, 11),
              tf);
  }
}

TEST(RenderStream, BandsOfRowsGiveTheImageOfOneThread) {
  // Bands take blocks of 64 rows in turn: 300 rows in 2 bands interleave (5 blocks), in 3 and
  // 8 they do not (one block each, 38 rows in 8). Whatever the cut, every pixel gets the image
  // of one thread, the segment image lists each pixel's segments in place, and the peaks of
  // what all bands held at once are below the sum of the whole mesh.
  Mesh m = boxSx(12);
  m.pointData = AttributeSet{};
  addPointScalar(m, "s", smoothField);
  const std::vector<uint8_t> bytes = encodeMesh(m);
  Camera cam = makeCamera({2.4, 1.6, 2.1}, {0.5, 0.5, 0.5}, {0, 0, 1}, false, 45, 160, 300);
  const TransferFunction tf = testTransferFunction(0.3);
  auto run = [&](int threads, SegmentImage* seg, RenderCounters& k) {
    TetStream stream;
    StreamOptions so;
    so.pointArrays = {"s"};
    EXPECT_TRUE(stream.open(bytes.data(), bytes.size(), so).isOk());
    RenderOptions ro;
    ro.threads = threads;
    ro.segments = seg;
    Image im;
    const Status st = renderStream(stream, ScalarSelection{}, cam, tf, ro, im, &k);
    EXPECT_TRUE(st.isOk()) << st.message();
    return im;
  };
  RenderCounters one;
  const Image ref = run(1, nullptr, one);
  ASSERT_GT(one.segments, 1000u);
  for (int threads : {2, 3, 8}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    SegmentImage seg;
    RenderCounters k;
    const Image im = run(threads, &seg, k);
    const ImageErrors e = compareImages(im, ref);
    EXPECT_LE(e.maxAbsAll, 1e-5) << e.levels();
    EXPECT_EQ(k.raysDropped, 0u);
    EXPECT_EQ(k.segments, one.segments);
    EXPECT_EQ(k.pieces, one.pieces);
    EXPECT_EQ(k.tetsTouched, one.tetsTouched);
    EXPECT_EQ(k.tetsTouched + k.tetsSkipped, m.tetCount());
    EXPECT_LT(k.peakLiveTets, m.tetCount());
    EXPECT_GE(k.peakRaysInFlight, one.peakRaysInFlight); // all walkers are set up before the stream
    // The segments of every pixel, in place and front to back, composite to its colour.
    ASSERT_EQ(seg.first.size(), size_t(cam.width) * cam.height + 1);
    double worst = 0;
    for (size_t p = 0; p + 1 < seg.first.size(); ++p) {
      ASSERT_LE(seg.first[p], seg.first[p + 1]);
      double acc[4] = {0, 0, 0, 0};
      for (uint32_t q = seg.first[p]; q < seg.first[p + 1]; ++q) {
        if (q > seg.first[p]) EXPECT_LE(seg.entry[q - 1], seg.entry[q]);
        const double t = 1 - acc[3];
        for (int c = 0; c < 4; ++c) acc[c] += t * seg.rgba[4 * size_t(q) + c];
      }
      for (int c = 0; c < 4; ++c) worst = std::max(worst, std::abs(acc[c] - im.rgba[4 * p + c]));
    }
    EXPECT_EQ(seg.first.back(), seg.entry.size());
    EXPECT_LE(worst, 1e-6);
  }
  // More threads than a tiny image has blocks (10 rows in blocks of 2 for 8 threads): no band
  // is left without rows, and the image is still the one of one thread.
  cam.width = 12;
  cam.height = 10;
  RenderCounters small1, small8;
  const Image one10 = run(1, nullptr, small1), eight10 = run(8, nullptr, small8);
  EXPECT_LE(compareImages(eight10, one10).maxAbsAll, 1e-5);
  EXPECT_EQ(small8.raysDropped, 0u);
  EXPECT_EQ(small8.pieces, small1.pieces);
}

TEST(RenderStream, OpaqueDepthAgainstTheReference) {
  // Opaque geometry already drawn ends each pixel's ray at its own depth (the mapper reads it
  // from the depth buffer): segments beyond it are left out, the one it falls in is clipped
  // there. The depth here ramps across the image from in front of the mesh to behind it, so
  // every case occurs, through the nested shells (several segments per ray); the reference ends
  // its rays at the same depths. On one thread, on two, and in slabs of rows.
  for (const bool cell : {false, true}) {
    const Case c = prepare("nested shells", nestedShells(10), cell);
    const Camera cam = makeCamera({2.4, 1.1, -1.3}, {0.5, 0.5, 0.5}, {0, 0, 1}, false, 50, 48, 40);
    std::vector<float> depth(size_t(cam.width) * cam.height);
    for (int j = 0; j < cam.height; ++j)
      for (int i = 0; i < cam.width; ++i)
        depth[size_t(j) * cam.width + i] = float(1.6 + 2.2 * (i + 0.37 * j) / (cam.width + 0.37 * cam.height));
    ReferenceOptions ro;
    ro.envelopeShift = envelopeShiftOf(cam);
    ro.depthLimit = depth;
    const ReferenceImage ref = renderReferenceFull(*c.scene, cam, kTf, ro);
    // The depth must matter: without it the image is far off.
    const ImageErrors unclipped = compareToRange(renderReferenceFull(*c.scene, cam, kTf).toImage(), ref.lo, ref.hi);
    EXPECT_GT(unclipped.maxAbsAll, 20 * kLevel) << unclipped.levels();
    StreamOptions so;
    (cell ? so.cellArrays : so.pointArrays) = {cell ? "c" : "s"};
    ScalarSelection sel;
    sel.cellData = cell;
    for (const int threads : {1, 2}) {
      uint64_t onePass = 0; // walkers in flight at once, in one pass
      for (const bool slabs : {false, true}) {
        SCOPED_TRACE(std::string(cell ? "cell" : "point") + " scalars, " + std::to_string(threads) + " thread(s)" +
                     (slabs ? ", in slabs" : ""));
        FileRenderOptions fo;
        fo.render.threads = threads;
        fo.render.depthLimit = depth;
        fo.render.maxWalkerBytes = slabs ? 300 * 48 : 0; // about 300 walkers (48 bytes each)
        Image image;
        FileRenderCounters k;
        ASSERT_TRUE(renderFile(c.bytes.data(), c.bytes.size(), so, sel, cam, kTf, fo, image, &k).isOk());
        EXPECT_EQ(k.total.raysDropped, 0u);
        EXPECT_EQ(countNonFinite(image), 0u);
        const ImageErrors e = compareToRange(image, ref.lo, ref.hi);
        EXPECT_LE(e.maxAbsAll, kLevel) << e.levels();
        EXPECT_LE(e.rms, 0.25 * kLevel) << e.levels();
        if (!slabs) onePass = k.total.peakRaysInFlight;
        else EXPECT_LT(k.total.peakRaysInFlight, onePass / 2) << "not rendered in slabs";
      }
    }
  }
}

// The crack tests' lattice, planes at 0, 0.3, 0.55 and 1 on every axis, with point scalar "s":
// some cells split along the other diagonal, glued to their neighbours by zero-volume
// tetrahedra, and the same without those (non-conforming: cracks in its boundary inside).
bool crackLattices(Mesh& glued, Mesh& cracked) {
  LatticeSpec spec;
  spec.xs = spec.ys = spec.zs = {0, 0.3, 0.55, 1};
  spec.flipSplit = [](int i, int j, int k) { return (i + 2 * j + k) % 3 == 0; };
  LatticeInfo li;
  glued = axisLattice(spec, &li);
  addPointScalar(glued, "s", smoothField);
  cracked = glued;
  cracked.tets.resize(cracked.tets.size() - 4 * li.flatFillers);
  return li.flatFillers > 0;
}

TEST(RenderStream, CracksInTheBoundary) {
  // Two faces of the boundary in one place: a ray leaves by one and re-enters by the other at
  // the same point, and which of the two crossings sorts first is rounding's. Cells split
  // along the other diagonal, without the zero-volume tetrahedra that glue their faces to the
  // neighbours' (a non-conforming mesh), have such cracks inside; so do the pieces of a file
  // cut through those tetrahedra, which the render fuzzer found (17 walkers dropped).
  Mesh glued, cracked;
  ASSERT_TRUE(crackLattices(glued, cracked));
  const Camera views[] = {makeCamera({2.4, 1.1, -1.3}, {0.5, 0.5, 0.5}, {0, 0, 1}, false, 50, 40, 32),
                          makeCamera({0.47, 0.52, 3}, {0.47, 0.52, 0}, {0, 1, 0}, true, 0.6, 40, 32),
                          makeCamera({0.61, 0.43, 0.52}, {0.5, 0.5, 0.5}, {0.3, 1, 0.2}, false, 70, 40, 32)};
  const Case c = prepare("lattice with cracks", cracked);
  for (const Camera& cam : views) checkView(c, "one piece", cam, kTf);
  // The glued mesh in pieces: the cuts run through the zero-volume tetrahedra.
  const std::vector<uint8_t> bytes = encodeInPieces(glued, 4);
  const ReferenceScene scene(glued, pointValues(glued, "s"), ScalarLocation::Points);
  StreamOptions so;
  so.pointArrays = {"s"};
  for (const Camera& cam : views) {
    const ReferenceImage ref = renderReferenceFull(scene, cam, kTf);
    Image image;
    FileRenderCounters k;
    ASSERT_TRUE(renderFile(bytes.data(), bytes.size(), so, ScalarSelection{}, cam, kTf, FileRenderOptions{}, image, &k).isOk());
    EXPECT_EQ(k.total.raysDropped, 0u);
    const ImageErrors e = compareImages(image, ref.rgba);
    EXPECT_LE(e.maxAbsAll, kLevel) << e.levels();
    EXPECT_LE(e.rms, 0.25 * kLevel) << e.levels();
  }
}

TEST(RenderStream, RaysThroughLinesWhereCracksMeet) {
  // Where the lattice's cracked planes x = 0.3 and y = 0.55 meet (for z in [0.3, 0.55] all four
  // faces there are cracks), four cells share a line, and a ray through it would leave one
  // cell, enter the opposite one and graze the other two at one point: up to six boundary
  // crossings in one place, more than the crack rule pairs. The middle column of an odd-width
  // image, seen along a diagonal of the xy plane with z up, aims at the line at every row
  // (parallel and perspective); the pixel centres' jitter (ViewFrame) makes each ray pass it
  // at about 1e-6 of a pixel, where the four crossings are ordinary ones, 1e-8 apart. (With
  // the jitter set to 0 the two parallel views along (1, 1) and (1, 2) fail: up to 14 levels.)
  Mesh glued, cracked;
  ASSERT_TRUE(crackLattices(glued, cracked));
  const Case c = prepare("lattice with cracks, rays through their lines", cracked);
  const std::array<double, 3> line = {0.3, 0.55, 0.5};
  for (const std::array<double, 2>& d : {std::array<double, 2>{1, 1}, {1, 2}, {-2, 1}}) {
    const double n = std::hypot(d[0], d[1]);
    const std::array<double, 3> eye = {line[0] - 3 * d[0] / n, line[1] - 3 * d[1] / n, line[2]};
    const std::string dir = "(" + std::to_string(int(d[0])) + ", " + std::to_string(int(d[1])) + ", 0)";
    checkView(c, "parallel along " + dir, makeCamera(eye, line, {0, 0, 1}, true, 0.7, 41, 32), kTf);
    checkView(c, "perspective along " + dir, makeCamera(eye, line, {0, 0, 1}, false, 40, 41, 32), kTf);
  }
}

TEST(RenderStream, NearPlaneOnACrack) {
  // The near plane through a crack: both crossings there lie at t = 0 (the ray parameter counts
  // from the near plane), each rounded from depths of about 2.5, and which sorts first is
  // rounding's. A tolerance relative to t itself took them for two separate boundary crossings.
  Mesh glued, cracked;
  ASSERT_TRUE(crackLattices(glued, cracked));
  const Case c = prepare("lattice with cracks, near plane on one", cracked);
  for (double plane : {0.55, 0.3}) {
    const double depth = 3 - plane;
    checkView(c, "parallel, near plane on z = " + std::to_string(plane),
              makeCamera({0.47, 0.52, 3}, {0.47, 0.52, 0}, {0, 1, 0}, true, 0.6, 40, 32, depth, 100), kTf);
    checkView(c, "perspective, near plane on z = " + std::to_string(plane),
              makeCamera({0.45, 0.51, 3}, {0.5, 0.5, 0.5}, {0, 1, 0}, false, 30, 40, 32, depth, 100), kTf);
  }
}

TEST(RenderStream, SampledNearPlaneOnAFace) {
  // Found by the render fuzzer: a cube of side 1e-6 seen along an axis with the near plane on
  // its far face, the sampled integrator. The rays' segments end at t = 0, to rounding, and a
  // sample at t = 0 (samples were at the multiples of the step) was taken or not by an ulp:
  // 1.25 levels against the reference's sampled model on 3% of the pixels. Samples are now at
  // the middles of the steps.
  const double side = 9.9999999999999995e-07;
  const Case c = prepare("cube of 1e-6, near plane on its far face",
                         latticeWith({0, side}, {0, side}, {0, side}, {0, 0, 0, 0.9963836669921875, 0}, true), true);
  TransferFunction tf;
  tf.colorX = {0, 1};
  tf.colorRGB = {{0, 0, 3.5398658830565477e-15}, {1, 0.27059541590073527, 0.74117647058823533}};
  tf.opacityX = {0, 1};
  tf.opacity = {0.74117647058823533, 0.74117647058823533};
  tf.unitDistance = 1.3010758125090921e-06;
  const double mid = 5.6265948509734465e-07, step = 8.6631923205541193e-09;
  const Camera cam = makeCamera({-2.9447434002273342e-06, mid, mid}, {mid, mid, mid}, {0, 1, 0}, false,
                                64.469672707950366, 14, 11, 3.9447434002273339e-06, 6.1054790966779946e-06);
  ReferenceOptions ro;
  ro.envelopeShift = envelopeShiftOf(cam);
  ro.sampleStep = step;
  const ReferenceImage ref = renderReferenceFull(*c.scene, cam, tf, ro);
  for (const int threads : {1, 2}) {
    SCOPED_TRACE(std::to_string(threads) + " thread(s)");
    TetStream stream;
    StreamOptions so;
    so.cellArrays = {"c"};
    ASSERT_TRUE(stream.open(c.bytes.data(), c.bytes.size(), so).isOk());
    ScalarSelection sel;
    sel.cellData = true;
    RenderOptions o;
    o.integrator = Integrator::Sampled;
    o.sampleDistance = step;
    o.threads = threads;
    Image image;
    RenderCounters k;
    ASSERT_TRUE(renderStream(stream, sel, cam, tf, o, image, &k).isOk());
    EXPECT_EQ(k.raysDropped, 0u);
    const ImageErrors e = compareToRange(image, ref.lo, ref.hi);
    EXPECT_LE(e.maxAbsAll, kLevel) << e.levels();
  }
}

TEST(RenderStream, ZeroVolumeNextToTransparent) {
  // Found by the render fuzzer: four cells, three split the other way round and glued to the
  // fourth by zero-volume tetrahedra; cell scalars, many cells transparent. A walker spawned
  // on the face a transparent tetrahedron shares with a zero-volume one took its direction
  // from the zero-volume one's faces, which cannot tell it, and 18 walkers were dropped. A
  // tetrahedron without volume is now cast as a transparent one (no ray spends any length in
  // it): walkers end on its faces and are spawned from them into its neighbours.
  const Case c = prepare("zero-volume fillers next to transparent cells",
                         latticeWith({0, 0.54705882352941226, 1.0941176470588241},
                                     {0, 0.54705882352914159, 0.79705882352914159}, {0, 0.54705882353282242},
                                     {1, 1, 1, 1, 1, 0.9999540441176471, 0.9882352941176471, 0.98823529411693012,
                                      0.20000000004565308, 0.39607841242104769, 0.396078431372549,
                                      0.39607840776443481, 0, 0, 2.9802322387695312e-08, 0, 0, 0, 0, 0,
                                      2.2737367544323206e-10, 3.7745956112241949e-09},
                                     true, [](int i, int j, int) { return i + j > 0; }),
                         true);
  TransferFunction tf;
  tf.colorX = {0, 1};
  tf.colorRGB = {{0.21176470588235294, 0.21176470588235294, 0.21176470588235294}, {0.21176470588235294, 0, 0}};
  tf.opacityX = {0, 1};
  tf.opacity = {0, 0.0001983642587219947};
  tf.unitDistance = 0.014600238183592459;
  const Camera cam = makeCamera({-0.0379638486841537, -0.186493260448995, -0.31149326044715064},
                                {0.50540520282916301, 0.35687579106432171, 0.23187579106616216},
                                {0.88064490306345145, -0.3350108615465805, -0.3350108615465805}, false,
                                38.588235294117652, 14, 11, 0.023346067134744412, 3.1311785320204413);
  const RenderCounters k = checkOnTwoThreadsAndOne(c, "perspective 39, outside", cam, tf);
  EXPECT_EQ(k.tetsTransparent, 7u); // (the zero-volume ones are not counted: their opacity is not 0)
  EXPECT_EQ(k.raysDropped, 0u);
}

TEST(RenderStream, NothingSpawnedOnASegmentLeftOut) {
  // Found by the render fuzzer: opaque geometry on the near plane (depth 0 everywhere), so the
  // setup leaves every segment out; a file of two pieces cut through a zero-volume tetrahedron,
  // cast as transparent, at the very start of a segment; rendered in slabs of one row. The
  // crossing of the face it shares with its neighbour came out an ulp before that segment's
  // start, so a walker was spawned there, with no walker from the segment's far end, and was
  // dropped. Which side of its crossing a walker walks into now decides, to rounding.
  const Mesh m = latticeWith({0, 0.99999999947362994, 1.4999999994736728}, {0, 0.54705882352941182},
                             {0, 0.25, 0.50000451512073707},
                             {0.211761474609375, 0.1875, 0.39607843147350291, 0.3960723876953125, 0, 0, 0,
                              2.3841857910167092e-07, 1.5258789062499946e-05, 0.99999999985938859,
                              0.39607840785665399, 1.4016565685892601e-15, 0.39607843137254772, 0.396078431372549, 0,
                              1.0011717677116394e-08, 0, 3.6023121334841091e-13},
                             false, [](int i, int, int) { return i == 1; });
  TransferFunction tf;
  tf.colorX = {0, 0.39456990559895833, 0.53333332515230369, 1};
  tf.colorRGB = {{0.396078431372549, 0.396078431372549, 0.39607241130342669},
                 {3.5882955677982165e-13, 0.39607843137222432, 0.396078431372549},
                 {0, 2.5629997253417969e-06, 0},
                 {9.2219196092414163e-11, 0.39456990559895833, 0.53333332515230369}};
  tf.opacityX = {0, 0.0001220703125, 0.396078431372549, 1};
  tf.opacity = {0, 0, 0.7578125, 1.4210854715202004e-14};
  tf.unitDistance = 0.016731042616862559;
  const Camera cam = makeCamera({3.0941659711781413, 2.5182931358500222, -0.3680763910545326},
                                {0.72391925683645209, 0.1480465921496493, 0.12451943794531192},
                                {0.57735026918962584, 0.57735026918962584, 0.57735026918962584}, true,
                                0.25096563923011322, 14, 11, 0.00083655213076704407, 5.8976925219076604);
  const std::vector<uint8_t> bytes = encodeInPieces(m, 2);
  StreamOptions so;
  so.pointArrays = {"s"};
  for (const Integrator integrator : {Integrator::Exact, Integrator::Sampled})
    for (const int threads : {1, 2}) {
      SCOPED_TRACE(std::to_string(threads) + " thread(s)");
      FileRenderOptions fo;
      fo.render.integrator = integrator;
      fo.render.sampleDistance = 0.0083655213076704402;
      fo.render.threads = threads;
      fo.render.depthLimit.assign(size_t(cam.width) * cam.height, 0.f);
      fo.render.maxWalkerBytes = 48; // a row at a time
      Image image;
      FileRenderCounters k;
      ASSERT_TRUE(renderFile(bytes.data(), bytes.size(), so, ScalarSelection{}, cam, tf, fo, image, &k).isOk());
      EXPECT_EQ(k.total.raysDropped, 0u);
      EXPECT_GT(k.total.tetsDecoded, 10 * m.tetCount()) << "not rendered in slabs";
      EXPECT_EQ(*std::max_element(image.rgba.begin(), image.rgba.end()), 0.f) << "nothing lies in front of the depth";
    }
}

TEST(RenderStream, NothingSpawnedBehindTheOrigin) {
  // Found by the render fuzzer: a slab 6.8e-5 thick, one cell split the other way round and
  // glued by zero-volume tetrahedra (cast as transparent), in a file of two pieces, seen from
  // just below. A pixel's line has a segment of one piece wholly behind the rays' origin, which
  // the setup leaves out, ending in the plane of a zero-volume tetrahedron's face; the
  // crossing of that face came out 1e-13 past the segment's end (thin faces amplify rounding),
  // beyond a tolerance of 1e-12 of t, so a walker was spawned there and dropped. The tolerance
  // is now 1e-9 of the face's coordinates.
  const Mesh m = latticeWith({0, 0.54705882352941182, 1.2406020220588236}, {0, 0.70882352941176474, 1.4176470588235295},
                             {0, 6.8437497025908842e-05},
                             {0.39607843132963516, 0.21176470588235294, 0.21176470588235294, 2.8213595641615047e-10,
                              0.21176470588235294, 0.21176470588235294, 0.21176470588235294, 0.21176470588235294,
                              0.21176470588235294, 0.21176475286483765, 0.21176470588235294, 0.21176470588235294,
                              0.21176470588235294, 0, 0.39453727016134149, 0.16560967038659585, 0.4823529411764706,
                              0.21176470588235294},
                             false, [](int i, int j, int) { return i == 0 && j == 1; });
  ASSERT_EQ(m.tetCount(), 22u);
  const TransferFunction tf = constantTf({0.21176470588235294, 0.21176470588235294, 0.21176470588235294},
                                         0.21176470588235294, 0.4177670704112908);
  const Camera cam = makeCamera({0.4427988761637151, 0.5312174781482828, -0.1543101125391752},
                                {0.47901373920596468, 0.56753625758831761, -0.14125305307493422},
                                {-0.89088430780249139, -0.32117544043561774, -0.32120318580652735}, true,
                                0.28257454364689433, 14, 11, 0.00094191514548964776, 2.8786704480139162);
  const std::vector<uint8_t> bytes = encodeInPieces(m, 2);
  StreamOptions so;
  so.pointArrays = {"s"};
  const ReferenceScene scene(m, pointValues(m, "s"), ScalarLocation::Points);
  ReferenceOptions refOptions;
  refOptions.envelopeShift = envelopeShiftOf(cam);
  const ReferenceImage ref = renderReferenceFull(scene, cam, tf, refOptions);
  for (const int threads : {1, 2}) {
    SCOPED_TRACE(std::to_string(threads) + " thread(s)");
    FileRenderOptions fo;
    fo.render.threads = threads;
    Image image;
    FileRenderCounters k;
    ASSERT_TRUE(renderFile(bytes.data(), bytes.size(), so, ScalarSelection{}, cam, tf, fo, image, &k).isOk());
    EXPECT_EQ(k.total.raysDropped, 0u);
    const ImageErrors e = compareToRange(image, ref.lo, ref.hi);
    EXPECT_LE(e.maxAbsAll, kLevel) << e.levels();
  }
}

TEST(RenderStream, DegenerateCamerasAreRefused) {
  // No view direction or no frame around it: refused with a reason, by renderStream and by
  // renderFile (which could otherwise cull every piece with it and return a blank image). The
  // render fuzzer made the first one: an eye a few units in the last place from its focal
  // point at 1e9, rounded onto it.
  const Mesh m = boxSx(2);
  const std::vector<uint8_t> bytes = encodeMesh(m);
  const Camera good = makeCamera({2.2, 1.7, 1.9}, {0.5, 0.5, 0.5}, {0, 0, 1}, false, 60, 8, 8);
  std::vector<std::pair<std::string, Camera>> bad;
  auto add = [&](const std::string& why, const std::function<void(Camera&)>& change) {
    Camera c = good;
    change(c);
    bad.emplace_back(why, c);
  };
  add("position on the focal point", [](Camera& c) { std::copy(c.focalPoint, c.focalPoint + 3, c.position); });
  add("view-up along the view", [](Camera& c) { for (int k = 0; k < 3; ++k) c.viewUp[k] = c.focalPoint[k] - c.position[k]; });
  add("view-up zero", [](Camera& c) { c.viewUp[0] = c.viewUp[1] = c.viewUp[2] = 0; });
  add("NaN position", [](Camera& c) { c.position[1] = std::nan(""); });
  add("infinite far plane", [](Camera& c) { c.farClip = HUGE_VAL; });
  add("view angle 180", [](Camera& c) { c.viewAngle = 180; });
  add("view angle 0", [](Camera& c) { c.viewAngle = 0; });
  add("near plane at the eye", [](Camera& c) { c.nearClip = 0; });
  add("near beyond far", [](Camera& c) { c.nearClip = 2 * c.farClip; });
  add("parallel scale 0", [](Camera& c) { c.parallel = true; c.parallelScale = 0; });
  StreamOptions so;
  so.pointArrays = {"s"};
  Image image;
  for (const auto& [why, cam] : bad) {
    SCOPED_TRACE(why);
    EXPECT_FALSE(checkCamera(cam).isOk());
    TetStream stream;
    ASSERT_TRUE(stream.open(bytes.data(), bytes.size(), so).isOk());
    const Status s = renderStream(stream, ScalarSelection{}, cam, kTf, RenderOptions{}, image);
    EXPECT_EQ(s.code(), StatusCode::InvalidArgument);
    EXPECT_EQ(s.message().rfind("invalid camera: ", 0), 0u) << s.message();
    EXPECT_EQ(renderFile(bytes.data(), bytes.size(), so, ScalarSelection{}, cam, kTf, FileRenderOptions{}, image).code(),
              StatusCode::InvalidArgument);
  }
  // What is allowed: a parallel projection from its near plane at 0, a view-up off the normal.
  Camera parallel = makeCamera({0.5, 0.5, 3}, {0.5, 0.5, 0}, {0, 1, 0}, true, 0.6, 8, 8);
  parallel.nearClip = 0;
  Camera tilted = good;
  tilted.viewUp[0] = good.focalPoint[0] - good.position[0] + 1e-3;
  tilted.viewUp[1] = good.focalPoint[1] - good.position[1];
  tilted.viewUp[2] = good.focalPoint[2] - good.position[2];
  for (const Camera& cam : {good, parallel, tilted}) {
    EXPECT_TRUE(checkCamera(cam).isOk()) << checkCamera(cam).message();
    TetStream stream;
    ASSERT_TRUE(stream.open(bytes.data(), bytes.size(), so).isOk());
    EXPECT_TRUE(renderStream(stream, ScalarSelection{}, cam, kTf, RenderOptions{}, image).isOk());
  }
}

TEST(RenderStream, CellScalars) {
  const Case cases[] = {prepare("box c=x n=8", boxSx(8), true), prepare("nested shells", nestedShells(10), true)};
  for (const Case& c : cases) {
    checkView(c, "perspective 60 oblique", makeCamera({2.4, 1.1, -1.3}, {0.5, 0.5, 0.5}, {0, 0, 1}, false, 60, 64, 64), kTf);
    checkView(c, "parallel oblique", makeCamera({2.5, 3.5, 4.5}, {0.5, 0.5, 0.5}, {0, 0, 1}, true, 1.0, 64, 64), kTf);
  }
}

#else

TEST(RenderStream, EngineNotBuilt) {
  GTEST_SKIP() << "no gatun_core source defines renderStream yet; configure with "
                  "-DGATUN_RENDER_ENGINE_TESTS=ON to build the engine tests anyway";
}

#endif
