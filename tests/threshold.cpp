// SPDX-License-Identifier: MIT
// tests/threshold.cpp -- the sequential (anytime-valid) threshold: the freestanding log and sqrt,
// the radius table against a <cmath> computation, monotonicity, the O(1) latch against a full check
// after every sample, and Monte Carlo false-alarm and detection rates with fixed seeds.
#include <doctest/doctest.h>

#include <algorithm>
#include <bdd/detail/math.hpp>
#include <bdd/detector.hpp>
#include <bdd/threshold.hpp>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "support.hpp"

using bdd::q16_16;
using bdd::status;

static_assert(bdd::detail::sqrt(4.0) == 2.0 && bdd::detail::sqrt(0.0) == 0.0);
static_assert(bdd::detail::log(1.0) == 0.0);
static_assert(bdd::detail::highest_bit(1) == 0 && bdd::detail::highest_bit(2) == 1 &&
              bdd::detail::highest_bit(3) == 1 && bdd::detail::highest_bit(0x80000000u) == 31);

TEST_CASE("math: freestanding log and sqrt against <cmath>") {
  test::rng g(11);
  double worst_log = 0, worst_sqrt = 0;
  for (int i = 0; i < 300000; ++i) {
    const double x = std::exp(g.uniform(-700.0, 700.0));
    const double l = bdd::detail::log(x), want_l = std::log(x);
    if (want_l != 0)
      worst_log = std::max(worst_log, std::fabs(l - want_l) / std::fabs(std::nextafter(want_l, 2 * want_l) - want_l));
    const double s = bdd::detail::sqrt(x), want_s = std::sqrt(x);
    worst_sqrt = std::max(worst_sqrt, std::fabs(s - want_s) / (std::nextafter(want_s, 1e308) - want_s));
  }
  CHECK(worst_log <= 4.0);  // ulps
  CHECK(worst_sqrt <= 1.0);
  CHECK(bdd::detail::log(0x1p-1070) == doctest::Approx(std::log(0x1p-1070)));  // subnormal
  // The subnormals just below the smallest normal, 2^-1022: without the scaling their biased exponent
  // (0) would be decoded as if they had the implicit 1.
  for (const double x : {0x1.fffffffffffffp-1023, 0x1.8p-1023, 0x1p-1023, 0x1.0000000000001p-1023, 0x1p-1022}) {
    CAPTURE(x);
    CHECK(bdd::detail::log(x) == doctest::Approx(std::log(x)).epsilon(1e-15));
  }
  CHECK(std::isnan(bdd::detail::log(-1.0)));
  CHECK(std::isnan(bdd::detail::sqrt(-1.0)));
  CHECK(std::isinf(bdd::detail::log(0.0)));
  for (const double x : {0x1p-1074, 0x1.8p-1060, 0x1p-1030, 0x1.fffp-1023}) {  // subnormal: scaled, exact
    CAPTURE(x);
    CHECK(bdd::detail::sqrt(x) == std::sqrt(x));
  }
}

// A reference with three iterations more than detail::sqrt takes: eight from the same first guess, and
// the same two corrections.
static double sqrt_of_eight_iterations(double x) {
  using bdd::detail::bits_of;
  using bdd::detail::double_of;
  double y = double_of((bits_of(x) >> 1) + (0x3FF0000000000000ull >> 1));
  for (int k = 0; k < 8; ++k) y = 0.5 * (y + x / y);
  for (int c = 0; c < 2; ++c) {
    const double error = std::fabs(y * y - x), below = double_of(bits_of(y) - 1);
    if (std::fabs(below * below - x) <= error) y = below;
  }
  return y;
}

TEST_CASE("math: sqrt's first guess within 6.1 percent - five iterations give eight's bits") {
  // The threshold tables depend on every bit of sqrt: fewer iterations must change none. Random
  // bit patterns over every normal exponent, and each mantissa's extremes.
  std::mt19937_64 g(5);
  double worst_guess = 0;
  unsigned differ = 0, tried = 0;
  for (int i = 0; i < 1000000; ++i) {
    const std::uint64_t bits = i < 4096
                                   ? (static_cast<std::uint64_t>(i / 2 + 1) << 52) | (i % 2 ? 0xFFFFFFFFFFFFFull : 0)
                                   : g() & 0x7FFFFFFFFFFFFFFFull;
    const double x = bdd::detail::double_of(bits);
    if (!std::isfinite(x) || x < 0x1p-1022) continue;
    ++tried;
    const double guess = bdd::detail::double_of((bits >> 1) + (0x3FF0000000000000ull >> 1));
    worst_guess = std::max(worst_guess, std::fabs(guess / std::sqrt(x) - 1.0));
    differ += bdd::detail::sqrt(x) != sqrt_of_eight_iterations(x);
  }
  CHECK(tried > 990000);
  CHECK(worst_guess < 0.061);
  CHECK(differ == 0);
}

