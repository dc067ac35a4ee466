// The object-space ray caster of Section 4 over one band of image rows: it consumes the
// tetrahedra of the stream in decode order, walks the band's rays through them and keeps only
// what those rays still need. Bands render independently from the same stream (one per core);
// a tetrahedron whose screen box misses the band's rows only closes its faces there.
#pragma once
#include "Bands.h"
#include "CameraSpace.h"
#include "Optics.h"
#include "PageArray.h"
#include "TetTopology.h"
#include "gatun/Render.h"

#include <atomic>
#include <chrono>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace gatun {

constexpr uint32_t kNone = 0xFFFFFFFFu;
/// The largest image side the engine takes (StreamingRayCaster::run checks it).
constexpr int kMaxImageSide = 16384;

/// A tetrahedron as the decoding side hands it over: adjacency plus copies of what the casters
/// need, so they never read the stream's growing vertex table, and everything about it that
/// depends only on the tetrahedron and the view (computed there, once for every band).
struct DecodedTet {
  StreamTet st;
  double c[4][3];        // camera-space positions (CameraSpace.h)
  double s[4];           // scalars (cell data: the cell's value four times)
  uint32_t token[4];     // per face: the stream's slot of an interior face (kNone otherwise)
  uint8_t laterLast[4];  // the faces, Later ones last (see FaceLink::slot)
  int32_t rowLo, rowHi;  // pixel rows whose centres its screen box may hold (all when unbounded)
  uint8_t groupPlus, groupMinus;
  bool unreachable;      // raw, or no pixel ray can cross it: no band admits it
  bool transparent;
};

/// A walker: one end of a visible run of a ray (a stretch inside the mesh between two boundary
/// faces, or between a boundary face and a face shared with a transparent tetrahedron, or
/// between two such faces) walking towards the other end, front to back (dir +1) or back to
/// front (dir -1). The two walkers of a run meet in the middle; one that reaches the far end
/// alone covers the run by itself. The walkers that start on the boundary are set up first, in
/// pairs per segment; those that start next to transparent tetrahedra are spawned when both
/// sides of their face are known.
/// Rays are visited in decode order, i.e. all over the array, and a step costs a cache miss
/// wherever the walker was evicted since its last one: the walkers are most of what a frame
/// touches, so they hold only what every step reads, in half a cache line. The scalar where a
/// walker stands is not kept: each step finds it again from the sides of the face it entered by
/// (the same sides that face had as the exit of its previous tetrahedron, see CameraSpace.h). Its
/// pixel's ray length is read from CastContext::limit (pixel-coherent, and small), and what only
/// its end needs is kept apart (WalkerEnd), as is the list of rays attached to a face
/// (TileCaster::RayNext): walking that touches a small dense array, and the rays themselves can
/// then be fetched all at once.
struct alignas(32) SubRay {
  uint32_t face = kNone;  // face it is attached to
  uint32_t bits = 0;      // pixel i (15 bits), j (15 bits), walking backwards, done
  double t = 0;           // position along the ray
  float acc[4] = {0, 0, 0, 0}; // premultiplied RGBA: front ones composited over, back ones under

  int i() const { return int(bits & 0x7FFFu); }
  int j() const { return int((bits >> 15) & 0x7FFFu); }
  int dir() const { return (bits >> 30) & 1u ? -1 : 1; }
  bool done() const { return (bits >> 31) != 0; }
  void setPixel(int pi, int pj, int direction) {
    bits = uint32_t(pi) | (uint32_t(pj) << 15) | (direction < 0 ? 1u << 30 : 0u);
  }
  void markDone() { bits |= 1u << 31; }
};
static_assert(sizeof(SubRay) == 32, "two walkers to a cache line");
static_assert(kMaxImageSide <= 0x8000, "a pixel index should fit in 15 bits");

/// What a walker's run needs once it has ended.
struct WalkerEnd {
  double t0 = 0;         // where it started along the ray
  uint32_t mate = kNone; // the walker it met, the other end of its run
};

/// What a walker costs in all (its record, its link in a face's list, its end), for the budget
/// of walkers a pass may hold (RenderOptions::maxWalkerBytes).
constexpr size_t kBytesPerWalker = sizeof(SubRay) + sizeof(uint32_t) + sizeof(WalkerEnd);

/// A face seen by at least one admitted tetrahedron, alive while some side still needs it.
/// Known by its slot alone (the stream pairs the sides of interior faces, TokenFace), so it
/// holds no vertex ids: 24 bytes.
struct LiveFace {
  uint32_t tet[2] = {kNone, kNone};
  uint32_t waiting[2] = {kNone, kNone};
  uint32_t rays = kNone;       // head of the attached list
  uint8_t sidesDone = 0;       // tetrahedra on it that are processed (or skipped)
  bool boundary = false;
  bool transparentSide = false; // one side is transparent: walkers end here, or start here
  bool crack = false;           // a boundary face in the same place as another (TileCaster::Gaps)
  bool processed() const { return boundary || sidesDone > 0; }
};
static_assert(sizeof(LiveFace) == 24, "a live face should stay small: there are many");

