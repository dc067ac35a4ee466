// The float64 reference renderer (see ReferenceRenderer.h for the conventions).
#include "ReferenceRenderer.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace gatun {
namespace testing {

namespace {

double readNumber(const DataArray& a, size_t index) {
  const uint8_t* p = a.bytes.data() + index * scalarSize(a.type);
  switch (a.type) {
  case ScalarType::Int8: { int8_t v; std::memcpy(&v, p, 1); return v; }
  case ScalarType::UInt8: { uint8_t v; std::memcpy(&v, p, 1); return v; }
  case ScalarType::Int16: { int16_t v; std::memcpy(&v, p, 2); return v; }
  case ScalarType::UInt16: { uint16_t v; std::memcpy(&v, p, 2); return v; }
  case ScalarType::Int32: { int32_t v; std::memcpy(&v, p, 4); return v; }
  case ScalarType::UInt32: { uint32_t v; std::memcpy(&v, p, 4); return v; }
  case ScalarType::Int64: { int64_t v; std::memcpy(&v, p, 8); return double(v); }
  case ScalarType::UInt64: { uint64_t v; std::memcpy(&v, p, 8); return double(v); }
  case ScalarType::Float32: { float v; std::memcpy(&v, p, 4); return v; }
  case ScalarType::Float64: { double v; std::memcpy(&v, p, 8); return v; }
  default: throw std::invalid_argument("points must be numeric");
  }
}

inline double dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline void cross(const double a[3], const double b[3], double c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}
inline void sub(const double a[3], const double b[3], double c[3]) {
  c[0] = a[0] - b[0]; c[1] = a[1] - b[1]; c[2] = a[2] - b[2];
}
inline int sgn(double x) { return x > 0 ? 1 : x < 0 ? -1 : 0; }

// The symbolic perturbation for rays lying in a face plane: a fixed direction with no rational
// relation between its components, and a second one should a normal be orthogonal to the first.
const double kPerturb1[3] = {1.0, 1.4142135623730951, 1.7320508075688772};
const double kPerturb2[3] = {2.2360679774997898, -2.6457513110645907, 1.0};

} // namespace

void cameraFrame(const Camera& c, double f[3], double r[3], double u[3]) {
  // The same construction as rayForPixel (Camera.cpp).
  for (int k = 0; k < 3; ++k) f[k] = c.focalPoint[k] - c.position[k];
  auto normalize = [](double v[3]) {
    double n = std::sqrt(dot(v, v));
    if (n > 0) for (int k = 0; k < 3; ++k) v[k] /= n;
  };
  normalize(f);
  cross(f, c.viewUp, r);
  normalize(r);
  cross(r, f, u);
}

// ---------------------------------------------------------------------------------------------
// Geometry

ReferenceScene::ReferenceScene(const Mesh& mesh, const std::vector<double>& scalars, ScalarLocation where) {
  const size_t np = size_t(mesh.pointCount()), nt = size_t(mesh.tetCount());
  if (mesh.points.components != 3) throw std::invalid_argument("points need 3 components");
  if (where == ScalarLocation::Points ? scalars.size() != np : scalars.size() != nt)
    throw std::invalid_argument("one scalar per point (or per cell) expected");
  std::vector<std::array<double, 3>> world(np);
  double lo[3] = {INFINITY, INFINITY, INFINITY};
  for (size_t p = 0; p < np; ++p)
    for (int k = 0; k < 3; ++k) {
      world[p][k] = readNumber(mesh.points, 3 * p + k);
      lo[k] = std::min(lo[k], world[p][k]);
    }
  if (np) std::memcpy(Origin, lo, sizeof Origin);
  Points.resize(np);
  for (size_t p = 0; p < np; ++p)
    for (int k = 0; k < 3; ++k) Points[p][k] = world[p][k] - Origin[k];

  Tets.resize(nt);
  for (size_t t = 0; t < nt; ++t) {
    Tet& T = Tets[t];
    for (int k = 0; k < 4; ++k) {
      T.v[k] = mesh.tets[4 * t + k];
      if (T.v[k] >= np) throw std::invalid_argument("tetrahedron refers to a missing point");
      T.s[k] = where == ScalarLocation::Points ? scalars[T.v[k]] : scalars[t];
    }
    const double* P[4] = {Points[T.v[0]].data(), Points[T.v[1]].data(), Points[T.v[2]].data(), Points[T.v[3]].data()};
    double e1[3], e2[3], e3[3], c[3];
    sub(P[1], P[0], e1); sub(P[2], P[0], e2); sub(P[3], P[0], e3);
    cross(e2, e3, c);
    const double vol6 = dot(e1, c);
    double longest = 0;
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) {
        double d[3];
        sub(P[a], P[b], d);
        longest = std::max(longest, dot(d, d));
      }
    longest = std::sqrt(longest);
    bool zero = !(std::abs(vol6) > 1e-13 * longest * longest * longest);
    for (int a = 0; a < 4 && !zero; ++a)
      for (int b = a + 1; b < 4; ++b)
        if (T.v[a] == T.v[b]) zero = true;
    for (int k = 0; k < 4 && !zero; ++k) {
      uint32_t ids[3], n = 0;
      for (int m = 0; m < 4; ++m)
        if (m != k) ids[n++] = T.v[m];
      std::sort(ids, ids + 3);
      Face& F = T.face[k];
      F.a = ids[0];
      double ab[3], ac[3], av[3];
      sub(Points[ids[1]].data(), Points[ids[0]].data(), ab);
      sub(Points[ids[2]].data(), Points[ids[0]].data(), ac);
      cross(ab, ac, F.n);
      sub(P[k], Points[ids[0]].data(), av);
      F.sigma = int8_t(sgn(dot(F.n, av)));
      if (F.sigma == 0) { zero = true; break; }
      double nw = dot(F.n, kPerturb1);
      if (nw == 0) nw = dot(F.n, kPerturb2);
      F.inPlaneInside = F.sigma * nw > 0;
    }
    T.zero = zero;
    if (zero) ++ZeroVolume;
    else if (vol6 < 0) ++Inverted;
  }
}

