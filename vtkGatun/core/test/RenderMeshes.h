// Hard-case meshes (and matching cameras) for the renderer tests, in plain C++.
// All lattices are axis aligned, Float64 points, split 5 tetrahedra per hexahedron with the split
// alternating by cell parity (so faces between cells match), like TestMeshes' latticeMesh.
// Point arrays are Float64 so the reference and the stream see the very same double values.
#pragma once
#include "gatun/Mesh.h"
#include "gatun/Render.h"

#include <array>
#include <functional>
#include <string>
#include <vector>

namespace gatun {
namespace testing {

/// cells + 1 evenly spaced coordinates from a to b (a + (b - a) i / cells).
std::vector<double> uniformAxis(double a, double b, int cells);

struct LatticeSpec {
  std::vector<double> xs, ys, zs; // increasing point coordinates along each axis
  /// Which cells exist (empty: all). Removed cells leave holes; unused points are dropped.
  std::function<bool(int i, int j, int k)> keepCell;
  /// Cells split the other way round: their 6 faces then disagree with every neighbour's
  /// diagonals, and a zero-volume tetrahedron (the 4 corners of the face) fills each shared face.
  std::function<bool(int i, int j, int k)> flipSplit;
};

struct LatticeInfo {
  size_t cells = 0, flatFillers = 0;
};
Mesh axisLattice(const LatticeSpec& spec, LatticeInfo* info = nullptr);

using Field = std::function<double(double x, double y, double z)>;
/// Appends a Float64 point array (value at each point) / cell array (value at each centroid).
void addPointScalar(Mesh& m, const std::string& name, const Field& f);
void addCellScalar(Mesh& m, const std::string& name, const Field& f);
/// A named point / cell array's first component as doubles (what TetStream hands out).
std::vector<double> pointValues(const Mesh& m, const std::string& name);
std::vector<double> cellValues(const Mesh& m, const std::string& name);
std::array<double, 3> pointOf(const Mesh& m, uint32_t p);
/// Sum of |volume| over the tetrahedra, and the number with negative orientation.
double totalVolume(const Mesh& m, size_t* inverted = nullptr);
/// Largest |grad s| over the tetrahedra of the linear interpolant of point values s.
double maxGradient(const Mesh& m, const std::vector<double>& s);

/// Adds d to every point (Float64 points only) / to a camera's position and focal point.
void translateMesh(Mesh& m, const std::array<double, 3>& d);
Camera translateCamera(Camera c, const std::array<double, 3>& d);

/// A camera looking from eye at focal. parallel: `size` is parallelScale; else the view angle.
Camera makeCamera(const std::array<double, 3>& eye, const std::array<double, 3>& focal,
                  const std::array<double, 3>& up, bool parallel, double size, int width, int height,
                  double nearClip = 1e-3, double farClip = 100);

// ---- The hard cases. Each has a point array "s" (Float64) and a cell array "c" (Float64). ----

/// (a) The box [0,1]^3 with s = x (cells per side n); c = x of the centroid.
Mesh boxSx(int cellsPerSide);

/// (b) A lattice whose vertices sit exactly on pixel centres of `camera`, a parallel camera
/// looking along -axis (0 = x, 1 = y, 2 = z). Pixel size 1/32 over `pixels` x `pixels`, lattice
/// spacing 2 pixels across the view, so rays run through vertices and along edges and faces.
/// The lattice overhangs the viewport on every side: no silhouette falls on a pixel centre.
/// Everything is dyadic, so the ray arithmetic is exact. s is smooth and non-linear.
struct AlignedLattice {
  Mesh mesh;
  Camera camera;
};
AlignedLattice pixelAlignedLattice(int axis, int pixels = 32);

/// (c) Non-convex shapes in [0,1]^3 from an n^3 lattice with cells removed (s, c smooth).
Mesh boxWithTunnel(int n = 8);  // cells with i, j in [3n/8, 5n/8) removed: a tunnel along z
Mesh boxWithCavity(int n = 8);  // cells with i, j, k in [3n/8, 5n/8) removed: a closed cavity
Mesh nestedShells(int n = 10);  // cell layers 0 and 2 kept (layer = distance to the outside):
                                // two shells, the inner one floating inside the outer one

/// (d) The box [0,1]^3 with bad tetrahedra mixed in, covering exactly the same domain:
/// thin slabs (1e-5 thick) of sliver-like tetrahedra, a column of needles (1e-5 x 1e-5 x 0.25),
/// one interior cell split the other way with 6 zero-volume filler tetrahedra, one filler lifted
/// into a true sliver (4 nearly coplanar vertices, long edges), every third tetrahedron inverted
/// (two vertices swapped), and two tetrahedra with repeated vertices. s, c linear: s = 0.2 + 0.5 x
/// + 0.3 y - 0.4 z, so any tiling of the box gives the same image as a plain lattice.
struct BadTetInfo {
  size_t flat = 0, sliver = 0, thinSlab = 0, needle = 0, inverted = 0, repeated = 0;
};
Mesh badTetBox(BadTetInfo* info = nullptr);
/// The linear field of badTetBox.
double badTetField(double x, double y, double z);

/// (e) [0, n h]^3 (h dyadic), translated by `offset` in every coordinate; s, c computed from the
/// untranslated coordinates so every offset carries the same values.
Mesh offsetLattice(double offset, int n = 8, double h = 1.0 / 16);
double offsetField(double x, double y, double z); // of the untranslated coordinates

/// The smooth field used by (b) and (c).
double smoothField(double x, double y, double z);

/// A transfer function with colour nodes at 0, 0.5, 1 and opacity nodes that are not colour
/// nodes (0.15, 0.3, 0.62, 0.8), opacity from 0 to 0.9, unitDistance as given.
TransferFunction testTransferFunction(double unitDistance = 0.25);

/// (f) TetGen's quality mesh of a piecewise linear complex (TetGenShapes.h), from runTetGen
/// (TetGenRun.h) with `switches` in workDir, every coordinate times `scale`; point array "s" and cell array "c" smooth. Empty, with *error set, when tetgen is
/// missing or its output does not parse.
Mesh tetgenMesh(const std::string& poly, const std::string& switches, double scale, const std::string& workDir,
                const std::string& name, std::string* error);

} // namespace testing
} // namespace gatun
