// Rendering multi-piece files: the pieces' ray segments composited by depth give the one-piece
// image (also where a ray crosses a jagged cut back and forth), pieces outside the view are
// never decoded, and a version-1 file renders exactly as renderStream.
#include "ImageCompare.h"
#include "RenderMeshes.h"
#include "TestMeshes.h"
#include "gatun/Gatun.h"

#include <gtest/gtest.h>

using namespace gatun;
using namespace gatun::testing;

namespace {

std::vector<uint8_t> encodeIn(const Mesh& m, uint32_t pieces) {
  std::vector<uint8_t> bytes;
  EncoderOptions o;
  o.keepOriginalOrder = false;
  o.tryGenericCompressors = false;
  o.pieces = pieces;
  const Status s = encode(m, o, bytes);
  EXPECT_TRUE(s.isOk()) << s.message();
  return bytes;
}

struct FileRun {
  Image image;
  FileRenderCounters counters;
};

FileRun render(const std::vector<uint8_t>& bytes, const Camera& cam, bool cull = true,
               const TransferFunction& tf = testTransferFunction(0.5), uint64_t maxWalkerBytes = 64 << 20) {
  FileRun run;
  StreamOptions so;
  so.pointArrays = {"s"};
  FileRenderOptions o;
  o.cullPieces = cull;
  o.render.maxWalkerBytes = maxWalkerBytes;
  const Status s = renderFile(bytes.data(), bytes.size(), so, ScalarSelection{}, cam, tf, o,
                              run.image, &run.counters);
  EXPECT_TRUE(s.isOk()) << s.message();
  return run;
}

Camera oblique(bool parallel) {
  return makeCamera({2.6, 1.9, 2.3}, {0.5, 0.5, 0.5}, {0, 0, 1}, parallel, parallel ? 0.95 : 40, 96, 80);
}

} // namespace

/// A warped lattice: cuts between pieces are staircases through its cells, so many rays cross
/// from one piece to another and back.
Mesh warpedLattice() {
  Mesh m = latticeMesh(11, 10, 9, true);
  // Into the unit cube, where the cameras look.
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  double* p = m.points.data<double>();
  for (size_t i = 0; i < 3 * m.pointCount(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], p[i]);
    hi[i % 3] = std::max(hi[i % 3], p[i]);
  }
  for (size_t i = 0; i < 3 * m.pointCount(); ++i) p[i] = (p[i] - lo[i % 3]) / (hi[i % 3] - lo[i % 3]);
  m.pointData = AttributeSet{};
  m.cellData = AttributeSet{};
  m.fieldData.clear();
  addPointScalar(m, "s", smoothField);
  return m;
}

TEST(PieceRender, PiecesMatchOnePiece) {
  for (const Mesh& m : {boxSx(12), warpedLattice()}) {
  const std::vector<uint8_t> one = encodeIn(m, 1);
  for (uint32_t n : {2u, 8u, 27u})
    for (bool parallel : {false, true}) {
      SCOPED_TRACE(std::to_string(n) + " pieces, " + (parallel ? "parallel" : "perspective"));
      const Camera cam = oblique(parallel);
      const FileRun ref = render(one, cam), run = render(encodeIn(m, n), cam);
      EXPECT_EQ(run.counters.pieces, n);
      EXPECT_EQ(run.counters.piecesRendered + run.counters.piecesCulled, n);
      EXPECT_EQ(run.counters.total.raysDropped, 0u);
      EXPECT_EQ(run.counters.total.tetsDecoded, run.counters.piecesCulled ? run.counters.total.tetsDecoded : m.tetCount());
      const ImageErrors e = compareImages(run.image, ref.image);
      std::cout << "  " << m.tetCount() << " tets, " << n << " pieces " << (parallel ? "parallel   " : "perspective") << " vs 1 piece: " << e.levels() << "\n";
      EXPECT_EQ(e.nonFinite, 0u);
      // The same segments, composited in the same order: equal up to float rounding.
      EXPECT_LE(e.maxAbsAll, 1e-5) << e.levels();
    }
  }
}