namespace {
double reference_radius(double t, double sigma, double rho_samples, double a) {
  const double v = sigma * sigma * t, rho = sigma * sigma * rho_samples;
  return std::sqrt((v + rho) * std::log((v + rho) / (rho * a * a))) / t;
}
}  // namespace

TEST_CASE_TEMPLATE("sequential threshold: the table against double precision - rounded up - monotone", Value, float,
                   double, q16_16) {
  bdd::sequential_threshold<Value> t;
  bdd::sequential_options o;
  o.alpha = 0.05;
  o.sigma = 2.0;
  o.rho_samples = 64;
  REQUIRE(t.configure(0.3, 33, o) == status::ok);
  const double a = 0.05 / 33;
  double previous = 1e300;
  for (unsigned k = t.first_testable_bucket(); k < 32; ++k) {
    const double want = 0.3 + reference_radius(std::ldexp(1.0, static_cast<int>(k)), 2.0, 64, a);
    const double got = test::to_double(t.threshold(std::uint32_t{1} << k, Value{}));
    CHECK(got >= want);  // conservative: never below the boundary
    if constexpr (bdd::is_fixed_v<Value>) {
      CHECK(got - want <= std::ldexp(1.0, -16) + 1e-12);  // at most one ulp above
    } else {
      CHECK((got - want) / want <= 1e-6);
    }
    CHECK(got <= previous);  // r decreases with T
    previous = got;
    // every T in the bucket uses the bucket's lower end
    CHECK(t.threshold((std::uint32_t{1} << k) | ((std::uint32_t{1} << k) - 1), Value{}) ==
          t.threshold(std::uint32_t{1} << k, Value{}));
  }
  CHECK(t.radius_at_bucket(31) < 0.01);
  if constexpr (bdd::is_fixed_v<Value>) {
    // large sigma: the small buckets' thresholds do not fit Q16.16 and never alarm
    o.sigma = 3000.0;
    REQUIRE(t.configure(0.3, 33, o) == status::ok);
    CHECK(t.first_testable_bucket() > 0);
    CHECK(t.threshold(1, Value{}).is_nan());
  }
}

TEST_CASE("sequential threshold: bad options are refused and change nothing") {
  const double q[2][2] = {{1, 2}, {3, 4}};
  using D = bdd::detector<2, 2, double, bdd::sequential_threshold<double>>;
  bdd::sequential_options bad;
  for (auto mutate :
       {+[](bdd::sequential_options& o) { o.alpha = 0.0; }, +[](bdd::sequential_options& o) { o.alpha = 1.0; },
        +[](bdd::sequential_options& o) { o.sigma = -1.0; }, +[](bdd::sequential_options& o) { o.sigma = NAN; },
        +[](bdd::sequential_options& o) { o.rho_samples = 0.0; }}) {
    bad = {};
    mutate(bad);
    CHECK(D::from_double(q, 0.5, 0.1, 0, bad).configuration() == status::bad_threshold_options);
  }
  D d = D::from_double(q, 0.5, 0.1);
  REQUIRE(d.configuration() == status::ok);
  REQUIRE(d.update(0, 0, 1.0, 1) == status::ok);
  bad = {};
  bad.alpha = 2.0;
  CHECK(d.configure_from_double(q, 0.5, 0.1, 0, bad) == status::bad_threshold_options);
  CHECK(d.samples() == 1);
  CHECK(d.configuration() == status::ok);
}

