// SPDX-License-Identifier: MIT
// tests/detector.cpp -- bdd::detector: Algorithm 1 worked by hand, the pruning boundary and the
// threshold exactly, agreement with a plain double reference, the latched-alarm equivalence,
// bad input, counter and accumulator limits, and float accuracy over 10^8 samples.
#include <doctest/doctest.h>

#include <bdd/detector.hpp>
#include <bdd/epoch_detector.hpp>
#include <bdd/snapshot.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <new>
#include <vector>

#include "support.hpp"

using bdd::q16_16;
using bdd::status;
using access = bdd::detail::detector_test_access;

// Plain objects: a consistent check() from another context copies one under a critical section (README).
static_assert(std::is_trivially_copyable_v<bdd::detector<11, 3, q16_16>>);
static_assert(std::is_trivially_copyable_v<bdd::detector<11, 3, float, bdd::sequential_threshold<float>>>);
static_assert(std::is_trivially_copyable_v<bdd::epoch_detector<11, 3, double>>);

namespace {

template <typename Value>
Value v(double x) {
  return test::from_double<Value>(x);
}

// The next representable value above x (x >= 0).
template <typename Value>
Value next_up(Value x) {
  if constexpr (bdd::is_fixed_v<Value>) {
    return Value::from_raw(static_cast<typename Value::storage_type>(x.raw() + 1));
  } else {
    return std::nextafter(x, std::numeric_limits<Value>::infinity());
  }
}

// Everything an update could change, to prove that a refused one changed nothing.
template <typename Detector>
struct snapshot {
  std::uint64_t samples;
  std::vector<std::uint32_t> visits;
  std::vector<double> sums;
  bool breached;
  std::uint64_t alarm_sample;
  explicit snapshot(const Detector& d) : samples(d.samples()), breached(d.breached()), alarm_sample(d.alarm().sample) {
    for (std::size_t x = 0; x < Detector::states; ++x) {
      for (std::size_t u = 0; u < Detector::actions; ++u) {
        visits.push_back(d.visits(x, u));
        sums.push_back(d.sum_as_double(x, u));
      }
    }
  }
  bool operator==(const snapshot& o) const {
    return samples == o.samples && visits == o.visits && sums == o.sums && breached == o.breached &&
           alarm_sample == o.alarm_sample;
  }
};

}  // namespace

TEST_CASE_TEMPLATE("detector: a 2x2 example worked by hand", Value, float, double, q16_16) {
  // Q-hat = [[1, 2], [3, 0.5]], gamma = 0.5: V-hat = [2, 3], gamma*V-hat = [1, 1.5];
  // epsilon_bar = 0.25: xi = 0.375. Every number is a short binary fraction: exact in all types.
  const Value q[2][2] = {{v<Value>(1.0), v<Value>(2.0)}, {v<Value>(3.0), v<Value>(0.5)}};
  bdd::detector<2, 2, Value> d(q, v<Value>(0.5), v<Value>(0.25));
  REQUIRE(d.configuration() == status::ok);
  CHECK(test::to_double(d.bound()) == 0.375);
  CHECK(test::to_double(d.discounted_value(0)) == 1.0);
  CHECK(test::to_double(d.discounted_value(1)) == 1.5);

  CHECK(d.update(0, 0, v<Value>(0.5), 1) == status::ok);    // d = 1 - 0.5 - 1.5 = -1
  CHECK(d.update(0, 0, v<Value>(0.0), 0) == status::ok);    // d = 1 - 0 - 1 = 0
  CHECK(d.update(1, 1, v<Value>(-0.75), 0) == status::ok);  // d = 0.5 + 0.75 - 1 = 0.25
  CHECK(d.samples() == 3);
  CHECK(d.visits(0, 0) == 2);
  CHECK(d.visits(1, 1) == 1);
  CHECK(d.sum_as_double(0, 0) == -1.0);
  CHECK(test::to_double(d.mean(0, 0)) == -0.5);
  CHECK(test::to_double(d.mean(1, 1)) == 0.25);
  CHECK(bdd::numeric_traits<Value>::is_nan(d.mean(0, 1)));  // never visited

  // t_c = 3, 2*N*M = 8: kept iff 8*T > 3, so both visited cells are kept.
  const auto verdict = d.check();
  CHECK(verdict.cells_kept == 2);
  CHECK(verdict.samples == 3);
  CHECK(verdict.x == 0);
  CHECK(verdict.u == 0);
  CHECK(verdict.sign == -1);
  CHECK(test::to_double(verdict.statistic) == 0.5);
  CHECK(verdict.breach);  // 0.5 > 0.375
  CHECK(test::to_double(verdict.bound) == 0.375);
}

TEST_CASE_TEMPLATE("detector: the pruning boundary T = t_c / (2NM) is pruned - one more visit keeps it", Value, float,
                   double, q16_16) {
  // Q-hat = 0 and gamma = 0 make d = -r; xi = epsilon_bar = 0.25.
  const Value q[2][2] = {};
  bdd::detector<2, 2, Value> d(q, v<Value>(0.0), v<Value>(0.25));
  for (int k = 0; k < 14; ++k) REQUIRE(d.update(1, 1, v<Value>(0.0), 0) == status::ok);
  for (int k = 0; k < 2; ++k) REQUIRE(d.update(0, 0, v<Value>(-1.0), 0) == status::ok);
  // t_c = 16, so the boundary is 16 / 8 = 2 = T(0,0): pruned, although its mean 1 > xi.
  CHECK(d.samples() == 16);
  CHECK(d.pruned(0, 0));
  CHECK_FALSE(d.pruned(1, 1));
  auto at_boundary = d.check();
  CHECK(at_boundary.cells_kept == 1);
  CHECK_FALSE(at_boundary.breach);
  CHECK(at_boundary.x == 1);
  CHECK(at_boundary.u == 1);
  CHECK(at_boundary.sign == 0);

  SUBCASE("one more visit of the cell keeps it: 8*3 > 17") {
    REQUIRE(d.update(0, 0, v<Value>(-1.0), 1) == status::ok);
    CHECK_FALSE(d.pruned(0, 0));
    const auto kept = d.check();
    CHECK(kept.cells_kept == 2);
    CHECK(kept.breach);
    CHECK(kept.x == 0);
    CHECK(kept.u == 0);
    CHECK(kept.sign == 1);
    CHECK(test::to_double(kept.statistic) == 1.0);
  }
  SUBCASE("a visit elsewhere keeps it pruned: 8*2 <= 17") {
    REQUIRE(d.update(1, 1, v<Value>(0.0), 1) == status::ok);
    CHECK(d.pruned(0, 0));
    CHECK_FALSE(d.check().breach);
  }
}

