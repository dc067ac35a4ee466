// The streaming ray caster: decodes the tetrahedra in batches, classifies each once against
// the view, and hands them in decode order to one TileCaster per band of image rows, each band
// on its own core (a band with no batch left decodes the next). When the rays of the whole image would need more than
// RenderOptions::maxWalkerBytes (and the stream can be reopened), the image is rendered in
// slabs of rows, one pass over the stream each. Traversal lives in TileCaster.h; optics in
// Optics.h; the predicate in CameraSpace.h; the large buffers in PageArray.h.
#pragma once
#include "CameraSpace.h"
#include "TileCaster.h"
#include "gatun/Render.h"

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace gatun {

/// Opens the same stream again from its start (for rendering in several passes).
using StreamReopener = std::function<Status(std::unique_ptr<TetStream>& stream)>;

/// renderStream() that may render the image in slabs of rows, one pass over the stream each,
/// to keep the walkers within RenderOptions::maxWalkerBytes (null reopen: one pass).
Status renderStream(TetStream& stream, const StreamReopener& reopen, const ScalarSelection& scalar,
                    const Camera& camera, const TransferFunction& tf, const RenderOptions& options, Image& image,
                    RenderCounters* counters);

/// Gives the heap's free pages back to the system (glibc: they would stay in whichever thread's
/// arena freed them); called between slabs and between pieces, once a stream is freed.
void releaseFreedMemory();

/// Counters of renders that followed one another (slabs, pieces): counts add up, peaks are the
/// largest (times are the caller's).
void addSequential(const RenderCounters& part, RenderCounters& total);

class StreamingRayCaster {
public:
  StreamingRayCaster(TetStream& stream, const ScalarSelection& scalar, const Camera& camera,
                     const TransferFunction& tf, const RenderOptions& options);
  ~StreamingRayCaster();
  void setReopen(const StreamReopener& reopen) { Reopen = reopen; }
  Status run(Image& image, RenderCounters& counters);

private:
  // setup
  template <typename Visit> void forEachCrossing(uint32_t face, int row0, int row1, Visit&& visit) const;
  template <typename Work> void inParallel(int parts, Work&& work) const;
  struct Projection {
    std::vector<std::unique_ptr<PageArray<Crossing>>> parts; // one per thread
    std::vector<uint64_t> perRow;                            // crossings per image row
    bool complete = false;                                   // every crossing is in the parts
  };
  Projection projectBoundary(int row0, int row1, size_t room) const;
  void sortCrossings(Projection& projection, int row0, int row1, PageArray<Crossing>& crossings,
                     std::vector<size_t>& rowStart) const;
  static std::vector<int> splitRows(const std::vector<uint64_t>& perRow, int row0, int row1, int parts);
  Status runSlab(int row0, int row1, Projection& projection, int nthreads, Image& image, RenderCounters& total);

  // decoding side, per tetrahedron
  void fill(DecodedTet& d);
  void classify(const double (*c)[3], uint8_t& plus, uint8_t& minus, bool& flat) const;
  bool reachesNoPixel(const uint32_t v[4], const double (*c)[3], bool bounded, const double box[4]) const;
  double scalarOf(uint32_t v) const;
  // casting
  bool reportProgress(uint64_t consumed); // false: cancelled
  void runSerial(TileCaster& band);
  void runBands(std::vector<std::unique_ptr<TileCaster>>& bands);
  void gather(const std::vector<std::unique_ptr<TileCaster>>& bands, const LiveTally* tally, int row0, int row1,
              Image& image, RenderCounters& counters);

  TetStream* Cur;                      // the stream of this pass
  std::unique_ptr<TetStream> Owned;    // reopened for passes after the first
  StreamReopener Reopen;
  int Pass = 0, Passes = 1;
  ScalarSelection Scalar;
  Camera Cam;
  const TransferFunction& Tf;
  const RenderOptions& Opt;
  ViewFrame View;
  std::vector<float> Limit;            // per pixel ray length (far plane or opaque depth)
  std::vector<std::atomic<uint64_t>> Touched; // one bit per tetrahedron, with several bands
  uint64_t Decoded = 0, FreedAtOnce = 0, Transparent = 0; // decoding side
  uint64_t RingBytes = 0;
  std::chrono::steady_clock::time_point Start;
  bool Cancelled = false;
  std::atomic<uint64_t> StreamBytes{0}; // the stream's working set, as reported by the decoding side
};

} // namespace gatun
