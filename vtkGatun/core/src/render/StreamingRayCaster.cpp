#include "StreamingRayCaster.h"

#include "TetTopology.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <thread>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace gatun {

namespace {

using tet::kFace;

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

// Pixel centres inside a closed screen box, with a margin for rounding (larger than the pixel
// centres' jitter, see ViewFrame).
constexpr double kBoxMargin = 1e-6;

/// The decoded batches every band reads. Whichever band runs out of batches decodes the next
/// one itself (one at a time: the stream is sequential), unless it is a whole ring ahead of the
/// slowest band: a slot is refilled only once every band has passed it.
/// Batches are about 1/256 of the stream, from 1024 to 4096 tetrahedra. Between two batches it
/// decodes, a band casts, and that evicts the decoder's tables from the caches: decoding and
/// classifying inside a frame take 1.6-1.8 times as long as with the casting switched off.
/// 8 slots of 4096 instead of 16 of 1024 made frames of the 1.08M grid 4% faster for 6 MiB
/// more (16 of 4096 were no faster, 6 slower); small meshes keep batches of 1024, which would
/// otherwise be much of what a frame holds.
struct BatchRing {
  static constexpr size_t kSlots = 8, kAhead = 4;
  const size_t batch;
  std::mutex m;
  std::condition_variable cv;
  std::vector<std::vector<DecodedTet>> slot = std::vector<std::vector<DecodedTet>>(kSlots);
  explicit BatchRing(uint64_t tets) : batch(size_t(std::clamp<uint64_t>(tets / 256, 1024, 4096))) {
    for (auto& s : slot) s.reserve(batch); // swapped with the decoding bands' batches
  }
  uint64_t produced = 0;
  std::vector<uint64_t> consumed; // per band (one thread each)
  bool decoding = false, done = false, stop = false;
  uint64_t slowest() const { return *std::min_element(consumed.begin(), consumed.end()); }
  bool roomToDecode() const { return !decoding && !done && produced - slowest() < kSlots; }
};

} // namespace

StreamingRayCaster::StreamingRayCaster(TetStream& stream, const ScalarSelection& scalar, const Camera& camera,
                                       const TransferFunction& tf, const RenderOptions& options)
    : Cur(&stream), Scalar(scalar), Cam(camera), Tf(tf), Opt(options), View(camera) {}

StreamingRayCaster::~StreamingRayCaster() = default;

double StreamingRayCaster::scalarOf(uint32_t v) const {
  if (Scalar.component >= 0) return Cur->pointValue(Scalar.which, v, uint32_t(Scalar.component));
  double m = 0;
  for (uint32_t c = 0; c < Cur->pointComponents(Scalar.which); ++c) {
    const double x = Cur->pointValue(Scalar.which, v, c);
    m += x * x;
  }
  return std::sqrt(m);
}

// ---- boundary projection ------------------------------------------------------------------

template <typename Visit>
void StreamingRayCaster::forEachCrossing(uint32_t face, int row0, int row1, Visit&& visit) const {
  const uint32_t* v = &Cur->boundaryFaces()[3 * size_t(face)];
  double c[3][3];
  for (int k = 0; k < 3; ++k) {
    double p[3];
    Cur->position(v[k], p);
    View.toCamera(p, c[k]);
  }
  // Crossings are taken along the whole line of each pixel ray, behind its origin too, so that
  // every segment starts and ends on the boundary (see TileCaster::setup). Screen box: the
  // projection of the triangle, which is bounded unless the triangle meets the plane of the eye.
  double box[4];
  const bool bounded = View.screenBox(c, 3, box);
  int i0, i1, j0, j1;
  if (!View.pixelsOf(box, bounded, kSearchMargin, row0, row1, i0, i1, j0, j1)) return;
  const double* cc[3] = {c[0], c[1], c[2]};
  const TriangleEdges edges(View, v, cc);
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      double t;
      if (View.crossing(i, j, edges, cc, t)) visit(Crossing{uint32_t(j) * uint32_t(Cam.width) + uint32_t(i), face, t});
    }
}

