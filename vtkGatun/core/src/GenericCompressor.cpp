#include "GenericCompressor.h"

#include <lzma.h>
#include <zstd.h>

#include <algorithm>
#include <cstring>

namespace gatun {

void shuffleBytes(const uint8_t* in, size_t n, size_t w, uint8_t* out) {
  for (size_t i = 0; i < n; ++i)
    for (size_t b = 0; b < w; ++b) out[b * n + i] = in[i * w + b];
}

namespace {
template <size_t W> void unshuffleFixed(const uint8_t* in, size_t n, uint8_t* out) {
  for (size_t i = 0; i < n; ++i)
    for (size_t b = 0; b < W; ++b) out[i * W + b] = in[b * n + i];
}
} // namespace

void unshuffleBytes(const uint8_t* in, size_t n, size_t w, uint8_t* out) {
  // The widths of float and double arrays with the width a constant: the inner loop unrolls
  // (the generic loop was 14 instructions a byte, a visible part of opening a file).
  if (w == 4) return unshuffleFixed<4>(in, n, out);
  if (w == 8) return unshuffleFixed<8>(in, n, out);
  for (size_t i = 0; i < n; ++i)
    for (size_t b = 0; b < w; ++b) out[i * w + b] = in[b * n + i];
}

bool compressGeneric(Method m, const std::vector<uint8_t>& in, std::vector<uint8_t>& out) {
  if (m == Method::Raw) {
    out = in;
    return true;
  }
  if (m == Method::Zstd) {
    out.resize(ZSTD_compressBound(in.size()));
    size_t n = ZSTD_compress(out.data(), out.size(), in.data(), in.size(), 12);
    if (ZSTD_isError(n)) return false;
    out.resize(n);
    return true;
  }
  if (m == Method::Lzma) {
    out.resize(lzma_stream_buffer_bound(in.size()));
    size_t pos = 0;
    if (lzma_easy_buffer_encode(6, LZMA_CHECK_NONE, nullptr, in.data(), in.size(),
                                out.data(), &pos, out.size()) != LZMA_OK)
      return false;
    out.resize(pos);
    return true;
  }
  return false;
}

// Decompression grows the output chunk by chunk and stops at `expected`: the buffer is sized by
// data that really decompresses, never by a count read from the file.
namespace {
constexpr size_t kChunk = 1 << 20;

Status decompressZstd(const uint8_t* in, size_t size, size_t expected, std::vector<uint8_t>& out) {
  ZSTD_DStream* ds = ZSTD_createDStream();
  if (!ds) return {StatusCode::Corrupt, "zstd: out of memory"};
  ZSTD_initDStream(ds);
  ZSTD_inBuffer ib{in, size, 0};
  size_t ret = 1;
  while (true) {
    size_t have = out.size();
    if (have >= expected + 1) break;
    out.resize(std::min(expected + 1, have + kChunk));
    ZSTD_outBuffer ob{out.data() + have, out.size() - have, 0};
    ret = ZSTD_decompressStream(ds, &ob, &ib);
    out.resize(have + ob.pos);
    if (ZSTD_isError(ret) || ret == 0 || (ob.pos == 0 && ib.pos == ib.size)) break;
  }
  ZSTD_freeDStream(ds);
  if (ZSTD_isError(ret) || ret != 0 || out.size() != expected || ib.pos != ib.size)
    return {StatusCode::Corrupt, "zstd array section does not decompress to its declared size"};
  return Status::ok();
}

Status decompressLzma(const uint8_t* in, size_t size, size_t expected, std::vector<uint8_t>& out) {
  lzma_stream s = LZMA_STREAM_INIT;
  if (lzma_stream_decoder(&s, 1u << 28, 0) != LZMA_OK) return {StatusCode::Corrupt, "lzma: cannot start decoder"};
  s.next_in = in;
  s.avail_in = size;
  lzma_ret r = LZMA_OK;
  while (r == LZMA_OK) {
    size_t have = out.size();
    if (have >= expected + 1) break;
    out.resize(std::min(expected + 1, have + kChunk));
    s.next_out = out.data() + have;
    s.avail_out = out.size() - have;
    r = lzma_code(&s, LZMA_FINISH);
    out.resize(out.size() - s.avail_out);
    if (r == LZMA_OK && s.avail_out != 0 && s.avail_in == 0) break;
  }
  bool consumed = s.avail_in == 0;
  lzma_end(&s);
  if (r != LZMA_STREAM_END || out.size() != expected || !consumed)
    return {StatusCode::Corrupt, "lzma array section does not decompress to its declared size"};
  return Status::ok();
}
} // namespace

Status decompressGeneric(Method m, const uint8_t* in, size_t size, size_t expected,
                         std::vector<uint8_t>& out) {
  out.clear();
  switch (m) {
    case Method::Raw:
      if (size != expected) return {StatusCode::Corrupt, "stored array has the wrong size"};
      out.assign(in, in + size);
      return Status::ok();
    case Method::Zstd: return decompressZstd(in, size, expected, out);
    case Method::Lzma: return decompressLzma(in, size, expected, out);
    default: return {StatusCode::Corrupt, "unknown array coding method"};
  }
}

} // namespace gatun
