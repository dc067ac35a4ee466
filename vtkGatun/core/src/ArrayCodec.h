// Lossless coding of point and cell arrays (coordinates included). Each array is coded with
// every predictor variant and with byte-shuffled zstd and lzma; the smallest wins (per array).
// Predictive coding follows the decode order so the streaming decoder can produce a vertex's
// values the moment the vertex appears.
#pragma once
#include "Container.h"
#include "ResidualCoder.h"
#include "ScalarKeys.h"
#include "SectionCacheImpl.h"
#include "Stencil.h"
#include "gatun/Mesh.h"
#include "gatun/Status.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace gatun {

/// What the encoder knows about the vertex order: decode id -> original id, and each vertex's
/// prediction stencil (in decode ids). `positions` are the coordinates in decode order (x,y,z
/// doubles) for LinearFit.
struct PointTrace {
  const std::vector<uint32_t>* origOf = nullptr;
  const std::vector<Stencil>* stencils = nullptr;
  const std::vector<double>* positions = nullptr;
};

struct ArrayEncodeChoice {
  bool allowLinearFit = false; // point data (not coordinates)
  bool keepOrder = true;       // generic methods store values in original order
  bool tryGeneric = true;
};

/// Encodes point array `a` (tuples indexed by original point id).
Section encodePointArray(const DataArray& a, const PointTrace& trace, const ArrayEncodeChoice& choice);
/// Encodes cell array `a` (tuples indexed by original cell id); `cellOrder` = stream order.
Section encodeCellArray(const DataArray& a, const std::vector<uint32_t>& cellOrder, const ArrayEncodeChoice& choice);

/// Streaming decoder of one point array. Values are produced vertex by vertex (predictive) or
/// all at once from a generic block at init.
class PointArrayDecoder {
public:
  /// `cache` (may be null): where a generic section is looked up first, and kept.
  Status init(const SectionView& s, ScalarType type, uint32_t components, uint64_t points, bool originalOrder,
              SectionCache* cache = nullptr);
  /// Decode vertex `d` (== number decoded so far). pos(i) gives positions of stencil vertex i
  /// (0..3) and of the new vertex (4).
  void decodeVertex(uint32_t d, const Stencil& st, const std::function<const double*(int)>& pos);
  /// Storage index: decode id for predictive arrays, original id for generic arrays when the
  /// file keeps the original order (see inOriginalOrder()).
  double value(uint64_t storageIndex, uint32_t c) const {
    const uint8_t* p = (Whole ? Whole->data() : Buf.data()) + (size_t(storageIndex) * Comps + c) * Width;
    // float32 and float64 first: they are what coordinates and fields nearly always are.
    if (Type == ScalarType::Float32) return toDouble<float>(p);
    if (Type == ScalarType::Float64) return toDouble<double>(p);
    return dispatchScalar(Type, [&](auto v) { return toDouble<decltype(v)>(p); });
  }
  bool inOriginalOrder() const { return OriginalOrder; }
  bool predictive() const { return Predictive; }
  Predictor predictor() const { return Pred; }
  bool overrun() const { return Rc.overrun() || Raw.overrun(); }
  /// The values (the decoder's are gone after this).
  std::vector<uint8_t> takeBytes();
  /// What a generic array holds (decompressed at init).
  size_t wholeBytes() const { return Whole ? Whole->size() : 0; }
  uint32_t components() const { return Comps; }
  ScalarType type() const { return Type; }

private:
  template <typename T> void decodeVertexT(uint32_t d, const Stencil& st, const std::function<const double*(int)>& pos);
  ScalarType Type = ScalarType::Float32;
  uint32_t Comps = 1;
  size_t Width = 4;
  bool Predictive = false, OriginalOrder = false;
  Predictor Pred = Predictor::Extrapolate;
  RangeDecoder Rc;
  BitReader Raw;
  std::unique_ptr<ResidualModel> Model;
  std::vector<uint8_t> Buf; // predictive: the values so far
  WholeSection Whole;       // generic: every value (shared with a SectionCache)
};

/// Streaming decoder of one cell array, always in stream order (predictive: each tuple from the
/// previous tetrahedron's; generic: decompressed at init).
class CellArrayDecoder {
public:
  Status init(const SectionView& s, ScalarType type, uint32_t components, uint64_t cells, bool retainAll,
              SectionCache* cache = nullptr);
  void decodeTet(uint64_t streamIndex);
  /// Value of tetrahedron t: any t when retained, else the last one decoded.
  double value(uint64_t streamIndex, uint32_t c) const;
  bool predictive() const { return Predictive; }
  bool overrun() const { return Rc.overrun() || Raw.overrun(); }
  /// The values (the decoder's are gone after this).
  std::vector<uint8_t> takeBytes();
  /// What a generic array holds (decompressed at init).
  size_t wholeBytes() const { return Whole ? Whole->size() : 0; }

private:
  template <typename T> void decodeTetT(uint64_t t);
  ScalarType Type = ScalarType::Float32;
  uint32_t Comps = 1;
  size_t Width = 4;
  bool Predictive = false, RetainAll = true;
  RangeDecoder Rc;
  BitReader Raw;
  std::unique_ptr<ResidualModel> Model;
  std::vector<uint8_t> Buf; // predictive: the values so far
  WholeSection Whole;       // generic: every value (shared with a SectionCache)
};

} // namespace gatun
