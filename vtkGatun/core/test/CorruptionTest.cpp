// Truncated, corrupted and hostile files: always a clear error, never a crash, a hang or an
// allocation sized by a count read from the file. Run under ASan/UBSan in CI.
#include "Checksum.h"
#include "TestMeshes.h"
#include "gatun/Gatun.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstring>

using namespace gatun;
using namespace gatun::testing;

namespace {

std::vector<uint8_t> sampleFile(bool keepOrder, bool arrays) {
  Mesh m = latticeMesh(5, 4, 4, false);
  if (arrays) addAllArrayKinds(m);
  std::vector<uint8_t> bytes;
  EncoderOptions o;
  o.keepOriginalOrder = keepOrder;
  EXPECT_TRUE(encode(m, o, bytes).isOk());
  return bytes;
}

Status tryDecode(const std::vector<uint8_t>& b, bool verify = true) {
  Mesh m;
  DecoderOptions o;
  o.verifyChecksums = verify;
  return decode(b.data(), b.size(), m, o);
}

// Container layout (FORMAT.md): 24-byte header, then 32-byte entries
// {u8 kind, u8 method, u16, u32 index, u64 offset, u64 size, u32 crc, u32}.
struct Entry {
  uint8_t kind;
  uint64_t offset, size;
};

uint64_t le(const uint8_t* p, int n) {
  uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= uint64_t(p[i]) << (8 * i);
  return v;
}

void putLe(uint8_t* p, uint64_t v, int n) {
  for (int i = 0; i < n; ++i) p[i] = uint8_t(v >> (8 * i));
}

std::vector<Entry> entries(const std::vector<uint8_t>& b) {
  std::vector<Entry> e;
  uint32_t n = uint32_t(le(&b[12], 4));
  for (uint32_t i = 0; i < n; ++i) {
    const uint8_t* p = &b[24 + 32 * i];
    e.push_back({p[0], le(p + 8, 8), le(p + 16, 8)});
  }
  return e;
}

/// Recomputes every section CRC and the header CRC after an edit.
void fixChecksums(std::vector<uint8_t>& b) {
  auto es = entries(b);
  for (size_t i = 0; i < es.size(); ++i)
    if (es[i].offset <= b.size() && es[i].size <= b.size() - es[i].offset) // lying entries keep their CRC
      putLe(&b[24 + 32 * i + 24], crc32(b.data() + es[i].offset, es[i].size), 4);
  size_t tableEnd = 24 + 32 * es.size();
  std::vector<uint8_t> head(b.begin(), b.begin() + tableEnd);
  std::memset(&head[20], 0, 4);
  putLe(&b[20], crc32(head.data(), head.size()), 4);
}

} // namespace

TEST(Corruption, EveryTruncationFails) {
  for (bool keep : {true, false}) {
    std::vector<uint8_t> b = sampleFile(keep, false);
    for (size_t n = 0; n < b.size(); ++n) {
      std::vector<uint8_t> t(b.begin(), b.begin() + n);
      Status s = tryDecode(t);
      ASSERT_FALSE(s.isOk()) << "truncated at " << n;
      EXPECT_FALSE(s.message().empty());
    }
    EXPECT_TRUE(tryDecode(b).isOk());
  }
}

TEST(Corruption, FlippedBytesAreDetectedByChecksums) {
  std::vector<uint8_t> b = sampleFile(true, true);
  for (size_t i = 0; i < b.size(); i += 7) {
    std::vector<uint8_t> t = b;
    t[i] ^= 0x5A;
    Status s = tryDecode(t);
    EXPECT_FALSE(s.isOk()) << "flip at " << i;
  }
}

TEST(Corruption, FlippedBytesWithoutChecksumsNeverCrash) {
  // With checksums off the decoders themselves meet the damage: any outcome but a crash, a hang
  // or a wrong "success" with the wrong counts is acceptable.
  for (bool keep : {true, false}) {
    std::vector<uint8_t> b = sampleFile(keep, true);
    Mesh ref;
    ASSERT_TRUE(decode(b.data(), b.size(), ref).isOk());
    uint32_t rng = 12345;
    for (int trial = 0; trial < 400; ++trial) {
      std::vector<uint8_t> t = b;
      rng = rng * 1103515245u + 12345u;
      size_t at = 24 + (rng >> 8) % (t.size() - 24);
      t[at] ^= uint8_t(1u << (rng % 8));
      Mesh m;
      DecoderOptions o;
      o.verifyChecksums = false;
      Status s = decode(t.data(), t.size(), m, o);
      if (s.isOk()) {
        EXPECT_EQ(m.pointCount(), ref.pointCount());
        EXPECT_EQ(m.tetCount(), ref.tetCount());
        for (uint32_t v : m.tets) ASSERT_LT(v, m.pointCount());
      }
    }
  }
}

