// The caster's geometry against itself: the boundary projection's crossing test (TriangleEdges)
// and the walkers' (TetEdges) must say the same of every ray, also where a ray runs exactly
// through a vertex or along an edge; the pixels' rays (PixelRays) follow VTK's camera
// conventions; and the rays' lengths of a frame are rayForPixel()'s.
#include "render/CameraSpace.h"
#include "render/TetTopology.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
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

TEST(CameraSpace, PixelRaysFollowVtkConventions) {
  // The frame built here on its own: view direction f, right r = f x up, true up u = r x f.
  auto unit = [](const double a[3], double out[3]) {
    const double n = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    for (int k = 0; k < 3; ++k) out[k] = a[k] / n;
  };
  auto dot3 = [](const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  for (bool parallel : {false, true}) {
    const Camera c = testCamera(parallel, 37, 23, 50.0);
    const double fd[3] = {c.focalPoint[0] - c.position[0], c.focalPoint[1] - c.position[1],
                          c.focalPoint[2] - c.position[2]};
    double f[3], r[3], u[3], rr[3];
    unit(fd, f);
    rr[0] = f[1] * c.viewUp[2] - f[2] * c.viewUp[1];
    rr[1] = f[2] * c.viewUp[0] - f[0] * c.viewUp[2];
    rr[2] = f[0] * c.viewUp[1] - f[1] * c.viewUp[0];
    unit(rr, r);
    u[0] = r[1] * f[2] - r[2] * f[1];
    u[1] = r[2] * f[0] - r[0] * f[2];
    u[2] = r[0] * f[1] - r[1] * f[0];
    const double aspect = 37.0 / 23.0, tanHalf = std::tan(25.0 * M_PI / 180.0);
    const PixelRays rays(c);
    for (int j = 0; j < c.height; ++j)
      for (int i = 0; i < c.width; ++i) {
        const Ray ray = rays(i, j);
        SCOPED_TRACE(std::string(parallel ? "parallel" : "perspective") + ", pixel " + std::to_string(i) + ", " +
                     std::to_string(j));
        const double x = 2.0 * (i + 0.5) / 37 - 1.0, y = 2.0 * (j + 0.5) / 23 - 1.0; // pixel centre, NDC
        const double o[3] = {ray.origin[0] - c.position[0], ray.origin[1] - c.position[1], ray.origin[2] - c.position[2]};
        const double* d = ray.direction;
        EXPECT_NEAR(dot3(d, d), 1.0, 1e-14);
        EXPECT_NEAR(dot3(o, f), c.nearClip, 1e-12); // starts on the near plane
        const double end[3] = {o[0] + d[0] * ray.tMax, o[1] + d[1] * ray.tMax, o[2] + d[2] * ray.tMax};
        EXPECT_NEAR(dot3(end, f), c.farClip, 1e-11); // ends on the far plane
        if (parallel) {
          EXPECT_NEAR(dot3(d, f), 1.0, 1e-14);
          EXPECT_NEAR(dot3(o, r), x * c.parallelScale * aspect, 1e-12);
          EXPECT_NEAR(dot3(o, u), y * c.parallelScale, 1e-12);
        } else { // through the eye and the pixel centre on the image plane
          EXPECT_NEAR(dot3(d, r) / dot3(d, f), x * tanHalf * aspect, 1e-12);
          EXPECT_NEAR(dot3(d, u) / dot3(d, f), y * tanHalf, 1e-12);
          EXPECT_NEAR(dot3(o, r) / dot3(o, f), x * tanHalf * aspect, 1e-12);
          EXPECT_NEAR(dot3(o, u) / dot3(o, f), y * tanHalf, 1e-12);
        }
        const Ray single = rayForPixel(c, i, j); // the same ray, bit for bit
        for (int k = 0; k < 3; ++k) {
          EXPECT_EQ(single.origin[k], ray.origin[k]);
          EXPECT_EQ(single.direction[k], ray.direction[k]);
        }
        EXPECT_EQ(single.tMax, ray.tMax);
      }
  }
}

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
