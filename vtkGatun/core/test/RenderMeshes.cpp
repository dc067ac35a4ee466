#include "RenderMeshes.h"
#include "TetGenRun.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace gatun {
namespace testing {

namespace {

void pushDouble(DataArray& a, double v) {
  const uint8_t* p = reinterpret_cast<const uint8_t*>(&v);
  a.bytes.insert(a.bytes.end(), p, p + sizeof v);
}

double getDouble(const DataArray& a, size_t i) {
  if (a.type == ScalarType::Float64) { double v; std::memcpy(&v, &a.bytes[8 * i], 8); return v; }
  if (a.type == ScalarType::Float32) { float v; std::memcpy(&v, &a.bytes[4 * i], 4); return v; }
  throw std::invalid_argument("Float32 / Float64 arrays only");
}

void setDouble(DataArray& a, size_t i, double v) { std::memcpy(&a.bytes[8 * i], &v, 8); }

const DataArray& findArray(const std::vector<DataArray>& arrays, const std::string& name) {
  for (const auto& a : arrays)
    if (a.name == name) return a;
  throw std::invalid_argument("no array " + name);
}

// The 5-tetrahedron splits of a hexahedron with corners numbered as in TestMeshes' latticeMesh:
// 0 (i,j,k) 1 (i+1,j,k) 2 (i+1,j+1,k) 3 (i,j+1,k), 4..7 the same at k+1.
const int kEven[5][4] = {{0, 1, 3, 4}, {1, 2, 3, 6}, {1, 4, 5, 6}, {3, 4, 6, 7}, {1, 3, 4, 6}};
const int kOdd[5][4] = {{0, 1, 2, 5}, {0, 2, 3, 7}, {0, 4, 5, 7}, {2, 5, 6, 7}, {0, 2, 5, 7}};

// Drops points no tetrahedron uses (point arrays follow).
void compactPoints(Mesh& m) {
  const size_t np = size_t(m.pointCount());
  std::vector<uint32_t> remap(np, UINT32_MAX);
  uint32_t next = 0;
  for (uint32_t v : m.tets)
    if (remap[v] == UINT32_MAX) remap[v] = 0; // mark used
  for (size_t p = 0; p < np; ++p)
    if (remap[p] != UINT32_MAX) remap[p] = next++;
  auto compact = [&](DataArray& a) {
    const size_t tb = a.components * scalarSize(a.type);
    std::vector<uint8_t> out(size_t(next) * tb);
    for (size_t p = 0; p < np; ++p)
      if (remap[p] != UINT32_MAX) std::memcpy(&out[remap[p] * tb], &a.bytes[p * tb], tb);
    a.bytes.swap(out);
  };
  compact(m.points);
  for (auto& a : m.pointData.arrays) compact(a);
  for (uint32_t& v : m.tets) v = remap[v];
}

} // namespace

std::vector<double> uniformAxis(double a, double b, int cells) {
  std::vector<double> xs(size_t(cells) + 1);
  for (int i = 0; i <= cells; ++i) xs[size_t(i)] = a + (b - a) * i / cells;
  xs.back() = b;
  return xs;
}

Mesh axisLattice(const LatticeSpec& spec, LatticeInfo* info) {
  const int ni = int(spec.xs.size()), nj = int(spec.ys.size()), nk = int(spec.zs.size());
  Mesh m;
  m.points.name = "Points";
  m.points.type = ScalarType::Float64;
  m.points.components = 3;
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) {
        pushDouble(m.points, spec.xs[size_t(i)]);
        pushDouble(m.points, spec.ys[size_t(j)]);
        pushDouble(m.points, spec.zs[size_t(k)]);
      }
  auto id = [&](int i, int j, int k) { return uint32_t((k * nj + j) * ni + i); };
  auto exists = [&](int i, int j, int k) {
    if (i < 0 || j < 0 || k < 0 || i + 1 >= ni || j + 1 >= nj || k + 1 >= nk) return false;
    return !spec.keepCell || spec.keepCell(i, j, k);
  };
  auto flipped = [&](int i, int j, int k) { return spec.flipSplit && spec.flipSplit(i, j, k); };
  LatticeInfo li;
  for (int k = 0; k + 1 < nk; ++k)
    for (int j = 0; j + 1 < nj; ++j)
      for (int i = 0; i + 1 < ni; ++i) {
        if (!exists(i, j, k)) continue;
        ++li.cells;
        const uint32_t c[8] = {id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k),
                               id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)};
        bool odd = ((i + j + k) & 1) != 0;
        if (flipped(i, j, k)) odd = !odd;
        for (const auto& t : odd ? kOdd : kEven)
          for (int v : t) m.tets.push_back(c[v]);
      }
  // Zero-volume fillers between a flipped cell and an unflipped neighbour (both split the shared
  // square along different diagonals; the flat tetrahedron on its 4 corners glues them).
  for (int k = 0; k + 1 < nk; ++k)
    for (int j = 0; j + 1 < nj; ++j)
      for (int i = 0; i + 1 < ni; ++i) {
        if (!exists(i, j, k) || !flipped(i, j, k)) continue;
        const int dirs[6][3] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
        for (const auto& d : dirs) {
          const int a = i + d[0], b = j + d[1], c = k + d[2];
          if (!exists(a, b, c) || flipped(a, b, c)) continue;
          // The shared face's corners, in cyclic order around the square.
          int axis = d[0] ? 0 : d[1] ? 1 : 2;
          int lo[3] = {i, j, k};
          if (d[axis] > 0) lo[axis] += 1;
          int e1[3] = {0, 0, 0}, e2[3] = {0, 0, 0};
          e1[(axis + 1) % 3] = 1;
          e2[(axis + 2) % 3] = 1;
          const uint32_t q0 = id(lo[0], lo[1], lo[2]);
          const uint32_t q1 = id(lo[0] + e1[0], lo[1] + e1[1], lo[2] + e1[2]);
          const uint32_t q2 = id(lo[0] + e1[0] + e2[0], lo[1] + e1[1] + e2[1], lo[2] + e1[2] + e2[2]);
          const uint32_t q3 = id(lo[0] + e2[0], lo[1] + e2[1], lo[2] + e2[2]);
          m.tets.insert(m.tets.end(), {q0, q1, q2, q3});
          ++li.flatFillers;
        }
      }
  compactPoints(m);
  if (info) *info = li;
  return m;
}

