// A float64 brute-force reference renderer: the oracle the streaming ray caster (renderStream) is
// tested against. It shares nothing with the engine except the public Camera / rayForPixel and
// the TransferFunction evaluators of gatun/Render.h; in particular it does not use Optics.cpp.
//
// Conventions (the same as gatun/Render.h, written out here because the tests depend on them):
//  * Pixel (i, j), j = 0 the bottom row, is rendered along gatun::rayForPixel(camera, i, j): the
//    ray starts on the near plane, has a unit direction, and is followed for t in [0, ray.tMax]
//    (world distance along the ray; tMax reaches the far plane). The reference takes that ray
//    from the camera moved to its local coordinates (ReferenceScene::localCamera), so that its
//    origin is not rounded at a large offset.
//  * Every tetrahedron is clipped against the ray exactly (parametric clipping against its four
//    face planes, in double, coordinates taken relative to a local origin near the mesh so that
//    large offsets cost no precision). A tetrahedron is the set of its points whatever the sign of
//    its volume: an inverted (negatively oriented) tetrahedron covers the same region. Tetrahedra
//    with zero volume (repeated vertices, four coplanar vertices; |6V| <= 1e-13 x longest edge^3)
//    contribute nothing. The mesh is assumed to tile its domain (no overlaps); pieces are
//    composited in order of entry.
//  * Rays lying exactly in a face plane (face plane value identically zero along the ray) are
//    resolved as the limit of the ray shifted by an infinitesimal along a fixed generic direction
//    w (symbolic perturbation), and each face plane is evaluated from its vertices in a canonical
//    order (sorted point ids), so neighbours sharing a face evaluate it bit for bit alike up to
//    sign: a ray along a shared face, an edge, or through a vertex is counted exactly once, never
//    twice or not at all. (This is exact when the arithmetic is, e.g. dyadic lattices seen along an
//    axis; a ray within rounding of an edge but not on it can in principle be mis-assigned.)
//    At a silhouette (a ray along a boundary face) the answer is genuinely ambiguous: any
//    renderer may take either side. ReferenceOptions::envelopeShift gives the range.
//  * Point scalars are interpolated with 3D barycentric coordinates (hence perspective correct),
//    cell scalars are constant per tetrahedron.
//  * Optical model (VTK's unstructured model): attenuation tau(s) = opacityAt(s) / unitDistance per
//    world unit, emission rgb(s) tau(s). Along the ray, with Phi(t) = int_0^t tau,
//      C = int c(t) tau(t) exp(-Phi(t)) dt,   A = 1 - exp(-Phi(tMax)),
//    i.e. premultiplied colour composited front to back over nothing.
//  * Integration: each piece is split at every colour and opacity node the scalar crosses, so
//    colour and tau are linear on each sub-piece between their values at its ends (evaluated with
//    TransferFunction::color / opacityAt), and Phi is an exact quadratic there; A is exact. The
//    colour integral is done numerically: each sub-piece is cut where Phi crosses an integer (so
//    no interval holds more than one e-fold of attenuation, whatever the optical depth, 1e-6 or
//    1e7), then adaptive 8-point Gauss-Legendre in long double to a relative 1e-12 of each
//    interval's weight int tau exp(-Phi). Beyond a total optical depth of 80 (transmittance
//    < 2e-35) nothing more is added.
#pragma once
#include "gatun/Mesh.h"
#include "gatun/Render.h"

#include <array>
#include <cstdint>
#include <vector>

namespace gatun {
namespace testing {

enum class ScalarLocation : uint8_t { Points, Cells };

/// One tetrahedron's part of a ray: t0 < t1 along the ray, scalar s0 at t0 and s1 at t1.
struct RefPiece {
  double t0 = 0, t1 = 0, s0 = 0, s1 = 0;
  uint32_t tet = 0;
};

/// Premultiplied RGBA in long double.
struct RefRgba {
  long double r = 0, g = 0, b = 0, a = 0;
};

/// The mesh prepared for ray clipping: local coordinates, canonical face planes, scalars.
class ReferenceScene {
public:
  /// `scalars`: one value per point (Points) or per tetrahedron (Cells).
  ReferenceScene(const Mesh& mesh, const std::vector<double>& scalars, ScalarLocation where);

  /// Pieces of the ray in every tetrahedron (or only in `candidates`), sorted by (t0, t1).
  std::vector<RefPiece> pieces(const Ray& ray) const;
  std::vector<RefPiece> pieces(const Ray& ray, const uint32_t* candidates, size_t count) const;
  /// The same for a ray in local coordinates (origin relative to localOrigin()), as rays of
  /// localCamera() are. Far from the world's origin those keep the precision of the ray's
  /// start: a world ray starts on the near plane in world coordinates, rounded there (at 1e9 to
  /// 1.2e-7, which a near plane closer than that is lost in), while the engine starts its rays
  /// on the exact near plane (camera space, relative to the eye).
  std::vector<RefPiece> localPieces(const Ray& local, const uint32_t* candidates, size_t count) const;
  /// The camera moved by -localOrigin() (its view direction the same: both points move alike).
  Camera localCamera(const Camera& c) const;

