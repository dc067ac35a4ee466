#include "SectionCacheImpl.h"

namespace gatun {

SectionCache::SectionCache(uint64_t maxBytes) : P(std::make_unique<Impl>(maxBytes)) {}
SectionCache::~SectionCache() = default;
uint64_t SectionCache::bytes() const { return P->bytes(); }
void SectionCache::clear() { P->clear(); }

WholeSection SectionCache::Impl::find(const SectionView& s, size_t expected) const {
  std::lock_guard<std::mutex> lock(M);
  for (const Entry& e : Entries)
    if (e.matches(s, expected)) return e.values;
  return nullptr;
}

void SectionCache::Impl::keep(const SectionView& s, size_t expected, WholeSection values) {
  std::lock_guard<std::mutex> lock(M);
  for (const Entry& e : Entries)
    if (e.matches(s, expected)) return; // another stream kept it first
  if (Bytes + values->size() > MaxBytes) return;
  Bytes += values->size();
  Entries.push_back(Entry{s.data, s.size, expected, s.crc, s.method, std::move(values)});
}

uint64_t SectionCache::Impl::bytes() const {
  std::lock_guard<std::mutex> lock(M);
  return Bytes;
}

void SectionCache::Impl::clear() {
  std::lock_guard<std::mutex> lock(M);
  Entries.clear();
  Bytes = 0;
}

} // namespace gatun
