// The object-space ray caster of Section 4: consumes tetrahedra in decode order, keeps only what
// the rays still need. Traversal lives here; optics in Optics.h; the predicate in Plucker.h.
#pragma once
#include "Optics.h"
#include "Plucker.h"
#include "gatun/Render.h"

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

namespace gatun {

constexpr uint32_t kNone = 0xFFFFFFFFu;

/// Premultiplied RGBA kept in float between pieces: its rounding, ~1e-7 per piece, stays far
/// below an 8-bit level (the pieces themselves are integrated in double).
struct Rgba4f {
  float c[4] = {0, 0, 0, 0};
  Rgba get() const { return Rgba{c[0], c[1], c[2], c[3]}; }
  void set(const Rgba& v) {
    c[0] = float(v.r); c[1] = float(v.g); c[2] = float(v.b); c[3] = float(v.a);
  }
};

/// A subsegment: one end of a segment (a stretch of a ray inside the mesh) walking towards the
/// other end, front to back (dir +1) or back to front (dir -1). One cache line: rays are visited
/// in decode order, i.e. all over the array, so each step costs a cache miss per line it spans.
/// For that the pixel's ray is recomputed at each step (lineOf, the same bits every time) rather
/// than stored, and its colour lives apart (StreamingRayCaster::Acc, written by whichever thread
/// integrates). Subsegments come in pairs: the front one of segment s is 2s, the back one 2s + 1.
struct alignas(64) SubRay {
  uint32_t segment;
  uint32_t partner = kNone; // the other subsegment of the segment, if any
  uint32_t next = kNone;    // next ray attached to the same face
  uint32_t stamp = 0;       // processing round that took it
  uint32_t face = kNone;    // face it is attached to
  uint16_t i = 0, j = 0;    // its pixel
  double t = 0, s = 0;      // position along the ray and scalar there
  int8_t dir = 1;
  bool done = false;
};
static_assert(sizeof(SubRay) == 64, "a subsegment should fill one cache line");

struct Segment {
  uint32_t pixel;
  uint8_t open = 0; // subsegments still walking
};

/// One ray piece to integrate and composite into subsegment `ray`'s colour: over it (front
/// subsegments, dir > 0) or under it (back ones), scalar s0 at t0 to s1 at t1.
struct PieceRecord {
  uint32_t ray, pixel;
  int32_t dir;
  double s0, s1, t0, t1;
};

/// Integration off the casting thread: the caster hands pieces over in batches, in the order it
/// walks them, so each subsegment's pieces are composited in order by the one integrating thread.
class PieceIntegrator;

/// A face seen by at least one decoded tetrahedron, alive while some side still needs it.
struct LiveFace {
  uint32_t v[3];               // sorted vertex ids
  uint32_t tet[2] = {kNone, kNone};
  uint32_t waiting[2] = {kNone, kNone};
  uint32_t rays = kNone;       // head of the attached list
  uint8_t sidesDone = 0;       // tetrahedra on it that are processed (or skipped)
  bool boundary = false;
  bool processed() const { return boundary || sidesDone > 0; }
};

struct LiveTet {
  uint32_t v[4];
  uint32_t face[4];    // face k is opposite v[k]
  double p[4][3];
  double s[4];
  uint8_t groupPlus = 0, groupMinus = 0; // faces by sign of projected area (radix-3 table)
  bool queued = false, resident = false, alive = false;
  bool transparent = false; // zero opacity over its scalar range: rays pass without integrating
};

/// A tetrahedron as the decoding thread hands it over: adjacency plus copies of what the caster
/// needs, so the caster never reads the stream's growing vertex table, and everything about it
/// that depends only on the tetrahedron and the view (computed there, on the otherwise idle core).
struct DecodedTet {
  StreamTet st;
  double p[4][3];
  double s[4];
  uint32_t token[4];     // per face: the pairing slot of an interior face (kNone otherwise)
  uint8_t groupPlus, groupMinus;
  bool unreachable;      // raw, or no pixel ray can cross it: freed right after admission
  bool transparent;
};

struct FaceKey {
  uint32_t a, b, c;
  bool operator==(const FaceKey& o) const { return a == o.a && b == o.b && c == o.c; }
};
struct FaceKeyHash {
  size_t operator()(const FaceKey& k) const {
    uint64_t h = k.a * 0x9E3779B97F4A7C15ull ^ (uint64_t(k.b) << 21) * 0xC2B2AE3D27D4EB4Full ^ uint64_t(k.c) * 0x165667B19E3779F9ull;
    return size_t(h ^ (h >> 29));
  }
};

/// Pairs the two sides of every interior face on the decoding side. A face first seen as
/// "Later" gets a slot (token); its "Earlier" side finds the token by the face's vertices and
/// frees it. The caster consumes tetrahedra in the same order, so it has read a token's face
/// before the token can be handed out again, and needs only an array indexed by token.
class FacePairing {
public:
  void pair(const StreamTet& st, uint32_t token[4]);
  uint64_t bytes() const { return Slots.capacity() * sizeof(Slot) + Free.capacity() * 4; }
private:
  // Open addressing with linear probing and backward-shift deletion: the open faces are the
  // decoder's cut border, a small, hot set (std::unordered_map cost a node allocation per face).
  struct Slot {
    FaceKey key{kNone, 0, 0}; // key.a == kNone: empty
    uint32_t token = 0;
  };
  // The high bits of a multiplicative hash (the low bits of FaceKeyHash mix poorly).
  size_t home(const FaceKey& k) const { return size_t((uint64_t(FaceKeyHash()(k)) * 0x9E3779B97F4A7C15ull) >> Shift); }
  bool take(const FaceKey& k, uint32_t& token); // find and remove
  void put(const FaceKey& k, uint32_t token);
  void grow();
  std::vector<Slot> Slots; // a power of two
  size_t Used = 0;
  int Shift = 64;
  std::vector<uint32_t> Free;
  uint32_t Next = 0;
};

class StreamingRayCaster {
public:
  StreamingRayCaster(TetStream& stream, const ScalarSelection& scalar, const Camera& camera,
                     const TransferFunction& tf, const RenderOptions& options);
  ~StreamingRayCaster();
  Status run(Image& image, RenderCounters& counters);

private:
  // setup
  void projectBoundary();
  void addBoundaryCrossings(uint32_t face, std::vector<struct Crossing>& out) const;
  void buildSegments(std::vector<struct Crossing>& crossings);
  // per tetrahedron
  uint32_t admit(const DecodedTet& t);
  uint32_t hookFace(uint32_t tet, int k, const DecodedTet& d);
  void fill(DecodedTet& d); // decoding side: positions, scalars, classification, face pairing
  bool consume(const DecodedTet& d); // false: stop (cancelled)
  void runSerial();
  void runPipelined();
  void classify(const double (*p)[3], uint8_t& plus, uint8_t& minus) const;
  bool reachesNoPixel(const uint32_t v[4], const double (*p)[3]) const;
  bool ready(const LiveTet& t) const;
  void wait(uint32_t tet);
  void process(uint32_t tet);
  void finishSide(uint32_t face, uint32_t tet);
  void drainQueue();
  void forceRemaining();
  // rays
  void attach(uint32_t ray, uint32_t face);
  void advance(uint32_t ray, uint32_t tet);
  void meet(uint32_t front, uint32_t back, uint32_t tet);
  void finishRay(uint32_t ray);
  bool exitFace(const LiveTet& t, const RayLine& line, uint32_t entryFace, int dir, int& k, double w[3]) const;
  RayLine lineOf(uint32_t pixel) const;
  RayLine lineOf(int i, int j) const;
  double scalarOf(uint32_t v) const;
  void compose(Image& image) const;
  void sample();
  void freeTet(uint32_t tet);
  void freeFace(uint32_t face);
  uint32_t newFace(const uint32_t v[3], bool boundary);
  Rgba integrate(double s0, double s1, double t0, double t1) const;
  void deliver(uint32_t ray, uint32_t pixel, int dir, double s0, double s1, double t0, double t1);
  void composite(const PieceRecord& p);
  void integrateBatches();
  Rgba clipped(double s0, double s1, double t0, double t1, uint32_t pixel) const;
  bool screenBox(const double (*p)[3], int n, double& xmin, double& xmax, double& ymin, double& ymax) const;
  // camera basis for lineOf()
  double F[3], R[3], U[3], TanHalf = 0, Aspect = 1;
  std::vector<std::pair<uint32_t, uint32_t>> Walk; // (ray, resident tet) when draining
  std::vector<uint32_t> Taken;

