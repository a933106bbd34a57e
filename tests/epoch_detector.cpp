// SPDX-License-Identifier: MIT
// tests/epoch_detector.cpp -- the two-bank epoch detector: window schedule, bounded delay for a late
// attack where the cumulative detector is diluted, false alarms across many windows, bad input.
#include <doctest/doctest.h>

#include <bdd/epoch_detector.hpp>
#include <bdd/snapshot.hpp>
#include <cmath>
#include <cstring>

#include "support.hpp"

using bdd::status;

namespace {
// A 2x2 problem with Q = 0, gamma = 0, so d = -r. Before `attack_at` every cell's mean is 0, after
// it cell (0, 0) drifts by `drift`; noise is uniform in [-1, 1].
struct late_attack {
  std::uint64_t attack_at;
  double drift;
  test::rng g;
  double next_reward(std::uint64_t t, std::size_t cell) {
    const double mean = t >= attack_at && cell == 0 ? drift : 0.0;
    return -(mean + g.uniform(-1.0, 1.0));
  }
};
const double zero_q[2][2] = {};
}  // namespace

TEST_CASE("epoch detector: banks restart in turn every W samples - each window at its share of alpha") {
  bdd::epoch_detector<2, 2, double> d;
  bdd::sequential_options o;
  o.sigma = 1.0;
  REQUIRE(d.configure_from_double(zero_q, 0.0, 0.1, 100, o) == status::ok);
  CHECK(d.windows_started() == 2);
  for (int t = 1; t <= 100; ++t) REQUIRE(d.update(0, 0, 0.0, 0) == status::ok);
  CHECK(d.windows_started() == 3);  // bank 1 restarted at W
  CHECK(d.bank_samples(0) == 100);
  CHECK(d.bank_samples(1) == 0);
  for (int t = 1; t <= 100; ++t) REQUIRE(d.update(0, 0, 0.0, 0) == status::ok);
  CHECK(d.windows_started() == 4);  // bank 0 at 2W
  CHECK(d.bank_samples(0) == 0);
  CHECK(d.bank_samples(1) == 100);
  CHECK(d.check().samples == 100);
  // later windows are tested at a smaller share of alpha: higher thresholds
  const double early = d.bank_threshold(1).radius_at_bucket(4);
  for (int t = 1; t <= 2000; ++t) REQUIRE(d.update(0, 0, 0.0, 0) == status::ok);
  CHECK(d.bank_threshold(1).radius_at_bucket(4) > early);
  CHECK(d.update(2, 0, 0.0, 0) == status::bad_state);
  CHECK(d.rejections(status::bad_state) == 1);
  CHECK(d.samples() == 2200);
  CHECK(d.configure_from_double(zero_q, 0.0, 0.1, 0, o) == status::bad_epoch_length);
}

TEST_CASE("epoch detector: a late attack is caught within a bounded delay - the cumulative test is diluted") {
  // 20 streams: clean for 200,000 samples, then cell (0,0) drifts by 0.4 beyond xi = 0.1.
  int epoch_caught = 0, cumulative_caught = 0;
  std::uint64_t worst_delay = 0;
  constexpr std::uint64_t attack_at = 200000, horizon = 230000, window = 5000;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    bdd::sequential_options o;
    o.sigma = 1.0;
    o.alpha = 0.05;
    bdd::epoch_detector<2, 2, double> epoch;
    REQUIRE(epoch.configure_from_double(zero_q, 0.0, 0.1, window, o) == status::ok);
    auto cumulative =
        bdd::detector<2, 2, double, bdd::sequential_threshold<double>>::from_double(zero_q, 0.0, 0.1, 0, o);
    late_attack s{attack_at, 0.5, test::rng(seed)};
    std::uint64_t refused = 0;
    for (std::uint64_t t = 0; t < horizon; ++t) {
      const std::size_t cell = s.g.below(4);
      const double r = s.next_reward(t, cell);
      refused += epoch.update(cell / 2, cell % 2, r, 0) != status::ok;
      refused += cumulative.update(cell / 2, cell % 2, r, 0) != status::ok;
    }
    REQUIRE(refused == 0);
    if (epoch.breached() && epoch.alarm().sample > attack_at) {
      ++epoch_caught;
      worst_delay = std::max(worst_delay, epoch.alarm().sample - attack_at);
    }
    cumulative_caught += cumulative.breached() ? 1 : 0;
    CHECK_FALSE((epoch.breached() && epoch.alarm().sample <= attack_at));  // no false alarm before it
  }
  MESSAGE("late attack: epoch caught " << epoch_caught << "/20 (worst delay " << worst_delay << "), cumulative "
                                       << cumulative_caught << "/20");
  CHECK(epoch_caught == 20);
  CHECK(worst_delay <= 2 * window);  // a fresh window starts within W and then needs < W samples here
  CHECK(cumulative_caught <= 2);     // 30,000 attacked samples after 200,000 clean ones: diluted
}

