// The caster's geometry against itself: the boundary projection's crossing test (TriangleEdges)
// and the walkers' (TetEdges) must say the same of every ray, also where a ray runs exactly
// through a vertex or along an edge; and the rays' lengths of a frame are rayForPixel()'s.
#include "render/CameraSpace.h"
#include "render/TetTopology.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

using namespace gatun;

namespace {

Camera testCamera(bool parallel, int width, int height, double viewAngle) {
  Camera c;
  const double position[3] = {3.0, -2.0, 5.0}, focal[3] = {0.25, 0.5, -0.125}, up[3] = {0.1, 1.0, 0.2};
  for (int k = 0; k < 3; ++k) {
    c.position[k] = position[k];
    c.focalPoint[k] = focal[k];
    c.viewUp[k] = up[k];
  }
  c.parallel = parallel;
  c.parallelScale = 1.5;
  c.viewAngle = viewAngle;
  c.nearClip = 0.3; // (neither they nor their difference exact in float)
  c.farClip = 19.7;
  c.width = width;
  c.height = height;
  return c;
}

} // namespace

TEST(CameraSpace, RayLengthsAreThoseOfRayForPixel) {
  // Bit for bit: they are the limits of the pixels' rays, and the images must not change.
  for (bool parallel : {false, true})
    for (double angle : {30.0, 120.0}) {
      const Camera c = testCamera(parallel, 37, 23, angle);
      std::vector<float> lengths;
      rayLengths(c, lengths);
      ASSERT_EQ(lengths.size(), size_t(37 * 23));
      for (int j = 0; j < c.height; ++j)
        for (int i = 0; i < c.width; ++i)
          ASSERT_EQ(lengths[size_t(j) * 37 + size_t(i)], float(rayForPixel(c, i, j).tMax))
              << (parallel ? "parallel" : "perspective") << ", angle " << angle << ", pixel " << i << ", " << j;
    }
}

TEST(CameraSpace, TriangleAndTetrahedronCrossingsAgree) {
  // Tetrahedra with corners on a coarse lattice, seen along z in both projections, and rays
  // through lattice points: rays meet vertices and run along edges exactly, where only the
  // zero-side rule decides. Each face, tested as a triangle with its own vertex order (as the
  // boundary projection and spawn() test faces), must be crossed exactly when the tetrahedron's
  // six sides say so, with the same weights to rounding.
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> coord(-2, 2), depth(3, 6), id(0, 9);
  for (bool parallel : {false, true}) {
    const ViewFrame view(testCamera(parallel, 8, 8, 30.0));
    int crossings = 0;
    for (int n = 0; n < 300; ++n) {
      double p[4][3];
      uint32_t v[4];
      for (int q = 0; q < 4; ++q) {
        p[q][0] = coord(rng);
        p[q][1] = coord(rng);
        p[q][2] = depth(rng);
        v[q] = uint32_t(id(rng) * 4 + q); // distinct ids in any order
      }
      const tet::TetEdges e(view, v, p);
      for (int k = 0; k < 4; ++k) {
        const int* fv = tet::kFace[k];
        const uint32_t ids[3] = {v[fv[0]], v[fv[1]], v[fv[2]]};
        const double* c[3] = {p[fv[0]], p[fv[1]], p[fv[2]]};
        const TriangleEdges triangle(view, ids, c);
        for (int y = -3; y <= 3; ++y)
          for (int x = -3; x <= 3; ++x) {
            // Perspective rays have direction (X, Y, 1): through lattice points at depth 4.
            const double X = parallel ? x : 0.25 * x, Y = parallel ? y : 0.25 * y;
            double sd[6], w[3], wt[3];
            const bool byTet = (tet::kCrossing.mask[e.sides(X, Y, sd)] >> k) & 1;
            const bool byTriangle = triangle.cross(X, Y, w);
            ASSERT_EQ(byTriangle, byTet) << "tetrahedron " << n << ", face " << k << ", ray " << X << ", " << Y;
            if (!byTet) continue;
            ++crossings;
            tet::TetEdges::faceWeights(k, sd, wt);
            for (int q = 0; q < 3; ++q) EXPECT_NEAR(w[q], wt[q], 1e-12) << "tetrahedron " << n << ", face " << k;
          }
      }
    }
    EXPECT_GT(crossings, 1000); // the lattice did make rays cross faces
  }
}