TEST(Corruption, HostileCountsAreRejectedQuickly) {
  std::vector<uint8_t> b = sampleFile(true, false);
  auto es = entries(b);
  ASSERT_EQ(es[0].kind, 1); // Meta first: u64 points, u64 tets, u64 boundary, u64 raw
  const uint64_t huge[] = {0xFFFFFFFEull, uint64_t(1) << 31, uint64_t(1) << 39, 0xFFFFFFFFFFFFFFFFull};
  for (int field = 0; field < 4; ++field)
    for (uint64_t v : huge) {
      std::vector<uint8_t> t = b;
      putLe(&t[es[0].offset + 8 * field], v, 8);
      fixChecksums(t);
      auto start = std::chrono::steady_clock::now();
      Status s = tryDecode(t);
      double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      EXPECT_FALSE(s.isOk()) << "field " << field << " = " << v;
      EXPECT_LT(secs, 5.0);
    }
}

TEST(Corruption, SectionTableLies) {
  std::vector<uint8_t> b = sampleFile(true, false);
  auto es = entries(b);
  for (size_t i = 0; i < es.size(); ++i) {
    for (uint64_t v : {uint64_t(0), uint64_t(b.size()), uint64_t(1) << 62}) {
      std::vector<uint8_t> t = b;
      putLe(&t[24 + 32 * i + 16], v, 8); // size
      fixChecksums(t);
      EXPECT_FALSE(tryDecode(t).isOk()) << "section " << i << " size " << v;
      t = b;
      putLe(&t[24 + 32 * i + 8], v, 8); // offset
      fixChecksums(t);
      Status s = tryDecode(t);
      if (v != es[i].offset) EXPECT_FALSE(s.isOk()) << "section " << i << " offset " << v;
    }
  }
  std::vector<uint8_t> t = b;
  putLe(&t[12], 1u << 30, 4); // section count
  EXPECT_FALSE(tryDecode(t).isOk());
}

TEST(Corruption, NotAGatunFile) {
  std::vector<uint8_t> junk(1000, 0x42);
  Status s = tryDecode(junk);
  EXPECT_EQ(s.code(), StatusCode::Corrupt);
  EXPECT_NE(s.message().find("not a Gatun"), std::string::npos);
  FileInfo info;
  EXPECT_FALSE(readInfo(junk.data(), junk.size(), info).isOk());
  EXPECT_FALSE(readInfo(nullptr, 0, info).isOk());
  std::vector<uint8_t> b = sampleFile(true, false);
  b[8] = 99; // version major
  fixChecksums(b);
  s = tryDecode(b);
  EXPECT_EQ(s.code(), StatusCode::Unsupported);
}

TEST(Corruption, RandomPayloadsBehindValidChecksums) {
  // Every section's payload replaced by random bytes (checksums fixed): the decoders must fail
  // cleanly or produce a mesh with valid indices.
  std::vector<uint8_t> b = sampleFile(true, true);
  auto es = entries(b);
  uint32_t rng = 99;
  for (size_t i = 1; i < es.size(); ++i)
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<uint8_t> t = b;
      for (uint64_t k = 0; k < es[i].size; ++k) {
        rng = rng * 1664525u + 1013904223u;
        t[es[i].offset + k] = uint8_t(rng >> 24);
      }
      fixChecksums(t);
      Mesh m;
      Status s = decode(t.data(), t.size(), m);
      if (s.isOk())
        for (uint32_t v : m.tets) ASSERT_LT(v, m.pointCount());
    }
}

TEST(Corruption, DamagedWholeSectionsAreNamedWhenSetUpTogether) {
  // Sections decompressed whole at open (zstd / lzma / stored) are set up on several threads
  // when there are two or more: damage to any one of them must still fail the decode with
  // that section's own name, and the others' decoders must not mask it.
  std::vector<uint8_t> b = sampleFile(true, true);
  const auto es = entries(b);
  std::vector<size_t> whole;
  for (size_t i = 0; i < es.size(); ++i) {
    const uint8_t method = b[24 + 32 * i + 1];
    if ((es[i].kind == 4 || es[i].kind == 5 || es[i].kind == 6) && method != 0 && method != 3 && es[i].size > 8)
      whole.push_back(i);
  }
  ASSERT_GE(whole.size(), 2u) << "the sample should have several compressed array sections";
  Mesh ref;
  ASSERT_TRUE(decode(b.data(), b.size(), ref).isOk());
  for (size_t i : whole) {
    std::vector<uint8_t> t = b;
    // Its stream's magic number gone (zstd's frame, lzma's .xz header): no decoder takes it.
    // (Damage within a stored block would decode, to other values: the checksums catch that.)
    std::memset(&t[es[i].offset], 0, 4);
    fixChecksums(t);
    const Status s = tryDecode(t);
    ASSERT_FALSE(s.isOk()) << "section " << i;
    const std::string& msg = s.message();
    const bool named = es[i].kind == 4 ? msg.find("geometry") != std::string::npos
                                       : msg.find("array '") != std::string::npos;
    EXPECT_TRUE(named) << "section " << i << " (kind " << int(es[i].kind) << "): " << msg;
  }
}
