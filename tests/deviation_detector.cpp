// SPDX-License-Identifier: MIT
// tests/deviation_detector.cpp -- bdd::deviation_detector: fed the tabular front end's own deviations
// it is the tabular detector bit for bit (statuses, latch, record, check(), refusal counts), at
// compile-time and run-time counts, paper and sequential; reference means by hand; validation that
// changes nothing; fail closed before configuration; snapshots; the first alarm past the count's end.
#include <doctest/doctest.h>

#include <bdd/deviation_detector.hpp>
#include <bdd/snapshot.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "support.hpp"

using bdd::q16_16;
using bdd::status;

BDD_NAMESPACE_BEGIN
namespace detail {
// The core a deviation detector runs on, for the tests that start counters near their end.
struct deviation_test_access {
  template <typename Deviation>
  static auto& core(Deviation& d) {
    return d.core_;
  }
};
}  // namespace detail
BDD_NAMESPACE_END

namespace {

using dev_access = bdd::detail::deviation_test_access;

template <typename Value>
Value v(double x) {
  return test::from_double<Value>(x);
}

// d = Q-hat(x,u) - r - gamma * V-hat(x') as the tabular detector forms it from its stored tables;
// `fits` false where the result is outside what Value accepts as a deviation (fixed point: 3 * max
// is formed, max is taken).
template <typename Tabular, typename Value>
Value tabular_deviation(const Tabular& t, std::size_t x, std::size_t u, Value r, std::size_t x_next, bool& fits) {
  fits = true;
  if constexpr (bdd::is_fixed_v<Value>) {
    if (r.is_nan()) return r;
    const std::int64_t raw =
        static_cast<std::int64_t>(t.q_hat(x, u).raw()) - r.raw() - t.discounted_value(x_next).raw();
    fits = raw > -static_cast<std::int64_t>(Value::raw_max) && raw < Value::raw_max;
    return fits ? Value::from_raw(static_cast<typename Value::storage_type>(raw)) : Value{};
  } else {
    return (t.q_hat(x, u) - r) - t.discounted_value(x_next);
  }
}

template <typename Value>
void require_same_report(const bdd::verdict<Value>& tab, const bdd::deviation_verdict<Value>& dev,
                         std::size_t actions) {
  REQUIRE(tab.breach == dev.breach);
  REQUIRE(test::same_bits(tab.statistic, dev.statistic));
  REQUIRE((tab.x == bdd::no_cell ? bdd::no_cell : tab.x * actions + tab.u) == dev.cell);
  REQUIRE(tab.sign == dev.sign);
  REQUIRE(tab.cells_kept == dev.cells_kept);
  REQUIRE(tab.samples == dev.samples);
  REQUIRE(test::same_bits(tab.bound, dev.bound));
  REQUIRE(test::same_bits(tab.threshold, dev.threshold));
  REQUIRE(test::same_bits(dev.reference, bdd::numeric_traits<Value>::zero()));
}

template <typename Value>
void require_same_record(const bdd::alarm_record<Value>& tab, const bdd::deviation_alarm<Value>& dev,
                         std::size_t actions) {
  REQUIRE(tab.raised == dev.raised);
  if (!tab.raised) return;
  REQUIRE(tab.sample == dev.sample);
  REQUIRE(tab.x * actions + tab.u == dev.cell);
  REQUIRE(tab.sign == dev.sign);
  REQUIRE(test::same_bits(tab.statistic, dev.statistic));
  REQUIRE(test::same_bits(tab.threshold, dev.threshold));
}

template <typename Threshold>
typename Threshold::options options_for() {
  typename Threshold::options o{};
  if constexpr (!Threshold::prunes) {
    o.sigma = 1.0;
    o.alpha = 0.05;
  }
  return o;
}

// One random stream into both: a tabular detector (S x A) and a deviation detector of S * A cells fed
// the tabular detector's own d. Every status, breached(), the record, and check() every few samples
// agree; a share of the samples are hostile (a shifted reward in one cell), some invalid.
template <typename Tabular, typename Deviation>
void run_side_by_side(Tabular& tab, Deviation& dev, std::uint64_t seed, int samples) {
  using Value = typename Tabular::value_type;
  test::rng g(seed);
  const std::size_t states = tab.state_count(), actions = tab.action_count();
  const std::size_t hostile_x = g.below(states), hostile_u = g.below(actions);
  for (int k = 0; k < samples; ++k) {
    std::size_t x = g.below(states), u = g.below(actions);
    const std::size_t x_next = g.below(states);
    double reward = g.uniform(-1.0, 1.0);
    if (x == hostile_x && u == hostile_u) reward -= 1.5;  // a drift in one cell: alarms sooner or later
    Value r = v<Value>(reward);
    const double roll = g.uniform();
    if (roll < 0.01) r = bdd::numeric_traits<Value>::nan();
    std::size_t cell = x * actions + u;
    if (roll > 0.995) {  // an index out of range: the tabular detector's bad_action, the cell's bad_cell
      u = actions;
      cell = states * actions;
    }
    bool fits = true;
    const Value d = u < actions ? tabular_deviation(tab, x, u, r, x_next, fits) : r;
    REQUIRE(fits);
    const status st = tab.update(x, u, r, x_next);
    const status sd = dev.update(cell, d);
    CAPTURE(k);
    REQUIRE(st == sd);
    REQUIRE(tab.breached() == dev.breached());
    require_same_record(tab.alarm(), dev.alarm(), actions);
    if (k % 7 == 0) require_same_report(tab.check(), dev.check(), actions);
  }
  require_same_report(tab.check(), dev.check(), actions);
  REQUIRE(tab.samples() == dev.samples());
  for (std::uint8_t s = 0; s < bdd::refusal_counters; ++s) {
    REQUIRE(tab.rejections(static_cast<status>(s)) == dev.rejections(static_cast<status>(s)));
  }
  for (std::size_t x = 0; x < states; ++x) {
    for (std::size_t u = 0; u < actions; ++u) {
      REQUIRE(tab.visits(x, u) == dev.visits(x * actions + u));
      REQUIRE(tab.pruned(x, u) == dev.pruned(x * actions + u));
      REQUIRE(test::same_bits(tab.mean(x, u), dev.mean(x * actions + u)));
    }
  }
}

template <typename Value, typename Threshold>
void side_by_side_at_compile_time(std::uint64_t min_samples, std::uint64_t seed) {
  constexpr std::size_t S = 5, A = 3;
  test::rng g(seed ^ 0x5A5A);
  double q[S][A];
  for (auto& row : q) {
    for (double& e : row) e = g.uniform(-0.5, 0.5);
  }
  auto tab = std::make_unique<bdd::detector<S, A, Value, Threshold>>();
  REQUIRE(tab->configure_from_double(q, 0.5, 0.1, min_samples, options_for<Threshold>()) == status::ok);
  auto dev = std::make_unique<bdd::deviation_detector<S * A, Value, Threshold>>();
  REQUIRE(dev->configure(tab->bound(), min_samples, options_for<Threshold>()) == status::ok);
  run_side_by_side(*tab, *dev, seed, 3000);
}

}  // namespace

