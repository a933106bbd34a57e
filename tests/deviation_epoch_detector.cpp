// SPDX-License-Identifier: MIT
// tests/deviation_epoch_detector.cpp -- bdd::deviation_epoch_detector: fed the tabular deviations it
// is the tabular epoch detector bit for bit (statuses, windows, latch and record, check()), at
// compile-time and run-time counts; references; refusals; snapshots that continue the stream.
#include <doctest/doctest.h>

#include <bdd/deviation_epoch_detector.hpp>
#include <bdd/snapshot.hpp>
#include <cstdint>
#include <memory>
#include <vector>

#include "support.hpp"

using bdd::q16_16;
using bdd::status;

namespace {

template <typename Value>
Value v(double x) {
  return test::from_double<Value>(x);
}

bdd::sequential_options options() {
  bdd::sequential_options o;
  o.alpha = 0.05;
  o.sigma = 1.0;
  return o;
}

// The tabular epoch detector and the deviation one on the same random stream (a drift in one cell
// from sample `drift_from`), every status, latch and record compared, check() every few samples.
// `tables`: a detector configured as `tab` was, whose Q-hat and gamma * V-hat (rounded as the epoch
// detector's) form d.
template <typename Tabular, typename Deviation, typename Tables>
void side_by_side(Tabular& tab, Deviation& dev, const Tables& tables, std::uint64_t seed, int samples, int drift_from) {
  using Value = typename Tabular::value_type;
  test::rng g(seed);
  const std::size_t states = tab.state_count(), actions = tab.action_count();
  for (int k = 0; k < samples; ++k) {
    const std::size_t x = g.below(states), u = g.below(actions + (k % 211 == 0 ? 1 : 0)), x_next = g.below(states);
    double reward = g.uniform(-1.0, 1.0);
    if (k >= drift_from && x == 1 && u == 0) reward -= 2.0;
    Value r = v<Value>(reward);
    if (k % 97 == 0) r = bdd::numeric_traits<Value>::nan();
    Value d = r;
    if (u < actions && !bdd::numeric_traits<Value>::is_nan(r)) {
      if constexpr (bdd::is_fixed_v<Value>) {
        const std::int64_t raw =
            std::int64_t{tables.q_hat(x, u).raw()} - r.raw() - std::int64_t{tables.discounted_value(x_next).raw()};
        d = Value::from_raw(static_cast<std::int32_t>(raw));
      } else {
        d = (tables.q_hat(x, u) - r) - tables.discounted_value(x_next);
      }
    }
    CAPTURE(k);
    REQUIRE(tab.update(x, u, r, x_next) == dev.update(u < actions ? x * actions + u : states * actions, d));
    REQUIRE(tab.breached() == dev.breached());
    const auto a = tab.alarm();
    const auto b = dev.alarm();
    REQUIRE(a.raised == b.raised);
    if (a.raised) {
      REQUIRE(a.sample == b.sample);
      REQUIRE(a.window == b.window);
      REQUIRE(a.bank == b.bank);
      REQUIRE(a.x * actions + a.u == b.cell);
      REQUIRE(a.sign == b.sign);
      REQUIRE(test::same_bits(a.statistic, b.statistic));
      REQUIRE(test::same_bits(a.threshold, b.threshold));
    }
    if (k % 13 == 0) {
      const auto c = tab.check();
      const auto e = dev.check();
      REQUIRE(c.breach == e.breach);
      REQUIRE((c.x == bdd::no_cell ? bdd::no_cell : c.x * actions + c.u) == e.cell);
      REQUIRE(c.sign == e.sign);
      REQUIRE(c.cells_kept == e.cells_kept);
      REQUIRE(test::same_bits(c.statistic, e.statistic));
      REQUIRE(test::same_bits(c.threshold, e.threshold));
    }
  }
  REQUIRE(tab.samples() == dev.samples());
  REQUIRE(tab.windows_started() == dev.windows_started());
  for (std::uint8_t s = 0; s < bdd::refusal_counters; ++s) {
    REQUIRE(tab.rejections(static_cast<status>(s)) == dev.rejections(static_cast<status>(s)));
  }
}

// The clean noise of the references test: uniform in +-0.3, sub-Gaussian with sigma 0.3.
bdd::sequential_options tight() {
  bdd::sequential_options o;
  o.alpha = 0.05;
  o.sigma = 0.3;
  return o;
}

}  // namespace

TEST_CASE_TEMPLATE("deviation_epoch_detector: fed the tabular deviations it is the tabular epoch detector bit for bit",
                   Value, float, double, q16_16) {
  constexpr std::size_t S = 4, A = 3;
  double q[S][A];
  test::rng g(11);
  for (auto& row : q) {
    for (double& e : row) e = g.uniform(-0.5, 0.5);
  }
  for (const std::uint64_t w : {std::uint64_t{50}, std::uint64_t{400}}) {
    CAPTURE(w);
    auto tab = std::make_unique<bdd::epoch_detector<S, A, Value>>();
    REQUIRE(tab->configure_from_double(q, 0.5, 0.1, w, options()) == status::ok);
    auto dev = std::make_unique<bdd::deviation_epoch_detector<S * A, Value>>();
    REQUIRE(dev->configure(v<Value>((1.0 + 0.5) * 0.1), w, options()) ==
            status::ok);  // xi as the epoch detector rounds it
    auto tables = std::make_unique<bdd::detector<S, A, Value, bdd::sequential_threshold<Value>>>();
    REQUIRE(tables->configure_from_double(q, 0.5, 0.1, 0, options()) == status::ok);
    side_by_side(*tab, *dev, *tables, 7 + w, 5000, 2500);
    if (w == 400) CHECK(dev->breached());  // (W = 50: a window sees the drifting cell too rarely to tell)
  }
}