TEST_CASE_TEMPLATE("detector: the threshold is strict: |mean| == xi is no breach - one ulp more is", Value, float,
                   double, q16_16) {
  const Value q[1][1] = {};
  bdd::detector<1, 1, Value> at(q, v<Value>(0.0), v<Value>(0.25));
  REQUIRE(at.update(0, 0, v<Value>(-0.25), 0) == status::ok);  // d = 0.25 = xi
  CHECK_FALSE(at.check().breach);
  CHECK_FALSE(at.breached());

  bdd::detector<1, 1, Value> above(q, v<Value>(0.0), v<Value>(0.25));
  REQUIRE(above.update(0, 0, -next_up(v<Value>(0.25)), 0) == status::ok);
  CHECK(above.check().breach);
  CHECK(above.breached());

  // The same below zero: |mean| of a negative mean (d = -xi and one ulp beyond)
  bdd::detector<1, 1, Value> negative_at(q, v<Value>(0.0), v<Value>(0.25));
  REQUIRE(negative_at.update(0, 0, v<Value>(0.25), 0) == status::ok);  // d = -0.25
  CHECK_FALSE(negative_at.check().breach);
  bdd::detector<1, 1, Value> negative_above(q, v<Value>(0.0), v<Value>(0.25));
  REQUIRE(negative_above.update(0, 0, next_up(v<Value>(0.25)), 0) == status::ok);
  CHECK(negative_above.check().breach);
  CHECK(negative_above.breached());
  CHECK(negative_above.check().sign == -1);

  // The same with a mean over many samples: 1000 * xi summed is exactly at the bound.
  bdd::detector<1, 1, Value> many(q, v<Value>(0.0), v<Value>(0.25));
  for (int k = 0; k < 1000; ++k) REQUIRE(many.update(0, 0, v<Value>(-0.25), 0) == status::ok);
  CHECK_FALSE(many.check().breach);
  REQUIRE(many.update(0, 0, v<Value>(-0.5), 0) == status::ok);
  CHECK(many.check().breach);
}

TEST_CASE("detector: no kept cell gives an empty verdict") {
  const double q[3][2] = {{1, 2}, {3, 4}, {5, 6}};
  auto d = bdd::detector<3, 2, double>::from_double(q, 0.5, 0.1);
  const auto empty = d.check();
  CHECK_FALSE(empty.breach);
  CHECK(empty.cells_kept == 0);
  CHECK(empty.x == bdd::no_cell);
  CHECK(empty.u == bdd::no_cell);
  CHECK(empty.sign == 0);
  CHECK(empty.statistic == 0.0);
  CHECK(empty.samples == 0);
}

namespace {

// A random stream with skewed visits (some cells rare enough to be pruned) and per-cell drifts.
struct stream_maker {
  static constexpr std::size_t n = 5, m = 3;
  double q[n][m];
  double weight[n * m];
  double drift[n * m];
  test::rng g;
  explicit stream_maker(std::uint64_t seed) : g(seed) {
    for (std::size_t x = 0; x < n; ++x) {
      for (std::size_t u = 0; u < m; ++u) q[x][u] = g.uniform(0.0, 10.0);
    }
    for (std::size_t i = 0; i < n * m; ++i) {
      weight[i] = g.uniform() < 0.3 ? 0.05 : 1.0;
      drift[i] = g.uniform(-0.8, 0.8);
    }
  }
  struct transition {
    std::size_t x, u, xn;
    double r;
  };
  transition next() {
    double total = 0;
    for (double w : weight) total += w;
    double pick = g.uniform(0.0, total);
    std::size_t i = 0;
    while (i + 1 < n * m && pick >= weight[i]) pick -= weight[i++];
    const std::size_t xn = g.below(n);
    // reward chosen so that d = q - r - gamma*V(xn) has mean drift[i] plus noise
    double vmax = q[xn][0];
    for (std::size_t u = 1; u < m; ++u) vmax = std::max(vmax, q[xn][u]);
    const double r = q[i / m][i % m] - 0.4 * vmax - drift[i] + g.uniform(-2.0, 2.0);
    return {i / m, i % m, xn, r};
  }
};

template <typename Value>
double mean_tolerance() {
  if constexpr (std::is_same_v<Value, double>) return 1e-9;
  if constexpr (std::is_same_v<Value, float>) return 2e-5;
  // q16_16 from double: Q-hat, gamma*V-hat and r each round by <= 2^-17, the mean once more.
  return 4.0 * std::ldexp(1.0, -17) + 1e-12;
}

}  // namespace

TEST_CASE_TEMPLATE("detector: agrees with a plain double reference on random streams", Value, float, double, q16_16) {
  const double tol = mean_tolerance<Value>();
  int decided = 0, breaches = 0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    stream_maker s(seed);
    const double gamma = 0.4, eps = 0.3 + 0.02 * static_cast<double>(seed % 10);
    auto d = bdd::detector<stream_maker::n, stream_maker::m, Value>::from_double(s.q, gamma, eps);
    REQUIRE(d.configuration() == status::ok);
    test::reference_detector ref(stream_maker::n, stream_maker::m, &s.q[0][0], gamma, eps);
    const double bound_error = std::fabs(test::to_double(d.bound()) - ref.bound());
    CHECK(bound_error <= std::ldexp(1.0, -17));
    for (int k = 1; k <= 3000; ++k) {
      const auto t = s.next();
      REQUIRE(d.update(t.x, t.u, v<Value>(t.r), t.xn) == status::ok);
      ref.update(t.x, t.u, t.r, t.xn);
      if (k % 250 != 0) continue;
      const auto got = d.check();
      const auto want = ref.check();
      REQUIRE(got.samples == ref.samples);
      REQUIRE(got.cells_kept == want.kept);  // pruning is integer logic: identical in every type
      for (std::size_t i = 0; i < stream_maker::n * stream_maker::m; ++i) {
        if (ref.t[i] == 0) continue;
        REQUIRE(std::fabs(test::to_double(d.mean(i / stream_maker::m, i % stream_maker::m)) - ref.mean(i)) <= tol);
      }
      if (want.cell == bdd::no_cell) continue;
      CHECK(std::fabs(test::to_double(got.statistic) - want.max_abs_mean) <= tol);
      if (want.max_abs_mean - want.second > 2 * tol) CHECK(got.x * stream_maker::m + got.u == want.cell);
      if (std::fabs(want.max_abs_mean - ref.bound()) > tol + bound_error) {
        ++decided;
        breaches += want.breach ? 1 : 0;
        CHECK(got.breach == want.breach);
      }
    }
  }
  // The comparison must have seen both outcomes, or it proved nothing about the threshold.
  CHECK(decided > 200);
  CHECK(breaches > 20);
  CHECK(breaches < decided - 20);
}

