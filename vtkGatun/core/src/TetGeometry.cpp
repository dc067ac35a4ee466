#include "TetGeometry.h"

#include "ScalarKeys.h"

#include <algorithm>
#include <cstring>
#include <limits>

namespace gatun {

void dispatchPositions(const DataArray& points, const std::vector<uint32_t>& origOf, std::vector<double>& pos) {
  pos.resize(3 * origOf.size());
  dispatchScalar(points.type, [&](auto t) {
    using T = decltype(t);
    const uint8_t* src = points.bytes.data();
    for (size_t d = 0; d < origOf.size(); ++d)
      for (int k = 0; k < 3; ++k) pos[3 * d + k] = toDouble<T>(src + (size_t(origOf[d]) * 3 + k) * sizeof(T));
    return 0;
  });
}

void computeBounds(const std::vector<double>& pos, double b[6]) {
  for (int k = 0; k < 3; ++k) {
    b[2 * k] = pos.empty() ? 0.0 : std::numeric_limits<double>::infinity();
    b[2 * k + 1] = pos.empty() ? 0.0 : -std::numeric_limits<double>::infinity();
  }
  for (size_t i = 0; i < pos.size(); i += 3)
    for (int k = 0; k < 3; ++k) {
      b[2 * k] = std::min(b[2 * k], pos[i + k]);
      b[2 * k + 1] = std::max(b[2 * k + 1], pos[i + k]);
    }
}

int volumeSign(const double* a, const double* b, const double* c, const double* d) {
  const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
  const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
  const double wx = d[0] - a[0], wy = d[1] - a[1], wz = d[2] - a[2];
  const double det = ux * (vy * wz - vz * wy) - uy * (vx * wz - vz * wx) + uz * (vx * wy - vy * wx);
  return (det > 0) - (det < 0);
}

int volumeSign(const std::vector<double>& p, const uint32_t v[4]) {
  return volumeSign(&p[3 * size_t(v[0])], &p[3 * size_t(v[1])], &p[3 * size_t(v[2])], &p[3 * size_t(v[3])]);
}

unsigned permutationParity(const uint32_t from[4], const uint32_t to[4]) {
  int idx[4];
  for (int k = 0; k < 4; ++k) idx[k] = int(std::find(from, from + 4, to[k]) - from);
  unsigned inv = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) inv += idx[i] > idx[j];
  return inv & 1;
}

void sortByOriginal(const uint32_t v[4], const std::vector<uint32_t>& origOf, uint32_t s[4]) {
  // Insertion sort with the keys looked up once: the same order as the std::sort this was (for
  // four elements std::sort is exactly this stable insertion sort; ties only in corrupt input),
  // without its calls and a key lookup per comparison.
  uint32_t key[4];
  for (int i = 0; i < 4; ++i) {
    s[i] = v[i];
    key[i] = origOf[v[i]];
  }
  for (int i = 1; i < 4; ++i) {
    const uint32_t x = s[i], k = key[i];
    int j = i;
    for (; j > 0 && k < key[j - 1]; --j) {
      s[j] = s[j - 1];
      key[j] = key[j - 1];
    }
    s[j] = x;
    key[j] = k;
  }
}

uint32_t orderReference(const Stencil& s, const std::vector<uint32_t>& origOf, size_t d) {
  if (s.kind != StencilKind::None) return origOf[s.v[0]];
  return d ? origOf[d - 1] : 0;
}

} // namespace gatun
