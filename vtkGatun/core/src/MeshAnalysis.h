// Encoder-side adjacency of the input mesh, in original point ids: which tetrahedra share each
// face, which faces are on the boundary, which boundary triangles share each edge. The decoder
// never builds any of this; it learns adjacency from the stream.
#pragma once
#include <cstdint>
#include <utility>
#include <vector>

namespace gatun {

struct FaceRecord {
  uint32_t a, b, c; // sorted original point ids
  uint32_t tet;
};

struct EdgeRecord {
  uint32_t a, b; // sorted
  uint32_t tri;  // index into the boundary triangle list
};

/// A tetrahedron is degenerate for the peeling coder when it repeats a point index.
bool repeatsVertex(const uint32_t* t);

class TetAdjacency {
public:
  /// `skip[t]` marks tetrahedra left out of the peeling (coded raw).
  void build(const std::vector<uint32_t>& tets, const std::vector<uint8_t>& skip);
  /// All records of face (a, b, c), any vertex order.
  std::pair<const FaceRecord*, const FaceRecord*> find(uint32_t a, uint32_t b, uint32_t c) const;
  const std::vector<FaceRecord>& boundary() const { return Boundary; }
  bool hasFacesOverTwo() const { return OverTwo; }

private:
  std::vector<FaceRecord> Faces;
  std::vector<FaceRecord> Boundary;
  bool OverTwo = false;
};

class SurfaceAdjacency {
public:
  void build(const std::vector<FaceRecord>& triangles);
  std::pair<const EdgeRecord*, const EdgeRecord*> find(uint32_t a, uint32_t b) const;
  /// Some edge is not shared by exactly two boundary triangles (non-manifold surface).
  bool irregular() const { return Irregular; }

private:
  std::vector<EdgeRecord> Edges;
  bool Irregular = false;
};

} // namespace gatun
