#include "TileCaster.h"

#include "TetTopology.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace gatun {

namespace {

using tet::kFace;

// TokenFace entry of an interior face whose first side no ray of the band crosses: that side is
// already done, and no face is kept for it.
constexpr uint32_t kClosed = 0xFFFFFFFEu;
// ... whose first side was transparent: the other side's walkers start on it.
constexpr uint32_t kTransparent = 0xFFFFFFFDu;

/// A free slot of `array` (freed ones first, else a new one at the end).
template <typename Array> uint32_t takeSlot(std::vector<uint32_t>& freed, Array& array) {
  if (freed.empty()) {
    array.emplace_back();
    return uint32_t(array.size() - 1);
  }
  const uint32_t id = freed.back();
  freed.pop_back();
  return id;
}

/// The normal of face k of the tetrahedron with vertices c; returns its component towards the
/// fourth vertex, c[k] (positive: it points inside; 0: no volume).
double faceNormal(const double (*c)[3], int k, double nrm[3]) {
  const int* fv = kFace[k];
  double e[3][3];
  for (int q = 0; q < 3; ++q) {
    e[0][q] = c[fv[1]][q] - c[fv[0]][q];
    e[1][q] = c[fv[2]][q] - c[fv[0]][q];
    e[2][q] = c[k][q] - c[fv[0]][q];
  }
  cross(e[0], e[1], nrm);
  return dot(nrm, e[2]);
}

/// The component along pixel (i, j)'s ray direction (forward) of a camera-space vector.
double alongRay(const ViewFrame& view, const double v[3], int i, int j) {
  return view.parallel() ? v[2] : v[0] * view.X(i) + v[1] * view.Y(j) + v[2];
}

} // namespace

TileCaster::TileCaster(const CastContext& ctx, BandRows rows, size_t index)
    : X(ctx), Band(std::move(rows)), Index(index) {}

// The band's boundary faces, and two walkers per segment of every pixel ray: the crossings of
// a ray's whole line, sorted along it, alternate in / out (the boundary is closed), also when
// the eye is inside the mesh or the near plane cuts it.
void TileCaster::setup(const Crossing* crossings, const std::vector<size_t>& rowStart, int row0) {
  const uint32_t nb = uint32_t(X.boundary.size() / 3);
  for (uint32_t i = 0; i < nb; ++i) newFace(true); // face i is boundary face i
  const uint32_t W = uint32_t(X.view.width);
  const uint32_t npix = uint32_t(Band.rows().size()) * W;
  size_t n = 0;
  for (int j : Band.rows()) n += rowStart[size_t(j - row0) + 1] - rowStart[size_t(j - row0)];
  // Room for as many again spawned walkers, which is address space until they exist.
  Rays.reserve(2 * n + 1024);
  RayNext.reserve(2 * n + 1024);
  Ends.reserve(2 * n + 1024);
  auto addRay = [&](const Crossing& c, int dir) {
    SubRay r;
    r.t = c.t;
    r.face = c.face;
    r.setPixel(int(c.pixel % W), int(c.pixel / W), dir);
    addWalker(r);
    return uint32_t(Rays.size() - 1);
  };
  // Two crossings of a line in one place: two boundary faces there (a crack). A crossing's t is
  // rounded from its depth, whose rounding is that of the camera-space coordinates (thin faces
  // amplify it), not of t: t counts from the near plane and is 0 where a crack lies on it (test
  // NearPlaneOnACrack). So the tolerance is 1e-9 of the depth's share of t (t plus the ray's
  // stretch from the eye's plane to the near plane), as in spawn(). Taking two crossings that
  // are merely close for a crack costs nothing: placeOnCracks() moves only walkers that the
  // first tetrahedron to arrive says are on the wrong face, and apart crossings sort right.
  auto together = [&](const Crossing& a, const Crossing& b) {
    const double depthScale = std::max(std::abs(a.t), std::abs(b.t)) +
                              std::abs(X.view.rayT(int(a.pixel % W), int(a.pixel / W), 0.0));
    return a.face != b.face && std::abs(b.t - a.t) <= 1e-9 * depthScale;
  };
  std::unordered_map<uint64_t, uint32_t> frontAtGap; // (pixel, run) -> its front walker's gap
  // Per row, the walkers from the front first, then those from the back: a tetrahedron's rays
  // are neighbouring pixels walking the same way, two of them to a cache line.
  for (int row : Band.rows())
    for (int dir : {1, -1}) {
      const Crossing* end = crossings + rowStart[size_t(row - row0) + 1];
      for (const Crossing* i = crossings + rowStart[size_t(row - row0)]; i < end;) {
        const Crossing* j = i;
        while (j < end && j->pixel == i->pixel) ++j;
        const double lim = X.limit[i->pixel];
        // Along the whole line the crossings pair up (the boundary is closed; an odd last one, from
        // a non-manifold boundary, has no partner and is ignored). A segment is walked from both
        // of its boundary ends even where the near or far plane or opaque geometry cuts it: only
        // the integration is clipped to [0, limit]. Rays then never start or end inside a
        // tetrahedron, which the readiness argument needs.
        for (const Crossing* k = i; k + 1 < j; k += 2) {
          if (k[1].t <= 0 || k[0].t >= lim) { // wholly behind the origin or beyond the limit
            if (dir > 0) skipSegment(i->pixel, k[0].t, k[1].t, lim);
            continue;
          }
          const uint32_t w = addRay(dir > 0 ? k[0] : k[1], dir);
          const uint64_t run = (uint64_t(i->pixel) << 32) | uint64_t(k - i);
          if (dir > 0 && k > i && together(k[-1], k[0])) { // starts on a crack
            addGap(w, k[-1].face, kNone);
            frontAtGap[run] = uint32_t(Gaps.size() - 1);
          } else if (dir < 0 && k + 2 < j && together(k[1], k[2])) { // ends on one
            const auto next = frontAtGap.find(run + 2);
            addGap(w, k[2].face, next == frontAtGap.end() ? kNone : next->second);
            if (next != frontAtGap.end()) Gaps[next->second].partner = uint32_t(Gaps.size() - 1);
          }
        }
        i = j;
      }
    }
  Taker.assignZero(npix); // stamps start at 1: no pixel is taken yet (rays read only where they match)
  RaysInFlight = Rays.size();
  C.segments = Rays.size() / 2;
  sample(); // every walker is in flight now: often the peak
}

