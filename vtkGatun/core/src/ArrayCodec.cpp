#include "ArrayCodec.h"

#include "GenericCompressor.h"
#include "ScalarKeys.h"

#include <cstring>

namespace gatun {
namespace {

/// Range-codes residuals of `n` tuples given a prediction callback; returns the payload.
template <typename T, typename PredFn>
std::vector<uint8_t> codeResiduals(const uint8_t* values, size_t n, uint32_t comps, uint8_t predictorId, PredFn&& pred) {
  // Payload: predictor id, u32 size of the range-coded part, range-coded part, raw low bits.
  std::vector<uint8_t> out(5, 0);
  out[0] = predictorId;
  RangeEncoder rc(out);
  BitWriter raw;
  auto model = std::make_unique<ResidualModel>();
  for (size_t i = 0; i < n; ++i)
    for (uint32_t c = 0; c < comps; ++c) {
      T actual;
      std::memcpy(&actual, values + (i * comps + c) * sizeof(T), sizeof(T));
      T predicted = KeyTraits<T>::fromDouble(pred(i, c));
      model->encode(rc, raw, c, zigzag(KeyTraits<T>::residual(actual, predicted)));
    }
  rc.finish();
  const uint32_t coded = uint32_t(out.size() - 5);
  for (int i = 0; i < 4; ++i) out[1 + i] = uint8_t(coded >> (8 * i));
  const auto& bits = raw.finish();
  out.insert(out.end(), bits.begin(), bits.end());
  return out;
}

/// Keeps the smallest candidate coding.
struct Best {
  Section s;
  bool set = false;
  void offer(Method m, std::vector<uint8_t>&& payload) {
    if (!set || payload.size() < s.payload.size()) {
      s.method = m;
      s.payload = std::move(payload);
      set = true;
    }
  }
};

/// Replaces each value by its key difference to the same component of the previous tuple
/// (a smooth field in a structured order turns into small numbers); undoDeltaInPlace undoes it.
template <typename T> void deltaTransform(std::vector<uint8_t>& v, uint32_t comps) {
  using K = KeyTraits<T>;
  using U = typename K::U;
  const size_t n = v.size() / sizeof(T);
  std::vector<U> keys(n);
  for (size_t i = 0; i < n; ++i) {
    T x;
    std::memcpy(&x, &v[i * sizeof(T)], sizeof(T));
    keys[i] = K::toKey(x);
  }
  for (size_t i = n; i-- > comps;) keys[i] = U(keys[i] - keys[i - comps]);
  for (size_t i = 0; i < n; ++i) {
    T x = K::fromKey(keys[i]);
    std::memcpy(&v[i * sizeof(T)], &x, sizeof(T));
  }
}

/// The inverse of deltaTransform, without a key array: each value's key plus the key of the
/// same component of the previous tuple, already restored in place (keys and values are in
/// one-to-one correspondence, so reading the key back gives what was stored).
template <typename T> void undoDeltaInPlace(std::vector<uint8_t>& v, uint32_t comps) {
  using K = KeyTraits<T>;
  using U = typename K::U;
  const size_t n = v.size() / sizeof(T);
  uint8_t* p = v.data();
  for (size_t i = comps; i < n; ++i) {
    T prev, cur;
    std::memcpy(&prev, p + (i - comps) * sizeof(T), sizeof(T));
    std::memcpy(&cur, p + i * sizeof(T), sizeof(T));
    const T x = K::fromKey(U(K::toKey(cur) + K::toKey(prev)));
    std::memcpy(p + i * sizeof(T), &x, sizeof(T));
  }
}

template <typename T>
void offerGeneric(Best& best, const std::vector<uint8_t>& storageOrder, uint32_t comps) {
  const size_t width = sizeof(T);
  std::vector<uint8_t> shuffled(storageOrder.size());
  shuffleBytes(storageOrder.data(), storageOrder.size() / width, width, shuffled.data());
  std::vector<uint8_t> delta = storageOrder;
  deltaTransform<T>(delta, comps);
  std::vector<uint8_t> shuffledDelta(delta.size());
  shuffleBytes(delta.data(), delta.size() / width, width, shuffledDelta.data());
  const std::pair<Method, const std::vector<uint8_t>*> tries[] = {
      {Method::Zstd, &shuffled}, {Method::Lzma, &shuffled}, {Method::ZstdDelta, &shuffledDelta}, {Method::LzmaDelta, &shuffledDelta}};
  for (const auto& t : tries) {
    std::vector<uint8_t> out;
    Method base = (t.first == Method::ZstdDelta) ? Method::Zstd : (t.first == Method::LzmaDelta) ? Method::Lzma : t.first;
    if (compressGeneric(base, *t.second, out)) best.offer(t.first, std::move(out));
  }
}

template <typename T>
Section encodePointArrayT(const DataArray& a, const PointTrace& tr, const ArrayEncodeChoice& choice) {
  const auto& origOf = *tr.origOf;
  const auto& st = *tr.stencils;
  const uint32_t comps = a.components;
  const size_t n = origOf.size(), tuple = comps * sizeof(T);
  std::vector<uint8_t> dec(n * tuple);
  for (size_t d = 0; d < n; ++d) std::memcpy(&dec[d * tuple], &a.bytes[size_t(origOf[d]) * tuple], tuple);
  const uint8_t* dv = dec.data();
  auto at = [&](uint32_t v, uint32_t c) { return toDouble<T>(dv + (size_t(v) * comps + c) * sizeof(T)); };
  Best best;
  for (int p = 0; p < kPredictorCount; ++p) {
    if (Predictor(p) == Predictor::LinearFit && !choice.allowLinearFit) continue;
    auto payload = codeResiduals<T>(dv, n, comps, uint8_t(p), [&](size_t d, uint32_t c) {
      const Stencil& s = st[d];
      return predict(s, Predictor(p), [&](int i) { return at(s.v[i], c); },
                     [&](int i) { return &(*tr.positions)[3 * size_t(i == 4 ? uint32_t(d) : s.v[i])]; });
    });
    best.offer(Method::RangeCoded, std::move(payload));
  }
  if (choice.tryGeneric && n) offerGeneric<T>(best, choice.keepOrder ? a.bytes : dec, comps);
  return best.s;
}

template <typename T>
Section encodeCellArrayT(const DataArray& a, const std::vector<uint32_t>& order, const ArrayEncodeChoice& choice) {
  const uint32_t comps = a.components;
  const size_t n = order.size(), tuple = comps * sizeof(T);
  std::vector<uint8_t> dec(n * tuple);
  for (size_t t = 0; t < n; ++t) std::memcpy(&dec[t * tuple], &a.bytes[size_t(order[t]) * tuple], tuple);
  const uint8_t* dv = dec.data();
  Best best;
  best.offer(Method::RangeCoded, codeResiduals<T>(dv, n, comps, 0, [&](size_t t, uint32_t c) {
               return t ? toDouble<T>(dv + ((t - 1) * comps + c) * sizeof(T)) : 0.0;
             }));
  // Stream order even when the original order is kept: the stream then serves cell values
  // without the cell order, which only a full decode reconstructs.
  if (choice.tryGeneric && n) offerGeneric<T>(best, dec, comps);
  return best.s;
}

/// Splits a predictive payload into its range-coded and raw parts.
Status openPredictive(const SectionView& s, RangeDecoder& rc, BitReader& raw) {
  if (s.size < 5) return {StatusCode::Corrupt, "array section too short"};
  uint32_t coded = uint32_t(s.data[1]) | uint32_t(s.data[2]) << 8 | uint32_t(s.data[3]) << 16 | uint32_t(s.data[4]) << 24;
  if (coded > s.size - 5) return {StatusCode::Corrupt, "array section part sizes exceed the section"};
  rc.reset(s.data + 5, coded);
  raw = BitReader(s.data + 5 + coded, s.size - 5 - coded);
  return Status::ok();
}

Status initGeneric(const SectionView& s, size_t expected, ScalarType type, uint32_t comps, SectionCache* cache,
                   WholeSection& out) {
  const WholeKey key(s, expected, type, comps);
  if (cache && (out = cache->impl().find(key))) return Status::ok();
  const size_t width = scalarSize(type);
  const bool delta = s.method == Method::ZstdDelta || s.method == Method::LzmaDelta;
  const Method base = s.method == Method::ZstdDelta ? Method::Zstd : s.method == Method::LzmaDelta ? Method::Lzma : s.method;
  std::vector<uint8_t> shuffled;
  Status st = decompressGeneric(base, s.data, s.size, expected, shuffled);
  if (!st) return st;
  auto buf = std::make_shared<std::vector<uint8_t>>(expected);
  unshuffleBytes(shuffled.data(), expected / width, width, buf->data());
  if (delta) dispatchScalar(type, [&](auto v) { undoDeltaInPlace<decltype(v)>(*buf, comps); return 0; });
  out = std::move(buf);
  if (cache) cache->impl().keep(key, out);
  return Status::ok();
}

/// A decoder's values for the caller to keep: its own, or a copy of those it shares.
std::vector<uint8_t> takeValues(std::vector<uint8_t>& own, WholeSection& whole) {
  if (!whole) return std::move(own);
  std::vector<uint8_t> out = *whole;
  whole.reset();
  return out;
}

} // namespace

Section encodePointArray(const DataArray& a, const PointTrace& trace, const ArrayEncodeChoice& choice) {
  return dispatchScalar(a.type, [&](auto v) { return encodePointArrayT<decltype(v)>(a, trace, choice); });
}

Section encodeCellArray(const DataArray& a, const std::vector<uint32_t>& order, const ArrayEncodeChoice& choice) {
  return dispatchScalar(a.type, [&](auto v) { return encodeCellArrayT<decltype(v)>(a, order, choice); });
}

// ---- point arrays -------------------------------------------------------------------------

Status PointArrayDecoder::init(const SectionView& s, ScalarType type, uint32_t comps, uint64_t points, bool originalOrder,
                               SectionCache* cache) {
  Type = type;
  Comps = comps;
  Width = scalarSize(type);
  Buf.clear();
  Whole.reset();
  if (s.method == Method::RangeCoded) {
    if (s.size < 1 || s.data[0] >= kPredictorCount) return {StatusCode::Corrupt, "unknown predictor in array section"};
    Predictive = true;
    OriginalOrder = false;
    Pred = Predictor(s.data[0]);
    Model = std::make_unique<ResidualModel>();
    return openPredictive(s, Rc, Raw);
  }
  Predictive = false;
  OriginalOrder = originalOrder;
  return initGeneric(s, size_t(points) * comps * Width, type, comps, cache, Whole);
}

std::vector<uint8_t> PointArrayDecoder::takeBytes() { return takeValues(Buf, Whole); }

template <typename T>
void PointArrayDecoder::decodeVertexT(uint32_t d, const Stencil& st, const std::function<const double*(int)>& pos) {
  const size_t base = size_t(d) * Comps;
  Buf.resize((base + Comps) * sizeof(T));
  const uint8_t* bv = Buf.data();
  for (uint32_t c = 0; c < Comps; ++c) {
    double p = predict(st, Pred, [&](int i) { return toDouble<T>(bv + (size_t(st.v[i]) * Comps + c) * sizeof(T)); }, pos);
    T v = KeyTraits<T>::apply(KeyTraits<T>::fromDouble(p), unzigzag(Model->decode(Rc, Raw, c)));
    std::memcpy(Buf.data() + (base + c) * sizeof(T), &v, sizeof(T));
  }
}

void PointArrayDecoder::decodeVertex(uint32_t d, const Stencil& st, const std::function<const double*(int)>& pos) {
  if (!Predictive) return;
  dispatchScalar(Type, [&](auto v) { decodeVertexT<decltype(v)>(d, st, pos); });
}


// ---- cell arrays --------------------------------------------------------------------------

Status CellArrayDecoder::init(const SectionView& s, ScalarType type, uint32_t comps, uint64_t cells, bool retainAll,
                              SectionCache* cache) {
  Type = type;
  Comps = comps;
  Width = scalarSize(type);
  RetainAll = retainAll;
  Buf.clear();
  Whole.reset();
  if (s.method == Method::RangeCoded) {
    if (s.size < 1 || s.data[0] != 0) return {StatusCode::Corrupt, "unknown predictor in cell array section"};
    Predictive = true;
    Model = std::make_unique<ResidualModel>();
    return openPredictive(s, Rc, Raw);
  }
  Predictive = false;
  RetainAll = true;
  return initGeneric(s, size_t(cells) * comps * Width, type, comps, cache, Whole);
}

std::vector<uint8_t> CellArrayDecoder::takeBytes() { return takeValues(Buf, Whole); }

template <typename T> void CellArrayDecoder::decodeTetT(uint64_t t) {
  // Retaining everything (full decode) or only the last tuple (streaming).
  size_t slot = RetainAll ? size_t(t) : (t ? 1 : 0);
  if (!RetainAll && t > 1) std::memmove(Buf.data(), Buf.data() + Comps * sizeof(T), Comps * sizeof(T));
  size_t base = slot * Comps;
  Buf.resize((base + Comps) * sizeof(T));
  for (uint32_t c = 0; c < Comps; ++c) {
    double p = slot ? toDouble<T>(Buf.data() + (base - Comps + c) * sizeof(T)) : 0.0;
    T v = KeyTraits<T>::apply(KeyTraits<T>::fromDouble(p), unzigzag(Model->decode(Rc, Raw, c)));
    std::memcpy(Buf.data() + (base + c) * sizeof(T), &v, sizeof(T));
  }
}

void CellArrayDecoder::decodeTet(uint64_t t) {
  if (!Predictive) return;
  dispatchScalar(Type, [&](auto v) { decodeTetT<decltype(v)>(t); });
}

double CellArrayDecoder::value(uint64_t t, uint32_t c) const {
  size_t idx = RetainAll ? size_t(t) : (t ? 1 : 0);
  const uint8_t* p = (Whole ? Whole->data() : Buf.data()) + (idx * Comps + c) * Width;
  return dispatchScalar(Type, [&](auto v) { return toDouble<decltype(v)>(p); });
}

} // namespace gatun