void addPointScalar(Mesh& m, const std::string& name, const Field& f) {
  DataArray a;
  a.name = name;
  a.type = ScalarType::Float64;
  for (uint32_t p = 0; p < m.pointCount(); ++p) {
    const auto x = pointOf(m, p);
    pushDouble(a, f(x[0], x[1], x[2]));
  }
  m.pointData.arrays.push_back(std::move(a));
  if (m.pointData.active[0] < 0) m.pointData.active[0] = int32_t(m.pointData.arrays.size() - 1);
}

void addCellScalar(Mesh& m, const std::string& name, const Field& f) {
  DataArray a;
  a.name = name;
  a.type = ScalarType::Float64;
  for (size_t t = 0; t < m.tetCount(); ++t) {
    double c[3] = {0, 0, 0};
    for (int k = 0; k < 4; ++k) {
      const auto x = pointOf(m, m.tets[4 * t + k]);
      for (int d = 0; d < 3; ++d) c[d] += 0.25 * x[d];
    }
    pushDouble(a, f(c[0], c[1], c[2]));
  }
  m.cellData.arrays.push_back(std::move(a));
  if (m.cellData.active[0] < 0) m.cellData.active[0] = int32_t(m.cellData.arrays.size() - 1);
}

std::vector<double> pointValues(const Mesh& m, const std::string& name) {
  const DataArray& a = findArray(m.pointData.arrays, name);
  std::vector<double> v(size_t(m.pointCount()));
  for (size_t p = 0; p < v.size(); ++p) v[p] = getDouble(a, p * a.components);
  return v;
}