void TileCaster::addGap(uint32_t walker, uint32_t other, uint32_t partnerGap) {
  const uint32_t face = Rays[walker].face, id = uint32_t(Gaps.size());
  Gaps.push_back(Gap{walker, {face, other}, partnerGap, false});
  for (uint32_t f : {face, other}) {
    GapsAtFace.emplace(f, id);
    Faces[f].crack = true;
  }
}

/// Tetrahedron d has arrived: walkers of gaps on its boundary faces go where they belong. A
/// walker on such a face goes there if it enters d through it, else on the other face of its
/// crack; its partner, the other run's walker in the same place, goes on the face it leaves.
/// The first tetrahedron on either face of a crack decides for both walkers, before either
/// tetrahedron can be processed.
void TileCaster::placeOnCracks(const DecodedTet& d) {
  for (int k = 0; k < 4; ++k) {
    if (d.st.face[k].kind != FaceKind::Boundary) continue;
    const uint32_t fid = uint32_t(d.st.face[k].id);
    if (!Faces[fid].crack) continue;
    Faces[fid].crack = false;
    double nrm[3];
    const double side = faceNormal(d.c, k, nrm);
    if (side == 0) continue; // d has no volume: it tells nothing
    const auto range = GapsAtFace.equal_range(fid);
    for (auto it = range.first; it != range.second; ++it) {
      Gap& g = Gaps[it->second];
      if (g.placed) continue;
      g.placed = true;
      if (g.partner != kNone) Gaps[g.partner].placed = true;
      const SubRay& r = Rays[g.walker];
      if (r.done()) continue;
      const bool enters = (alongRay(X.view, nrm, r.i(), r.j()) > 0) == (side > 0) ? r.dir() > 0 : r.dir() < 0;
      if (enters == (r.face == fid)) continue; // where it belongs (and so is its partner)
      const uint32_t other = g.face[0] == r.face ? g.face[1] : g.face[0];
      if (g.partner != kNone && !Rays[Gaps[g.partner].walker].done()) moveWalker(Gaps[g.partner].walker, r.face);
      moveWalker(g.walker, other);
    }
  }
}

/// A walker not moved yet from face to face `to` (both boundary faces whose tetrahedra have
/// not been processed).
void TileCaster::moveWalker(uint32_t ray, uint32_t to) {
  LiveFace& from = Faces[Rays[ray].face];
  for (uint32_t* link = &from.rays; *link != kNone; link = &RayNext[*link])
    if (*link == ray) {
      *link = RayNext[ray];
      break;
    }
  Rays[ray].face = to;
  RayNext[ray] = Faces[to].rays;
  Faces[to].rays = ray;
}

/// A segment of pixel `pixel`'s line the setup starts no walkers on, [t0, t1]: wholly behind
/// the ray's origin (t1 <= 0) or beyond its limit (t0 >= lim). No walker may be spawned on it
/// either (see spawn()): those segments are the ones up to the pixel's Skipped.first and from
/// its Skipped.second on (the segments along a line are disjoint and in order). Kept only once
/// some pixel of the band has one: the eye's plane or the near plane cutting the mesh, opaque
/// geometry in front of it.
void TileCaster::skipSegment(uint32_t pixel, double t0, double t1, double lim) {
  if (Skipped.empty()) Skipped.assign(size_t(Band.rows().size()) * size_t(X.view.width), {-HUGE_VAL, HUGE_VAL});
  const uint32_t W = uint32_t(X.view.width);
  std::pair<double, double>& s = Skipped[size_t(Band.local(int(pixel / W))) * W + pixel % W];
  if (t1 <= 0) s.first = std::max(s.first, t1);
  else if (t0 >= lim) s.second = std::min(s.second, t0);
}

// ---- faces and tetrahedra -----------------------------------------------------------------

