// SPDX-License-Identifier: MIT
// tests/fuzz/fuzz_fixed.cpp -- libFuzzer target: bdd::fixed (Q16.16 and Q1.15) and
// bdd::wide_accumulator against references written plainly in long double and 128-bit integers:
// conversion from double (round to nearest, ties away from zero, saturate, NaN -> the marker),
// + - * (exact, one rounding for *, then saturate), unary minus and abs (the marker and -max
// saturate to +max), comparisons, to_double, and the accumulator's saturating sum and rounded mean.
#include <bdd/fixed.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "fuzz_input.hpp"

namespace {

__extension__ typedef __int128 i128;

template <typename Fixed>
i128 saturate(i128 v) {
  const i128 top = Fixed::raw_max;
  return v > top ? top : (v < -top ? -top : v);
}

// v * 2^-shift, rounded to nearest, ties away from zero.
i128 round_shift(i128 v, int shift) {
  const i128 magnitude = v < 0 ? -v : v;
  i128 q = magnitude >> shift;
  const i128 remainder = magnitude - (q << shift);
  if (shift > 0 && 2 * remainder >= (i128{1} << shift)) ++q;
  return v < 0 ? -q : q;
}

template <typename Fixed>
void check_arithmetic(fuzz::input& in) {
  using storage = typename Fixed::storage_type;
  constexpr int f = Fixed::frac_bits;
  // conversion from double
  const double x = in.real();
  const Fixed from_x(x);
  if (std::isnan(x)) {
    FUZZ_CHECK(from_x.is_nan());
  } else {
    const long double scaled = std::ldexp(static_cast<long double>(x), f);  // exact
    const long double top = static_cast<long double>(Fixed::raw_max);
    long double want = scaled >= top ? top : (scaled <= -top ? -top : std::round(scaled));  // round: ties away
    if (want > top) want = top;
    if (want < -top) want = -top;
    FUZZ_CHECK(static_cast<long double>(from_x.raw()) == want);
  }
  // two raw values, any bit pattern
  const Fixed a = Fixed::from_raw(static_cast<storage>(in.bits(sizeof(storage))));
  const Fixed b = Fixed::from_raw(static_cast<storage>(in.bits(sizeof(storage))));
  const i128 ra = a.raw(), rb = b.raw();
  FUZZ_CHECK((a + b).raw() == saturate<Fixed>(ra + rb));
  FUZZ_CHECK((a - b).raw() == saturate<Fixed>(ra - rb));
  FUZZ_CHECK((a * b).raw() == saturate<Fixed>(round_shift(ra * rb, f)));
  const i128 negated = a.is_nan() ? i128{Fixed::raw_max} : saturate<Fixed>(-ra);
  FUZZ_CHECK((-a).raw() == negated);
  FUZZ_CHECK(abs(a).raw() == (ra < 0 ? negated : ra));
  FUZZ_CHECK((a < b) == (ra < rb) && (a == b) == (ra == rb) && (a >= b) == (ra >= rb));
  if (!a.is_nan()) FUZZ_CHECK(static_cast<long double>(a.to_double()) == std::ldexp(static_cast<long double>(ra), -f));
  // compound operators are the binary ones
  Fixed c = a;
  c += b;
  FUZZ_CHECK(c == a + b);
  c = a;
  c *= b;
  FUZZ_CHECK(c == a * b);
}

void check_accumulator(fuzz::input& in) {
  using acc = bdd::wide_accumulator<16>;
  acc sum;
  i128 reference = 0;
  const i128 top = acc::raw_max;
  const unsigned terms = in.byte();
  for (unsigned k = 0; k < terms && !in.empty(); ++k) {
    const auto term = static_cast<std::int64_t>(in.byte() % 2 ? in.bits(8) : in.bits(4) - 0x80000000u);
    const std::int64_t bounded = term == std::numeric_limits<std::int64_t>::min() ? term + 1 : term;
    sum.add_raw(bounded);
    reference += bounded;
    reference = reference > top ? top : (reference < -top ? -top : reference);  // saturates symmetrically
    FUZZ_CHECK(sum.raw() == reference);
  }
  const auto count = static_cast<std::uint32_t>(in.bits(4) | 1u);
  const i128 mean = [&] {
    const i128 magnitude = reference < 0 ? -reference : reference;
    i128 q = magnitude / count;
    if (2 * (magnitude - q * count) >= count) ++q;
    q = q > i128{bdd::q16_16::raw_max} ? i128{bdd::q16_16::raw_max} : q;
    return reference < 0 ? -q : q;
  }();
  FUZZ_CHECK(sum.mean<std::int32_t>(count).raw() == mean);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::input in(data, size);
  while (!in.empty()) {
    switch (in.byte() % 3) {
      case 0:
        check_arithmetic<bdd::q16_16>(in);
        break;
      case 1:
        check_arithmetic<bdd::q1_15>(in);
        break;
      default:
        check_accumulator(in);
    }
  }
  return 0;
}
