#include "SurfaceCutBorder.h"

#include <algorithm>
#include <utility>

namespace gatun {

bool SurfaceCutBorder::popOpenEdge(uint32_t& id) {
  while (!Queue.empty()) {
    id = Queue.pop();
    Edges[id].queued = false;
    if (Edges[id].open) return true;
    FreeSlots.push_back(id);
  }
  return false;
}

void SurfaceCutBorder::close(uint32_t id) {
  OpenEdge& e = Edges[id];
  e.open = false;
  Lists.remove(e.v[0], id);
  Lists.remove(e.v[1], id);
  --OpenCount;
  if (!e.queued) FreeSlots.push_back(id);
}

void SurfaceCutBorder::touch(uint32_t a, uint32_t b, uint32_t opposite) {
  if (a > b) std::swap(a, b);
  const auto l = Lists.at(Lists.count(a) <= Lists.count(b) ? a : b);
  Work += l.size();
  for (uint32_t id : l)
    if (Edges[id].v[0] == a && Edges[id].v[1] == b) {
      close(id);
      return;
    }
  uint32_t id;
  if (!FreeSlots.empty()) {
    id = FreeSlots.back();
    FreeSlots.pop_back();
  } else {
    id = uint32_t(Edges.size());
    Edges.emplace_back();
  }
  Edges[id] = OpenEdge{{a, b}, opposite, true, true};
  Lists.add(a, id);
  Lists.add(b, id);
  Queue.push(id);
  PeakOpen = std::max(PeakOpen, ++OpenCount);
}

void SurfaceCutBorder::candidates(uint32_t edge, std::vector<Candidate>& out) {
  out.clear();
  const OpenEdge& cur = Edges[edge];
  for (uint32_t end : cur.v) {
    const auto l = Lists.at(end);
    Work += l.size();
    for (uint32_t id : l) {
      if (id == edge) continue;
      const OpenEdge& g = Edges[id];
      uint32_t w = g.v[0] == end ? g.v[1] : g.v[0];
      if (w == cur.v[0] || w == cur.v[1]) continue;
      auto it = std::find_if(out.begin(), out.end(), [w](const Candidate& c) { return c.vertex == w; });
      if (it == out.end()) out.push_back({w, 1});
      else ++it->score;
    }
  }
  sortByScore(out);
}

void SurfaceCutBorder::attach(uint32_t edge, uint32_t apex) {
  const uint32_t a = Edges[edge].v[0], b = Edges[edge].v[1];
  touch(a, apex, b);
  touch(b, apex, a);
  close(edge);
}

void SurfaceCutBorder::attachSeed(const uint32_t v[3]) {
  touch(v[0], v[1], v[2]);
  touch(v[1], v[2], v[0]);
  touch(v[0], v[2], v[1]);
}

uint64_t SurfaceCutBorder::workingSetBytes() const {
  return Edges.capacity() * sizeof(OpenEdge) + FreeSlots.capacity() * 4 + Lists.bytes() + Queue.bytes();
}

} // namespace gatun
