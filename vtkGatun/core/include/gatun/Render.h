// Gatun core: the on-the-fly object-space ray caster of Section 4 (public API, no VTK types).
// Tetrahedra are taken from a TetStream as they decode; rays are attached to faces, advanced
// tetrahedron by tetrahedron, and every tetrahedron and face is freed as soon as it is done.
#pragma once
#include "gatun/Status.h"
#include "gatun/TetStream.h"

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

namespace gatun {

/// A pinhole or parallel camera, VTK conventions: pixel (i, j) has its centre at (i + 0.5, j + 0.5),
/// j = 0 is the bottom row; viewAngle is the full vertical angle in degrees (perspective);
/// parallelScale is half the viewport height in world units (parallel). Rays start at the near
/// plane and end at the far plane (distances along the view direction from the position).
/// windowCenter is vtkCamera's: the image is the window of the view shifted by it, in units of
/// half the window (x right, y up): pixel (i, j)'s normalized coordinates are
/// (2 (i + 0.5) / width - 1 + windowCenter[0], 2 (j + 0.5) / height - 1 + windowCenter[1]).
/// VTK renders an image larger than the window in tiles this way (ParaView's screenshots).
struct Camera {
  double position[3] = {0, 0, 1};
  double focalPoint[3] = {0, 0, 0};
  double viewUp[3] = {0, 1, 0};
  bool parallel = false;
  double viewAngle = 30.0;
  double parallelScale = 1.0;
  double nearClip = 1e-3, farClip = 1e3;
  int width = 256, height = 256;
  double windowCenter[2] = {0, 0};
};

/// A ray through a pixel centre: origin on the near plane, unit direction, and the parameter
/// range [tNear, tFar] in world distance along `direction` from `origin`... see rayForPixel().
struct Ray {
  double origin[3];
  double direction[3]; // unit length
  double tMax;         // distance from origin to the far plane along the ray
};
Ray rayForPixel(const Camera& c, int i, int j);
/// rayForPixel() for many pixels of one camera: the camera's frame (and, in perspective, a
/// tan()) built once, not once per pixel; the same rays bit for bit. Keeps a copy of the camera.
class PixelRays {
public:
  explicit PixelRays(const Camera& c);
  Ray operator()(int i, int j) const;
  /// operator()(i, j).tMax alone.
  double length(int i, int j) const;

private:
  /// The perspective direction through pixel (i, j) before normalization; returns its length.
  double direction(int i, int j, double d[3]) const;
  double X(int i) const { return 2.0 * (i + 0.5) / Cam.width - 1.0 + Cam.windowCenter[0]; }
  double Y(int j) const { return 2.0 * (j + 0.5) / Cam.height - 1.0 + Cam.windowCenter[1]; }
  Camera Cam;
  double F[3], R[3], U[3]; // view direction, right, up (orthonormal)
  double Aspect, Tan = 0;  // width / height; tan(half the view angle) in perspective
};
/// InvalidArgument, saying why, for a camera no image can be made with: a value not finite,
/// the position on the focal point, a view-up along the view direction, a view angle outside
/// (0, 180) degrees, a parallel scale not positive, or clipping planes not 0 <= near < far
/// (near > 0 in perspective). The engine refuses such cameras (renderStream, renderFile).
Status checkCamera(const Camera& c);

/// Piecewise-linear transfer functions of the scalar, clamped to the end values outside their
/// nodes (vtkColorTransferFunction in RGB space, vtkPiecewiseFunction), and VTK's unstructured
/// optical model: attenuation per world unit = opacity / unitDistance; emission = RGB x attenuation.
struct TransferFunction {
  std::vector<double> colorX;                  // increasing
  std::vector<std::array<double, 3>> colorRGB; // one per colorX
  std::vector<double> opacityX;                // increasing
  std::vector<double> opacity;                 // one per opacityX
  double unitDistance = 1.0;
  std::array<double, 3> color(double s) const;
  double opacityAt(double s) const;
  /// True when the opacity is 0 everywhere on [lo, hi] (piecewise linear: at both ends and at
  /// every node between); false for NaN.
  bool transparentOver(double lo, double hi) const;
};

/// Indices of the fewest of the samples (x[i], y[i * channels .. + channels)), x increasing,
/// whose piecewise-linear interpolant is within `tolerance` of every sample in every channel,
/// found greedily from the first; the first and the last are always kept. For transfer
/// functions that VTK evaluates non-linearly between nodes (HSV, Lab or diverging colour,
/// midpoints, sharpness): sampled densely, then thinned, since the exact integrator splits
/// every ray piece at every node it crosses.
std::vector<size_t> thinSamples(const std::vector<double>& x, const std::vector<double>& y, int channels,
                                double tolerance);

enum class Integrator : uint8_t {
  Exact = 0,  // exact integral of a linear scalar through each piece, split at every colour and
              // opacity node, with a cancellation-free closed form (default)
  Sampled = 1 // the paper's unit-distance sampling at RenderOptions::sampleDistance
};

/// Which values are the scalar: a point array or a cell array of the stream, one component or
/// the magnitude (component = -1).
struct ScalarSelection {
  bool cellData = false;
  size_t which = 0;   // index into StreamOptions::pointArrays / cellArrays
  int component = 0;  // -1: magnitude
};

/// The colour of every ray segment of a render, kept apart (RenderOptions::segments): for pixel
/// p the segments [first[p], first[p + 1]) front to back, each with the ray parameter where it
/// enters the mesh (distance from the ray's origin) and its premultiplied RGBA. Renders of
/// disjoint parts of one mesh (the pieces of a file) merge exactly by sorting the segments of
/// each pixel by entry: whatever the shape of the cuts between the parts.
struct SegmentImage {
  int width = 0, height = 0;
  std::vector<uint32_t> first; // width * height + 1
  std::vector<double> entry;   // one per segment
  std::vector<float> rgba;     // four per segment
};

struct RenderOptions {
  Integrator integrator = Integrator::Exact;
  double sampleDistance = 0; // Sampled: world units (0 = unitDistance / 4)
  /// 1: everything on the calling thread. N >= 2: the image is cast in N bands of rows with
  /// about as many ray segments each, every band on its own thread (the first on the calling
  /// thread, which also calls `progress`), all from the same decoded tetrahedra; a band that
  /// runs out of them decodes (and classifies against the view) the next batch. At most 8.
  int threads = 2;
  /// Per-pixel limit (world distance along the ray from its origin) from opaque geometry
  /// already drawn; empty = none. Row-major, width x height.
  std::vector<float> depthLimit;
  /// Called now and then with the fraction of tetrahedra decoded and the image so far; return
  /// false to stop early (the image then holds what was composited).
  std::function<bool(double)> progress;
  /// Also fill this with the per-segment colours (nullptr: only the composited image).
  SegmentImage* segments = nullptr;
  /// Upper bound on the memory of the rays in flight (48 bytes per ray end, all of an image's
  /// set up before the first tetrahedron): when the image needs more, renderFile renders it in
  /// slabs of rows, one pass over the file each, so the engine's memory stops growing with the
  /// image. 0: no bound. renderStream (one stream, read once) always renders in one pass.
  uint64_t maxWalkerBytes = uint64_t(64) << 20;
};

/// What a render did. Tetrahedra "touched" had at least one ray walked through them; "skipped"
/// none (no pixel ray crosses them, or they are transparent);
/// of those, "freed at once" cost only their classification: proven unreachable (outside the
/// view or between pixel centres), transparent, or without volume (cast as transparent ones).
/// touched + skipped = decoded. "forced" were processed at the end without being ready
/// (visibility cycles, degenerate cases).
/// "transparent" tetrahedra have zero opacity over their whole scalar range: like unreachable
/// ones they are never kept; a ray's visible run ends on their faces and a new one starts past
/// them ("raysSpawned": walkers started on faces shared with a transparent tetrahedron).
/// Peaks with several bands: what all of them held at once (a tetrahedron in two bands counts
/// twice), sampled every 1024 tetrahedra, and at least any band's own exact peak.
struct RenderCounters {
  uint64_t tetsDecoded = 0, tetsTouched = 0, tetsSkipped = 0, tetsFreedAtOnce = 0, tetsForced = 0;
  uint64_t tetsTransparent = 0;
  uint64_t peakLiveTets = 0, peakLiveFaces = 0, peakRaysInFlight = 0, peakBytes = 0;
  uint64_t segments = 0, pieces = 0;
  uint64_t raysSpawned = 0;
  uint64_t raysDropped = 0; // walkers that could not be continued (must be 0; tested)
  double firstPartialSeconds = 0, totalSeconds = 0;
};

/// A colour channel in [0, 1] as 8 bits, rounded to nearest (VTK's mappers truncate); NaN and
/// negatives give 0. What the mapper draws, `gatun render` writes and the benchmarks compare.
inline uint8_t toByte(double v) {
  if (!(v > 0)) return 0;
  if (v >= 1) return 255;
  return static_cast<uint8_t>(v * 255.0 + 0.5);
}

/// Premultiplied RGBA, row-major from the bottom row, composited front to back over nothing.
struct Image {
  int width = 0, height = 0;
  std::vector<float> rgba;
};

/// Renders the stream (opened with the arrays the selection refers to; with
/// StreamOptions::vertexOrder false it decodes less and renders the same). The stream is consumed.
Status renderStream(TetStream& stream, const ScalarSelection& scalar, const Camera& camera,
                    const TransferFunction& tf, const RenderOptions& options, Image& image,
                    RenderCounters* counters = nullptr);

} // namespace gatun