std::vector<double> cellValues(const Mesh& m, const std::string& name) {
  const DataArray& a = findArray(m.cellData.arrays, name);
  std::vector<double> v(size_t(m.tetCount()));
  for (size_t t = 0; t < v.size(); ++t) v[t] = getDouble(a, t * a.components);
  return v;
}

std::array<double, 3> pointOf(const Mesh& m, uint32_t p) {
  return {getDouble(m.points, 3 * size_t(p)), getDouble(m.points, 3 * size_t(p) + 1),
          getDouble(m.points, 3 * size_t(p) + 2)};
}

namespace {
double signedVolume6(const Mesh& m, size_t t) {
  const auto a = pointOf(m, m.tets[4 * t]), b = pointOf(m, m.tets[4 * t + 1]), c = pointOf(m, m.tets[4 * t + 2]),
             d = pointOf(m, m.tets[4 * t + 3]);
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]},
               w[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
  return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0]);
}
} // namespace

double totalVolume(const Mesh& m, size_t* inverted) {
  double sum = 0;
  size_t inv = 0;
  for (size_t t = 0; t < m.tetCount(); ++t) {
    const double v = signedVolume6(m, t) / 6;
    sum += std::abs(v);
    if (v < 0) ++inv;
  }
  if (inverted) *inverted = inv;
  return sum;
}

double maxGradient(const Mesh& m, const std::vector<double>& s) {
  double best = 0;
  for (size_t t = 0; t < m.tetCount(); ++t) {
    const uint32_t* v = &m.tets[4 * t];
    const auto p0 = pointOf(m, v[0]);
    double M[3][3], rhs[3];
    for (int r = 0; r < 3; ++r) {
      const auto p = pointOf(m, v[r + 1]);
      for (int c = 0; c < 3; ++c) M[r][c] = p[c] - p0[c];
      rhs[r] = s[v[r + 1]] - s[v[0]];
    }
    // Solve M g = rhs by Cramer's rule; skip (near-)degenerate tetrahedra.
    auto det3 = [](double A[3][3]) {
      return A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) - A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
             A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
    };
    const double D = det3(M);
    double scale = 0;
    for (int r = 0; r < 3; ++r) scale = std::max(scale, M[r][0] * M[r][0] + M[r][1] * M[r][1] + M[r][2] * M[r][2]);
    if (!(std::abs(D) > 1e-13 * std::pow(scale, 1.5))) continue;
    double g[3];
    for (int c = 0; c < 3; ++c) {
      double A[3][3];
      for (int r = 0; r < 3; ++r)
        for (int q = 0; q < 3; ++q) A[r][q] = q == c ? rhs[r] : M[r][q];
      g[c] = det3(A) / D;
    }
    best = std::max(best, std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]));
  }
  return best;
}

void translateMesh(Mesh& m, const std::array<double, 3>& d) {
  if (m.points.type != ScalarType::Float64) throw std::invalid_argument("Float64 points only");
  for (size_t p = 0; p < m.pointCount(); ++p)
    for (int k = 0; k < 3; ++k) setDouble(m.points, 3 * p + k, getDouble(m.points, 3 * p + k) + d[size_t(k)]);
}

Camera translateCamera(Camera c, const std::array<double, 3>& d) {
  for (int k = 0; k < 3; ++k) {
    c.position[k] += d[size_t(k)];
    c.focalPoint[k] += d[size_t(k)];
  }
  return c;
}

Camera makeCamera(const std::array<double, 3>& eye, const std::array<double, 3>& focal,
                  const std::array<double, 3>& up, bool parallel, double size, int width, int height,
                  double nearClip, double farClip) {
  Camera c;
  for (int k = 0; k < 3; ++k) {
    c.position[k] = eye[size_t(k)];
    c.focalPoint[k] = focal[size_t(k)];
    c.viewUp[k] = up[size_t(k)];
  }
  c.parallel = parallel;
  if (parallel) c.parallelScale = size;
  else c.viewAngle = size;
  c.width = width;
  c.height = height;
  c.nearClip = nearClip;
  c.farClip = farClip;
  return c;
}

double smoothField(double x, double y, double z) {
  return 0.5 + 0.35 * std::sin(2.1 * x + 0.3) * std::cos(1.7 * y - 0.2) + 0.3 * (z - 0.5);
}