  size_t tetCount() const { return Tets.size(); }
  size_t zeroVolumeTets() const { return ZeroVolume; }
  size_t invertedTets() const { return Inverted; }
  const double* localOrigin() const { return Origin; }
  /// Position of tetrahedron t's vertex k, in local coordinates (point - localOrigin()).
  const std::array<double, 3>& vertex(uint32_t t, int k) const { return Points[Tets[t].v[k]]; }
  bool isZeroVolume(uint32_t t) const { return Tets[t].zero; }

private:
  struct Face {
    double n[3];   // canonical normal (b - a) x (c - a), a < b < c by point id
    uint32_t a;    // the canonical first vertex
    int8_t sigma;  // +1 if n points into the tetrahedron, -1 if out
    bool inPlaneInside; // ray in the plane: inside under the symbolic perturbation
  };
  struct Tet {
    uint32_t v[4];
    Face face[4]; // face k is opposite v[k]
    double s[4];  // scalar at v[k] (all equal for cell scalars)
    bool zero;
  };
  bool clip(const Tet& tet, const double o[3], const double d[3], double tMax, RefPiece& out) const;

  double Origin[3] = {0, 0, 0};
  std::vector<std::array<double, 3>> Points;
  std::vector<Tet> Tets;
  size_t ZeroVolume = 0, Inverted = 0;
};

/// Integrates pieces sorted front to back (as ReferenceScene::pieces returns them).
RefRgba integratePieces(const TransferFunction& tf, const std::vector<RefPiece>& pieces);
/// The sampled model (Integrator::Sampled, the paper's) over the same pieces: a sample at the
/// middle (k + 1/2) step of every step of the ray parameter in some piece [t0, t1), alpha
/// 1 - exp(-tau(s) step), composited front to back in long double. Its own oracle, not an approximation of the exact
/// one: it checks that every sample is taken once, from the right tetrahedron.
RefRgba samplePieces(const TransferFunction& tf, const std::vector<RefPiece>& pieces, double step);
/// One piece of length L, scalar linear from s0 (front) to s1 (back).
RefRgba integratePiece(const TransferFunction& tf, double s0, double s1, double L);

/// The same quadrature on a single sub-piece on which tau is linear (no node strictly inside):
/// returns int_0^L (c(x), 1) tau(x) exp(-Phi(x)) dx in r, g, b and a (the last is a check: it
/// equals 1 - exp(-Phi(L)) up to the quadrature error), computed to Phi = 80 at most.
RefRgba quadratureSubPiece(const TransferFunction& tf, double s0, double s1, long double L);

struct ReferenceOptions {
  int threads = 2;
  /// Only test tetrahedra whose projected bounding box (plus a pixel) holds the pixel centre.
  bool binning = true;
  /// > 0: also render every pixel with its ray shifted by +-envelopeShift (world units) along the
  /// camera's right and up vectors, and keep per-channel minimum and maximum over the five rays
  /// (lo / hi). Where the image is continuous the spread is tiny; where a pixel centre lies on a
  /// silhouette the envelope holds both admissible answers.
  double envelopeShift = 0;
  /// Per pixel, row-major from the bottom row: the ray ends there (t along it), before the far
  /// plane, as RenderOptions::depthLimit ends it at opaque geometry. Empty: the far plane only.
  std::vector<float> depthLimit;
  /// > 0: the sampled model at this step (samplePieces) instead of exact integration.
  double sampleStep = 0;
};

/// The envelopeShift the tests and the render fuzzer use: 1e-4 of a pixel at the focal point
/// (world units).
double envelopeShiftOf(const Camera& c);

struct ReferencePixelStats {
  double length = 0;     // total length of the pieces (inside the mesh, in [0, tMax])
  uint32_t pieces = 0;   // pieces of non-zero length
  uint32_t segments = 0; // maximal runs of touching pieces (entries into the mesh)
};

struct ReferenceImage {
  int width = 0, height = 0;
  std::vector<double> rgba;             // premultiplied, row-major from the bottom row
  std::vector<ReferencePixelStats> stats;
  std::vector<double> lo, hi;           // envelope (envelopeShift > 0), else empty
  Image toImage() const;
};

ReferenceImage renderReferenceFull(const ReferenceScene& scene, const Camera& camera, const TransferFunction& tf,
                                   const ReferenceOptions& options = {});

/// The oracle: point scalars (one per point) or cell scalars (one per tetrahedron).
Image renderReference(const Mesh& mesh, const std::vector<double>& pointScalar, const Camera& camera,
                      const TransferFunction& tf);
Image renderReferenceCells(const Mesh& mesh, const std::vector<double>& cellScalar, const Camera& camera,
                           const TransferFunction& tf);

/// The camera frame rayForPixel uses: forward f, right r, up u (unit vectors).
void cameraFrame(const Camera& c, double f[3], double r[3], double u[3]);

} // namespace testing
} // namespace gatun
