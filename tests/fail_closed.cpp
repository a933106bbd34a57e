// SPDX-License-Identifier: MIT
// tests/fail_closed.cpp -- a configuration the detector accepts can always alarm. For random
// configurations over the whole range of every parameter (and at their edges), in every mode and
// Value type: either configure refuses, or a stream whose deviation exceeds every threshold raises
// the latched alarm. Plus the sequential options that once configured a detector into silence.
#include <doctest/doctest.h>

#include <bdd/detector.hpp>
#include <bdd/epoch_detector.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include "support.hpp"

using bdd::q16_16;
using bdd::status;
using access = bdd::detail::detector_test_access;

namespace {

// The largest reward magnitude Value accepts.
template <typename Value>
Value largest_reward() {
  if constexpr (bdd::is_fixed_v<Value>) {
    return Value::from_raw(Value::raw_max - 1);
  } else {
    return std::nextafter(static_cast<Value>(0x1p64), Value(0));
  }
}

// A positive double spread evenly in log scale over [2^lo, 2^hi] (subnormals included when lo < -1022).
double log_uniform(test::rng& g, double lo, double hi) { return std::exp2(g.uniform(lo, hi)); }

template <std::size_t S, std::size_t A>
struct random_config {
  double q[S][A];
  double gamma, epsilon_bar;
  std::uint64_t min_samples;
  bdd::sequential_options options;
};

// Every parameter over its whole range, with its edges drawn often.
template <typename Value, std::size_t S, std::size_t A>
random_config<S, A> draw_config(test::rng& g, std::uint64_t max_samples) {
  random_config<S, A> c{};
  const double q_range = bdd::is_fixed_v<Value> ? 14.0 : 62.0;  // log2 of the largest magnitude drawn
  for (auto& row : c.q) {
    for (double& e : row) e = g.uniform() < 0.2 ? 0.0 : (g.uniform() < 0.5 ? -1 : 1) * log_uniform(g, -20, q_range);
  }
  const double gammas[] = {0.0, 1.0, 1e-300, 0.999999};
  c.gamma = g.uniform() < 0.5 ? gammas[g.below(4)] : g.uniform();
  const double top = bdd::is_fixed_v<Value> ? 15 : 64;  // log2 of the largest epsilon_bar drawn: past the limit
  c.epsilon_bar = g.uniform() < 0.1 ? 0.0 : log_uniform(g, g.uniform() < 0.2 ? -1074 : -30, top);
  const std::uint64_t warm_ups[] = {0, 1, max_samples / 2, max_samples - 1, max_samples, max_samples + 1, ~0ull};
  c.min_samples = g.uniform() < 0.5 ? warm_ups[g.below(7)] : static_cast<std::uint64_t>(g.uniform() * 1e6);
  c.options.alpha = g.uniform() < 0.1 ? std::nextafter(1.0, 0.0) : log_uniform(g, -1074, -0.001);
  c.options.sigma = log_uniform(g, -1074, 1023);
  c.options.rho_samples = log_uniform(g, -1074, 1023);
  return c;
}

// The sample of cell (x, u) whose deviation is largest in magnitude: next state 0 and a reward at the
// edge of the accepted range, of the sign opposite to Q-hat(x,u) - gamma*V-hat(0).
template <typename Detector>
typename Detector::value_type strongest_reward(const Detector& d, std::size_t x, std::size_t u) {
  using Value = typename Detector::value_type;
  const double drift = test::to_double(d.q_hat(x, u)) - test::to_double(d.discounted_value(0));
  const Value r = largest_reward<Value>();
  return drift >= 0 ? -r : r;
}

// D of a cell after `visits` copies of its strongest sample, as the cell would hold it.
template <typename Detector>
typename Detector::accumulator_type strongest_sum(const Detector& d, std::size_t x, std::size_t u,
                                                  std::uint32_t visits) {
  using Value = typename Detector::value_type;
  const Value r = strongest_reward(d, x, u);
  if constexpr (bdd::is_fixed_v<Value>) {
    const std::int64_t dev = std::int64_t{d.q_hat(x, u).raw()} - r.raw() - d.discounted_value(0).raw();
    return bdd::wide_accumulator<Value::frac_bits>::from_raw(dev * static_cast<std::int64_t>(visits));
  } else {
    const Value dev = d.q_hat(x, u) - r - d.discounted_value(0);
    typename Detector::accumulator_type a{};
    if constexpr (std::is_same_v<Value, float>) {
      a.sum = static_cast<float>(static_cast<double>(dev) * visits);
    } else {
      a = dev * visits;
    }
    return a;
  }
}

// Brings an accepted detector to the sample at which it must alarm: t_c one short of what the latch
// waits for (min_samples, and in sequential mode the first visit count whose bucket has a threshold),
// every visited cell as if it had seen only its strongest sample; then one more such sample of cell
// (0, 0). Returns breached() after it.
template <typename Detector>
bool alarms_on_strongest_stream(Detector& d, std::uint64_t first_testable_visits) {
  constexpr std::uint32_t cap = Detector::max_visits;
  std::uint64_t before = d.min_samples() > first_testable_visits ? d.min_samples() : first_testable_visits;
  before = before > 0 ? before - 1 : 0;
  const std::uint32_t own = static_cast<std::uint32_t>(before < cap - 1u ? before : cap - 1u);
  access::set_cell(d, 0, 0, strongest_sum(d, 0, 0, own), own);
  std::uint64_t rest = before - own;  // spread over the other cells, each at most the cap
  for (std::size_t i = 1; i < Detector::cells && rest > 0; ++i) {
    const std::uint32_t n = static_cast<std::uint32_t>(rest < cap ? rest : cap);
    access::set_cell(d, i / Detector::actions, i % Detector::actions,
                     strongest_sum(d, i / Detector::actions, i % Detector::actions, n), n);
    rest -= n;
  }
  REQUIRE(rest == 0);
  REQUIRE(d.samples() == before);
  REQUIRE(d.update(0, 0, strongest_reward(d, 0, 0), 0) == status::ok);
  return d.breached();
}

template <typename Value, typename Threshold, std::size_t S, std::size_t A>
void check_accepted_configurations_alarm(std::uint64_t seed) {
  using D = bdd::detector<S, A, Value, Threshold>;
  test::rng g(seed);
  int accepted = 0, refused = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const auto c = draw_config<Value, S, A>(g, D::max_samples());
    CAPTURE(trial);
    CAPTURE(c.gamma);
    CAPTURE(c.epsilon_bar);
    CAPTURE(c.min_samples);
    CAPTURE(c.options.alpha);
    CAPTURE(c.options.sigma);
    CAPTURE(c.options.rho_samples);
    D d;
    status s;
    if constexpr (std::is_same_v<Threshold, bdd::paper_threshold<Value>>) {
      s = d.configure_from_double(c.q, c.gamma, c.epsilon_bar, c.min_samples);
    } else {
      s = d.configure_from_double(c.q, c.gamma, c.epsilon_bar, c.min_samples, c.options);
    }
    if (s != status::ok) {
      ++refused;
      CHECK_FALSE(d.configured());
      continue;
    }
    ++accepted;
    std::uint64_t first_visits = 1;
    if constexpr (!Threshold::prunes) {
      const unsigned k = d.threshold_policy().first_testable_bucket();
      REQUIRE(k < 32);
      first_visits = std::uint64_t{1} << k;
      REQUIRE(first_visits <= D::max_visits);  // a cell can reach a testable bucket
    }
    CHECK(alarms_on_strongest_stream(d, first_visits));
  }
  MESSAGE(accepted << " configurations accepted, " << refused << " refused");
  CHECK(accepted >= 300);  // both outcomes are exercised
  CHECK(refused >= 100);
}

}  // namespace