Mesh boxSx(int n) {
  LatticeSpec spec;
  spec.xs = spec.ys = spec.zs = uniformAxis(0, 1, n);
  Mesh m = axisLattice(spec);
  addPointScalar(m, "s", [](double x, double, double) { return x; });
  addCellScalar(m, "c", [](double x, double, double) { return x; });
  return m;
}

AlignedLattice pixelAlignedLattice(int axis, int pixels) {
  // Pixel size 1/32; pixel centres at multiples of 1/32 from 0 to (pixels - 1) / 32 laterally.
  const double span = pixels / 32.0;
  const int lateralCells = int(std::lround(span * 16)) + 2; // spacing 1/16, one cell of overhang
  const std::vector<double> lateral = uniformAxis(-1.0 / 16, span + 1.0 / 16, lateralCells);
  const std::vector<double> depth = uniformAxis(0, 1, 4);
  LatticeSpec spec;
  spec.xs = axis == 0 ? depth : lateral;
  spec.ys = axis == 1 ? depth : lateral;
  spec.zs = axis == 2 ? depth : lateral;
  AlignedLattice out;
  out.mesh = axisLattice(spec);
  addPointScalar(out.mesh, "s", smoothField);
  addCellScalar(out.mesh, "c", smoothField);
  const double c = (pixels - 1) / 64.0; // lateral camera coordinate: pixel i's centre at i / 32
  std::array<double, 3> eye{c, c, c}, focal{c, c, c}, up{0, 0, 1};
  eye[size_t(axis)] = 3;
  focal[size_t(axis)] = 0;
  if (axis == 2) up = {0, 1, 0};
  out.camera = makeCamera(eye, focal, up, true, pixels / 64.0, pixels, pixels, 1e-3, 10);
  return out;
}

namespace {
Mesh carved(int n, const std::function<bool(int, int, int)>& keep) {
  LatticeSpec spec;
  spec.xs = spec.ys = spec.zs = uniformAxis(0, 1, n);
  spec.keepCell = keep;
  Mesh m = axisLattice(spec);
  addPointScalar(m, "s", smoothField);
  addCellScalar(m, "c", smoothField);
  return m;
}
} // namespace

Mesh boxWithTunnel(int n) {
  const int a = 3 * n / 8, b = 5 * n / 8;
  return carved(n, [=](int i, int j, int) { return !(i >= a && i < b && j >= a && j < b); });
}

Mesh boxWithCavity(int n) {
  const int a = 3 * n / 8, b = 5 * n / 8;
  return carved(n, [=](int i, int j, int k) { return !(i >= a && i < b && j >= a && j < b && k >= a && k < b); });
}

Mesh nestedShells(int n) {
  return carved(n, [=](int i, int j, int k) {
    const int layer = std::min({i, j, k, n - 1 - i, n - 1 - j, n - 1 - k});
    return layer == 0 || layer == 2;
  });
}

double badTetField(double x, double y, double z) { return 0.2 + 0.5 * x + 0.3 * y - 0.4 * z; }

