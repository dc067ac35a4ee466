// Small helpers shared by encoder and decoder: exact conversion of coordinates to double, the
// orientation sign of a tetrahedron, vertex permutations, the reference ids of the order coder.
#pragma once
#include "Stencil.h"
#include "gatun/Mesh.h"

#include <cstdint>
#include <vector>

namespace gatun {

/// positions[3*d + k] = coordinate k of original point origOf[d], as double (exact for float32,
/// float64 and integers up to 2^53).
void dispatchPositions(const DataArray& points, const std::vector<uint32_t>& origOf, std::vector<double>& positions);
void computeBounds(const std::vector<double>& positions, double bounds[6]);

/// Sign (-1, 0, +1) of the signed volume of tetrahedron v (decode ids) from double positions.
/// Encoder and decoder evaluate the same expression on the same doubles (contraction is off).
int volumeSign(const double* p0, const double* p1, const double* p2, const double* p3);
int volumeSign(const std::vector<double>& positions, const uint32_t v[4]);

/// Parity (0 even, 1 odd) of the permutation taking tuple `from` to tuple `to` (same 4 ids).
unsigned permutationParity(const uint32_t from[4], const uint32_t to[4]);

/// `v` sorted by original point id (origOf: decode id -> original id).
void sortByOriginal(const uint32_t v[4], const std::vector<uint32_t>& origOf, uint32_t sorted[4]);

/// The already-known original id the point-order coder takes a difference from.
uint32_t orderReference(const Stencil& s, const std::vector<uint32_t>& origOf, size_t d);

} // namespace gatun