TEST_CASE("epoch detector: no false alarm over many windows at |mean| = xi") {
  int alarms = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    bdd::sequential_options o;
    o.sigma = 1.0;
    o.alpha = 0.1;
    bdd::epoch_detector<2, 2, double> d;
    REQUIRE(d.configure_from_double(zero_q, 0.0, 0.2, 2000, o) == status::ok);
    test::rng g(seed + 1000);
    std::uint64_t refused = 0;
    for (int t = 0; t < 100000 && !d.breached(); ++t) {  // 50 windows
      const std::size_t cell = g.below(4);
      refused += d.update(cell / 2, cell % 2, -((cell % 2 ? 0.2 : -0.2) + g.uniform(-1.0, 1.0)), 0) != status::ok;
    }
    REQUIRE(refused == 0);
    alarms += d.breached() ? 1 : 0;
  }
  // P(any false alarm) <= 0.1 per stream; 40 streams: <= 4 expected at most, allow 3 sigma (~5.7)
  CHECK(alarms <= 9);
}

TEST_CASE("epoch detector: window n is tested at exactly alpha / (n (n + 1)) of the budget") {
  // Against the radius computed plainly with <cmath>, for each window as the banks take them in turn:
  // bank 0 window 1, bank 1 window 2, then at every W one bank restarts with the next window.
  constexpr double alpha = 0.05, sigma = 1.5, rho = 64.0;
  constexpr std::uint64_t w = 10;
  bdd::epoch_detector<2, 2, double> d;
  bdd::sequential_options o;
  o.alpha = alpha;
  o.sigma = sigma;
  o.rho_samples = rho;
  REQUIRE(d.configure_from_double(zero_q, 0.0, 0.1, w, o) == status::ok);
  const auto expected_radius = [&](double n, unsigned k) {
    const double a = alpha / (n * (n + 1.0)) / 4.0, t = std::ldexp(1.0, static_cast<int>(k));
    const double v = sigma * sigma * t, r = sigma * sigma * rho;
    return std::sqrt((v + r) * std::log((v + r) / (r * a * a))) / t;
  };
  std::uint64_t window_of[2] = {1, 2};
  for (std::uint64_t n = 3; n <= 12; ++n) {
    for (unsigned b = 0; b < 2; ++b) {
      for (unsigned k : {0u, 5u, 31u}) {
        CAPTURE(b);
        CAPTURE(k);
        CAPTURE(window_of[b]);
        const double want = expected_radius(static_cast<double>(window_of[b]), k);
        CHECK(std::fabs(d.bank_threshold(b).radius_at_bucket(k) - want) <= 1e-12 * want);
      }
    }
    for (std::uint64_t t = 0; t < w; ++t) REQUIRE(d.update(0, 0, 0.0, 0) == status::ok);
    REQUIRE(d.windows_started() == n);
    window_of[n % 2 == 1 ? 1 : 0] = n;  // window 3 on bank 1 (at W), window 4 on bank 0 (at 2W), ...
  }
}

TEST_CASE("epoch detector: the alarm record is frozen at the first alarm of either bank") {
  bdd::epoch_detector<2, 2, double> d;
  bdd::sequential_options o;
  o.sigma = 1.0;
  REQUIRE(d.configure_from_double(zero_q, 0.0, 0.1, 50, o) == status::ok);
  std::uint64_t t = 0;
  while (!d.breached() && t < 1000) {
    REQUIRE(d.update(0, 0, -3.0, 0) == status::ok);
    ++t;
  }
  REQUIRE(d.breached());
  const auto first = d.alarm();
  CHECK(first.sample == t);
  CHECK(first.x == 0);
  CHECK(first.u == 0);
  // both banks go on alarming on a far larger deviation elsewhere; the record keeps the first
  for (int k = 0; k < 300; ++k) REQUIRE(d.update(1, 1, 50.0, 0) == status::ok);
  CHECK(d.alarm().sample == first.sample);
  CHECK(d.alarm().window == first.window);
  CHECK(d.alarm().bank == first.bank);
  CHECK(d.alarm().x == 0);
  CHECK(d.alarm().statistic == first.statistic);
}