bool ReferenceScene::clip(const Tet& T, const double o[3], const double d[3], double tMax, RefPiece& out) const {
  double tIn = 0, tOut = tMax;
  double alpha[4], beta[4];
  for (int k = 0; k < 4; ++k) {
    const Face& F = T.face[k];
    // Face plane value along the ray: f(t) = n . (o + t d - a) = alpha + beta t. Computed from the
    // canonical face data only, so both tetrahedra on a face get the same bits (up to sigma).
    double oa[3];
    sub(o, Points[F.a].data(), oa);
    alpha[k] = dot(F.n, oa);
    beta[k] = dot(F.n, d);
    if (beta[k] == 0) {
      const bool inside = alpha[k] == 0 ? F.inPlaneInside : F.sigma * alpha[k] > 0;
      if (!inside) return false;
    } else {
      const double ts = -alpha[k] / beta[k];
      if (F.sigma * beta[k] > 0) tIn = std::max(tIn, ts);
      else tOut = std::min(tOut, ts);
    }
    if (!(tOut > tIn)) return false;
  }
  // Barycentric coordinates from the face plane values (lambda_k = 0 on face k).
  auto scalarAt = [&](double t) {
    double w[4], sum = 0;
    for (int k = 0; k < 4; ++k) {
      w[k] = std::max(0.0, T.face[k].sigma * (alpha[k] + beta[k] * t));
      sum += w[k];
    }
    if (!(sum > 0)) return 0.25 * (T.s[0] + T.s[1] + T.s[2] + T.s[3]);
    double s = 0;
    for (int k = 0; k < 4; ++k) s += w[k] * T.s[k];
    return s / sum;
  };
  out.t0 = tIn;
  out.t1 = tOut;
  if (T.s[0] == T.s[1] && T.s[1] == T.s[2] && T.s[2] == T.s[3]) out.s0 = out.s1 = T.s[0];
  else { out.s0 = scalarAt(tIn); out.s1 = scalarAt(tOut); }
  return true;
}

