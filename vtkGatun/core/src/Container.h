// The .gtn container: magic, version, section table with a CRC-32 per section (FORMAT.md §2).
#pragma once
#include "gatun/Status.h"

#include <cstdint>
#include <string>
#include <vector>

namespace gatun {

constexpr uint16_t kVersionMajor = 1;
constexpr uint16_t kVersionMinor = 0;
/// Multi-piece files (FORMAT.md §11): a piece table and one version-1 stream per piece.
constexpr uint16_t kPiecedVersionMajor = 2;
constexpr uint16_t kPiecedVersionMinor = 0;
constexpr uint8_t kMagic[8] = {0x89, 'G', 'T', 'N', '\r', '\n', 0x1A, '\n'};
constexpr size_t kHeaderBytes = 24;
constexpr size_t kSectionEntryBytes = 32;
constexpr uint32_t kMaxSections = 1u << 16;

/// Section kinds. Values are part of the format.
enum class SectionKind : uint8_t {
  Meta = 1, Surface = 2, Tets = 3, Geometry = 4, PointArray = 5, CellArray = 6,
  FieldData = 7, PointOrder = 8, CellOrder = 9, TetVertexOrder = 10,
  // version 2 only
  PieceTable = 11, Piece = 12, PieceMap = 13
};

/// How a section's payload is coded. Values are part of the format.
enum class Method : uint8_t {
  RangeCoded = 0, // the codec's own adaptive range coding (connectivity, predictive arrays)
  Zstd = 1,       // byte-shuffled values, zstd frame
  Lzma = 2,       // byte-shuffled values, raw .xz stream
  Raw = 3,        // stored
  ZstdDelta = 4,  // key differences to the previous tuple in storage order, byte-shuffled, zstd
  LzmaDelta = 5   // the same with lzma
};
constexpr uint8_t kMaxMethod = 5;
const char* methodName(Method m);

struct Section {
  SectionKind kind = SectionKind::Meta;
  Method method = Method::Raw;
  uint32_t index = 0; // array index for PointArray / CellArray
  std::vector<uint8_t> payload;
};

struct SectionView {
  SectionKind kind;
  Method method;
  uint32_t index;
  const uint8_t* data;
  size_t size;
  uint32_t crc = 0; // as the section table states it
};

void writeContainer(const std::vector<Section>& sections, std::vector<uint8_t>& out,
                    uint16_t major = kVersionMajor, uint16_t minor = kVersionMinor);
/// Parses the header and table; checks bounds, the section kinds of the version and (if asked)
/// every CRC. Without `major`, only version 1 is accepted (a version-2 file gets an error that
/// says how to read it); with it, versions 1 and 2, and the version found is stored there.
Status parseContainer(const uint8_t* data, size_t size, bool verifyChecksums,
                      std::vector<SectionView>& sections, uint16_t* major = nullptr);
bool hasMagic(const uint8_t* data, size_t size);

} // namespace gatun