TEST_CASE("epoch detector: an alarm on a window's last sample records that sample - the countdown reads 0 there") {
  // The first alarm of a stream that starts attacked comes at the same sample for every W past it
  // (no restart before it, the same thresholds); with W equal to that sample it is bank 1's window's
  // last, where update() has counted the countdown down to 0 before the banks' tests.
  bdd::sequential_options o;
  o.sigma = 1.0;
  const auto first_alarm = [&](std::uint64_t w, bdd::epoch_alarm_record<double>& record) {
    bdd::epoch_detector<2, 2, double> d;
    REQUIRE(d.configure_from_double(zero_q, 0.0, 0.1, w, o) == status::ok);
    std::uint64_t t = 0;
    while (!d.breached() && t < 1000) {
      REQUIRE(d.update(0, 0, -3.0, 0) == status::ok);
      ++t;
    }
    REQUIRE(d.breached());
    record = d.alarm();
    CHECK(d.samples() == t);
    return t;
  };
  bdd::epoch_alarm_record<double> a{}, at_window_end{};
  const std::uint64_t t0 = first_alarm(1000, a);
  REQUIRE(t0 > 1);
  CHECK(a.sample == t0);
  REQUIRE(first_alarm(t0, at_window_end) == t0);
  CHECK(at_window_end.sample == t0);
  CHECK(at_window_end.window == a.window);
  CHECK(at_window_end.bank == a.bank);
  CHECK(at_window_end.statistic == a.statistic);
}

TEST_CASE("epoch detector: W is at most max_visits / 2 - so that no window of 2W samples can fill a counter") {
  using E = bdd::epoch_detector<2, 2, double>;
  constexpr std::uint64_t largest = E::detector_type::max_visits / 2;
  bdd::sequential_options o;
  o.sigma = 1.0;
  E d;
  CHECK(d.configure_from_double(zero_q, 0.0, 0.1, largest, o) == status::ok);
  CHECK(d.epoch_length() == largest);
  CHECK(d.configure_from_double(zero_q, 0.0, 0.1, largest + 1, o) == status::bad_epoch_length);
  CHECK(d.epoch_length() == largest);  // the refusal changed nothing
  CHECK(d.configure_from_double(zero_q, 0.0, 0.1, 0, o) == status::bad_epoch_length);
}

TEST_CASE_TEMPLATE(
    "epoch detector: a restart swaps in a bank prepared step by step - clear cells and its window's table", Value,
    float, double, bdd::q16_16) {
  // After every restart the new window's bank must hold what a restart done at once would give: no
  // visits from before (checked against counts kept here) and the table of its window n, bit for
  // bit. W from 1 (everything in one sample) to 200, beyond the job's max_steps for its top bucket
  // (one step a sample), and 100 (two steps a sample).
  using traits = bdd::numeric_traits<Value>;
  constexpr std::size_t states = 3, actions = 2, cells = states * actions;
  const double q[states][actions] = {{0.5, 1.0}, {0.0, 2.0}, {1.5, 0.25}};
  bdd::sequential_options o;
  o.alpha = 0.01;
  o.sigma = 0.7;
  bdd::sequential_threshold<Value> reference;
  REQUIRE(reference.configure(traits::to_double(traits::from_double(0.3)), cells, o) == status::ok);
  using table = bdd::detail::window_table_steps<Value>;
  static_assert(table::max_steps(8) < 200 && table::max_steps(7) > 100);  // the buckets of 400 and 200
  for (const std::uint64_t w : {std::uint64_t{1}, std::uint64_t{2}, std::uint64_t{7}, std::uint64_t{50},
                                std::uint64_t{100}, std::uint64_t{200}}) {
    CAPTURE(w);
    bdd::epoch_detector<states, actions, Value> e;
    REQUIRE(e.configure_from_double(q, 0.0, 0.3, w, o) == status::ok);
    test::rng g(w);
    std::uint32_t counts[2][cells] = {};
    std::uint64_t window_of[2] = {1, 2};
    int restarts = 0;
    for (std::uint64_t t = 0; t < 4 * w + 3; ++t) {
      const std::size_t x = g.below(states), u = g.below(actions);
      REQUIRE(e.update(x, u, traits::from_double(g.uniform(-1.0, 1.0)), g.below(states)) == status::ok);
      for (unsigned b = 0; b < 2; ++b) counts[b][x * actions + u] += 1;
      const unsigned restarted = e.bank_samples(0) == 0 ? 0u : (e.bank_samples(1) == 0 ? 1u : 2u);
      if (restarted < 2) {
        ++restarts;
        for (std::uint32_t& c : counts[restarted]) c = 0;
        window_of[restarted] = e.windows_started();
        bdd::sequential_threshold<Value> want = reference;
        test::window_table(want, static_cast<double>(window_of[restarted]),
                           bdd::detail::highest_bit(static_cast<std::uint32_t>(2 * w)));
        const auto& now = e.bank_threshold(restarted);
        REQUIRE(now.first_testable_bucket() == want.first_testable_bucket());
        for (unsigned k = 0; k < 32; ++k) {
          const std::uint32_t visits = std::uint32_t{1} << k;
          REQUIRE(test::same_bits(now.threshold(visits, Value{}), want.threshold(visits, Value{})));
        }
      }
      const unsigned older = e.bank_samples(0) >= e.bank_samples(1) ? 0u : 1u;
      for (std::size_t i = 0; i < cells; ++i) REQUIRE(e.visits(i / actions, i % actions) == counts[older][i]);
    }
    CHECK(restarts == static_cast<int>((4 * w + 3) / w));  // one every W samples
  }
}

