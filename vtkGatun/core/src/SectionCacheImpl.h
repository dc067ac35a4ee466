// The decoding side of gatun::SectionCache: decompressed sections by what identifies them.
#pragma once
#include "Container.h"
#include "gatun/TetStream.h"

#include <memory>
#include <mutex>
#include <vector>

namespace gatun {

/// A section decompressed whole: its values as the array decoder holds them.
using WholeSection = std::shared_ptr<const std::vector<uint8_t>>;

class SectionCache::Impl {
public:
  explicit Impl(uint64_t maxBytes) : MaxBytes(maxBytes) {}
  /// The section `s` decompressed to `expected` bytes, if kept.
  WholeSection find(const SectionView& s, size_t expected) const;
  /// Keeps `values` for `s`, if there is room.
  void keep(const SectionView& s, size_t expected, WholeSection values);
  uint64_t bytes() const;
  void clear();

private:
  struct Entry {
    const uint8_t* data;
    size_t size, expected;
    uint32_t crc;
    Method method;
    WholeSection values;
    bool matches(const SectionView& s, size_t n) const {
      return data == s.data && size == s.size && crc == s.crc && method == s.method && expected == n;
    }
  };
  mutable std::mutex M; // the streams of several threads may open at once
  std::vector<Entry> Entries;
  uint64_t Bytes = 0;
  const uint64_t MaxBytes;
};

} // namespace gatun
