// SPDX-License-Identifier: MIT
// bdd/detail/math.hpp -- the few elementary functions bdd needs, without <cmath>: natural log and
// square root in double, constexpr. They build the sequential threshold's radius table: once at
// configuration, and in the epoch detector one step per sample for its next window's table.
//
// Accuracy (tests/threshold.cpp checks it against <cmath>): log within 4 ulp for normal
// positive arguments, sqrt within 1 ulp. Both return NaN for arguments outside their domain.
#ifndef BDD_DETAIL_MATH_HPP
#define BDD_DETAIL_MATH_HPP

#include <cstdint>
#include <limits>

#include "bdd/config.hpp"
#include "bdd/detail/float_bits.hpp"

BDD_NAMESPACE_BEGIN
namespace detail {

constexpr std::uint64_t bits_of(double v) noexcept {
#if BDD_HAS_BUILTIN_BIT_CAST
  return __builtin_bit_cast(std::uint64_t, v);
#else
  std::uint64_t b{};
  __builtin_memcpy(&b, &v, sizeof b);
  return b;
#endif
}
constexpr double double_of(std::uint64_t b) noexcept {
#if BDD_HAS_BUILTIN_BIT_CAST
  return __builtin_bit_cast(double, b);
#else
  double v{};
  __builtin_memcpy(&v, &b, sizeof v);
  return v;
#endif
}

/// Natural logarithm, half a term of its series at a time: construct, step() until done(), result().
/// x = m * 2^e with m in [sqrt(1/2), sqrt(2)); log x = e ln 2 + 2 atanh(z), z = (m - 1)/(m + 1),
/// |z| < 0.172, whose odd series converges to double precision in 21 terms: two first steps form z
/// (m - 1 and m + 1, then their quotient), a third z^2, then each term takes two, its quotient
/// z^k / k (a division) and its addition (an addition and the next power's multiplication): no step
/// holds more than one soft-double division, or two other operations. log()
/// runs these very steps, so a computation spread over many calls (the epoch detector's next
/// table) gives its bits.
class log_steps {
 public:
  static constexpr int terms = 21;             ///< of the series
  static constexpr int steps = 2 * terms + 3;  ///< step() calls from construction to done(), at most
  constexpr log_steps() noexcept = default;    // all zero (an object in .bss); not a computation
  constexpr explicit log_steps(double x) noexcept : k_(1) {
    if (!(x > 0.0) || !is_finite(x)) {
      held_ = x == 0.0 ? -std::numeric_limits<double>::infinity()
                       : (x > 0.0 ? x : std::numeric_limits<double>::quiet_NaN());
      special_case_ = true;
      k_ = last_k + 2;
      return;
    }
    if (x < 0x1p-1022) {  // subnormal: scale into the normal range first (exact)
      x *= 0x1p54;
      e_ -= 54;
    }
    const std::uint64_t b = bits_of(x);
    e_ += static_cast<int>((b >> 52) & 0x7FF) - 1023;
    double m = double_of((b & 0x000FFFFFFFFFFFFFull) | 0x3FF0000000000000ull);  // [1, 2)
    if (m > 1.4142135623730951) {
      m *= 0.5;  // exact
      e_ += 1;
    }
    term_ = m;  // (until the first two steps form z from m, the third z^2)
    k_ = -2;
  }
  constexpr bool done() const noexcept { return k_ > last_k; }
  constexpr void step() noexcept {
    if (k_ == -2) {
      z2_ = term_ + 1.0;  // (z2_ holds m + 1 until z is formed)
      term_ = term_ - 1.0;
      k_ = -1;
      return;
    }
    if (k_ == -1) {
      term_ = term_ / z2_;  // z = (m - 1) / (m + 1)
      k_ = 0;
      return;
    }
    if (k_ == 0) {
      z2_ = term_ * term_;
      k_ = 1;
      return;
    }
    if (!quotient_ready_) {
      held_ = term_ / k_;  // (stored in double: the bits the one expression sum_ += term_ / k_ gave)
      quotient_ready_ = true;
      return;
    }
    sum_ += held_;
    term_ *= z2_;
    k_ += 2;
    quotient_ready_ = false;
  }
  constexpr double result() const noexcept {
    if (special_case_) return held_;
    constexpr double ln2_hi = 6.93147180369123816490e-01, ln2_lo = 1.90821492927058770002e-10;
    return static_cast<double>(e_) * ln2_hi + (2.0 * sum_ + static_cast<double>(e_) * ln2_lo);
  }

