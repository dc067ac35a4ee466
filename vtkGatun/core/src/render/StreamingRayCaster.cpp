#include "StreamingRayCaster.h"
#include "VectorMath.h"

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>
#include <cmath>
#include <cstring>
#include <sstream>

namespace gatun {

class PieceIntegrator {
public:
  static constexpr size_t kBatch = 4096, kMaxBatches = 8;
  std::mutex M;
  std::condition_variable Cv;
  std::deque<std::vector<PieceRecord>> Ready;
  std::vector<std::vector<PieceRecord>> Spare;
  std::vector<PieceRecord> Filling; // the caster's
  bool Done = false;
  std::thread Worker;

  /// Caster side: hand the filled batch over (waiting while kMaxBatches are queued).
  void handOver() {
    std::unique_lock<std::mutex> lock(M);
    Cv.wait(lock, [&] { return Ready.size() < kMaxBatches; });
    Ready.push_back(std::move(Filling));
    Filling = std::vector<PieceRecord>();
    if (!Spare.empty()) {
      Filling = std::move(Spare.back());
      Spare.pop_back();
    }
    Filling.clear();
    Filling.reserve(kBatch);
    Cv.notify_all();
  }
  /// Integrating side: the next batch (the previous one goes back to the spares), or false when
  /// the caster is done and nothing is left.
  bool take(std::vector<PieceRecord>& batch) {
    std::unique_lock<std::mutex> lock(M);
    if (batch.capacity()) {
      batch.clear();
      Spare.push_back(std::move(batch));
      batch = std::vector<PieceRecord>();
    }
    Cv.wait(lock, [&] { return !Ready.empty() || Done; });
    if (Ready.empty()) return false;
    batch = std::move(Ready.front());
    Ready.pop_front();
    Cv.notify_all();
    return true;
  }
  /// Caster side: hand over what is left and wait until all of it is composited.
  void finish() {
    if (!Worker.joinable()) return;
    if (!Filling.empty()) handOver();
    {
      std::lock_guard<std::mutex> lock(M);
      Done = true;
      Cv.notify_all();
    }
    Worker.join();
  }
};

struct Crossing {
  uint32_t pixel;
  uint32_t face;
  double t, s;
};

namespace {
// Pixel centres are displaced by this fraction of a pixel so that rays of axis-aligned views do
// not run exactly through vertices and along edges (Plucker.h resolves what remains exact).
constexpr double kJitterX = 0.7071067811865476e-6, kJitterY = 0.5773502691896258e-6;


// Faces of tetrahedron (0,1,2,3) with the orientation induced by its vertex order: face k omits k.
const int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

/// Radix-3 classification table: index sum_k 3^k (sign_k + 1) of the projected-area signs of the
/// four faces -> the faces in each group. The groups are the two "sides" of the projection (the
/// paper's Figure 7 shapes: a 1+3 split, a 2+2 split, or degenerate ones with edge-on faces).
struct ReadinessTable {
  uint8_t plus[81], minus[81];
  ReadinessTable() {
    for (int i = 0; i < 81; ++i) {
      int x = i;
      plus[i] = minus[i] = 0;
      for (int k = 0; k < 4; ++k, x /= 3) {
        if (x % 3 == 2) plus[i] |= uint8_t(1 << k);
        if (x % 3 == 0) minus[i] |= uint8_t(1 << k);
      }
    }
  }
};
const ReadinessTable kReadiness;
} // namespace

StreamingRayCaster::StreamingRayCaster(TetStream& stream, const ScalarSelection& scalar, const Camera& camera,
                                       const TransferFunction& tf, const RenderOptions& options)
    : Stream(stream), Scalar(scalar), Cam(camera), Tf(tf), Opt(options) {
  for (int k = 0; k < 3; ++k) F[k] = Cam.focalPoint[k] - Cam.position[k];
  normalize(F);
  cross(F, Cam.viewUp, R);
  normalize(R);
  cross(R, F, U);
  TanHalf = std::tan(0.5 * Cam.viewAngle * M_PI / 180.0);
  Aspect = double(Cam.width) / double(Cam.height);
  Step = Opt.sampleDistance > 0 ? Opt.sampleDistance : Tf.unitDistance / 4;
}

StreamingRayCaster::~StreamingRayCaster() {
  if (Integrator) Integrator->finish();
}

RayLine StreamingRayCaster::lineOf(uint32_t pixel) const {
  return lineOf(int(pixel % uint32_t(Cam.width)), int(pixel / uint32_t(Cam.width)));
}

RayLine StreamingRayCaster::lineOf(int i, int j) const {
  const double x = 2.0 * (i + 0.5 + kJitterX) / Cam.width - 1.0, y = 2.0 * (j + 0.5 + kJitterY) / Cam.height - 1.0;
  RayLine l;
  if (Cam.parallel) {
    const double h = Cam.parallelScale;
    for (int k = 0; k < 3; ++k) {
      l.d[k] = F[k];
      l.o[k] = Cam.position[k] + R[k] * x * h * Aspect + U[k] * y * h + F[k] * Cam.nearClip;
    }
    return l;
  }
  double d[3];
  for (int k = 0; k < 3; ++k) d[k] = F[k] + R[k] * x * TanHalf * Aspect + U[k] * y * TanHalf;
  const double len = std::sqrt(dot(d, d));
  for (int k = 0; k < 3; ++k) {
    l.d[k] = d[k] / len;
    l.o[k] = Cam.position[k] + d[k] * Cam.nearClip;
  }
  return l;
}

double StreamingRayCaster::scalarOf(uint32_t v) const {
  if (Scalar.component >= 0) return Stream.pointValue(Scalar.which, v, uint32_t(Scalar.component));
  double m = 0;
  for (uint32_t c = 0; c < Stream.pointComponents(Scalar.which); ++c) {
    const double x = Stream.pointValue(Scalar.which, v, c);
    m += x * x;
  }
  return std::sqrt(m);
}

// The part of piece [t0, t1] (scalars s0, s1) inside [0, limit of the pixel].
Rgba StreamingRayCaster::clipped(double s0, double s1, double t0, double t1, uint32_t pixel) const {
  const double a = std::max(t0, 0.0), b = std::min(t1, double(Limit[pixel]));
  if (!(b > a)) return Rgba{};
  if (a == t0 && b == t1) return integrate(s0, s1, t0, t1);
  auto at = [&](double u) { return t1 > t0 ? s0 + (s1 - s0) * (u - t0) / (t1 - t0) : s0; };
  return integrate(at(a), at(b), a, b);
}

Rgba StreamingRayCaster::integrate(double s0, double s1, double t0, double t1) const {
  if (Opt.integrator == Integrator::Sampled) return integrateSampled(Tf, s0, s1, t0, t1, Step);
  return integrateExact(Tf, s0, s1, t1 - t0);
}

// ---- boundary projection ------------------------------------------------------------------

bool StreamingRayCaster::screenBox(const double (*p)[3], int n, double& xmin, double& xmax, double& ymin,
                                   double& ymax) const {
  int ahead = 0, behind = 0;
  for (int k = 0; k < n; ++k) {
    double rel[3] = {p[k][0] - Cam.position[0], p[k][1] - Cam.position[1], p[k][2] - Cam.position[2]};
    const double depth = dot(rel, F);
    double x, y;
    if (Cam.parallel) {
      x = dot(rel, R) / (Cam.parallelScale * Aspect);
      y = dot(rel, U) / Cam.parallelScale;
    } else {
      if (depth > 0) ++ahead;
      else if (depth < 0) ++behind;
      else return false;
      x = dot(rel, R) / (depth * TanHalf * Aspect);
      y = dot(rel, U) / (depth * TanHalf);
    }
    xmin = std::min(xmin, (x + 1) * 0.5 * Cam.width);
    xmax = std::max(xmax, (x + 1) * 0.5 * Cam.width);
    ymin = std::min(ymin, (y + 1) * 0.5 * Cam.height);
    ymax = std::max(ymax, (y + 1) * 0.5 * Cam.height);
  }
  return !(ahead && behind); // straddling the eye's plane: unbounded
}

void StreamingRayCaster::addBoundaryCrossings(uint32_t face, std::vector<Crossing>& out) const {
  const LiveFace& f = Faces[face];
  double p[3][3], sv[3];
  for (int k = 0; k < 3; ++k) {
    Stream.position(f.v[k], p[k]);
    sv[k] = Scalar.cellData ? 0.0 : scalarOf(f.v[k]); // cell values come with the tetrahedron
  }
  // Crossings are taken along the whole line of each pixel ray, behind its origin too, so that
  // every segment starts and ends on the boundary (see buildSegments). Screen box: the central
  // projection of the triangle, which is bounded unless the triangle meets the plane of the eye.
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  if (!screenBox(p, 3, xmin, xmax, ymin, ymax)) {
    xmin = ymin = -1e300;
    xmax = ymax = 1e300;
  }
  // Clamp in double first: boxes of triangles near the eye's plane are huge (or infinite).
  auto clampIndex = [](double v, int hi) { return int(std::max(-1.0, std::min(double(hi) + 1.0, v))); };
  const int i0 = std::max(0, clampIndex(std::ceil(xmin - 0.5), Cam.width) - 1);
  const int i1 = std::min(Cam.width - 1, clampIndex(std::floor(xmax - 0.5), Cam.width) + 1);
  const int j0 = std::max(0, clampIndex(std::ceil(ymin - 0.5), Cam.height) - 1);
  const int j1 = std::min(Cam.height - 1, clampIndex(std::floor(ymax - 0.5), Cam.height) + 1);
  const double* pp[3] = {p[0], p[1], p[2]};
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      const uint32_t pixel = uint32_t(j) * uint32_t(Cam.width) + uint32_t(i);
      RayLine l = lineOf(pixel);
      double w[3];
      if (!crossTriangle(l, f.v, pp, w)) continue;
      double hit[3];
      for (int c = 0; c < 3; ++c) hit[c] = w[0] * p[0][c] + w[1] * p[1][c] + w[2] * p[2][c] - l.o[c];
      const double t = dot(hit, l.d);
      out.push_back({pixel, face, t, w[0] * sv[0] + w[1] * sv[1] + w[2] * sv[2]});
    }
}

