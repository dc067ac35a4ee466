// libFuzzer target: the streaming ray caster against the float64 reference renderer (the tests'
// oracle, test/ReferenceRenderer.h) on scenes made from the input. The unit tests fix their
// hard cases by hand; here the input chooses the mesh, a lattice (uneven spacing, thin slabs and
// needles, holes: non-convex meshes, several segments per ray; points jittered; zero-volume
// tetrahedra; cracks) or one of TetGen's meshes of two non-convex shapes (when tetgen is
// installed), maybe with inverted tetrahedra, maybe at an offset of 1e6 or 1e9, the point or
// cell scalar, transfer functions whose opacity nodes are not colour nodes, the camera
// (parallel or perspective, anywhere: outside, inside, near plane cutting the mesh or lying on
// one of its planes, a lattice's or the bounding box's, along an axis or not), maybe an
// opaque depth per pixel, maybe the sampled integrator, maybe a file of several pieces, and
// maybe a walker budget that renders the image in slabs of rows. The engine must stream the
// file to an image within 1/255 of the reference's envelope (which holds both answers at a
// silhouette), finite, with no ray dropped.
// In its first hours it found two ways walkers were dropped (RenderTest TransparentRegions*),
// a scalar an ulp off on a colour step (ConstantFieldOnAColourStep) and an eye moved too far
// at an offset of 1e9 (LargeOffsetGrazingPixel); later, walkers dropped at cracks in the boundary
// (CracksInTheBoundary), next to zero-volume tetrahedra (ZeroVolumeNextToTransparent,
// NothingSpawnedOnASegmentLeftOut), cameras no image can be made with
// (DegenerateCamerasAreRefused), and its own oracle's rays rounded at 1e9
// (ReferenceScene::localCamera); given views along an axis and near planes on the lattice's
// planes, a sample at t = 0 taken or not by an ulp (SampledNearPlaneOnAFace).
// GATUN_FUZZ_VERBOSE=1 prints a scene, for a test of a finding.
#include "../test/ImageCompare.h"
#include "../test/ReferenceRenderer.h"
#include "../test/RenderMeshes.h"
#include "../test/TetGenShapes.h"
#include "gatun/Gatun.h"

#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

using namespace gatun;
using namespace gatun::testing;

/// cells + 1 increasing coordinates from 0, each step in [0.25, 1], or maybe one of them from
/// 1e-6 to 1e-3 (thin slabs, and needles where two axes have one; thinner ones could fall
/// under the reference's zero-volume threshold, 1e-13 of the longest edge cubed).
std::vector<double> axis(FuzzedDataProvider& in) {
  const int cells = in.ConsumeIntegralInRange<int>(1, 4);
  const int thin = in.ConsumeIntegralInRange<int>(0, 3) == 0 ? in.ConsumeIntegralInRange<int>(0, cells - 1) : -1;
  std::vector<double> x{0.0};
  for (int c = 0; c < cells; ++c)
    x.push_back(x.back() + (c == thin ? std::pow(10.0, -6 + 3 * in.ConsumeProbability<double>())
                                      : 0.25 + 0.75 * in.ConsumeProbability<double>()));
  return x;
}

/// Increasing nodes in [0, 1], the first at 0 and the last at 1 (so the scalar's range is covered).
std::vector<double> nodes(FuzzedDataProvider& in) {
  std::vector<double> x{0.0, 1.0};
  for (int n = in.ConsumeIntegralInRange<int>(0, 2); n > 0; --n) x.push_back(in.ConsumeProbability<double>());
  std::sort(x.begin(), x.end());
  x.erase(std::unique(x.begin(), x.end()), x.end());
  return x;
}

std::array<double, 3> unitVector(FuzzedDataProvider& in) {
  for (int attempt = 0; attempt < 4; ++attempt) {
    std::array<double, 3> d;
    for (double& c : d) c = 2 * in.ConsumeProbability<double>() - 1;
    const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (n > 0.1) return {d[0] / n, d[1] / n, d[2] / n};
  }
  return {0.48, 0.6, 0.64};
}