  TetStream& Stream;
  ScalarSelection Scalar;
  Camera Cam;
  const TransferFunction& Tf;
  const RenderOptions& Opt;
  double Step = 0;
  Ray Base00;

  std::vector<SubRay> Rays;
  std::vector<Rgba4f> Acc; // per subsegment: front: composited front to back; back: "under"
  std::unique_ptr<PieceIntegrator> Integrator; // null: pieces are integrated where they are walked
  std::vector<Segment> Segments;
  std::vector<uint32_t> PixelSegments; // per pixel: first segment index; segments contiguous
  std::vector<double> SegmentEntry;    // per segment, only for RenderOptions::segments
  std::vector<float> Limit;            // per pixel ray length (far plane or opaque depth)
  std::vector<LiveFace> Faces;
  std::vector<uint32_t> FreeFaces;
  std::vector<LiveTet> Tets;
  std::vector<uint32_t> FreeTets;
  std::vector<uint32_t> Queue;
  FacePairing Pairing;                 // decoding side only
  std::vector<uint32_t> TokenFace;     // caster side: pairing token -> face waiting for its other tet
  uint32_t Stamp = 0;
  uint64_t LiveTetCount = 0, LiveFaceCount = 0, RaysInFlight = 0, Dropped = 0;
  RenderCounters C;
  std::chrono::steady_clock::time_point Start;
  bool FirstDone = false;
  bool Cancelled = false;
  std::atomic<uint64_t> StreamBytes{0}; // the stream's working set, as reported by the decoding side
  std::atomic<uint64_t> PairingBytes{0};
};

} // namespace gatun
