#include "MeshAnalysis.h"

#include <algorithm>

namespace gatun {
namespace {

inline void sort3(uint32_t& a, uint32_t& b, uint32_t& c) {
  if (a > b) std::swap(a, b);
  if (b > c) std::swap(b, c);
  if (a > b) std::swap(a, b);
}

inline bool faceLess(const FaceRecord& x, const FaceRecord& y) {
  if (x.a != y.a) return x.a < y.a;
  if (x.b != y.b) return x.b < y.b;
  if (x.c != y.c) return x.c < y.c;
  return x.tet < y.tet;
}

inline bool sameFace(const FaceRecord& x, const FaceRecord& y) { return x.a == y.a && x.b == y.b && x.c == y.c; }

} // namespace

bool repeatsVertex(const uint32_t* t) {
  return t[0] == t[1] || t[0] == t[2] || t[0] == t[3] || t[1] == t[2] || t[1] == t[3] || t[2] == t[3];
}

void TetAdjacency::build(const std::vector<uint32_t>& tets, const std::vector<uint8_t>& skip) {
  const size_t n = tets.size() / 4;
  Faces.clear();
  Faces.reserve(4 * n);
  static const int opp[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
  for (size_t t = 0; t < n; ++t) {
    if (skip[t]) continue;
    const uint32_t* v = &tets[4 * t];
    for (const auto& f : opp) {
      FaceRecord r{v[f[0]], v[f[1]], v[f[2]], uint32_t(t)};
      sort3(r.a, r.b, r.c);
      Faces.push_back(r);
    }
  }
  std::sort(Faces.begin(), Faces.end(), faceLess);
  Boundary.clear();
  OverTwo = false;
  for (size_t i = 0; i < Faces.size();) {
    size_t j = i + 1;
    while (j < Faces.size() && sameFace(Faces[i], Faces[j])) ++j;
    if (j - i == 1) Boundary.push_back(Faces[i]);
    if (j - i > 2) OverTwo = true;
    i = j;
  }
  // Boundary triangles in original tetrahedron order: seeds then start where the input starts.
  std::stable_sort(Boundary.begin(), Boundary.end(), [](const FaceRecord& x, const FaceRecord& y) { return x.tet < y.tet; });
}

std::pair<const FaceRecord*, const FaceRecord*> TetAdjacency::find(uint32_t a, uint32_t b, uint32_t c) const {
  sort3(a, b, c);
  FaceRecord key{a, b, c, 0};
  auto lo = std::lower_bound(Faces.begin(), Faces.end(), key, faceLess);
  auto hi = lo;
  while (hi != Faces.end() && sameFace(*hi, key)) ++hi;
  return {Faces.data() + (lo - Faces.begin()), Faces.data() + (hi - Faces.begin())};
}

void SurfaceAdjacency::build(const std::vector<FaceRecord>& tris) {
  Edges.clear();
  Edges.reserve(3 * tris.size());
  for (size_t i = 0; i < tris.size(); ++i) {
    const FaceRecord& t = tris[i]; // sorted a < b < c
    Edges.push_back({t.a, t.b, uint32_t(i)});
    Edges.push_back({t.b, t.c, uint32_t(i)});
    Edges.push_back({t.a, t.c, uint32_t(i)});
  }
  auto less = [](const EdgeRecord& x, const EdgeRecord& y) {
    return x.a != y.a ? x.a < y.a : x.b != y.b ? x.b < y.b : x.tri < y.tri;
  };
  std::sort(Edges.begin(), Edges.end(), less);
  Irregular = false;
  for (size_t i = 0; i < Edges.size();) {
    size_t j = i + 1;
    while (j < Edges.size() && Edges[j].a == Edges[i].a && Edges[j].b == Edges[i].b) ++j;
    if (j - i != 2) Irregular = true;
    i = j;
  }
}

std::pair<const EdgeRecord*, const EdgeRecord*> SurfaceAdjacency::find(uint32_t a, uint32_t b) const {
  if (a > b) std::swap(a, b);
  EdgeRecord key{a, b, 0};
  auto lo = std::lower_bound(Edges.begin(), Edges.end(), key, [](const EdgeRecord& x, const EdgeRecord& y) {
    return x.a != y.a ? x.a < y.a : x.b != y.b ? x.b < y.b : x.tri < y.tri;
  });
  auto hi = lo;
  while (hi != Edges.end() && hi->a == a && hi->b == b) ++hi;
  return {Edges.data() + (lo - Edges.begin()), Edges.data() + (hi - Edges.begin())};
}

} // namespace gatun