void StreamingRayCaster::projectBoundary() {
  const auto& b = Stream.boundaryFaces();
  const uint32_t nb = uint32_t(b.size() / 3);
  Faces.reserve(nb);
  for (uint32_t i = 0; i < nb; ++i) newFace(&b[3 * i], true);
  // Back-projection splits over the threads (read-only on the stream and the faces).
  const int nt = std::max(1, std::min(Opt.threads, 8));
  std::vector<std::vector<Crossing>> parts(static_cast<size_t>(nt));
  auto work = [&](int part) {
    for (uint32_t i = uint32_t(part); i < nb; i += uint32_t(nt)) addBoundaryCrossings(i, parts[size_t(part)]);
  };
  std::vector<std::thread> pool;
  for (int part = 1; part < nt; ++part) pool.emplace_back(work, part);
  work(0);
  for (auto& th : pool) th.join();
  // One buffer of the exact size, each part freed once copied: the crossings are the largest
  // thing of the setup (24 bytes per subsegment), and growing them would double the peak.
  size_t total = 0;
  for (const auto& part : parts) total += part.size();
  std::vector<Crossing> crossings;
  crossings.reserve(total);
  for (auto& part : parts) {
    crossings.insert(crossings.end(), part.begin(), part.end());
    std::vector<Crossing>().swap(part);
  }
  buildSegments(crossings);
}

