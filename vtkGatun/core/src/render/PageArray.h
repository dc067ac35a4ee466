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

/// Huge pages are asked for from this size on.
constexpr size_t kHugePageBytes = size_t(2) << 20;

/// The length of the mapping mapPages() makes for `bytes`: whole huge pages from their size on.
inline size_t mappedLength(size_t bytes) {
  return bytes < kHugePageBytes ? bytes : (bytes + kHugePageBytes - 1) & ~(kHugePageBytes - 1);
}

/// Raw pages: n bytes rounded up to the page size; from 2 MiB on, whole huge pages on a 2 MiB
/// boundary, asked for as such. The first touch of a 4 KiB page costs a page fault of about
/// 9 us in the virtual machines this was measured on (a 2 MiB page, 0.3 ms: 0.15 us per 4 KiB),
/// and the kernel gives huge pages only to whole aligned 2 MiB ranges, which a mapping of any
/// other length or start mostly is not: a frame of the 1.08M grid at 512^2 took 3,800 page
/// faults with the mappings as they came, 1,770 aligned (its time moved within the noise, by
/// 0.5%; the peak resident set by 1 MiB). Untouched pages cost nothing. `populate`: made
/// resident at once, for memory that will all be written. Throws std::bad_alloc when the
/// system has none.
inline void* mapPages(size_t bytes, bool populate = false) {
  const int flags = MAP_PRIVATE | MAP_ANONYMOUS;
  if (bytes < kHugePageBytes) {
    void* p = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, flags | (populate ? MAP_POPULATE : 0), -1, 0);
    if (p == MAP_FAILED) throw std::bad_alloc();
    return p;
  }
  if (bytes > SIZE_MAX / 2) throw std::bad_alloc(); // (no rounding past the address space)
  const size_t len = mappedLength(bytes);
  void* raw = ::mmap(nullptr, len + kHugePageBytes, PROT_READ | PROT_WRITE, flags, -1, 0);
  if (raw == MAP_FAILED) throw std::bad_alloc();
  const uintptr_t r = reinterpret_cast<uintptr_t>(raw);
  const uintptr_t a = (r + kHugePageBytes - 1) & ~uintptr_t(kHugePageBytes - 1);
  if (a > r) ::munmap(raw, a - r); // the unaligned head and tail go back at once
  if (r + kHugePageBytes > a) ::munmap(reinterpret_cast<void*>(a + len), r + kHugePageBytes - a);
  void* p = reinterpret_cast<void*>(a);
#ifdef MADV_HUGEPAGE
  ::madvise(p, len, MADV_HUGEPAGE);
#endif
  if (populate)
    for (size_t off = 0; off < len; off += 4096) static_cast<volatile char*>(p)[off] = 0;
  return p;
}

inline void unmapPages(void* p, size_t bytes) {
  if (p) ::munmap(p, mappedLength(bytes));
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
