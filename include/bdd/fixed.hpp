// SPDX-License-Identifier: MIT
// bdd/fixed.hpp -- Q-format fixed point: bdd::fixed<FracBits, Storage> and its wide accumulator.
//
// A fixed<F, S> holds the integer `raw` and stands for the number raw * 2^-F.
//
// Scaling and overflow behaviour (every operation):
//   conversion from double/float   rounds to nearest, ties away from zero; saturates to [-max, max];
//                                  NaN becomes the NaN marker (raw minimum), see below.
//   conversion from an integer     exact when representable, else saturates to [-max, max].
//   a + b, a - b                   exact in the wide type, then saturates to [-max, max].
//   a * b                          exact product (2F fraction bits) in the wide type, one rounding
//                                  to F bits (nearest, ties away from zero), then saturates.
//   -a, abs(a)                     exact, except that the raw minimum maps to +max (saturates).
//   comparisons                    exact (on raw).
//   to_double()                    exact (int32 raw fits a double's 53-bit mantissa).
//   to_float()                     one rounding (to nearest even) when |raw| > 2^24.
//
// Saturation is symmetric: results never go below -max, so raw minimum is produced by nothing but
// the conversion of a NaN. It is the NaN marker: is_nan() tests for it, to_double() turns it back
// into NaN and the detector rejects a reward that carries it. Arithmetic does not propagate it (that
// would cost a branch in every operation): it computes with it as the number raw_min * 2^-F and
// saturates, so test is_nan() before computing with converted input you did not validate.
//
// Rounding ties away from zero (rather than up) keeps negation symmetric: (-a) * b == -(a * b).
#ifndef BDD_FIXED_HPP
#define BDD_FIXED_HPP

#include <cstdint>
#include <limits>
#include <type_traits>

#include "bdd/config.hpp"
#include "bdd/detail/float_bits.hpp"

BDD_NAMESPACE_BEGIN

namespace detail {

/// The type that holds an exact product of two Storage values.
template <typename Storage>
struct wider;
template <>
struct wider<std::int16_t> {
  using type = std::int32_t;
};
template <>
struct wider<std::int32_t> {
  using type = std::int64_t;
};

template <typename Storage>
constexpr Storage saturate_to(typename wider<Storage>::type w) noexcept {
  constexpr auto hi = static_cast<typename wider<Storage>::type>(std::numeric_limits<Storage>::max());
  if (w > hi) return static_cast<Storage>(hi);
  if (w < -hi) return static_cast<Storage>(-hi);
  return static_cast<Storage>(w);
}

/// p * 2^-shift rounded to nearest, ties away from zero. |p| + 2^(shift-1) must fit in Wide.
template <typename Wide>
constexpr Wide round_shift_right(Wide p, int shift) noexcept {
  if (shift == 0) return p;
  const Wide half = static_cast<Wide>(Wide(1) << (shift - 1));
  return p >= 0 ? static_cast<Wide>((p + half) >> shift) : static_cast<Wide>(-((-p + half) >> shift));
}

/// v * 2^F rounded to nearest (ties away from zero), saturated to [-max, max]; NaN -> raw minimum.
template <typename Storage, int F>
constexpr Storage raw_from_double(double v) noexcept {
  if (is_nan(v)) return std::numeric_limits<Storage>::min();
  constexpr double limit = static_cast<double>(std::numeric_limits<Storage>::max());
  const double scaled = v * static_cast<double>(std::uint64_t{1} << F);  // exact: a power of two
  if (scaled >= limit) return std::numeric_limits<Storage>::max();       // also +infinity
  if (scaled <= -limit) return static_cast<Storage>(-std::numeric_limits<Storage>::max());
  // |scaled| < 2^31 here. Truncate (in 32 bits: no 64-bit conversion helper on a 32-bit core), then
  // look at the fraction, which is exact (it lies on the same ulp grid as `scaled`). Adding 0.5
  // before truncating would round 0.49999999999999994 up.
  const auto whole = static_cast<std::int32_t>(scaled);
  const double fraction = scaled - static_cast<double>(whole);
  std::int64_t r = whole;
  if (fraction >= 0.5) r = whole + 1;
  if (fraction <= -0.5) r = whole - 1;
  return static_cast<Storage>(r);
}

}  // namespace detail

template <int FracBits, typename Storage = std::int32_t>
class fixed {
  static_assert(std::is_same_v<Storage, std::int16_t> || std::is_same_v<Storage, std::int32_t>,
                "fixed<> stores int16_t or int32_t (each has a wider type for exact products)");
  static_assert(FracBits >= 0 && FracBits <= std::numeric_limits<Storage>::digits,
                "0 <= FracBits <= bits - 1 (all bits but the sign may be fraction bits, as in Q1.15)");

