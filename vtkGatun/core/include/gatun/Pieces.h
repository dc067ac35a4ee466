// Gatun core: multi-piece (version 2) files. Each piece is an independently coded version-1
// stream of a spatially compact part of the mesh; a version-1 file is a file of one piece, so
// every function here takes both.
#pragma once
#include "gatun/Decoder.h"

#include <cstdint>
#include <vector>

namespace gatun {

/// The version-1 stream of one piece (checked against the piece table), e.g. for a TetStream.
/// For a version-1 file, piece 0 is the whole file.
Status pieceStream(const uint8_t* data, size_t size, uint32_t piece, const uint8_t*& begin,
                   size_t& length);

/// Decodes the listed pieces (each at most once; on DecoderOptions::threads threads) and
/// merges them into one mesh: points used by several pieces appear once. With every piece,
/// the result is exactly what decode() returns. With some, points and cells come in the
/// order of the whole mesh (original order when kept) restricted to those pieces, and
/// field data only with piece 0.
Status decodePieces(const uint8_t* data, size_t size, const std::vector<uint32_t>& pieces,
                    Mesh& mesh, const DecoderOptions& options = {});

/// The pieces of `rank` when `ranks` processes share the file: a contiguous run of the
/// bisection order, so a rank's pieces are spatially compact too. Empty when ranks > pieces
/// and this rank gets none.
std::vector<uint32_t> piecesForRank(uint32_t pieceCount, uint32_t rank, uint32_t ranks);

/// Every piece, front to back as seen from `eye` (perspective) or along `viewDirection`
/// (parallel projection), from the bisection planes.
std::vector<uint32_t> visibilityOrder(const FileInfo& info, const double eye[3],
                                      const double viewDirection[3], bool parallel);

} // namespace gatun