/// Runs work(part) for part = 0 .. parts - 1, on that many threads (the first on this one).
template <typename Work>
void StreamingRayCaster::inParallel(int parts, Work&& work) const {
  std::vector<std::thread> pool;
  for (int part = 1; part < parts; ++part) pool.emplace_back(work, part);
  work(0);
  for (auto& th : pool) th.join();
}

/// No cap on the crossings a projection stores.
constexpr size_t kNoCap = ~size_t(0);

/// Every boundary crossing of every pixel ray of rows [row0, row1), in one part per thread,
/// in no order; per row, how many. The parts store about `room` crossings in all (each its
/// share), and count the rest; the projection is complete when none had to: the first
/// projection, of the whole image, needs the counts only when the image takes several slabs,
/// and the crossings of a frame too large for one pass should not all be held at once (the
/// caller then projects again, slab by slab, with no cap).
StreamingRayCaster::Projection StreamingRayCaster::projectBoundary(int row0, int row1, size_t room) const {
  const uint32_t nb = uint32_t(Cur->boundaryFaces().size() / 3);
  const int nt = std::max(1, std::min(Opt.threads, 8));
  Projection out;
  out.perRow.assign(size_t(Cam.height), 0);
  std::vector<std::vector<uint64_t>> perRow(size_t(nt), std::vector<uint64_t>(size_t(Cam.height), 0));
  // Room for about two crossings per pixel (address space: only what a part writes becomes
  // resident); a part with more grows.
  const size_t pixels = size_t(row1 - row0) * size_t(Cam.width);
  // A part's share of the room, with slack: the parts take every nt-th face, so their counts
  // differ little; where one overflows, the caller projects again (slower, still right).
  const size_t share = room == kNoCap ? kNoCap : room / size_t(nt) + room / (8 * size_t(nt));
  for (int part = 0; part < nt; ++part) {
    out.parts.emplace_back(new PageArray<Crossing>);
    out.parts.back()->reserve(std::min({share, 2 * pixels / size_t(nt), size_t(1) << 22}) + 1024);
  }
  std::vector<char> overflow(size_t(nt), 0);
  const uint32_t W = uint32_t(Cam.width);
  // Back-projection splits over the threads (read-only on the stream).
  inParallel(nt, [&](int part) {
    PageArray<Crossing>& mine = *out.parts[size_t(part)];
    std::vector<uint64_t>& rows = perRow[size_t(part)];
    for (uint32_t i = uint32_t(part); i < nb; i += uint32_t(nt))
      forEachCrossing(i, row0, row1, [&](const Crossing& c) {
        ++rows[c.pixel / W];
        if (mine.size() < share) mine.push_back(c);
        else overflow[size_t(part)] = 1;
      });
  });
  for (const auto& rows : perRow)
    for (size_t j = 0; j < rows.size(); ++j) out.perRow[j] += rows[j];
  out.complete = std::find(overflow.begin(), overflow.end(), 1) == overflow.end();
  return out;
}

/// The parts of a complete projection of rows [row0, row1) sorted by pixel, then along the
/// ray; those of row j from rowStart[j - row0] on.
void StreamingRayCaster::sortCrossings(Projection& projection, int row0, int row1, PageArray<Crossing>& crossings,
                                       std::vector<size_t>& rowStart) const {
  const int nt = std::max(1, std::min(Opt.threads, 8));
  std::vector<std::unique_ptr<PageArray<Crossing>>>& parts = projection.parts;
  // Bucketed by row into one buffer of the exact size, each part freed once copied (the
  // crossings are the largest thing of the setup, and growing them would double the peak);
  // then every row sorted on its own, the rows split over the threads. One sort of the whole
  // slab was most of the setup.
  const uint32_t W = uint32_t(Cam.width);
  const size_t rows = size_t(row1 - row0);
  rowStart.assign(rows + 1, 0);
  for (const auto& part : parts)
    for (const Crossing& c : *part) ++rowStart[c.pixel / W - uint32_t(row0) + 1];
  for (size_t r = 0; r < rows; ++r) rowStart[r + 1] += rowStart[r];
  crossings.assignZero(rowStart[rows]);
  std::vector<size_t> at(rowStart.begin(), rowStart.end() - 1);
  for (auto& part : parts) {
    for (const Crossing& c : *part) crossings[at[c.pixel / W - uint32_t(row0)]++] = c;
    part->release();
  }
  inParallel(nt, [&](int part) {
    for (size_t r = size_t(part); r < rows; r += size_t(nt))
      std::sort(crossings.data() + rowStart[r], crossings.data() + rowStart[r + 1],
                [](const Crossing& a, const Crossing& b) { return a.pixel != b.pixel ? a.pixel < b.pixel : a.t < b.t; });
  });
}