// Crossings sorted along each ray alternate in / out (the boundary is closed); an odd count
// means the ray starts inside (camera in the mesh or near plane cutting it): the first segment
// then has only its back subsegment, which walks back to the near plane.
void StreamingRayCaster::buildSegments(std::vector<Crossing>& cr) {
  std::sort(cr.begin(), cr.end(), [](const Crossing& a, const Crossing& b) {
    return a.pixel != b.pixel ? a.pixel < b.pixel : a.t < b.t;
  });
  const uint32_t npix = uint32_t(Cam.width) * uint32_t(Cam.height);
  Rays.reserve(cr.size());
  Segments.reserve(cr.size() / 2);
  auto addRay = [&](uint32_t seg, const Crossing& c, int8_t dir) {
    SubRay r;
    r.segment = seg;
    r.t = c.t;
    r.s = c.s;
    r.dir = dir;
    r.face = c.face;
    r.i = uint16_t(c.pixel % uint32_t(Cam.width));
    r.j = uint16_t(c.pixel / uint32_t(Cam.width));
    Rays.push_back(r);
    ++Segments[seg].open;
    uint32_t id = uint32_t(Rays.size() - 1);
    Rays[id].next = Faces[c.face].rays;
    Faces[c.face].rays = id;
    return id;
  };
  for (size_t i = 0; i < cr.size();) {
    size_t j = i;
    while (j < cr.size() && cr[j].pixel == cr[i].pixel) ++j;
    const double lim = Limit[cr[i].pixel];
    // Along the whole line the crossings pair up (the boundary is closed; an odd last one, from a
    // non-manifold boundary, has no partner and is ignored). A segment is walked from both of its
    // boundary ends even where the near or far plane or opaque geometry cuts it: only the
    // integration is clipped to [0, limit]. Rays then never start or end inside a tetrahedron,
    // which the readiness argument needs.
    for (size_t k = i; k + 1 < j; k += 2) {
      if (cr[k + 1].t <= 0 || cr[k].t >= lim) continue; // wholly behind the origin or beyond the limit
      Segments.push_back({cr[k].pixel, 0});
      if (Opt.segments) SegmentEntry.push_back(cr[k].t);
      const uint32_t seg = uint32_t(Segments.size() - 1);
      uint32_t f = addRay(seg, cr[k], 1);
      uint32_t b = addRay(seg, cr[k + 1], -1);
      Rays[f].partner = b;
      Rays[b].partner = f;
    }
    i = j;
  }
  // first[p]: index of pixel p's first segment; a pixel's segments end where the next one's begin.
  std::vector<uint32_t> first(npix + 1, uint32_t(Segments.size()));
  for (uint32_t s = uint32_t(Segments.size()); s-- > 0;) first[Segments[s].pixel] = s;
  for (uint32_t p = npix; p-- > 0;)
    if (first[p] == Segments.size() || (p + 1 <= npix && first[p] > first[p + 1])) first[p] = first[p + 1];
  PixelSegments.swap(first);
  RaysInFlight = Rays.size();
  C.segments = Segments.size();
  C.peakRaysInFlight = RaysInFlight;
}

// ---- faces and tetrahedra -----------------------------------------------------------------

uint32_t StreamingRayCaster::newFace(const uint32_t v[3], bool boundary) {
  uint32_t id;
  if (!FreeFaces.empty()) {
    id = FreeFaces.back();
    FreeFaces.pop_back();
  } else {
    id = uint32_t(Faces.size());
    Faces.emplace_back();
  }
  LiveFace& f = Faces[id];
  f = LiveFace{};
  f.v[0] = v[0]; f.v[1] = v[1]; f.v[2] = v[2];
  std::sort(f.v, f.v + 3);
  f.boundary = boundary;
  C.peakLiveFaces = std::max<uint64_t>(C.peakLiveFaces, ++LiveFaceCount);
  return id;
}

void StreamingRayCaster::freeFace(uint32_t id) {
  LiveFace& f = Faces[id];
  for (uint32_t r = f.rays; r != kNone;) { // nobody can take these any more
    uint32_t n = Rays[r].next;
    if (!Rays[r].done) {
      ++Dropped;
      finishRay(r);
    }
    r = n;
  }
  f.rays = kNone;
  FreeFaces.push_back(id);
  --LiveFaceCount;
}