std::vector<RefPiece> ReferenceScene::pieces(const Ray& ray, const uint32_t* candidates, size_t count) const {
  Ray local = ray;
  sub(ray.origin, Origin, local.origin);
  return localPieces(local, candidates, count);
}

Camera ReferenceScene::localCamera(const Camera& c) const {
  Camera l = c;
  sub(c.position, Origin, l.position);
  sub(c.focalPoint, Origin, l.focalPoint);
  return l;
}

std::vector<RefPiece> ReferenceScene::localPieces(const Ray& ray, const uint32_t* candidates, size_t count) const {
  const double* o = ray.origin;
  std::vector<RefPiece> out;
  for (size_t c = 0; c < count; ++c) {
    const uint32_t t = candidates ? candidates[c] : uint32_t(c);
    const Tet& T = Tets[t];
    if (T.zero) continue;
    RefPiece p;
    if (clip(T, o, ray.direction, ray.tMax, p)) {
      p.tet = t;
      out.push_back(p);
    }
  }
  std::sort(out.begin(), out.end(), [](const RefPiece& a, const RefPiece& b) {
    return a.t0 != b.t0 ? a.t0 < b.t0 : a.t1 != b.t1 ? a.t1 < b.t1 : a.tet < b.tet;
  });
  return out;
}

std::vector<RefPiece> ReferenceScene::pieces(const Ray& ray) const { return pieces(ray, nullptr, Tets.size()); }

// ---------------------------------------------------------------------------------------------
// Integration

namespace {

constexpr long double kMaxDepth = 80.0L; // exp(-80) < 2e-35: nothing behind can show

// 8-point Gauss-Legendre on [-1, 1].
const long double kGlX[4] = {0.183434642495649804939476142360184L, 0.525532409916328985817739049189246L,
                             0.796666477413626739591553936475831L, 0.960289856497536231683560868569473L};
const long double kGlW[4] = {0.362683783378361982965150449277195L, 0.313706645877887287337962201986601L,
                             0.222381034453374470544355994426241L, 0.101228536290376259152531354309962L};

struct Quad {
  long double v[4] = {0, 0, 0, 0};
  Quad& operator+=(const Quad& o) { for (int k = 0; k < 4; ++k) v[k] += o.v[k]; return *this; }
};

// One sub-piece: no colour or opacity node strictly inside, so colour and attenuation are linear
// in x on [0, L] between their values at the ends (taken from the TransferFunction evaluators):
// tau(x) = tauA + 2 a2 x, Phi(x) = x (tauA + a2 x), c(x) = cA + (cB - cA) x / L. Interpolating in
// long double (rather than evaluating the transfer function at s(x) in double) keeps the
// integrand free of the cancellation noise tau(s) has next to a zero of the opacity.
struct SubPiece {
  long double L, tauA, a2;
  long double cA[3], cB[3];
  long double phi(long double x) const { return x * (tauA + a2 * x); }
  // x where Phi(x) = p (0 <= p <= Phi(L)); the cancellation-free root of a2 x^2 + tauA x - p.
  long double phiInverse(long double p) const {
    const long double disc = std::max(0.0L, tauA * tauA + 4 * a2 * p);
    const long double den = tauA + std::sqrt(disc);
    return den > 0 ? std::min(L, 2 * p / den) : L;
  }
  // (c tau, tau) exp(-(Phi(x) - base)).
  Quad f(long double x, long double base) const {
    const long double tau = std::max(0.0L, tauA + 2 * a2 * x), u = x / L;
    const long double w = tau * std::exp(-(phi(x) - base));
    Quad q;
    for (int k = 0; k < 3; ++k) q.v[k] = (cA[k] + (cB[k] - cA[k]) * u) * w;
    q.v[3] = w;
    return q;
  }
  Quad gauss(long double a, long double b, long double base) const {
    const long double h = 0.5L * (b - a), m = 0.5L * (a + b);
    Quad q;
    for (int i = 0; i < 4; ++i) {
      Quad l = f(m - h * kGlX[i], base), r = f(m + h * kGlX[i], base);
      for (int k = 0; k < 4; ++k) q.v[k] += kGlW[i] * (l.v[k] + r.v[k]);
    }
    for (int k = 0; k < 4; ++k) q.v[k] *= h;
    return q;
  }
  Quad adapt(long double a, long double b, long double base, const Quad& whole, long double tol, int depth) const {
    const long double m = 0.5L * (a + b);
    Quad left = gauss(a, m, base), right = gauss(m, b, base), both = left;
    both += right;
    long double diff = 0;
    for (int k = 0; k < 4; ++k) diff = std::max(diff, std::abs(both.v[k] - whole.v[k]));
    // GL8 is all but exact on these smooth integrands: one or two levels suffice; the depth cap
    // only guards against a tolerance below the rounding of the sums.
    if (diff <= tol || depth >= 24) return both;
    Quad out = adapt(a, m, base, left, 0.5L * tol, depth + 1);
    out += adapt(m, b, base, right, 0.5L * tol, depth + 1);
    return out;
  }
};

// Front-to-back accumulation: colour and total optical depth.
struct Accumulator {
  const TransferFunction& tf;
  long double r = 0, g = 0, b = 0, depth = 0;
  std::vector<double> nodes;
  explicit Accumulator(const TransferFunction& t) : tf(t) {}
  bool done() const { return depth > kMaxDepth; }

