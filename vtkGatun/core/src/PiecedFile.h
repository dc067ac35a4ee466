// A parsed version-2 file (private: the piece reader and the merge share it).
#pragma once
#include "Container.h"
#include "PieceTable.h"
#include "gatun/Decoder.h"

#include <string>
#include <vector>

namespace gatun {

struct PiecedFile {
  uint16_t major = 0; // 1: a plain file (nothing below is filled), 2: multi-piece
  PieceTable table;
  std::vector<SectionView> pieces, maps;
};

/// "piece 3", for messages about one piece.
inline std::string pieceName(uint32_t piece) { return "piece " + std::to_string(piece); }
/// `status` with the piece it came from in front of its message.
inline Status pieceError(uint32_t piece, const Status& status) {
  return {status.code(), pieceName(piece) + ": " + status.message()};
}

/// Parses a version-1 or version-2 container; for version 2 also the piece table.
Status openPiecedFile(const uint8_t* data, size_t size, bool verifyChecksums, PiecedFile& file);
bool isPiecedFile(const uint8_t* data, size_t size);
/// A mesh with no points and no cells but the arrays (the selected ones) of a version-1
/// stream: what a process that gets no piece outputs, so every process has the same arrays.
Status decodeLayout(const uint8_t* data, size_t size, const DecoderOptions& options, Mesh& mesh);
/// One parse for everything a piece-by-piece consumer needs: every piece's version-1 stream
/// (the whole file for a version-1 file) and, for a version-2 file, the table's pieces, splits,
/// counts and bounds in `layout` (arrays and sections are left empty: readInfo() has them).
struct PieceStreamView {
  const uint8_t* data;
  size_t size;
};
Status openPieceStreams(const uint8_t* data, size_t size, FileInfo& layout, std::vector<PieceStreamView>& streams);
/// readInfo() of a version-2 file.
Status readPiecedInfo(const uint8_t* data, size_t size, FileInfo& info);

} // namespace gatun