TEST_CASE_TEMPLATE("deviation_detector: fed the tabular deviations it is the tabular detector bit for bit", Value,
                   float, double, q16_16) {
  for (const std::uint64_t min_samples : {std::uint64_t{0}, std::uint64_t{1}, std::uint64_t{9}, std::uint64_t{200}}) {
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      CAPTURE(min_samples);
      CAPTURE(seed);
      side_by_side_at_compile_time<Value, bdd::paper_threshold<Value>>(min_samples, seed);
      side_by_side_at_compile_time<Value, bdd::sequential_threshold<Value>>(min_samples, seed);
    }
  }
}

TEST_CASE_TEMPLATE("deviation_detector: a run-time count of cells is the tabular run-time shape bit for bit", Value,
                   float, double, q16_16) {
  constexpr std::size_t S = 4, A = 4;
  double q[S * A];
  test::rng g(77);
  for (double& e : q) e = g.uniform(-0.5, 0.5);
  for (const std::uint64_t min_samples : {std::uint64_t{0}, std::uint64_t{30}}) {
    CAPTURE(min_samples);
    bdd::dynamic_detector<Value> tab;
    std::vector<std::uint64_t> tab_storage(bdd::dynamic_detector<Value>::storage_bytes(S, A) / 8 + 1);
    REQUIRE(tab.init(S, A, tab_storage.data(), tab_storage.size() * 8) == bdd::storage_status::ok);
    REQUIRE(tab.configure_from_double(q, 0.5, 0.1, min_samples) == status::ok);
    using D = bdd::dynamic_deviation_detector<Value>;
    D dev;
    CHECK(dev.update(0, v<Value>(0.0)) == status::not_configured);  // before init()
    CHECK(dev.configure(v<Value>(0.1)) == status::not_configured);
    CHECK(dev.breached());
    std::vector<std::uint64_t> storage(D::storage_bytes(S * A) / 8 + 1);
    CHECK(D::storage_bytes(0) == 0);
    CHECK(dev.init(S * A, storage.data(), 7) == bdd::storage_status::too_small);
    REQUIRE(dev.init(S * A, storage.data(), storage.size() * 8) == bdd::storage_status::ok);
    CHECK(dev.cell_count() == S * A);
    REQUIRE(dev.configure(tab.bound(), min_samples) == status::ok);
    run_side_by_side(tab, dev, 1234 + min_samples, 2500);
  }
}

