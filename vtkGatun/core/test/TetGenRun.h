// Running TetGen on a .poly text (TetGenShapes.h) and reading its mesh back, in plain C++: the
// core's render tests build a gatun::Mesh from it, the mesh generator a vtkUnstructuredGrid.
// The .node / .ele output is read rather than TetGen's VTK file so that both layers take the
// same numbers the same way.
#pragma once
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace gatun {
namespace testing {

/// TetGen's points (x, y, z each) and tetrahedra (four zero-based point indices each).
struct TetGenOutput {
  std::vector<double> xyz;
  std::vector<uint32_t> tets;
};

namespace detail {

/// The numbers of a TetGen output file, comments ('#' to the end of a line) left out.
inline std::vector<double> tetgenNumbers(const std::string& path, bool& ok) {
  std::ifstream in(path);
  ok = bool(in);
  std::vector<double> out;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line.substr(0, line.find('#')));
    double v;
    while (words >> v) out.push_back(v);
  }
  return out;
}

} // namespace detail

/// Writes `poly` to workDir/name.poly, runs `tetgen -<switches>Q` on it and reads name.1.node and
/// name.1.ele. False, with *error naming the file or the command, when tetgen is missing or
/// fails, or its output does not parse.
inline bool runTetGen(const std::string& poly, const std::string& switches, const std::string& workDir,
                      const std::string& name, TetGenOutput& out, std::string* error) {
  const std::string base = workDir + "/" + name;
  {
    std::ofstream file(base + ".poly");
    file << poly;
    if (!file) {
      *error = "cannot write " + base + ".poly";
      return false;
    }
  }
  // Stale output from an earlier run must not be read if this one fails.
  std::remove((base + ".1.node").c_str());
  std::remove((base + ".1.ele").c_str());
  const std::string cmd = "tetgen -" + switches + "Q '" + base + ".poly' > '" + base + ".tetgen.log' 2>&1";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    *error = "'" + cmd + "' failed (exit " + std::to_string(rc) + "): is the tetgen package installed?";
    return false;
  }
  bool okNodes = false, okEles = false;
  const std::vector<double> nodes = detail::tetgenNumbers(base + ".1.node", okNodes);
  const std::vector<double> eles = detail::tetgenNumbers(base + ".1.ele", okEles);
  // .node: count, dimension, attributes, markers; then per point its index, x, y, z, the rest.
  // .ele: count, nodes per tetrahedron, attributes; then per tetrahedron its index and nodes.
  if (!okNodes || !okEles || nodes.size() < 4 || eles.size() < 3 || nodes[1] != 3 || eles[1] != 4) {
    *error = "unexpected tetgen output in " + base + ".1.node / .1.ele";
    return false;
  }
  const size_t np = size_t(nodes[0]), perNode = 4 + size_t(nodes[2]) + size_t(nodes[3]);
  const size_t nt = size_t(eles[0]), perEle = 5 + size_t(eles[2]);
  if (nodes.size() != 4 + np * perNode || eles.size() != 3 + nt * perEle || np == 0) {
    *error = "truncated tetgen output in " + base + ".1.node / .1.ele";
    return false;
  }
  const double first = nodes[4]; // the first index, 0 or 1 (that of the .poly)
  out.xyz.clear();
  out.tets.clear();
  for (size_t p = 0; p < np; ++p)
    for (size_t k = 0; k < 3; ++k) out.xyz.push_back(nodes[4 + p * perNode + 1 + k]);
  for (size_t t = 0; t < nt; ++t)
    for (size_t k = 0; k < 4; ++k) {
      const double v = eles[3 + t * perEle + 1 + k] - first;
      if (!(v >= 0 && v < double(np))) {
        *error = "tetrahedron with a vertex out of range in " + base + ".1.ele";
        return false;
      }
      out.tets.push_back(uint32_t(v));
    }
  return true;
}

} // namespace testing
} // namespace gatun