/// The counters of a multi-piece render are the sums over its pieces (peaks: the largest).
TEST(PieceRender, CountersSumOverPieces) {
  const Mesh m = boxSx(8);
  TransferFunction tf = testTransferFunction(0.5);
  tf.opacityX = {0, 0.45, 1}; // s = x: the tetrahedra with x <= 0.45 are transparent
  tf.opacity = {0, 0, 0.8};
  const Camera cam = oblique(false);
  const FileRun one = render(encodeIn(m, 1), cam, false, tf), four = render(encodeIn(m, 4), cam, false, tf);
  const RenderCounters& a = one.counters.total;
  const RenderCounters& b = four.counters.total;
  EXPECT_GT(a.tetsTransparent, 0u);
  EXPECT_LT(a.tetsTransparent, m.tetCount());
  EXPECT_EQ(b.tetsTransparent, a.tetsTransparent);
  EXPECT_EQ(b.tetsDecoded, a.tetsDecoded);
  EXPECT_EQ(b.tetsTouched + b.tetsSkipped, m.tetCount());
  EXPECT_EQ(b.raysDropped, 0u);
}

/// With a budget for the rays in flight below what the image needs, the file is rendered in
/// slabs of rows, one pass each: the same image, a smaller peak, every pass decoding the file.
TEST(PieceRender, SlabsKeepTheRaysWithinTheBudget) {
  const Mesh m = warpedLattice();
  const Camera cam = oblique(false);
  for (uint32_t pieces : {1u, 4u}) {
    SCOPED_TRACE(std::to_string(pieces) + " pieces");
    const std::vector<uint8_t> bytes = encodeIn(m, pieces);
    const FileRun whole = render(bytes, cam, false, testTransferFunction(0.5), 0);
    const uint64_t rays = whole.counters.total.peakRaysInFlight;
    ASSERT_GT(rays, 1000u);
    const FileRun slabs = render(bytes, cam, false, testTransferFunction(0.5), rays * 64 / 5);
    const ImageErrors e = compareImages(slabs.image, whole.image);
    std::cout << "  " << pieces << " pieces, budget a fifth of the rays: " << slabs.counters.total.tetsDecoded
              << " tetrahedra decoded (" << m.tetCount() << " in the mesh), peak rays " << slabs.counters.total.peakRaysInFlight << " of " << rays << ", vs one pass: "
              << e.levels() << "\n";
    EXPECT_EQ(e.nonFinite, 0u);
    EXPECT_LE(e.maxAbsAll, 1e-5);
    // One piece: five passes over it; four pieces: each piece has its own (smaller) peak, so
    // some need fewer passes under the same budget.
    if (pieces == 1) EXPECT_EQ(slabs.counters.total.tetsDecoded, 5 * m.tetCount());
    else EXPECT_GT(slabs.counters.total.tetsDecoded, 2 * m.tetCount());
    EXPECT_LT(slabs.counters.total.peakRaysInFlight, rays / 3);
    EXPECT_EQ(slabs.counters.total.raysDropped, 0u);
    EXPECT_EQ(slabs.counters.total.tetsTouched + slabs.counters.total.tetsSkipped, slabs.counters.total.tetsDecoded);
  }
}

TEST(PieceRender, PiecesOutsideTheViewAreNotDecoded) {
  const Mesh m = boxSx(12);
  const std::vector<uint8_t> bytes = encodeIn(m, 16);
  // Zoomed onto a column at one corner of the box, seen from above.
  const Camera cam = makeCamera({0.9, 0.9, 3}, {0.9, 0.9, 0}, {0, 1, 0}, false, 3, 64, 64);
  const FileRun culled = render(bytes, cam, true), all = render(bytes, cam, false);
  EXPECT_GE(culled.counters.piecesCulled, 8u);
  EXPECT_EQ(all.counters.piecesCulled, 0u);
  EXPECT_LT(culled.counters.total.tetsDecoded, m.tetCount() / 2);
  EXPECT_EQ(all.counters.total.tetsDecoded, m.tetCount());
  // The culled pieces contribute nothing to any pixel: the images are identical.
  EXPECT_EQ(culled.image.rgba, all.image.rgba);
  std::cout << "  zoomed view: " << culled.counters.piecesCulled << " of 16 pieces culled, "
            << culled.counters.total.tetsDecoded << " of " << m.tetCount() << " tetrahedra decoded\n";
}

