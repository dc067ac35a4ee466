// Rendering multi-piece files: pieces composited front to back in the bisection's visibility
// order give the one-piece image (up to the rays that cross a jagged cut more than once), pieces
// outside the view are never decoded, and a version-1 file renders exactly as renderStream.
#include "ImageCompare.h"
#include "RenderMeshes.h"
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

FileRun render(const std::vector<uint8_t>& bytes, const Camera& cam, bool cull = true) {
  FileRun run;
  StreamOptions so;
  so.pointArrays = {"s"};
  FileRenderOptions o;
  o.cullPieces = cull;
  const Status s = renderFile(bytes.data(), bytes.size(), so, ScalarSelection{}, cam, testTransferFunction(0.5), o,
                              run.image, &run.counters);
  EXPECT_TRUE(s.isOk()) << s.message();
  return run;
}

Camera oblique(bool parallel) {
  return makeCamera({2.6, 1.9, 2.3}, {0.5, 0.5, 0.5}, {0, 0, 1}, parallel, parallel ? 0.95 : 40, 96, 80);
}

} // namespace

TEST(PieceRender, PiecesMatchOnePiece) {
  const Mesh m = boxSx(12);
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
      std::cout << "  " << n << " pieces " << (parallel ? "parallel   " : "perspective") << " vs 1 piece: " << e.levels() << "\n";
      EXPECT_EQ(e.nonFinite, 0u);
      // Only rays that cross a cut back and forth (tetrahedra straddle the bisection planes)
      // composite in a slightly wrong order: a small error on a few pixels.
      // The renderer's accuracy targets (max 1/255, RMS 0.25/255) hold across pieces too.
      EXPECT_LE(e.maxAbsAll, 1.0 / 255) << e.levels();
      EXPECT_LE(e.rms, 0.25 / 255) << e.levels();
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
