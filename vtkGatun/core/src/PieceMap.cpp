#include "PieceMap.h"

#include "OrderCodec.h"
#include "RangeCoder.h"

namespace gatun {
namespace {

/// Strictly increasing ids as gaps from the previous one (the first from -1).
void encodeIncreasing(RangeEncoder& rc, const std::vector<uint32_t>& ids) {
  DeltaCoder gaps;
  int64_t prev = -1;
  for (uint32_t id : ids) {
    gaps.encode(rc, int64_t(id) - prev);
    prev = id;
  }
}

bool decodeIncreasing(RangeDecoder& rc, uint64_t count, uint64_t limit, std::vector<uint32_t>& ids) {
  DeltaCoder gaps;
  int64_t prev = -1;
  ids.resize(size_t(count));
  for (uint64_t i = 0; i < count; ++i) {
    const int64_t gap = gaps.decode(rc);
    if (gap < 1 || uint64_t(prev + gap) >= limit) return false;
    prev += gap;
    ids[size_t(i)] = uint32_t(prev);
    if ((i & 1023) == 0 && rc.overrun()) return false;
  }
  return !rc.overrun();
}

struct FirstAppearanceModels {
  BitModel isNew[2];
  DeltaCoder repeats;
  unsigned last = 1;
  int64_t lastRepeat = 0;
};

void encodeFirstAppearance(RangeEncoder& rc, const std::vector<uint32_t>& ids, uint64_t firstNew) {
  FirstAppearanceModels m;
  uint64_t next = firstNew;
  for (uint32_t id : ids) {
    const unsigned fresh = id == next;
    rc.encode(m.isNew[m.last], fresh);
    m.last = fresh;
    if (fresh) {
      ++next;
    } else {
      m.repeats.encode(rc, int64_t(id) - m.lastRepeat);
      m.lastRepeat = id;
    }
  }
}

bool decodeFirstAppearance(RangeDecoder& rc, const PieceMapBounds& b, std::vector<uint32_t>& ids) {
  FirstAppearanceModels m;
  uint64_t next = b.firstNewPoint;
  ids.resize(size_t(b.points));
  for (uint64_t i = 0; i < b.points; ++i) {
    m.last = rc.decode(m.isNew[m.last]);
    if (m.last) {
      if (next >= b.nextNewPoint) return false;
      ids[size_t(i)] = uint32_t(next++);
    } else {
      // A repeat names a point an earlier piece introduced.
      const int64_t id = m.lastRepeat + m.repeats.decode(rc);
      if (id < 0 || uint64_t(id) >= b.firstNewPoint) return false;
      ids[size_t(i)] = uint32_t(id);
      m.lastRepeat = id;
    }
    if ((i & 1023) == 0 && rc.overrun()) return false;
  }
  return next == b.nextNewPoint && !rc.overrun();
}

} // namespace

void encodePieceMap(const PieceIds& ids, const PieceMapBounds& b, std::vector<uint8_t>& out) {
  RangeEncoder rc(out);
  if (b.keepOrder) {
    encodeIncreasing(rc, ids.points);
    encodeIncreasing(rc, ids.cells);
  } else {
    encodeFirstAppearance(rc, ids.points, b.firstNewPoint);
  }
  rc.finish();
}

Status decodePieceMap(const uint8_t* data, size_t size, const PieceMapBounds& b, PieceIds& ids) {
  RangeDecoder rc(data, size);
  bool ok;
  if (b.keepOrder) {
    ok = decodeIncreasing(rc, b.points, b.meshPoints, ids.points) &&
         decodeIncreasing(rc, b.tets, b.meshTets, ids.cells);
  } else {
    ok = decodeFirstAppearance(rc, b, ids.points);
    ids.cells.resize(size_t(b.tets));
    for (uint64_t k = 0; k < b.tets; ++k) ids.cells[size_t(k)] = uint32_t(b.firstCell + k);
  }
  if (!ok) return {StatusCode::Corrupt, "a piece map is inconsistent (ids out of range or out of order)"};
  return Status::ok();
}

} // namespace gatun
