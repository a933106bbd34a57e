// SPDX-License-Identifier: MIT
// tests/fixed.cpp -- bdd::fixed and bdd::wide_accumulator: exact cases, compile-time proofs,
// sweeps against double / long double references, and the raw boundaries.
#include <doctest/doctest.h>

#include <bdd/fixed.hpp>
#include <bdd/numeric.hpp>
#include <cmath>
#include <cstdint>
#include <limits>

#include "support.hpp"

using bdd::q16_16;
using bdd::q1_15;

// ---- every operator works in a constant expression -------------------------------------------
static_assert(q16_16(1.5).raw() == 98304);
static_assert(q16_16(-1.5).raw() == -98304);
static_assert((q16_16(1.5) + q16_16(2.25)).raw() == q16_16(3.75).raw());
static_assert((q16_16(1.5) - q16_16(2.25)).raw() == q16_16(-0.75).raw());
static_assert((q16_16(1.5) * q16_16(-2.0)).raw() == q16_16(-3.0).raw());
static_assert((-q16_16(1.5)).raw() == -98304);
static_assert(abs(q16_16(-1.5)) == q16_16(1.5));
static_assert(q16_16(1) < q16_16(2) && q16_16(2) > q16_16(1) && q16_16(1) <= q16_16(1) && q16_16(1) >= q16_16(1));
static_assert(q16_16(1) == q16_16(1.0) && q16_16(1) != q16_16(2));
static_assert([] {
  q16_16 a(1.0);
  a += q16_16(0.5);
  a -= q16_16(0.25);
  a *= q16_16(2.0);
  return a == q16_16(2.5);
}());
static_assert(q16_16::from_raw(5).raw() == 5);
static_assert(q16_16(0.25).to_double() == 0.25);
static_assert(q16_16(0.25).to_float() == 0.25f);
static_assert(q16_16::max().raw() == 0x7FFFFFFF && q16_16::lowest().raw() == -0x7FFFFFFF);
static_assert(q16_16::nan().is_nan() && !q16_16::lowest().is_nan());
// saturation and the NaN marker in constant expressions
static_assert(q16_16(1e9) == q16_16::max() && q16_16(-1e9) == q16_16::lowest());
static_assert((q16_16::max() + q16_16::epsilon()) == q16_16::max());
static_assert((q16_16::lowest() - q16_16::epsilon()) == q16_16::lowest());
static_assert(-q16_16::nan() == q16_16::max());
static_assert(q16_16(std::numeric_limits<double>::quiet_NaN()).is_nan());
static_assert(q16_16(std::numeric_limits<double>::infinity()) == q16_16::max());
static_assert(q16_16(100000) == q16_16::max() && q16_16(-100000) == q16_16::lowest() && q16_16(7).raw() == 7 * 65536);
// result types: arithmetic stays in the same format
static_assert(std::is_same_v<decltype(q16_16() * q16_16()), q16_16>);
static_assert(std::is_same_v<q16_16::wide_type, std::int64_t> && std::is_same_v<q1_15::wide_type, std::int32_t>);
static_assert(q1_15(0.5).raw() == 16384 && (q1_15(0.5) * q1_15(0.5)).raw() == 8192);

namespace {

// Reference rounding: std::round is exact on doubles and ties away from zero, as fixed<> promises.
template <typename Fixed>
typename Fixed::storage_type reference_raw(double v) {
  if (std::isnan(v)) return Fixed::raw_nan;
  const double scaled = std::round(std::ldexp(v, Fixed::frac_bits));
  const double hi = static_cast<double>(Fixed::raw_max);
  if (scaled >= hi) return Fixed::raw_max;
  if (scaled <= -hi) return static_cast<typename Fixed::storage_type>(-Fixed::raw_max);
  return static_cast<typename Fixed::storage_type>(scaled);
}
template <typename Fixed>
long long clamp_raw(long long v) {
  const long long hi = Fixed::raw_max;
  return v > hi ? hi : (v < -hi ? -hi : v);
}
template <typename Fixed>
long long reference_mul(long long a, long long b) {
  const long double exact = static_cast<long double>(a) * static_cast<long double>(b);  // 64-bit mantissa
  return clamp_raw<Fixed>(static_cast<long long>(std::roundl(std::ldexp(exact, -Fixed::frac_bits))));
}

}  // namespace

