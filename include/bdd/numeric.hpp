// SPDX-License-Identifier: MIT
// bdd/numeric.hpp -- what the detector needs of an arithmetic type: bdd::numeric_traits<Value>.
//
// The detector is written once against these traits; each specialisation decides, and documents,
// how a Bellman deviation d = Q-hat(x,u) - r - gamma*V-hat(x') is accumulated, how |sum| is compared
// with bound * count, and what rounds or saturates on the way.
//
//                 accepted input           per-cell accumulator        |sum| > bound*T decision
//   float         finite, |v| < 2^64       Kahan-compensated float     float: bound*T rounds once
//   double        finite, |v| < 2^64       plain double                double: bound*T rounds once
//   fixed<F,S>    -max < raw < max         int64 raw of sum(r+gamma*V) exact (int64 products)
//                                          (D = T*Q-hat - that, exact)
//
// Why these accumulators:
// * float: a plain float running sum stops absorbing O(1) terms once it reaches ~2^24 of them;
//   after ~10^7 samples the mean is garbage. Kahan's compensation keeps the error of the sum below
//   2u*sum|d_k| (u = 2^-24) whatever the number of terms: for 10^8 unit-size samples an error of the
//   mean of ~1e-7. It costs three more float operations and one float of RAM per cell, and needs no
//   double arithmetic (soft-float on a Cortex-M4F, where it would cost far more).
// * double: with u = 2^-53, even the worst-case plain-sum bound n*u over 10^8 terms is 1.1e-8 of
//   sum|d_k|; compensation would cost soft-float time on a Cortex-M for no visible gain.
// * fixed: integer sums are exact. The inputs are bounded (|raw| < 2^31 each, so |d| < 3*2^31), and
//   the visit counter is capped at max_visits = floor((2^63-1) / (3*(2^31-1))) for int32 storage,
//   so the int64 sum provably cannot overflow and needs no saturation test per sample. A cell that
//   reaches the cap refuses further samples with status::count_saturated. The cell sums the
//   returns r + gamma*V-hat(x') and forms D = T*Q-hat(x,u) - sum when it is read (see accumulate):
//   the same exact D, in fewer instructions per sample.
// * The |v| < 2^64 limit for float and double bounds every sum by 3 * 2^64 * 2^32 < 2^98, far inside
//   float's range: nothing overflows to infinity, and the check is one integer comparison of the
//   value's bit pattern (which also rejects NaN and infinities).
#ifndef BDD_NUMERIC_HPP
#define BDD_NUMERIC_HPP

#include <cstdint>
#include <limits>
#include <type_traits>

#include "bdd/config.hpp"
#include "bdd/detail/float_bits.hpp"
#include "bdd/fixed.hpp"
#include "bdd/status.hpp"

BDD_NAMESPACE_BEGIN

template <typename Value, typename = void>
struct numeric_traits;  // float, double, fixed<F, S>

namespace detail {

/// Kahan's compensated sum. The represented total is sum - compensation.
template <typename Real>
struct compensated_sum {
  Real sum = 0;
  Real compensation = 0;  // the low-order part lost by the last additions, with a minus sign
};

template <typename Real>
struct floating_traits_base {
  using value_type = Real;
  static constexpr std::uint32_t max_visits = std::numeric_limits<std::uint32_t>::max();
  static constexpr bool exact_decision = false;
  static constexpr bool stores_deviation = true;  ///< a cell's accumulator is its D (see deviation)