/// Cuts rows [row0, row1) into `parts` ranges with about as many crossings each (counts per row
/// of the whole image): the crossings count the walkers, which is what the work and the memory
/// grow with. Every range gets at least a row.
std::vector<int> StreamingRayCaster::splitRows(const std::vector<uint64_t>& perRow, int row0, int row1, int parts) {
  uint64_t total = 0;
  for (int j = row0; j < row1; ++j) total += perRow[size_t(j)];
  std::vector<int> rows{row0};
  uint64_t seen = 0;
  int j = row0;
  for (int b = 1; b < parts; ++b) {
    const uint64_t target = total * uint64_t(b) / uint64_t(parts);
    while (j < row1 && seen + perRow[size_t(j)] <= target) seen += perRow[size_t(j++)];
    const int row = std::max(rows.back() + 1, std::min(j, row1 - (parts - b)));
    while (j < row) seen += perRow[size_t(j++)];
    rows.push_back(row);
  }
  rows.push_back(row1);
  return rows;
}

// The decoder's tables are malloc'ed by whichever threads decode, in those threads' arenas; the next
// frame's threads may take other arenas, and without this the resident set grows to the sum of
// every arena's peak over the frames.
void releaseFreedMemory() {
#if defined(__GLIBC__)
  ::malloc_trim(0);
#endif
}

// ---- decoding side ------------------------------------------------------------------------

/// The readiness groups of a tetrahedron (its faces by the sign of their projected area), and
/// whether it has no volume: vertex 0 off face 0's plane by at most 1e-13 of its distance from
/// that face's first corner (its four vertices in one plane, to rounding; also when face 0 has
/// no area). No ray spends any length in such a tetrahedron, and it is cast as a transparent one:
/// walkers end on its faces and start from them into its neighbours. Walked through, its
/// faces' normals could not tell a walker spawned into it which way it goes (the render
/// fuzzer: a zero-volume filler between a transparent cell and an opaque one dropped 18).
void StreamingRayCaster::classify(const double (*c)[3], uint8_t& plus, uint8_t& minus, bool& flat) const {
  int index = 0, pow3 = 1;
  for (int k = 0; k < 4; ++k, pow3 *= 3) {
    const double* a = c[kFace[k][0]];
    const double* b = c[kFace[k][1]];
    const double* d = c[kFace[k][2]];
    const double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
    double n[3];
    cross(e1, e2, n);
    // Towards the face from the eye (perspective), or along the view (parallel).
    const double sgn = View.parallel() ? n[2] : dot(n, a);
    index += pow3 * (sgn > 0 ? 2 : sgn < 0 ? 0 : 1);
    if (k == 0) {
      const double e3[3] = {c[0][0] - a[0], c[0][1] - a[1], c[0][2] - a[2]};
      const double volume6 = dot(n, e3);
      flat = volume6 * volume6 <= 1e-26 * dot(n, n) * dot(e3, e3);
    }
  }
  plus = kReadiness.plus[index];
  minus = kReadiness.minus[index];
}

// True when no pixel ray can cross the tetrahedron: its screen box holds no pixel centre, or the
// few centres it holds miss every face.
bool StreamingRayCaster::reachesNoPixel(const uint32_t v[4], const double (*c)[3], bool bounded,
                                        const double box[4]) const {
  if (!bounded) return false; // meets the eye's plane
  int i0, i1, j0, j1;
  if (!View.pixelsOf(box, true, kBoxMargin, 0, Cam.height, i0, i1, j0, j1)) return true;
  if ((i1 - i0 + 1) * (j1 - j0 + 1) > 8) return false;
  // The walkers' own predicate (TileCaster::exitFace): a ray it says crosses a face is never
  // turned away here.
  const tet::TetEdges e(View, v, c);
  double sd[6];
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i)
      if (tet::kCrossing.mask[e.sides(View.X(i), View.Y(j), sd)]) return false;
  return true;
}