TEST_CASE_TEMPLATE("fail closed: every accepted paper-mode configuration alarms on a strong enough stream", Value,
                   float, double, q16_16) {
  check_accepted_configurations_alarm<Value, bdd::paper_threshold<Value>, 1, 1>(1);
  check_accepted_configurations_alarm<Value, bdd::paper_threshold<Value>, 3, 2>(2);
}

TEST_CASE_TEMPLATE("fail closed: every accepted sequential configuration alarms on a strong enough stream", Value,
                   float, double, q16_16) {
  check_accepted_configurations_alarm<Value, bdd::sequential_threshold<Value>, 1, 1>(3);
  check_accepted_configurations_alarm<Value, bdd::sequential_threshold<Value>, 3, 2>(4);
}

TEST_CASE_TEMPLATE("fail closed: every accepted epoch configuration alarms within two windows", Value, float, double,
                   q16_16) {
  // Real streams (the epoch detector has no test door), so windows are short: W up to 2^12.
  test::rng g(5);
  int accepted = 0, refused = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const auto c = draw_config<Value, 2, 2>(g, 1);
    const std::uint64_t window = static_cast<std::uint64_t>(log_uniform(g, 0, 12));
    CAPTURE(trial);
    CAPTURE(window);
    CAPTURE(c.options.alpha);
    CAPTURE(c.options.sigma);
    CAPTURE(c.options.rho_samples);
    bdd::epoch_detector<2, 2, Value> d;
    if (d.configure_from_double(c.q, c.gamma, c.epsilon_bar, window, c.options) != status::ok) {
      ++refused;
      continue;
    }
    ++accepted;
    bdd::detector<2, 2, Value, bdd::sequential_threshold<Value>> tables;  // for Q-hat and gamma*V-hat as stored
    REQUIRE(tables.configure_from_double(c.q, c.gamma, c.epsilon_bar, 0, c.options) == status::ok);
    const Value r = strongest_reward(tables, 0, 0);
    // Any window reaches 2W samples; from the second window on, every fresh one starts within W.
    for (std::uint64_t t = 0; t < 4 * window + 2 && !d.breached(); ++t) REQUIRE(d.update(0, 0, r, 0) == status::ok);
    CHECK(d.breached());
  }
  MESSAGE(accepted << " epoch configurations accepted, " << refused << " refused");
  CHECK(accepted >= 40);
  CHECK(refused >= 40);
}