  void addSub(double sa, double sb, long double L) {
    if (!(L > 0) || done()) return;
    const long double inv = 1.0L / (long double)tf.unitDistance;
    const long double tauA = tf.opacityAt(sa) * inv, tauB = tf.opacityAt(sb) * inv;
    const long double phiL = 0.5L * (tauA + tauB) * L;
    if (!(phiL > 0)) return;
    const RefRgba q = quadratureSubPiece(tf, sa, sb, L);
    const long double w = std::exp(-depth);
    r += w * q.r; g += w * q.g; b += w * q.b;
    depth += phiL;
  }

  void addPiece(double s0, double s1, long double L) {
    if (!(L > 0) || done()) return;
    nodes.clear();
    const double lo = std::min(s0, s1), hi = std::max(s0, s1);
    for (const auto* xs : {&tf.colorX, &tf.opacityX})
      for (double x : *xs)
        if (x > lo && x < hi) nodes.push_back(x);
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
    if (s1 < s0) std::reverse(nodes.begin(), nodes.end());
    double prevS = s0;
    long double prevU = 0;
    for (size_t i = 0; i <= nodes.size(); ++i) {
      const double s = i < nodes.size() ? nodes[i] : s1;
      const long double u = i < nodes.size() ? ((long double)s - s0) / ((long double)s1 - s0) : 1.0L;
      addSub(prevS, s, (u - prevU) * L);
      prevS = s;
      prevU = u;
    }
  }

  RefRgba result() const {
    RefRgba o;
    o.r = r; o.g = g; o.b = b;
    o.a = -std::expm1(-depth);
    return o;
  }
};

} // namespace

RefRgba quadratureSubPiece(const TransferFunction& tf, double s0, double s1, long double L) {
  RefRgba out;
  if (!(L > 0)) return out;
  SubPiece sp;
  sp.L = L;
  const long double invUnit = 1.0L / (long double)tf.unitDistance;
  const long double tauA = tf.opacityAt(s0) * invUnit, tauB = tf.opacityAt(s1) * invUnit;
  const std::array<double, 3> cA = tf.color(s0), cB = tf.color(s1);
  for (int k = 0; k < 3; ++k) { sp.cA[k] = cA[size_t(k)]; sp.cB[k] = cB[size_t(k)]; }
  sp.tauA = tauA;
  sp.a2 = (tauB - tauA) / (2 * L);
  const long double phiL = sp.phi(L);
  if (!(phiL > 0)) return out;
  // Cut where Phi crosses 1, 2, 3, ...: at most one e-fold per interval, so the integrand is
  // smooth and well resolved on every interval whatever the total depth.
  long double a = 0, base = 0;
  for (int level = 1;; ++level) {
    const bool last = !(level < phiL) || level > kMaxDepth;
    const long double b = last ? (phiL > kMaxDepth ? sp.phiInverse(kMaxDepth) : L) : sp.phiInverse(level);
    if (b > a) {
      const long double weight = -std::expm1(-(sp.phi(b) - base)); // int of tau exp(-(Phi - base))
      if (weight > 0) {
        const Quad whole = sp.gauss(a, b, base);
        const Quad q = sp.adapt(a, b, base, whole, 1e-12L * weight + 1e-30L, 0);
        const long double scale = std::exp(-base);
        out.r += scale * q.v[0]; out.g += scale * q.v[1]; out.b += scale * q.v[2]; out.a += scale * q.v[3];
      }
      a = b;
    }
    if (last) break;
    base = level;
  }
  return out;
}