TEST_CASE_TEMPLATE("fixed: conversion from double rounds to nearest - ties away from zero", Fixed, q16_16, q1_15) {
  const double ulp = std::ldexp(1.0, -Fixed::frac_bits);
  SUBCASE("half-ulp ties and their neighbours") {
    CHECK(Fixed(0.5 * ulp).raw() == 1);
    CHECK(Fixed(-0.5 * ulp).raw() == -1);
    CHECK(Fixed(std::nextafter(0.5 * ulp, 0.0)).raw() == 0);
    CHECK(Fixed(std::nextafter(-0.5 * ulp, 0.0)).raw() == 0);
    CHECK(Fixed(1.5 * ulp).raw() == 2);
    CHECK(Fixed(-2.5 * ulp).raw() == -3);
    CHECK(Fixed(0.49999999999999994 * ulp).raw() == 0);  // the classic floor(x + 0.5) trap
  }
  SUBCASE("sweep against std::round") {
    test::rng g(1);
    const double range = static_cast<double>(Fixed::raw_max) * ulp * 1.25;  // includes saturation
    for (int i = 0; i < 200000; ++i) {
      const double v = g.uniform(-range, range);
      REQUIRE(Fixed(v).raw() == reference_raw<Fixed>(v));
      const auto f = static_cast<float>(v);
      REQUIRE(Fixed(f).raw() == reference_raw<Fixed>(static_cast<double>(f)));
    }
    for (int i = 0; i < 100000; ++i) {  // exact ties: odd multiples of a half ulp
      const auto k = static_cast<long long>(g.below(static_cast<std::size_t>(Fixed::raw_max) * 2)) -
                     static_cast<long long>(Fixed::raw_max);
      const double v = (static_cast<double>(k) + 0.5) * ulp;
      REQUIRE(Fixed(v).raw() == reference_raw<Fixed>(v));
    }
  }
  SUBCASE("non-finite and out of range") {
    CHECK(Fixed(std::numeric_limits<double>::quiet_NaN()).is_nan());
    CHECK(Fixed(std::numeric_limits<float>::quiet_NaN()).is_nan());
    CHECK(Fixed(std::numeric_limits<double>::infinity()) == Fixed::max());
    CHECK(Fixed(-std::numeric_limits<double>::infinity()) == Fixed::lowest());
    CHECK(Fixed(1e300) == Fixed::max());
    CHECK(Fixed(-1e300) == Fixed::lowest());
    CHECK(std::isnan(Fixed::nan().to_double()));
    CHECK(std::isnan(Fixed::nan().to_float()));
  }
  SUBCASE("to_double is exact, to_float rounds once") {
    test::rng g(2);
    for (int i = 0; i < 100000; ++i) {
      const auto raw = static_cast<typename Fixed::storage_type>(
          static_cast<long long>(g.below(static_cast<std::size_t>(Fixed::raw_max) * 2)) - Fixed::raw_max);
      const Fixed f = Fixed::from_raw(raw);
      REQUIRE(f.to_double() == std::ldexp(static_cast<double>(raw), -Fixed::frac_bits));
      REQUIRE(f.to_float() == static_cast<float>(f.to_double()));
      REQUIRE(Fixed(f.to_double()) == f);  // round trip
    }
  }
}

TEST_CASE_TEMPLATE("fixed: add - sub and mul against exact references", Fixed, q16_16, q1_15) {
  test::rng g(3);
  const auto span = static_cast<std::size_t>(Fixed::raw_max) * 2 + 1;
  auto random_raw = [&] {
    // Half the draws near the boundaries, where saturation lives.
    const long long r = static_cast<long long>(g.below(span)) - Fixed::raw_max;
    if (g.below(2) == 0) return r;
    return r / static_cast<long long>(1 + g.below(1 << 12));
  };
  for (int i = 0; i < 300000; ++i) {
    const long long a = random_raw(), b = random_raw();
    const auto fa = Fixed::from_raw(static_cast<typename Fixed::storage_type>(a));
    const auto fb = Fixed::from_raw(static_cast<typename Fixed::storage_type>(b));
    REQUIRE((fa + fb).raw() == clamp_raw<Fixed>(a + b));
    REQUIRE((fa - fb).raw() == clamp_raw<Fixed>(a - b));
    REQUIRE((fa * fb).raw() == reference_mul<Fixed>(a, b));
    REQUIRE((-fa).raw() == -a);
    REQUIRE(abs(fa).raw() == (a < 0 ? -a : a));
    REQUIRE(((fa < fb) == (a < b)));
    REQUIRE(((-fa) * fb) == -(fa * fb));  // ties away from zero keep negation symmetric
  }
}

TEST_CASE_TEMPLATE("fixed: multiplication rounds at the half ulp", Fixed, q16_16, q1_15) {
  const Fixed one_ulp = Fixed::epsilon();
  const Fixed half(0.5);
  CHECK((one_ulp * half).raw() == 1);  // exactly half an ulp: away from zero
  CHECK(((-one_ulp) * half).raw() == -1);
  const Fixed quarter(0.25);
  CHECK((one_ulp * quarter).raw() == 0);          // a quarter ulp: down
  CHECK((Fixed::from_raw(3) * half).raw() == 2);  // 1.5 ulp -> 2
  CHECK((Fixed::from_raw(-3) * half).raw() == -2);
}

