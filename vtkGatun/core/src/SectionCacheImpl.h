// The decoding side of gatun::SectionCache: decompressed sections by what identifies them.
#pragma once
#include "Container.h"
#include "gatun/Mesh.h"
#include "gatun/TetStream.h"

#include <memory>
#include <mutex>
#include <vector>

namespace gatun {

/// A section decompressed whole: its values as the array decoder holds them.
using WholeSection = std::shared_ptr<const std::vector<uint8_t>>;

/// What a section's decompressed values depend on: its bytes (where they are, how many, the
/// section table's CRC of them, the method) and what the file's metadata says they hold.
struct WholeKey {
  const uint8_t* data;
  size_t size, expected; // compressed, decompressed
  uint32_t crc, components;
  Method method;
  ScalarType type;
  WholeKey(const SectionView& s, size_t bytes, ScalarType t, uint32_t comps)
      : data(s.data), size(s.size), expected(bytes), crc(s.crc), components(comps), method(s.method), type(t) {}
  bool operator==(const WholeKey& o) const {
    return data == o.data && size == o.size && expected == o.expected && crc == o.crc &&
           components == o.components && method == o.method && type == o.type;
  }
};

class SectionCache::Impl {
public:
  explicit Impl(uint64_t maxBytes) : MaxBytes(maxBytes) {}
  /// The section's values, if kept.
  WholeSection find(const WholeKey& key) const;
  /// Keeps `values` for the section, if there is room.
  void keep(const WholeKey& key, WholeSection values);
  uint64_t bytes() const;
  void clear();

private:
  mutable std::mutex M; // the streams of several threads may open at once
  std::vector<std::pair<WholeKey, WholeSection>> Entries;
  uint64_t Bytes = 0;
  const uint64_t MaxBytes;
};

} // namespace gatun