  static constexpr bool accepts(Real v) noexcept { return is_below_two_pow_64(v); }
  /// The largest threshold (xi, or xi + r in sequential mode) a detector takes: half the largest
  /// reward magnitude accepted, so that one sample at the edge of the accepted range, of the sign
  /// opposite to Q-hat(x,u) - gamma*V-hat(x'), has |d| at least twice any threshold and a factor no
  /// rounding can close. Larger ones are refused: a detector must be able to alarm (fail closed).
  static constexpr Real largest_threshold() noexcept { return Real(0x1p63); }
  static constexpr status classify_rejected(Real v) noexcept {
    return is_finite(v) ? status::reward_out_of_range : status::reward_not_finite;
  }
  static constexpr Real from_double(double v) noexcept { return static_cast<Real>(v); }
  static constexpr double to_double(Real v) noexcept { return static_cast<double>(v); }
  static constexpr Real zero() noexcept { return Real(0); }
  static constexpr Real nan() noexcept { return std::numeric_limits<Real>::quiet_NaN(); }
  static constexpr bool is_nan(Real v) noexcept { return detail::is_nan(v); }
  static constexpr Real abs(Real v) noexcept { return detail::abs(v); }
  /// Floating sums cannot overflow an integer: what a restored D may be is the snapshot codec's
  /// question alone (detail/snapshot_codec.hpp).
  template <typename Accumulator>
  static constexpr bool reachable(const Accumulator& /*d*/, std::uint32_t /*count*/, Real /*q*/) noexcept {
    return true;
  }
  /// A floating cell stores its D itself (see accumulate), whatever its count and Q-hat.
  template <typename Accumulator>
  static constexpr Accumulator deviation(const Accumulator& stored, std::uint32_t /*count*/, Real /*q*/) noexcept {
    return stored;
  }
};

/// a * b, exactly, from four 16x16-bit products (each fits 32 bits).
constexpr std::uint64_t product_of_halves(std::uint32_t a, std::uint32_t b) noexcept {
  const std::uint32_t a_low = a & 0xFFFFu, a_high = a >> 16, b_low = b & 0xFFFFu, b_high = b >> 16;
  const std::uint32_t low_low = a_low * b_low, low_high = a_low * b_high, high_low = a_high * b_low;
  const std::uint32_t middle = (low_low >> 16) + (low_high & 0xFFFFu) + (high_low & 0xFFFFu);  // < 3 * 2^16
  const std::uint32_t low = (low_low & 0xFFFFu) | (middle << 16);
  const std::uint32_t high = a_high * b_high + (low_high >> 16) + (high_low >> 16) + (middle >> 16);
  return (static_cast<std::uint64_t>(high) << 32) | low;
}
static_assert(product_of_halves(0xFFFFFFFFu, 0xFFFFFFFFu) == 0xFFFFFFFE00000001ull &&
                  product_of_halves(0x12345u, 0x6789Au) == 0x12345ull * 0x6789Aull,
              "product_of_halves is the exact product");

/// a * b, exactly. ARMv6-M (Cortex-M0/M0+) has no 32x32->64-bit multiply: there the compiler would
/// call libgcc's 64x64 __aeabi_lmul, and the four 16x16 products cost fewer instructions and no call
/// (the armed latch's update() on the M0+ forms two such products per sample).
constexpr std::uint64_t wide_product(std::uint32_t a, std::uint32_t b) noexcept {
#if defined(__ARM_ARCH_6M__)
  return product_of_halves(a, b);
#else
  return static_cast<std::uint64_t>(a) * b;
#endif
}

/// The sign of a * b - c * d for a, c < 2^64 and b, d < 2^32, exactly (-1, 0 or 1): 64x32-bit products
/// are formed as 96-bit (high 64, low 32) pairs from 32x32-bit ones, because __int128 does not exist
/// on 32-bit targets.
constexpr int product_compare(std::uint64_t a, std::uint32_t b, std::uint64_t c, std::uint32_t d) noexcept {
  const std::uint64_t a_low = wide_product(static_cast<std::uint32_t>(a), b);
  const std::uint64_t a_high = wide_product(static_cast<std::uint32_t>(a >> 32), b) + (a_low >> 32);
  const std::uint64_t c_low = wide_product(static_cast<std::uint32_t>(c), d);
  const std::uint64_t c_high = wide_product(static_cast<std::uint32_t>(c >> 32), d) + (c_low >> 32);
  if (a_high != c_high) return a_high > c_high ? 1 : -1;
  const auto a_rest = static_cast<std::uint32_t>(a_low), c_rest = static_cast<std::uint32_t>(c_low);
  return a_rest > c_rest ? 1 : (a_rest < c_rest ? -1 : 0);
}
/// a * b > c * d, exactly (as product_compare).
constexpr bool product_greater(std::uint64_t a, std::uint32_t b, std::uint64_t c, std::uint32_t d) noexcept {
  return product_compare(a, b, c, d) > 0;
}
static_assert(product_compare(0xFFFFFFFFFFFFFFFFull, 0xFFFFFFFFu, 0xFFFFFFFFFFFFFFFFull, 0xFFFFFFFEu) == 1 &&
                  product_compare(6, 2, 4, 3) == 0 && product_compare(5, 2, 4, 3) == -1 &&
                  product_compare(0x100000000ull, 3, 0xFFFFFFFFull, 3) == 1,
              "product_compare is exact");

constexpr std::uint64_t magnitude(std::int64_t v) noexcept {
  return v < 0 ? static_cast<std::uint64_t>(-(v + 1)) + 1u : static_cast<std::uint64_t>(v);
}

}  // namespace detail