uint32_t TileCaster::newFace(bool boundary) {
  const uint32_t id = takeSlot(FreeFaces, Faces);
  LiveFace& f = Faces[id];
  f = LiveFace{};
  f.boundary = boundary;
  C.peakLiveFaces = std::max<uint64_t>(C.peakLiveFaces, ++LiveFaceCount);
  return id;
}

void TileCaster::freeFace(uint32_t id) {
  LiveFace& f = Faces[id];
  for (uint32_t r = f.rays; r != kNone;) { // nobody can take these any more
    uint32_t n = RayNext[r];
    if (!Rays[r].done()) {
      ++Dropped;
      finishRay(r);
    }
    r = n;
  }
  f.rays = kNone;
  FreeFaces.push_back(id);
  --LiveFaceCount;
}

uint32_t TileCaster::hookFace(uint32_t tet, int k, const DecodedTet& d) {
  const StreamTet& st = d.st;
  uint32_t id = kNone;
  bool closed = false; // the other side is already done (no ray of the band crosses it)
  switch (st.face[k].kind) {
    case FaceKind::Boundary:
      id = uint32_t(st.face[k].id);
      break;
    case FaceKind::Earlier:
      if (d.token[k] != kNone) id = TokenFace[d.token[k]];
      if (id == kClosed || id == kTransparent) {
        if (id == kTransparent) SpawnFaces |= uint8_t(1 << k);
        id = kNone;
        closed = true;
      }
      break;
    case FaceKind::Later:
      if (d.token[k] >= TokenFace.size()) TokenFace.resize(std::max<size_t>(2 * TokenFace.size(), d.token[k] + 1), kNone);
      break;
    case FaceKind::None: break;
  }
  if (id == kNone) { // a new face (the first side of a pair, or an isolated face of a raw tetrahedron)
    id = newFace(false);
    if (closed) Faces[id].sidesDone = 1;
    Faces[id].transparentSide = (SpawnFaces >> k) & 1;
    if (st.face[k].kind == FaceKind::Later) TokenFace[d.token[k]] = id;
  }
  LiveFace& f = Faces[id];
  (f.tet[0] == kNone ? f.tet[0] : f.tet[1]) = tet;
  return id;
}

bool TileCaster::ready(const LiveTet& t) const {
  uint8_t processed = 0;
  for (int k = 0; k < 4; ++k)
    if (Faces[t.face[k]].processed()) processed |= uint8_t(1 << k);
  // A group covers the projection only if it has faces: when the eye is inside the tetrahedron
  // every face is in one group, and all four must be processed. Both empty: seen exactly edge-on,
  // no ray can cross it.
  if (!t.groupPlus && !t.groupMinus) return true;
  return (t.groupPlus && (t.groupPlus & ~processed) == 0) || (t.groupMinus && (t.groupMinus & ~processed) == 0);
}

/// A tetrahedron no ray of the band crosses, or a transparent one: it costs its faces'
/// bookkeeping and nothing else (no record, no face of its own). Its sides are done at once.
/// Next to a transparent one, walkers end (those on its faces), or start (into the tetrahedron
/// on the other side, if that one is not processed yet: later, it is when it arrives).
void TileCaster::closeSides(const DecodedTet& d, bool transparent) {
  for (int n = 0; n < 4; ++n) {
    const int k = d.laterLast[n]; // Earlier faces first, as in admit()
    const uint32_t token = d.token[k];
    switch (d.st.face[k].kind) {
      case FaceKind::Boundary: {
        const uint32_t fid = uint32_t(d.st.face[k].id);
        if (transparent) endAttached(fid);
        finishSide(fid, kNone);
        break;
      }
      case FaceKind::Earlier: {
        const uint32_t fid = token != kNone ? TokenFace[token] : kNone;
        if (fid == kNone || fid == kClosed || fid == kTransparent) break;
        if (transparent) {
          endAttached(fid);
          Faces[fid].transparentSide = true;
          for (uint32_t t : Faces[fid].tet)
            if (t != kNone && Tets[t].alive && !Tets[t].resident)
              for (int q = 0; q < 4; ++q)
                if (Tets[t].face[q] == fid) spawn(fid, t, q);
        }
        finishSide(fid, kNone);
        break;
      }
      case FaceKind::Later:
        if (token >= TokenFace.size()) TokenFace.resize(std::max<size_t>(2 * TokenFace.size(), token + 1), kNone);
        TokenFace[token] = transparent ? kTransparent : kClosed;
        break;
      case FaceKind::None: break;
    }
  }
}