TEST_CASE("epoch detector: check() and mean() read the bank that has run longer - bank 1 after bank 0 restarts") {
  // W = 10: bank 1 restarts at 10, bank 0 at 20. At 25 samples bank 1 (15 samples) is the older one.
  // Before the first restart both hold the same samples but test at different shares (windows 1, 2):
  // bank 0 is the one reported.
  const double q[2][1] = {};
  bdd::sequential_options o;
  o.sigma = 0.5;
  bdd::epoch_detector<2, 1, double> e;
  REQUIRE(e.configure_from_double(q, 0.0, 0.1, 10, o) == status::ok);
  using seq = bdd::detector<2, 1, double, bdd::sequential_threshold<double>>;
  seq from_ten;  // the samples from the tenth on: bank 1's since its restart
  REQUIRE(from_ten.configure_from_double(q, 0.0, 0.1, 0, o) == status::ok);
  for (std::size_t t = 0; t < 25; ++t) {
    const double r = t < 10 ? -0.05 : 0.02 * static_cast<double>(t % 3);
    REQUIRE(e.update(t % 2, 0, r, 0) == status::ok);
    if (t >= 10) REQUIRE(from_ten.update(t % 2, 0, r, 0) == status::ok);
    if (t == 5) {
      const auto v = e.check();
      CHECK(test::same_bits(v.threshold, e.bank_threshold(0).threshold(e.visits(v.x, v.u), v.bound)));
      CHECK_FALSE(test::same_bits(v.threshold, e.bank_threshold(1).threshold(e.visits(v.x, v.u), v.bound)));
    }
  }
  REQUIRE(e.bank_samples(1) == 15);
  REQUIRE(e.bank_samples(0) == 5);
  for (std::size_t x = 0; x < 2; ++x) {
    CHECK(e.visits(x, 0) == from_ten.visits(x, 0));
    CHECK(test::same_bits(e.mean(x, 0), from_ten.mean(x, 0)));
  }
  CHECK(e.check().samples == 15);
}

TEST_CASE(
    "epoch detector: configure fails closed for the last window - options that alarm in window 2 but not at n = 2^64 "
    "are refused") {
  // Search sigma for options under which a cell can alarm within 2W visits in window 2 but not in
  // the last window a deployment can reach; configure must refuse them.
  const double q[1][1] = {};
  const std::uint64_t w = 4;
  bool found = false;
  for (double sigma = 1.0; sigma < 1e6 && !found; sigma *= 1.05) {
    bdd::sequential_options o;
    o.sigma = sigma;
    bdd::detector<1, 1, bdd::q16_16, bdd::sequential_threshold<bdd::q16_16>> d;
    if (d.configure_from_double(q, 0.0, 0.1, 0, o) != status::ok) break;
    auto early = d.threshold_policy(), last = d.threshold_policy();
    test::window_table(early, 2.0, bdd::detail::highest_bit(2 * w));
    test::window_table(last, 0x1p64, bdd::detail::highest_bit(2 * w));
    if (!early.alarms_within(2 * w) || last.alarms_within(2 * w)) continue;
    found = true;
    bdd::epoch_detector<1, 1, bdd::q16_16> e;
    CHECK(e.configure_from_double(q, 0.0, 0.1, w, o) == status::bad_threshold_options);
  }
  CHECK(found);
}