template <>
struct numeric_traits<float> : detail::floating_traits_base<float> {
  using accumulator = detail::compensated_sum<float>;

  /// A sample's term, which add_term() adds to a cell: d = q - r - gv (it rounds twice, relative u).
  /// The epoch detector forms it once for both its banks.
  using term_type = float;
  static constexpr float term(float q, float r, float gv) noexcept { return q - r - gv; }
  /// Adds a term with Kahan compensation.
  static constexpr void add_term(accumulator& a, float d) noexcept {
    const float y = d - a.compensation;
    const float t = a.sum + y;
    a.compensation = (t - a.sum) - y;
    a.sum = t;
  }
  /// Adds d = q - r - gv.
  static constexpr void accumulate(accumulator& a, float q, float r, float gv) noexcept { add_term(a, term(q, r, gv)); }
  static constexpr float total(const accumulator& a) noexcept { return a.sum - a.compensation; }
  static constexpr bool exceeds(const accumulator& a, std::uint32_t count, float bound) noexcept {
    return detail::abs(total(a)) > bound * static_cast<float>(count);
  }
  static constexpr bool abs_mean_greater(const accumulator& a, std::uint32_t na, const accumulator& b,
                                         std::uint32_t nb) noexcept {
    return compare_abs_means(a, na, b, nb) > 0;
  }
  /// The sign of |a / na| - |b / nb|, from the cross products (as abs_mean_greater decides).
  static constexpr int compare_abs_means(const accumulator& a, std::uint32_t na, const accumulator& b,
                                         std::uint32_t nb) noexcept {
    const float left = detail::abs(total(a)) * static_cast<float>(nb);
    const float right = detail::abs(total(b)) * static_cast<float>(na);
    return left > right ? 1 : (left < right ? -1 : 0);
  }
  static constexpr float mean(const accumulator& a, std::uint32_t count) noexcept {
    return total(a) / static_cast<float>(count);
  }
  static constexpr int sign(const accumulator& a) noexcept { return total(a) > 0 ? 1 : (total(a) < 0 ? -1 : 0); }
  static constexpr double sum_as_double(const accumulator& a) noexcept {
    return static_cast<double>(a.sum) - static_cast<double>(a.compensation);
  }
};

template <>
struct numeric_traits<double> : detail::floating_traits_base<double> {
  using accumulator = double;

  /// A sample's term d = q - r - gv, and its sum (as float's).
  using term_type = double;
  static constexpr double term(double q, double r, double gv) noexcept { return q - r - gv; }
  static constexpr void add_term(accumulator& a, double d) noexcept { a += d; }
  static constexpr void accumulate(accumulator& a, double q, double r, double gv) noexcept {
    add_term(a, term(q, r, gv));
  }
  static constexpr double total(const accumulator& a) noexcept { return a; }
  static constexpr bool exceeds(const accumulator& a, std::uint32_t count, double bound) noexcept {
    return detail::abs(a) > bound * static_cast<double>(count);
  }
  static constexpr bool abs_mean_greater(const accumulator& a, std::uint32_t na, const accumulator& b,
                                         std::uint32_t nb) noexcept {
    return compare_abs_means(a, na, b, nb) > 0;
  }
  /// The sign of |a / na| - |b / nb|, from the cross products (as abs_mean_greater decides).
  static constexpr int compare_abs_means(const accumulator& a, std::uint32_t na, const accumulator& b,
                                         std::uint32_t nb) noexcept {
    const double left = detail::abs(a) * static_cast<double>(nb);
    const double right = detail::abs(b) * static_cast<double>(na);
    return left > right ? 1 : (left < right ? -1 : 0);
  }
  static constexpr double mean(const accumulator& a, std::uint32_t count) noexcept {
    return a / static_cast<double>(count);
  }
  static constexpr int sign(const accumulator& a) noexcept { return a > 0 ? 1 : (a < 0 ? -1 : 0); }
  static constexpr double sum_as_double(const accumulator& a) noexcept { return a; }
};

