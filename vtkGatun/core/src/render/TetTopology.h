// A tetrahedron's faces and edges as the ray caster numbers them, and the one question asked of
// them per pixel ray: which faces does the ray's line cross? From the ray's sides against the
// six edges (CameraSpace.h), a table answers it without a branch per face.
#pragma once
#include "CameraSpace.h"

#include <cstdint>

namespace gatun {
namespace tet {

/// Faces of tetrahedron (0,1,2,3) with the orientation induced by its vertex order: face k
/// omits vertex k.
constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
/// The six edges, in the order of EdgeLine arrays.
constexpr int kEdge[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
/// Face k's sides side(a, b), side(b, c), side(c, a), for kFace[k] = (a, b, c), as indices into
/// the oriented sides of edgeSides(): edge e (kEdge order) is e, its reverse 6 + e.
constexpr int kFaceSide[4][3] = {{3, 5, 6 + 4}, {2, 6 + 5, 6 + 1}, {0, 4, 6 + 2}, {1, 6 + 3, 6 + 0}};

/// For each sign pattern of the six sides (bit e set where side e is positive), the faces the
/// line crosses: those whose three sides share a sign.
struct CrossingTable {
  uint8_t mask[64] = {};
  constexpr CrossingTable() {
    for (int p = 0; p < 64; ++p)
      for (int k = 0; k < 4; ++k) {
        int positive = 0;
        for (int q = 0; q < 3; ++q) {
          const int e = kFaceSide[k][q];
          positive += e < 6 ? (p >> e) & 1 : 1 - ((p >> (e - 6)) & 1);
        }
        if (positive == 0 || positive == 3) mask[p] = uint8_t(mask[p] | (1 << k));
      }
  }
};
constexpr CrossingTable kCrossing;

/// The six edge lines, each for its endpoints in vertex-id order (what makes neighbours agree
/// bit for bit); bit e of `flip` set where that order is the reverse of kEdge[e].
inline void edgeLines(const ViewFrame& view, const uint32_t v[4], const double (*c)[3], EdgeLine e[6],
                      uint8_t& flip) {
  flip = 0;
  for (int k = 0; k < 6; ++k) {
    const int a = kEdge[k][0], b = kEdge[k][1];
    if (v[a] < v[b]) {
      e[k] = view.edge(c[a], c[b]);
    } else {
      e[k] = view.edge(c[b], c[a]);
      flip = uint8_t(flip | (1 << k));
    }
  }
}

/// Ray (x, y)'s sides against the six edges oriented as kEdge (sd[e]) and reversed (sd[6 + e]);
/// returns their sign pattern, the index of kCrossing.
inline int edgeSides(const EdgeLine e[6], uint8_t flip, double x, double y, double sd[12]) {
  int signs = 0;
  for (int k = 0; k < 6; ++k) {
    const double s = sideAt(e[k], x, y);
    sd[k] = (flip >> k) & 1 ? -s : s;
    sd[6 + k] = -sd[k];
    signs |= (sd[k] > 0 ? 1 : 0) << k;
  }
  return signs;
}

} // namespace tet
} // namespace gatun