bool FacePairing::take(const FaceKey& k, uint32_t& token) {
  if (Slots.empty()) return false;
  const size_t mask = Slots.size() - 1;
  size_t i = home(k);
  while (!(Slots[i].key == k)) {
    if (Slots[i].key.a == kNone) return false;
    i = (i + 1) & mask;
  }
  token = Slots[i].token;
  // Backward shift: move later entries of the probe run into the hole when that keeps them
  // reachable from their home slot, so no tombstones are needed.
  for (size_t hole = i, j = (i + 1) & mask;; j = (j + 1) & mask) {
    if (Slots[j].key.a == kNone) {
      Slots[hole].key.a = kNone;
      break;
    }
    const size_t h = home(Slots[j].key);
    if (((j - h) & mask) >= ((j - hole) & mask)) {
      Slots[hole] = Slots[j];
      hole = j;
    }
  }
  --Used;
  return true;
}

void FacePairing::put(const FaceKey& k, uint32_t token) {
  if (2 * (Used + 1) > Slots.size()) grow();
  const size_t mask = Slots.size() - 1;
  size_t i = home(k);
  for (; Slots[i].key.a != kNone; i = (i + 1) & mask)
    if (Slots[i].key == k) { // a face named twice (non-manifold input): the last one wins
      Slots[i].token = token;
      return;
    }
  Slots[i].key = k;
  Slots[i].token = token;
  ++Used;
}

void FacePairing::grow() {
  std::vector<Slot> old;
  old.swap(Slots);
  Slots.assign(std::max<size_t>(1024, 2 * old.size()), Slot{});
  Shift = 64;
  for (size_t n = Slots.size(); n > 1; n >>= 1) --Shift;
  Used = 0;
  for (const Slot& s : old)
    if (s.key.a != kNone) put(s.key, s.token);
}

void FacePairing::pair(const StreamTet& st, uint32_t token[4]) {
  for (int k = 0; k < 4; ++k) {
    token[k] = kNone;
    const FaceKind kind = st.face[k].kind;
    if (kind != FaceKind::Earlier && kind != FaceKind::Later) continue;
    uint32_t v[3], n = 0;
    for (int j = 0; j < 4; ++j)
      if (j != k) v[n++] = st.v[j];
    std::sort(v, v + 3);
    const FaceKey key{v[0], v[1], v[2]};
    if (kind == FaceKind::Earlier) {
      if (take(key, token[k])) Free.push_back(token[k]);
      else token[k] = kNone;
      continue;
    }
    uint32_t t = Next;
    if (!Free.empty()) {
      t = Free.back();
      Free.pop_back();
    } else {
      ++Next;
    }
    put(key, t);
    token[k] = t;
  }
}

uint32_t StreamingRayCaster::hookFace(uint32_t tet, int k, const DecodedTet& d) {
  const StreamTet& st = d.st;
  uint32_t id = kNone;
  switch (st.face[k].kind) {
    case FaceKind::Boundary:
      id = uint32_t(st.face[k].id);
      break;
    case FaceKind::Earlier:
      if (d.token[k] != kNone) id = TokenFace[d.token[k]];
      break;
    case FaceKind::Later:
      if (d.token[k] >= TokenFace.size()) TokenFace.resize(std::max<size_t>(2 * TokenFace.size(), d.token[k] + 1), kNone);
      break;
    case FaceKind::None: break;
  }
  if (id == kNone) { // a new face (the first side of a pair, or an isolated face of a raw tetrahedron)
    uint32_t v[3], n = 0;
    for (int j = 0; j < 4; ++j)
      if (j != k) v[n++] = st.v[j];
    id = newFace(v, false);
    if (st.face[k].kind == FaceKind::Later) TokenFace[d.token[k]] = id;
  }
  LiveFace& f = Faces[id];
  (f.tet[0] == kNone ? f.tet[0] : f.tet[1]) = tet;
  return id;
}

void StreamingRayCaster::classify(const double (*p)[3], uint8_t& plus, uint8_t& minus) const {
  int index = 0, pow3 = 1;
  for (int k = 0; k < 4; ++k, pow3 *= 3) {
    const double* a = p[kFace[k][0]];
    const double* b = p[kFace[k][1]];
    const double* c = p[kFace[k][2]];
    double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]}, n[3];
    cross(e1, e2, n);
    double view[3];
    if (Cam.parallel) {
      for (int q = 0; q < 3; ++q) view[q] = F[q];
    } else {
      for (int q = 0; q < 3; ++q) view[q] = a[q] - Cam.position[q];
    }
    const double sgn = dot(n, view);
    index += pow3 * (sgn > 0 ? 2 : sgn < 0 ? 0 : 1);
  }
  plus = kReadiness.plus[index];
  minus = kReadiness.minus[index];
}

bool StreamingRayCaster::ready(const LiveTet& t) const {
  uint8_t processed = 0;
  for (int k = 0; k < 4; ++k)
    if (Faces[t.face[k]].processed()) processed |= uint8_t(1 << k);
  // A group covers the projection only if it has faces: when the eye is inside the tetrahedron
  // every face is in one group, and all four must be processed. Both empty: seen exactly edge-on,
  // no ray can cross it.
  if (!t.groupPlus && !t.groupMinus) return true;
  return (t.groupPlus && (t.groupPlus & ~processed) == 0) || (t.groupMinus && (t.groupMinus & ~processed) == 0);
}