void StreamingRayCaster::fill(DecodedTet& d) {
  bool raw = false;
  for (int k = 0; k < 4; ++k) {
    double p[3];
    Cur->position(d.st.v[k], p);
    View.toCamera(p, d.c[k]);
    d.s[k] = Scalar.cellData ? Cur->cellValue(Scalar.which, uint32_t(std::max(0, Scalar.component))) : scalarOf(d.st.v[k]);
    raw |= d.st.face[k].kind == FaceKind::None;
  }
  bool flat;
  classify(d.c, d.groupPlus, d.groupMinus, flat);
  double box[4];
  const bool bounded = View.screenBox(d.c, 4, box);
  d.unreachable = raw || reachesNoPixel(d.st.v, d.c, bounded, box);
  // The rows whose centres the box may hold, a row of margin either side.
  d.rowLo = bounded ? clampedIndex(std::floor(box[2] - 0.5) - 1, Cam.height) : INT_MIN;
  d.rowHi = bounded ? clampedIndex(std::ceil(box[3] - 0.5) + 1, Cam.height) : INT_MAX;
  const bool clear = Tf.transparentOver(std::min(std::min(d.s[0], d.s[1]), std::min(d.s[2], d.s[3])),
                                        std::max(std::max(d.s[0], d.s[1]), std::max(d.s[2], d.s[3])));
  d.transparent = clear || flat;
  int n = 0;
  for (int pass = 0; pass < 2; ++pass)
    for (int k = 0; k < 4; ++k) {
      const FaceKind kind = d.st.face[k].kind;
      if ((kind == FaceKind::Later) != (pass == 1)) continue;
      d.laterLast[n++] = uint8_t(k);
      d.token[k] = kind == FaceKind::Earlier || kind == FaceKind::Later ? d.st.face[k].slot : kNone;
    }
  ++Decoded;
  FreedAtOnce += d.unreachable || d.transparent ? 1 : 0; // no band keeps either
  Transparent += clear ? 1 : 0;
}

// ---- casting ------------------------------------------------------------------------------

bool StreamingRayCaster::reportProgress(uint64_t consumed) {
  if ((consumed & 4095) != 0 || !Opt.progress) return true;
  const uint64_t total = Cur->info().tets;
  const double fraction = total ? double(consumed) / double(total) : 1.0;
  if (!Opt.progress((double(Pass) + fraction) / double(Passes))) Cancelled = true;
  return !Cancelled;
}

void StreamingRayCaster::runSerial(TileCaster& band) {
  DecodedTet d;
  uint64_t consumed = 0;
  while (Cur->next(d.st)) {
    fill(d);
    if ((Decoded & 4095) == 0) StreamBytes = std::max(StreamBytes.load(), Cur->workingSetBytes());
    band.consume(d);
    if (!reportProgress(++consumed)) break;
  }
}