[[noreturn]] void fail(const char* what, const Camera& c) {
  std::fprintf(stderr, "render: %s; camera %s eye (%.17g %.17g %.17g) focal (%.17g %.17g %.17g)\n", what,
               c.parallel ? "parallel" : "perspective", c.position[0], c.position[1], c.position[2], c.focalPoint[0],
               c.focalPoint[1], c.focalPoint[2]);
  __builtin_trap();
}

/// What the input built its mesh from: the mesh, per axis the planes a view along that axis may
/// put its near plane on (the lattice's, or the bounding box's), and how it was made (for
/// GATUN_FUZZ_VERBOSE).
struct MeshChoice {
  Mesh mesh;
  std::array<std::vector<double>, 3> planes;
  std::string what;
};

/// A lattice with uneven spacing and, maybe, cells left out, split the other way round, glued
/// or not (cracks), points jittered.
MeshChoice latticeFromInput(FuzzedDataProvider& in) {
  LatticeSpec spec;
  spec.xs = axis(in);
  spec.ys = axis(in);
  spec.zs = axis(in);
  const uint64_t holes = in.ConsumeBool() ? in.ConsumeIntegral<uint64_t>() : 0;
  spec.keepCell = [&](int i, int j, int k) { return ((holes >> ((i + 4 * j + 16 * k) % 64)) & 1) == 0; };
  // Maybe points moved (below), else maybe cells split the other way round, each glued to its
  // neighbours by zero-volume tetrahedra on the shared faces (flat only while the lattice is
  // exact: moved, they could overlap their neighbours).
  const bool jitter = in.ConsumeBool();
  const uint64_t flips = !jitter && in.ConsumeBool() ? in.ConsumeIntegral<uint64_t>() : 0;
  spec.flipSplit = [&](int i, int j, int k) { return ((flips >> ((i + 4 * j + 16 * k) % 64)) & 1) != 0; };
  LatticeInfo li;
  MeshChoice c;
  c.mesh = axisLattice(spec, &li);
  c.planes = {spec.xs, spec.ys, spec.zs};
  // Maybe without those (the last ones): a non-conforming mesh, cracks in its boundary inside.
  const bool cracked = li.flatFillers > 0 && in.ConsumeBool();
  if (cracked) c.mesh.tets.resize(c.mesh.tets.size() - 4 * li.flatFillers);
  // Maybe every point moved by up to 8% of the smallest step (no longer axis aligned; small
  // enough that the tetrahedra still tile the lattice's domain, as the reference assumes).
  if (jitter) {
    double step = 1;
    for (const auto* a : {&spec.xs, &spec.ys, &spec.zs})
      for (size_t i = 1; i < a->size(); ++i) step = std::min(step, (*a)[i] - (*a)[i - 1]);
    double* xyz = c.mesh.points.data<double>();
    for (size_t k = 0; k < 3 * size_t(c.mesh.pointCount()); ++k)
      xyz[k] += 0.08 * step * (2 * in.ConsumeProbability<double>() - 1);
  }
  char what[160];
  std::snprintf(what, sizeof what, "lattice, holes %llx, flips %llx%s, jitter %d", (unsigned long long)holes,
                (unsigned long long)flips, cracked ? " (fillers removed)" : "", int(jitter));
  c.what = what;
  return c;
}

/// TetGen's meshes of two non-convex shapes, made once (LLVMFuzzerInitialize): the L-shaped slab
/// with holes and the box with a cavity of the render tests (several segments per ray,
/// re-entry; tetrahedra of every shape, not a lattice's), each with its bounding box's planes.
/// Empty without tetgen.
std::vector<MeshChoice>& tetgenMeshes() {
  static std::vector<MeshChoice> meshes;
  return meshes;
}