TEST_CASE_TEMPLATE("sequential mode: the O(1) latch equals a full check after every sample", Value, float, double,
                   q16_16) {
  int raised = 0, quiet = 0;
  for (std::uint64_t seed = 300; seed < 340; ++seed) {
    test::rng g(seed);
    const Value q[3][2] = {};
    bdd::sequential_options o;
    o.alpha = 0.05;
    o.sigma = 1.0;
    const std::uint64_t warm_up[] = {0, 1, 9, 200};
    const std::uint64_t min_samples = warm_up[seed % 4];
    bdd::detector<3, 2, Value, bdd::sequential_threshold<Value>> d(q, Value(0.0), test::from_double<Value>(0.2),
                                                                   min_samples, o);
    REQUIRE(d.configuration() == status::ok);
    double drift[6];
    const double span = seed % 2 == 0 ? 0.3 : 0.9;  // half the streams can hardly alarm
    for (double& m : drift) m = g.uniform(-span, span);
    bool expected = false;
    for (std::uint64_t t = 1; t <= 4000; ++t) {
      const std::size_t i = g.below(6);
      const double r = -(drift[i] + g.uniform(-1.0, 1.0));  // d = -r: mean drift, bounded noise
      REQUIRE(d.update(i / 2, i % 2, test::from_double<Value>(r), 0) == status::ok);
      const auto now = d.check();
      const bool first = !expected && t >= min_samples && now.breach;
      expected = expected || (t >= min_samples && now.breach);
      REQUIRE(d.breached() == expected);
      if (first) {
        CHECK(d.alarm().sample == t);
        CHECK(d.alarm().x == now.x);
        CHECK(d.alarm().u == now.u);
        CHECK(d.alarm().threshold == now.threshold);
        CHECK(d.alarm().statistic == now.statistic);
        CHECK(test::to_double(d.alarm().statistic) > test::to_double(d.alarm().threshold) - 1e-4);
      }
    }
    (expected ? raised : quiet) += 1;
  }
  CHECK(raised >= 5);
  CHECK(quiet >= 5);
}

namespace {
// n streams of `length` samples on a 2x2 detector (Q = 0, gamma = 0, so d = -r), every cell's mean at
// +-mean, noise uniform in [-sigma, sigma] (sub-Gaussian with scale sigma). Returns how many streams
// ever alarmed, checking after every sample.
template <typename Value>
int streams_alarming(double mean, double xi, double sigma, double alpha, int n, int length, std::uint64_t seed) {
  int alarms = 0;
  test::rng g(seed);
  for (int s = 0; s < n; ++s) {
    const Value q[2][2] = {};
    bdd::sequential_options o;
    o.alpha = alpha;
    o.sigma = sigma;
    bdd::detector<2, 2, Value, bdd::sequential_threshold<Value>> d(q, Value(0.0), test::from_double<Value>(xi), 0, o);
    for (int t = 0; t < length && !d.breached(); ++t) {
      const std::size_t i = g.below(4);
      const double m = i % 2 == 0 ? mean : -mean;
      REQUIRE(d.update(i / 2, i % 2, test::from_double<Value>(-(m + g.uniform(-sigma, sigma))), 0) == status::ok);
    }
    alarms += d.breached() ? 1 : 0;
  }
  return alarms;
}
}  // namespace

TEST_CASE_TEMPLATE("sequential mode: false alarms stay below alpha when |mean| = xi - and a shift is detected", Value,
                   double, q16_16) {
  // 400 streams of 20,000 samples, alpha = 0.1: the rate must be <= alpha; allowing 3 binomial
  // standard deviations (sqrt(0.1 * 0.9 / 400) = 0.015) the count must be <= 58. The boundary is
  // conservative (bucketing, union bound), so the observed rate is far lower.
  const int false_alarms = streams_alarming<Value>(0.2, 0.2, 1.0, 0.1, 400, 20000, 77);
  MESSAGE("false alarms at |mean| = xi: " << false_alarms << " of 400 (alpha = 0.1)");
  CHECK(false_alarms <= 58);
  // A mean 0.15 beyond the bound (0.15 sigma) is detected within 20,000 samples in at least 95% of
  // streams (sampling a cell 5000 times, the radius is about 0.07 there).
  const int detections = streams_alarming<Value>(0.35, 0.2, 1.0, 0.1, 200, 20000, 78);
  MESSAGE("detections at |mean| = xi + 0.15: " << detections << " of 200");
  CHECK(detections >= 190);
}

