// Pixel rays for the public Camera (VTK conventions, see gatun/Render.h).
#include "gatun/Render.h"

#include "CameraSpace.h"
#include "VectorMath.h"

#include <algorithm>
#include <cmath>

namespace gatun {

Ray rayForPixel(const Camera& c, int i, int j) {
  double f[3] = {c.focalPoint[0] - c.position[0], c.focalPoint[1] - c.position[1], c.focalPoint[2] - c.position[2]};
  normalize(f);
  double r[3], u[3];
  cross(f, c.viewUp, r);
  normalize(r);
  cross(r, f, u);
  const double aspect = double(c.width) / double(c.height);
  const double x = 2.0 * (i + 0.5) / c.width - 1.0, y = 2.0 * (j + 0.5) / c.height - 1.0;
  Ray ray;
  if (c.parallel) {
    const double h = c.parallelScale;
    for (int k = 0; k < 3; ++k) {
      ray.direction[k] = f[k];
      ray.origin[k] = c.position[k] + r[k] * x * h * aspect + u[k] * y * h + f[k] * c.nearClip;
    }
    ray.tMax = c.farClip - c.nearClip;
    return ray;
  }
  const double t = std::tan(0.5 * c.viewAngle * M_PI / 180.0);
  double d[3];
  for (int k = 0; k < 3; ++k) d[k] = f[k] + r[k] * x * t * aspect + u[k] * y * t;
  const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]); // = 1 / cos(angle to axis)
  for (int k = 0; k < 3; ++k) {
    ray.direction[k] = d[k] / len;
    ray.origin[k] = c.position[k] + d[k] * c.nearClip; // on the near plane
  }
  ray.tMax = (c.farClip - c.nearClip) * len;
  return ray;
}

namespace {
// The caster's pixel centres are displaced by this fraction of a pixel so that rays of
// axis-aligned views do not run exactly through vertices and along edges (sideAt() resolves
// what remains exact).
constexpr double kJitterX = 0.7071067811865476e-6, kJitterY = 0.5773502691896258e-6;
} // namespace

ViewFrame::ViewFrame(const Camera& cam) : width(cam.width), height(cam.height) {
  for (int k = 0; k < 3; ++k) {
    Eye[k] = cam.position[k];
    F[k] = cam.focalPoint[k] - cam.position[k];
  }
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
  for (int i = 0; i < cam.width; ++i) Xs[size_t(i)] = (2.0 * (i + 0.5 + kJitterX) / cam.width - 1.0) * SX;
  for (int j = 0; j < cam.height; ++j) Ys[size_t(j)] = (2.0 * (j + 0.5 + kJitterY) / cam.height - 1.0) * SY;
}

bool ViewFrame::toPixel(const double c[3], double& px, double& py) const {
  double x = c[0] / SX, y = c[1] / SY;
  if (!Parallel) {
    if (c[2] == 0) return false;
    x /= c[2];
    y /= c[2];
  }
  px = (x + 1) * 0.5 * width;
  py = (y + 1) * 0.5 * height;
  return true;
}

} // namespace gatun