 private:
  static constexpr int last_k = 2 * terms - 1;
  double z2_ = 0.0, term_ = 0.0, sum_ = 0.0;
  // For x <= 0, infinity or NaN the result (no step runs); otherwise a term's quotient z^k / k
  // between its two steps. (One member for both: the object is in every epoch detector.)
  double held_ = 0.0;
  int e_ = 0, k_ = 0;
  bool special_case_ = false, quotient_ready_ = false;
};

/// Square root by Newton's iteration from an exponent-halved first guess, then two corrections toward
/// the correctly rounded result, one double division (or half a correction: at most two double
/// operations besides a comparison) a step, as log_steps. The guess is within 6.1% of sqrt(x)
/// (tests/threshold.cpp measures it), so four iterations already bring the exact iteration within
/// 2^-80 of sqrt(x), where the rounded one stays put; the fifth is margin (and the results are those
/// of eight, tested). A subnormal x is scaled by 2^54 first and the root back by 2^-27 (both exact).
class sqrt_steps {
 public:
  static constexpr int newton_iterations = 5;
  static constexpr int steps = 2 * newton_iterations + 4;  ///< step() calls from construction to done()
  constexpr sqrt_steps() noexcept = default;               // all zero (an object in .bss); not a computation
  constexpr explicit sqrt_steps(double x) noexcept : x_(x) {
    if (x < 0.0 || is_nan(x)) {
      y_ = std::numeric_limits<double>::quiet_NaN();
      k_ = steps;
    } else if (x == 0.0 || !is_finite(x)) {
      y_ = x;
      k_ = steps;
    } else {
      if (x < 0x1p-1022) {
        x_ = x * 0x1p54;
        scaled_ = true;
      }
      y_ = double_of(((bits_of(x_) >> 1) + (0x3FF0000000000000ull >> 1)));  // ~sqrt(x) within 6.1%
    }
  }
  constexpr bool done() const noexcept { return k_ >= steps; }
  constexpr void step() noexcept {
    if (k_ < 2 * newton_iterations) {  // an iteration in two steps: x / y, then the mean with y
      if (k_ % 2 == 0) {
        quotient_ = x_ / y_;
      } else {
        y_ = 0.5 * (y_ + quotient_);
      }
    } else if (k_ % 2 == 0) {  // a correction in two steps: the error of y first,
      quotient_ = detail::abs(y_ * y_ - x_);
    } else {  // then, Newton converging from above, one ulp down while that is still at least as close
      const double below = double_of(bits_of(y_) - 1);
      if (detail::abs(below * below - x_) <= quotient_) y_ = below;
    }
    ++k_;
  }
  constexpr double result() const noexcept { return scaled_ ? y_ * 0x1p-27 : y_; }

 private:
  double x_ = 0.0, y_ = 0.0, quotient_ = 0.0;  // quotient_: x / y, then in a correction y's error
  int k_ = 0;
  bool scaled_ = false;
};

/// Natural logarithm (log_steps run to the end).
constexpr double log(double x) noexcept {
  log_steps s(x);
  while (!s.done()) s.step();
  return s.result();
}

/// Square root (sqrt_steps run to the end).
constexpr double sqrt(double x) noexcept {
  sqrt_steps s(x);
  while (!s.done()) s.step();
  return s.result();
}

}  // namespace detail
BDD_NAMESPACE_END

#endif  // BDD_DETAIL_MATH_HPP
