// SPDX-License-Identifier: MIT
// tests/window_table.cpp -- the epoch detector's window tables (detail/window_table_steps.hpp):
// the division-free log and square root against long double, and every window's threshold against
// xi plus the exact radius in long double, for windows 1 to 2^64, options that reach both growth
// branches, tables that stop early and tables cut at a window's top bucket.
#include <doctest/doctest.h>

#include <algorithm>
#include <bdd/detail/window_table_steps.hpp>
#include <bdd/threshold.hpp>
#include <cmath>
#include <cstdint>

#include "support.hpp"

using bdd::q16_16;
using bdd::status;
using bdd::detail::division_free_log;
using bdd::detail::division_free_sqrt;

namespace {

// A division-free function's steps run to the end, counted against its bound.
template <typename Steps>
double run(double x) {
  Steps f(x);
  int steps = 0;
  while (!f.done()) {
    f.step();
    ++steps;
  }
  REQUIRE(steps == Steps::steps);
  return f.result();
}
double run_log(double x) { return run<division_free_log>(x); }
double run_sqrt(double v) { return run<division_free_sqrt>(v); }

// xi + r(2^k) at window n in long double, from the formula (threshold.hpp), not from the terms.
long double exact_threshold(double xi, const bdd::sequential_options& o, std::size_t cells, double n, unsigned k) {
  const long double count = std::ldexp(1.0L, static_cast<int>(k)), rho = o.rho_samples;
  const long double level = std::log1p(count / rho) + 2.0L * (std::log(static_cast<long double>(n) * (n + 1.0L)) +
                                                              std::log(static_cast<long double>(cells)) -
                                                              std::log(static_cast<long double>(o.alpha)));
  return xi + o.sigma * std::sqrt(count + rho) * std::sqrt(level) / count;
}

}  // namespace

TEST_CASE("window table: the log's constants are the nearest doubles to their definitions") {
  for (int i = 0; i < 16; ++i) {
    CAPTURE(i);
    const long double r = 32.0L / (33 + 2 * i);
    CHECK(division_free_log::reciprocal[i] == static_cast<double>(r));
    CHECK(division_free_log::log_of_centre[i] ==
          static_cast<double>(-std::log(static_cast<long double>(division_free_log::reciprocal[i]))));
  }
  for (int j = 1; j <= division_free_log::terms; ++j) {
    CHECK(division_free_log::coefficient[j] == static_cast<double>((j % 2 == 1 ? 1.0L : -1.0L) / j));
  }
}

TEST_CASE("window table: the division-free log within 2 ulp of log x for x from 2 to 2^128") {
  test::rng g(7);
  double worst = 0;
  const auto measure = [&](double x) {
    const long double want = std::log(static_cast<long double>(x));
    const double ulp = std::nextafter(static_cast<double>(want), 1e300) - static_cast<double>(want);
    worst = std::max(worst, static_cast<double>(std::fabs(run_log(x) - want) / ulp));
  };
  for (int i = 0; i < 200000; ++i) measure(std::exp(g.uniform(std::log(2.0), 128 * std::log(2.0))));
  for (int e = 1; e <= 128; ++e) {  // the ends of every sixteenth, in every binade
    for (int i = 0; i <= 16; ++i) {
      const double edge = std::ldexp(1.0 + i / 16.0, e);
      measure(edge);
      measure(std::nextafter(edge, 0.0));
      measure(std::nextafter(edge, 1e300));
    }
  }
  for (double n = 1; n < 5000; ++n) measure(n * (n + 1.0));  // the windows' own arguments
  MESSAGE("division-free log: largest error ", worst, " ulp");
  CHECK(worst <= 2.0);
}

TEST_CASE("window table: the division-free square root within 3 ulp from 1 to 10^6 - its first guess within 3.5%") {
  test::rng g(8);
  double worst = 0;
  const auto measure = [&](double v) {
    const double want = std::sqrt(v);
    worst = std::max(worst, std::fabs(run_sqrt(v) - want) / (std::nextafter(want, 1e308) - want));
  };
  for (int i = 0; i < 300000; ++i) measure(std::exp(g.uniform(0.0, std::log(1e6))));
  for (int e = 0; e < 20; ++e) {  // powers of two and their neighbours: the first guess's worst places
    const double p = std::ldexp(1.0, e);
    measure(p);
    measure(std::nextafter(p, 0.0));
    measure(std::nextafter(p, 1e300));
    measure(p * 1.5);
  }
  MESSAGE("division-free sqrt: largest error ", worst, " ulp");
  CHECK(worst <= 3.0);
  // The first guess, within 3.5% of 1/sqrt(v): its error repeats every two binades, so [1, 4) holds them all.
  double worst_guess = 0;
  for (double v = 1.0; v < 4.0; v += 1.0 / 4096) {
    const double guess = bdd::detail::double_of(0x5FE6EB50C7B537A9ull - (bdd::detail::bits_of(v) >> 1));
    worst_guess = std::max(worst_guess, std::fabs(guess * std::sqrt(v) - 1.0));
  }
  MESSAGE("first guess of 1/sqrt: largest relative error ", worst_guess);
  CHECK(worst_guess < 0.035);
}