TEST_CASE_TEMPLATE("detector: the latched alarm equals check() after every sample - latched", Value, float, double,
                   q16_16) {
  int raised = 0, quiet = 0, at_warm_up_end = 0;
  for (std::uint64_t seed = 100; seed < 160; ++seed) {
    stream_maker s(seed);
    const std::uint64_t warm_up[] = {0, 1, 7, 60, 400};
    const std::uint64_t min_samples = warm_up[seed % 5];
    // A bound near the largest drift, so alarms come at very different times, or never.
    const double eps = 0.4 + 0.2 * static_cast<double>(seed % 7);
    auto d = bdd::detector<stream_maker::n, stream_maker::m, Value>::from_double(s.q, 0.4, eps, min_samples);
    bool expected = false;
    bdd::alarm_record<Value> first_record{};
    for (std::uint64_t t = 1; t <= 1500; ++t) {
      const auto tr = s.next();
      REQUIRE(d.update(tr.x, tr.u, v<Value>(tr.r), tr.xn) == status::ok);
      const auto now = d.check();
      const bool first = !expected && t >= min_samples && now.breach;
      expected = expected || (t >= min_samples && now.breach);
      REQUIRE(d.breached() == expected);
      if (first) {
        first_record = d.alarm();  // completed on demand if the warm-up's end is still comparing
        CHECK(first_record.sample == t);
        CHECK(first_record.x == now.x);
        CHECK(first_record.u == now.u);
        CHECK(first_record.sign == now.sign);
        CHECK(test::to_double(first_record.statistic) == test::to_double(now.statistic));
        CHECK(test::to_double(first_record.threshold) == test::to_double(now.threshold));
        at_warm_up_end += t == min_samples && min_samples > 1 ? 1 : 0;
      }
      if (expected) {  // the record, completed over the following samples, stays what it was
        const auto a = d.alarm();
        REQUIRE(a.sample == first_record.sample);
        REQUIRE(a.x == first_record.x);
        REQUIRE(a.u == first_record.u);
        REQUIRE(test::to_double(a.statistic) == test::to_double(first_record.statistic));
      }
    }
    (expected ? raised : quiet) += 1;
  }
  CHECK(raised >= 10);  // both outcomes occur, so the property was exercised
  CHECK(quiet >= 5);
  CHECK(at_warm_up_end >= 5);  // the warm-up's end raised some of them, beyond the table's size too
}

TEST_CASE_TEMPLATE("detector: the warm-up's end names check()'s cell - equal means go to the lower index", Value, float,
                   double, q16_16) {
  // Q-hat = 0, gamma = 0: d = -r; xi = 0.5. Three cells, min_samples = 12 > 3 cells: the cursor
  // evaluates cells before t_c = 12. Cells 2 and 1 reach mean 2 (cell 2 first), cell 0 stays at 0.
  const Value q[3][1] = {};
  bdd::detector<3, 1, Value> d(q, Value(0), v<Value>(0.5), 12);
  const std::size_t order[12] = {2, 0, 2, 0, 1, 0, 1, 0, 2, 1, 0, 0};
  for (std::size_t k = 0; k < 12; ++k) {
    const double r = order[k] == 0 ? 0.0 : -2.0;
    REQUIRE(d.update(order[k], 0, v<Value>(r), 0) == status::ok);
    CHECK(d.breached() == (k == 11));
  }
  const auto now = d.check();
  REQUIRE(now.breach);
  CHECK(now.x == 1);
  for (int more = 0; more < 6; ++more) {  // completing, then complete: cells 2 and 1 updated on the way
    const auto a = d.alarm();
    CHECK(a.sample == 12);
    CHECK(a.x == 1);
    CHECK(test::to_double(a.statistic) == 2.0);
    REQUIRE(d.update(static_cast<std::size_t>(2 - more % 2), 0, v<Value>(-9.0), 0) == status::ok);
  }
  CHECK(d.alarm().x == 1);
}

TEST_CASE_TEMPLATE("detector: a clean warm-up's end arms the latch - a later crossing is the updated cell's", Value,
                   float, double, q16_16) {
  // As above, all clean at t_c = 12; then cell 1 crosses at t_c = 14 and is recorded there.
  const Value q[3][1] = {};
  bdd::detector<3, 1, Value> d(q, Value(0), v<Value>(0.5), 12);
  for (std::size_t k = 0; k < 12; ++k) REQUIRE(d.update(k % 3, 0, v<Value>(0.0), 0) == status::ok);
  CHECK_FALSE(d.breached());
  REQUIRE(d.update(1, 0, v<Value>(-8.0), 0) == status::ok);  // mean 8/5 over 5 visits, kept: 30 > 13
  CHECK(d.breached());
  CHECK(d.alarm().sample == 13);
  CHECK(d.alarm().x == 1);
}

TEST_CASE_TEMPLATE("detector: every refused sample leaves the state as it was", Value, float, double, q16_16) {
  const double q[3][2] = {{1, 2}, {0.5, 0.25}, {2, 1}};
  auto d = bdd::detector<3, 2, Value>::from_double(q, 0.5, 0.01);
  for (int k = 0; k < 20; ++k)
    REQUIRE(d.update(static_cast<std::size_t>(k % 3), static_cast<std::size_t>(k % 2), v<Value>(0.3), 1) == status::ok);
  REQUIRE(d.breached());  // so that the alarm state is part of what must not change
  using traits = bdd::numeric_traits<Value>;
  const snapshot<decltype(d)> before(d);

  struct bad_case {
    std::size_t x, u, xn;
    Value r;
    status expected;
  };
  std::vector<bad_case> cases = {
      {3, 0, 0, v<Value>(1.0), status::bad_state},
      {static_cast<std::size_t>(-1), 0, 0, v<Value>(1.0), status::bad_state},
      {0, 2, 0, v<Value>(1.0), status::bad_action},
      {0, 0, 3, v<Value>(1.0), status::bad_next_state},
      {0, 0, 0, traits::nan(), status::reward_not_finite},
      {5, 7, 9, traits::nan(), status::bad_state},  // the first failed test is the one reported
  };
  if constexpr (bdd::is_fixed_v<Value>) {
    cases.push_back({0, 0, 0, Value::max(), status::reward_out_of_range});
    cases.push_back({0, 0, 0, Value::lowest(), status::reward_out_of_range});
    cases.push_back({0, 0, 0, Value(1e9), status::reward_out_of_range});  // saturated conversion
  } else {
    cases.push_back({0, 0, 0, std::numeric_limits<Value>::infinity(), status::reward_not_finite});
    cases.push_back({0, 0, 0, -std::numeric_limits<Value>::infinity(), status::reward_not_finite});
    cases.push_back({0, 0, 0, static_cast<Value>(0x1p64), status::reward_out_of_range});
    cases.push_back({0, 0, 0, static_cast<Value>(-0x1p64), status::reward_out_of_range});
  }
  for (const auto& c : cases) {
    CAPTURE(bdd::to_string(c.expected));
    const auto count_before = d.rejections(c.expected);
    CHECK(d.update(c.x, c.u, c.r, c.xn) == c.expected);
    CHECK(d.rejections(c.expected) == count_before + 1);
    CHECK(snapshot<decltype(d)>(d) == before);
  }
  CHECK(d.rejected() == cases.size());
  // the largest accepted reward is accepted
  if constexpr (bdd::is_fixed_v<Value>) {
    CHECK(d.update(0, 0, Value::from_raw(Value::raw_max - 1), 0) == status::ok);
  } else {
    CHECK(d.update(0, 0, std::nextafter(static_cast<Value>(0x1p64), Value(0)), 0) == status::ok);
  }
}

