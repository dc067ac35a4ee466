// Per-vertex lists of open cut-border elements, in one pool. A std::vector per vertex costs an
// allocation per vertex and 24 bytes even when empty; most vertices' lists are short-lived.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace gatun {

/// Items are 32-bit ids. Removal swaps with the last item: the order of a list depends only on
/// the sequence of operations, which the encoder and decoder perform identically.
class VertexLists {
public:
  void reserve(size_t vertices) { Lists.reserve(vertices); }
  void addVertex() { Lists.emplace_back(); }
  size_t size() const { return Lists.size(); }
  void add(uint32_t v, uint32_t item) { Lists[v].push_back(item); }
  void remove(uint32_t v, uint32_t item) {
    auto& l = Lists[v];
    for (size_t i = 0; i < l.size(); ++i)
      if (l[i] == item) {
        l[i] = l.back();
        l.pop_back();
        // A vertex whose star is done gives back a large list; small ones keep their few bytes
        // (freeing them on every emptying costs more time than they are worth).
        if (l.empty() && l.capacity() > 16) l.shrink_to_fit();
        return;
      }
  }
  const std::vector<uint32_t>& at(uint32_t v) const { return Lists[v]; }
  uint64_t bytes(size_t entries) const;

private:
  std::vector<std::vector<uint32_t>> Lists;
};

/// FIFO of ids with amortised compaction (the paper's current/next surface queues in one:
/// faces are generated iteration after iteration, so FIFO order is layer order).
class IdQueue {
public:
  void push(uint32_t id) { Items.push_back(id); }
  bool empty() const { return Head == Items.size(); }
  uint32_t pop() {
    uint32_t id = Items[Head++];
    if (Head > 4096 && Head * 2 > Items.size()) {
      Items.erase(Items.begin(), Items.begin() + Head);
      Head = 0;
    }
    return id;
  }
  size_t size() const { return Items.size() - Head; }
  uint64_t bytes() const { return Items.capacity() * sizeof(uint32_t); }

private:
  std::vector<uint32_t> Items;
  size_t Head = 0;
};

} // namespace gatun