// Two cores without giving up streaming: every band casts the same decoded batches on its own
// thread (the first on the calling thread, which also reports progress), and a band that has
// no batch left decodes the next one. There is no decoding thread: with one, three threads
// shared two cores and the bands waited on a descheduled decoder (at 512^2 on 1.08M
// tetrahedra, 0.4 of the two cores stayed idle). Here whichever band has the lighter share of
// the current batches does the decoding, which also balances the two.
void StreamingRayCaster::runBands(std::vector<std::unique_ptr<TileCaster>>& bands) {
  BatchRing ring(Cur->info().tets);
  ring.consumed.assign(bands.size(), 0);
  // The ring's slots, and the batch each band may be decoding.
  RingBytes = (BatchRing::kSlots + bands.size()) * ring.batch * sizeof(DecodedTet);
  // Decodes the next batch into `batch` (the ring's lock not held). False at the end.
  auto decode = [&](std::vector<DecodedTet>& batch) {
    // Decoded in place: a copy of each tetrahedron into the batch was 5% of a frame.
    batch.resize(ring.batch);
    size_t n = 0;
    while (n < ring.batch && Cur->next(batch[n].st)) fill(batch[n++]);
    batch.resize(n);
    const uint64_t ws = Cur->workingSetBytes();
    if (ws > StreamBytes) StreamBytes = ws;
    return !batch.empty();
  };
  auto cast = [&](size_t b) {
    std::vector<DecodedTet> fresh;
    fresh.reserve(ring.batch);
    uint64_t consumed = 0;
    std::unique_lock<std::mutex> lock(ring.m);
    while (!ring.stop) {
      // Decoding goes first while this band has few batches ahead of it: a band that waited
      // for a batch to be decoded would leave its core idle.
      if (ring.roomToDecode() && ring.produced - ring.consumed[b] < BatchRing::kAhead) {
        ring.decoding = true;
        lock.unlock();
        const bool more = decode(fresh);
        lock.lock();
        ring.decoding = false;
        if (more) ring.slot[ring.produced++ % BatchRing::kSlots].swap(fresh);
        else ring.done = true;
        ring.cv.notify_all();
      } else if (ring.consumed[b] < ring.produced) {
        const std::vector<DecodedTet>& batch = ring.slot[ring.consumed[b] % BatchRing::kSlots];
        lock.unlock();
        bool go = true;
        for (const DecodedTet& d : batch) {
          bands[b]->consume(d);
          if (b == 0 && !(go = reportProgress(++consumed))) break;
        }
        lock.lock();
        ++ring.consumed[b];
        if (!go) ring.stop = true;
        ring.cv.notify_all(); // a slot may be free, or the end reached
      } else if (ring.done && ring.consumed[b] == ring.produced) {
        break;
      } else {
        ring.cv.wait(lock); // another band decodes, or this one is a ring ahead
      }
    }
  };
  std::vector<std::thread> casters;
  for (size_t b = 1; b < bands.size(); ++b) casters.emplace_back(cast, b);
  cast(0);
  for (auto& th : casters) th.join();
}

/// One slab's bands into the image (and the segment image, row by row: the bands' rows
/// interleave), their counters added to `out`.
void StreamingRayCaster::gather(const std::vector<std::unique_ptr<TileCaster>>& bands, const LiveTally* tally,
                                int row0, int row1, Image& image, RenderCounters& out) {
  SegmentImage* seg = Opt.segments;
  uint32_t next = uint32_t(seg ? seg->entry.size() : 0);
  if (seg) {
    uint64_t n = next;
    for (const auto& b : bands) n += b->segmentCount();
    seg->entry.resize(size_t(n));
    seg->rgba.resize(size_t(n) * 4);
  }
  for (int j = row0; j < row1; ++j)
    for (const auto& b : bands)
      if (b->rows().local(j) >= 0) b->composeRow(j, image, seg, next);
  RenderCounters c;
  bool first = true;
  for (const auto& b : bands) {
    const RenderCounters& k = b->counters();
    c.tetsTouched += k.tetsTouched;
    c.tetsForced += k.tetsForced;
    // Peaks: held at once by all bands (LiveTally), at least any band's own.
    c.peakLiveTets = std::max(c.peakLiveTets, k.peakLiveTets);
    c.peakLiveFaces = std::max(c.peakLiveFaces, k.peakLiveFaces);
    c.peakRaysInFlight = std::max(c.peakRaysInFlight, k.peakRaysInFlight);
    c.peakBytes = std::max(c.peakBytes, k.peakBytes);
    c.segments += k.segments;
    c.pieces += k.pieces;
    c.raysDropped += k.raysDropped;
    c.raysSpawned += b->spawned();
    if (k.firstPartialSeconds > 0 && (first || k.firstPartialSeconds < c.firstPartialSeconds)) {
      c.firstPartialSeconds = k.firstPartialSeconds;
      first = false;
    }
  }
  if (tally) {
    c.peakLiveTets = std::max(c.peakLiveTets, tally->peak(0));
    c.peakLiveFaces = std::max(c.peakLiveFaces, tally->peak(1));
    c.peakRaysInFlight = std::max(c.peakRaysInFlight, tally->peak(2));
    c.peakBytes = std::max(c.peakBytes, tally->peak(3));
  }
  if (!Touched.empty()) {
    c.tetsTouched = 0;
    for (const auto& word : Touched) c.tetsTouched += uint64_t(__builtin_popcountll(word.load()));
  }
  c.tetsDecoded = Decoded;
  c.tetsSkipped = Decoded - c.tetsTouched;
  c.tetsFreedAtOnce = FreedAtOnce;
  c.tetsTransparent = Transparent;
  StreamBytes = std::max(StreamBytes.load(), Cur->peakWorkingSetBytes());
  c.peakBytes += StreamBytes.load() + RingBytes + Touched.size() * 8 + Limit.capacity() * 4;
  addSequential(c, out); // slabs follow one another
  if (Pass == 0) out.firstPartialSeconds = c.firstPartialSeconds;
}