RefRgba integratePiece(const TransferFunction& tf, double s0, double s1, double L) {
  Accumulator acc(tf);
  acc.addPiece(s0, s1, L);
  return acc.result();
}

RefRgba integratePieces(const TransferFunction& tf, const std::vector<RefPiece>& pieces) {
  Accumulator acc(tf);
  for (const RefPiece& p : pieces) {
    if (acc.done()) break;
    acc.addPiece(p.s0, p.s1, (long double)p.t1 - (long double)p.t0);
  }
  return acc.result();
}

RefRgba samplePieces(const TransferFunction& tf, const std::vector<RefPiece>& pieces, double step) {
  long double r = 0, g = 0, b = 0, transmit = 1;
  for (const RefPiece& p : pieces) {
    if (!(p.t1 > p.t0)) continue;
    // The first middle of a step, (k + 1/2) step, at or after t0 (as the engine finds it).
    double k = std::ceil(p.t0 / step - 0.5);
    if ((k + 0.5) * step < p.t0) ++k;
    else if ((k - 0.5) * step >= p.t0) --k;
    for (double t = (k + 0.5) * step; t < p.t1; t = (++k + 0.5) * step) {
      const long double s = p.s0 + ((long double)p.s1 - p.s0) * ((long double)t - p.t0) / ((long double)p.t1 - p.t0);
      const long double alpha = -std::expm1(-(long double)tf.opacityAt(double(s)) / tf.unitDistance * step);
      const std::array<double, 3> c = tf.color(double(s));
      r += transmit * alpha * c[0];
      g += transmit * alpha * c[1];
      b += transmit * alpha * c[2];
      transmit *= 1 - alpha;
    }
  }
  RefRgba o;
  o.r = r; o.g = g; o.b = b;
  o.a = 1 - transmit;
  return o;
}

// ---------------------------------------------------------------------------------------------
// Images

Image ReferenceImage::toImage() const {
  Image im;
  im.width = width;
  im.height = height;
  im.rgba.resize(rgba.size());
  for (size_t k = 0; k < rgba.size(); ++k) im.rgba[k] = float(rgba[k]);
  return im;
}

