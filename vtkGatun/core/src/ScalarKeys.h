// Typed helpers for lossless residual coding: every numeric type maps to an unsigned "key" whose
// integer order is the value order (floats: sign-magnitude folded), so a good prediction gives a
// small key difference. Residuals are taken modulo 2^width: exact for every bit pattern,
// including NaN payloads, infinities and negative zero.
#pragma once
#include "gatun/Mesh.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

namespace gatun {

template <typename T> struct KeyTraits {
  static constexpr int width = int(sizeof(T) * 8);
  using U = std::conditional_t<sizeof(T) == 1, uint8_t,
            std::conditional_t<sizeof(T) == 2, uint16_t, std::conditional_t<sizeof(T) == 4, uint32_t, uint64_t>>>;
  static U toKey(T v) {
    U b;
    std::memcpy(&b, &v, sizeof(T));
    constexpr U sign = U(U(1) << (width - 1));
    if constexpr (std::is_floating_point_v<T>) return (b & sign) ? U(~b) : U(b | sign);
    else if constexpr (std::is_signed_v<T>) return U(b ^ sign);
    else return b;
  }
  static T fromKey(U k) {
    constexpr U sign = U(U(1) << (width - 1));
    U b;
    if constexpr (std::is_floating_point_v<T>) b = (k & sign) ? U(k & ~sign) : U(~k);
    else if constexpr (std::is_signed_v<T>) b = U(k ^ sign);
    else b = k;
    T v;
    std::memcpy(&v, &b, sizeof(T));
    return v;
  }
  /// Nearest representable value to a prediction (defined for every double, NaN included).
  /// A NaN prediction is +0 for every type (FORMAT.md §8): a NaN's bits are not the same
  /// everywhere (arithmetic and float <-> double conversions may quiet a signalling NaN, pick
  /// either operand's payload, or be folded away by the compiler), and the encoder and every
  /// decoder must predict the same bits.
  static T fromDouble(double x) {
    if (!(x == x)) return T(0);
    if constexpr (std::is_floating_point_v<T>) return T(x);
    else {
      constexpr double lo = double(std::numeric_limits<T>::lowest());
      constexpr double hi = double(std::numeric_limits<T>::max());
      if (x <= lo) return std::numeric_limits<T>::lowest();
      if (x >= hi) return std::numeric_limits<T>::max();
      return T(std::nearbyint(x));
    }
  }
  /// Signed residual actual - predicted, in key space, as a zigzag-ready int64.
  static int64_t residual(T actual, T predicted) {
    U d = U(toKey(actual) - toKey(predicted));
    if constexpr (width == 64) return int64_t(d);
    else return int64_t(std::make_signed_t<U>(d)); // sign-extend the w-bit difference
  }
  static T apply(T predicted, int64_t r) { return fromKey(U(toKey(predicted) + U(r))); }
};

template <typename T> inline double toDouble(const uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return double(v);
}

/// Calls f(T{}) with T the C++ type of a numeric ScalarType.
template <typename F> auto dispatchScalar(ScalarType t, F&& f) {
  switch (t) {
    case ScalarType::Int8: return f(int8_t{});
    case ScalarType::UInt8: return f(uint8_t{});
    case ScalarType::Int16: return f(int16_t{});
    case ScalarType::UInt16: return f(uint16_t{});
    case ScalarType::Int32: return f(int32_t{});
    case ScalarType::UInt32: return f(uint32_t{});
    case ScalarType::Int64: return f(int64_t{});
    case ScalarType::UInt64: return f(uint64_t{});
    case ScalarType::Float64: return f(double{});
    default: return f(float{});
  }
}

} // namespace gatun
