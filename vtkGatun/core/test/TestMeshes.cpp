#include "TestMeshes.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>

namespace gatun {
namespace testing {

namespace {
template <typename T> void pushValue(DataArray& a, T v) {
  const uint8_t* p = reinterpret_cast<const uint8_t*>(&v);
  a.bytes.insert(a.bytes.end(), p, p + sizeof(T));
}
} // namespace

Mesh latticeMesh(int ni, int nj, int nk, bool doubles, uint32_t seed) {
  Mesh m;
  m.points.name = "Points";
  m.points.type = doubles ? ScalarType::Float64 : ScalarType::Float32;
  m.points.components = 3;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.02, 0.02);
  DataArray density;
  density.name = "Density";
  density.type = ScalarType::Float32;
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) {
        // An annular sector, like the combustor: curvilinear, not axis aligned.
        double r = 1.0 + 0.1 * i + jitter(rng) * 0.1, th = 0.05 * j, z = 0.1 * k;
        double x = r * std::cos(th), y = r * std::sin(th);
        if (doubles) { pushValue(m.points, x); pushValue(m.points, y); pushValue(m.points, z); }
        else { pushValue(m.points, float(x)); pushValue(m.points, float(y)); pushValue(m.points, float(z)); }
        pushValue(density, float(std::sin(x * 3) * std::cos(y * 2) + z));
      }
  auto id = [&](int i, int j, int k) { return uint32_t((k * nj + j) * ni + i); };
  for (int k = 0; k + 1 < nk; ++k)
    for (int j = 0; j + 1 < nj; ++j)
      for (int i = 0; i + 1 < ni; ++i) {
        uint32_t c[8] = {id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k),
                         id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)};
        // Alternate the split with cell parity so faces between cells match.
        static const int even[5][4] = {{0, 1, 3, 4}, {1, 2, 3, 6}, {1, 4, 5, 6}, {3, 4, 6, 7}, {1, 3, 4, 6}};
        static const int odd[5][4] = {{0, 1, 2, 5}, {0, 2, 3, 7}, {0, 4, 5, 7}, {2, 5, 6, 7}, {0, 2, 5, 7}};
        const auto& split = ((i + j + k) & 1) ? odd : even;
        for (const auto& t : split)
          for (int v : t) m.tets.push_back(c[v]);
      }
  m.pointData.arrays.push_back(std::move(density));
  m.pointData.active[0] = 0;
  return m;
}