 public:
  using storage_type = Storage;
  using wide_type = typename detail::wider<Storage>::type;
  static constexpr int frac_bits = FracBits;
  static constexpr Storage raw_max = std::numeric_limits<Storage>::max();
  static constexpr Storage raw_nan = std::numeric_limits<Storage>::min();

  constexpr fixed() noexcept = default;
  explicit constexpr fixed(double v) noexcept : raw_(detail::raw_from_double<Storage, FracBits>(v)) {}
  explicit constexpr fixed(float v) noexcept : fixed(static_cast<double>(v)) {}
  template <typename Int, std::enable_if_t<std::is_integral_v<Int> && !std::is_same_v<Int, bool>, int> = 0>
  explicit constexpr fixed(Int v) noexcept : raw_(from_integer(v)) {}

  static constexpr fixed from_raw(Storage raw) noexcept {
    fixed f;
    f.raw_ = raw;
    return f;
  }
  constexpr Storage raw() const noexcept { return raw_; }

  static constexpr fixed max() noexcept { return from_raw(raw_max); }
  static constexpr fixed lowest() noexcept { return from_raw(static_cast<Storage>(-raw_max)); }
  /// One unit in the last place: 2^-FracBits.
  static constexpr fixed epsilon() noexcept { return from_raw(1); }
  static constexpr fixed nan() noexcept { return from_raw(raw_nan); }
  constexpr bool is_nan() const noexcept { return raw_ == raw_nan; }

  constexpr double to_double() const noexcept {
    if (is_nan()) return std::numeric_limits<double>::quiet_NaN();
    return static_cast<double>(raw_) / static_cast<double>(std::uint64_t{1} << FracBits);
  }
  constexpr float to_float() const noexcept {
    if (is_nan()) return std::numeric_limits<float>::quiet_NaN();
    // float(raw) is the single rounding; scaling by a power of two is exact in this range.
    return static_cast<float>(raw_) / static_cast<float>(std::uint64_t{1} << FracBits);
  }

  friend constexpr fixed operator+(fixed a, fixed b) noexcept {
    return from_raw(detail::saturate_to<Storage>(static_cast<wide_type>(static_cast<wide_type>(a.raw_) + b.raw_)));
  }
  friend constexpr fixed operator-(fixed a, fixed b) noexcept {
    return from_raw(detail::saturate_to<Storage>(static_cast<wide_type>(static_cast<wide_type>(a.raw_) - b.raw_)));
  }
  friend constexpr fixed operator*(fixed a, fixed b) noexcept {
    // |a.raw * b.raw| <= 2^(2*bits-2) leaves room in wide_type for the rounding half.
    const auto product = static_cast<wide_type>(static_cast<wide_type>(a.raw_) * b.raw_);
    return from_raw(detail::saturate_to<Storage>(detail::round_shift_right(product, FracBits)));
  }
  friend constexpr fixed operator-(fixed a) noexcept {
    return from_raw(a.raw_ == raw_nan ? raw_max : static_cast<Storage>(-a.raw_));
  }
  friend constexpr fixed abs(fixed a) noexcept { return a.raw_ < 0 ? -a : a; }

  constexpr fixed& operator+=(fixed b) noexcept { return *this = *this + b; }
  constexpr fixed& operator-=(fixed b) noexcept { return *this = *this - b; }
  constexpr fixed& operator*=(fixed b) noexcept { return *this = *this * b; }

  friend constexpr bool operator==(fixed a, fixed b) noexcept { return a.raw_ == b.raw_; }
  friend constexpr bool operator!=(fixed a, fixed b) noexcept { return a.raw_ != b.raw_; }
  friend constexpr bool operator<(fixed a, fixed b) noexcept { return a.raw_ < b.raw_; }
  friend constexpr bool operator<=(fixed a, fixed b) noexcept { return a.raw_ <= b.raw_; }
  friend constexpr bool operator>(fixed a, fixed b) noexcept { return a.raw_ > b.raw_; }
  friend constexpr bool operator>=(fixed a, fixed b) noexcept { return a.raw_ >= b.raw_; }

