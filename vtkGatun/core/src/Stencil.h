// Which decoded neighbours predict a new vertex's coordinates and point values. The stencil comes
// from the connectivity at the moment the vertex first appears, so encoder and decoder derive it
// identically; the predictor variant (a per-array choice stored in the file) says how to combine.
#pragma once
#include <cmath>
#include <cstdint>

namespace gatun {

enum class StencilKind : uint8_t {
  None = 0,          // nothing decoded yet: predict 0
  Previous = 1,      // v[0] = the previously decoded vertex
  Parallelogram = 2, // surface: triangle across edge (v0, v1) has third vertex v2
  FaceCentroid = 3,  // tetrahedron apex over a boundary face (v0, v1, v2)
  FaceOpposite = 4   // tetrahedron apex over face (v0, v1, v2) whose other tetrahedron has apex v3
};

struct Stencil {
  StencilKind kind = StencilKind::None;
  uint32_t v[4] = {0, 0, 0, 0};
};

/// Predictor variants (per array, chosen by the encoder by trial). Values are part of the format.
enum class Predictor : uint8_t {
  Extrapolate = 0, // parallelogram a+b-c; 2/3(a+b+c) - d (mirror of d through the face centroid)
  Average = 1,     // (a+b)/2; (a+b+c)/3
  Lattice = 2,     // a+b-c; a+b+c-2d (exact on the 5-tetrahedra split of a regular lattice for
                   // one of its face types)
  LinearFit = 3    // point values only: linear field fitted on tetrahedron (v0..v3), evaluated at
                   // the new vertex's decoded position; falls back to Extrapolate when degenerate
};
constexpr int kPredictorCount = 4;

/// Prediction of one component. get(i) returns the component at stencil vertex i; pos(i) the
/// position of stencil vertex i (i = 0..3) and pos(4) the new vertex (LinearFit only).
template <typename Get, typename Pos>
double predict(const Stencil& s, Predictor p, Get&& get, Pos&& pos) {
  switch (s.kind) {
    case StencilKind::None: return 0.0;
    case StencilKind::Previous: return get(0);
    case StencilKind::Parallelogram:
      return p == Predictor::Average ? 0.5 * (get(0) + get(1)) : get(0) + get(1) - get(2);
    case StencilKind::FaceCentroid: return (get(0) + get(1) + get(2)) / 3.0;
    case StencilKind::FaceOpposite: break;
  }
  const double a = get(0), b = get(1), c = get(2), d = get(3);
  if (p == Predictor::Average) return (a + b + c) / 3.0;
  if (p == Predictor::Lattice) return a + b + c - 2.0 * d;
  if (p == Predictor::LinearFit) {
    const double* P0 = pos(0); const double* P1 = pos(1); const double* P2 = pos(2);
    const double* P3 = pos(3); const double* X = pos(4);
    double e[3][3], r[3];
    for (int k = 0; k < 3; ++k) {
      e[0][k] = P1[k] - P0[k];
      e[1][k] = P2[k] - P0[k];
      e[2][k] = P3[k] - P0[k];
    }
    r[0] = b - a; r[1] = c - a; r[2] = d - a;
    // Solve e * g = r (Cramer); reject near-singular tetrahedra.
    double det = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) - e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
                 e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
    double scale = 0;
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) scale = scale > std::abs(e[i][k]) ? scale : std::abs(e[i][k]);
    if (std::abs(det) > 1e-9 * scale * scale * scale && std::isfinite(det)) {
      double g[3];
      for (int col = 0; col < 3; ++col) {
        double m[3][3];
        for (int i = 0; i < 3; ++i)
          for (int k = 0; k < 3; ++k) m[i][k] = (k == col) ? r[i] : e[i][k];
        g[col] = (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                  m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])) / det;
      }
      double v = a + g[0] * (X[0] - P0[0]) + g[1] * (X[1] - P0[1]) + g[2] * (X[2] - P0[2]);
      if (std::isfinite(v)) return v;
    }
  }
  return (2.0 / 3.0) * (a + b + c) - d;
}

} // namespace gatun