TEST_CASE_TEMPLATE("deviation_detector: a cell's statistic is |D/T - mu| against its reference mean", Value, float,
                   double, q16_16) {
  using D = bdd::deviation_detector<3, Value>;
  const double mu[3] = {1.0, -2.0, 0.0};
  D d;
  REQUIRE(d.configure_with_reference_from_double(mu, 0.25) == status::ok);
  CHECK(test::same_bits(d.reference(0), v<Value>(1.0)));
  CHECK(test::same_bits(d.reference(1), v<Value>(-2.0)));
  CHECK(test::same_bits(d.reference(3), v<Value>(0.0)));  // a bad index
  // Cell 1 at its clean mean: no alarm however long (d - mu = 0 exactly).
  for (int k = 0; k < 10; ++k) REQUIRE(d.update(1, v<Value>(-2.0)) == status::ok);
  // Cell 0: mean 1.2 against mu = 1 (kept: 6 * 5 > 15), then 1.5.
  for (int k = 0; k < 5; ++k) REQUIRE(d.update(0, v<Value>(1.2)) == status::ok);
  CHECK_FALSE(d.breached());
  CHECK(test::to_double(d.mean(0)) == doctest::Approx(0.2).epsilon(1e-4));
  CHECK(test::to_double(d.mean(1)) == 0.0);
  auto c = d.check();
  CHECK_FALSE(c.breach);
  CHECK(c.cell == 0);
  CHECK(c.sign == 1);
  CHECK(test::same_bits(c.reference, v<Value>(1.0)));
  CHECK(test::to_double(c.statistic) == doctest::Approx(0.2).epsilon(1e-4));
  for (int k = 0; k < 5; ++k) REQUIRE(d.update(0, v<Value>(1.8)) == status::ok);  // mean 1.5: 0.5 over mu
  CHECK(d.breached());
  const auto a = d.alarm();
  CHECK(a.raised);
  CHECK(a.cell == 0);
  CHECK(a.sign == 1);
  CHECK(test::same_bits(a.reference, v<Value>(1.0)));
  CHECK(test::to_double(a.statistic) > 0.25);
  CHECK(test::to_double(a.statistic) < 0.5 + 1e-4);
  // Below its reference: the sign says so.
  D e;
  REQUIRE(e.configure_with_reference_from_double(mu, 0.25) == status::ok);
  for (int k = 0; k < 4; ++k) REQUIRE(e.update(1, v<Value>(-3.0)) == status::ok);
  REQUIRE(e.breached());
  CHECK(e.alarm().cell == 1);
  CHECK(e.alarm().sign == -1);
  CHECK(test::to_double(e.alarm().statistic) == doctest::Approx(1.0).epsilon(1e-4));
  CHECK(test::same_bits(e.alarm().reference, v<Value>(-2.0)));
  CHECK(test::to_double(e.sum_as_double(1)) == doctest::Approx(-4.0).epsilon(1e-4));
  // The same stream without references: cell 1's mean -2 is far over 0.25 at once.
  D plain;
  REQUIRE(plain.configure(v<Value>(0.25)) == status::ok);
  REQUIRE(plain.update(1, v<Value>(-2.0)) == status::ok);
  CHECK(plain.breached());
  CHECK(test::same_bits(plain.alarm().reference, v<Value>(0.0)));
}