Status StreamingRayCaster::run(Image& image, RenderCounters& counters) {
  Start = std::chrono::steady_clock::now();
  if (Cam.width <= 0 || Cam.height <= 0 || Cam.width > kMaxImageSide || Cam.height > kMaxImageSide)
    return {StatusCode::InvalidArgument,
            "image size must be between 1 and " + std::to_string(kMaxImageSide) + " pixels per side"};
  if (const Status camera = checkCamera(Cam); !camera) return camera;
  if (Tf.colorX.size() != Tf.colorRGB.size() || Tf.opacityX.size() != Tf.opacity.size() || !(Tf.unitDistance > 0))
    return {StatusCode::InvalidArgument, "invalid transfer function"};
  const size_t npix = size_t(Cam.width) * Cam.height;
  rayLengths(Cam, Limit);
  if (Opt.depthLimit.size() == npix)
    for (size_t p = 0; p < npix; ++p) Limit[p] = std::min(Limit[p], Opt.depthLimit[p]);
  image.width = Cam.width;
  image.height = Cam.height;
  image.rgba.assign(npix * 4, 0.f);
  if (SegmentImage* seg = Opt.segments) {
    seg->width = Cam.width;
    seg->height = Cam.height;
    seg->first.assign(npix + 1, 0);
    seg->entry.clear();
    seg->rgba.clear();
  }
  const int nthreads = Opt.threads >= 2 ? std::max(1, std::min({Opt.threads, 8, Cam.height})) : 1;
  // Slabs of rows, one pass over the stream each, when the walkers of the whole image would
  // need more than the budget (and the stream can be opened again).
  // The boundary is projected once when one pass will do (the crossings kept for it), and
  // counted only, then projected slab by slab, when the walkers would exceed the budget.
  const bool budget = Reopen && Opt.maxWalkerBytes > 0;
  Projection whole = projectBoundary(0, Cam.height, budget ? Opt.maxWalkerBytes / kBytesPerWalker : npix * 4);
  const std::vector<uint64_t> perRow = std::move(whole.perRow); // (the crossings only go on)
  uint64_t crossings = 0;
  for (uint64_t n : perRow) crossings += n;
  Passes = 1;
  if (budget)
    Passes = int(std::min<uint64_t>(uint64_t(Cam.height),
                                    (crossings * kBytesPerWalker + Opt.maxWalkerBytes - 1) / Opt.maxWalkerBytes));
  Passes = std::max(1, Passes);
  if (Passes > 1 || !whole.complete) whole.parts.clear(); // (their pages go back at once)
  const std::vector<int> slabs = splitRows(perRow, 0, Cam.height, Passes);
  RenderCounters total;
  for (Pass = 0; Pass < Passes && !Cancelled; ++Pass) {
    if (Pass > 0) {
      // The previous pass's stream first: its tables go back to the system before the next
      // one's are built (the last pass's stream is the caller's to free).
      Owned.reset();
      releaseFreedMemory();
      const Status s = Reopen(Owned);
      if (!s) return s;
      Cur = Owned.get();
      Decoded = FreedAtOnce = Transparent = 0;
    }
    const int row0 = slabs[size_t(Pass)], row1 = slabs[size_t(Pass) + 1];
    Projection slab = whole.parts.empty() ? projectBoundary(row0, row1, kNoCap) : std::move(whole);
    const Status s = runSlab(row0, row1, slab, nthreads, image, total);
    if (!s) return s;
  }
  if (SegmentImage* seg = Opt.segments) seg->first[npix] = uint32_t(seg->entry.size());
  total.totalSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - Start).count();
  counters = total;
  return Status::ok();
}

