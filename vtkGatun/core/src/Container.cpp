#include "Container.h"
#include "gatun/Decoder.h"

#include "ByteIO.h"
#include "Checksum.h"

#include <cstring>
#include <sstream>

namespace gatun {

const char* methodName(Method m) {
  switch (m) {
    case Method::RangeCoded: return "range";
    case Method::Zstd: return "zstd";
    case Method::Lzma: return "lzma";
    case Method::Raw: return "raw";
    case Method::ZstdDelta: return "zstd+delta";
    case Method::LzmaDelta: return "lzma+delta";
  }
  return "?";
}

bool hasMagic(const uint8_t* data, size_t size) {
  return size >= sizeof(kMagic) && std::memcmp(data, kMagic, sizeof(kMagic)) == 0;
}

bool isGatunHeader(const uint8_t* head, size_t size) {
  if (size < kHeaderProbeBytes || !hasMagic(head, size)) return false;
  const uint16_t major = uint16_t(head[8] | (head[9] << 8));
  return major == kVersionMajor || major == kPiecedVersionMajor;
}

// Layout: magic[8] u16 major u16 minor u32 sectionCount u32 flags(0) u32 headerCrc,
// then sectionCount entries of {u8 kind, u8 method, u16 0, u32 index, u64 offset, u64 size,
// u32 crc, u32 0}; headerCrc covers the header (with the crc field zero) and the table.
void writeContainer(const std::vector<Section>& sections, std::vector<uint8_t>& out, uint16_t major,
                    uint16_t minor) {
  size_t start = out.size();
  ByteWriter w(out);
  w.bytes(kMagic, sizeof(kMagic));
  w.u16(major);
  w.u16(minor);
  w.u32(uint32_t(sections.size()));
  w.u32(0);
  w.u32(0); // header CRC, patched below
  uint64_t offset = kHeaderBytes + kSectionEntryBytes * sections.size();
  for (const Section& s : sections) {
    w.u8(uint8_t(s.kind));
    w.u8(uint8_t(s.method));
    w.u16(0);
    w.u32(s.index);
    w.u64(offset);
    w.u64(s.payload.size());
    w.u32(crc32(s.payload.data(), s.payload.size()));
    w.u32(0);
    offset += s.payload.size();
  }
  uint32_t hc = crc32(out.data() + start, out.size() - start);
  for (int i = 0; i < 4; ++i) out[start + 20 + i] = uint8_t(hc >> (8 * i));
  for (const Section& s : sections) w.bytes(s.payload.data(), s.payload.size());
}

Status parseContainer(const uint8_t* data, size_t size, bool verifyChecksums,
                      std::vector<SectionView>& sections, uint16_t* majorOut) {
  if (!hasMagic(data, size)) return {StatusCode::Corrupt, "not a Gatun .gtn file (bad magic bytes)"};
  if (size < kHeaderBytes) return {StatusCode::Truncated, "file ends inside the header"};
  ByteReader r(data + 8, size - 8);
  uint16_t major = r.u16(), minor = r.u16();
  uint32_t count = r.u32();
  r.u32();
  uint32_t headerCrc = r.u32();
  if (major == kPiecedVersionMajor && !majorOut)
    return {StatusCode::Unsupported, "a multi-piece .gtn file (version 2): decode it whole or stream it one piece at a time"};
  if (major != kVersionMajor && major != kPiecedVersionMajor) {
    std::ostringstream m;
    m << "unsupported .gtn version " << major << "." << minor << " (this build reads " << kVersionMajor
      << ".x and " << kPiecedVersionMajor << ".x)";
    return {StatusCode::Unsupported, m.str()};
  }
  if (majorOut) *majorOut = major;
  const uint8_t firstKind = major == kVersionMajor ? 1 : 11, lastKind = major == kVersionMajor ? 10 : 13;
  if (count == 0 || count > kMaxSections) return {StatusCode::Corrupt, "implausible section count"};
  uint64_t tableEnd = kHeaderBytes + uint64_t(count) * kSectionEntryBytes;
  if (tableEnd > size) return {StatusCode::Truncated, "file ends inside the section table"};
  if (verifyChecksums) {
    std::vector<uint8_t> head(data, data + tableEnd);
    std::memset(head.data() + 20, 0, 4);
    if (crc32(head.data(), head.size()) != headerCrc)
      return {StatusCode::Corrupt, "header checksum mismatch (file is corrupted)"};
  }
  ByteReader t(data + kHeaderBytes, size_t(tableEnd - kHeaderBytes));
  sections.clear();
  for (uint32_t i = 0; i < count; ++i) {
    SectionView v;
    uint8_t kind = t.u8(), method = t.u8();
    t.u16();
    v.index = t.u32();
    uint64_t off = t.u64(), len = t.u64();
    uint32_t crc = t.u32();
    t.u32();
    if (kind < firstKind || kind > lastKind || method > kMaxMethod) return {StatusCode::Corrupt, "unknown section kind or method"};
    if (off < tableEnd || off > size || len > size - off) {
      std::ostringstream m;
      m << "section " << i << " lies outside the file (" << (off > size ? "offset" : "size")
        << " past the end: truncated or corrupted)";
      return {StatusCode::Truncated, m.str()};
    }
    v.kind = SectionKind(kind);
    v.method = Method(method);
    v.data = data + off;
    v.size = size_t(len);
    v.crc = crc;
    if (verifyChecksums && crc32(v.data, v.size) != crc) {
      std::ostringstream m;
      m << "checksum mismatch in section " << i << " (file is corrupted)";
      return {StatusCode::Corrupt, m.str()};
    }
    sections.push_back(v);
  }
  return Status::ok();
}

} // namespace gatun