// True when no pixel ray can cross the tetrahedron: its screen box holds no pixel centre, or the
// few centres it holds miss every face.
bool StreamingRayCaster::reachesNoPixel(const uint32_t v[4], const double (*p)[3]) const {
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  if (!screenBox(p, 4, xmin, xmax, ymin, ymax)) return false; // meets the eye's plane
  // Pixel centres (with jitter) inside the closed box, with a margin for rounding.
  const double m = 1e-6;
  auto clampIndex = [](double v, int hi) { return int(std::max(-1.0, std::min(double(hi) + 1.0, v))); };
  const int i0 = std::max(0, clampIndex(std::ceil(xmin - 0.5 - m), Cam.width));
  const int i1 = std::min(Cam.width - 1, clampIndex(std::floor(xmax - 0.5 + m), Cam.width));
  const int j0 = std::max(0, clampIndex(std::ceil(ymin - 0.5 - m), Cam.height));
  const int j1 = std::min(Cam.height - 1, clampIndex(std::floor(ymax - 0.5 + m), Cam.height));
  if (i0 > i1 || j0 > j1) return true;
  if ((i1 - i0 + 1) * (j1 - j0 + 1) > 8) return false;
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      RayLine l = lineOf(uint32_t(j) * uint32_t(Cam.width) + uint32_t(i));
      for (int k = 0; k < 4; ++k) {
        uint32_t id[3] = {v[kFace[k][0]], v[kFace[k][1]], v[kFace[k][2]]};
        const double* q[3] = {p[kFace[k][0]], p[kFace[k][1]], p[kFace[k][2]]};
        double w[3];
        if (crossTriangle(l, id, q, w)) return false;
      }
    }
  return true;
}

void StreamingRayCaster::fill(DecodedTet& d) {
  bool raw = false;
  for (int k = 0; k < 4; ++k) {
    Stream.position(d.st.v[k], d.p[k]);
    d.s[k] = Scalar.cellData ? Stream.cellValue(Scalar.which, uint32_t(std::max(0, Scalar.component))) : scalarOf(d.st.v[k]);
    raw |= d.st.face[k].kind == FaceKind::None;
  }
  classify(d.p, d.groupPlus, d.groupMinus);
  d.unreachable = raw || reachesNoPixel(d.st.v, d.p);
  d.transparent = Tf.transparentOver(std::min(std::min(d.s[0], d.s[1]), std::min(d.s[2], d.s[3])),
                                     std::max(std::max(d.s[0], d.s[1]), std::max(d.s[2], d.s[3])));
  Pairing.pair(d.st, d.token);
}

uint32_t StreamingRayCaster::admit(const DecodedTet& dt) {
  const StreamTet& st = dt.st;
  uint32_t id;
  if (!FreeTets.empty()) {
    id = FreeTets.back();
    FreeTets.pop_back();
  } else {
    id = uint32_t(Tets.size());
    Tets.emplace_back();
  }
  C.peakLiveTets = std::max<uint64_t>(C.peakLiveTets, ++LiveTetCount);
  LiveTet& t = Tets[id];
  t = LiveTet{};
  t.alive = true;
  for (int k = 0; k < 4; ++k) {
    t.v[k] = st.v[k];
    std::memcpy(t.p[k], dt.p[k], sizeof(t.p[k]));
    t.s[k] = dt.s[k];
  }
  t.groupPlus = dt.groupPlus;
  t.groupMinus = dt.groupMinus;
  t.transparent = dt.transparent;
  C.tetsTransparent += dt.transparent ? 1 : 0;
  for (int k = 0; k < 4; ++k) Tets[id].face[k] = hookFace(id, k, dt);
  if (dt.unreachable) {
    ++C.tetsSkipped;
    ++C.tetsFreedAtOnce;
    for (int k = 0; k < 4; ++k) finishSide(Tets[id].face[k], id);
    freeTet(id);
    return kNone;
  }
  if (ready(Tets[id])) {
    Tets[id].queued = true;
    Queue.push_back(id);
  } else {
    wait(id);
  }
  return id;
}

void StreamingRayCaster::wait(uint32_t id) {
  for (int k = 0; k < 4; ++k) {
    LiveFace& f = Faces[Tets[id].face[k]];
    if (f.processed()) continue;
    if (f.waiting[0] == kNone) f.waiting[0] = id;
    else if (f.waiting[1] == kNone && f.waiting[0] != id) f.waiting[1] = id;
  }
}

void StreamingRayCaster::freeTet(uint32_t id) {
  for (int k = 0; k < 4; ++k) {
    uint32_t fid = Tets[id].face[k];
    if (fid == kNone) continue;
    LiveFace& f = Faces[fid];
    for (auto& w : f.waiting) if (w == id) w = kNone;
  }
  Tets[id].alive = false;
  FreeTets.push_back(id);
  --LiveTetCount;
}

/// Tetrahedron `tet` is done with `face`: the face is now processed; when both sides (or the one
/// side of a boundary face) are done it is freed, else the tetrahedron waiting on it is re-checked.
void StreamingRayCaster::finishSide(uint32_t fid, uint32_t tet) {
  LiveFace& f = Faces[fid];
  ++f.sidesDone;
  for (auto& s : f.tet) if (s == tet && !Tets[tet].resident) s = kNone;
  const bool bothDone = f.boundary ? f.sidesDone >= 1 : f.sidesDone >= 2;
  if (bothDone) {
    freeFace(fid);
    return;
  }
  for (uint32_t w : f.waiting) {
    if (w == kNone || w == tet || !Tets[w].alive || Tets[w].queued) continue;
    if (ready(Tets[w])) {
      Tets[w].queued = true;
      Queue.push_back(w);
    }
  }
}

