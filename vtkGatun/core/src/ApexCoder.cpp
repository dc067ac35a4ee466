#include "ApexCoder.h"

#include <algorithm>

namespace gatun {

void ApexCoder::encodeIndex(RangeEncoder& rc, uint32_t id, uint32_t count) {
  int bits = count > 1 ? bitLength(count - 1) : 0;
  if (bits > 16) {
    rc.encodeDirect(id >> 16, bits - 16);
    rc.encodeDirect(id & 0xFFFF, 16);
  } else if (bits) {
    rc.encodeDirect(id, bits);
  }
}

uint32_t ApexCoder::decodeIndex(RangeDecoder& rc, uint32_t count) {
  int bits = count > 1 ? bitLength(count - 1) : 0;
  if (bits > 16) {
    uint32_t hi = rc.decodeDirect(bits - 16);
    return (hi << 16) | rc.decodeDirect(16);
  }
  return bits ? rc.decodeDirect(bits) : 0;
}

void ApexCoder::encode(RangeEncoder& rc, const std::vector<Candidate>& cands, Apex a, uint32_t vertexCount) {
  const int ctx = context(cands);
  const bool first = a.kind == ApexKind::Candidate && a.value == 0;
  if (!cands.empty()) rc.encode(First[ctx][PrevFirst], first);
  PrevFirst = first;
  if (first) return;
  Kind[ctx].encode(rc, uint32_t(a.kind));
  switch (a.kind) {
    case ApexKind::Candidate: {
      const int top = ctx & 3;
      uint32_t r = a.value - 1;
      for (uint32_t i = 0; i < 8; ++i) {
        rc.encode(Rank[top][i], r > i);
        if (r == i) return;
      }
      RankEscape.encode(rc, r - 8);
      return;
    }
    case ApexKind::New: return;
    case ApexKind::Vertex: VertexOrder.encode(rc, a.value); return;
    case ApexKind::Index: encodeIndex(rc, a.value, vertexCount); return;
  }
}

Apex ApexCoder::decode(RangeDecoder& rc, const std::vector<Candidate>& cands, uint32_t vertexCount) {
  const int ctx = context(cands);
  bool first = !cands.empty() && rc.decode(First[ctx][PrevFirst]);
  PrevFirst = first;
  if (first) return {ApexKind::Candidate, 0};
  Apex a;
  a.kind = ApexKind(Kind[ctx].decode(rc));
  switch (a.kind) {
    case ApexKind::Candidate: {
      const int top = ctx & 3;
      uint32_t r = 0;
      while (r < 8 && rc.decode(Rank[top][r])) ++r;
      if (r == 8) {
        uint64_t e = RankEscape.decode(rc);
        r = e > 0xFFFF0000u ? 0xFFFF0000u : uint32_t(8 + e);
      }
      a.value = r + 1;
      break;
    }
    case ApexKind::New: break;
    case ApexKind::Vertex: {
      uint64_t v = VertexOrder.decode(rc);
      a.value = v > 0xFFFFFFF0u ? 0xFFFFFFF0u : uint32_t(v);
      break;
    }
    case ApexKind::Index: a.value = decodeIndex(rc, vertexCount); break;
  }
  return a;
}

void ApexCoder::encodeSeedVertex(RangeEncoder& rc, bool isNew, uint32_t id, uint32_t vertexCount) {
  rc.encode(SeedNew, isNew);
  if (!isNew) encodeIndex(rc, id, vertexCount);
}

uint32_t ApexCoder::decodeSeedVertex(RangeDecoder& rc, uint32_t vertexCount) {
  if (rc.decode(SeedNew)) return kNoVertex;
  return decodeIndex(rc, vertexCount);
}

} // namespace gatun