/// Rows [row0, row1) in one pass over the stream: one band per thread.
Status StreamingRayCaster::runSlab(int row0, int row1, Projection& projection, int nthreads, Image& image,
                                   RenderCounters& total) {
  PageArray<Crossing> crossings;
  std::vector<size_t> rowStart;
  sortCrossings(projection, row0, row1, crossings, rowStart);
  // One band per thread, each in blocks of rows spread over the slab (about eight per band on
  // large images). A tetrahedron straddling two blocks is admitted by both bands, so blocks
  // are at least 64 rows, and small images are cut in one block per band.
  const int rows = row1 - row0;
  int nbands = std::max(1, std::min(nthreads, rows));
  const int block = std::max(rows / (8 * nbands), std::min(64, (rows + nbands - 1) / nbands));
  nbands = std::min(nbands, (rows + block - 1) / block); // no band without rows
  Touched.clear();
  if (nbands > 1) Touched = std::vector<std::atomic<uint64_t>>(size_t(Cur->info().tets / 64 + 1));
  const LinearTransferFunction linear(Tf);
  LiveTally tally{size_t(nbands)};
  const double minLimit = Limit.empty() ? 0.0 : double(*std::min_element(Limit.begin(), Limit.end()));
  const CastContext ctx{View, Tf, linear, Opt, Scalar.cellData,
                        Opt.sampleDistance > 0 ? Opt.sampleDistance : Tf.unitDistance / 4, Limit, minLimit,
                        Cur->boundaryFaces(), Touched.empty() ? nullptr : Touched.data(), nbands > 1 ? &tally : nullptr};
  std::vector<std::unique_ptr<TileCaster>> bands;
  for (int b = 0; b < nbands; ++b) {
    bands.emplace_back(new TileCaster(ctx, BandRows(Cam.height, row0, row1, block, nbands, b), size_t(b)));
    bands.back()->start = Start;
  }
  // Setting up and finishing a band touch only its own buffers: each on a thread of its own.
  inParallel(nbands, [&](int b) { bands[size_t(b)]->setup(crossings.data(), rowStart, row0); });
  crossings.release(); // the bands hold their walkers now
  if (nbands > 1) runBands(bands);
  else runSerial(*bands[0]);
  if (!Cur->status()) return Cur->status();
  inParallel(nbands, [&](int b) { bands[size_t(b)]->finish(); });
  gather(bands, ctx.tally, row0, row1, image, total);
  return Status::ok();
}

void addSequential(const RenderCounters& c, RenderCounters& t) {
  t.tetsDecoded += c.tetsDecoded;
  t.tetsTouched += c.tetsTouched;
  t.tetsSkipped += c.tetsSkipped;
  t.tetsFreedAtOnce += c.tetsFreedAtOnce;
  t.tetsForced += c.tetsForced;
  t.tetsTransparent += c.tetsTransparent;
  t.peakLiveTets = std::max(t.peakLiveTets, c.peakLiveTets);
  t.peakLiveFaces = std::max(t.peakLiveFaces, c.peakLiveFaces);
  t.peakRaysInFlight = std::max(t.peakRaysInFlight, c.peakRaysInFlight);
  t.peakBytes = std::max(t.peakBytes, c.peakBytes);
  t.segments += c.segments;
  t.pieces += c.pieces;
  t.raysDropped += c.raysDropped;
  t.raysSpawned += c.raysSpawned;
}

Status renderStream(TetStream& stream, const ScalarSelection& scalar, const Camera& camera,
                    const TransferFunction& tf, const RenderOptions& options, Image& image, RenderCounters* counters) {
  return renderStream(stream, nullptr, scalar, camera, tf, options, image, counters);
}

Status renderStream(TetStream& stream, const StreamReopener& reopen, const ScalarSelection& scalar, const Camera& camera,
                    const TransferFunction& tf, const RenderOptions& options, Image& image, RenderCounters* counters) {
  StreamingRayCaster caster(stream, scalar, camera, tf, options);
  caster.setReopen(reopen);
  RenderCounters c;
  Status s = caster.run(image, c);
  if (counters) *counters = c;
  return s;
}

} // namespace gatun