Mesh badTetBox(BadTetInfo* info) {
  const double thin = 1e-5;
  LatticeSpec spec;
  spec.xs = {0, 0.25, 0.5, 0.5 + thin, 0.75, 1};
  spec.ys = {0, 0.3, 0.5, 0.5 + thin, 0.7, 1};
  spec.zs = {0, 0.25, 0.5, 0.75, 1};
  // Cell (1,1,1) = [0.25,0.5] x [0.3,0.5] x [0.25,0.5] is split the other way round.
  spec.flipSplit = [](int i, int j, int k) { return i == 1 && j == 1 && k == 1; };
  LatticeInfo li;
  Mesh m = axisLattice(spec, &li);
  BadTetInfo bi;
  bi.flat = li.flatFillers;
  const int ni = 6, nj = 6;
  auto id = [&](int i, int j, int k) { return uint32_t((k * nj + j) * ni + i); }; // nothing was compacted
  // Lift the corner (0.5, 0.3, 0.5) of the flipped cell's top face by 2.5e-4 toward the cell
  // above, (1,1,2): that cell's split (even parity) has its bottom diagonal through this corner,
  // so the filler on that face becomes a positive sliver between the two diagonals' triangles.
  const uint32_t lifted = id(2, 1, 2);
  {
    double z;
    std::memcpy(&z, &m.points.bytes[(3 * size_t(lifted) + 2) * 8], 8);
    z += 2.5e-4;
    std::memcpy(&m.points.bytes[(3 * size_t(lifted) + 2) * 8], &z, 8);
  }
  const size_t fillersBegin = m.tetCount() - li.flatFillers;
  for (size_t t = fillersBegin; t < m.tetCount(); ++t)
    if (signedVolume6(m, t) != 0) { ++bi.sliver; --bi.flat; } // the others stay exactly flat
  // Thin slab / needle tetrahedra: cells whose x or y extent is the thin interval.
  for (size_t t = 0; t < fillersBegin; ++t) {
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int k = 0; k < 4; ++k) {
      const auto p = pointOf(m, m.tets[4 * t + k]);
      for (int d = 0; d < 3; ++d) { lo[d] = std::min(lo[d], p[d]); hi[d] = std::max(hi[d], p[d]); }
    }
    const int thinAxes = int(hi[0] - lo[0] < 1e-4) + int(hi[1] - lo[1] < 1e-4);
    if (thinAxes == 2) ++bi.needle;
    else if (thinAxes == 1) ++bi.thinSlab;
  }
  // Invert every third tetrahedron (fillers included).
  for (size_t t = 0; t < m.tetCount(); t += 3) {
    std::swap(m.tets[4 * t], m.tets[4 * t + 1]);
    ++bi.inverted;
  }
  // Degenerate extras: a repeated vertex, and one point four times.
  m.tets.insert(m.tets.end(), {id(1, 1, 1), id(1, 1, 1), id(2, 1, 1), id(1, 2, 2)});
  m.tets.insert(m.tets.end(), {id(4, 4, 3), id(4, 4, 3), id(4, 4, 3), id(4, 4, 3)});
  bi.repeated = 2;
  addPointScalar(m, "s", badTetField);
  addCellScalar(m, "c", badTetField);
  if (info) *info = bi;
  return m;
}

double offsetField(double x, double y, double z) {
  return 0.5 + 0.4 * std::sin(9 * x + 0.5) * std::cos(7 * y) + 0.6 * (z - 0.25);
}

Mesh offsetLattice(double offset, int n, double h) {
  LatticeSpec spec;
  spec.xs = spec.ys = spec.zs = uniformAxis(0, n * h, n);
  Mesh m = axisLattice(spec);
  addPointScalar(m, "s", offsetField);
  addCellScalar(m, "c", offsetField);
  if (offset != 0) translateMesh(m, {offset, offset, offset});
  return m;
}

TransferFunction testTransferFunction(double unitDistance) {
  TransferFunction tf;
  tf.colorX = {0, 0.5, 1};
  tf.colorRGB = {{0.9, 0.15, 0.1}, {0.1, 0.85, 0.25}, {0.2, 0.3, 1.0}};
  tf.opacityX = {0, 0.15, 0.3, 0.62, 0.8, 1};
  tf.opacity = {0.05, 0.9, 0.1, 0.7, 0.0, 0.4};
  tf.unitDistance = unitDistance;
  return tf;
}

Mesh tetgenMesh(const std::string& poly, const std::string& switches, double scale, const std::string& workDir,
                const std::string& name, std::string* error) {
  TetGenOutput out;
  if (!runTetGen(poly, switches, workDir, name, out, error)) return Mesh{};
  Mesh m;
  m.points.name = "Points";
  m.points.type = ScalarType::Float64;
  m.points.components = 3;
  for (double x : out.xyz) pushDouble(m.points, scale * x);
  m.tets = std::move(out.tets);
  addPointScalar(m, "s", smoothField);
  addCellScalar(m, "c", smoothField);
  return m;
}

} // namespace testing
} // namespace gatun
