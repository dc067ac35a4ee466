// Gatun core: rendering a whole .gtn file, one piece after another. A version-1 file is one
// piece; for a multi-piece file, the pieces the view frustum cannot see are not decoded at all
// (partial decode), the others stream through renderStream() one after another, in the
// bisection's visibility order, and their ray segments are composited by depth per pixel (exact
// however jagged the cuts between pieces are).
#pragma once
#include "gatun/Pieces.h"
#include "gatun/Render.h"

#include <cstdint>
#include <vector>

namespace gatun {

struct FileRenderOptions {
  RenderOptions render; // its `segments` is not used (renderFile keeps the pieces' own)
  /// Skip pieces whose bounding box lies outside the view frustum (off: decode every piece;
  /// the image is the same, the tests compare both).
  bool cullPieces = true;
  /// Render only these pieces (one process's share of a parallel render, gatun::piecesForRank);
  /// empty: every piece.
  std::vector<uint32_t> pieces;
};

struct FileRenderCounters {
  RenderCounters total; // summed over the pieces rendered (peaks: the largest of one piece)
  uint32_t pieces = 0, piecesRendered = 0, piecesCulled = 0; // pieces: those asked for
};

/// True when the box (xmin xmax ymin ymax zmin zmax) may be seen by the camera: not entirely
/// outside one plane of the view frustum (between the near and far planes, within the image
/// plus a pixel of margin).
bool boxMayBeVisible(const Camera& camera, const double bounds[6]);

/// The range of the selected scalar (first component, NaN ignored) over the pieces listed
/// (empty: all), by streaming them once. `found` is false when there is no finite value.
Status scalarRange(const uint8_t* data, size_t size, const StreamOptions& arrays, bool cellData,
                   const std::vector<uint32_t>& pieces, double range[2], bool& found);

/// Renders the file `data` (arrays as in `arrays`, which the scalar selection refers to).
Status renderFile(const uint8_t* data, size_t size, const StreamOptions& arrays,
                  const ScalarSelection& scalar, const Camera& camera, const TransferFunction& tf,
                  const FileRenderOptions& options, Image& image, FileRenderCounters* counters = nullptr);

} // namespace gatun
