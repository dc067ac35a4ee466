// Whole-file rendering over pieces (gatun/PieceRender.h).
#include "gatun/PieceRender.h"

#include "PiecedFile.h"
#include "StreamingRayCaster.h"
#include "VectorMath.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

namespace gatun {
namespace {

/// The camera's frame: view direction f, right r and up u (orthonormal, as rayForPixel).
void cameraFrame(const Camera& c, double f[3], double r[3], double u[3]) {
  for (int k = 0; k < 3; ++k) f[k] = c.focalPoint[k] - c.position[k];
  normalize(f);
  cross(f, c.viewUp, r);
  normalize(r);
  cross(r, f, u);
}

/// Composites the segments of every piece rendered, pixel by pixel in order of their entry
/// along the ray: exact whatever the shape of the cuts between pieces (a ray may go from one
/// piece to another and back), because the pieces' segments are disjoint parts of the ray.
void compositeSegments(const std::vector<SegmentImage>& pieces, Image& image) {
  struct Sample {
    double entry;
    const float* rgba;
  };
  std::vector<Sample> samples;
  const size_t npix = size_t(image.width) * size_t(image.height);
  for (size_t p = 0; p < npix; ++p) {
    samples.clear();
    for (const SegmentImage& s : pieces)
      if (s.first.size() == npix + 1)
        for (uint32_t k = s.first[p]; k < s.first[p + 1]; ++k) samples.push_back({s.entry[k], &s.rgba[4 * size_t(k)]});
    std::sort(samples.begin(), samples.end(), [](const Sample& a, const Sample& b) { return a.entry < b.entry; });
    double acc[4] = {0, 0, 0, 0};
    for (const Sample& x : samples) {
      const double t = 1.0 - acc[3];
      for (int c = 0; c < 4; ++c) acc[c] += t * x.rgba[c];
    }
    for (int c = 0; c < 4; ++c) image.rgba[4 * p + c] = float(acc[c]);
  }
}

} // namespace

Status scalarRange(const uint8_t* data, size_t size, const StreamOptions& arrays, bool cellData,
                   const std::vector<uint32_t>& pieces, double range[2], bool& found) {
  FileInfo info;
  std::vector<PieceStreamView> streams;
  Status st = openPieceStreams(data, size, info, streams);
  if (!st) return st;
  std::vector<uint32_t> list = pieces;
  if (list.empty())
    for (uint32_t p = 0; p < streams.size(); ++p) list.push_back(p);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  auto add = [&](double v) {
    if (v == v) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  };
  for (uint32_t p : list) {
    if (p >= streams.size()) return {StatusCode::InvalidArgument, "there is no piece " + std::to_string(p)};
    TetStream stream;
    StreamOptions values = arrays;
    values.vertexOrder = false; // the values only
    st = stream.open(streams[p].data, streams[p].size, values);
    if (!st) return st;
    StreamTet tet;
    while (stream.next(tet)) {
      if (cellData) add(stream.cellValue(0, 0));
      else
        for (uint32_t v : tet.v) add(stream.pointValue(0, v, 0));
    }
    if (!stream.status()) return stream.status();
  }
  found = lo <= hi;
  if (found) {
    range[0] = lo;
    range[1] = hi;
  }
  return Status::ok();
}

bool boxMayBeVisible(const Camera& c, const double b[6]) {
  double f[3], r[3], u[3];
  cameraFrame(c, f, r, u);
  const double aspect = double(c.width) / double(c.height);
  // One pixel of margin on each side: rays go through pixel centres inside the image.
  const double marginX = 1.0 + 2.0 / c.width, marginY = 1.0 + 2.0 / c.height;
  const double t = c.parallel ? 0.0 : std::tan(0.5 * c.viewAngle * M_PI / 180.0);
  // For each frustum plane, is every corner outside it?
  bool out[6] = {true, true, true, true, true, true};
  for (int corner = 0; corner < 8; ++corner) {
    const double p[3] = {b[corner & 1], b[2 + ((corner >> 1) & 1)], b[4 + ((corner >> 2) & 1)]};
    const double q[3] = {p[0] - c.position[0], p[1] - c.position[1], p[2] - c.position[2]};
    const double x = dot(q, r), y = dot(q, u), z = dot(q, f);
    const double h = c.parallel ? c.parallelScale : z * t, w = h * aspect; // half the window
    // The window, shifted by its centre: [(cx - 1) w, (cx + 1) w] across, the margin outside it.
    const double x0 = (c.windowCenter[0] - marginX) * w, x1 = (c.windowCenter[0] + marginX) * w;
    const double y0 = (c.windowCenter[1] - marginY) * h, y1 = (c.windowCenter[1] + marginY) * h;
    out[0] = out[0] && z < c.nearClip;
    out[1] = out[1] && z > c.farClip;
    out[2] = out[2] && x < x0;
    out[3] = out[3] && x > x1;
    out[4] = out[4] && y < y0;
    out[5] = out[5] && y > y1;
  }
  return !std::any_of(out, out + 6, [](bool o) { return o; });
}

Status renderFile(const uint8_t* data, size_t size, const StreamOptions& arrays, const ScalarSelection& scalar,
                  const Camera& camera, const TransferFunction& tf, const FileRenderOptions& options, Image& image,
                  FileRenderCounters* counters) {
  const auto t0 = std::chrono::steady_clock::now();
  Status st = checkCamera(camera); // (before culling, which might leave no piece to refuse it)
  if (!st) return st;
  FileInfo info; // the piece table only
  std::vector<PieceStreamView> streams;
  st = openPieceStreams(data, size, info, streams);
  if (!st) return st;
  double f[3], r[3], u[3];
  cameraFrame(camera, f, r, u);
  std::vector<uint32_t> order = visibilityOrder(info, camera.position, f, camera.parallel);
  for (uint32_t p : options.pieces)
    if (p >= info.pieceCount())
      return {StatusCode::InvalidArgument, "there is no piece " + std::to_string(p) + " (the file has " +
                                               std::to_string(info.pieceCount()) + ")"};
  if (!options.pieces.empty()) // keep the visibility order, drop the pieces not asked for
    order.erase(std::remove_if(order.begin(), order.end(),
                               [&](uint32_t p) {
                                 return std::find(options.pieces.begin(), options.pieces.end(), p) == options.pieces.end();
                               }),
                order.end());
  // The caster needs the tetrahedra's shape only, not their vertices' original order.
  StreamOptions shape = arrays;
  shape.vertexOrder = false;
  // The slabs of a frame too large for one pass open a piece's stream once each: without the
  // caller's cache (which keeps them from frame to frame), one for the piece, so that only the
  // first pass decompresses its whole sections.
  SectionCache pieceSections;
  if (!shape.sections) shape.sections = &pieceSections;
  FileRenderCounters total;
  total.pieces = uint32_t(order.size());
  image.width = camera.width;
  image.height = camera.height;
  image.rgba.assign(size_t(camera.width) * camera.height * 4, 0.0f);
  std::vector<SegmentImage> segments; // of the pieces rendered, merged at the end
  segments.reserve(order.size());
  for (size_t i = 0; i < order.size(); ++i) {
    const uint32_t p = order[i];
    if (options.cullPieces && !info.pieces.empty() && !boxMayBeVisible(camera, info.pieces[p].bounds)) {
      ++total.piecesCulled;
      continue;
    }
    std::unique_ptr<TetStream> stream(new TetStream);
    st = stream->open(streams[p].data, streams[p].size, shape);
    RenderOptions ro = options.render;
    bool stopped = false;
    if (options.render.progress) // this piece's share of the whole; a "stop" ends the file too
      ro.progress = [&, i](double fraction) {
        stopped = stopped || !options.render.progress((double(i) + fraction) / double(order.size()));
        return !stopped;
      };
    Image piece;
    RenderCounters c;
    ro.segments = nullptr;
    if (order.size() > 1) { // one piece: its image is the file's, as renderStream makes it
      segments.emplace_back();
      ro.segments = &segments.back();
    }
    const StreamReopener reopen = [&](std::unique_ptr<TetStream>& again) {
      again.reset(new TetStream);
      return again->open(streams[p].data, streams[p].size, shape);
    };
    if (st) st = renderStream(*stream, reopen, scalar, camera, tf, ro, piece, &c);
    stream.reset(); // the decoder's tables, before the next piece's
    pieceSections.clear();
    // Their pages go back to the system only when another piece follows: after the last one
    // the heap keeps them for the next frame, which would fault them in again (0.1 s of a 1.4 s
    // frame at 512^2 on 1.08M tetrahedra; the resident set stays flat over frames).
    if (i + 1 < order.size()) releaseFreedMemory();
    if (!st) return info.pieces.empty() ? st : pieceError(p, st);
    if (total.piecesRendered == 0) total.total.firstPartialSeconds = c.firstPartialSeconds;
    ++total.piecesRendered;
    addSequential(c, total.total);
    if (order.size() == 1) image = std::move(piece);
    if (stopped) break;
  }
  if (order.size() > 1) compositeSegments(segments, image);
  total.total.totalSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (counters) *counters = total;
  return Status::ok();
}

} // namespace gatun
