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

class TriangleEdges;

/// float(rayForPixel(c, i, j).tMax) of every pixel (i, j), at j * width + i: the camera's frame
/// built once, not once per pixel.
void rayLengths(const Camera& c, std::vector<float>& out);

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
  /// Where pixel (i, j)'s ray crosses the triangle with corners c and edges e: its ray
  /// parameter t; false when it does not. (No scalar: a walker finds the scalar where it stands
  /// from the face it entered by.)
  bool crossing(int i, int j, const TriangleEdges& e, const double* const c[3], double& t) const;
  /// Depth of a camera-space point with respect to the eye's plane (perspective), for telling
  /// points in front of the eye from points behind it.
  static double depth(const double c[3]) { return c[2]; }

  int width = 0, height = 0;

private:
  double Eye[3], Shift[3], R[3], U[3], F[3]; // the camera's position, the eye's move from it
  bool Parallel = false;
  double Near = 0, SX = 1, SY = 1; // half extents of the view at depth 1 (perspective) or 0
  double CX = 0, CY = 0;           // the window's centre (Camera::windowCenter), in those units
  std::vector<double> Xs, Ys;
};

/// Crossings of a triangle (boundary faces, faces walkers are spawned on) are looked for up to
/// a pixel beyond its screen box; the exact crossing test decides.
constexpr double kSearchMargin = 1.0;

/// A pixel coordinate (already rounded) as an index clamped to [-1, n + 1], in double first:
/// boxes of triangles near the eye's plane are huge, or infinite.
inline int clampedIndex(double v, int n) { return int(std::max(-1.0, std::min(double(n) + 1.0, v))); }

/// Edge (p, q)'s line oriented from p to q, whatever their ids: computed for the endpoints in
/// id order and negated when they come the other way. Negation is exact, so its sides are
/// those of the line in id order with their signs flipped, bit for bit. A side is never zero:
/// where the ray meets the edge's line exactly it takes `zero`, 1e-300 for the line in id order
/// (oriented alike), as if the ray were displaced by an infinitesimal amount the same for all
/// edges. TetEdges and TriangleEdges take every line from here: the boundary projection and
/// every tetrahedron around an edge then see the same sides.
inline EdgeLine orientedLine(const ViewFrame& view, uint32_t idP, const double* p, uint32_t idQ, const double* q,
                             double& zero) {
  const bool flip = !(idP < idQ); // equal ids (a repeated vertex) count as reversed
  const EdgeLine e = flip ? view.edge(q, p) : view.edge(p, q);
  const double sign = flip ? -1.0 : 1.0;
  zero = sign * 1e-300;
  return {sign * e.a, sign * e.b, sign * e.c};
}

/// A triangle's three edge lines, (0, 1), (1, 2) and (2, 0), for all the pixel rays of its
/// screen box: computed once per triangle, where each pixel's crossing test used to compute
/// them again.
class TriangleEdges {
public:
  TriangleEdges(const ViewFrame& view, const uint32_t id[3], const double* const c[3]) {
    for (int q = 0; q < 3; ++q) L[q] = orientedLine(view, id[q], c[q], id[(q + 1) % 3], c[(q + 1) % 3], Zero[q]);
  }
  /// Crossing of the triangle by the ray (X, Y): the three sides share a sign. On a crossing,
  /// w gets the barycentric weights (summing to 1).
  bool cross(double X, double Y, double w[3]) const {
    const double s01 = side(0, X, Y), s12 = side(1, X, Y), s20 = side(2, X, Y);
    if (!((s01 > 0 && s12 > 0 && s20 > 0) || (s01 < 0 && s12 < 0 && s20 < 0))) return false;
    const double sum = s01 + s12 + s20;
    w[0] = s12 / sum;
    w[1] = s20 / sum;
    w[2] = s01 / sum;
    return true;
  }

private:
  double side(int q, double X, double Y) const {
    const double s = L[q].a * X + L[q].b * Y + L[q].c;
    return s != 0.0 ? s : Zero[q];
  }
  EdgeLine L[3];
  double Zero[3];
};

} // namespace gatun
