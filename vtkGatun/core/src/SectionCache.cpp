#include "SectionCacheImpl.h"

namespace gatun {

SectionCache::SectionCache(uint64_t maxBytes) : P(std::make_unique<Impl>(maxBytes)) {}
SectionCache::~SectionCache() = default;
uint64_t SectionCache::bytes() const { return P->bytes(); }
void SectionCache::clear() { P->clear(); }

WholeSection SectionCache::Impl::find(const WholeKey& key) const {
  std::lock_guard<std::mutex> lock(M);
  for (const auto& e : Entries)
    if (e.first == key) return e.second;
  return nullptr;
}

void SectionCache::Impl::keep(const WholeKey& key, WholeSection values) {
  std::lock_guard<std::mutex> lock(M);
  for (const auto& e : Entries)
    if (e.first == key) return; // another stream kept it first
  if (Bytes + values->size() > MaxBytes) return;
  Bytes += values->size();
  Entries.emplace_back(key, std::move(values));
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