TEST_CASE_TEMPLATE("fixed: raw min and max boundaries", Fixed, q16_16, q1_15) {
  const Fixed mx = Fixed::max(), lo = Fixed::lowest(), nan = Fixed::nan();
  CHECK(lo.raw() == -Fixed::raw_max);
  CHECK(nan.raw() == std::numeric_limits<typename Fixed::storage_type>::min());
  CHECK(mx + mx == mx);
  CHECK(lo + lo == lo);
  CHECK(mx - lo == mx);
  CHECK(lo - mx == lo);
  CHECK(-lo == mx);
  CHECK(-mx == lo);
  CHECK(-nan == mx);  // -min saturates; it never wraps back to min
  CHECK(abs(nan) == mx);
  CHECK(abs(lo) == mx);
  // nothing but a NaN conversion produces the marker
  CHECK_FALSE((nan - Fixed::epsilon()).is_nan());
  CHECK_FALSE((nan * mx).is_nan());
  CHECK_FALSE((lo * mx).is_nan());
  CHECK_FALSE((nan + nan).is_nan());
}

TEST_CASE("wide_accumulator: exact sums - symmetric saturation - rounded mean") {
  using acc = bdd::wide_accumulator<16>;
  acc a;
  a.add(q16_16(1.25));
  a.add(q16_16(-0.5));
  CHECK(a.raw() == q16_16(0.75).raw());
  CHECK(a.to_double() == 0.75);

  acc hi = acc::from_raw(acc::raw_max - 1);
  hi.add_raw(5);
  CHECK(hi.raw() == acc::raw_max);
  acc low = acc::from_raw(-acc::raw_max + 1);
  low.add_raw(-5);
  CHECK(low.raw() == -acc::raw_max);
  low.add_raw(std::numeric_limits<std::int64_t>::min() + 1);
  CHECK(low.raw() == -acc::raw_max);

  // mean rounds to nearest with ties away from zero, and saturates into the value type
  CHECK(acc::from_raw(3).mean<std::int32_t>(2).raw() == 2);
  CHECK(acc::from_raw(-3).mean<std::int32_t>(2).raw() == -2);
  CHECK(acc::from_raw(5).mean<std::int32_t>(4).raw() == 1);
  CHECK(acc::from_raw(acc::raw_max).mean<std::int32_t>(1).raw() == q16_16::raw_max);
  CHECK(acc::from_raw(-acc::raw_max).mean<std::int32_t>(1).raw() == -q16_16::raw_max);
  // (2^63 - 1) / (2^32 - 1) = 2^31 + 0.4999... rounds to 2^31, one past raw_max: it saturates
  CHECK(acc::from_raw(-acc::raw_max).mean<std::int32_t>(4294967295u).raw() == -q16_16::raw_max);

  static_assert(acc::terms_within_budget(0) == std::numeric_limits<std::uint64_t>::max());
  static_assert(acc::terms_within_budget(1) == static_cast<std::uint64_t>(acc::raw_max));
}

TEST_CASE("numeric: 64x32-bit cross products compare exactly") {
  test::rng g(4);
  for (int i = 0; i < 200000; ++i) {
    const std::uint64_t a = g.next() >> 1, c = g.next() >> 1;
    const auto b = static_cast<std::uint32_t>(g.next()), d = static_cast<std::uint32_t>(g.next());
    const bool expected = static_cast<test::u128>(a) * b > static_cast<test::u128>(c) * d;
    REQUIRE(bdd::detail::product_greater(a, b, c, d) == expected);
  }
  // equal products are not greater
  CHECK_FALSE(bdd::detail::product_greater(6, 2, 4, 3));
  CHECK(bdd::detail::product_greater(std::uint64_t{1} << 62, 0xFFFFFFFFu, (std::uint64_t{1} << 62) - 1, 0xFFFFFFFFu));
}

TEST_CASE("fixed: the largest and smallest whole numbers convert exactly - saturation starts past them") {
  static_assert(bdd::q16_16(32767).raw() == 32767 * 65536, "32767 is held, not saturated");
  static_assert(bdd::q16_16(-32767).raw() == -32767 * 65536, "-32767 is held");
  static_assert(bdd::q16_16(32768).raw() == bdd::q16_16::raw_max, "32768 saturates");
  CHECK(bdd::q16_16(32767).to_double() == 32767.0);
  CHECK(bdd::q1_15(0).raw() == 0);
}
