// Per-vertex lists of open cut-border elements, in one pool. A std::vector per vertex costs an
// allocation per vertex and 24 bytes even when empty; most vertices' lists are short-lived.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace gatun {

/// Items are 32-bit ids. Removal swaps with the last item: the order of a list depends only on
/// the sequence of operations, which the encoder and decoder perform identically.
///
/// All lists live in one pool of chunks of 4 << k ids: a full list moves to a chunk twice its
/// size, and an emptied list (its vertex's star is done) gives its chunk to a free list of that
/// size for the next vertex. Nothing is allocated per vertex once the pool has grown to the
/// border's peak: a std::vector per vertex cost a malloc / free pair or more per vertex (a tenth
/// of the decoder's instructions). Items stay 4-byte ids: copying the faces' vertices into the
/// lists saved instructions but made the pool four times larger, out of L2, and the decoder
/// slower (measured).
class VertexLists {
public:
  void reserve(size_t vertices) { Heads.reserve(vertices); }
  void addVertex() { Heads.push_back(Head{}); }
  size_t size() const { return Heads.size(); }
  /// A vertex's list, as a range of ids.
  struct Range {
    const uint32_t *b, *e;
    const uint32_t* begin() const { return b; }
    const uint32_t* end() const { return e; }
    size_t size() const { return size_t(e - b); }
  };
  Range at(uint32_t v) const {
    const Head& h = Heads[v];
    const uint32_t* b = Pool.data() + h.offset;
    return {b, b + h.size};
  }
  uint32_t count(uint32_t v) const { return Heads[v].size; }

  void add(uint32_t v, uint32_t item) {
    Head& h = Heads[v];
    if (h.size == capacity(h)) grow(h);
    Pool[h.offset + h.size++] = item;
  }
  /// Removes the first occurrence of `item` (if any), the last item taking its place.
  void remove(uint32_t v, uint32_t item) {
    Head& h = Heads[v];
    uint32_t* l = Pool.data() + h.offset;
    const uint32_t n = h.size;
    for (uint32_t i = 0; i < n; ++i)
      if (l[i] == item) {
        l[i] = l[n - 1];
        h.size = n - 1;
        if (n == 1) {
          Free[h.cls].push_back(h.offset);
          h.cls = kNone;
        }
        return;
      }
  }
  /// Bytes held: list heads, the pool and its free lists (O(1) but for the few free lists:
  /// sampled often).
  uint64_t bytes() const {
    uint64_t b = Heads.capacity() * sizeof(Head) + Pool.capacity() * sizeof(uint32_t);
    for (const auto& f : Free) b += f.capacity() * sizeof(uint32_t);
    return b;
  }

private:
  static constexpr uint8_t kNone = 0xFF;
  static constexpr int kClasses = 30; // chunks of 4 << k ids: 4 << 29 is past any list's size
  struct Head {
    uint32_t offset = 0, size = 0;
    uint8_t cls = kNone;
  };
  static uint32_t capacity(const Head& h) { return h.cls == kNone ? 0 : 4u << h.cls; }
  uint32_t chunk(uint8_t cls) {
    auto& f = Free[cls];
    if (!f.empty()) {
      const uint32_t off = f.back();
      f.pop_back();
      return off;
    }
    const uint32_t off = uint32_t(Pool.size());
    Pool.resize(Pool.size() + (size_t(4) << cls));
    return off;
  }
  void grow(Head& h) {
    const uint8_t cls = h.cls == kNone ? 0 : uint8_t(h.cls + 1);
    const uint32_t off = chunk(cls); // may move the pool: offsets stay valid, pointers do not
    if (h.size) {
      std::copy(Pool.begin() + h.offset, Pool.begin() + h.offset + h.size, Pool.begin() + off);
      Free[h.cls].push_back(h.offset);
    }
    h.offset = off;
    h.cls = cls;
  }
  std::vector<Head> Heads;
  std::vector<uint32_t> Pool;
  std::vector<uint32_t> Free[kClasses];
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
