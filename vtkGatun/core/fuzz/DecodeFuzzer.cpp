// libFuzzer target: the whole decoder on arbitrary bytes, and the ray caster on whatever decodes.
// Checksums are skipped so mutations reach the section decoders instead of dying at the first
// CRC. Any crash, leak, hang or sanitizer report is a bug; a clean error is the expected outcome
// for nearly every input.
#include "gatun/Gatun.h"
#include "gatun/PieceRender.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace {

/// Bounds of float32 / float64 points, per axis over its finite coordinates (false for other
/// types, or when an axis has none: it keeps what lo and hi held).
bool finiteBounds(const gatun::Mesh& m, double lo[3], double hi[3]) {
  const bool f32 = m.points.type == gatun::ScalarType::Float32, f64 = m.points.type == gatun::ScalarType::Float64;
  if ((!f32 && !f64) || m.points.components != 3) return false;
  bool seen[3] = {false, false, false}; // per axis: a finite coordinate
  for (uint64_t p = 0; p < m.pointCount(); ++p)
    for (int k = 0; k < 3; ++k) {
      const double v = f32 ? double(m.points.data<float>()[3 * p + k]) : m.points.data<double>()[3 * p + k];
      if (!std::isfinite(v)) continue;
      lo[k] = seen[k] ? std::min(lo[k], v) : v;
      hi[k] = seen[k] ? std::max(hi[k], v) : v;
      seen[k] = true;
    }
  return seen[0] && seen[1] && seen[2];
}

/// The decoded mesh, re-encoded (a valid file) with one made-up point scalar, rendered small in
/// both projections with two casting threads: degenerate, inverted, NaN and huge coordinates
/// reach the caster. It must finish with an image or a clean error.
void renderDecoded(gatun::Mesh mesh) {
  if (mesh.tetCount() == 0 || mesh.tetCount() > 20000) return; // keep every input fast
  mesh.pointData = gatun::AttributeSet{};
  mesh.cellData = gatun::AttributeSet{};
  mesh.fieldData.clear();
  gatun::DataArray s;
  s.name = "s";
  s.type = gatun::ScalarType::Float64;
  s.bytes.resize(size_t(mesh.pointCount()) * sizeof(double));
  for (uint64_t p = 0; p < mesh.pointCount(); ++p) {
    const double v = double(p % 7) / 6.0;
    std::memcpy(&s.bytes[size_t(p) * sizeof(double)], &v, sizeof v);
  }
  mesh.pointData.arrays.push_back(s);
  gatun::EncoderOptions eo;
  eo.keepOriginalOrder = false;
  eo.tryGenericCompressors = false;
  eo.threads = 1;
  std::vector<uint8_t> bytes;
  if (!gatun::encode(mesh, eo, bytes).isOk()) return;
  double lo[3] = {-1, -1, -1}, hi[3] = {1, 1, 1};
  finiteBounds(mesh, lo, hi);
  gatun::TransferFunction tf;
  tf.colorX = {0, 1};
  tf.colorRGB = {{1, 0, 0}, {0, 0, 1}};
  tf.opacityX = {0, 0.3, 0.5, 1};
  tf.opacity = {0.8, 0, 0, 1}; // a transparent band: runs end and restart
  double c[3], r = 0;
  for (int k = 0; k < 3; ++k) {
    c[k] = 0.5 * (lo[k] + hi[k]);
    r = std::max(r, hi[k] - lo[k]);
  }
  if (!(r > 0) || !std::isfinite(r)) r = 1;
  tf.unitDistance = r / 10;
  gatun::StreamOptions so;
  so.pointArrays = {"s"};
  for (bool parallel : {false, true}) {
    gatun::Camera cam;
    const double dir[3] = {0.48, 0.6, 0.64};
    for (int k = 0; k < 3; ++k) {
      cam.focalPoint[k] = c[k];
      cam.position[k] = c[k] + 2.5 * r * dir[k];
    }
    cam.viewUp[0] = 0, cam.viewUp[1] = 0, cam.viewUp[2] = 1;
    cam.parallel = parallel;
    cam.parallelScale = r;
    cam.nearClip = 1e-3 * r;
    cam.farClip = 10 * r;
    cam.width = 17;
    cam.height = 13;
    gatun::FileRenderOptions fo;
    fo.render.threads = 2;
    gatun::Image image;
    gatun::FileRenderCounters counters;
    if (gatun::renderFile(bytes.data(), bytes.size(), so, gatun::ScalarSelection{}, cam, tf, fo, image, &counters).isOk()) {
      if (image.rgba.size() != size_t(cam.width) * cam.height * 4) __builtin_trap();
      for (float v : image.rgba)
        if (!std::isfinite(v)) __builtin_trap(); // never NaN or Inf, whatever the mesh
    }
  }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  gatun::Mesh mesh;
  gatun::DecoderOptions options;
  options.verifyChecksums = false;
  gatun::Status s = gatun::decode(data, size, mesh, options);
  if (s.isOk()) {
    // A successful decode must be self-consistent.
    for (uint32_t v : mesh.tets)
      if (v >= mesh.pointCount()) __builtin_trap();
    renderDecoded(std::move(mesh));
  }
  gatun::FileInfo info;
  (void)gatun::readInfo(data, size, info);
  // A share of a multi-piece file (the path a parallel reader takes).
  gatun::Mesh part;
  (void)gatun::decodePieces(data, size, {1}, part, options);
  return 0;
}