TEST_CASE_TEMPLATE("detector: a cell's counter stops at max_visits and says so", Value, float, double, q16_16) {
  using D = bdd::detector<2, 1, Value>;
  const Value q[2][1] = {{v<Value>(1.0)}, {v<Value>(2.0)}};
  D d(q, v<Value>(0.5), v<Value>(0.1));
  typename D::accumulator_type sum{};
  access::set_cell(d, 0, 0, sum, D::max_visits - 1);
  CHECK(d.samples() == D::max_visits - 1);
  CHECK(d.update(0, 0, v<Value>(0.0), 1) == status::ok);
  CHECK(d.visits(0, 0) == D::max_visits);
  const snapshot<D> full(d);
  CHECK(d.update(0, 0, v<Value>(0.0), 1) == status::count_saturated);
  CHECK(snapshot<D>(d) == full);
  CHECK(d.rejections(status::count_saturated) == 1);
  CHECK(d.update(1, 0, v<Value>(0.0), 1) == status::ok);  // other cells go on
  CHECK(d.samples() == static_cast<std::uint64_t>(D::max_visits) + 1);
}

// In paper mode's warm-up (the latch not armed) a sample below the cap skips its cell's cap test:
// it cannot be full while t_c < max_visits. At and past the boundary the full path tests it.
TEST_CASE_TEMPLATE("detector: in the warm-up the counter stops at max_visits too (tested from t_c = max_visits on)",
                   Value, float, double, q16_16) {
  using D = bdd::detector<2, 1, Value>;
  const Value q[2][1] = {{v<Value>(1.0)}, {v<Value>(2.0)}};
  D d(q, v<Value>(0.5), v<Value>(0.1), /*min_samples=*/D::max_samples());
  REQUIRE(d.configuration() == status::ok);
  typename D::accumulator_type sum{};
  access::set_cell(d, 0, 0, sum, D::max_visits - 2);      // t_c = max - 2 too
  CHECK(d.update(0, 0, v<Value>(0.0), 1) == status::ok);  // t_c = max - 1: below the boundary
  CHECK(d.visits(0, 0) == D::max_visits - 1);
  CHECK(d.update(0, 0, v<Value>(0.0), 1) == status::ok);  // t_c = max: the boundary, the full path
  CHECK(d.visits(0, 0) == D::max_visits);
  const snapshot<D> full(d);
  CHECK(d.update(0, 0, v<Value>(0.0), 1) == status::count_saturated);
  CHECK(snapshot<D>(d) == full);  // t_c counted and taken back
  CHECK(d.samples() == D::max_visits);
  CHECK(d.update(1, 0, v<Value>(0.0), 1) == status::ok);  // other cells go on, each tested
  CHECK(d.samples() == static_cast<std::uint64_t>(D::max_visits) + 1);
  CHECK(!d.breached());  // the latch still waits for min_samples
}

TEST_CASE("detector<q16_16>: the int64 sum at the extreme of its bit budget neither overflows nor wraps") {
  using D = bdd::detector<2, 1, q16_16>;
  constexpr std::int32_t big = q16_16::raw_max - 1;  // the largest accepted magnitude
  const q16_16 q[2][1] = {{q16_16::from_raw(-big)}, {q16_16::from_raw(big)}};
  D d(q, q16_16(1), q16_16(0.5));  // gamma = 1: gamma * V-hat(1) = big exactly
  REQUIRE(d.configuration() == status::ok);
  REQUIRE(d.discounted_value(1).raw() == big);
  // d = -big - big - big, the most negative deviation there is.
  const std::int64_t extreme = -3 * static_cast<std::int64_t>(big);
  auto sum = bdd::wide_accumulator<16>::from_raw(extreme * static_cast<std::int64_t>(D::max_visits - 1));
  access::set_cell(d, 0, 0, sum, D::max_visits - 1);
  CHECK(d.update(0, 0, q16_16::from_raw(big), 1) == status::ok);
  CHECK(d.visits(0, 0) == D::max_visits);
  const std::int64_t expected = extreme * static_cast<std::int64_t>(D::max_visits);
  CHECK(d.sum_as_double(0, 0) == std::ldexp(static_cast<double>(expected), -16));
  const auto verdict = d.check();  // |D| vs xi*T and the cross products run at their limits (UBSan watches)
  CHECK(verdict.breach);
  CHECK(verdict.sign == -1);
  CHECK(verdict.statistic == q16_16::max());  // |mean| = 3 * big saturates when reported
  CHECK(d.update(0, 0, q16_16::from_raw(big), 1) == status::count_saturated);
  static_assert(static_cast<test::u128>(D::max_visits) * 3u * static_cast<unsigned>(q16_16::raw_max) <=
                static_cast<test::u128>(std::numeric_limits<std::int64_t>::max()));
  static_assert(D::max_visits == 1431655766u);  // floor((2^63 - 1) / (3 * (2^31 - 1)))
}

TEST_CASE("detector: refusal counters saturate instead of wrapping") {
  const double q[1][1] = {{0}};
  auto d = bdd::detector<1, 1, double>::from_double(q, 0.5, 0.1);
  for (int k = 0; k < 3; ++k) CHECK(d.update(1, 0, 0.0, 0) == status::bad_state);
  CHECK(d.rejections(status::bad_state) == 3);
  CHECK(d.rejections(static_cast<status>(200)) == 0);
}

