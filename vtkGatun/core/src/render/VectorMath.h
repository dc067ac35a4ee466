// The few double-precision 3-vector operations the ray caster needs, on plain arrays: the engine
// keeps positions as double[3] (as the stream hands them out) and must evaluate identical
// expressions wherever the same quantity is computed twice.
#pragma once
#include <cmath>

namespace gatun {

inline void normalize(double v[3]) {
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (n > 0)
    for (int k = 0; k < 3; ++k) v[k] /= n;
}

inline void cross(const double a[3], const double b[3], double c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

inline double dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

} // namespace gatun