namespace {

// Per-pixel candidate tetrahedra (CSR): those whose projected bounding box, widened by a pixel,
// holds the pixel centre. Conservative: the projection of the part of a tetrahedron that rays can
// reach (depth >= near) lies inside the bounding box of the projected vertices of that part.
struct Bins {
  std::vector<uint32_t> start, items;
};

Bins binTets(const ReferenceScene& scene, const Camera& cam) {
  const int W = cam.width, H = cam.height;
  double f[3], r[3], u[3];
  cameraFrame(cam, f, r, u);
  const double* org = scene.localOrigin();
  double pos[3] = {cam.position[0] - org[0], cam.position[1] - org[1], cam.position[2] - org[2]};
  const double aspect = double(W) / double(H);
  const double tanH = std::tan(0.5 * cam.viewAngle * M_PI / 180.0);
  const bool perspectiveClip = !cam.parallel && cam.nearClip > 0;
  const double cut = 0.5 * cam.nearClip; // perspective: keep the part at depth >= near / 2
  std::vector<std::array<int, 4>> box(scene.tetCount());
  std::vector<uint32_t> count(size_t(W) * H + 1, 0);
  for (uint32_t t = 0; t < scene.tetCount(); ++t) {
    box[t] = {1, 0, 1, 0}; // empty
    if (scene.isZeroVolume(t)) continue;
    double q[4][3], depth[4];
    for (int k = 0; k < 4; ++k) {
      sub(scene.vertex(t, k).data(), pos, q[k]);
      depth[k] = dot(q[k], f);
    }
    const double maxDepth = std::max(std::max(depth[0], depth[1]), std::max(depth[2], depth[3]));
    const double minDepth = std::min(std::min(depth[0], depth[1]), std::min(depth[2], depth[3]));
    const double slack = 1e-9 * (std::abs(cam.nearClip) + std::abs(cam.farClip) + 1);
    if (maxDepth < cam.nearClip - slack || minDepth > cam.farClip + slack) continue;
    int i0 = 0, i1 = W - 1, j0 = 0, j1 = H - 1;
    if (cam.parallel || perspectiveClip) {
      std::vector<std::array<double, 3>> pts;
      if (cam.parallel) {
        for (int k = 0; k < 4; ++k) pts.push_back({q[k][0], q[k][1], q[k][2]});
      } else {
        for (int k = 0; k < 4; ++k)
          if (depth[k] >= cut) pts.push_back({q[k][0], q[k][1], q[k][2]});
        for (int a = 0; a < 4; ++a)
          for (int b = a + 1; b < 4; ++b)
            if ((depth[a] < cut) != (depth[b] < cut)) {
              const double w = (cut - depth[a]) / (depth[b] - depth[a]);
              std::array<double, 3> p;
              for (int c = 0; c < 3; ++c) p[c] = q[a][c] + w * (q[b][c] - q[a][c]);
              pts.push_back(p);
            }
      }
      double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
      for (const auto& p : pts) {
        double x = dot(p.data(), r), y = dot(p.data(), u);
        if (cam.parallel) {
          x /= cam.parallelScale * aspect;
          y /= cam.parallelScale;
        } else {
          const double dz = std::max(dot(p.data(), f), 0.5 * cut);
          x /= dz * tanH * aspect;
          y /= dz * tanH;
        }
        const double px = (x - cam.windowCenter[0] + 1) * 0.5 * W - 0.5;
        const double py = (y - cam.windowCenter[1] + 1) * 0.5 * H - 0.5;
        xlo = std::min(xlo, px); xhi = std::max(xhi, px);
        ylo = std::min(ylo, py); yhi = std::max(yhi, py);
      }
      if (pts.empty() || !(xhi >= -2) || !(xlo <= W + 1) || !(yhi >= -2) || !(ylo <= H + 1)) continue;
      i0 = std::max(0, int(std::ceil(xlo - 1)));
      i1 = std::min(W - 1, int(std::floor(xhi + 1)));
      j0 = std::max(0, int(std::ceil(ylo - 1)));
      j1 = std::min(H - 1, int(std::floor(yhi + 1)));
    }
    box[t] = {i0, i1, j0, j1};
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) ++count[size_t(j) * W + i + 1];
  }
  Bins bins;
  bins.start.resize(count.size());
  for (size_t p = 1; p < count.size(); ++p) count[p] += count[p - 1];
  bins.start = count;
  bins.items.resize(count.back());
  std::vector<uint32_t> fill(count.begin(), count.end() - 1);
  for (uint32_t t = 0; t < scene.tetCount(); ++t)
    for (int j = box[t][2]; j <= box[t][3]; ++j)
      for (int i = box[t][0]; i <= box[t][1]; ++i) bins.items[fill[size_t(j) * W + i]++] = t;
  return bins;
}

} // namespace

