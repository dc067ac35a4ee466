// Gatun core: the .gtn decoder (public API). Mirrors Encoder.h.
#pragma once
#include "gatun/Encoder.h"
#include "gatun/Mesh.h"
#include "gatun/Stats.h"
#include "gatun/Status.h"

#include <cstdint>
#include <string>
#include <vector>

namespace gatun {

/// What a file holds, read from its header and metadata only (cheap: no connectivity decoded).
struct ArrayInfo {
  std::string name;
  ScalarType type = ScalarType::Float32;
  uint32_t components = 1;
};

/// One piece of a multi-piece (version 2) file: an independently coded version-1 stream.
struct PieceInfo {
  uint64_t offset = 0, size = 0; // byte range of its stream in the file
  uint32_t crc = 0;              // CRC-32 of that range
  uint64_t points = 0, tets = 0; // points are counted in every piece that uses them
  double bounds[6] = {0, 0, 0, 0, 0, 0};
};

/// A node of the bisection that made the pieces, in preorder: the pieces of the node's range
/// [first, first + count) split into the first `leftPieces` (centroids below `plane` along
/// `axis`) and the rest. The planes give the pieces a visibility order.
struct PieceSplit {
  uint8_t axis = 0;
  uint32_t leftPieces = 0;
  double plane = 0;
};

struct FileInfo {
  uint16_t versionMajor = 0, versionMinor = 0;
  uint64_t points = 0, tets = 0, boundaryFaces = 0;
  ScalarType pointType = ScalarType::Float32;
  bool keepsOriginalOrder = false;
  double bounds[6] = {0, 0, 0, 0, 0, 0}; // xmin xmax ymin ymax zmin zmax (0s when empty)
  std::vector<ArrayInfo> pointArrays, cellArrays, fieldArrays;
  std::vector<SectionSize> sections; // every section with its size and method
  uint64_t fileBytes = 0;
  /// Version 2: the pieces and the bisection tree (empty for a version-1 file, which is one piece).
  std::vector<PieceInfo> pieces;
  std::vector<PieceSplit> splits;
  uint32_t pieceCount() const { return pieces.empty() ? 1u : uint32_t(pieces.size()); }
};

/// True when `head` (the first bytes of a file, at least 12) starts a .gtn file of a version
/// this build reads: the magic bytes and a major version of 1 or 2. Cheap, for a reader's
/// CanReadFile; readInfo() and decode() validate the rest.
constexpr size_t kHeaderProbeBytes = 12;
bool isGatunHeader(const uint8_t* head, size_t size);

/// Read and validate the header, section table, checksums and metadata.
Status readInfo(const uint8_t* data, size_t size, FileInfo& info);

struct DecoderOptions {
  /// Arrays to decode by name; empty means all. (Selected arrays only; others are skipped.)
  std::vector<std::string> pointArrays, cellArrays;
  bool allArrays = true;
  ProgressCallback progress;
  /// Off only for fuzzing: lets mutated inputs reach the section decoders.
  bool verifyChecksums = true;
  /// Threads for decoding the pieces of a multi-piece file at once (0: all cores).
  unsigned threads = 0;
};

/// Decode a complete .gtn byte stream into `mesh` (replacing its contents).
Status decode(const uint8_t* data, size_t size, Mesh& mesh, const DecoderOptions& options = {},
              DecodeStats* stats = nullptr);

/// Whole-file helpers (the CLI, tests and benchmarks use them).
Status readFile(const std::string& path, std::vector<uint8_t>& bytes);
Status writeFile(const std::string& path, const std::vector<uint8_t>& bytes);

} // namespace gatun
