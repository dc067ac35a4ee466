// The ray caster's one geometric predicate, in camera space. Every position is taken once into
// the camera's frame (x along the view's right, y up, z along the view direction, the eye at the
// origin), and every pixel ray is a line of that frame given by two numbers (X, Y):
//   perspective: through the eye with direction (X, Y, 1);
//   parallel:    through (X, Y, 0) with direction (0, 0, 1).
// The Plücker side of such a line against an edge (p, q) is then linear in (X, Y):
//   side = a X + b Y + c, with (a, b, c) = p x q (perspective) or (p_y - q_y, q_x - p_x,
//   p_x q_y - p_y q_x) (parallel),
// so a tetrahedron's six edges cost one cross product each, once for all the rays through it,
// and each ray step costs six multiply-adds. An edge's line is computed with its endpoints in
// vertex-id order, from camera coordinates that are a function of the vertex alone: the boundary
// projection and every tetrahedron around an edge see bit-identical sides, so a ray crosses
// exactly one of the faces around it (watertight), and the weights of its hit point on face
// (i, j, k), side(j, k) : side(k, i) : side(i, j), are 3D barycentrics (perspective-correct).
// (The frame is left-handed, which flips every side's sign alike; only sign agreement matters.)
// A perspective eye is first displaced by ~1e-8 of the view (Camera.cpp, eyeShift), so that
// it never lies exactly on a mesh vertex, edge or face.
#pragma once
#include "VectorMath.h"
#include "gatun/Render.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace gatun {

/// An edge's side function a X + b Y + c, for its endpoints in vertex-id order.
struct EdgeLine {
  double a, b, c;
};

/// The camera's frame and the (X, Y) of every pixel column and row.
class ViewFrame {
public:
  explicit ViewFrame(const Camera& cam);
  void toCamera(const double p[3], double c[3]) const {
    // Relative to the eye first (exact for nearby points however large their coordinates),
    // then the eye's small move (Camera.cpp, eyeShift).
    const double rel[3] = {(p[0] - Eye[0]) - Shift[0], (p[1] - Eye[1]) - Shift[1], (p[2] - Eye[2]) - Shift[2]};
    c[0] = dot(rel, R);
    c[1] = dot(rel, U);
    c[2] = dot(rel, F);
  }
  EdgeLine edge(const double p[3], const double q[3]) const {
    if (Parallel) return {p[1] - q[1], q[0] - p[0], p[0] * q[1] - p[1] * q[0]};
    return {p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0]};
  }
  double X(int i) const { return Xs[size_t(i)]; }
  double Y(int j) const { return Ys[size_t(j)]; }
  /// Ray parameter (world distance from the ray's origin on the near plane) of the point of
  /// pixel (i, j)'s ray at depth z.
  double rayT(int i, int j, double z) const {
    if (Parallel) return z - Near;
    const double x = Xs[size_t(i)], y = Ys[size_t(j)];
    return std::sqrt(x * x + y * y + 1.0) * (z - Near);
  }
  /// Pixel-space position (pixel centres at k + 0.5) of a camera-space point; false when it lies
  /// in the eye's plane (perspective), where it has none.
  bool toPixel(const double c[3], double& px, double& py) const;
  bool parallel() const { return Parallel; }
  /// Pixel-space box (xmin, xmax, ymin, ymax) of the projection of n camera-space points; false
  /// when it is unbounded (the points meet or straddle the eye's plane).
  bool screenBox(const double (*c)[3], int n, double box[4]) const;
  /// The pixels whose centres lie in this box widened by `margin` pixels (all of the image when
  /// unbounded), clipped to the image and to rows [rowLo, rowHi); false when there are none.
  bool pixelsOf(const double box[4], bool bounded, double margin, int rowLo, int rowHi, int& i0, int& i1, int& j0,
                int& j1) const;
  /// Where pixel (i, j)'s ray crosses triangle (ids, c): its ray parameter t; false when it does
  /// not. (No scalar: a walker finds the scalar where it stands from the face it entered by.)
  bool crossing(int i, int j, const uint32_t ids[3], const double* const c[3], double& t) const;
  /// Depth of a camera-space point with respect to the eye's plane (perspective), for telling
  /// points in front of the eye from points behind it.
  static double depth(const double c[3]) { return c[2]; }

  int width = 0, height = 0;

private:
  double Eye[3], Shift[3], R[3], U[3], F[3]; // the camera's position, the eye's move from it
  bool Parallel = false;
  double Near = 0, SX = 1, SY = 1; // half extents of the view at depth 1 (perspective) or 0
  std::vector<double> Xs, Ys;
};

/// Crossings of a triangle (boundary faces, faces walkers are spawned on) are looked for up to
/// a pixel beyond its screen box; the exact crossing test decides.
constexpr double kSearchMargin = 1.0;

/// A pixel coordinate (already rounded) as an index clamped to [-1, n + 1], in double first:
/// boxes of triangles near the eye's plane are huge, or infinite.
inline int clampedIndex(double v, int n) { return int(std::max(-1.0, std::min(double(n) + 1.0, v))); }

/// Antisymmetric and never zero: an exact zero (the ray meets the edge's line) is resolved by
/// vertex ids, as if the ray were displaced by an infinitesimal amount the same for all edges.
inline double sideAt(const EdgeLine& e, double X, double Y) {
  const double s = e.a * X + e.b * Y + e.c;
  return s != 0.0 ? s : 1e-300;
}

/// The side of the ray against edge (p, q) oriented from p to q, whatever their ids.
inline double orientedSide(const ViewFrame& view, double X, double Y, uint32_t idP, const double* p, uint32_t idQ,
                           const double* q) {
  if (idP < idQ) return sideAt(view.edge(p, q), X, Y);
  return -sideAt(view.edge(q, p), X, Y);
}

/// Crossing of triangle (0, 1, 2) by the ray (X, Y): the three sides share a sign. On a crossing,
/// w gets the barycentric weights (summing to 1).
inline bool crossTriangle(const ViewFrame& view, double X, double Y, const uint32_t id[3], const double* const c[3],
                          double w[3]) {
  const double s01 = orientedSide(view, X, Y, id[0], c[0], id[1], c[1]);
  const double s12 = orientedSide(view, X, Y, id[1], c[1], id[2], c[2]);
  const double s20 = orientedSide(view, X, Y, id[2], c[2], id[0], c[0]);
  if (!((s01 > 0 && s12 > 0 && s20 > 0) || (s01 < 0 && s12 < 0 && s20 < 0))) return false;
  const double sum = s01 + s12 + s20;
  w[0] = s12 / sum;
  w[1] = s20 / sum;
  w[2] = s01 / sum;
  return true;
}

} // namespace gatun