template <int F, typename Storage>
struct numeric_traits<fixed<F, Storage>> {
  using value_type = fixed<F, Storage>;
  using accumulator = wide_accumulator<F>;
  static constexpr bool exact_decision = true;
  /// Whether a cell's accumulator is D itself, or the sum of the returns (BDD_FIXED_SUMS_RETURNS).
  static constexpr bool stores_deviation = BDD_FIXED_SUMS_RETURNS == 0;

  /// Largest |d| = |q - r - gv| for accepted inputs (each |raw| <= max - 1) is below 3 * max.
  static constexpr std::uint64_t max_deviation_raw = 3u * static_cast<std::uint64_t>(value_type::raw_max);
  static constexpr std::uint32_t max_visits = static_cast<std::uint32_t>(
      accumulator::terms_within_budget(max_deviation_raw) < std::numeric_limits<std::uint32_t>::max()
          ? accumulator::terms_within_budget(max_deviation_raw)
          : std::numeric_limits<std::uint32_t>::max());
  static_assert(static_cast<std::uint64_t>(max_visits) * max_deviation_raw <=
                    static_cast<std::uint64_t>(accumulator::raw_max),
                "bit budget: a cell at max_visits cannot overflow its int64 sum");
  static_assert(max_visits >= (std::uint32_t{1} << 30), "at least 2^30 visits per cell before saturation");
  // With int32 storage max_visits < 2^31, so T * Q-hat is one signed 32x32 -> 64-bit multiply.
  using count_product =
      std::conditional_t<(max_visits <= static_cast<std::uint32_t>(std::numeric_limits<std::int32_t>::max())),
                         std::int32_t, std::int64_t>;

  /// The open interval (-max, max): raw minimum is the NaN marker and +-max may be a saturated
  /// conversion of something larger, so neither is taken as a measurement.
  static constexpr bool accepts(value_type v) noexcept {
    // -max < raw < max  <=>  raw + (max - 1) in [0, 2*(max - 1)]: one add and one unsigned
    // comparison in the storage's own width (unsigned arithmetic wraps, by definition).
    using ustorage = std::make_unsigned_t<std::conditional_t<(sizeof(Storage) < sizeof(unsigned)), int, Storage>>;
    constexpr auto offset = static_cast<ustorage>(value_type::raw_max - 1);
    return static_cast<ustorage>(static_cast<ustorage>(v.raw()) + offset) <= static_cast<ustorage>(2u * offset);
  }
  static constexpr status classify_rejected(value_type v) noexcept {
    return v.is_nan() ? status::reward_not_finite : status::reward_out_of_range;
  }
  /// The largest threshold a detector takes (see floating_traits_base): half of max, so that a
  /// sample at the edge of the accepted range exceeds any threshold; exact integers decide it.
  static constexpr value_type largest_threshold() noexcept {
    return value_type::from_raw(static_cast<Storage>(value_type::raw_max / 2));
  }
  static constexpr value_type from_double(double v) noexcept { return value_type(v); }
  static constexpr double to_double(value_type v) noexcept { return v.to_double(); }
  static constexpr value_type zero() noexcept { return value_type{}; }
  static constexpr value_type nan() noexcept { return value_type::nan(); }
  static constexpr bool is_nan(value_type v) noexcept { return v.is_nan(); }
  static constexpr value_type abs(value_type v) noexcept { return v.raw() < 0 ? -v : v; }