/// Walkers on face k of tetrahedron `into`, entering it, one per pixel ray of the band that
/// crosses the face: the runs that start next to a transparent tetrahedron.
void TileCaster::spawn(uint32_t fid, uint32_t into, int k) {
  const TetShape& t = Shapes[into];
  const int* fv = kFace[k];
  const uint32_t ids[3] = {t.v[fv[0]], t.v[fv[1]], t.v[fv[2]]};
  const double* c[3] = {t.c[fv[0]], t.c[fv[1]], t.c[fv[2]]};
  // The face's normal towards the tetrahedron's fourth vertex: a ray enters the tetrahedron
  // going forward (dir +1) where its direction has a positive component along it.
  double nrm[3];
  if (faceNormal(t.c, k, nrm) < 0)
    for (double& x : nrm) x = -x;
  double scale = 0; // of the face's coordinates
  for (const double* p : c)
    for (int q = 0; q < 3; ++q) scale = std::max(scale, std::abs(p[q]));
  const double corners[3][3] = {{c[0][0], c[0][1], c[0][2]}, {c[1][0], c[1][1], c[1][2]}, {c[2][0], c[2][1], c[2][2]}};
  double box[4];
  const bool bounded = X.view.screenBox(corners, 3, box);
  int i0, i1, j0, j1;
  if (!X.view.pixelsOf(box, bounded, kSearchMargin, Band.first(), Band.last() + 1, i0, i1, j0, j1)) return;
  const TriangleEdges edges(X.view, ids, c);
  for (int j = j0; j <= j1; ++j) {
    if (Band.local(j) < 0) continue; // another band's row
    for (int i = i0; i <= i1; ++i) {
      SubRay r;
      if (!X.view.crossing(i, j, edges, c, r.t)) continue;
      const double along = alongRay(X.view, nrm, i, j);
      if (along == 0) continue; // in the face's plane: the ray does not enter through it
      // None on a segment the setup left out (wholly behind the rays' origin or beyond their
      // end): with no walker from the segment's far end, this one would walk on alone into
      // tetrahedra processed from that end, and be dropped. On a segment that is walked, every
      // run needs its walkers at both ends, also where they would deliver nothing (behind the
      // origin): one arriving from the other end meets them, or is dropped.
      // Which side of t it walks into decides, to rounding: a face at the very end of a
      // segment left out can lie in the plane of the boundary face that ends it (a
      // zero-volume tetrahedron there, cast as transparent), and its crossing come out just
      // past that segment's (the render fuzzer: walkers dropped). The rounding is that of the
      // face's camera-space coordinates, amplified on thin faces (hence 1e-9 of them, not of t,
      // which is 0 at the rays' origin).
      const int dir = along > 0 ? 1 : -1;
      if (!Skipped.empty()) {
        const std::pair<double, double>& s = Skipped[size_t(Band.local(j)) * size_t(X.view.width) + size_t(i)];
        const double ulps = 1e-9 * scale;
        if (dir > 0 ? r.t < s.first - ulps || r.t >= s.second - ulps : r.t <= s.first + ulps || r.t > s.second + ulps)
          continue;
      }
      r.face = fid;
      r.setPixel(i, j, dir);
      addWalker(r);
      ++Spawned;
      C.peakRaysInFlight = std::max<uint64_t>(C.peakRaysInFlight, ++RaysInFlight);
    }
  }
}

uint32_t TileCaster::admit(const DecodedTet& dt) {
  const StreamTet& st = dt.st;
  const uint32_t id = takeSlot(FreeTets, Tets);
  if (Shapes.size() < Tets.size()) Shapes.emplace_back();
  C.peakLiveTets = std::max<uint64_t>(C.peakLiveTets, ++LiveTetCount);
  LiveTet& t = Tets[id];
  t = LiveTet{};
  t.alive = true;
  TetShape& g = Shapes[id];
  g.index = st.index;
  for (int k = 0; k < 4; ++k) {
    g.v[k] = st.v[k];
    std::memcpy(g.c[k], dt.c[k], sizeof(g.c[k]));
    g.s[k] = dt.s[k];
  }
  t.groupPlus = dt.groupPlus;
  t.groupMinus = dt.groupMinus;
  // Earlier faces first: a Later face of this tetrahedron may reuse the slot of one it closes.
  SpawnFaces = 0;
  for (int pass = 0; pass < 2; ++pass)
    for (int k = 0; k < 4; ++k)
      if ((st.face[k].kind == FaceKind::Later) == (pass == 1)) Tets[id].face[k] = hookFace(id, k, dt);
  for (int k = 0; k < 4; ++k)
    if ((SpawnFaces >> k) & 1) spawn(Tets[id].face[k], id, k);
  if (ready(Tets[id])) {
    Tets[id].queued = true;
    Queue.push_back(id);
  } else {
    wait(id);
  }
  return id;
}

void TileCaster::wait(uint32_t id) {
  for (int k = 0; k < 4; ++k) {
    LiveFace& f = Faces[Tets[id].face[k]];
    if (f.processed()) continue;
    if (f.waiting[0] == kNone) f.waiting[0] = id;
    else if (f.waiting[1] == kNone && f.waiting[0] != id) f.waiting[1] = id;
  }
}

