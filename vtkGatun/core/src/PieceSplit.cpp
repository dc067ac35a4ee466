#include "PieceSplit.h"

#include "TetGeometry.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

namespace gatun {
namespace {

/// Midway between the two sides' nearest centroids; where that is not a number (a side's
/// centroid is NaN, or they are infinities of both signs) a finite one of them, else 0: the
/// plane only orders the pieces for rendering (FORMAT.md §11.4), and meshes with such
/// coordinates have no order to respect.
double planeBetween(double below, double above) {
  const double mid = below + (above - below) / 2;
  if (!std::isnan(mid)) return mid;
  return std::isfinite(below) ? below : std::isfinite(above) ? above : 0.0;
}

struct Bisector {
  const std::vector<std::array<double, 3>>& Centroid;
  std::vector<uint32_t>& PieceOf;
  std::vector<PieceSplit>& Splits;

  // tets[lo, hi) get pieces [first, first + count).
  void split(std::vector<uint32_t>& tets, size_t lo, size_t hi, uint32_t first, uint32_t count) {
    if (count == 1) {
      for (size_t i = lo; i < hi; ++i) PieceOf[tets[i]] = first;
      return;
    }
    const int axis = longestAxis(tets, lo, hi);
    const uint32_t left = count / 2;
    // Tetrahedra in proportion to pieces, at least one per piece on each side.
    size_t k = lo + size_t((unsigned __int128)(hi - lo) * left / count);
    k = std::clamp(k, lo + left, hi - (count - left));
    // An ordering also where centroids are NaN (a NaN coordinate): those sort after every
    // other, among themselves by cell id. A comparison that is not one (NaN equivalent to
    // everything) is undefined behaviour for nth_element.
    auto less = [&](uint32_t a, uint32_t b) {
      const double ca = Centroid[a][axis], cb = Centroid[b][axis];
      const bool na = std::isnan(ca), nb = std::isnan(cb);
      if (na || nb) return na == nb ? a < b : nb;
      return ca < cb || (ca == cb && a < b);
    };
    std::nth_element(tets.begin() + lo, tets.begin() + k, tets.begin() + hi, less);
    const double below = Centroid[*std::max_element(tets.begin() + lo, tets.begin() + k, less)][axis];
    const double above = Centroid[tets[k]][axis];
    PieceSplit node;
    node.axis = uint8_t(axis);
    node.leftPieces = left;
    node.plane = planeBetween(below, above);
    Splits.push_back(node);
    split(tets, lo, k, first, left);
    split(tets, k, hi, first + left, count - left);
  }

  int longestAxis(const std::vector<uint32_t>& tets, size_t lo, size_t hi) const {
    double mn[3] = {1e308, 1e308, 1e308}, mx[3] = {-1e308, -1e308, -1e308};
    for (size_t i = lo; i < hi; ++i)
      for (int c = 0; c < 3; ++c) {
        mn[c] = std::min(mn[c], Centroid[tets[i]][c]);
        mx[c] = std::max(mx[c], Centroid[tets[i]][c]);
      }
    int best = 0;
    for (int c = 1; c < 3; ++c)
      if (mx[c] - mn[c] > mx[best] - mn[best]) best = c;
    return best;
  }
};

} // namespace

void bisectMesh(const Mesh& mesh, uint32_t pieces, std::vector<uint32_t>& pieceOf,
                std::vector<PieceSplit>& splits) {
  const size_t nt = mesh.tetCount();
  std::vector<uint32_t> identity(mesh.pointCount());
  for (size_t p = 0; p < identity.size(); ++p) identity[p] = uint32_t(p);
  std::vector<double> pos;
  dispatchPositions(mesh.points, identity, pos);
  std::vector<std::array<double, 3>> centroid(nt);
  for (size_t t = 0; t < nt; ++t)
    for (int c = 0; c < 3; ++c) {
      double sum = 0;
      for (int k = 0; k < 4; ++k) sum += pos[3 * size_t(mesh.tets[4 * t + k]) + c];
      centroid[t][c] = sum / 4;
    }
  std::vector<uint32_t> order(nt);
  for (size_t t = 0; t < nt; ++t) order[t] = uint32_t(t);
  identity.clear();
  pieceOf.assign(nt, 0);
  splits.clear();
  Bisector b{centroid, pieceOf, splits};
  b.split(order, 0, nt, 0, pieces);
}

} // namespace gatun
