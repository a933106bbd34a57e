// SPDX-License-Identifier: MIT
// bdd/detail/float_bits.hpp -- IEEE-754 classification without <cmath>.
//
// Classification reads the bit pattern rather than comparing values, so it stays right under
// -ffinite-math-only (where `x != x` may be folded to false) and needs no hosted header.
#ifndef BDD_DETAIL_FLOAT_BITS_HPP
#define BDD_DETAIL_FLOAT_BITS_HPP

#include <cstdint>
#include <limits>

#include "bdd/config.hpp"

BDD_NAMESPACE_BEGIN
namespace detail {

static_assert(std::numeric_limits<float>::is_iec559 && sizeof(float) == 4, "bdd needs IEEE-754 binary32 float");
static_assert(std::numeric_limits<double>::is_iec559 && sizeof(double) == 8, "bdd needs IEEE-754 binary64 double");

template <typename Real>
struct float_layout;
template <>
struct float_layout<float> {
  using bits_type = std::uint32_t;
  static constexpr bits_type magnitude_mask = 0x7FFFFFFFu;
  static constexpr bits_type exponent_mask = 0x7F800000u;
  // The bit pattern of 2^64: every finite value below it in magnitude has smaller magnitude bits,
  // because IEEE-754 magnitudes order like their bit patterns.
  static constexpr bits_type two_pow_64 = 0x5F800000u;
};
template <>
struct float_layout<double> {
  using bits_type = std::uint64_t;
  static constexpr bits_type magnitude_mask = 0x7FFFFFFFFFFFFFFFull;
  static constexpr bits_type exponent_mask = 0x7FF0000000000000ull;
  static constexpr bits_type two_pow_64 = 0x43F0000000000000ull;
};

template <typename Real>
constexpr typename float_layout<Real>::bits_type magnitude_bits(Real v) noexcept {
#if BDD_HAS_BUILTIN_BIT_CAST
  return __builtin_bit_cast(typename float_layout<Real>::bits_type, v) & float_layout<Real>::magnitude_mask;
#else
  typename float_layout<Real>::bits_type b{};
  __builtin_memcpy(&b, &v, sizeof b);
  return b & float_layout<Real>::magnitude_mask;
#endif
}

/// true for every value that is neither infinite nor NaN.
template <typename Real>
constexpr bool is_finite(Real v) noexcept {
  return magnitude_bits(v) < float_layout<Real>::exponent_mask;
}
/// true for NaN only.
template <typename Real>
constexpr bool is_nan(Real v) noexcept {
  return magnitude_bits(v) > float_layout<Real>::exponent_mask;
}
/// true iff v is finite and |v| < 2^64: one integer comparison, the fast path of input validation.
template <typename Real>
constexpr bool is_below_two_pow_64(Real v) noexcept {
  return magnitude_bits(v) < float_layout<Real>::two_pow_64;
}

template <typename Real>
constexpr Real abs(Real v) noexcept {
  return v < Real(0) ? -v : v;
}

/// The next representable value above a finite v >= 0.
template <typename Real>
constexpr Real next_up(Real v) noexcept {
  using bits = typename float_layout<Real>::bits_type;
#if BDD_HAS_BUILTIN_BIT_CAST
  return __builtin_bit_cast(Real, static_cast<bits>(__builtin_bit_cast(bits, v) + 1u));
#else
  bits b{};
  __builtin_memcpy(&b, &v, sizeof b);
  ++b;
  Real r{};
  __builtin_memcpy(&r, &b, sizeof r);
  return r;
#endif
}

/// The bit pattern of v, and the value of a bit pattern (snapshots store floating values this way).
template <typename Real>
constexpr typename float_layout<Real>::bits_type bits_of(Real v) noexcept {
#if BDD_HAS_BUILTIN_BIT_CAST
  return __builtin_bit_cast(typename float_layout<Real>::bits_type, v);
#else
  typename float_layout<Real>::bits_type b{};
  __builtin_memcpy(&b, &v, sizeof b);
  return b;
#endif
}
template <typename Real>
constexpr Real from_bits(typename float_layout<Real>::bits_type b) noexcept {
#if BDD_HAS_BUILTIN_BIT_CAST
  return __builtin_bit_cast(Real, b);
#else
  Real r{};
  __builtin_memcpy(&r, &b, sizeof r);
  return r;
#endif
}

}  // namespace detail
BDD_NAMESPACE_END

#endif  // BDD_DETAIL_FLOAT_BITS_HPP