 private:
  template <typename Int>
  static constexpr Storage from_integer(Int v) noexcept {
    constexpr auto whole_max = static_cast<long long>(raw_max >> FracBits);  // largest integer held
    const auto wide = static_cast<long long>(v);
    if constexpr (std::is_unsigned_v<Int>) {
      if (v > static_cast<unsigned long long>(whole_max)) return raw_max;
    } else {
      if (wide > whole_max) return raw_max;
      if (wide < -whole_max) {
        // -whole_max * 2^F is representable; below it only -max remains before saturation.
        return static_cast<Storage>(-raw_max);
      }
    }
    return static_cast<Storage>(wide * (1LL << FracBits));
  }

  Storage raw_ = 0;
};

using q16_16 = fixed<16, std::int32_t>;  ///< range (-32768, 32768), ulp 2^-16 ~ 1.5e-5
using q1_15 = fixed<15, std::int16_t>;   ///< range (-1, 1), ulp 2^-15 ~ 3.1e-5

template <typename T>
struct is_fixed : std::false_type {};
template <int F, typename S>
struct is_fixed<fixed<F, S>> : std::true_type {};
template <typename T>
inline constexpr bool is_fixed_v = is_fixed<T>::value;

/// A sum of many fixed<FracBits, *> values: int64 raw with the same fraction bits (a 64-F.F format,
/// the way CMSIS-DSP accumulates Q15 in 34.30). Adding is exact until the sum would leave
/// [-(2^63-1), 2^63-1]; add() then saturates there, add_within_budget() leaves it to the caller.
///
/// Bit budget: n terms of raw magnitude at most m sum without saturating whenever n * m <= 2^63 - 1,
/// so terms_within_budget(m) = floor((2^63 - 1) / m). For int32 raw values (m = 2^31) that is
/// 2^32 - 1 terms: any uint32 count of int32-sized samples fits (static_assert below).
template <int FracBits>
class wide_accumulator {
 public:
  using raw_type = std::int64_t;
  static constexpr raw_type raw_max = std::numeric_limits<raw_type>::max();
  static constexpr int frac_bits = FracBits;

  static constexpr std::uint64_t terms_within_budget(std::uint64_t magnitude) noexcept {
    return magnitude == 0 ? std::numeric_limits<std::uint64_t>::max() : static_cast<std::uint64_t>(raw_max) / magnitude;
  }

  static constexpr wide_accumulator from_raw(raw_type raw) noexcept {
    wide_accumulator a;
    a.raw_ = raw;
    return a;
  }
  constexpr raw_type raw() const noexcept { return raw_; }

  /// Saturating add of a raw term with FracBits fraction bits.
  constexpr void add_raw(raw_type term) noexcept {
    if (term > 0 && raw_ > raw_max - term) {
      raw_ = raw_max;
    } else if (term < 0 && raw_ < -raw_max - term) {
      raw_ = -raw_max;
    } else {
      raw_ += term;
    }
  }
  template <typename Storage>
  constexpr void add(fixed<FracBits, Storage> v) noexcept {
    add_raw(v.raw());
  }
  /// Plain add for a caller that has proven the bit budget (the detector caps its visit counts).
  constexpr void add_within_budget(raw_type term) noexcept { raw_ += term; }

  /// The sum as a double: one rounding when |raw| > 2^53.
  constexpr double to_double() const noexcept {
    return static_cast<double>(raw_) / static_cast<double>(std::uint64_t{1} << FracBits);
  }

  /// raw / count rounded to nearest (ties away from zero) and saturated into fixed<FracBits, Storage>:
  /// the mean of `count` summed terms. The one division of the library; count must be positive.
  template <typename Storage>
  constexpr fixed<FracBits, Storage> mean(std::uint32_t count) const noexcept {
    const std::uint64_t magnitude =
        raw_ < 0 ? static_cast<std::uint64_t>(-(raw_ + 1)) + 1u : static_cast<std::uint64_t>(raw_);
    const std::uint64_t q = (magnitude + count / 2u) / count;  // no overflow: magnitude <= 2^63
    constexpr auto hi = static_cast<std::uint64_t>(std::numeric_limits<Storage>::max());
    const auto clamped = static_cast<Storage>(q > hi ? hi : q);
    return fixed<FracBits, Storage>::from_raw(raw_ < 0 ? static_cast<Storage>(-clamped) : clamped);
  }

 private:
  raw_type raw_ = 0;
};

static_assert(wide_accumulator<16>::terms_within_budget(std::uint64_t{1} << 31) == 0xFFFFFFFFu,
              "the wide accumulator must sum any uint32 count of int32 raw values exactly");

BDD_NAMESPACE_END

#endif  // BDD_FIXED_HPP
