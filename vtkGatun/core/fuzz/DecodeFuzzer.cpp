// libFuzzer target: the whole decoder on arbitrary bytes. Checksums are skipped so mutations
// reach the section decoders instead of dying at the first CRC. Any crash, leak, hang or
// sanitizer report is a bug; a clean error is the expected outcome for nearly every input.
#include "gatun/Gatun.h"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  gatun::Mesh mesh;
  gatun::DecoderOptions options;
  options.verifyChecksums = false;
  gatun::Status s = gatun::decode(data, size, mesh, options);
  if (s.isOk()) {
    // A successful decode must be self-consistent.
    for (uint32_t v : mesh.tets)
      if (v >= mesh.pointCount()) __builtin_trap();
  }
  gatun::FileInfo info;
  (void)gatun::readInfo(data, size, info);
  // A share of a multi-piece file (the path a parallel reader takes).
  gatun::Mesh part;
  (void)gatun::decodePieces(data, size, {1}, part, options);
  return 0;
}