TEST_CASE_TEMPLATE("deviation_epoch_detector: a run-time count is the tabular run-time shape bit for bit", Value, float,
                   q16_16) {
  constexpr std::size_t S = 3, A = 2;
  const double q[S * A] = {0.1, -0.2, 0.3, 0.0, -0.1, 0.25};
  using T = bdd::dynamic_epoch_detector<Value>;
  using D = bdd::dynamic_deviation_epoch_detector<Value>;
  std::vector<std::uint64_t> tab_storage(T::storage_bytes(S, A) / 8 + 1), storage(D::storage_bytes(S * A) / 8 + 1);
  T tab;
  D dev;
  CHECK(dev.update(0, v<Value>(0.0)) == status::not_configured);  // before init()
  CHECK(dev.configure(v<Value>(0.1), 100, options()) == status::not_configured);
  CHECK(dev.breached());
  REQUIRE(tab.init(S, A, tab_storage.data(), tab_storage.size() * 8) == bdd::storage_status::ok);
  REQUIRE(dev.init(S * A, storage.data(), storage.size() * 8) == bdd::storage_status::ok);
  REQUIRE(tab.configure_from_double(q, 0.5, 0.1, 120, options()) == status::ok);
  CHECK(dev.configure_with_reference(nullptr, v<Value>(0.15), 120, options()) == status::bad_reference);
  REQUIRE(dev.configure(v<Value>(0.15), 120, options()) == status::ok);
  bdd::dynamic_detector<Value, bdd::sequential_threshold<Value>> tables;
  std::vector<std::uint64_t> tables_storage(decltype(tables)::storage_bytes(S, A) / 8 + 1);
  REQUIRE(tables.init(S, A, tables_storage.data(), tables_storage.size() * 8) == bdd::storage_status::ok);
  REQUIRE(tables.configure_from_double(q, 0.5, 0.1, 0, options()) == status::ok);
  side_by_side(tab, dev, tables, 99, 3000, 1500);
}

TEST_CASE_TEMPLATE("deviation_epoch_detector: references - refusals and snapshots", Value, double, q16_16) {
  using D = bdd::deviation_epoch_detector<3, Value>;
  const Value mu[3] = {v<Value>(1.0), v<Value>(-0.5), v<Value>(0.0)};
  auto d = std::make_unique<D>();
  CHECK(d->breached());  // fail closed
  CHECK(d->configure(v<Value>(0.2), 0, tight()) == status::bad_epoch_length);
  CHECK(d->configure(v<Value>(0.2), D::max_epoch_length + 1, tight()) == status::bad_epoch_length);
  CHECK(d->configure_from_double(-1.0, 200, tight()) == status::bad_bound);
  CHECK(d->configure_from_double(0.2, 0, tight()) == status::bad_epoch_length);  // W first
  bdd::sequential_options bad = tight();
  bad.alpha = 2.0;
  CHECK(d->configure(v<Value>(0.2), 200, bad) == status::bad_threshold_options);
  const Value bad_mu[3] = {v<Value>(0.0), bdd::numeric_traits<Value>::nan(), v<Value>(0.0)};
  CHECK(d->configure_with_reference(bad_mu, v<Value>(0.2), 200, tight()) == status::bad_reference);
  CHECK_FALSE(d->configured());
  REQUIRE(d->configure_with_reference(mu, v<Value>(0.2), 200, tight()) == status::ok);
  CHECK(test::same_bits(d->reference(1), mu[1]));
  CHECK(d->update(3, v<Value>(0.0)) == status::bad_cell);
  test::rng g(4);
  // clean: each cell at its reference +- 0.3
  for (int k = 0; k < 600; ++k) {
    const std::size_t cell = static_cast<std::size_t>(k % 3);
    REQUIRE(d->update(cell, v<Value>(test::to_double(mu[cell]) + g.uniform(-0.3, 0.3))) == status::ok);
  }
  CHECK_FALSE(d->breached());
  std::vector<std::uint8_t> bytes(bdd::snapshot_size<D>());
  REQUIRE(bdd::save_snapshot(*d, bytes.data(), bytes.size()) == bdd::snapshot_status::ok);
  auto twin = std::make_unique<D>(), other = std::make_unique<D>();
  REQUIRE(twin->configure_with_reference(mu, v<Value>(0.2), 200, tight()) == status::ok);
  REQUIRE(other->configure(v<Value>(0.2), 200, tight()) == status::ok);
  CHECK(bdd::restore_snapshot(*other, bytes.data(), bytes.size()) == bdd::snapshot_status::other_configuration);
  REQUIRE(bdd::restore_snapshot(*twin, bytes.data(), bytes.size()) == bdd::snapshot_status::ok);
  // the attack: cell 2 reads 1.0 over its reference; both see it at the same sample, in a fresh window
  for (int k = 0; k < 400; ++k) {
    const std::size_t cell = static_cast<std::size_t>(k % 3);
    const Value x = v<Value>(test::to_double(mu[cell]) + (cell == 2 ? 1.0 : 0.0) + g.uniform(-0.3, 0.3));
    REQUIRE(d->update(cell, x) == twin->update(cell, x));
  }
  REQUIRE(d->breached());
  CHECK(d->alarm().cell == 2);
  CHECK(d->alarm().sign == 1);
  CHECK(test::same_bits(d->alarm().reference, mu[2]));
  CHECK(twin->alarm().sample == d->alarm().sample);
  CHECK(twin->alarm().window == d->alarm().window);
  CHECK(d->alarm().window >= 2);  // not the first window: a fresh one saw the attack
  d->reset();
  CHECK_FALSE(d->breached());
  CHECK(d->samples() == 0);
}
