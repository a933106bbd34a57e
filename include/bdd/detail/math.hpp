// SPDX-License-Identifier: MIT
// bdd/detail/math.hpp -- the few elementary functions bdd needs, without <cmath>: natural log and
// square root in double, constexpr. They build the sequential threshold's radius table and the
// epoch detector's shared terms, at configuration (a window's own table, built a step a sample,
// uses the division-free ones of detail/window_table_steps.hpp).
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

inline constexpr int log_terms = 21;              // of log's series
inline constexpr int sqrt_newton_iterations = 5;  // of sqrt

/// Natural logarithm: x = m * 2^e with m in [sqrt(1/2), sqrt(2)); log x = e ln 2 + 2 atanh(z),
/// z = (m - 1)/(m + 1), |z| < 0.172, whose odd series is within an ulp by its 12th term; 21 are summed.
/// Subnormal arguments are scaled into the normal range first (exact); log(0) = -infinity,
/// log(+infinity) = +infinity, NaN for negative arguments and NaN.
[[gnu::noinline]] constexpr double log(double x) noexcept {
  if (x == 0.0) return -std::numeric_limits<double>::infinity();
  if (!(x > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  if (!is_finite(x)) return x;
  int e = 0;
  if (x < 0x1p-1022) {
    x *= 0x1p54;
    e -= 54;
  }
  const std::uint64_t b = bits_of(x);
  e += static_cast<int>((b >> 52) & 0x7FF) - 1023;
  double m = double_of((b & 0x000FFFFFFFFFFFFFull) | 0x3FF0000000000000ull);  // [1, 2)
  if (m > 1.4142135623730951) {
    m *= 0.5;  // exact
    e += 1;
  }
  const double z = (m - 1.0) / (m + 1.0), z2 = z * z;
  double term = z, sum = 0.0;
  for (int k = 1; k <= 2 * log_terms - 1; k += 2) {
    sum += term / k;
    term *= z2;
  }
  constexpr double ln2_hi = 6.93147180369123816490e-01, ln2_lo = 1.90821492927058770002e-10;
  return static_cast<double>(e) * ln2_hi + (2.0 * sum + static_cast<double>(e) * ln2_lo);
}

/// Square root by Newton's iteration from an exponent-halved first guess, then two corrections toward
/// the correctly rounded result. The guess is within 6.1% of sqrt(x) (tests/threshold.cpp measures
/// it), so four iterations already bring the exact iteration within 2^-80 of sqrt(x), where the
/// rounded one stays put; the fifth is margin (and the results are those of eight, tested). A
/// subnormal x is scaled by 2^54 first and the root back by 2^-27 (both exact).
[[gnu::noinline]] constexpr double sqrt(double x) noexcept {
  if (x < 0.0 || is_nan(x)) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0.0 || !is_finite(x)) return x;
  const bool scaled = x < 0x1p-1022;
  if (scaled) x *= 0x1p54;
  double y = double_of((bits_of(x) >> 1) + (0x3FF0000000000000ull >> 1));  // ~sqrt(x) within 6.1%
  for (int k = 0; k < sqrt_newton_iterations; ++k) y = 0.5 * (y + x / y);
  for (int c = 0; c < 2; ++c) {  // Newton converges from above: one ulp down while that is at least as close
    const double error = abs(y * y - x), below = double_of(bits_of(y) - 1);
    if (abs(below * below - x) <= error) y = below;
  }
  return scaled ? y * 0x1p-27 : y;
}

}  // namespace detail
BDD_NAMESPACE_END

#endif  // BDD_DETAIL_MATH_HPP