TEST_CASE("fail closed: the sequential options that once silenced the detector now alarm or are refused") {
  using D = bdd::detector<2, 1, double, bdd::sequential_threshold<double>>;
  const double q[2][1] = {{0.0}, {0.0}};
  bdd::sequential_options o;
  SUBCASE("sigma = 1e-170: the radius vanishes, the threshold is xi (finite), and deviations of 5 alarm") {
    o.sigma = 1e-170;
    D d = D::from_double(q, 0.0, 0.1, 0, o);
    REQUIRE(d.configuration() == status::ok);
    for (int t = 0; t < 10 && !d.breached(); ++t) REQUIRE(d.update(0, 0, -5.0, 0) == status::ok);
    CHECK(d.breached());
    CHECK(std::isfinite(d.alarm().threshold));
    CHECK(d.alarm().threshold > 0.1);  // xi + r rounded up, never below the boundary
    CHECK(d.alarm().threshold <= std::nextafter(0.1, 1.0));
  }
  SUBCASE("sigma in the subnormal range with xi = 0: the threshold stays above 0, never below the boundary") {
    o.sigma = 1e-320;
    D d = D::from_double(q, 0.0, 0.0, 0, o);
    REQUIRE(d.configuration() == status::ok);
    CHECK(d.threshold_policy().threshold(1, 0.0) > 0.0);
    CHECK(d.threshold_policy().threshold(1, 0.0) < 1e-300);
    // the smallest sigma: at T = 2^31 the radius itself rounds to 0 in double, yet the threshold
    // stays above 0 (2^-1000 stands for it), never below the true boundary
    o.sigma = std::numeric_limits<double>::denorm_min();
    REQUIRE(d.configure_from_double(q, 0.0, 0.0, 0, o) == status::ok);
    CHECK(bdd::detail::mixture_radius(0x1p31, o.sigma, o.rho_samples, std::log(o.alpha / 2)) == 0.0);
    CHECK(d.threshold_policy().threshold(0x80000000u, 0.0) > 0.0);
  }
  SUBCASE("Q16.16: the top reachable bucket (2^30: max_visits < 2^31) may be the only testable one") {
    using F = bdd::detector<2, 1, q16_16, bdd::sequential_threshold<q16_16>>;
    o.sigma = 9.36e7;  // r(2^30) ~ 14,000 fits under 16,384; r(2^29) ~ 19,600 does not
    F top = F::from_double(q, 0.0, 0.1, 0, o);
    REQUIRE(top.configuration() == status::ok);
    CHECK(top.threshold_policy().first_testable_bucket() == 30);
  }
  SUBCASE("alpha / cells near the smallest double: the log of the level is finite") {
    o.alpha = 1e-320;
    D d = D::from_double(q, 0.0, 0.1, 0, o);
    REQUIRE(d.configuration() == status::ok);
    CHECK(std::isfinite(d.threshold_policy().radius_at_bucket(31)));
    for (int t = 0; t < 100 && !d.breached(); ++t) REQUIRE(d.update(0, 0, -1e6, 0) == status::ok);
    CHECK(d.breached());
  }
  SUBCASE("sigma^2 * rho * alpha^2 underflowing: tiny sigma, rho and alpha together") {
    o.sigma = 1e-200;
    o.rho_samples = 1e-200;
    o.alpha = 1e-200;
    D d = D::from_double(q, 0.0, 0.1, 0, o);
    REQUIRE(d.configuration() == status::ok);
    for (int t = 0; t < 10 && !d.breached(); ++t) REQUIRE(d.update(0, 0, -5.0, 0) == status::ok);
    CHECK(d.breached());
  }
  SUBCASE("a huge sigma beside a tiny alpha: radii beyond every bucket's reach are refused") {
    o.sigma = 1e307;
    o.alpha = 1e-300;
    CHECK(std::isinf(bdd::detail::mixture_radius(1.0, o.sigma, o.rho_samples, std::log(o.alpha / 2))));
    CHECK(D::from_double(q, 0.0, 0.1, 0, o).configuration() == status::bad_threshold_options);
    o.sigma = 1e25;  // finite radii, but even bucket 31's threshold exceeds half the reward range
    o.alpha = 0.05;
    CHECK(D::from_double(q, 0.0, 0.1, 0, o).configuration() == status::bad_threshold_options);
  }
  SUBCASE("Q16.16: a sigma whose smallest reachable threshold does not fit is refused") {
    using F = bdd::detector<2, 1, q16_16, bdd::sequential_threshold<q16_16>>;
    o.sigma = 3e5;  // r(2^30) = 3e5 * sqrt(L / 2^30) ~ 30: fits; bucket 0 does not
    F ok = F::from_double(q, 0.0, 0.1, 0, o);
    REQUIRE(ok.configuration() == status::ok);
    CHECK(ok.threshold_policy().first_testable_bucket() > 10);
    o.sigma = 1e9;  // not even at T = 2^30 (2^31 is beyond max_visits)
    CHECK(F::from_double(q, 0.0, 0.1, 0, o).configuration() == status::bad_threshold_options);
  }
}

