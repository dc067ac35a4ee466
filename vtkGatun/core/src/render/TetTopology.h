// A tetrahedron's faces and edges as the ray caster numbers them, and the one question asked of
// them per pixel ray: which faces does the ray's line cross? From the ray's sides against the
// six edges (CameraSpace.h), a table answers it without a branch per face.
#pragma once
#include "CameraSpace.h"

#include <cstdint>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace gatun {
namespace tet {

/// Faces of tetrahedron (0,1,2,3) with the orientation induced by its vertex order: face k
/// omits vertex k.
constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
/// The six edges, in the order of TetEdges' arrays.
constexpr int kEdge[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
/// Where face k's sides come from: side (a, b), (b, c) or (c, a) of kFace[k] = (a, b, c), the
/// q-th, is kFaceSign[k][q] times side kFaceEdge[k][q] of the six (each edge lies on two faces,
/// once in either direction).
constexpr int kFaceEdge[4][3] = {{3, 5, 4}, {2, 5, 1}, {0, 4, 2}, {1, 3, 0}};
constexpr double kFaceSign[4][3] = {{1, 1, -1}, {1, -1, -1}, {1, 1, -1}, {1, -1, -1}};

/// For each sign pattern of the six sides (bit e set where side e is positive), the faces the
/// line crosses: those whose three sides share a sign.
struct CrossingTable {
  uint8_t mask[64] = {};
  constexpr CrossingTable() {
    for (int p = 0; p < 64; ++p)
      for (int k = 0; k < 4; ++k) {
        int positive = 0;
        for (int q = 0; q < 3; ++q) positive += ((p >> kFaceEdge[k][q]) & 1) == (kFaceSign[k][q] > 0 ? 1 : 0) ? 1 : 0;
        if (positive == 0 || positive == 3) mask[p] = uint8_t(mask[p] | (1 << k));
      }
  }
};
constexpr CrossingTable kCrossing;

/// A tetrahedron's six edge lines oriented as kEdge (orientedLine(): what makes neighbours agree
/// bit for bit). One array per coefficient: the six sides are then six independent
/// multiply-adds, with no branch on the orientation.
struct TetEdges {
  alignas(16) double a[6];
  alignas(16) double b[6];
  alignas(16) double c[6];
  alignas(16) double zero[6];
  TetEdges(const ViewFrame& view, const uint32_t v[4], const double (*p)[3]) {
    for (int k = 0; k < 6; ++k) {
      const int i = kEdge[k][0], j = kEdge[k][1];
      const EdgeLine e = orientedLine(view, v[i], p[i], v[j], p[j], zero[k]);
      a[k] = e.a;
      b[k] = e.b;
      c[k] = e.c;
    }
  }
  /// Ray (x, y)'s sides against the six edges; returns their sign pattern (bit e set where side
  /// e is positive), the index of kCrossing.
  int sides(double x, double y, double sd[6]) const {
    int signs = 0;
#if defined(__SSE2__)
    // Two at a time: the same operations in the same order as the scalar loop below (the core
    // is built with -ffp-contract=off), so the same bits, with a third of its instructions.
    const __m128d X = _mm_set1_pd(x), Y = _mm_set1_pd(y), zeros = _mm_setzero_pd();
    for (int k = 0; k < 6; k += 2) {
      __m128d s = _mm_add_pd(_mm_add_pd(_mm_mul_pd(_mm_load_pd(a + k), X), _mm_mul_pd(_mm_load_pd(b + k), Y)),
                             _mm_load_pd(c + k));
      const __m128d isZero = _mm_cmpeq_pd(s, zeros);
      s = _mm_or_pd(_mm_and_pd(isZero, _mm_load_pd(zero + k)), _mm_andnot_pd(isZero, s));
      _mm_storeu_pd(sd + k, s);
      signs |= _mm_movemask_pd(_mm_cmpgt_pd(s, zeros)) << k;
    }
#else
    for (int k = 0; k < 6; ++k) {
      const double s = a[k] * x + b[k] * y + c[k];
      sd[k] = s != 0.0 ? s : zero[k];
      signs |= (sd[k] > 0 ? 1 : 0) << k;
    }
#endif
    return signs;
  }
  /// Where the ray with sides sd crosses face k (a, b, c): the weights of a, b and c,
  /// side(b, c) : side(c, a) : side(a, b) (CameraSpace.h), with one division, not three.
  static void faceWeights(int k, const double sd[6], double w[3]) {
    double s[3];
    const double inv = 1.0 / faceSides(k, sd, s);
    weigh(s, inv, w);
  }
  /// faceWeights() of faces k and m, with one division instruction for both: a walker's step
  /// needs the weights where it enters and where it leaves, and the division is the longest
  /// link of the step's chain. Each lane divides as the scalar division does: the same bits.
  static void faceWeights(int k, int m, const double sd[6], double wk[3], double wm[3]) {
    double sk[3], sm[3];
    const double sumK = faceSides(k, sd, sk), sumM = faceSides(m, sd, sm);
#if defined(__SSE2__)
    alignas(16) double inv[2];
    _mm_store_pd(inv, _mm_div_pd(_mm_set1_pd(1.0), _mm_set_pd(sumM, sumK)));
    weigh(sk, inv[0], wk);
    weigh(sm, inv[1], wm);
#else
    weigh(sk, 1.0 / sumK, wk);
    weigh(sm, 1.0 / sumM, wm);
#endif
  }

private:
  /// Face k's sides side(a, b), side(b, c), side(c, a), and their sum.
  static double faceSides(int k, const double sd[6], double s[3]) {
    s[0] = kFaceSign[k][0] * sd[kFaceEdge[k][0]];
    s[1] = kFaceSign[k][1] * sd[kFaceEdge[k][1]];
    s[2] = kFaceSign[k][2] * sd[kFaceEdge[k][2]];
    return s[0] + s[1] + s[2];
  }
  static void weigh(const double s[3], double inv, double w[3]) {
    w[0] = s[1] * inv;
    w[1] = s[2] * inv;
    w[2] = s[0] * inv;
  }
};

} // namespace tet
} // namespace gatun