TEST_CASE_TEMPLATE("detector: configuration is validated before anything is written", Value, float, double, q16_16) {
  const double q[2][2] = {{1, 2}, {3, 4}};
  using D = bdd::detector<2, 2, Value>;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK(D::from_double(q, -0.1, 0.1).configuration() == status::bad_gamma);
  CHECK(D::from_double(q, 1.5, 0.1).configuration() == status::bad_gamma);
  CHECK(D::from_double(q, nan, 0.1).configuration() == status::bad_gamma);
  CHECK(D::from_double(q, 0.5, -0.1).configuration() == status::bad_epsilon_bar);
  CHECK(D::from_double(q, 0.5, nan).configuration() == status::bad_epsilon_bar);
  CHECK(D::from_double(q, 0.5, bdd::is_fixed_v<Value> ? 30000.0 : 0x1p64).configuration() == status::bad_epsilon_bar);
  const double bad_q[2][2] = {{1, nan}, {3, 4}};
  CHECK(D::from_double(bad_q, 0.5, 0.1).configuration() == status::bad_q_table);
  const double huge_q[2][2] = {{1, 2}, {bdd::is_fixed_v<Value> ? 40000.0 : 1e30, 4}};
  CHECK(D::from_double(huge_q, 0.5, 0.1).configuration() == status::bad_q_table);
  CHECK(D::from_double(q, 1.0, 0.0).configuration() == status::ok);  // the closed ends are accepted

  // Value arithmetic path
  const Value vq[2][2] = {{v<Value>(1), v<Value>(2)}, {v<Value>(3), v<Value>(4)}};
  CHECK(D(vq, v<Value>(-0.5), v<Value>(0.1)).configuration() == status::bad_gamma);
  CHECK(D(vq, v<Value>(0.5), v<Value>(-0.1)).configuration() == status::bad_epsilon_bar);
  Value bad_vq[2][2] = {{v<Value>(1), v<Value>(2)}, {v<Value>(3), bdd::numeric_traits<Value>::nan()}};
  CHECK(D(bad_vq, v<Value>(0.5), v<Value>(0.1)).configuration() == status::bad_q_table);

  // An unconfigured detector refuses samples; a refused reconfiguration keeps the old one.
  D unconfigured;
  CHECK(unconfigured.update(0, 0, v<Value>(1), 0) == status::not_configured);
  CHECK(unconfigured.rejections(status::not_configured) == 1);
  CHECK(unconfigured.samples() == 0);
  CHECK(unconfigured.check().breach);  // fail closed: it watches nothing
  CHECK(unconfigured.breached());
  CHECK_FALSE(unconfigured.alarm().raised);  // the latch itself never fired

  D d(vq, v<Value>(0.5), v<Value>(0.1));
  REQUIRE(d.update(0, 1, v<Value>(1), 1) == status::ok);
  const snapshot<D> before(d);
  CHECK(d.configure(vq, v<Value>(2.0), v<Value>(0.1)) == status::bad_gamma);
  CHECK(d.configuration() == status::ok);
  CHECK(snapshot<D>(d) == before);
  CHECK(test::to_double(d.q_hat(1, 1)) == 4.0);
  // reset keeps the configuration
  d.reset();
  CHECK(d.samples() == 0);
  CHECK(d.visits(0, 1) == 0);
  CHECK(d.update(0, 1, v<Value>(1), 1) == status::ok);
}

TEST_CASE("detector<q16_16>: from_double rounds gamma*V-hat once - Value arithmetic rounds gamma first") {
  const double q[1][3] = {{7.0, 1.0, 2.0}};
  const auto once = bdd::detector<1, 3, q16_16>::from_double(q, 0.4, 0.3);
  const q16_16 qf[1][3] = {{q16_16(7.0), q16_16(1.0), q16_16(2.0)}};
  const bdd::detector<1, 3, q16_16> twice(qf, q16_16(0.4), q16_16(0.3));
  const double ulp = std::ldexp(1.0, -16);
  CHECK(std::fabs(once.discounted_value(0).to_double() - 2.8) <= ulp / 2);
  CHECK(std::fabs(once.bound().to_double() - 0.42) <= ulp / 2);
  // 0.4 rounds to 26214 * 2^-16 = 0.39999390; times 7 that is 3 ulps below 2.8.
  CHECK(twice.discounted_value(0).raw() == 26214 * 7);
  CHECK(std::fabs(twice.discounted_value(0).to_double() - 2.8) > 2 * ulp);
}

TEST_CASE("detector<float>: the compensated sum keeps the mean of 10^8 samples accurate") {
  // d = 7.3 - r - 0.4*7.3 with r = 3.38 + noise in [-1, 1): mean about 1, sum about 10^8, where a
  // float's ulp is 8 and a plain running sum drops most increments.
  const float q[1][1] = {{7.3f}};
  bdd::detector<1, 1, float> d(q, 0.4f, 0.001f);
  const float gv = d.discounted_value(0);
  test::rng g(42);
  double reference = 0.0;
  float plain = 0.0f;  // what a plain float running sum gives, to show the test has teeth
  std::uint32_t refused = 0;
  constexpr std::uint32_t n = 100'000'000;
  for (std::uint32_t k = 0; k < n; ++k) {
    const auto r = static_cast<float>(3.38 + (static_cast<double>(g.next() >> 40) * 0x1p-23 - 1.0));
    refused += d.update(0, 0, r, 0) != bdd::status::ok;
    const float inc = 7.3f - r - gv;
    reference += static_cast<double>(7.3f) - static_cast<double>(r) - static_cast<double>(gv);
    plain += inc;
  }
  REQUIRE(refused == 0);

  REQUIRE(d.visits(0, 0) == n);
  const double want = reference / n;
  const double got = static_cast<double>(d.mean(0, 0));
  // Tolerance: the increment rounds once or twice in float (<= 2^-24 * 2 relative to |d| <= 2),
  // Kahan adds <= 2u * mean|d|, and the final division rounds: about 3e-7 in all.
  const double tolerance = 3e-7;
  CHECK(std::fabs(got - want) <= tolerance);
  CHECK(std::fabs(static_cast<double>(plain) / n - want) > 100 * tolerance);
  CHECK(std::fabs(d.sum_as_double(0, 0) - reference) <= tolerance * n);
}