TEST_CASE_TEMPLATE("sequential mode: the warm-up's end finds a cell over its threshold since before min_samples", Value,
                   float, double, q16_16) {
  // Q-hat = 0, gamma = 0: d = -r. Cell (0,0) is driven far over its threshold in the first 20
  // samples, then never visited again; only clean samples of cell (1,1) follow. The latch starts at
  // min_samples = 100: the alarm must come exactly there, naming (0,0).
  const Value q[2][2] = {};
  bdd::sequential_options o;
  o.sigma = 1.0;
  bdd::detector<2, 2, Value, bdd::sequential_threshold<Value>> d(q, Value(0), test::from_double<Value>(0.1), 100, o);
  REQUIRE(d.configuration() == status::ok);
  for (int k = 0; k < 20; ++k) REQUIRE(d.update(0, 0, test::from_double<Value>(-5.0), 0) == status::ok);
  REQUIRE(d.check().breach);  // over its threshold already ...
  for (int k = 20; k < 99; ++k) REQUIRE(d.update(1, 1, Value(0), 0) == status::ok);
  CHECK_FALSE(d.breached());  // ... but the latch waits for t_c = 100
  REQUIRE(d.update(1, 1, Value(0), 0) == status::ok);
  CHECK(d.breached());
  CHECK(d.alarm().sample == 100);
  CHECK(d.alarm().x == 0);
  CHECK(d.alarm().u == 0);
  CHECK(d.alarm().sign == 1);
  CHECK(test::to_double(d.alarm().statistic) == 5.0);
  CHECK(d.alarm().threshold == d.threshold_policy().threshold(20, Value{}));
}

TEST_CASE_TEMPLATE("paper mode: the warm-up's end finds a kept cell over xi since before min_samples", Value, float,
                   double, q16_16) {
  const Value q[2][2] = {};
  bdd::detector<2, 2, Value> d(q, Value(0), test::from_double<Value>(0.1), 100);
  for (int k = 0; k < 20; ++k) REQUIRE(d.update(0, 0, test::from_double<Value>(-1.0), 0) == status::ok);
  for (int k = 20; k < 99; ++k) REQUIRE(d.update(1, 1, Value(0), 0) == status::ok);
  CHECK_FALSE(d.breached());
  REQUIRE(d.update(1, 1, Value(0), 0) == status::ok);  // t_c = 100: 8 * 20 > 100, (0,0) is kept
  CHECK(d.breached());
  CHECK(d.alarm().sample == 100);
  CHECK(d.alarm().x == 0);
  CHECK(d.alarm().u == 0);
}

TEST_CASE("threshold: the ARMv6-M helpers equal the plain operations") {
  // highest_bit_without_clz and product_of_halves are what ARMv6-M runs instead of CLZ and a
  // 32x32->64-bit multiply; here they are checked against those on every power of two, its
  // neighbours and a random sweep.
  test::rng g(77);
  for (unsigned k = 0; k < 32; ++k) {
    const std::uint32_t p = std::uint32_t{1} << k;
    CHECK(bdd::detail::highest_bit_without_clz(p) == k);
    CHECK(bdd::detail::highest_bit_without_clz(p | (p - 1)) == k);
    if (k > 0) CHECK(bdd::detail::highest_bit_without_clz(p + 1) == (k == 31 ? 31u : k));
  }
  for (int n = 0; n < 100000; ++n) {
    const auto a = static_cast<std::uint32_t>(g.next()), b = static_cast<std::uint32_t>(g.next() >> (g.next() % 32));
    if (a != 0) REQUIRE(bdd::detail::highest_bit_without_clz(a) == 31u - static_cast<unsigned>(__builtin_clz(a)));
    REQUIRE(bdd::detail::product_of_halves(a, b) == static_cast<std::uint64_t>(a) * b);
  }
  for (const std::uint32_t a : {0u, 1u, 0xFFFFu, 0x10000u, 0xFFFFFFFFu, 0x80000000u}) {
    for (const std::uint32_t b : {0u, 1u, 0xFFFFu, 0x10000u, 0xFFFFFFFFu, 0x80000000u}) {
      CHECK(bdd::detail::product_of_halves(a, b) == static_cast<std::uint64_t>(a) * b);
    }
  }
}