/// An admitted tetrahedron's state: what the readiness bookkeeping reads on every face it
/// closes, apart from its shape (TetShape), which only its rays read.
struct LiveTet {
  uint32_t face[4];    // face k is opposite v[k]
  uint8_t groupPlus = 0, groupMinus = 0; // faces by sign of projected area (radix-3 table)
  bool queued = false, resident = false, alive = false;
};
static_assert(sizeof(LiveTet) == 24, "the bookkeeping's record should stay small");

/// An admitted tetrahedron's shape, at the same slot as its LiveTet.
struct TetShape {
  uint64_t index;      // in the stream
  uint32_t v[4];
  double c[4][3];      // camera space
  double s[4];
};

struct Rgba4 {
  float c[4];
};

/// A growing array in fixed chunks: growing never copies, so its peak is its size (a vector's
/// reallocation briefly holds the old and the new block, and the live tetrahedra and faces are,
/// after the rays, what the engine holds most of).
template <typename T> class ChunkedArray {
public:
  ChunkedArray() = default;
  ChunkedArray(const ChunkedArray&) = delete;
  ChunkedArray& operator=(const ChunkedArray&) = delete;
  ~ChunkedArray() {
    for (T* c : Chunks) unmapPages(c, kChunkBytes);
  }
  T& operator[](size_t i) { return Chunks[i >> kShift][i & kMask]; }
  const T& operator[](size_t i) const { return Chunks[i >> kShift][i & kMask]; }
  size_t size() const { return Size; }
  void emplace_back() {
    if ((Size >> kShift) == Chunks.size()) Chunks.push_back(static_cast<T*>(mapPages(kChunkBytes, true)));
    new (&Chunks[Size >> kShift][Size & kMask]) T{};
    ++Size;
  }
  uint64_t bytes() const { return Chunks.size() * kChunkBytes + Chunks.capacity() * sizeof(void*); }

private:
  static constexpr int kShift = 12;
  static constexpr size_t kMask = (size_t(1) << kShift) - 1, kChunkBytes = sizeof(T) << kShift;
  std::vector<T*> Chunks; // each in its own mapping (PageArray.h)
  size_t Size = 0;
};

/// A boundary crossing of a pixel ray: where one of its walkers starts.
struct Crossing {
  uint32_t pixel;
  uint32_t face;
  double t;
};

/// What the bands share, read-only while they run.
struct CastContext {
  const ViewFrame& view;
  const TransferFunction& tf;
  const LinearTransferFunction& linear; // the same, for the exact integrator
  const RenderOptions& opt;
  bool cellData;
  double step;                   // sampling step (Integrator::Sampled)
  const std::vector<float>& limit; // per pixel: ray length (far plane or opaque depth)
  /// The least of them: a piece ending before it needs no look at its pixel's (a cache miss).
  double minLimit;
  const std::vector<uint32_t>& boundary; // boundary faces, three vertex ids each
  /// With several bands: one bit per tetrahedron of the stream, set by whichever band walks a
  /// ray through it, so "touched" counts each tetrahedron once (null with one band).
  std::atomic<uint64_t>* touched;
  LiveTally* tally; // null with one band
};

