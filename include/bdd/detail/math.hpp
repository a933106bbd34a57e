// SPDX-License-Identifier: MIT
// bdd/detail/math.hpp -- the few elementary functions bdd needs, without <cmath>: natural log and
// square root in double, constexpr. They run once, at configuration (the sequential threshold's
// radius table), never per sample.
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

/// Natural logarithm. x = m * 2^e with m in [sqrt(1/2), sqrt(2)); log x = e ln 2 + 2 atanh(z),
/// z = (m - 1)/(m + 1), |z| < 0.172, whose odd series converges to double precision in 12 terms.
constexpr double log(double x) noexcept {
  if (!(x > 0.0) || !is_finite(x))
    return x == 0.0 ? -std::numeric_limits<double>::infinity()
                    : (x > 0.0 ? x : std::numeric_limits<double>::quiet_NaN());
  int e = 0;
  if (x < 0x1p-1022) {  // subnormal: scale into the normal range first (exact)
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
  for (int k = 1; k <= 41; k += 2) {
    sum += term / k;
    term *= z2;
  }
  constexpr double ln2_hi = 6.93147180369123816490e-01, ln2_lo = 1.90821492927058770002e-10;
  return static_cast<double>(e) * ln2_hi + (2.0 * sum + static_cast<double>(e) * ln2_lo);
}

/// Square root by Newton's iteration from an exponent-halved first guess; then one correction step
/// toward the correctly rounded result.
constexpr double sqrt(double x) noexcept {
  if (x < 0.0 || is_nan(x)) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0.0 || !is_finite(x)) return x;
  const std::uint64_t b = bits_of(x);
  double y = double_of(((b >> 1) + (0x3FF0000000000000ull >> 1)));  // ~sqrt(x) within a factor 1.5
  for (int k = 0; k < 8; ++k) y = 0.5 * (y + x / y);
  // Newton converges from above; step down one ulp while that is still at least as close.
  for (int k = 0; k < 2; ++k) {
    const double below = double_of(bits_of(y) - 1);
    if (detail::abs(below * below - x) <= detail::abs(y * y - x)) y = below;
  }
  return y;
}

}  // namespace bdd::detail

#endif  // BDD_DETAIL_MATH_HPP
