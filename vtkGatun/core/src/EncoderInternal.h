// What the multi-piece encoder needs from the single-piece one (private to the core).
#pragma once
#include "gatun/Encoder.h"

#include <cstdint>
#include <vector>

namespace gatun {

/// Checks what every encoder needs of a mesh (index ranges, array sizes, limits).
Status validateMesh(const Mesh& mesh);

/// A version-1 .gtn stream of the whole mesh. With decodeOrder, also the order in which a
/// decoder returns the points when the original order is not kept (decodeOrder[k] = input
/// point), which the piece maps need to merge pieces back together.
Status encodeSinglePiece(const Mesh& mesh, const EncoderOptions& options, std::vector<uint8_t>& out,
                         EncodeStats* stats, std::vector<uint32_t>* decodeOrder);

/// A version-2 multi-piece file (options.pieces > 1). PieceEncoder.cpp.
Status encodePieces(const Mesh& mesh, const EncoderOptions& options, std::vector<uint8_t>& out,
                    EncodeStats* stats);

} // namespace gatun