  /// By default (BDD_FIXED_SUMS_RETURNS, layout.h) a fixed-point cell stores the sum of the
  /// observed returns, R = sum(r + gamma*V-hat(x')), not D itself. Every term of a cell has the same
  /// Q-hat(x,u), so D = T*Q-hat(x,u) - R exactly in integers, and the sample path saves the load of
  /// Q-hat and a 64-bit subtraction (on a Cortex-M4 two sign-extending add-with-carry pairs instead
  /// of three 64-bit operations). D is formed where it is read: check(), the latch, the observers.
  /// Floating types cannot do this: T*Q-hat - R would cancel catastrophically, so they sum d.
  static constexpr void accumulate(accumulator& a, value_type q, value_type r, value_type gv) noexcept {
    if constexpr (stores_deviation) {
      add_term(a, term(q, r, gv));
    } else {
      // Two sign-extending additions, not the 64-bit sum of r and gv added once: one instruction
      // fewer on a Cortex-M4.
      a.add_within_budget(r.raw());
      a.add_within_budget(gv.raw());
    }
  }
  /// A sample's term, what accumulate() adds, as one exact int64 (|term| < 3 * 2^31): formed once
  /// where one sample goes to two cells (the epoch detector's banks), then added to each.
  using term_type = std::int64_t;
  static constexpr std::int64_t term(value_type q, value_type r, value_type gv) noexcept {
    if constexpr (stores_deviation) return static_cast<std::int64_t>(q.raw()) - r.raw() - gv.raw();
    return static_cast<std::int64_t>(r.raw()) + gv.raw();
  }
  static constexpr void add_term(accumulator& a, std::int64_t t) noexcept { a.add_within_budget(t); }
  /// D = T * Q-hat - R. No overflow: |R| <= 2*max*T and |T*Q-hat| <= max*T, and max_visits caps
  /// 3*max*T below 2^63 (the same budget as summing d directly). The map is its own inverse
  /// (R = T * Q-hat - D), which is how a test starts a cell at a given D.
  static constexpr accumulator deviation(const accumulator& stored, std::uint32_t count, value_type q) noexcept {
    if constexpr (stores_deviation) return stored;
    return accumulator::from_raw(static_cast<std::int64_t>(q.raw()) * static_cast<count_product>(count) - stored.raw());
  }
  /// Whether D can be the deviation sum of `count` accepted samples of a cell whose Q-hat is q: the
  /// returns' sum R = T*Q-hat - D of such samples lies within +-2*(max - 1)*T (r and gamma*V-hat
  /// each |raw| <= max - 1). A restored D is checked so (after |D| <= max_deviation_raw * T and T <=
  /// max_visits), which also keeps deviation()'s T*Q-hat - D within int64: each bound below is at
  /// most 3*max*T < 2^63 in magnitude.
  static constexpr bool reachable(const accumulator& d, std::uint32_t count, value_type q) noexcept {
    const std::int64_t t_q = static_cast<std::int64_t>(q.raw()) * static_cast<std::int64_t>(count);
    const std::int64_t spread = 2 * (static_cast<std::int64_t>(value_type::raw_max) - 1) * count;
    return d.raw() >= t_q - spread && d.raw() <= t_q + spread;
  }
  /// |sum| > bound * count exactly: bound.raw() >= 0 (< 2^31: Storage is int16_t or int32_t) times
  /// count (< 2^32) fits 64 bits.
  static constexpr bool exceeds(const accumulator& a, std::uint32_t count, value_type bound) noexcept {
    return detail::magnitude(a.raw()) > detail::wide_product(static_cast<std::uint32_t>(bound.raw()), count);
  }
  static constexpr bool abs_mean_greater(const accumulator& a, std::uint32_t na, const accumulator& b,
                                         std::uint32_t nb) noexcept {
    return detail::product_greater(detail::magnitude(a.raw()), nb, detail::magnitude(b.raw()), na);
  }
  /// The sign of |a / na| - |b / nb|, exactly (cross products, no division).
  static constexpr int compare_abs_means(const accumulator& a, std::uint32_t na, const accumulator& b,
                                         std::uint32_t nb) noexcept {
    return detail::product_compare(detail::magnitude(a.raw()), nb, detail::magnitude(b.raw()), na);
  }
  static constexpr value_type mean(const accumulator& a, std::uint32_t count) noexcept {
    return a.template mean<Storage>(count);
  }
  static constexpr int sign(const accumulator& a) noexcept { return a.raw() > 0 ? 1 : (a.raw() < 0 ? -1 : 0); }
  static constexpr double sum_as_double(const accumulator& a) noexcept { return a.to_double(); }
};

BDD_NAMESPACE_END

#endif  // BDD_NUMERIC_HPP