// ---- rays ---------------------------------------------------------------------------------

void StreamingRayCaster::finishRay(uint32_t r) {
  SubRay& ray = Rays[r];
  if (ray.done) return;
  ray.done = true;
  --RaysInFlight;
  --Segments[ray.segment].open;
  if (!FirstDone) {
    FirstDone = true;
    C.firstPartialSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - Start).count();
  }
}

bool StreamingRayCaster::exitFace(const LiveTet& t, const RayLine& line, uint32_t entryFace, int dir, int& best,
                                  double bw[3]) const {
  // The six edge sides once; each face reads three of them (side(i, j) = -side(j, i)).
  double e[4][4];
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      e[i][j] = side(line, t.v[i], t.p[i], t.v[j], t.p[j]);
      e[j][i] = -e[i][j];
    }
  best = -1;
  double bestT = 0;
  for (int k = 0; k < 4; ++k) {
    if (t.face[k] == entryFace) continue;
    const int a = kFace[k][0], b = kFace[k][1], c = kFace[k][2];
    const double sab = e[a][b], sbc = e[b][c], sca = e[c][a];
    if (!((sab > 0 && sbc > 0 && sca > 0) || (sab < 0 && sbc < 0 && sca < 0))) continue;
    const double sum = sab + sbc + sca;
    const double w[3] = {sbc / sum, sca / sum, sab / sum};
    double rel[3];
    for (int q = 0; q < 3; ++q) rel[q] = w[0] * t.p[a][q] + w[1] * t.p[b][q] + w[2] * t.p[c][q] - line.o[q];
    const double tk = dot(rel, line.d);
    // With consistent sides there is exactly one; otherwise the nearest in the walking direction.
    if (best < 0 || (dir > 0 ? tk < bestT : tk > bestT)) {
      best = k;
      bestT = tk;
      bw[0] = w[0]; bw[1] = w[1]; bw[2] = w[2];
    }
  }
  return best >= 0;
}

void StreamingRayCaster::advance(uint32_t r, uint32_t tid) {
  SubRay& ray = Rays[r];
  const LiveTet& t = Tets[tid];
  const uint32_t pixel = uint32_t(ray.j) * uint32_t(Cam.width) + ray.i;
  const RayLine line = lineOf(ray.i, ray.j);
  int k;
  double w[3];
  if (!exitFace(t, line, ray.face, ray.dir, k, w)) {
    ++Dropped;
    finishRay(r);
    return;
  }
  const int* fv = kFace[k];
  double hit[3], sx = 0;
  for (int q = 0; q < 3; ++q)
    hit[q] = w[0] * t.p[fv[0]][q] + w[1] * t.p[fv[1]][q] + w[2] * t.p[fv[2]][q] - line.o[q];
  for (int c = 0; c < 3; ++c) sx += w[c] * t.s[fv[c]];
  double tx = dot(hit, line.d);
  ++C.pieces;
  const double s0 = Scalar.cellData ? t.s[0] : ray.s; // cell scalars: the tetrahedron's own value
  if (ray.dir > 0) {
    tx = std::max(tx, ray.t);
    if (!t.transparent) deliver(r, pixel, 1, s0, sx, ray.t, tx);
  } else {
    tx = std::min(tx, ray.t);
    if (!t.transparent) deliver(r, pixel, -1, sx, s0, tx, ray.t);
  }
  ray.t = tx;
  ray.s = sx;
  const uint32_t exit = t.face[k];
  if (Faces[exit].boundary) {
    // Left the mesh without meeting its partner: only possible where the sides were not
    // consistent (a degenerate configuration); the partner then finishes on its own.
    finishRay(r);
    return;
  }
  attach(r, exit);
}

void StreamingRayCaster::meet(uint32_t fr, uint32_t br, uint32_t tid) {
  SubRay& f = Rays[fr];
  SubRay& b = Rays[br];
  const double sf = Scalar.cellData ? Tets[tid].s[0] : f.s, sb = Scalar.cellData ? Tets[tid].s[0] : b.s;
  if (b.t > f.t && !Tets[tid].transparent)
    deliver(fr, uint32_t(f.j) * uint32_t(Cam.width) + f.i, 1, sf, sb, f.t, b.t);
  ++C.pieces;
  finishRay(fr);
  finishRay(br);
}

/// A piece of subsegment `ray`, front to back from (s0, t0) to (s1, t1): integrated here, or
/// queued for the integrating thread.
void StreamingRayCaster::deliver(uint32_t ray, uint32_t pixel, int dir, double s0, double s1, double t0, double t1) {
  const PieceRecord p{ray, pixel, dir, s0, s1, t0, t1};
  if (!Integrator) {
    composite(p);
    return;
  }
  Integrator->Filling.push_back(p);
  if (Integrator->Filling.size() == PieceIntegrator::kBatch) Integrator->handOver();
}

void StreamingRayCaster::composite(const PieceRecord& p) {
  Rgba acc = Acc[p.ray].get();
  const Rgba piece = clipped(p.s0, p.s1, p.t0, p.t1, p.pixel);
  if (p.dir > 0) acc.over(piece);
  else acc.under(piece);
  Acc[p.ray].set(acc);
}

void StreamingRayCaster::integrateBatches() {
  std::vector<PieceRecord> batch;
  while (Integrator->take(batch))
    for (const PieceRecord& p : batch) composite(p);
}