class TileCaster {
public:
  /// Band number `index` of the slab (its slot in the tally).
  TileCaster(const CastContext& ctx, BandRows rows, size_t index);
  /// Walkers from the boundary crossings of the band's rows: `crossings` sorted by pixel, then
  /// t, those of image row j from rowStart[j - row0] to rowStart[j - row0 + 1].
  void setup(const Crossing* crossings, const std::vector<size_t>& rowStart, int row0);
  void consume(const DecodedTet& d);
  /// The stream is exhausted: force what never became ready, drop what cannot continue.
  void finish();
  /// Image row j (one of the band's) into the image, its segments from `next` on (advanced).
  void composeRow(int j, Image& image, SegmentImage* segments, uint32_t& next) const;
  /// Visible runs of the band's rays (after finish()), the unit of compositing.
  uint32_t segmentCount() const { return uint32_t(RunEntry.size()); }
  /// Counters of this band (tetsDecoded / touched / skipped are the caller's).
  const RenderCounters& counters() const { return C; }
  uint64_t dropped() const { return Dropped; }
  uint64_t spawned() const { return Spawned; }
  uint64_t bytes() const;
  std::chrono::steady_clock::time_point start;
  const BandRows& rows() const { return Band; }

private:
  uint32_t admit(const DecodedTet& t);
  void closeSides(const DecodedTet& d, bool transparent); // no ray of the band crosses it, or transparent
  uint32_t hookFace(uint32_t tet, int k, const DecodedTet& d);
  bool ready(const LiveTet& t) const;
  void wait(uint32_t tet);
  void process(uint32_t tet);
  void meetTaken(uint32_t tet, const tet::TetEdges& e);
  void finishSide(uint32_t face, uint32_t tet);
  void drainQueue();
  void forceRemaining();
  void attach(uint32_t ray, uint32_t face);
  void addWalker(const SubRay& r); // a new walker at r.t, attached to r.face
  /// A walker's step through a tetrahedron, between its stages (advanceTaken): its piece front
  /// to back, from (s0, t0) to (s1, t1), and the face it leaves by.
  struct Step {
    uint32_t ray;
    int exit, dir;
    double s0, s1, t0, t1;
  };
  void advance(uint32_t ray, uint32_t tet, const tet::TetEdges& e, unsigned entry);
  void advanceTaken(uint32_t tet, const tet::TetEdges& e);
  bool stepThrough(uint32_t ray, const TetShape& g, const tet::TetEdges& e, unsigned entry, Step& step);
  void leave(const Step& step, uint32_t tet);
  void meet(uint32_t front, uint32_t back, uint32_t tet, const tet::TetEdges& e, int frontFace, int backFace);
  static double faceScalar(const TetShape& g, int face, const double w[3]);
  void finishRay(uint32_t ray);
  uint32_t bandPixel(const SubRay& r) const { return uint32_t(Band.local(r.j())) * uint32_t(X.view.width) + uint32_t(r.i()); }
  uint32_t imagePixel(const SubRay& r) const { return uint32_t(r.j()) * uint32_t(X.view.width) + uint32_t(r.i()); }
  void endAttached(uint32_t face);
  void spawn(uint32_t face, uint32_t into, int k); // walkers on face k of tetrahedron `into`, entering it
  void skipSegment(uint32_t pixel, double t0, double t1, double lim);
  void addGap(uint32_t walker, uint32_t other, uint32_t partnerGap);
  void placeOnCracks(const DecodedTet& d);
  void moveWalker(uint32_t ray, uint32_t to);
  void buildRuns();
  /// The face of g the ray (X, Y) leaves by, having entered by the faces in `entry`, with the
  /// weights of its exit point there; sd gets the ray's six sides, and entryWeights (when
  /// given, with a one-face `entry`) the weights of its entry point.
  bool exitFace(const TetShape& g, const tet::TetEdges& e, double X, double Y, unsigned entry, int dir, int& k,
                double w[3], double sd[6], double* entryWeights = nullptr) const;
  void freeTet(uint32_t tet);
  void freeFace(uint32_t face);
  uint32_t newFace(bool boundary);
  void deliver(const Step& step);
  Rgba integrate(double s0, double s1, double t0, double t1) const;
  void sample();

  const CastContext& X;
  BandRows Band;
  size_t Index;
  PageArray<SubRay> Rays;
  PageArray<WalkerEnd> Ends;           // per walker
  PageArray<uint32_t> RayNext;         // per walker: the next one attached to the same face
  /// Per band pixel: the slot in Taken of the walker the tetrahedron being processed (Stamp)
  /// took there.
  struct PixelTaken {
    uint32_t stamp, ray;
  };
  PageArray<PixelTaken> Taker;
  std::vector<uint32_t> PixelRuns;     // per band pixel: first run (after finish())
  /// Per band pixel, once some segment is left out (skipSegment): no walker is spawned into
  /// the line up to first, or from second on (to rounding, by the side of its crossing it
  /// walks into: spawn()).
  std::vector<std::pair<double, double>> Skipped;
  /// A walker set up on one of two boundary crossings in the same place (a crack: two faces of
  /// the boundary where a non-conforming mesh leaves a seam, or a cut between two pieces of a
  /// file runs through zero-volume tetrahedra), between two runs of its ray. Which of the two
  /// sorted first along the ray is rounding's, and so is which walker of the two runs got which
  /// face: the first tetrahedron on either face to arrive tells (placeOnCracks).
  struct Gap {
    uint32_t walker, face[2]; // the face it was set up on, and the other one
    uint32_t partner;         // the gap of the other run's walker there (kNone: that run is left out)
    bool placed;
  };
  std::vector<Gap> Gaps;
  std::unordered_multimap<uint32_t, uint32_t> GapsAtFace; // either face -> gap
  PageArray<double> RunEntry;          // per run: where it starts along the ray
  PageArray<Rgba4> RunColour;
  ChunkedArray<LiveFace> Faces;
  std::vector<uint32_t> FreeFaces;
  ChunkedArray<LiveTet> Tets;
  ChunkedArray<TetShape> Shapes;       // as many as Tets
  std::vector<uint32_t> FreeTets;
  std::vector<uint32_t> Queue;
  std::vector<uint32_t> TokenFace; // pairing token -> face waiting for its other tet
  std::vector<std::pair<uint32_t, uint32_t>> Walk; // (ray, resident tet) when draining
  std::vector<uint32_t> Taken;
  std::vector<uint8_t> TakenFace;      // per taken walker: the face it entered by
  std::vector<Step> Steps;             // advanceTaken()'s, reused
  uint32_t Stamp = 0;     // meeting round (meetTaken), for Taker
  uint8_t SpawnFaces = 0; // admit(): faces whose other side was transparent
  uint64_t LiveTetCount = 0, LiveFaceCount = 0, RaysInFlight = 0, Dropped = 0, Consumed = 0, Spawned = 0;
  bool FirstDone = false;
  RenderCounters C;
};

} // namespace gatun