TEST_CASE_TEMPLATE("fail closed: xi above half the reward range and an unreachable warm-up are refused", Value, float,
                   double, q16_16) {
  using D = bdd::detector<2, 2, Value>;
  const double q[2][2] = {};
  const double half = test::to_double(bdd::numeric_traits<Value>::largest_threshold());
  CHECK(D::from_double(q, 0.0, half).configuration() == status::ok);
  double above = half + std::ldexp(1.0, -16);  // one Q16.16 ulp more
  if constexpr (!bdd::is_fixed_v<Value>)
    above = static_cast<double>(std::nextafter(static_cast<Value>(half), Value(1e30)));
  CHECK(D::from_double(q, 0.0, above).configuration() == status::bad_epsilon_bar);
  CHECK(D::from_double(q, 1.0, half / 2).configuration() == status::ok);  // xi = 2 * epsilon_bar = half
  CHECK(D::from_double(q, 0.0, 0.1, D::max_samples()).configuration() == status::ok);
  CHECK(D::from_double(q, 0.0, 0.1, D::max_samples() + 1).configuration() == status::bad_min_samples);
  const Value vq[2][2] = {};
  CHECK(D(vq, Value(0), test::from_double<Value>(0.1), D::max_samples() + 1).configuration() ==
        status::bad_min_samples);
  // A refused warm-up leaves a configured detector as it was.
  D d = D::from_double(q, 0.0, 0.1, 5);
  REQUIRE(d.update(0, 0, Value(0), 0) == status::ok);
  CHECK(d.configure_from_double(q, 0.0, 0.1, std::numeric_limits<std::uint64_t>::max()) == status::bad_min_samples);
  CHECK(d.min_samples() == 5);
  CHECK(d.samples() == 1);
}

