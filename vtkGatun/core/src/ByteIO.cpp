#include "ByteIO.h"

namespace gatun {

void ByteWriter::bytes(const void* p, size_t n) {
  const uint8_t* b = static_cast<const uint8_t*>(p);
  Out.insert(Out.end(), b, b + n);
}

void ByteWriter::str(const std::string& s) {
  u32(uint32_t(s.size()));
  bytes(s.data(), s.size());
}

uint64_t ByteReader::get(int n) {
  if (!Ok || remaining() < size_t(n)) {
    Ok = false;
    return 0;
  }
  uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= uint64_t(P[Pos + i]) << (8 * i);
  Pos += n;
  return v;
}

bool ByteReader::bytes(void* dst, size_t n) {
  if (!Ok || remaining() < n) {
    Ok = false;
    return false;
  }
  if (n) std::memcpy(dst, P + Pos, n);
  Pos += n;
  return true;
}

bool ByteReader::str(std::string& s, size_t maxLength) {
  uint32_t n = u32();
  if (!Ok || n > maxLength || n > remaining()) {
    Ok = false;
    return false;
  }
  s.assign(reinterpret_cast<const char*>(P + Pos), n);
  Pos += n;
  return true;
}

} // namespace gatun
