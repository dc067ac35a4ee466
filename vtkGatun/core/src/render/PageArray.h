// Arrays in their own anonymous memory mappings, for the ray caster's large per-frame buffers.
// Through malloc, a frame's buffers stay in the heap of whichever thread allocated them (glibc
// keeps freed blocks per thread arena, and raises its mmap threshold after each large free), so
// over frames whose threads trade arenas the resident set grows to the sum of the arenas' peaks.
// A mapping is returned to the system when it is freed: the resident set follows the frame.
#pragma once
#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <new>
#include <type_traits>

namespace gatun {

/// Raw pages: n bytes rounded up to the page size; huge pages are asked for from 2 MiB on (fewer
/// page faults on the first touch). `populate`: made resident at once, in one call, for memory
/// that will all be written (a page fault costs several microseconds in a virtual machine).
/// Throws std::bad_alloc when the system has none.
inline void* mapPages(size_t bytes, bool populate = false) {
  const int flags = MAP_PRIVATE | MAP_ANONYMOUS | (populate ? MAP_POPULATE : 0);
  void* p = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, flags, -1, 0);
  if (p == MAP_FAILED) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
  if (bytes >= (size_t(2) << 20)) ::madvise(p, bytes, MADV_HUGEPAGE);
#endif
  return p;
}

inline void unmapPages(void* p, size_t bytes) {
  if (p) ::munmap(p, bytes);
}

/// A growable array of trivially copyable T in one mapping (zero-filled pages). Reserving is
/// cheap: pages become resident when first written, so a generous reserve() costs address
/// space only and spares the copies (and page faults) of growing.
template <typename T> class PageArray {
  static_assert(std::is_trivially_copyable<T>::value, "PageArray moves its elements with memcpy");

public:
  PageArray() = default;
  PageArray(const PageArray&) = delete;
  PageArray& operator=(const PageArray&) = delete;
  ~PageArray() { release(); }

  T& operator[](size_t i) { return Data[i]; }
  const T& operator[](size_t i) const { return Data[i]; }
  T* data() { return Data; }
  const T* data() const { return Data; }
  T* begin() { return Data; }
  T* end() { return Data + Size; }
  const T* begin() const { return Data; }
  const T* end() const { return Data + Size; }
  size_t size() const { return Size; }
  bool empty() const { return Size == 0; }
  size_t capacity() const { return Capacity; }
  /// What is resident at most: the pages written so far.
  size_t bytesUsed() const { return Size * sizeof(T); }

  void reserve(size_t n) {
    if (n <= Capacity) return;
    T* next = static_cast<T*>(mapPages(n * sizeof(T)));
    if (Size) std::memcpy(static_cast<void*>(next), Data, Size * sizeof(T));
    unmapPages(Data, Capacity * sizeof(T));
    Data = next;
    Capacity = n;
  }
  /// Grows by a quarter (not double): these are the largest buffers of a frame.
  void push_back(const T& v) {
    if (Size == Capacity) reserve(Capacity + Capacity / 4 + 1024);
    Data[Size++] = v;
  }
  /// n zero-filled elements (whatever was there is dropped).
  void assignZero(size_t n) {
    release();
    reserve(n);
    Size = n;
  }
  void release() {
    unmapPages(Data, Capacity * sizeof(T));
    Data = nullptr;
    Size = Capacity = 0;
  }

private:
  T* Data = nullptr;
  size_t Size = 0, Capacity = 0;
};

} // namespace gatun
