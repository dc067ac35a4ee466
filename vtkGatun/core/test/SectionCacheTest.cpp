// gatun::SectionCache: streams opened after the first take its decompressed sections and must
// hand out the same bits as a stream that decompressed them itself.
#include "TestMeshes.h"
#include "gatun/Gatun.h"

#include <gtest/gtest.h>

#include <cstring>

using namespace gatun;
using namespace gatun::testing;

namespace {

/// Everything a stream hands out, as bytes: every tetrahedron with its links, then at each of
/// its vertices the position and every component of every selected point array, and every
/// component of every selected cell array.
std::vector<uint8_t> streamBytes(const std::vector<uint8_t>& file, const StreamOptions& options, const FileInfo& info) {
  std::vector<uint8_t> out;
  auto put = [&out](const void* p, size_t n) {
    const auto* b = static_cast<const uint8_t*>(p);
    out.insert(out.end(), b, b + n);
  };
  TetStream s;
  const Status opened = s.open(file.data(), file.size(), options);
  EXPECT_TRUE(opened.isOk()) << opened.message();
  if (!opened) return out;
  StreamTet t;
  while (s.next(t)) {
    put(&t.index, sizeof t.index);
    for (int k = 0; k < 4; ++k) {
      put(&t.v[k], sizeof t.v[k]);
      put(&t.face[k].kind, sizeof t.face[k].kind);
      put(&t.face[k].id, sizeof t.face[k].id);
      double p[3];
      s.position(t.v[k], p);
      put(p, sizeof p);
      for (size_t a = 0; a < options.pointArrays.size(); ++a)
        for (uint32_t c = 0; c < s.pointComponents(a); ++c) {
          const double v = s.pointValue(a, t.v[k], c);
          put(&v, sizeof v);
        }
    }
    for (size_t a = 0; a < options.cellArrays.size(); ++a)
      for (uint32_t c = 0; c < s.cellComponents(a); ++c) {
        const double v = s.cellValue(a, c);
        put(&v, sizeof v);
      }
  }
  EXPECT_TRUE(s.status().isOk()) << s.status().message();
  EXPECT_EQ(t.index + 1, info.tets);
  return out;
}

/// A file with arrays of every kind, and the options that select all of them.
void fileWithEveryArray(bool keepOrder, std::vector<uint8_t>& file, FileInfo& info, StreamOptions& all) {
  Mesh m = latticeMesh(6, 6, 5, false);
  addAllArrayKinds(m);
  EncoderOptions o;
  o.keepOriginalOrder = keepOrder;
  ASSERT_TRUE(encode(m, o, file).isOk());
  ASSERT_TRUE(readInfo(file.data(), file.size(), info).isOk());
  for (const ArrayInfo& a : info.pointArrays) all.pointArrays.push_back(a.name);
  for (const ArrayInfo& a : info.cellArrays) all.cellArrays.push_back(a.name);
}

size_t genericSections(const FileInfo& info) {
  size_t n = 0;
  for (const SectionSize& s : info.sections) n += s.method.find("zstd") != std::string::npos || s.method.find("lzma") != std::string::npos;
  return n;
}

} // namespace

TEST(SectionCache, LaterStreamsGiveTheSameBits) {
  for (bool keepOrder : {true, false}) {
    SCOPED_TRACE(keepOrder ? "order kept" : "order not kept");
    std::vector<uint8_t> file;
    FileInfo info;
    StreamOptions plain;
    fileWithEveryArray(keepOrder, file, info, plain);
    // Without sections stored whole there would be nothing to keep, and nothing tested.
    ASSERT_GE(genericSections(info), 2u);
    const std::vector<uint8_t> expected = streamBytes(file, plain, info);
    ASSERT_FALSE(expected.empty());
    SectionCache cache;
    StreamOptions cached = plain;
    cached.sections = &cache;
    EXPECT_TRUE(streamBytes(file, cached, info) == expected) << "the stream that fills the cache";
    const uint64_t held = cache.bytes();
    EXPECT_GT(held, 0u);
    EXPECT_TRUE(streamBytes(file, cached, info) == expected) << "a stream that takes from the cache";
    EXPECT_EQ(cache.bytes(), held) << "the second stream decompressed again";
    // The same bytes somewhere else are another file as far as the cache knows: kept again.
    const std::vector<uint8_t> copy = file;
    EXPECT_TRUE(streamBytes(copy, cached, info) == expected);
    EXPECT_EQ(cache.bytes(), 2 * held);
    cache.clear();
    EXPECT_EQ(cache.bytes(), 0u);
    // A cache with no room keeps nothing and changes nothing.
    SectionCache none(0);
    cached.sections = &none;
    EXPECT_TRUE(streamBytes(file, cached, info) == expected);
    EXPECT_EQ(none.bytes(), 0u);
  }
}