void addAllArrayKinds(Mesh& m, uint32_t seed) {
  std::mt19937_64 rng(seed);
  const uint64_t np = m.pointCount(), nc = m.tetCount();
  auto fill = [&](DataArray& a, uint64_t tuples) {
    size_t n = size_t(tuples) * a.components * scalarSize(a.type);
    a.bytes.resize(n);
    for (size_t i = 0; i < n; ++i) a.bytes[i] = uint8_t(rng());
    if (a.type == ScalarType::Float32 || a.type == ScalarType::Float64) {
      // Smooth-ish values plus special ones: NaN, -0, inf, and NaNs by bit pattern (signalling,
      // negative, with payloads), each followed by a value predicted from it.
      const uint32_t nan32[] = {0x7f800001u, 0xff800123u, 0x7fc12345u, 0xffffffffu};
      const uint64_t nan64[] = {0x7ff0000000000001ull, 0xfff0000000abcdefull, 0x7ff8000000012345ull};
      for (uint64_t t = 0; t < tuples * a.components; ++t) {
        double v = std::sin(double(t) * 0.01);
        if (t == 3) v = std::nan("");
        if (t == 5) v = -0.0;
        if (t == 7) v = INFINITY;
        if (a.type == ScalarType::Float32) { float f = float(v); std::memcpy(&a.bytes[t * 4], &f, 4); }
        else std::memcpy(&a.bytes[t * 8], &v, 8);
        if (t >= 11 && (t - 11) % 4 == 0) { // t = 11, 15, 19, ...: one NaN pattern each
          const uint64_t k = (t - 11) / 4;
          if (a.type == ScalarType::Float32 && k < 4) std::memcpy(&a.bytes[t * 4], &nan32[k], 4);
          if (a.type == ScalarType::Float64 && k < 3) std::memcpy(&a.bytes[t * 8], &nan64[k], 8);
        }
      }
    }
  };
  const ScalarType types[] = {ScalarType::Int8, ScalarType::UInt8, ScalarType::Int16, ScalarType::UInt16,
                              ScalarType::Int32, ScalarType::UInt32, ScalarType::Int64, ScalarType::UInt64,
                              ScalarType::Float32, ScalarType::Float64};
  int n = 0;
  for (ScalarType t : types)
    for (uint32_t comps : {1u, 3u}) {
      DataArray a;
      a.name = std::string("p_") + scalarTypeName(t) + "_" + std::to_string(comps);
      a.type = t;
      a.components = comps;
      fill(a, np);
      m.pointData.arrays.push_back(a);
      DataArray c = a;
      c.name[0] = 'c';
      fill(c, nc);
      m.cellData.arrays.push_back(c);
      ++n;
    }
  DataArray tensor;
  tensor.name = "tensor";
  tensor.type = ScalarType::Float64;
  tensor.components = 9;
  for (int i = 0; i < 9; ++i) tensor.componentNames.push_back("T" + std::to_string(i));
  fill(tensor, np);
  m.pointData.arrays.push_back(tensor);
  m.pointData.arrays[0].typeHint = 2; // e.g. VTK_CHAR: must survive
  DataArray unnamed;
  unnamed.name = "";
  unnamed.hasName = false;
  unnamed.type = ScalarType::Int32;
  fill(unnamed, nc);
  m.cellData.arrays.push_back(unnamed);
  m.pointData.active[1] = 3;  // vectors
  m.pointData.active[4] = int32_t(m.pointData.arrays.size() - 1); // tensors
  m.cellData.active[0] = 0;
  DataArray fd;
  fd.name = "TimeValue";
  fd.type = ScalarType::Float64;
  pushValue(fd, 1.5);
  m.fieldData.push_back(fd);
  DataArray names;
  names.name = "Notes";
  names.type = ScalarType::String;
  names.strings = {"hello", "", "world with spaces"};
  m.fieldData.push_back(names);
}

void shuffleOrder(Mesh& m, uint32_t seed) {
  std::mt19937 rng(seed);
  const size_t np = m.pointCount(), nc = m.tetCount();
  std::vector<uint32_t> pperm(np), cperm(nc);
  std::iota(pperm.begin(), pperm.end(), 0);
  std::iota(cperm.begin(), cperm.end(), 0);
  std::shuffle(pperm.begin(), pperm.end(), rng);
  std::shuffle(cperm.begin(), cperm.end(), rng);
  auto permute = [](DataArray& a, const std::vector<uint32_t>& perm) { // new[perm[i]] = old[i]
    size_t tb = a.components * scalarSize(a.type);
    std::vector<uint8_t> out(a.bytes.size());
    for (size_t i = 0; i < perm.size(); ++i) std::memcpy(&out[perm[i] * tb], &a.bytes[i * tb], tb);
    a.bytes.swap(out);
  };
  permute(m.points, pperm);
  for (auto& a : m.pointData.arrays) permute(a, pperm);
  for (auto& a : m.cellData.arrays) permute(a, cperm);
  std::vector<uint32_t> tets(m.tets.size());
  for (size_t t = 0; t < nc; ++t) {
    int rot = int(rng() % 3); // even permutations keep orientation
    uint32_t v[4];
    for (int k = 0; k < 4; ++k) v[k] = pperm[m.tets[4 * t + k]];
    for (int r = 0; r < rot; ++r) { uint32_t x = v[1]; v[1] = v[2]; v[2] = v[3]; v[3] = x; }
    if (rot) std::swap(v[0], v[1]), std::swap(v[2], v[3]); // another even permutation
    std::memcpy(&tets[4 * size_t(cperm[t])], v, sizeof v);
  }
  m.tets.swap(tets);
}

void append(Mesh& a, const Mesh& b) {
  uint32_t off = uint32_t(a.pointCount());
  a.points.bytes.insert(a.points.bytes.end(), b.points.bytes.begin(), b.points.bytes.end());
  for (uint32_t v : b.tets) a.tets.push_back(v + off);
  for (size_t i = 0; i < a.pointData.arrays.size() && i < b.pointData.arrays.size(); ++i)
    a.pointData.arrays[i].bytes.insert(a.pointData.arrays[i].bytes.end(), b.pointData.arrays[i].bytes.begin(),
                                       b.pointData.arrays[i].bytes.end());
}

