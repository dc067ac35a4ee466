// Splitting a mesh into spatially compact pieces: recursive bisection of tetrahedron centroids.
#pragma once
#include "gatun/Decoder.h"
#include "gatun/Mesh.h"

#include <cstdint>
#include <vector>

namespace gatun {

/// Assigns every tetrahedron to one of `pieces` pieces (pieceOf[t]) by recursive bisection:
/// each node splits its centroids at the plane, across the longest extent of their bounding
/// box, that gives each side tetrahedra in proportion to its pieces. Deterministic (ties by
/// cell id). `splits` receives the nodes in preorder. Requires 1 <= pieces <= tetCount.
void bisectMesh(const Mesh& mesh, uint32_t pieces, std::vector<uint32_t>& pieceOf,
                std::vector<PieceSplit>& splits);

} // namespace gatun