TEST_CASE_TEMPLATE("detector: the alarm record is frozen at the first alarm - the latch disarmed after it", Value,
                   float, double, q16_16) {
  // Q-hat = 0, gamma = 0: d = -r; xi = 0.5. Cell (0,0) alarms first with mean 1; later cell (1,0)
  // goes far beyond (mean 8), which a latch still armed would record instead.
  using D = bdd::detector<2, 1, Value>;
  const Value q[2][1] = {};
  D d(q, Value(0), v<Value>(0.5), /*min_samples=*/4);
  for (int k = 0; k < 2; ++k) REQUIRE(d.update(1, 0, v<Value>(0.0), 0) == status::ok);
  REQUIRE(d.update(0, 0, v<Value>(-1.0), 0) == status::ok);  // t_c = 3: the warm-up
  CHECK_FALSE(d.breached());
  REQUIRE(d.update(0, 0, v<Value>(-1.0), 0) == status::ok);  // t_c = 4: 4 * 2 > 4, (0,0) kept
  REQUIRE(d.breached());
  const auto first = d.alarm();
  CHECK(first.sample == 4);
  CHECK(first.x == 0);
  CHECK(first.u == 0);
  CHECK(first.sign == 1);
  CHECK(test::to_double(first.statistic) == 1.0);
  CHECK(test::to_double(first.threshold) == 0.5);
  for (int k = 0; k < 50; ++k) REQUIRE(d.update(1, 0, v<Value>(-8.0), 1) == status::ok);
  CHECK(d.samples() == 54);  // t_c still counts after the latch is disarmed
  CHECK(d.visits(1, 0) == 52);
  CHECK(d.check().x == 1);       // check() sees the new situation ...
  const auto after = d.alarm();  // ... the record does not
  CHECK(after.sample == first.sample);
  CHECK(after.x == first.x);
  CHECK(after.u == first.u);
  CHECK(after.sign == first.sign);
  CHECK(after.statistic == first.statistic);
  CHECK(after.threshold == first.threshold);
  CHECK(d.breached());
  // reset clears the alarm and re-arms the latch with the same warm-up
  d.reset();
  CHECK_FALSE(d.breached());
  CHECK_FALSE(d.alarm().raised);
  CHECK(d.alarm().sample == 0);
  for (int k = 0; k < 3; ++k) REQUIRE(d.update(0, 0, v<Value>(-1.0), 0) == status::ok);
  CHECK_FALSE(d.breached());  // t_c = 3 < min_samples
  REQUIRE(d.update(0, 0, v<Value>(-1.0), 0) == status::ok);
  CHECK(d.breached());
  CHECK(d.alarm().sample == 4);
}

// The end of the count: t_c runs up to and past max_visits (paper mode folds the cells' cap into the
// clock there, so from then on every sample takes the full path) while an alarm raised long before is
// latched. The record must stay the first alarm's, every sample must still be taken (or refused, and
// counted, once its cell is full), and the monitor's own snapshot must restore.
template <typename D>
void keep_the_first_alarm_past_the_count(D& d, std::uint64_t min_samples) {
  using Value = typename D::value_type;
  // Q-hat = {1, 2}, gamma = 0.5: a sample (x, 0, r, 1) has d = Q-hat(x) - r - 1.
  const Value hostile = v<Value>(-40.0), calm_0 = v<Value>(0.0), calm_1 = v<Value>(1.0);
  for (int k = 0; k < 400 && !d.breached(); ++k) REQUIRE(d.update(0, 0, hostile, 1) == status::ok);
  REQUIRE(d.breached());
  REQUIRE(d.alarm().sample >= (min_samples > 1 ? min_samples : 1));
  // Samples enough to complete a record raised by the warm-up's end (2 * cells).
  for (int k = 0; k < 8; ++k) REQUIRE(d.update(1, 0, calm_1, 1) == status::ok);
  const auto first = d.alarm();
  // Cell (1,0) jumps to within three samples of t_c = max_visits.
  const std::uint32_t others = d.visits(0, 0);
  access::set_cell(d, 1, 0, typename D::accumulator_type{}, D::max_visits - 3 - others);
  REQUIRE(d.samples() == D::max_visits - 3);
  test::require_same_alarm(d.alarm(), first);
  // Across the boundary: the breaching cell again and again, and the other cell until it is full.
  for (int k = 0; k < 6; ++k) {
    REQUIRE(d.update(0, 0, hostile, 1) == status::ok);
    test::require_same_alarm(d.alarm(), first);
  }
  REQUIRE(d.samples() == static_cast<std::uint64_t>(D::max_visits) + 3);
  while (d.visits(1, 0) < D::max_visits) REQUIRE(d.update(1, 0, calm_0, 1) == status::ok);
  CHECK(d.update(1, 0, calm_0, 1) == status::count_saturated);
  CHECK(d.rejections(status::count_saturated) == 1);
  for (int k = 0; k < 3; ++k) REQUIRE(d.update(0, 0, hostile, 1) == status::ok);
  CHECK(d.breached());
  test::require_same_alarm(d.alarm(), first);
  // The monitor saves itself and a detector configured alike restores it, the record unchanged.
  std::vector<std::uint8_t> saved(bdd::snapshot_size(d));
  REQUIRE(bdd::save_snapshot(d, saved.data(), saved.size()) == bdd::snapshot_status::ok);
  d.reset();
  CHECK_FALSE(d.breached());
  REQUIRE(bdd::restore_snapshot(d, saved.data(), saved.size()) == bdd::snapshot_status::ok);
  CHECK(d.breached());
  test::require_same_alarm(d.alarm(), first);
  CHECK(d.update(0, 0, hostile, 1) == status::ok);
  test::require_same_alarm(d.alarm(), first);
}

template <typename Threshold>
typename Threshold::options end_of_count_options() {
  typename Threshold::options options{};
  if constexpr (!Threshold::prunes) {
    options.sigma = 2.0;
    options.alpha = 0.05;
  }
  return options;
}

TEST_CASE_TEMPLATE("detector: the first alarm's record survives the end of the count - compile-time shape", Value,
                   float, double, q16_16) {
  const double q[2][1] = {{1.0}, {2.0}};
  for (const std::uint64_t min_samples : {std::uint64_t{0}, std::uint64_t{1}, std::uint64_t{5}}) {
    CAPTURE(min_samples);
    auto paper = std::make_unique<bdd::detector<2, 1, Value>>();
    REQUIRE(paper->configure_from_double(q, 0.5, 0.1, min_samples) == status::ok);
    keep_the_first_alarm_past_the_count(*paper, min_samples);
    using sequential = bdd::sequential_threshold<Value>;
    auto anytime = std::make_unique<bdd::detector<2, 1, Value, sequential>>();
    REQUIRE(anytime->configure_from_double(q, 0.5, 0.1, min_samples, end_of_count_options<sequential>()) == status::ok);
    keep_the_first_alarm_past_the_count(*anytime, min_samples);
  }
}

TEST_CASE_TEMPLATE("detector: the first alarm's record survives the end of the count - run-time shape", Value, float,
                   double, q16_16) {
  const double q[2] = {1.0, 2.0};
  for (const std::uint64_t min_samples : {std::uint64_t{0}, std::uint64_t{5}}) {
    CAPTURE(min_samples);
    using paper = bdd::dynamic_detector<Value>;
    std::vector<std::uint64_t> storage(paper::storage_bytes(2, 1) / 8 + 1);
    paper p;
    REQUIRE(p.init(2, 1, storage.data(), storage.size() * 8) == bdd::storage_status::ok);
    REQUIRE(p.configure_from_double(q, 0.5, 0.1, min_samples) == status::ok);
    keep_the_first_alarm_past_the_count(p, min_samples);
    using sequential = bdd::dynamic_detector<Value, bdd::sequential_threshold<Value>>;
    std::vector<std::uint64_t> storage_s(sequential::storage_bytes(2, 1) / 8 + 1);
    sequential s;
    REQUIRE(s.init(2, 1, storage_s.data(), storage_s.size() * 8) == bdd::storage_status::ok);
    REQUIRE(s.configure_from_double(q, 0.5, 0.1, min_samples,
                                    end_of_count_options<bdd::sequential_threshold<Value>>()) == status::ok);
    keep_the_first_alarm_past_the_count(s, min_samples);
  }
}