TEST_CASE_TEMPLATE("epoch detector: reset() continues as a detector configured afresh - bit for bit", Value, float,
                   double, bdd::q16_16) {
  // One detector runs a stream past several windows and an alarm, then reset(); another is
  // configured afresh. On the same second stream both give the same statuses, alarm records,
  // verdicts and snapshot bytes at every sample. reset() keeps the configuration and clears the
  // refusal counts; unconfigured it only clears the counts.
  using traits = bdd::numeric_traits<Value>;
  constexpr std::size_t states = 3, actions = 2;
  const double q[states][actions] = {{0.5, 1.0}, {0.0, 2.0}, {1.5, 0.25}};
  bdd::sequential_options o;
  o.sigma = 0.5;
  constexpr std::uint64_t w = 40;
  bdd::epoch_detector<states, actions, Value> used, fresh, never;
  REQUIRE(used.configure_from_double(q, 0.0, 0.3, w, o) == status::ok);
  REQUIRE(fresh.configure_from_double(q, 0.0, 0.3, w, o) == status::ok);
  test::rng g(7);
  for (int t = 0; t < 500; ++t) {  // a spoofed cell: the alarm, then more windows
    const std::size_t x = g.below(states), u = g.below(actions);
    const double r = x == 1 && u == 0 ? -5.0 : g.uniform(-0.2, 0.2);
    REQUIRE(used.update(x, u, traits::from_double(r), g.below(states)) == status::ok);
  }
  REQUIRE(used.update(states, 0, Value{}, 0) == status::bad_state);
  REQUIRE(used.breached());
  REQUIRE(used.windows_started() > 3);
  used.reset();
  CHECK(used.configured());
  CHECK_FALSE(used.breached());
  CHECK(used.samples() == 0);
  CHECK(used.windows_started() == 2);
  CHECK(used.rejections(status::bad_state) == 0);
  std::uint8_t a[bdd::snapshot_size<decltype(used)>()], b[sizeof a];
  for (int t = 0; t < 300; ++t) {
    const std::size_t x = g.below(states), u = g.below(actions), x_next = g.below(states);
    const Value r = traits::from_double(x == 2 && u == 1 && t > 150 ? 4.0 : g.uniform(-0.2, 0.2));
    REQUIRE(used.update(x, u, r, x_next) == fresh.update(x, u, r, x_next));
    REQUIRE(used.breached() == fresh.breached());
    REQUIRE(used.windows_started() == fresh.windows_started());
    const auto ra = used.alarm(), rb = fresh.alarm();
    REQUIRE((ra.raised == rb.raised && ra.sample == rb.sample && ra.window == rb.window && ra.bank == rb.bank &&
             ra.x == rb.x && ra.u == rb.u && ra.sign == rb.sign && test::same_bits(ra.statistic, rb.statistic) &&
             test::same_bits(ra.threshold, rb.threshold)));
    const auto va = used.check(), vb = fresh.check();
    REQUIRE((va.breach == vb.breach && va.x == vb.x && va.u == vb.u && va.samples == vb.samples &&
             test::same_bits(va.statistic, vb.statistic)));
    REQUIRE(bdd::save_snapshot(used, a, sizeof a) == bdd::snapshot_status::ok);
    REQUIRE(bdd::save_snapshot(fresh, b, sizeof b) == bdd::snapshot_status::ok);
    REQUIRE(std::memcmp(a, b, sizeof a) == 0);
  }
  CHECK(fresh.breached());  // the second stream's spoofed cell alarmed in both
  CHECK_FALSE(never.configured());
  REQUIRE(never.update(0, 0, Value{}, 0) == status::not_configured);
  never.reset();
  CHECK(never.rejections(status::not_configured) == 0);
  CHECK_FALSE(never.configured());
  CHECK(never.update(0, 0, Value{}, 0) == status::not_configured);
}