void StreamingRayCaster::attach(uint32_t r, uint32_t fid) {
  LiveFace& f = Faces[fid];
  if (f.sidesDone > 0) {
    // The far side is already processed: legal only for a resident tetrahedron while draining.
    uint32_t far = kNone;
    for (uint32_t s : f.tet)
      if (s != kNone && Tets[s].alive && Tets[s].resident) far = s;
    if (far != kNone) {
      Rays[r].face = fid;
      Walk.push_back({r, far});
      return;
    }
    ++Dropped;
    finishRay(r);
    return;
  }
  Rays[r].face = fid;
  Rays[r].next = f.rays;
  f.rays = r;
}

void StreamingRayCaster::process(uint32_t tid) {
  LiveTet& t = Tets[tid];
  ++Stamp;
  std::vector<uint32_t>& taken = Taken; // reused: a few rays per tetrahedron
  taken.clear();
  for (int k = 0; k < 4; ++k) {
    LiveFace& f = Faces[t.face[k]];
    for (uint32_t r = f.rays; r != kNone; r = Rays[r].next) {
      taken.push_back(r);
      Rays[r].stamp = Stamp;
    }
    f.rays = kNone;
  }
  if (!taken.empty()) ++C.tetsTouched;
  else ++C.tetsSkipped;
  for (uint32_t r : taken) {
    if (Rays[r].done) continue;
    const uint32_t p = Rays[r].partner;
    if (p != kNone && Rays[p].stamp == Stamp && !Rays[p].done) {
      Rays[r].dir > 0 ? meet(r, p, tid) : meet(p, r, tid);
      continue;
    }
    advance(r, tid);
  }
  // Draining: continue through resident tetrahedra. Inconsistent sides in a degenerate
  // configuration could send a ray back and forth; the bound turns that into a dropped ray.
  const size_t bound = 4 * Tets.size() + 1024;
  for (size_t i = 0; i < Walk.size(); ++i) {
    auto [r, far] = Walk[i];
    if (Rays[r].done) continue;
    if (i > bound) {
      ++Dropped;
      finishRay(r);
      continue;
    }
    advance(r, far);
  }
  Walk.clear();
}

void StreamingRayCaster::drainQueue() {
  while (!Queue.empty()) {
    uint32_t id = Queue.back();
    Queue.pop_back();
    process(id);
    LiveTet& t = Tets[id];
    t.queued = false;
    for (int k = 0; k < 4; ++k) finishSide(Tets[id].face[k], id);
    if (!Tets[id].resident) freeTet(id);
  }
}

/// The stream is exhausted but some tetrahedra never became ready (a visibility cycle, or
/// rounding in a degenerate configuration). Process them anyway, but keep them resident, so
/// rays reaching them later still walk through them.
void StreamingRayCaster::forceRemaining() {
  for (uint32_t id = 0; id < Tets.size(); ++id) {
    if (!Tets[id].alive || Tets[id].resident) continue;
    ++C.tetsForced;
    Tets[id].resident = true;
    Tets[id].queued = true;
    Queue.push_back(id);
    drainQueue();
  }
}

// ---- output -------------------------------------------------------------------------------

void StreamingRayCaster::compose(Image& image) const {
  image.width = Cam.width;
  image.height = Cam.height;
  image.rgba.assign(size_t(Cam.width) * Cam.height * 4, 0.f);
  SegmentImage* out = Opt.segments;
  if (out) {
    out->width = Cam.width;
    out->height = Cam.height;
    out->first = PixelSegments;
    out->entry = SegmentEntry;
    out->rgba.assign(Segments.size() * 4, 0.f);
  }
  for (uint32_t p = 0; p + 1 < PixelSegments.size(); ++p) {
    Rgba px;
    for (uint32_t s = PixelSegments[p]; s < PixelSegments[p + 1]; ++s) {
      Rgba seg = Acc[2 * size_t(s)].get();
      seg.over(Acc[2 * size_t(s) + 1].get());
      px.over(seg);
      if (out) {
        float* o = &out->rgba[size_t(s) * 4];
        o[0] = float(seg.r); o[1] = float(seg.g); o[2] = float(seg.b); o[3] = float(seg.a);
      }
    }
    float* o = &image.rgba[size_t(p) * 4];
    o[0] = float(px.r); o[1] = float(px.g); o[2] = float(px.b); o[3] = float(px.a);
  }
}

void StreamingRayCaster::sample() {
  const uint64_t queued = Integrator ? PieceIntegrator::kBatch * (PieceIntegrator::kMaxBatches + 2) * sizeof(PieceRecord) : 0;
  uint64_t bytes = Rays.capacity() * sizeof(SubRay) + Acc.capacity() * sizeof(Rgba4f) + queued +
                   Segments.capacity() * sizeof(Segment) +
                   Faces.capacity() * sizeof(LiveFace) + Tets.capacity() * sizeof(LiveTet) +
                   TokenFace.capacity() * sizeof(uint32_t) + PairingBytes.load() + StreamBytes.load();
  C.peakBytes = std::max(C.peakBytes, bytes);
  C.peakRaysInFlight = std::max(C.peakRaysInFlight, RaysInFlight);
}

