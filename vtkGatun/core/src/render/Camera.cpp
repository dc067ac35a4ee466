// Pixel rays for the public Camera (VTK conventions, see gatun/Render.h).
#include "gatun/Render.h"

#include "VectorMath.h"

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

} // namespace gatun
