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

namespace bdd::detail {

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

/// Natural logarithm, one term of its series at a time: construct, step() until done(), result().
/// x = m * 2^e with m in [sqrt(1/2), sqrt(2)); log x = e ln 2 + 2 atanh(z), z = (m - 1)/(m + 1),
/// |z| < 0.172, whose odd series converges to double precision in 21 terms: a first step forms z,
/// each later one adds a term (a division and a few more operations each). log() runs these very
/// steps, so a computation spread over many calls (the epoch detector's next table) gives its bits.
class log_steps {
 public:
  static constexpr int terms = 21;           ///< of the series
  static constexpr int steps = terms + 1;    ///< step() calls from construction to done(), at most
  constexpr log_steps() noexcept = default;  // all zero (an object in .bss); not a computation
  constexpr explicit log_steps(double x) noexcept : k_(1) {
    if (!(x > 0.0) || !is_finite(x)) {
      special_ = x == 0.0 ? -std::numeric_limits<double>::infinity()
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
    term_ = m;  // (until the first step, which forms z from m -- a division -- each later one a term)
    k_ = -1;
  }
  constexpr bool done() const noexcept { return k_ > last_k; }
  constexpr void step() noexcept {
    if (k_ < 0) {
      const double z = (term_ - 1.0) / (term_ + 1.0);
      z2_ = z * z;
      term_ = z;
      k_ = 1;
      return;
    }
    sum_ += term_ / k_;
    term_ *= z2_;
    k_ += 2;
  }
  constexpr double result() const noexcept {
    if (special_case_) return special_;
    constexpr double ln2_hi = 6.93147180369123816490e-01, ln2_lo = 1.90821492927058770002e-10;
    return static_cast<double>(e_) * ln2_hi + (2.0 * sum_ + static_cast<double>(e_) * ln2_lo);
  }

 private:
  static constexpr int last_k = 2 * terms - 1;
  double z2_ = 0.0, term_ = 0.0, sum_ = 0.0;
  double special_ = 0.0;  // the result for x <= 0, infinity or NaN
  int e_ = 0, k_ = 0;
  bool special_case_ = false;
};

/// Square root by Newton's iteration from an exponent-halved first guess, then two corrections toward
/// the correctly rounded result; one iteration (or half a correction: at most two double operations
/// besides a comparison) a step, as log_steps.
class sqrt_steps {
 public:
  static constexpr int steps = 12;            ///< step() calls from construction to done(), at most
  constexpr sqrt_steps() noexcept = default;  // all zero (an object in .bss); not a computation
  constexpr explicit sqrt_steps(double x) noexcept : x_(x) {
    if (x < 0.0 || is_nan(x)) {
      y_ = std::numeric_limits<double>::quiet_NaN();
      k_ = steps;
    } else if (x == 0.0 || !is_finite(x)) {
      y_ = x;
      k_ = steps;
    } else {
      y_ = double_of(((bits_of(x) >> 1) + (0x3FF0000000000000ull >> 1)));  // ~sqrt(x) within a factor 1.5
    }
  }
  constexpr bool done() const noexcept { return k_ >= steps; }
  constexpr void step() noexcept {
    if (k_ < newton_steps) {
      y_ = 0.5 * (y_ + x_ / y_);
    } else if ((k_ - newton_steps) % 2 == 0) {  // a correction in two steps: the error of y first,
      error_ = detail::abs(y_ * y_ - x_);
    } else {  // then, Newton converging from above, one ulp down while that is still at least as close
      const double below = double_of(bits_of(y_) - 1);
      if (detail::abs(below * below - x_) <= error_) y_ = below;
    }
    ++k_;
  }
  constexpr double result() const noexcept { return y_; }

 private:
  static constexpr int newton_steps = 8;
  double x_ = 0.0, y_ = 0.0, error_ = 0.0;
  int k_ = 0;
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

}  // namespace bdd::detail

#endif  // BDD_DETAIL_MATH_HPP