ReferenceImage renderReferenceFull(const ReferenceScene& scene, const Camera& cam, const TransferFunction& tf,
                                   const ReferenceOptions& options) {
  ReferenceImage out;
  const int W = cam.width, H = cam.height;
  out.width = W;
  out.height = H;
  out.rgba.assign(size_t(W) * H * 4, 0.0);
  out.stats.assign(size_t(W) * H, {});
  const bool envelope = options.envelopeShift > 0;
  if (envelope) {
    out.lo.assign(out.rgba.size(), 0.0);
    out.hi.assign(out.rgba.size(), 0.0);
  }
  Bins bins;
  if (options.binning) bins = binTets(scene, cam);
  double f[3], r[3], u[3];
  cameraFrame(cam, f, r, u);
  const Camera local = scene.localCamera(cam); // its rays in the scene's local coordinates

  auto renderRay = [&](const Ray& ray, size_t pix, ReferencePixelStats* st) {
    const std::vector<RefPiece> ps =
        options.binning
            ? scene.localPieces(ray, bins.items.data() + bins.start[pix], bins.start[pix + 1] - bins.start[pix])
            : scene.localPieces(ray, nullptr, scene.tetCount());
    if (st) {
      double end = 0;
      for (const RefPiece& p : ps) {
        st->length += p.t1 - p.t0;
        // A new segment unless this piece starts where the previous ones ended (up to rounding
        // where pieces meet at an edge or a vertex rather than at a shared face).
        if (st->pieces == 0 || p.t0 > end + 1e-9 * std::max(1.0, std::abs(end))) ++st->segments;
        ++st->pieces;
        end = st->pieces == 1 ? p.t1 : std::max(end, p.t1);
      }
    }
    const RefRgba c = options.sampleStep > 0 ? samplePieces(tf, ps, options.sampleStep) : integratePieces(tf, ps);
    return std::array<double, 4>{double(c.r), double(c.g), double(c.b), double(c.a)};
  };

  std::atomic<int> nextRow{0};
  auto worker = [&]() {
    for (int j = nextRow++; j < H; j = nextRow++)
      for (int i = 0; i < W; ++i) {
        const size_t pix = size_t(j) * W + i;
        Ray ray = rayForPixel(local, i, j);
        if (!options.depthLimit.empty()) ray.tMax = std::min(ray.tMax, double(options.depthLimit[pix]));
        const std::array<double, 4> c = renderRay(ray, pix, &out.stats[pix]);
        for (int k = 0; k < 4; ++k) out.rgba[4 * pix + k] = c[k];
        if (envelope) {
          std::array<double, 4> lo = c, hi = c;
          const double* axes[2] = {r, u};
          for (int a = 0; a < 2; ++a)
            for (double sign : {-1.0, 1.0}) {
              Ray shifted = ray;
              for (int k = 0; k < 3; ++k) shifted.origin[k] += sign * options.envelopeShift * axes[a][k];
              const std::array<double, 4> v = renderRay(shifted, pix, nullptr);
              for (int k = 0; k < 4; ++k) { lo[k] = std::min(lo[k], v[k]); hi[k] = std::max(hi[k], v[k]); }
            }
          for (int k = 0; k < 4; ++k) { out.lo[4 * pix + k] = lo[k]; out.hi[4 * pix + k] = hi[k]; }
        }
      }
  };
  const int threads = std::max(1, std::min(options.threads, H));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  return out;
}

Image renderReference(const Mesh& mesh, const std::vector<double>& pointScalar, const Camera& camera,
                      const TransferFunction& tf) {
  ReferenceScene scene(mesh, pointScalar, ScalarLocation::Points);
  return renderReferenceFull(scene, camera, tf).toImage();
}

Image renderReferenceCells(const Mesh& mesh, const std::vector<double>& cellScalar, const Camera& camera,
                           const TransferFunction& tf) {
  ReferenceScene scene(mesh, cellScalar, ScalarLocation::Cells);
  return renderReferenceFull(scene, camera, tf).toImage();
}

double envelopeShiftOf(const Camera& c) {
  if (c.parallel) return 1e-4 * 2 * c.parallelScale / c.height;
  double d = 0;
  for (int k = 0; k < 3; ++k) d += (c.focalPoint[k] - c.position[k]) * (c.focalPoint[k] - c.position[k]);
  return 1e-4 * 2 * std::tan(0.5 * c.viewAngle * M_PI / 180) * std::sqrt(d) / c.height;
}

} // namespace testing
} // namespace gatun
