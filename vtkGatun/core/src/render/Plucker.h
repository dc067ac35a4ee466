// Ray/edge side tests in Plücker form, the one geometric predicate of the ray caster.
// side(ray, p, q) = ((p - o) x (q - o)) . d is the same for every point o on the ray, and is
// computed for an edge always with its endpoints in vertex-id order, so the boundary projection and
// every tetrahedron sharing the edge see bit-identical values: a ray crosses exactly one of the
// faces around it (watertight), and the barycentric weights of its hit point on face (i, j, k)
// are side(j, k), side(k, i), side(i, j) (perspective-correct: they are 3D barycentrics).
#pragma once
#include <cstdint>

namespace gatun {

struct RayLine {
  double o[3]; // a point of the ray (its origin)
  double d[3]; // unit direction
};

inline double rawSide(const RayLine& r, const double* p, const double* q) {
  const double a0 = p[0] - r.o[0], a1 = p[1] - r.o[1], a2 = p[2] - r.o[2];
  const double b0 = q[0] - r.o[0], b1 = q[1] - r.o[1], b2 = q[2] - r.o[2];
  return (a1 * b2 - a2 * b1) * r.d[0] + (a2 * b0 - a0 * b2) * r.d[1] + (a0 * b1 - a1 * b0) * r.d[2];
}

/// Antisymmetric and never zero: an exact zero (the ray meets the edge's line) is resolved by
/// vertex ids, as if the ray were displaced by an infinitesimal amount the same for all edges.
inline double side(const RayLine& r, uint32_t idP, const double* p, uint32_t idQ, const double* q) {
  if (idP < idQ) {
    const double s = rawSide(r, p, q);
    return s != 0.0 ? s : 1e-300;
  }
  const double s = rawSide(r, q, p);
  return s != 0.0 ? -s : -1e-300;
}

/// Crossing of triangle (i, j, k): the three sides share a sign. Returns +1 / -1 (the sign, i.e.
/// the direction of crossing relative to the triangle's orientation) or 0; on a crossing, w gets
/// the barycentric weights (summing to 1).
inline int crossTriangle(const RayLine& r, const uint32_t id[3], const double* const p[3], double w[3]) {
  const double sij = side(r, id[0], p[0], id[1], p[1]);
  const double sjk = side(r, id[1], p[1], id[2], p[2]);
  const double ski = side(r, id[2], p[2], id[0], p[0]);
  const bool pos = sij > 0, neg = sij < 0;
  if (pos ? (sjk > 0 && ski > 0) : (neg && sjk < 0 && ski < 0)) {
    const double sum = sij + sjk + ski;
    w[0] = sjk / sum;
    w[1] = ski / sum;
    w[2] = sij / sum;
    return pos ? 1 : -1;
  }
  return 0;
}

} // namespace gatun