void TileCaster::freeTet(uint32_t id) {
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

/// Tetrahedron `tet` (kNone: one the band never admitted) is done with `face`: the face is now
/// processed; when both sides (or the one side of a boundary face) are done it is freed, else
/// the tetrahedron waiting on it is re-checked.
void TileCaster::finishSide(uint32_t fid, uint32_t tet) {
  LiveFace& f = Faces[fid];
  ++f.sidesDone;
  if (tet != kNone)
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

void TileCaster::finishRay(uint32_t r) {
  SubRay& ray = Rays[r];
  if (ray.done()) return;
  ray.markDone();
  --RaysInFlight;
  if (!FirstDone) {
    FirstDone = true;
    C.firstPartialSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
}

/// The walkers on this face end here: their runs stop at a transparent tetrahedron (not dropped).
void TileCaster::endAttached(uint32_t fid) {
  for (uint32_t r = Faces[fid].rays; r != kNone; r = RayNext[r]) finishRay(r);
  Faces[fid].rays = kNone;
}

// Inlined into its one caller, stepThrough(): called, it passed its results through memory.
[[gnu::always_inline]] inline bool TileCaster::exitFace(const TetShape& g, const tet::TetEdges& e, double x, double y,
                                                        unsigned entry, int dir, int& best, double bw[3], double sd[6],
                                                        double* entryW) const {
  const unsigned crossed = tet::kCrossing.mask[e.sides(x, y, sd)] & ~entry;
  if (crossed != 0 && (crossed & (crossed - 1)) == 0) {
    // With consistent sides the line crosses two faces: the one it came through and this one.
    best = __builtin_ctz(crossed);
    if (entryW) tet::TetEdges::faceWeights(best, __builtin_ctz(entry), sd, bw, entryW);
    else tet::TetEdges::faceWeights(best, sd, bw);
    return true;
  }
  if (entryW) tet::TetEdges::faceWeights(__builtin_ctz(entry), sd, entryW);
  // Otherwise (inconsistent sides, in a degenerate configuration) the nearest crossed face in
  // the walking direction (depth grows with the ray parameter).
  best = -1;
  double bestZ = 0;
  for (int k = 0; k < 4; ++k) {
    if (!((crossed >> k) & 1)) continue;
    double w[3];
    tet::TetEdges::faceWeights(k, sd, w);
    const double z = w[0] * g.c[kFace[k][0]][2] + w[1] * g.c[kFace[k][1]][2] + w[2] * g.c[kFace[k][2]][2];
    if (best < 0 || (dir > 0 ? z < bestZ : z > bestZ)) {
      best = k;
      bestZ = z;
      bw[0] = w[0]; bw[1] = w[1]; bw[2] = w[2];
    }
  }
  return best >= 0;
}

/// Walker r through tetrahedron tid, which it entered by face ctz(entry) (a one-bit mask): to
/// the face it leaves by, its piece delivered.
void TileCaster::advance(uint32_t r, uint32_t tid, const tet::TetEdges& e, unsigned entry) {
  Step step;
  if (!stepThrough(r, Shapes[tid], e, entry, step)) return;
  deliver(step);
  leave(step, tid);
}

/// The walkers the tetrahedron being processed took (Taken), through it. The same as advance()
/// on each in turn, in stages over all of them: every stage's work for one walker is
/// independent of the next one's, and a walker's step done whole is one long chain of
/// dependent operations (the geometry, the integration's branches, compositing) that the core
/// could not overlap with the next walker's. The faces' lists come out in the same order.
void TileCaster::advanceTaken(uint32_t tid, const tet::TetEdges& e) {
  const TetShape& g = Shapes[tid];
  if (Steps.size() < Taken.size()) Steps.resize(Taken.size()); // (only grows: no clearing per tetrahedron)
  size_t m = 0;
  for (size_t n = 0; n < Taken.size(); ++n) {
    const uint32_t r = Taken[n];
    if (!Rays[r].done() && stepThrough(r, g, e, 1u << TakenFace[n], Steps[m])) ++m;
  }
  for (size_t n = 0; n < m; ++n) deliver(Steps[n]);
  for (size_t n = 0; n < m; ++n) leave(Steps[n], tid);
}

/// The geometry of walker r's step through g, entered by face ctz(entry): the face it leaves
/// by and its piece, front to back; the walker moves to where it leaves. False when it has
/// nowhere to go (dropped). Inlined, as deliver() is, into advanceTaken()'s loops: once per
/// piece, a call's saving and restoring of registers was a tenth of what the step costs.
[[gnu::always_inline]] inline bool TileCaster::stepThrough(uint32_t r, const TetShape& g, const tet::TetEdges& e,
                                                           unsigned entry, Step& step) {
  SubRay& ray = Rays[r];
  const int dir = ray.dir();
  int k;
  double w[3] = {}, sd[6], we[3]; // (w: exitFace sets it when it returns true; GCC cannot tell once inlined)
  if (!exitFace(g, e, X.view.X(ray.i()), X.view.Y(ray.j()), entry, dir, k, w, sd, X.cellData ? nullptr : we)) {
    ++Dropped;
    finishRay(r);
    return false;
  }
  const int* fv = kFace[k];
  const double z = w[0] * g.c[fv[0]][2] + w[1] * g.c[fv[1]][2] + w[2] * g.c[fv[2]][2];
  double tx = X.view.rayT(ray.i(), ray.j(), z);
  ++C.pieces;
  double s0, sx;
  if (X.cellData) {
    s0 = sx = g.s[0]; // cell scalars: the tetrahedron's own value
  } else {
    s0 = faceScalar(g, __builtin_ctz(entry), we);
    sx = faceScalar(g, k, w);
  }
  step.ray = r;
  step.exit = k;
  step.dir = dir;
  if (dir > 0) {
    tx = std::max(tx, ray.t);
    step.s0 = s0, step.s1 = sx, step.t0 = ray.t, step.t1 = tx;
  } else {
    tx = std::min(tx, ray.t);
    step.s0 = sx, step.s1 = s0, step.t0 = tx, step.t1 = ray.t;
  }
  ray.t = tx;
  return true;
}

/// Walker step.ray, through tetrahedron tid, onto the face it leaves by (inlined: once per piece).
[[gnu::always_inline]] inline void TileCaster::leave(const Step& step, uint32_t tid) {
  const uint32_t exit = Tets[tid].face[step.exit];
  if (Faces[exit].boundary) {
    // Left the mesh without meeting its partner: only possible where the sides were not
    // consistent (a degenerate configuration); the partner then finishes on its own.
    finishRay(step.ray);
    return;
  }
  attach(step.ray, exit);
}

/// The scalar at weights w on face k of g: from the face's first value by the differences to
/// the other two, so that equal values give exactly that value. The sum of the weighted values
/// can be an ulp off, and a transfer function may step right there (labels on integer nodes):
/// the render fuzzer found a constant field on a colour node a step below the next one drawn
/// in that next node's colour.
double TileCaster::faceScalar(const TetShape& g, int k, const double w[3]) {
  const int* fv = kFace[k];
  const double s0 = g.s[fv[0]];
  return s0 + w[1] * (g.s[fv[1]] - s0) + w[2] * (g.s[fv[2]] - s0);
}

/// Front walker fr and back walker br of one pixel, in tetrahedron tid by faces frontFace and
/// backFace: the piece between them ends their run.
void TileCaster::meet(uint32_t fr, uint32_t br, uint32_t tid, const tet::TetEdges& e, int frontFace, int backFace) {
  SubRay& f = Rays[fr];
  SubRay& b = Rays[br];
  if (b.t > f.t) {
    const TetShape& g = Shapes[tid];
    double sf = g.s[0], sb = g.s[0];
    if (!X.cellData) { // where each entered: both on the same pixel ray, so the same sides
      double sd[6];
      e.sides(X.view.X(f.i()), X.view.Y(f.j()), sd);
      double wf[3], wb[3];
      tet::TetEdges::faceWeights(frontFace, backFace, sd, wf, wb);
      sf = faceScalar(g, frontFace, wf);
      sb = faceScalar(g, backFace, wb);
    }
    deliver(Step{fr, 0, 1, sf, sb, f.t, b.t});
  }
  ++C.pieces;
  Ends[fr].mate = br;
  Ends[br].mate = fr;
  finishRay(fr);
  finishRay(br);
}

// Inlined into its one caller, deliver(): called, it returned the colour through memory.
[[gnu::always_inline]] inline Rgba TileCaster::integrate(double s0, double s1, double t0, double t1) const {
  if (X.opt.integrator == Integrator::Sampled) return integrateSampled(X.tf, s0, s1, t0, t1, X.step);
  return integrateExact(X.linear, s0, s1, t1 - t0);
}

/// A step's piece (front to back from (s0, t0) to (s1, t1)), clipped to [0, the pixel's limit],
/// composited over (walkers from the front) or under (from the back) its walker's colour. The
/// colour is kept in float between pieces: its rounding, ~1e-7 per piece, stays far below an
/// 8-bit level (the pieces themselves are integrated in double).
[[gnu::always_inline]] inline void TileCaster::deliver(const Step& step) {
  const uint32_t r = step.ray;
  const double s0 = step.s0, s1 = step.s1, t0 = step.t0, t1 = step.t1;
  const double a = std::max(t0, 0.0);
  const double b = t1 <= X.minLimit ? t1 : std::min(t1, double(X.limit[imagePixel(Rays[r])]));
  if (!(b > a)) return;
  double sa = s0, sb = s1;
  if (a != t0 || b != t1) { // clipped: the scalars where it is cut
    auto at = [&](double u) { return t1 > t0 ? s0 + (s1 - s0) * (u - t0) / (t1 - t0) : s0; };
    sa = at(a);
    sb = at(b);
  }
  const Rgba piece = integrate(sa, sb, a, b);
  float* c = Rays[r].acc;
  Rgba acc{c[0], c[1], c[2], c[3]};
  if (step.dir > 0) acc.over(piece);
  else acc.under(piece);
  c[0] = float(acc.r); c[1] = float(acc.g); c[2] = float(acc.b); c[3] = float(acc.a);
}

// Inlined into its one caller, leave(), once per piece (as leave() is into its callers).
[[gnu::always_inline]] inline void TileCaster::attach(uint32_t r, uint32_t fid) {
  LiveFace& f = Faces[fid];
  if (f.transparentSide) { // the run ends: what lies beyond is transparent
    finishRay(r);
    return;
  }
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
  RayNext[r] = f.rays;
  f.rays = r;
}

void TileCaster::addWalker(const SubRay& r) {
  LiveFace& f = Faces[r.face];
  RayNext.push_back(f.rays);
  f.rays = uint32_t(Rays.size());
  Rays.push_back(r); // grows by a quarter: the walkers are the largest thing the engine holds
  Ends.push_back(WalkerEnd{r.t, kNone}); // where it starts: its first step moves r.t on
}

/// Two walkers of one pixel among those the tetrahedron took are the two ends of one run (a
/// line crosses a tetrahedron once), coming from opposite sides: they meet here. Walkers all
/// going one way (most tetrahedra) cannot meet, and their pixels are not looked up.
void TileCaster::meetTaken(uint32_t tid, const tet::TetEdges& e) {
  const std::vector<uint32_t>& taken = Taken;
  bool forward = false, backward = false;
  for (uint32_t r : taken) (Rays[r].dir() > 0 ? forward : backward) = true;
  if (!forward || !backward) return;
  ++Stamp;
  for (size_t n = 0; n < taken.size(); ++n) {
    const uint32_t r = taken[n];
    if (Rays[r].done()) continue;
    PixelTaken& p = Taker[bandPixel(Rays[r])];
    if (p.stamp == Stamp) {
      const uint32_t o = taken[p.ray]; // (the slot in `taken`, for its entry face)
      if (!Rays[o].done() && Rays[o].dir() != Rays[r].dir()) {
        const int rf = TakenFace[n], of = TakenFace[p.ray];
        Rays[r].dir() > 0 ? meet(r, o, tid, e, rf, of) : meet(o, r, tid, e, of, rf);
        continue;
      }
    }
    p.stamp = Stamp;
    p.ray = uint32_t(n);
  }
}

void TileCaster::process(uint32_t tid) {
  LiveTet& t = Tets[tid];
  // Its shape was written when it was admitted, maybe long ago: fetched while the lists are walked.
  const char* shape = reinterpret_cast<const char*>(&Shapes[tid]);
  for (size_t b = 0; b < sizeof(TetShape); b += 64) __builtin_prefetch(shape + b);
  __builtin_prefetch(shape + sizeof(TetShape) - 1); // (records straddle lines)
  std::vector<uint32_t>& taken = Taken; // reused: a few rays per tetrahedron
  taken.clear();
  TakenFace.clear();
  for (int k = 0; k < 4; ++k) {
    LiveFace& f = Faces[t.face[k]];
    for (uint32_t r = f.rays; r != kNone; r = RayNext[r]) {
      taken.push_back(r);
      TakenFace.push_back(uint8_t(k)); // the face it entered by
    }
    f.rays = kNone;
  }
  // Every step of a walker starts with a cache miss on it: ask for all of them at once.
  for (uint32_t r : taken) __builtin_prefetch(&Rays[r]);
  if (taken.empty()) return;
  const uint64_t index = Shapes[tid].index;
  if (X.touched) X.touched[index >> 6].fetch_or(uint64_t(1) << (index & 63), std::memory_order_relaxed);
  else ++C.tetsTouched;
  const tet::TetEdges e(X.view, Shapes[tid].v, Shapes[tid].c);
  meetTaken(tid, e);
  advanceTaken(tid, e);
  // Draining: continue through resident tetrahedra. Inconsistent sides in a degenerate
  // configuration could send a ray back and forth; the bound turns that into a dropped ray.
  const size_t bound = 4 * Tets.size() + 1024;
  for (size_t i = 0; i < Walk.size(); ++i) {
    auto [r, far] = Walk[i];
    if (Rays[r].done()) continue;
    if (i > bound) {
      ++Dropped;
      finishRay(r);
      continue;
    }
    unsigned entry = 0;
    for (int k = 0; k < 4; ++k) entry |= (Tets[far].face[k] == Rays[r].face ? 1u : 0u) << k;
    if (entry == 0) { // (attach() hands over only faces of `far`)
      ++Dropped;
      finishRay(r);
      continue;
    }
    advance(r, far, tet::TetEdges(X.view, Shapes[far].v, Shapes[far].c), entry);
  }
  Walk.clear();
}

void TileCaster::drainQueue() {
  while (!Queue.empty()) {
    uint32_t id = Queue.back();
    Queue.pop_back();
    process(id);
    Tets[id].queued = false;
    for (int k = 0; k < 4; ++k) finishSide(Tets[id].face[k], id);
    if (!Tets[id].resident) freeTet(id);
  }
}

void TileCaster::consume(const DecodedTet& d) {
  ++Consumed;
  if (!Gaps.empty()) placeOnCracks(d);
  if (d.unreachable || !Band.any(d.rowLo, d.rowHi)) closeSides(d, false);
  else if (d.transparent) closeSides(d, true);
  else admit(d);
  drainQueue();
  if ((Consumed & 1023) == 0) sample();
}

/// The stream is exhausted but some tetrahedra never became ready (a visibility cycle, or
/// rounding in a degenerate configuration). Process them anyway, but keep them resident, so
/// rays reaching them later still walk through them. Rays still attached then have nowhere to go.
void TileCaster::forceRemaining() {
  for (uint32_t id = 0; id < Tets.size(); ++id) {
    if (!Tets[id].alive || Tets[id].resident) continue;
    ++C.tetsForced;
    Tets[id].resident = true;
    Tets[id].queued = true;
    Queue.push_back(id);
    drainQueue();
  }
}

void TileCaster::finish() {
  sample();
  forceRemaining();
  for (uint32_t f = 0; f < Faces.size(); ++f)
    for (uint32_t r = Faces[f].rays; r != kNone; r = RayNext[r])
      if (!Rays[r].done()) {
        ++Dropped;
        finishRay(r);
      }
  C.raysDropped = Dropped;
  buildRuns();
}

/// Every pixel's visible runs, front to back: a walker from the front with the one it met (or
/// alone), or a walker from the back that met nobody. Runs without colour are left out.
void TileCaster::buildRuns() {
  const uint32_t npix = uint32_t(Band.rows().size()) * uint32_t(X.view.width);
  // Walkers by pixel (counting sort; the boundary's are in order already, spawned ones not).
  std::vector<uint32_t> first(npix + 1, 0), order(Rays.size());
  for (const SubRay& r : Rays) ++first[bandPixel(r) + 1];
  for (uint32_t p = 0; p < npix; ++p) first[p + 1] += first[p];
  {
    std::vector<uint32_t> at(first.begin(), first.end() - 1);
    for (uint32_t r = 0; r < Rays.size(); ++r) order[at[bandPixel(Rays[r])]++] = r;
  }
  PixelRuns.assign(npix + 1, 0);
  size_t most = 0; // a run per front walker and per back one that met nobody
  for (uint32_t r = 0; r < Rays.size(); ++r) most += Rays[r].dir() > 0 || Ends[r].mate == kNone ? 1 : 0;
  RunEntry.reserve(most);
  RunColour.reserve(most);
  std::vector<std::pair<double, Rgba>> runs;
  auto colour = [&](uint32_t r) { const float* c = Rays[r].acc; return Rgba{c[0], c[1], c[2], c[3]}; };
  for (uint32_t p = 0; p < npix; ++p) {
    runs.clear();
    for (uint32_t k = first[p]; k < first[p + 1]; ++k) {
      const SubRay& w = Rays[order[k]];
      const WalkerEnd& end = Ends[order[k]];
      if (w.dir() < 0 && end.mate != kNone) continue; // with its front walker
      Rgba c = colour(order[k]);
      if (w.dir() > 0 && end.mate != kNone) c.over(colour(end.mate));
      if (c.r == 0 && c.g == 0 && c.b == 0 && c.a == 0) continue;
      runs.emplace_back(w.dir() > 0 ? end.t0 : w.t, c);
    }
    std::sort(runs.begin(), runs.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    PixelRuns[p] = uint32_t(RunEntry.size());
    for (const auto& run : runs) {
      RunEntry.push_back(run.first);
      RunColour.push_back(Rgba4{{float(run.second.r), float(run.second.g), float(run.second.b), float(run.second.a)}});
    }
  }
  PixelRuns[npix] = uint32_t(RunEntry.size());
  Rays.release(); // composited: only the runs are needed now
  RayNext.release();
  Ends.release();
  Skipped = {}; // no walker is spawned any more
  Gaps = {};    // nor placed
  GapsAtFace = {};
}

// ---- output -------------------------------------------------------------------------------

void TileCaster::composeRow(int j, Image& image, SegmentImage* out, uint32_t& next) const {
  const uint32_t W = uint32_t(X.view.width), first = uint32_t(j) * W, local = uint32_t(Band.local(j)) * W;
  for (uint32_t i = 0; i < W; ++i) {
    const uint32_t p = local + i;
    Rgba px;
    if (out) out->first[first + i] = next;
    for (uint32_t s = PixelRuns[p]; s < PixelRuns[p + 1]; ++s, ++next) {
      const float* c = RunColour[s].c;
      px.over(Rgba{c[0], c[1], c[2], c[3]});
      if (out) {
        std::memcpy(&out->rgba[size_t(next) * 4], c, 4 * sizeof(float));
        out->entry[next] = RunEntry[s];
      }
    }
    float* o = &image.rgba[size_t(first + i) * 4];
    o[0] = float(px.r); o[1] = float(px.g); o[2] = float(px.b); o[3] = float(px.a);
  }
}

uint64_t TileCaster::bytes() const {
  return Rays.bytesUsed() + RayNext.bytesUsed() + Ends.bytesUsed() + Taker.bytesUsed() +
         Faces.bytes() + Tets.bytes() + Shapes.bytes() +
         TokenFace.capacity() * 4 + (FreeFaces.capacity() + FreeTets.capacity() + Queue.capacity()) * 4 +
         Skipped.capacity() * sizeof(Skipped[0]) + Gaps.capacity() * sizeof(Gap) +
         GapsAtFace.size() * (sizeof(std::pair<const uint32_t, uint32_t>) + 2 * sizeof(void*)) +
         GapsAtFace.bucket_count() * sizeof(void*);
}

void TileCaster::sample() {
  const uint64_t held = bytes();
  C.peakBytes = std::max(C.peakBytes, held);
  C.peakRaysInFlight = std::max(C.peakRaysInFlight, RaysInFlight);
  if (X.tally) {
    const uint64_t figures[LiveTally::kFigures] = {LiveTetCount, LiveFaceCount, RaysInFlight, held};
    X.tally->publish(Index, figures);
  }
}

} // namespace gatun