TEST(PieceRender, FrustumTest) {
  const Camera cam = makeCamera({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, false, 30, 100, 100, 0.1, 10);
  const double inside[6] = {-0.1, 0.1, -0.1, 0.1, -0.1, 0.1}, behind[6] = {-1, 1, -1, 1, 6, 7},
               beyond[6] = {-1, 1, -1, 1, -9, -6}, left[6] = {-9, -5, -0.1, 0.1, -0.1, 0.1},
               straddling[6] = {-9, 0, -0.1, 0.1, -0.1, 0.1};
  EXPECT_TRUE(boxMayBeVisible(cam, inside));
  EXPECT_FALSE(boxMayBeVisible(cam, behind));
  EXPECT_FALSE(boxMayBeVisible(cam, beyond));
  EXPECT_FALSE(boxMayBeVisible(cam, left));
  EXPECT_TRUE(boxMayBeVisible(cam, straddling));
  // A window shifted to the right by its width (window centre 2): a box right of the view is
  // in it, the view's own middle is not.
  const double right[6] = {1.5, 2.5, -0.1, 0.1, -0.1, 0.1};
  Camera shifted = cam;
  shifted.windowCenter[0] = 2;
  EXPECT_FALSE(boxMayBeVisible(cam, right));
  EXPECT_TRUE(boxMayBeVisible(shifted, right));
  EXPECT_FALSE(boxMayBeVisible(shifted, inside));
}

/// An image rendered in nx x ny tiles, as VTK renders an image larger than its window: each tile
/// a camera with the tile's size, the view narrowed ny times (the vertical angle's tangent, or
/// the parallel scale) and the window centre on the tile. Put together, the tiles are the
/// image rendered whole (their pixel centres are the same rays, to the caster's jitter of a
/// millionth of a pixel), also where the pieces outside a tile are culled.
TEST(PieceRender, TilesWithWindowCentresMakeTheWholeImage) {
  const Mesh m = warpedLattice();
  for (uint32_t pieces : {1u, 8u})
    for (bool parallel : {false, true}) {
      const Camera whole = oblique(parallel);
      const std::vector<uint8_t> bytes = encodeIn(m, pieces);
      const FileRun ref = render(bytes, whole);
      uint64_t culled = 0; // pieces no tile needed, over the tilings
      for (const auto& [nx, ny] : {std::pair<int, int>{2, 2}, {3, 1}, {1, 4}}) {
        SCOPED_TRACE(std::to_string(pieces) + " pieces, " + (parallel ? "parallel, " : "perspective, ") +
                     std::to_string(nx) + " x " + std::to_string(ny) + " tiles");
        const int w = whole.width / nx, h = whole.height / ny;
        Image tiled{whole.width, whole.height, std::vector<float>(ref.image.rgba.size(), -1.f)};
        for (int ty = 0; ty < ny; ++ty)
          for (int tx = 0; tx < nx; ++tx) {
            Camera tile = whole;
            tile.width = w;
            tile.height = h;
            if (parallel) tile.parallelScale = whole.parallelScale / ny;
            else tile.viewAngle = 2 * std::atan(std::tan(0.5 * whole.viewAngle * M_PI / 180) / ny) * 180 / M_PI;
            tile.windowCenter[0] = 2 * tx - (nx - 1);
            tile.windowCenter[1] = 2 * ty - (ny - 1);
            const FileRun run = render(bytes, tile);
            EXPECT_EQ(run.counters.total.raysDropped, 0u);
            culled += run.counters.piecesCulled;
            for (int j = 0; j < h; ++j)
              for (int i = 0; i < w; ++i)
                for (int c = 0; c < 4; ++c)
                  tiled.rgba[(size_t(ty * h + j) * whole.width + size_t(tx * w + i)) * 4 + c] =
                    run.image.rgba[(size_t(j) * w + i) * 4 + c];
          }
        const ImageErrors e = compareImages(tiled, ref.image);
        EXPECT_EQ(e.nonFinite, 0u);
        EXPECT_LE(e.maxAbsAll, 1e-5) << e.levels();
      }
      if (pieces > 1) EXPECT_GT(culled, 0u); // some tiles see only some pieces: culling is tested
    }
}

TEST(PieceRender, VersionOneFileRendersAsRenderStream) {
  const Mesh m = boxSx(6);
  const std::vector<uint8_t> bytes = encodeIn(m, 1);
  const Camera cam = oblique(false);
  const FileRun run = render(bytes, cam);
  TetStream stream;
  StreamOptions so;
  so.pointArrays = {"s"};
  ASSERT_TRUE(stream.open(bytes.data(), bytes.size(), so).isOk());
  Image direct;
  ASSERT_TRUE(renderStream(stream, ScalarSelection{}, cam, testTransferFunction(0.5), RenderOptions{}, direct).isOk());
  EXPECT_EQ(run.image.rgba, direct.rgba);
  EXPECT_EQ(run.counters.pieces, 1u);
}

TEST(PieceRender, SharesCompositeToTheWhole) {
  // What a parallel render does: each rank renders its share, the shares composited front to
  // back in the order of their bisection subtrees give the image of the whole file.
  const Mesh m = boxSx(10);
  const std::vector<uint8_t> bytes = encodeIn(m, 8);
  const Camera cam = oblique(false);
  const FileRun whole = render(bytes, cam);
  FileInfo info;
  ASSERT_TRUE(readInfo(bytes.data(), bytes.size(), info).isOk());
  double f[3] = {cam.focalPoint[0] - cam.position[0], cam.focalPoint[1] - cam.position[1],
                 cam.focalPoint[2] - cam.position[2]};
  const std::vector<uint32_t> order = visibilityOrder(info, cam.position, f, false);
  // Two ranks of 4 pieces: rank 0 holds pieces 0-3 (the root's left subtree), rank 1 pieces 4-7.
  std::vector<Image> shares;
  for (uint32_t r = 0; r < 2; ++r) {
    StreamOptions so;
    so.pointArrays = {"s"};
    FileRenderOptions o;
    o.pieces = piecesForRank(8, r, 2);
    Image im;
    FileRenderCounters c;
    ASSERT_TRUE(renderFile(bytes.data(), bytes.size(), so, ScalarSelection{}, cam, testTransferFunction(0.5), o, im, &c).isOk());
    EXPECT_EQ(c.pieces, 4u);
    shares.push_back(im);
  }
  const bool rank0First = order.front() < 4;
  Image composite = shares[rank0First ? 0 : 1];
  const Image& back = shares[rank0First ? 1 : 0];
  for (size_t i = 0; i < composite.rgba.size(); i += 4) {
    const float t = 1.0f - composite.rgba[i + 3];
    for (int k = 0; k < 4; ++k) composite.rgba[i + k] += t * back.rgba[i + k];
  }
  const ImageErrors e = compareImages(composite, whole.image);
  EXPECT_LE(e.maxAbsAll, 1e-5) << e.levels();
  StreamOptions so;
  so.pointArrays = {"s"};
  FileRenderOptions bad;
  bad.pieces = {8};
  Image im;
  EXPECT_FALSE(renderFile(bytes.data(), bytes.size(), so, ScalarSelection{}, cam, testTransferFunction(0.5), bad, im).isOk());
}