Mesh singleTet() {
  Mesh m;
  m.points.type = ScalarType::Float32;
  m.points.components = 3;
  const float p[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  m.points.bytes.assign(reinterpret_cast<const uint8_t*>(p), reinterpret_cast<const uint8_t*>(p) + sizeof p);
  m.tets = {0, 1, 2, 3};
  return m;
}

Mesh emptyMesh() {
  Mesh m;
  m.points.type = ScalarType::Float32;
  m.points.components = 3;
  return m;
}

std::vector<uint8_t> pointKey(const Mesh& m, size_t p) {
  std::vector<uint8_t> k;
  const size_t pb = 3 * scalarSize(m.points.type);
  k.insert(k.end(), m.points.bytes.begin() + long(p * pb), m.points.bytes.begin() + long((p + 1) * pb));
  for (const auto& a : m.pointData.arrays) {
    const size_t tb = a.components * scalarSize(a.type);
    k.insert(k.end(), a.bytes.begin() + long(p * tb), a.bytes.begin() + long((p + 1) * tb));
  }
  return k;
}

Mesh canonical(const Mesh& m) {
  // Points sorted by (coordinates, every point value); cells by their points' ranks.
  const size_t np = m.pointCount(), nc = m.tetCount();
  std::vector<uint32_t> order(np);
  std::iota(order.begin(), order.end(), 0);
  std::vector<std::vector<uint8_t>> keys(np);
  for (size_t p = 0; p < np; ++p) keys[p] = pointKey(m, p);
  std::stable_sort(order.begin(), order.end(), [&](uint32_t x, uint32_t y) { return keys[x] < keys[y]; });
  std::vector<uint32_t> rank(np);
  for (size_t i = 0; i < np; ++i) rank[order[i]] = uint32_t(i);
  Mesh c = m;
  auto gather = [](const DataArray& a, const std::vector<uint32_t>& ord, DataArray& out) {
    size_t tb = a.components * scalarSize(a.type);
    out.bytes.resize(a.bytes.size());
    for (size_t i = 0; i < ord.size(); ++i) std::memcpy(&out.bytes[i * tb], &a.bytes[size_t(ord[i]) * tb], tb);
  };
  gather(m.points, order, c.points);
  for (size_t i = 0; i < m.pointData.arrays.size(); ++i) gather(m.pointData.arrays[i], order, c.pointData.arrays[i]);
  // Each cell: vertices as ranks, rotated by an even permutation so the smallest comes first and
  // the next two are in increasing order where orientation allows.
  std::vector<std::array<uint32_t, 4>> cells(nc);
  for (size_t t = 0; t < nc; ++t) {
    std::array<uint32_t, 4> v;
    for (int k = 0; k < 4; ++k) v[k] = rank[m.tets[4 * t + k]];
    std::array<uint32_t, 4> best = v;
    static const int evens[12][4] = {{0, 1, 2, 3}, {0, 2, 3, 1}, {0, 3, 1, 2}, {1, 0, 3, 2}, {1, 2, 0, 3}, {1, 3, 2, 0},
                                     {2, 0, 1, 3}, {2, 1, 3, 0}, {2, 3, 0, 1}, {3, 0, 2, 1}, {3, 1, 0, 2}, {3, 2, 1, 0}};
    for (const auto& e : evens) {
      std::array<uint32_t, 4> w{v[e[0]], v[e[1]], v[e[2]], v[e[3]]};
      if (w < best) best = w;
    }
    cells[t] = best;
  }
  std::vector<uint32_t> corder(nc);
  std::iota(corder.begin(), corder.end(), 0);
  std::stable_sort(corder.begin(), corder.end(), [&](uint32_t x, uint32_t y) { return cells[x] < cells[y]; });
  for (size_t i = 0; i < nc; ++i)
    for (int k = 0; k < 4; ++k) c.tets[4 * i + k] = cells[corder[i]][k];
  for (size_t i = 0; i < m.cellData.arrays.size(); ++i) gather(m.cellData.arrays[i], corder, c.cellData.arrays[i]);
  return c;
}

} // namespace testing
} // namespace gatun