TEST_CASE_TEMPLATE("sequential threshold: the table at a share of alpha against mixture_radius - up - and tight", Value,
                   float, double, q16_16) {
  // The options reach both branches of the growth term (T / rho finite, and not: rho = 1e-300) and
  // tables that stop early.
  for (const double rho : {64.0, 1e-300, 1e-310}) {  // 1e-310: T / rho overflows in every bucket
    for (const double sigma : {1e-3, 1.0, 30.0}) {
      bdd::sequential_options o;
      o.rho_samples = rho;
      o.sigma = sigma;
      bdd::sequential_threshold<Value> t;
      if (t.configure(0.25, 33, o) != status::ok) continue;
      for (const double share : {1.0, 1e-9}) {
        t.begin_epoch(share);
        for (unsigned k = t.first_testable_bucket(); k < 32; ++k) {
          const double got = test::to_double(t.threshold(1u << k, Value{}));
          const double want = 0.25 + t.radius_at_bucket(k);
          CHECK(got >= want);
          // and the radius at this share from the formula in long double, not from the table's terms
          const long double count = std::ldexp(1.0L, static_cast<int>(k)), rho_l = rho;
          const long double level =
              std::log1p(count / rho_l) - 2.0L * std::log(static_cast<long double>(o.alpha) * share / 33.0L);
          const long double exact = sigma * std::sqrt(count + rho_l) * std::sqrt(level) / count;
          CHECK(std::fabs(t.radius_at_bucket(k) - exact) <= 1e-12L * exact);
          CHECK(got - want <= (bdd::is_fixed_v<Value> ? std::ldexp(1.0, -16) : 1e-6 * want) + 1e-12);
        }
        if (t.first_testable_bucket() > 0) {  // the bucket below has none: Value cannot hold it
          const unsigned k = t.first_testable_bucket() - 1;
          CHECK(0.25 + t.radius_at_bucket(k) >
                test::to_double(bdd::numeric_traits<Value>::largest_threshold()) * 0.999);
        }
      }
    }
  }
}

TEST_CASE("paper threshold: kept() at the pruning boundary exactly - both products (a factor below and above 2^32)") {
  // Algorithm 1 keeps a cell iff 2SA * T > t_c: T == t_c / (2SA) is pruned. The factor fits 32 bits
  // for every shape a detector can hold in memory (the wide product of halves on ARMv6-M); above
  // 2^32 (a compile-time shape of more than 2^31 cells) the plain 64-bit product decides.
  using paper = bdd::paper_threshold<double>;
  for (const std::uint64_t factor : {std::uint64_t{2}, std::uint64_t{66}, std::uint64_t{0xFFFFFFFFu},
                                     std::uint64_t{0x100000000u}, std::uint64_t{0x1FFFFFFFEu}}) {
    for (const std::uint32_t visits : {1u, 7u, 0x7FFFFFFFu}) {
      CAPTURE(factor);
      CAPTURE(visits);
      const std::uint64_t boundary = factor * visits;  // t_c at which the cell is exactly on it
      CHECK_FALSE(paper::kept(visits, boundary, factor));
      CHECK(paper::kept(visits, boundary - 1, factor));
      CHECK_FALSE(paper::kept(visits, boundary + 1, factor));
    }
  }
}

// The warm-up's end keeps a cell by one comparison with kept_above(t_c, p): it must be kept()'s
// exact integer test, at the boundary itself (T = t_c / p, pruned) and one visit on either side.
TEST_CASE("paper threshold: kept_above gives kept()'s decision at the pruning boundary exactly") {
  using paper = bdd::paper_threshold<bdd::q16_16>;
  using sequential = bdd::sequential_threshold<bdd::q16_16>;
  for (const std::uint64_t p : {std::uint64_t{2}, std::uint64_t{6}, std::uint64_t{66}, std::uint64_t{256},
                                std::uint64_t{8192}, std::uint64_t{1} << 25}) {
    for (const std::uint64_t boundary : {std::uint64_t{0}, std::uint64_t{1}, std::uint64_t{7}, std::uint64_t{1000},
                                         (std::uint64_t{1} << 30) - 1, (std::uint64_t{1} << 31) - 3}) {
      for (const std::uint64_t off : {std::uint64_t{0}, std::uint64_t{1}, p - 1}) {
        const std::uint64_t t_c = boundary * p + off;
        CAPTURE(p);
        CAPTURE(t_c);
        const std::uint32_t above = paper::kept_above(t_c, p);
        CHECK(above == boundary);
        for (const std::uint64_t t :
             {boundary == 0 ? std::uint64_t{0} : boundary - 1, boundary, boundary + 1, boundary + 2}) {
          const auto visits = static_cast<std::uint32_t>(t);
          CHECK(paper::kept(visits, t_c, p) == (visits > above));
          CHECK(sequential::kept(visits, t_c, p) == (visits > sequential::kept_above(t_c, p)));
        }
      }
    }
  }
}