TEST_CASE_TEMPLATE("window table: never below xi plus the exact radius - windows 1 to 2^64 - and tight", Value, float,
                   double, q16_16) {
  using job_type = bdd::detail::window_table_steps<Value>;
  const double slack_of_value = bdd::is_fixed_v<Value> ? std::ldexp(1.0, -16) : 0.0;
  const double relative_slack = std::is_same_v<Value, float> ? 0x1p-23 : 0x1p-38;
  int tables = 0;
  for (const double rho : {64.0, 1e-300, 1e-310}) {  // 1e-310: T / rho overflows in every bucket
    for (const double sigma : {1e-3, 1.0, 30.0}) {
      for (const double alpha : {0.05, 1e-6}) {
        for (const std::size_t cells : {std::size_t{1}, std::size_t{33}, std::size_t{4096}}) {
          bdd::sequential_options o;
          o.rho_samples = rho;
          o.sigma = sigma;
          o.alpha = alpha;
          bdd::sequential_threshold<Value> configured;
          if (configured.configure(0.25, cells, o) != status::ok) continue;
          for (const double n : {1.0, 2.0, 3.0, 17.0, 1000.0, 0x1p20, 0x1p40, 0x1p53 + 2.0, 0x1p64}) {
            for (const unsigned top : {31u, 12u, 3u, 0u}) {
              CAPTURE(rho);
              CAPTURE(sigma);
              CAPTURE(alpha);
              CAPTURE(cells);
              CAPTURE(n);
              CAPTURE(top);
              bdd::sequential_threshold<Value> t = configured;
              const unsigned steps = test::window_table(t, n, top);
              CHECK(steps <= job_type::max_steps(top));
              ++tables;
              const unsigned first = t.first_testable_bucket();
              if (first > top) continue;  // no threshold at all (a configuration epoch mode refuses)
              if (first == 0) CHECK(steps == job_type::max_steps(top));  // the bound is not loose
              for (unsigned k = first; k <= top; ++k) {
                CAPTURE(k);
                const long double got = test::to_double(t.threshold(1u << k, Value{}));
                const long double want = exact_threshold(0.25, o, cells, n, k);
                REQUIRE(got >= want);
                CHECK(got - want <= want * relative_slack + slack_of_value);
              }
              if (first > 0) {  // the table stops only where Value cannot hold a threshold
                const long double below = exact_threshold(0.25, o, cells, n, first - 1);
                CHECK(below > 0.999L * test::to_double(bdd::numeric_traits<Value>::largest_threshold()));
              }
              for (unsigned k = top + 1; k < 32; ++k) {  // unreachable: the top's threshold, an upper bound
                CHECK(test::same_bits(t.threshold(1u << k, Value{}), t.threshold(1u << top, Value{})));
              }
              // log_share_ is the window's: radius_at_bucket gives the exact radius at its level
              const long double exact_radius = exact_threshold(0.25, o, cells, n, top) - 0.25L;
              CHECK(std::fabs(t.radius_at_bucket(top) - exact_radius) <= 1e-12L * exact_radius);
            }
          }
        }
      }
    }
  }
  CHECK(tables > 1000);
}

TEST_CASE_TEMPLATE("window table: a bucket computed alone gives the full table's bits - configure's check", Value,
                   float, double, q16_16) {
  // configure's check of the last window computes one bucket with its terms in place (no terms
  // object: it runs before anything is written); it must be the table's very threshold.
  using job_type = bdd::detail::window_table_steps<Value>;
  for (const double sigma : {1e-3, 1.0, 30.0, 3000.0}) {
    bdd::sequential_options o;
    o.sigma = sigma;
    bdd::sequential_threshold<Value> configured;
    if (configured.configure(0.1, 33, o) != status::ok) continue;
    for (const double n : {1.0, 5.0, 0x1p64}) {
      for (const unsigned top : {31u, 10u, 1u}) {
        CAPTURE(sigma);
        CAPTURE(n);
        CAPTURE(top);
        bdd::sequential_threshold<Value> full = configured, alone = configured;
        test::window_table(full, n, top);
        job_type::build_bucket(alone, n, top);
        CHECK((alone.first_testable_bucket() == top) == (full.first_testable_bucket() <= top));
        CHECK(test::same_bits(alone.threshold(1u << top, Value{}), full.threshold(1u << top, Value{})));
      }
    }
  }
}