TEST_CASE_TEMPLATE("deviation_detector: refused configurations and samples change nothing", Value, float, double,
                   q16_16) {
  using D = bdd::deviation_detector<4, Value>;
  using traits = bdd::numeric_traits<Value>;
  D d;
  // Fail closed before configuration: breached() true, samples refused, counted.
  CHECK(d.breached());
  CHECK_FALSE(d.alarm().raised);
  CHECK(d.configuration() == status::not_configured);
  CHECK(d.update(0, v<Value>(0.5)) == status::not_configured);
  CHECK(d.rejections(status::not_configured) == 1);
  CHECK(d.configure_from_double(-0.1) == status::bad_bound);
  CHECK(d.configure_from_double(std::numeric_limits<double>::quiet_NaN()) == status::bad_bound);
  CHECK(d.configure(traits::nan()) == status::bad_bound);
  CHECK(d.configure(v<Value>(-0.5)) == status::bad_bound);
  CHECK(d.configuration() == status::bad_bound);
  CHECK(d.breached());
  CHECK(d.configure(traits::largest_threshold()) == status::ok);  // the largest bound some sample exceeds
  if constexpr (bdd::is_fixed_v<Value>) {
    CHECK(d.configure(Value::from_raw(traits::largest_threshold().raw() + 1)) == status::bad_bound);
  } else {
    CHECK(d.configure(traits::largest_threshold() * Value(2)) == status::bad_bound);
  }
  CHECK(d.configured());  // a refusal leaves the configuration it found
  CHECK(test::same_bits(d.bound(), traits::largest_threshold()));
  const double bad_mu[4] = {0.0, std::numeric_limits<double>::infinity(), 0.0, 0.0};
  CHECK(d.configure_with_reference_from_double(bad_mu, 0.1) == status::bad_reference);
  const Value bad_raw_mu[4] = {v<Value>(0.0), v<Value>(0.0), v<Value>(0.0), traits::nan()};
  CHECK(d.configure_with_reference(bad_raw_mu, v<Value>(0.1)) == status::bad_reference);
  CHECK(d.configure(v<Value>(0.5), d.max_samples() + 1) == status::bad_min_samples);
  CHECK(test::same_bits(d.bound(), traits::largest_threshold()));
  REQUIRE(d.configure(v<Value>(0.5), 3) == status::ok);
  // Refused samples: the cell, then d; nothing else moves.
  REQUIRE(d.update(2, v<Value>(0.25)) == status::ok);
  CHECK(d.update(4, v<Value>(0.25)) == status::bad_cell);
  CHECK(d.update(static_cast<std::size_t>(-1), v<Value>(0.25)) == status::bad_cell);
  CHECK(d.update(1, traits::nan()) == status::deviation_not_finite);
  if constexpr (bdd::is_fixed_v<Value>) {
    CHECK(d.update(1, Value::max()) == status::deviation_out_of_range);
    CHECK(d.update(1, Value::lowest()) == status::deviation_out_of_range);
    CHECK(d.update(1, Value::from_raw(Value::raw_max - 1)) == status::ok);  // the edge of the range is taken
  } else {
    CHECK(d.update(1, std::numeric_limits<Value>::infinity()) == status::deviation_not_finite);
    CHECK(d.update(1, Value(0x1p64)) == status::deviation_out_of_range);
    CHECK(d.update(1, -Value(0x1p64)) == status::deviation_out_of_range);
    CHECK(d.update(1, std::nextafter(Value(0x1p64), Value(0))) == status::ok);
  }
  CHECK(d.samples() == 2);
  CHECK(d.visits(1) == 1);
  CHECK(d.visits(2) == 1);
  CHECK(d.rejections(status::bad_cell) == 2);
  CHECK(d.rejections(status::deviation_not_finite) == (bdd::is_fixed_v<Value> ? 1 : 2));
  CHECK(d.rejections(status::deviation_out_of_range) == 2);
  CHECK(d.rejected() == (bdd::is_fixed_v<Value> ? 5 : 6));
  CHECK(std::string(bdd::to_string(status::bad_cell)) == "bad_action");  // one value, the shared name
  d.reset();
  CHECK(d.rejected() == 0);
  CHECK(d.samples() == 0);
  CHECK(d.configured());
}

