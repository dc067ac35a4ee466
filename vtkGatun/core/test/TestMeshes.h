// Meshes for the core tests, made here in plain C++ (no VTK): lattice grids split 5 tetrahedra
// per hexahedron like vtkDataSetTriangleFilter's output, and the edge cases the codec must keep.
#pragma once
#include "gatun/Mesh.h"

#include <cstdint>
#include <random>
#include <vector>

namespace gatun {
namespace testing {

/// ni x nj x nk points, warped so coordinates are not exactly representable; 5 tets per cell.
Mesh latticeMesh(int ni, int nj, int nk, bool doubles, uint32_t seed = 1);
/// Adds point arrays of every numeric type (1, 3 and 9 components), an unnamed array, component
/// names, cell arrays, field data (numeric + strings) and active attributes.
void addAllArrayKinds(Mesh& m, uint32_t seed = 2);
/// Shuffles point order and cell order and rotates each cell's vertex tuple (keeping geometry).
void shuffleOrder(Mesh& m, uint32_t seed = 3);
/// Concatenates b into a (separate components).
void append(Mesh& a, const Mesh& b);
Mesh singleTet();
Mesh emptyMesh();

/// Canonical form for comparing meshes decoded without the original order: points and cells
/// sorted by their bytes, each cell's vertices rotated to a fixed representative of its orientation.
Mesh canonical(const Mesh& m);
/// Point p's coordinates and every point value, bytes in order: what canonical() sorts by.
std::vector<uint8_t> pointKey(const Mesh& m, size_t p);

} // namespace testing
} // namespace gatun
