// Little-endian byte writer and a bounds-checked reader: every read of untrusted bytes goes here.
#pragma once
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace gatun {

class ByteWriter {
public:
  explicit ByteWriter(std::vector<uint8_t>& out) : Out(out) {}
  void u8(uint8_t v) { Out.push_back(v); }
  void u16(uint16_t v) { put(v, 2); }
  void u32(uint32_t v) { put(v, 4); }
  void u64(uint64_t v) { put(v, 8); }
  void f64(double v) { uint64_t b; std::memcpy(&b, &v, 8); u64(b); }
  void bytes(const void* p, size_t n);
  void str(const std::string& s); // u32 length + bytes
  size_t size() const { return Out.size(); }
  std::vector<uint8_t>& buffer() { return Out; }

private:
  void put(uint64_t v, int n) { for (int i = 0; i < n; ++i) Out.push_back(uint8_t(v >> (8 * i))); }
  std::vector<uint8_t>& Out;
};

/// Reads never run past the end: a failed read sets a sticky error flag and yields zeros, so a
/// parser checks ok() once after a group of reads instead of after each.
class ByteReader {
public:
  ByteReader(const uint8_t* p, size_t n) : P(p), N(n) {}
  uint8_t u8() { return uint8_t(get(1)); }
  uint16_t u16() { return uint16_t(get(2)); }
  uint32_t u32() { return uint32_t(get(4)); }
  uint64_t u64() { return get(8); }
  double f64() { uint64_t b = u64(); double v; std::memcpy(&v, &b, 8); return v; }
  bool bytes(void* dst, size_t n);
  /// A length-prefixed string no longer than maxLength.
  bool str(std::string& s, size_t maxLength = 1u << 20);
  bool ok() const { return Ok; }
  size_t remaining() const { return N - Pos; }
  size_t position() const { return Pos; }
  void fail() { Ok = false; }

private:
  uint64_t get(int n);
  const uint8_t* P;
  size_t N;
  size_t Pos = 0;
  bool Ok = true;
};

} // namespace gatun