TEST_CASE_TEMPLATE("deviation_detector: the pruning boundary t_c / (2 * Cells) exactly", Value, float, double, q16_16) {
  // 4 cells: 2 * Cells = 8. A cell is kept iff 8 * T > t_c.
  bdd::deviation_detector<4, Value> d;
  REQUIRE(d.configure(v<Value>(0.5)) == status::ok);
  REQUIRE(d.update(0, v<Value>(2.0)) == status::ok);  // kept at t_c = 1 and over the bound: the latch fires
  CHECK(d.breached());
  for (int k = 0; k < 6; ++k) REQUIRE(d.update(1, v<Value>(0.0)) == status::ok);
  // t_c = 7: 8 * 1 > 7, cell 0 is kept and breaching.
  CHECK_FALSE(d.pruned(0));
  auto at_7 = d.check();
  CHECK(at_7.breach);
  CHECK(at_7.cell == 0);
  CHECK(at_7.cells_kept == 2);
  // t_c = 8: T = 1 = t_c / (2 * Cells) exactly, pruned; cell 1 (mean 0) is the one reported.
  REQUIRE(d.update(1, v<Value>(0.0)) == status::ok);
  CHECK(d.pruned(0));
  auto at_8 = d.check();
  CHECK_FALSE(at_8.breach);
  CHECK(at_8.cell == 1);
  CHECK(at_8.cells_kept == 1);
  CHECK(d.pruned(2));   // never visited
  CHECK(d.pruned(4));   // a bad index is never tested
  CHECK(d.breached());  // the latch keeps what it saw
}

