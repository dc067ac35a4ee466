// TetGen input (.poly piecewise linear complexes) of the two non-convex test shapes, in plain
// C++: the mesh generator meshes them for the VTK-level tests and benchmarks, the core's render
// tests for the hard cases "TetGen meshes with holes and nested shells".
#pragma once
#include <sstream>
#include <string>

namespace gatun {
namespace testing {

/// An L-shaped slab (not convex) with a square hole through it.
inline std::string holedSlabPoly() {
  std::ostringstream s;
  const double outer[6][2] = { { 0, 0 }, { 4, 0 }, { 4, 2 }, { 2, 2 }, { 2, 4 }, { 0, 4 } };
  const double hole[4][2] = { { 0.6, 0.6 }, { 1.4, 0.6 }, { 1.4, 1.4 }, { 0.6, 1.4 } };
  const double h = 1.5;
  s << "# L-shaped slab with a through-hole\n20 3 0 0\n";
  int n = 1;
  for (double z : { 0.0, h })
  {
    for (const auto& p : outer)
    {
      s << n++ << " " << p[0] << " " << p[1] << " " << z << "\n";
    }
  }
  for (double z : { 0.0, h })
  {
    for (const auto& p : hole)
    {
      s << n++ << " " << p[0] << " " << p[1] << " " << z << "\n";
    }
  }
  // Nodes: outer bottom 1-6, outer top 7-12, hole bottom 13-16, hole top 17-20.
  s << "12 0\n";
  s << "2 1\n6 1 2 3 4 5 6\n4 13 14 15 16\n1 1 1 0\n";
  s << "2 1\n6 7 8 9 10 11 12\n4 17 18 19 20\n1 1 1 " << h << "\n";
  for (int i = 0; i < 6; ++i)
  {
    const int a = 1 + i, b = 1 + (i + 1) % 6;
    s << "1\n4 " << a << " " << b << " " << b + 6 << " " << a + 6 << "\n";
  }
  for (int i = 0; i < 4; ++i)
  {
    const int a = 13 + i, b = 13 + (i + 1) % 4;
    s << "1\n4 " << a << " " << b << " " << b + 4 << " " << a + 4 << "\n";
  }
  s << "0\n0\n";
  return s.str();
}

/// A box with a cubic cavity inside (two nested shells).
inline std::string cavityBoxPoly() {
  std::ostringstream s;
  s << "# box [0,3]^3 with a cavity [1,2]^3\n16 3 0 0\n";
  int n = 1;
  for (double o : { 0.0, 1.0 })
  {
    const double lo = o, hi = 3.0 - o;
    const double c[8][3] = { { lo, lo, lo }, { hi, lo, lo }, { hi, hi, lo }, { lo, hi, lo },
      { lo, lo, hi }, { hi, lo, hi }, { hi, hi, hi }, { lo, hi, hi } };
    for (const auto& p : c)
    {
      s << n++ << " " << p[0] << " " << p[1] << " " << p[2] << "\n";
    }
  }
  s << "12 0\n";
  for (int b : { 0, 8 })
  {
    const int q[6][4] = { { 1, 2, 3, 4 }, { 5, 6, 7, 8 }, { 1, 2, 6, 5 }, { 2, 3, 7, 6 },
      { 3, 4, 8, 7 }, { 4, 1, 5, 8 } };
    for (const auto& f : q)
    {
      s << "1\n4 " << f[0] + b << " " << f[1] + b << " " << f[2] + b << " " << f[3] + b << "\n";
    }
  }
  s << "1\n1 1.5 1.5 1.5\n0\n"; // one volume hole (the cavity), no regions
  return s.str();
}

} // namespace testing
} // namespace gatun
