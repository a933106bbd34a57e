// SPDX-License-Identifier: MIT
// tests/calibration.cpp -- bdd::calibrate: the references and the bound by hand, rounding up, every
// refusal writing nothing; and by Monte Carlo on clean streams with cell-dependent means, that a
// calibrated sequential monitor's P(any false alarm) stays within alpha + alpha_c, a paper-mode one's
// at its t_c within the same with paper_bound(), while an uncalibrated one alarms and an attack is seen.
#include <doctest/doctest.h>

#include <bdd/calibration.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "support.hpp"

using bdd::q16_16;
using bdd::status;

namespace {

template <typename Value>
Value v(double x) {
  return test::from_double<Value>(x);
}

// A standard normal draw (Box-Muller) from the test generator.
double normal(test::rng& g) {
  const double u1 = 1.0 - g.uniform(), u2 = g.uniform();  // u1 in (0, 1]
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

}  // namespace

TEST_CASE_TEMPLATE("calibrate: the references are the clean means and the bound is Hoeffding's rounded up", Value,
                   float, double, q16_16) {
  bdd::deviation_detector<2, Value> clean;
  REQUIRE(clean.configure(bdd::numeric_traits<Value>::largest_threshold(), clean.max_samples()) == status::ok);
  // cell 0: 4 samples of mean 1.25; cell 1: 16 samples of mean -0.5
  for (const double d : {1.0, 1.5, 1.0, 1.5}) REQUIRE(clean.update(0, v<Value>(d)) == status::ok);
  for (int k = 0; k < 16; ++k) REQUIRE(clean.update(1, v<Value>(k % 2 == 0 ? -0.25 : -0.75)) == status::ok);
  Value reference[2];
  Value bound{};
  const bdd::calibration_options o{0.1, 0.5, 2};
  REQUIRE(bdd::calibrate(clean, o, reference, bound) == status::ok);
  CHECK(test::to_double(reference[0]) == 1.25);
  CHECK(test::to_double(reference[1]) == -0.5);
  // xi = sigma * sqrt(2 ln(2 * 2 / alpha) / 4): the cell with fewer samples decides
  const double exact = 0.5 * std::sqrt(2.0 * std::log(4.0 / 0.1) / 4.0);
  CHECK(test::to_double(bound) >= exact);
  // and no larger than the references' rounding and its own need: half an ulp of 1.25, one of xi
  const double slack = bdd::is_fixed_v<Value> ? 2.0 / 65536.0 : (sizeof(Value) == 4 ? 4e-7 : 1e-15);
  CHECK(test::to_double(bound) <= exact * (1.0 + 1e-9) + slack);
  // a configured monitor takes them as they are
  bdd::deviation_detector<2, Value, bdd::sequential_threshold<Value>> monitor;
  bdd::sequential_options so;
  so.alpha = 0.05;
  so.sigma = 0.5;
  CHECK(monitor.configure_with_reference(reference, bound, 0, so) == status::ok);
  CHECK(test::same_bits(monitor.reference(1), reference[1]));
}

TEST_CASE("calibrate: the bound is rounded up to Value and never to nearest") {
  // values that round to nearest downward
  const double q = (65536.0 + 0.25) / 65536.0;
  CHECK(test::to_double(bdd::detail::round_up<q16_16>(q)) >= q);
  CHECK(bdd::detail::round_up<q16_16>(q).raw() == 65537);
  CHECK(bdd::detail::round_up<q16_16>(1.0).raw() == 65536);  // exact values stay
  const double f = 1.0 + 0x1p-30;
  CHECK(static_cast<double>(bdd::detail::round_up<float>(f)) >= f);
  CHECK(bdd::detail::round_up<float>(f) == 1.0f + 0x1p-23f);
  CHECK(bdd::detail::round_up<float>(0.5) == 0.5f);
  CHECK(bdd::detail::round_up<double>(0.1) == 0.1);
}

TEST_CASE("calibrate: the clean run's own references are added back") {
  const double mu[2] = {3.0, -1.0};
  bdd::deviation_detector<2, double> clean;
  REQUIRE(clean.configure_with_reference_from_double(mu, 1e6, clean.max_samples()) == status::ok);
  for (int k = 0; k < 8; ++k) {
    REQUIRE(clean.update(0, 3.5) == status::ok);
    REQUIRE(clean.update(1, -1.0) == status::ok);
  }
  double reference[2];
  double bound = 0;
  REQUIRE(bdd::calibrate(clean, bdd::calibration_options{}, reference, bound) == status::ok);
  CHECK(reference[0] == 3.5);
  CHECK(reference[1] == -1.0);
}

TEST_CASE("calibrate: every refusal writes nothing") {
  using D = bdd::deviation_detector<3, q16_16>;
  D clean;
  q16_16 reference[3] = {q16_16(7), q16_16(7), q16_16(7)};
  q16_16 bound(9);
  const auto untouched = [&] {
    for (const q16_16 r : reference) REQUIRE(r.raw() == q16_16(7).raw());
    REQUIRE(bound.raw() == q16_16(9).raw());
  };
  CHECK(bdd::calibrate(clean, {}, reference, bound) == status::not_configured);
  untouched();
  REQUIRE(clean.configure(q16_16(1000)) == status::ok);
  for (int k = 0; k < 5; ++k) {
    REQUIRE(clean.update(0, q16_16(0.5)) == status::ok);
    REQUIRE(clean.update(1, q16_16(0.5)) == status::ok);
  }
  REQUIRE(clean.update(2, q16_16(0.5)) == status::ok);  // one sample only
  for (const double alpha : {0.0, 1.0, -0.5, std::numeric_limits<double>::quiet_NaN()}) {
    CHECK(bdd::calibrate(clean, {alpha, 1.0, 1}, reference, bound) == status::bad_threshold_options);
  }
  for (const double sigma : {0.0, -1.0, std::numeric_limits<double>::infinity()}) {
    CHECK(bdd::calibrate(clean, {0.05, sigma, 1}, reference, bound) == status::bad_threshold_options);
  }
  CHECK(bdd::calibrate(clean, {0.05, 1.0, 1}, static_cast<q16_16*>(nullptr), bound) == status::bad_threshold_options);
  CHECK(bdd::calibrate(clean, {0.05, 1.0, 2}, reference, bound) == status::too_few_samples);
  untouched();
  // a bound no Q16.16 monitor takes: sigma too large for the samples
  CHECK(bdd::calibrate(clean, {0.05, 1e5, 1}, reference, bound) == status::bad_bound);
  untouched();
  CHECK(bdd::calibrate(clean, {0.05, 1.0, 1}, reference, bound) == status::ok);  // min_samples 1: all have one
  CHECK(reference[2].raw() == q16_16(0.5).raw());
  // min_samples 0 is 1: an unvisited cell is never calibrated
  D sparse;
  REQUIRE(sparse.configure(q16_16(1000)) == status::ok);
  REQUIRE(sparse.update(0, q16_16(0.5)) == status::ok);
  CHECK(bdd::calibrate(sparse, {0.05, 1.0, 0}, reference, bound) == status::too_few_samples);
  CHECK(std::string(bdd::to_string(status::too_few_samples)) == "too_few_samples");
}

TEST_CASE("calibrate: a run-time count of cells calibrates as the compile-time one") {
  using dynamic = bdd::dynamic_deviation_detector<double>;
  std::vector<std::uint64_t> storage(dynamic::storage_bytes(5) / 8 + 1);
  dynamic d;
  double reference[5], fixed_reference[5], bound = 0, fixed_bound = 0;
  CHECK(bdd::calibrate(d, {}, reference, bound) == status::not_configured);  // before init()
  REQUIRE(d.init(5, storage.data(), storage.size() * 8) == bdd::storage_status::ok);
  REQUIRE(d.configure(1e6) == status::ok);
  bdd::deviation_detector<5, double> s;
  REQUIRE(s.configure(1e6) == status::ok);
  test::rng g(3);
  for (int k = 0; k < 500; ++k) {
    const std::size_t cell = g.below(5);
    const double x = g.uniform(-1.0, 1.0) + static_cast<double>(cell);
    REQUIRE(d.update(cell, x) == status::ok);
    REQUIRE(s.update(cell, x) == status::ok);
  }
  REQUIRE(bdd::calibrate(d, {}, reference, bound) == status::ok);
  REQUIRE(bdd::calibrate(s, {}, fixed_reference, fixed_bound) == status::ok);
  for (int i = 0; i < 5; ++i) CHECK(reference[i] == fixed_reference[i]);
  CHECK(bound == fixed_bound);
}

namespace {

// One trial: calibrate on a clean stream of `calibration` samples a cell, then monitor `monitored`
// clean samples (plus an attack in cell 3 from sample attack_from on, if any). Cells are visited
// round-robin (which cell does not depend on the noise). Returns whether the monitor alarmed.
struct trial_setup {
  std::size_t calibration, monitored, attack_from;
  double attack;
  bool use_references;
};
constexpr std::size_t mc_cells = 8;
constexpr double mc_sigma = 0.5;

double clean_mean(std::size_t cell) { return -1.0 + 0.3 * static_cast<double>(cell); }

template <typename Threshold>
bool run_trial(const trial_setup& s, std::uint64_t seed, std::uint64_t paper_at = 0) {
  test::rng g(seed);
  bdd::deviation_detector<mc_cells, double> clean;
  REQUIRE(clean.configure(1e6, clean.max_samples()) == status::ok);
  for (std::size_t k = 0; k < s.calibration * mc_cells; ++k) {
    const std::size_t cell = k % mc_cells;
    REQUIRE(clean.update(cell, clean_mean(cell) + mc_sigma * normal(g)) == status::ok);
  }
  double reference[mc_cells], bound = 0;
  REQUIRE(bdd::calibrate(clean, {0.05, mc_sigma, 2}, reference, bound) == status::ok);
  bdd::deviation_detector<mc_cells, double, Threshold> monitor;
  typename Threshold::options o{};
  std::uint64_t min_samples = 0;
  if constexpr (Threshold::prunes) {
    bound = bdd::paper_bound(bound, mc_cells, mc_sigma, paper_at, 0.05);
    min_samples = paper_at;
  } else {
    o.alpha = 0.05;
    o.sigma = mc_sigma;
  }
  if (s.use_references) {
    REQUIRE(monitor.configure_with_reference(reference, bound, min_samples, o) == status::ok);
  } else {
    REQUIRE(monitor.configure(bound, min_samples, o) == status::ok);
  }
  for (std::size_t k = 0; k < s.monitored; ++k) {
    const std::size_t cell = k % mc_cells;
    const double shift = cell == 3 && k >= s.attack_from ? s.attack : 0.0;
    REQUIRE(monitor.update(cell, clean_mean(cell) + shift + mc_sigma * normal(g)) == status::ok);
    if constexpr (Threshold::prunes) {
      if (k + 1 == paper_at) return monitor.check().breach;  // Algorithm 1 at t_c = paper_at
    }
  }
  return monitor.breached();
}

}  // namespace

TEST_CASE("calibrate: P(some reference is off by more than the bound) stays within alpha_c") {
  constexpr int trials = 400;
  int misses = 0;
  double worst = 0;  // the largest |mu_hat - mu| / xi seen
  for (int t = 0; t < trials; ++t) {
    test::rng g(static_cast<std::uint64_t>(90000 + t));
    bdd::deviation_detector<mc_cells, double> clean;
    REQUIRE(clean.configure(1e6, clean.max_samples()) == status::ok);
    for (std::size_t k = 0; k < 16 * mc_cells; ++k) {
      const std::size_t cell = k % mc_cells;
      REQUIRE(clean.update(cell, clean_mean(cell) + mc_sigma * normal(g)) == status::ok);
    }
    double reference[mc_cells], bound = 0;
    REQUIRE(bdd::calibrate(clean, {0.05, mc_sigma, 2}, reference, bound) == status::ok);
    double off = 0;
    for (std::size_t i = 0; i < mc_cells; ++i) off = std::fmax(off, std::fabs(reference[i] - clean_mean(i)));
    misses += off > bound;
    worst = std::fmax(worst, off / bound);
  }
  MESSAGE("references off by more than xi in " << misses << "/" << trials << " trials; the largest error " << worst
                                               << " xi");
  CHECK(misses <= 20 + 13);  // alpha_c = 0.05: 20 expected at most, + 3 standard deviations
  CHECK(worst > 0.3);        // xi is not absurdly loose either: some trial comes within a factor 3
}

TEST_CASE("calibrate: a calibrated sequential monitor's P(any false alarm) stays within alpha + alpha_c") {
  constexpr int trials = 300;
  int false_alarms = 0, uncalibrated_alarms = 0, detected = 0;
  for (int t = 0; t < trials; ++t) {
    const auto seed = static_cast<std::uint64_t>(1000 + t);
    false_alarms += run_trial<bdd::sequential_threshold<double>>({64, 4000, 0, 0.0, true}, seed);
    if (t < 50) {
      uncalibrated_alarms += run_trial<bdd::sequential_threshold<double>>({64, 4000, 0, 0.0, false}, seed);
      detected += run_trial<bdd::sequential_threshold<double>>({64, 4000, 1000, 1.0, true}, seed);
    }
  }
  MESSAGE("false alarms " << false_alarms << "/" << trials << ", uncalibrated " << uncalibrated_alarms
                          << "/50, attacks (+1 in one cell) seen " << detected << "/50");
  // alpha + alpha_c = 0.10: 30 expected at most; 30 + 3 binomial standard deviations (5.2)
  CHECK(false_alarms <= 45);
  CHECK(uncalibrated_alarms == 50);  // means up to 1.1 away from 0: the test is not vacuous
  CHECK(detected >= 45);
}

TEST_CASE("calibrate: paper mode with paper_bound keeps P(false alarm at its t_c) within alpha + alpha_c") {
  constexpr int trials = 300;
  constexpr std::uint64_t t_c = 2000;
  int false_alarms = 0, detected = 0;
  for (int t = 0; t < trials; ++t) {
    const auto seed = static_cast<std::uint64_t>(5000 + t);
    false_alarms += run_trial<bdd::paper_threshold<double>>({64, t_c, 0, 0.0, true}, seed, t_c);
    if (t < 50) detected += run_trial<bdd::paper_threshold<double>>({64, t_c, 0, 1.5, true}, seed, t_c);
  }
  MESSAGE("paper mode at t_c = " << t_c << ": false alarms " << false_alarms << "/" << trials
                                 << ", attacks (+1.5 in one cell) seen " << detected << "/50");
  CHECK(false_alarms <= 45);
  CHECK(detected >= 45);
  CHECK(std::isnan(bdd::paper_bound(0.1, 0, 1.0, 100, 0.05)));
  CHECK(std::isnan(bdd::paper_bound(0.1, 4, 1.0, 100, 1.0)));
  CHECK(bdd::paper_bound(0.1, 4, 1.0, 100, 0.05) > bdd::paper_bound(0.1, 4, 1.0, 10000, 0.05));
  // by hand: m = floor(100 / 8) + 1 = 13, delta = sqrt(2 ln(8 / 0.05) / 13)
  const double expected = 0.1 + std::sqrt(2.0 * std::log(8.0 / 0.05) / 13.0);
  CHECK(bdd::paper_bound(0.1, 4, 1.0, 100, 0.05) >= expected);
  CHECK(bdd::paper_bound(0.1, 4, 1.0, 100, 0.05) <= expected * (1.0 + 1e-9));
}