TEST_CASE("detector: refusal counters stop at 2^32 - 1 - other reasons count on - reset clears them all") {
  using D = bdd::detector<2, 2, double>;
  const double q[2][2] = {};
  auto d = D::from_double(q, 0.5, 0.1);
  constexpr std::uint32_t top = std::numeric_limits<std::uint32_t>::max();
  access::set_rejections(d, status::bad_action, top - 1);
  CHECK(d.update(0, 2, 0.0, 0) == status::bad_action);
  CHECK(d.rejections(status::bad_action) == top);
  CHECK(d.update(0, 2, 0.0, 0) == status::bad_action);
  CHECK(d.rejections(status::bad_action) == top);  // saturates, does not wrap to 0
  CHECK(d.update(0, 0, NAN, 0) == status::reward_not_finite);
  CHECK(d.rejections(status::reward_not_finite) == 1);
  CHECK(d.rejections(status::bad_state) == 0);
  CHECK(d.rejected() == std::uint64_t{top} + 1);  // summed in 64 bits
  REQUIRE(d.update(1, 1, 0.5, 0) == status::ok);
  d.reset();
  for (std::uint8_t s = 0; s < bdd::status_count; ++s) CHECK(d.rejections(static_cast<status>(s)) == 0);
  CHECK(d.rejected() == 0);
  CHECK(d.samples() == 0);
  CHECK(d.visits(1, 1) == 0);
  CHECK(std::isnan(d.mean(1, 1)));
  CHECK(d.configured());
  CHECK(d.update(1, 1, 0.5, 0) == status::ok);  // still configured
  CHECK(d.samples() == 1);
}

TEST_CASE(
    "detector<q16_16>: configure_from_raw on the exported tables gives the detector configure_from_double gives") {
  // The tables as bdd-sim train exports them: Q-hat, gamma * V-hat and xi each rounded once from double.
  const double q[3][2] = {{4.0, 5.25}, {6.1, 7.5}, {5.0, 4.5}};
  const double gamma = 0.4, epsilon_bar = 0.2;
  std::int32_t q_raw[3][2], gv_raw[3];
  for (std::size_t x = 0; x < 3; ++x) {
    for (std::size_t u = 0; u < 2; ++u) q_raw[x][u] = q16_16(q[x][u]).raw();
    gv_raw[x] = q16_16(gamma * std::max(q[x][0], q[x][1])).raw();
  }
  const std::int32_t bound_raw = q16_16((1.0 + gamma) * epsilon_bar).raw();
  using D = bdd::detector<3, 2, q16_16>;
  D from_double = D::from_double(q, gamma, epsilon_bar, 7);
  D from_raw;
  REQUIRE(from_raw.configure_from_raw(q_raw, gv_raw, bound_raw, 7) == status::ok);
  CHECK(from_raw.bound() == from_double.bound());
  for (std::size_t x = 0; x < 3; ++x) {
    CHECK(from_raw.discounted_value(x) == from_double.discounted_value(x));
    for (std::size_t u = 0; u < 2; ++u) CHECK(from_raw.q_hat(x, u) == from_double.q_hat(x, u));
  }
  test::rng g(5);
  for (int k = 0; k < 500; ++k) {
    const std::size_t x = g.below(3), u = g.below(2), xn = g.below(3);
    const q16_16 r(g.uniform(0.0, 8.0));
    REQUIRE(from_raw.update(x, u, r, xn) == from_double.update(x, u, r, xn));
    REQUIRE(from_raw.breached() == from_double.breached());
  }
  CHECK(from_raw.check().statistic == from_double.check().statistic);
  // validated like the others, and a refusal changes nothing
  const auto samples = from_raw.samples();
  std::int32_t bad_q[3][2] = {{0, 0}, {0, q16_16::raw_nan}, {0, 0}};
  CHECK(from_raw.configure_from_raw(bad_q, gv_raw, bound_raw) == status::bad_q_table);
  const std::int32_t bad_gv[3] = {0, q16_16::raw_max, 0};
  CHECK(from_raw.configure_from_raw(q_raw, bad_gv, bound_raw) == status::bad_q_table);
  CHECK(from_raw.configure_from_raw(q_raw, gv_raw, -1) == status::bad_epsilon_bar);
  CHECK(from_raw.configure_from_raw(q_raw, gv_raw, q16_16::raw_max / 2 + 1) == status::bad_epsilon_bar);
  CHECK(from_raw.configure_from_raw(q_raw, gv_raw, bound_raw, D::max_samples() + 1) == status::bad_min_samples);
  CHECK(from_raw.samples() == samples);
  CHECK(from_raw.configuration() == status::ok);
  // the Value-table form, for any Value type
  const double tq[1][1] = {{1.0}};
  auto reference = bdd::detector<1, 1, float>::from_double(tq, 0.5, 0.1);
  const float vq[1][1] = {{1.0f}}, vgv[1] = {0.5f};
  bdd::detector<1, 1, float> tables;
  REQUIRE(tables.configure_from_tables(vq, vgv, reference.bound()) == status::ok);
  CHECK(tables.discounted_value(0) == reference.discounted_value(0));
  CHECK(tables.bound() == reference.bound());
}

namespace {
// Constructs T by default into zeroed storage and reports whether every byte is still zero: a
// detector in static storage then needs no initial image (.bss, not .data: no flash for its state).
template <typename T>
bool default_is_all_zero_bytes() {
  alignas(T) static unsigned char storage[sizeof(T)];
  for (auto& b : storage) b = 0;
  new (storage) T();
  for (unsigned char b : storage) {
    if (b != 0) return false;
  }
  return true;
}
}  // namespace

TEST_CASE("detector: an unconfigured detector of every kind is all zero bytes (static storage in .bss)") {
  CHECK(default_is_all_zero_bytes<bdd::detector<11, 3, q16_16>>());
  CHECK(default_is_all_zero_bytes<bdd::detector<11, 3, float>>());
  CHECK(default_is_all_zero_bytes<bdd::detector<256, 16, double>>());
  CHECK(default_is_all_zero_bytes<bdd::detector<11, 3, q16_16, bdd::sequential_threshold<q16_16>>>());
  CHECK(default_is_all_zero_bytes<bdd::detector<11, 3, float, bdd::sequential_threshold<float>>>());
  CHECK(default_is_all_zero_bytes<bdd::epoch_detector<11, 3, q16_16>>());
  CHECK(default_is_all_zero_bytes<bdd::epoch_detector<4, 2, double>>());
  // and it behaves as unconfigured
  bdd::detector<2, 2, q16_16, bdd::sequential_threshold<q16_16>> d;
  CHECK(d.configuration() == status::not_configured);
  CHECK(d.update(0, 0, q16_16(1), 0) == status::not_configured);
  CHECK(d.samples() == 0);
  CHECK(d.threshold_policy().first_testable_bucket() == 32);
  CHECK(d.threshold_policy().threshold(1, q16_16{}).is_nan());
  CHECK(d.breached());  // fail closed: a zero-initialised detector reads as breached
  CHECK_FALSE(d.alarm().raised);
  bdd::epoch_detector<2, 2, double> e;
  CHECK(e.update(0, 0, 0.0, 0) == status::not_configured);
  CHECK(e.breached());
  CHECK(e.check().breach);
  CHECK_FALSE(e.alarm().raised);
  CHECK(e.samples() == 0);
}

