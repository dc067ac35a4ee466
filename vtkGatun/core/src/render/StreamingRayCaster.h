// The streaming ray caster: decodes the tetrahedra on one thread, classifies each once against
// the view, and hands them in decode order to one TileCaster per band of image rows, each band
// on its own core. Traversal lives in TileCaster.h; optics in Optics.h; the predicate in
// CameraSpace.h.
#pragma once
#include "CameraSpace.h"
#include "TileCaster.h"
#include "gatun/Render.h"

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <vector>

namespace gatun {

class StreamingRayCaster {
public:
  StreamingRayCaster(TetStream& stream, const ScalarSelection& scalar, const Camera& camera,
                     const TransferFunction& tf, const RenderOptions& options);
  ~StreamingRayCaster();
  Status run(Image& image, RenderCounters& counters);

private:
  // setup
  std::vector<Crossing> projectBoundary() const;
  void addBoundaryCrossings(uint32_t face, std::vector<Crossing>& out) const;
  std::vector<int> bandRows(const std::vector<Crossing>& crossings, int bands) const;
  // decoding side, per tetrahedron
  void fill(DecodedTet& d);
  void classify(const double (*c)[3], uint8_t& plus, uint8_t& minus) const;
  bool reachesNoPixel(const uint32_t v[4], const double (*c)[3], bool bounded, const double box[4]) const;
  double scalarOf(uint32_t v) const;
  // casting
  bool reportProgress(uint64_t consumed); // false: cancelled
  void runSerial(TileCaster& band);
  void runBands(std::vector<std::unique_ptr<TileCaster>>& bands, int threads);
  void gather(const std::vector<std::unique_ptr<TileCaster>>& bands, Image& image, RenderCounters& counters);

  TetStream& Stream;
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