TEST_CASE_TEMPLATE("deviation_detector: snapshots restore into the same configuration only", Value, float, double,
                   q16_16) {
  using D = bdd::deviation_detector<6, Value, bdd::sequential_threshold<Value>>;
  const auto options = options_for<bdd::sequential_threshold<Value>>();
  const double mu[6] = {0.5, 0.0, -0.25, 0.0, 0.0, 1.0};
  auto a = std::make_unique<D>(), b = std::make_unique<D>(), other = std::make_unique<D>();
  REQUIRE(a->configure_with_reference_from_double(mu, 0.75, 10, options) == status::ok);
  REQUIRE(b->configure_with_reference_from_double(mu, 0.75, 10, options) == status::ok);
  REQUIRE(other->configure(v<Value>(0.75), 10, options) == status::ok);  // references 0
  test::rng g(5);
  for (int k = 0; k < 400; ++k) REQUIRE(a->update(g.below(6), v<Value>(g.uniform(-1.0, 1.0))) == status::ok);
  std::vector<std::uint8_t> bytes(bdd::snapshot_size<D>());
  REQUIRE(bdd::save_snapshot(*a, bytes.data(), bytes.size()) == bdd::snapshot_status::ok);
  CHECK(bdd::snapshot_fingerprint(*a) == bdd::snapshot_fingerprint(*b));
  CHECK(bdd::snapshot_fingerprint(*a) != bdd::snapshot_fingerprint(*other));
  CHECK(bdd::restore_snapshot(*other, bytes.data(), bytes.size()) == bdd::snapshot_status::other_configuration);
  CHECK(other->samples() == 0);
  REQUIRE(bdd::restore_snapshot(*b, bytes.data(), bytes.size()) == bdd::snapshot_status::ok);
  // The restored one continues as the saved one.
  for (int k = 0; k < 600; ++k) {
    const std::size_t cell = g.below(6);
    const Value d = v<Value>(g.uniform(-1.0, 1.0) + (cell == 3 ? 3.0 : 0.0));
    REQUIRE(a->update(cell, d) == b->update(cell, d));
    REQUIRE(a->breached() == b->breached());
  }
  CHECK(a->breached());
  CHECK(a->alarm().cell == b->alarm().cell);
  CHECK(a->alarm().sample == b->alarm().sample);
  bytes[bytes.size() / 2] ^= 1;
  CHECK(bdd::restore_snapshot(*b, bytes.data(), bytes.size()) == bdd::snapshot_status::bad_checksum);
}

TEST_CASE_TEMPLATE("deviation_detector: the first alarm's record survives the end of the count", Value, float, double,
                   q16_16) {
  for (const std::uint64_t min_samples : {std::uint64_t{0}, std::uint64_t{5}}) {
    CAPTURE(min_samples);
    using D = bdd::deviation_detector<2, Value>;
    auto d = std::make_unique<D>();
    REQUIRE(d->configure(v<Value>(0.3), min_samples) == status::ok);
    const Value hostile = v<Value>(40.0), calm = v<Value>(0.0);
    for (int k = 0; k < 400 && !d->breached(); ++k) REQUIRE(d->update(0, hostile) == status::ok);
    REQUIRE(d->breached());
    for (int k = 0; k < 8; ++k) REQUIRE(d->update(1, calm) == status::ok);
    const auto first = d->alarm();
    REQUIRE(first.cell == 0);
    auto& core = dev_access::core(*d);
    using core_type = std::remove_reference_t<decltype(core)>;
    bdd::detail::detector_test_access::set_cell(core, 0, 1, typename core_type::accumulator_type{},
                                                D::max_visits - 3 - d->visits(0));
    REQUIRE(d->samples() == D::max_visits - 3);
    for (int k = 0; k < 6; ++k) REQUIRE(d->update(0, hostile) == status::ok);
    while (d->visits(1) < D::max_visits) REQUIRE(d->update(1, calm) == status::ok);
    CHECK(d->update(1, calm) == status::count_saturated);
    CHECK(d->rejections(status::count_saturated) == 1);
    const auto last = d->alarm();
    CHECK(last.sample == first.sample);
    CHECK(last.cell == first.cell);
    CHECK(test::same_bits(last.statistic, first.statistic));
    std::vector<std::uint8_t> saved(bdd::snapshot_size(*d));
    REQUIRE(bdd::save_snapshot(*d, saved.data(), saved.size()) == bdd::snapshot_status::ok);
    d->reset();
    REQUIRE(bdd::restore_snapshot(*d, saved.data(), saved.size()) == bdd::snapshot_status::ok);
    CHECK(d->alarm().sample == first.sample);
  }
}