TEST_CASE_TEMPLATE("detector: a warm-up of two samples still scans the cell visited before it", Value, float, double,
                   q16_16) {
  // Q-hat = 0, gamma = 0: d = -r; xi = 0.5. t_c = 1: cell (0,0) gets d = 4 (over the bound); t_c = 2
  // = min_samples: the sample goes to cell (1,0) and is clean. At t_c = 2 check() keeps (0,0)
  // (2 * 2 * 1 visit > 2) and breaches, so the latch must fire there, although the updated cell is
  // clean: the first test is a scan unless the warm-up is a single sample.
  const Value q[2][1] = {};
  for (int mode = 0; mode < 2; ++mode) {
    const Value gamma(0), eps = v<Value>(0.5);
    bdd::detector<2, 1, Value> paper(q, gamma, eps, /*min_samples=*/2);
    bdd::detector<2, 1, Value, bdd::sequential_threshold<Value>> sequential;
    bdd::sequential_options o;
    o.sigma = 0.01;
    REQUIRE(sequential.configure(q, gamma, eps, 2, o) == status::ok);
    auto run = [](auto& d) {
      REQUIRE(d.update(0, 0, v<Value>(-4.0), 0) == status::ok);
      CHECK_FALSE(d.breached());  // t_c = 1 < min_samples
      REQUIRE(d.update(1, 0, v<Value>(0.0), 0) == status::ok);
      CHECK(d.check().breach);
      CHECK(d.breached());
      CHECK(d.alarm().sample == 2);
      CHECK(d.alarm().x == 0);
    };
    if (mode == 0) run(paper);
    if (mode == 1) run(sequential);
  }
}

TEST_CASE_TEMPLATE("detector: reset clears the cells' sums - a cell visited again after it holds only the new samples",
                   Value, float, double, q16_16) {
  using traits = bdd::numeric_traits<Value>;
  const double q[1][2] = {{1.0, 0.5}};
  auto d = bdd::detector<1, 2, Value>::from_double(q, 0.0, 10.0);
  for (int k = 0; k < 3; ++k) REQUIRE(d.update(0, 0, traits::from_double(-2.0), 0) == status::ok);  // d = 3
  d.reset();
  REQUIRE(d.update(0, 0, traits::from_double(1.0), 0) == status::ok);  // d = 0
  CHECK(d.sum_as_double(0, 0) == 0.0);
  CHECK(test::same_bits(d.mean(0, 0), traits::from_double(0.0)));
}

TEST_CASE("detector: float sums keep their compensation - sum_as_double reports 1 + 1e-8 and not 1") {
  const double q[1][1] = {{0.0}};
  auto d = bdd::detector<1, 1, float>::from_double(q, 0.0, 10.0);
  REQUIRE(d.update(0, 0, -1.0f, 0) == status::ok);  // d = 1
  for (int k = 0; k < 100; ++k) REQUIRE(d.update(0, 0, -1e-10f, 0) == status::ok);
  // 1 + 100 * 1e-10 = 1 + 1e-8: below float's resolution at 1, held by the compensation
  CHECK(d.sum_as_double(0, 0) == doctest::Approx(1.0 + 1e-8).epsilon(1e-12));
  CHECK(d.sum_as_double(0, 0) > 1.0 + 0.5e-8);
}

TEST_CASE("detector: pruned() is true for an index out of range") {
  const double q[2][2] = {};
  auto d = bdd::detector<2, 2, double>::from_double(q, 0.0, 1.0);
  for (int k = 0; k < 8; ++k) REQUIRE(d.update(static_cast<std::size_t>(k % 2), 0, 0.0, 0) == status::ok);
  CHECK_FALSE(d.pruned(0, 0));
  CHECK(d.pruned(2, 0));
  CHECK(d.pruned(0, 2));
  CHECK(d.pruned(bdd::no_cell, bdd::no_cell));
}

TEST_CASE("detector: sequential check() reports the breaching cell of the largest mean and not the first") {
  using D = bdd::detector<3, 1, double, bdd::sequential_threshold<double>>;
  const double q[3][1] = {};
  bdd::sequential_options o;
  o.sigma = 0.01;
  D d;
  REQUIRE(d.configure_from_double(q, 0.0, 0.1, 0, o) == status::ok);
  for (int k = 0; k < 20; ++k) {
    REQUIRE(d.update(0, 0, -1.0, 0) == status::ok);  // mean 1: breaches
    REQUIRE(d.update(1, 0, -3.0, 0) == status::ok);  // mean 3: breaches, larger
    REQUIRE(d.update(2, 0, 0.0, 0) == status::ok);
  }
  const auto v = d.check();
  REQUIRE(v.breach);
  CHECK(v.x == 1);
  CHECK(v.statistic == 3.0);
}

TEST_CASE("detector: the warm-up's end prunes at t_c = min_samples - a cell kept earlier but pruned then is no alarm") {
  // 3 cells, min_samples 12: kept at 12 iff 6 T > 12. Cell 0 is visited at samples 1 and 10 with
  // mean 2: at t_c = 10 it is kept (12 > 10), at 12 pruned (12 > 12 is false). check() at 12 says
  // no breach, so the latch must not fire.
  const double q[3][1] = {};
  auto d = bdd::detector<3, 1, double>::from_double(q, 0.0, 0.5, 12);
  REQUIRE(d.update(0, 0, -2.0, 0) == status::ok);
  for (std::size_t t = 2; t <= 9; ++t) REQUIRE(d.update(1 + t % 2, 0, 0.0, 0) == status::ok);
  REQUIRE(d.update(0, 0, -2.0, 0) == status::ok);  // sample 10
  REQUIRE(d.update(1, 0, 0.0, 0) == status::ok);
  REQUIRE(d.update(2, 0, 0.0, 0) == status::ok);  // sample 12
  REQUIRE(d.samples() == 12);
  CHECK(d.pruned(0, 0));
  CHECK_FALSE(d.check().breach);
  CHECK_FALSE(d.breached());
}
