// Gatun core: figures the codec reports (sizes per part, command histogram, working set).
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace gatun {

/// The four tetrahedron commands of the paper (Section 3.2) plus the format's fallbacks.
enum class Command : uint8_t { Face = 0, Vertex = 1, Explicit = 2, Index = 3, Seed = 4, Raw = 5 };
constexpr int kCommandKinds = 6;
const char* commandName(Command c);

struct SectionSize {
  std::string name; // e.g. "boundary", "connectivity", "geometry", "point:density"
  uint64_t bytes = 0;
  std::string method; // coding method chosen ("predictive", "zstd", "lzma", "raw")
};

struct EncodeStats {
  uint64_t points = 0, tets = 0, boundaryFaces = 0, isolatedPoints = 0, seedTets = 0, rawTets = 0;
  uint64_t boundaryBytes = 0;     // boundary surface connectivity
  uint64_t connectivityBytes = 0; // tetrahedron commands
  uint64_t geometryBytes = 0;     // point coordinates
  uint64_t pointDataBytes = 0;
  uint64_t cellDataBytes = 0;
  uint64_t orderBytes = 0;        // original point/cell/vertex order (keepOriginalOrder)
  uint64_t otherBytes = 0;        // header, section table, metadata, field data
  uint64_t totalBytes = 0;
  /// Multi-piece files: pieces made, the piece maps (global point/cell ids), and the points
  /// stored more than once (once per piece that uses them) with their bytes in the fields above.
  uint32_t pieces = 1;
  uint64_t pieceMapBytes = 0;
  uint64_t repeatedPoints = 0;
  std::array<uint64_t, kCommandKinds> commands{};
  /// FACE{order} histogram: orders 0, 1, 2 and >2 (the paper's Table 3).
  std::array<uint64_t, 4> faceOrders{};
  std::vector<SectionSize> sections;
};

struct DecodeStats {
  uint64_t points = 0, tets = 0;
  uint64_t peakCutBorderFaces = 0;   // partly-used faces alive at once
  uint64_t peakWorkingSetBytes = 0;  // decoder state excluding caller-owned output
};

} // namespace gatun