/// One of TetGen's meshes, with its planes, as made at start.
MeshChoice tetgenFromInput(FuzzedDataProvider& in) {
  const std::vector<MeshChoice>& all = tetgenMeshes();
  return all[in.ConsumeIntegralInRange<size_t>(0, all.size() - 1)];
}

/// Mesh m with its bounding box's planes, named `what`.
MeshChoice withBoxPlanes(Mesh m, const std::string& what) {
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  const double* xyz = m.points.data<double>();
  for (size_t p = 0; p < size_t(m.pointCount()); ++p)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], xyz[3 * p + size_t(k)]);
      hi[k] = std::max(hi[k], xyz[3 * p + size_t(k)]);
    }
  MeshChoice c;
  for (int k = 0; k < 3; ++k) c.planes[size_t(k)] = {lo[k], hi[k]};
  c.mesh = std::move(m);
  c.what = what;
  return c;
}

/// Per point (or per cell, at its centroid) 0.5 + 0.5 sin(k . p + phase), k of up to 8 waves
/// across the mesh, maybe snapped to a few levels (plateaus, values on the nodes).
std::vector<double> waveField(FuzzedDataProvider& in, const Mesh& mesh, bool cells) {
  double k[3], phase = 6.3 * in.ConsumeProbability<double>();
  for (double& c : k) c = 50 * (in.ConsumeProbability<double>() - 0.5);
  const int levels = in.ConsumeBool() ? in.ConsumeIntegralInRange<int>(1, 4) : 0;
  const double* xyz = mesh.points.data<double>();
  auto at = [&](const double p[3]) {
    const double v = 0.5 + 0.5 * std::sin(k[0] * p[0] + k[1] * p[1] + k[2] * p[2] + phase);
    return levels > 0 ? std::round(v * levels) / levels : v;
  };
  std::vector<double> values;
  if (!cells) {
    for (size_t p = 0; p < size_t(mesh.pointCount()); ++p) values.push_back(at(xyz + 3 * p));
    return values;
  }
  for (size_t t = 0; t < mesh.tetCount(); ++t) {
    double c[3] = {0, 0, 0};
    for (int v = 0; v < 4; ++v)
      for (int q = 0; q < 3; ++q) c[q] += 0.25 * xyz[3 * size_t(mesh.tets[4 * t + size_t(v)]) + size_t(q)];
    values.push_back(at(c));
  }
  return values;
}

} // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  char dir[] = "/tmp/gatun_render_fuzzer_XXXXXX";
  if (!mkdtemp(dir)) return 0;
  // Each shape without quality constraints (TetGen's constrained Delaunay tetrahedra: slivers
  // and needles) and with them (a few hundred tetrahedra at most: the reference's cost is the
  // pixels times the tetrahedra).
  const std::string slab = holedSlabPoly(), box = cavityBoxPoly();
  const struct {
    const std::string& poly;
    const char* switches;
    double scale;
  } shapes[] = {{slab, "p", 0.25}, {box, "p", 1.0 / 3}, {slab, "pq1.4", 0.25}, {box, "pq1.4", 1.0 / 3},
                {slab, "pq1.4a0.2", 0.25}};
  for (size_t n = 0; n < std::size(shapes); ++n) {
    std::string error;
    Mesh m = tetgenMesh(shapes[n].poly, shapes[n].switches, shapes[n].scale, dir, "shape" + std::to_string(n), &error);
    if (m.tetCount() == 0) {
      std::fprintf(stderr, "render fuzzer: lattices only (%s)\n", error.c_str());
      tetgenMeshes().clear();
      break;
    }
    m.pointData = AttributeSet{}; // the input chooses the scalar
    m.cellData = AttributeSet{};
    tetgenMeshes().push_back(withBoxPlanes(std::move(m), "tetgen mesh " + std::to_string(n)));
  }
  std::system((std::string("rm -rf '") + dir + "'").c_str());
  for (const MeshChoice& c : tetgenMeshes())
    std::fprintf(stderr, "render fuzzer: a TetGen mesh of %zu tetrahedra\n", size_t(c.mesh.tetCount()));
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  // The mesh: mostly a lattice, sometimes one of TetGen's.
  const bool tetgen = !tetgenMeshes().empty() && in.ConsumeIntegralInRange<int>(0, 3) == 0;
  MeshChoice choice = tetgen ? tetgenFromInput(in) : latticeFromInput(in);
  Mesh& mesh = choice.mesh;
  if (mesh.tetCount() == 0) return 0;
  // Maybe some tetrahedra inverted (two vertices swapped: the same region, negative volume).
  if (in.ConsumeIntegralInRange<int>(0, 3) == 0) {
    const uint64_t inverted = in.ConsumeIntegral<uint64_t>();
    for (size_t t = 0; t < mesh.tetCount(); ++t)
      if ((inverted >> (t % 64)) & 1) std::swap(mesh.tets[4 * t], mesh.tets[4 * t + 1]);
  }
  // The scalar: per point (linear in each tetrahedron) or per cell (constant in each).
  const bool cells = in.ConsumeIntegralInRange<int>(0, 3) == 0;
  DataArray s;
  s.name = "s";
  s.type = ScalarType::Float64;
  std::vector<double> values(size_t(cells ? mesh.tetCount() : mesh.pointCount()));
  if (tetgen) values = waveField(in, mesh, cells); // too many points for a value each from the input
  else
    for (double& v : values) v = in.ConsumeProbability<double>();
  s.bytes.resize(values.size() * sizeof(double));
  std::memcpy(s.bytes.data(), values.data(), s.bytes.size());
  (cells ? mesh.cellData : mesh.pointData).arrays.push_back(s);
  // Transfer functions: colour and opacity nodes apart.
  TransferFunction tf;
  tf.colorX = nodes(in);
  for (size_t n = 0; n < tf.colorX.size(); ++n)
    tf.colorRGB.push_back({in.ConsumeProbability<double>(), in.ConsumeProbability<double>(), in.ConsumeProbability<double>()});
  tf.opacityX = nodes(in);
  for (size_t n = 0; n < tf.opacityX.size(); ++n) tf.opacity.push_back(in.ConsumeProbability<double>());
  double radius = 0;
  std::array<double, 3> centre;
  for (size_t k = 0; k < 3; ++k) {
    centre[k] = (choice.planes[k].front() + choice.planes[k].back()) / 2;
    radius += (choice.planes[k].back() - centre[k]) * (choice.planes[k].back() - centre[k]);
  }
  radius = std::sqrt(radius);
  tf.unitDistance = radius * (0.02 + 2 * in.ConsumeProbability<double>());
  // The camera: anywhere from inside the mesh to well outside it, looking near its centre.
  Camera cam;
  const std::array<double, 3> dir = unitVector(in), up = unitVector(in);
  const double dist = radius * (0.05 + 4 * in.ConsumeProbability<double>());
  for (int k = 0; k < 3; ++k) {
    cam.focalPoint[k] = centre[size_t(k)] + radius * 0.3 * (in.ConsumeProbability<double>() - 0.5);
    cam.position[k] = cam.focalPoint[k] + dist * dir[size_t(k)];
    cam.viewUp[k] = up[size_t(k)];
  }
  if (std::abs(dir[0] * up[0] + dir[1] * up[1] + dir[2] * up[2]) > 0.99) return 0; // no frame
  cam.parallel = in.ConsumeIntegralInRange<int>(0, 3) == 0;
  cam.parallelScale = radius * (0.3 + in.ConsumeProbability<double>());
  cam.viewAngle = 20 + 60 * in.ConsumeProbability<double>();
  cam.nearClip = radius * 1e-3 * (1 + 100 * in.ConsumeProbability<double>());
  cam.farClip = dist + 3 * radius;
  // Maybe along an axis (rays along the lattice's faces and edges), maybe with the near plane
  // on one of its planes (crossings at t = 0, two at once where that plane has a crack).
  if (in.ConsumeIntegralInRange<int>(0, 3) == 0) {
    const int a = in.ConsumeIntegralInRange<int>(0, 2);
    const double sign = in.ConsumeBool() ? 1 : -1;
    for (int k = 0; k < 3; ++k) {
      cam.position[k] = cam.focalPoint[k] + (k == a ? sign * dist : 0);
      cam.viewUp[k] = k == (a + 1) % 3 ? 1 : 0;
    }
    const std::vector<double>& planes = choice.planes[size_t(a)];
    const double plane = planes[in.ConsumeIntegralInRange<size_t>(0, planes.size() - 1)];
    const double depth = sign * (cam.position[a] - plane);
    if (in.ConsumeBool() && depth > 0) cam.nearClip = depth;
  }
  cam.width = 14;
  cam.height = 11;
  // Maybe a tile of a larger image, as VTK renders those: the window shifted by up to 3 widths.
  if (in.ConsumeIntegralInRange<int>(0, 3) == 0)
    for (double& c : cam.windowCenter) c = 6 * (in.ConsumeProbability<double>() - 0.5);
  // Maybe far from the origin, with cells of about one unit (double coordinates: 1e9 leaves
  // them seven decimal digits).
  const int far = in.ConsumeIntegralInRange<int>(0, 5);
  if (far >= 4) {
    const std::array<double, 3> d{far == 4 ? 1e6 : 1e9, far == 4 ? -2e6 : 1e9, far == 4 ? 3e6 : -1e9};
    translateMesh(mesh, d);
    cam = translateCamera(cam, d);
  }
  // The file: maybe in several pieces, each rendered on its own and merged by depth per pixel
  // (renderFile), so rays cross the cuts between pieces as boundaries of both.
  std::vector<uint8_t> bytes;
  EncoderOptions eo;
  eo.tryGenericCompressors = false;
  eo.threads = 1;
  eo.pieces = in.ConsumeIntegralInRange<int>(0, 3) == 0 ? in.ConsumeIntegralInRange<uint32_t>(2, 4) : 1;
  if (!encode(mesh, eo, bytes).isOk()) fail("the mesh does not encode", cam);
  StreamOptions so;
  (cells ? so.cellArrays : so.pointArrays) = {"s"};
  Image image;
  ScalarSelection scalar;
  scalar.cellData = cells;
  if (!checkCamera(cam).isOk()) { // e.g. an eye rounded onto its focal point at 1e9: refused
    if (renderFile(bytes.data(), bytes.size(), so, scalar, cam, tf, FileRenderOptions{}, image).code() !=
        StatusCode::InvalidArgument)
      fail("a degenerate camera was not refused", cam);
    return 0;
  }
  RenderOptions ro;
  ro.threads = in.ConsumeBool() ? 2 : 1;
  // Sometimes the sampled integrator, at a step from a hundredth of the mesh's radius to a
  // third of it (against the reference's own sampled model: every sample taken once).
  if (in.ConsumeIntegralInRange<int>(0, 3) == 0) {
    ro.integrator = Integrator::Sampled;
    ro.sampleDistance = radius * (0.01 + 0.3 * in.ConsumeProbability<double>());
  }
  // Sometimes opaque geometry in front of parts of the mesh (a depth per pixel, as the mapper
  // reads it from the depth buffer): segments beyond it are left out, or clipped.
  if (in.ConsumeIntegralInRange<int>(0, 3) == 0)
    for (int p = 0; p < cam.width * cam.height; ++p)
      ro.depthLimit.push_back(float(in.ConsumeProbability<double>() * (dist + 2 * radius)));
  RenderCounters counters;
  // Sometimes in slabs of rows, one pass over the file each (a walker budget of a few rows'
  // worth, as for an image too large for RenderOptions::maxWalkerBytes). A file of several
  // pieces always goes through renderFile.
  const bool slabs = in.ConsumeIntegralInRange<int>(0, 3) == 0;
  uint64_t budget = 0;
  if (slabs || eo.pieces > 1) {
    FileRenderOptions fo;
    fo.render = ro;
    if (slabs) fo.render.maxWalkerBytes = budget = uint64_t(in.ConsumeIntegralInRange<int>(1, 40)) * 48;
    FileRenderCounters fc;
    if (!renderFile(bytes.data(), bytes.size(), so, scalar, cam, tf, fo, image, &fc).isOk()) fail("the engine failed", cam);
    counters = fc.total;
  } else {
    TetStream stream;
    if (!stream.open(bytes.data(), bytes.size(), so).isOk()) fail("the file does not stream", cam);
    if (!renderStream(stream, scalar, cam, tf, ro, image, &counters).isOk()) fail("the engine failed", cam);
  }
  if (std::getenv("GATUN_FUZZ_VERBOSE")) { // what the input chose, to make a test of a finding
    auto list = [](const char* name, const std::vector<double>& v) {
      std::fprintf(stderr, "  %s {", name);
      for (double x : v) std::fprintf(stderr, " %.17g", x);
      std::fprintf(stderr, " }\n");
    };
    list("xs", choice.planes[0]); list("ys", choice.planes[1]); list("zs", choice.planes[2]);
    std::fprintf(stderr, "  %s: %zu tets, %s scalars, far %d, pieces %u, threads %d, %s, depth %d, slabs %d\n",
                 choice.what.c_str(), size_t(mesh.tetCount()), cells ? "cell" : "point", far, eo.pieces, ro.threads,
                 ro.integrator == Integrator::Sampled ? "sampled" : "exact", int(!ro.depthLimit.empty()), int(slabs));
    list("values", values);
    list("colorX", tf.colorX);
    std::vector<double> rgb;
    for (const auto& c : tf.colorRGB) rgb.insert(rgb.end(), c.begin(), c.end());
    list("colorRGB", rgb);
    list("opacityX", tf.opacityX);
    list("opacity", tf.opacity);
    std::fprintf(stderr, "  unitDistance %.17g\n", tf.unitDistance);
    list("position", {cam.position[0], cam.position[1], cam.position[2]});
    list("focalPoint", {cam.focalPoint[0], cam.focalPoint[1], cam.focalPoint[2]});
    list("viewUp", {cam.viewUp[0], cam.viewUp[1], cam.viewUp[2]});
    std::fprintf(stderr, "  %s, angle %.17g, scale %.17g, near %.17g, far %.17g, window centre %.17g %.17g\n",
                 cam.parallel ? "parallel" : "perspective", cam.viewAngle, cam.parallelScale, cam.nearClip,
                 cam.farClip, cam.windowCenter[0], cam.windowCenter[1]);
    std::fprintf(stderr, "  sample distance %.17g, walker budget %llu bytes\n", ro.sampleDistance, (unsigned long long)budget);
    list("depth", std::vector<double>(ro.depthLimit.begin(), ro.depthLimit.end()));
  }
  if (countNonFinite(image) != 0) fail("NaN or Inf in the image", cam);
  if (counters.raysDropped != 0) fail("a ray was dropped", cam);
  // The reference, with the silhouette envelope (1e-4 of a pixel either way), as the tests do.
  const ReferenceScene scene(mesh, values, cells ? ScalarLocation::Cells : ScalarLocation::Points);
  ReferenceOptions opt;
  opt.envelopeShift = envelopeShiftOf(cam);
  opt.threads = 1;
  opt.depthLimit = ro.depthLimit;
  if (ro.integrator == Integrator::Sampled) opt.sampleStep = ro.sampleDistance;
  const ReferenceImage ref = renderReferenceFull(scene, cam, tf, opt);
  const ImageErrors e = compareToRange(image, ref.lo, ref.hi);
  if (e.maxAbsAll > 1.0 / 255) {
    std::fprintf(stderr, "render: %s at pixel (%d, %d)\n", e.levels().c_str(), e.worstI, e.worstJ);
    fail("more than 1/255 from the reference", cam);
  }
  return 0;
}
