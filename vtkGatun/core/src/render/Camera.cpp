// Pixel rays for the public Camera (VTK conventions, see gatun/Render.h).
#include "gatun/Render.h"

#include "CameraSpace.h"
#include "VectorMath.h"

#include <algorithm>
#include <cmath>

namespace gatun {

PixelRays::PixelRays(const Camera& c)
    : Cam(c), F{c.focalPoint[0] - c.position[0], c.focalPoint[1] - c.position[1], c.focalPoint[2] - c.position[2]} {
  normalize(F);
  cross(F, c.viewUp, R);
  normalize(R);
  cross(R, F, U);
  Aspect = double(c.width) / double(c.height);
  if (!c.parallel) Tan = std::tan(0.5 * c.viewAngle * M_PI / 180.0);
}

double PixelRays::direction(int i, int j, double d[3]) const {
  const double x = X(i), y = Y(j);
  for (int k = 0; k < 3; ++k) d[k] = F[k] + R[k] * x * Tan * Aspect + U[k] * y * Tan;
  return std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

Ray PixelRays::operator()(int i, int j) const {
  Ray ray;
  if (Cam.parallel) {
    const double x = X(i), y = Y(j), h = Cam.parallelScale;
    for (int k = 0; k < 3; ++k) {
      ray.direction[k] = F[k];
      ray.origin[k] = Cam.position[k] + R[k] * x * h * Aspect + U[k] * y * h + F[k] * Cam.nearClip;
    }
    ray.tMax = Cam.farClip - Cam.nearClip;
    return ray;
  }
  double d[3];
  const double len = direction(i, j, d);
  for (int k = 0; k < 3; ++k) {
    ray.direction[k] = d[k] / len;
    ray.origin[k] = Cam.position[k] + d[k] * Cam.nearClip; // on the near plane
  }
  ray.tMax = (Cam.farClip - Cam.nearClip) * len;
  return ray;
}

double PixelRays::length(int i, int j) const {
  if (Cam.parallel) return Cam.farClip - Cam.nearClip;
  double d[3];
  return (Cam.farClip - Cam.nearClip) * direction(i, j, d);
}

Ray rayForPixel(const Camera& c, int i, int j) { return PixelRays(c)(i, j); }

void rayLengths(const Camera& c, std::vector<float>& out) {
  out.resize(size_t(c.width) * size_t(c.height)); // every one written below
  const PixelRays rays(c); // (parallel: every length is far - near, which length() gives)
  for (int j = 0; j < c.height; ++j)
    for (int i = 0; i < c.width; ++i) out[size_t(j) * size_t(c.width) + size_t(i)] = float(rays.length(i, j));
}

Status checkCamera(const Camera& c) {
  auto bad = [](const std::string& why) { return Status(StatusCode::InvalidArgument, "invalid camera: " + why); };
  const double values[] = {c.position[0],   c.position[1],   c.position[2],  c.focalPoint[0], c.focalPoint[1],
                           c.focalPoint[2], c.viewUp[0],     c.viewUp[1],    c.viewUp[2],     c.viewAngle,
                           c.parallelScale, c.nearClip,      c.farClip,      c.windowCenter[0], c.windowCenter[1]};
  for (double v : values)
    if (!std::isfinite(v)) return bad("a value is not finite");
  double f[3] = {c.focalPoint[0] - c.position[0], c.focalPoint[1] - c.position[1], c.focalPoint[2] - c.position[2]};
  if (f[0] == 0 && f[1] == 0 && f[2] == 0) return bad("the position is the focal point (no view direction)");
  normalize(f);
  double up[3] = {c.viewUp[0], c.viewUp[1], c.viewUp[2]}, r[3];
  if (up[0] == 0 && up[1] == 0 && up[2] == 0) return bad("the view-up vector is zero");
  normalize(up);
  cross(f, up, r);
  if (std::sqrt(dot(r, r)) < 1e-9) return bad("the view-up vector is along the view direction");
  if (c.parallel ? !(c.parallelScale > 0) : !(c.viewAngle > 0 && c.viewAngle < 180))
    return bad(c.parallel ? "the parallel scale is not positive" : "the view angle is not between 0 and 180 degrees");
  if (!(c.nearClip >= 0 && c.nearClip < c.farClip) || (!c.parallel && !(c.nearClip > 0)))
    return bad("the clipping range is not near < far with near > 0 (or >= 0 in parallel projection)");
  return Status::ok();
}

namespace {
// The caster's pixel centres are displaced by this fraction of a pixel so that rays of
// axis-aligned views do not run exactly through vertices and along edges (orientedLine()'s
// zero side resolves what remains exact).
constexpr double kJitterX = 0.7071067811865476e-6, kJitterY = 0.5773502691896258e-6;

/// How far the caster moves a perspective eye from the camera's position: 2^-26 of the distance
/// to the focal point, in a generic direction. From a point exactly on a mesh edge, face or
/// vertex, the faces through it are seen edge-on by every ray, and the order in which the
/// tetrahedra around it must be processed is undefined (walkers were dropped); moved, the eye
/// lies inside one tetrahedron, an ordinary case. The image changes by about 1e-8 of the view,
/// far below a level. The move is applied to positions relative to the eye (ViewFrame::
/// toCamera), where it survives whatever the offset: added to the eye's own coordinates it
/// was lost in their rounding at an offset of 1e9 (it needed a floor of 64 units in their last
/// place there, 1e-5 of a view of size 1, which put a pixel grazing a corner 2 levels off, and
/// an eye on a vertex still dropped walkers).
void eyeShift(const Camera& c, double shift[3]) {
  constexpr double kDirection[3] = {0.5376574, 0.2646752, 0.8004391}; // unit, no two alike
  double dist2 = 0;
  for (int k = 0; k < 3; ++k) dist2 += (c.focalPoint[k] - c.position[k]) * (c.focalPoint[k] - c.position[k]);
  const double length = std::sqrt(dist2) * std::ldexp(1.0, -26);
  for (int k = 0; k < 3; ++k) shift[k] = c.parallel ? 0.0 : length * kDirection[k];
}
} // namespace

ViewFrame::ViewFrame(const Camera& cam) : width(cam.width), height(cam.height) {
  for (int k = 0; k < 3; ++k) {
    Eye[k] = cam.position[k];
    F[k] = cam.focalPoint[k] - cam.position[k];
  }
  eyeShift(cam, Shift); // the view direction stays the camera's
  normalize(F);
  cross(F, cam.viewUp, R);
  normalize(R);
  cross(R, F, U);
  Parallel = cam.parallel;
  Near = cam.nearClip;
  const double aspect = double(cam.width) / double(cam.height);
  const double half = Parallel ? cam.parallelScale : std::tan(0.5 * cam.viewAngle * M_PI / 180.0);
  SX = half * aspect;
  SY = half;
  Xs.resize(size_t(std::max(0, cam.width)));
  Ys.resize(size_t(std::max(0, cam.height)));
  CX = cam.windowCenter[0];
  CY = cam.windowCenter[1];
  for (int i = 0; i < cam.width; ++i) Xs[size_t(i)] = (2.0 * (i + 0.5 + kJitterX) / cam.width - 1.0 + CX) * SX;
  for (int j = 0; j < cam.height; ++j) Ys[size_t(j)] = (2.0 * (j + 0.5 + kJitterY) / cam.height - 1.0 + CY) * SY;
}

bool ViewFrame::toPixel(const double c[3], double& px, double& py) const {
  double x = c[0] / SX, y = c[1] / SY;
  if (!Parallel) {
    if (c[2] == 0) return false;
    x /= c[2];
    y /= c[2];
  }
  px = (x - CX + 1) * 0.5 * width;
  py = (y - CY + 1) * 0.5 * height;
  return true;
}

bool ViewFrame::screenBox(const double (*c)[3], int n, double box[4]) const {
  box[0] = box[2] = 1e300;
  box[1] = box[3] = -1e300;
  int ahead = 0, behind = 0;
  for (int k = 0; k < n; ++k) {
    double x, y;
    if (!toPixel(c[k], x, y)) return false;
    if (!Parallel) (depth(c[k]) > 0 ? ahead : behind) += 1;
    box[0] = std::min(box[0], x);
    box[1] = std::max(box[1], x);
    box[2] = std::min(box[2], y);
    box[3] = std::max(box[3], y);
  }
  return !(ahead && behind);
}

bool ViewFrame::pixelsOf(const double box[4], bool bounded, double margin, int rowLo, int rowHi, int& i0, int& i1,
                         int& j0, int& j1) const {
  const double lo[2] = {bounded ? box[0] - margin : -1e300, bounded ? box[2] - margin : -1e300};
  const double hi[2] = {bounded ? box[1] + margin : 1e300, bounded ? box[3] + margin : 1e300};
  i0 = std::max(0, clampedIndex(std::ceil(lo[0] - 0.5), width));
  i1 = std::min(width - 1, clampedIndex(std::floor(hi[0] - 0.5), width));
  j0 = std::max(rowLo, clampedIndex(std::ceil(lo[1] - 0.5), height));
  j1 = std::min(rowHi - 1, clampedIndex(std::floor(hi[1] - 0.5), height));
  return i0 <= i1 && j0 <= j1;
}

bool ViewFrame::crossing(int i, int j, const TriangleEdges& e, const double* const c[3], double& t) const {
  double w[3];
  if (!e.cross(X(i), Y(j), w)) return false;
  t = rayT(i, j, w[0] * c[0][2] + w[1] * c[1][2] + w[2] * c[2][2]);
  return true;
}

} // namespace gatun