namespace {

// An unconfigured monitor reads as breached: never configured, zero-initialised in static storage,
// initialised but not configured (a run-time shape), or its configuration refused. alarm() reports the
// latch alone (not raised); a refused reconfiguration keeps the configuration it had, so then the
// detector reads as before.
template <typename Monitor>
void fails_closed_until_configured(Monitor& m) {
  const double q[2][2] = {{1.0, 0.5}, {0.25, 2.0}};
  bdd::sequential_options o;
  o.sigma = 0.5;
  const auto configure = [&](double gamma) {
    if constexpr (std::is_same_v<Monitor, bdd::epoch_detector<2, 2, typename Monitor::value_type>>) {
      return m.configure_from_double(q, gamma, 0.1, 10, o);
    } else if constexpr (Monitor::threshold_type::prunes) {
      return m.configure_from_double(q, gamma, 0.1);
    } else {
      return m.configure_from_double(q, gamma, 0.1, 0, o);
    }
  };
  CHECK_FALSE(m.configured());
  CHECK(m.breached());
  CHECK(m.check().breach);
  CHECK_FALSE(m.alarm().raised);
  CHECK(configure(1.5) == status::bad_gamma);  // refused: still unconfigured
  CHECK(m.breached());
  CHECK(m.check().breach);
  REQUIRE(configure(0.5) == status::ok);
  CHECK_FALSE(m.breached());
  CHECK_FALSE(m.check().breach);
  CHECK(configure(-1.0) == status::bad_gamma);  // a refused reconfiguration keeps the old one
  CHECK(m.configured());
  CHECK_FALSE(m.breached());
}

bdd::detector<2, 2, q16_16> static_paper;  // zero-initialised, in .bss
bdd::epoch_detector<2, 2, float> static_epoch;

}  // namespace

TEST_CASE_TEMPLATE("fail closed: an unconfigured monitor reads as breached - every kind and a refused configuration",
                   Value, float, double, q16_16) {
  bdd::detector<2, 2, Value> paper;
  fails_closed_until_configured(paper);
  bdd::detector<2, 2, Value, bdd::sequential_threshold<Value>> sequential;
  fails_closed_until_configured(sequential);
  bdd::epoch_detector<2, 2, Value> epoch;
  fails_closed_until_configured(epoch);
}

TEST_CASE("fail closed: a zero-initialised monitor in static storage reads as breached") {
  CHECK(static_paper.breached());
  CHECK(static_paper.check().breach);
  CHECK(static_epoch.breached());
  CHECK(static_epoch.check().breach);
}

TEST_CASE_TEMPLATE("fail closed: a run-time shape initialised but not configured reads as breached", Value, float,
                   double, q16_16) {
  using paper = bdd::dynamic_detector<Value>;
  std::vector<std::uint64_t> words(paper::storage_bytes(2, 2) / 8 + 1);
  paper d;
  CHECK(d.breached());  // before init too
  REQUIRE(d.init(2, 2, words.data(), words.size() * 8) == bdd::storage_status::ok);
  CHECK(d.breached());
  CHECK(d.check().breach);
  using epoch = bdd::dynamic_epoch_detector<Value>;
  std::vector<std::uint64_t> more(epoch::storage_bytes(2, 2) / 8 + 1);
  epoch e;
  REQUIRE(e.init(2, 2, more.data(), more.size() * 8) == bdd::storage_status::ok);
  CHECK(e.breached());
  CHECK(e.check().breach);
}