Status StreamingRayCaster::run(Image& image, RenderCounters& counters) {
  Start = std::chrono::steady_clock::now();
  if (Cam.width <= 0 || Cam.height <= 0 || Cam.width > 16384 || Cam.height > 16384)
    return {StatusCode::InvalidArgument, "image size must be between 1 and 16384 pixels per side"};
  if (Tf.colorX.size() != Tf.colorRGB.size() || Tf.opacityX.size() != Tf.opacity.size() || !(Tf.unitDistance > 0))
    return {StatusCode::InvalidArgument, "invalid transfer function"};
  const size_t npix = size_t(Cam.width) * Cam.height;
  Limit.assign(npix, 0.f);
  for (uint32_t p = 0; p < npix; ++p) {
    Ray r = rayForPixel(Cam, int(p % uint32_t(Cam.width)), int(p / uint32_t(Cam.width)));
    Limit[p] = float(r.tMax);
    if (Opt.depthLimit.size() == npix) Limit[p] = std::min(Limit[p], Opt.depthLimit[p]);
  }
  projectBoundary();
  Acc.assign(Rays.size(), Rgba4f{});
  if (Opt.threads >= 2) {
    // One thread decodes, one casts, one integrates: decoding and integrating together cost
    // about what casting does, so between them they take what the second core gives.
    Integrator.reset(new PieceIntegrator);
    Integrator->Filling.reserve(PieceIntegrator::kBatch);
    Integrator->Worker = std::thread([this] { integrateBatches(); });
    runPipelined();
  } else {
    runSerial();
  }
  if (!Stream.status()) return Stream.status(); // the destructor stops the integrating thread
  StreamBytes = std::max(StreamBytes.load(), Stream.peakWorkingSetBytes());
  sample();
  forceRemaining();
  for (uint32_t f = 0; f < Faces.size(); ++f) // rays still attached now have nowhere to go
    for (uint32_t r = Faces[f].rays; r != kNone; r = Rays[r].next)
      if (!Rays[r].done) {
        ++Dropped;
        finishRay(r);
      }
  if (Integrator) Integrator->finish(); // every piece composited before the image is
  compose(image);
  C.totalSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - Start).count();
  counters = C;
  counters.raysDropped = Dropped;
  return Status::ok();
}

bool StreamingRayCaster::consume(const DecodedTet& d) {
  ++C.tetsDecoded;
  admit(d);
  drainQueue();
  if ((C.tetsDecoded & 4095) == 0) {
    sample();
    const uint64_t total = Stream.info().tets;
    if (Opt.progress && !Opt.progress(total ? double(C.tetsDecoded) / double(total) : 1.0)) {
      Cancelled = true;
      return false;
    }
  }
  return true;
}

void StreamingRayCaster::runSerial() {
  DecodedTet d;
  while (Stream.next(d.st)) {
    fill(d);
    if ((C.tetsDecoded & 4095) == 0) {
      StreamBytes = std::max(StreamBytes.load(), Stream.workingSetBytes());
      PairingBytes = std::max(PairingBytes.load(), Pairing.bytes());
    }
    if (!consume(d)) break;
  }
}

// Two cores without giving up streaming: one thread decodes (and copies each tetrahedron's
// positions and scalars), the other casts, with a few batches in between.
void StreamingRayCaster::runPipelined() {
  constexpr size_t kBatch = 1024, kMaxBatches = 4;
  std::mutex m;
  std::condition_variable cv;
  std::deque<std::vector<DecodedTet>> ready;
  bool producerDone = false, stop = false;
  std::vector<std::vector<DecodedTet>> spare;
  std::thread producer([&] {
    std::vector<DecodedTet> batch;
    batch.reserve(kBatch);
    DecodedTet d;
    bool more = true;
    while (more) {
      more = Stream.next(d.st);
      if (more) {
        fill(d);
        batch.push_back(d);
      }
      if (batch.size() == kBatch || (!more && !batch.empty())) {
        uint64_t ws = Stream.workingSetBytes();
        const uint64_t pb = Pairing.bytes();
        std::unique_lock<std::mutex> lock(m);
        cv.wait(lock, [&] { return ready.size() < kMaxBatches || stop; });
        if (stop) break;
        if (ws > StreamBytes) StreamBytes = ws;
        if (pb > PairingBytes) PairingBytes = pb;
        ready.push_back(std::move(batch));
        batch = std::vector<DecodedTet>();
        if (!spare.empty()) {
          batch = std::move(spare.back());
          spare.pop_back();
        }
        batch.clear();
        batch.reserve(kBatch);
        cv.notify_all();
      }
    }
    std::lock_guard<std::mutex> lock(m);
    producerDone = true;
    cv.notify_all();
  });
  while (true) {
    std::vector<DecodedTet> batch;
    {
      std::unique_lock<std::mutex> lock(m);
      cv.wait(lock, [&] { return !ready.empty() || producerDone; });
      if (ready.empty()) break;
      batch = std::move(ready.front());
      ready.pop_front();
      cv.notify_all();
    }
    bool go = true;
    for (const DecodedTet& d : batch)
      if (!(go = consume(d))) break;
    {
      std::lock_guard<std::mutex> lock(m);
      spare.push_back(std::move(batch));
      if (!go) {
        stop = true;
        cv.notify_all();
      }
    }
    if (!go) break;
  }
  producer.join();
}

Status renderStream(TetStream& stream, const ScalarSelection& scalar, const Camera& camera,
                    const TransferFunction& tf, const RenderOptions& options, Image& image, RenderCounters* counters) {
  StreamingRayCaster caster(stream, scalar, camera, tf, options);
  RenderCounters c;
  Status s = caster.run(image, c);
  if (counters) *counters = c;
  return s;
}

} // namespace gatun
