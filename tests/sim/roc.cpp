// SPDX-License-Identifier: MIT
// tests/sim/roc.cpp -- recorded streams, the CUSUM baselines, ROC curves and the ROC study.
#include <doctest/doctest.h>

#include <array>
#include <bdd/sim/experiment.hpp>
#include <bdd/sim/roc.hpp>
#include <cmath>
#include <limits>
#include <vector>

using namespace bdd::sim;

TEST_CASE("roc: the curve - its area and the threshold for a rate - by hand") {
  const std::vector<double> clean = {1, 2, 3}, attacked = {2, 4, 5};
  // Pairs (attacked, clean): 2 beats 1 and ties 2; 4 and 5 beat all three: (1 + 0.5 + 3 + 3) / 9.
  CHECK(roc_area(clean, attacked) == doctest::Approx(7.5 / 9.0));
  CHECK(roc_area(attacked, clean) == doctest::Approx(1.5 / 9.0));
  CHECK(roc_area({1, 1}, {1, 1}) == 0.5);
  const std::vector<roc_point> c = roc_curve(clean, attacked);
  // (0,0); >= 5: (0, 1/3); >= 4: (0, 2/3); >= 3: (1/3, 2/3); >= 2: (2/3, 1); >= 1: (1, 1).
  REQUIRE(c.size() == 6);
  CHECK(std::isinf(c[0].threshold));
  CHECK(c[0].p_false_alarm == 0);
  CHECK(c[0].p_detect == 0);
  const double fa[] = {0, 0, 0, 1.0 / 3, 2.0 / 3, 1}, det[] = {0, 1.0 / 3, 2.0 / 3, 2.0 / 3, 1, 1};
  for (std::size_t i = 0; i < c.size(); ++i) {
    CAPTURE(i);
    CHECK(c[i].p_false_alarm == doctest::Approx(fa[i]));
    CHECK(c[i].p_detect == doctest::Approx(det[i]));
    CHECK(c[i].detect.low <= c[i].p_detect);
    CHECK(c[i].detect.high >= c[i].p_detect);
  }
  CHECK(c[1].threshold == 5);
  CHECK(c[5].threshold == 1);
  // An interval at no success (every success) ends at 0 (1) exactly, not an ulp beside it.
  CHECK(wilson(0, 7).low == 0.0);
  CHECK(wilson(7, 7).high == 1.0);
  // A curve that does not reach (1, 1) on its own scores is closed there.
  CHECK(roc_curve({}, {1}).back().p_detect == 1);
  // At most floor(rate * n) clean scores above the threshold.
  const std::vector<double> five = {3, 5, 1, 4, 2};
  CHECK(threshold_for_rate(five, 0.0) == 5);
  CHECK(threshold_for_rate(five, 0.2) == 4);
  CHECK(threshold_for_rate(five, 0.39) == 4);
  CHECK(threshold_for_rate(five, 0.4) == 3);
}

TEST_CASE("roc: the pooled and per-cell CUSUM - by hand") {
  recorded_stream s;
  // Cells (x, u) with two actions: 0, 0, 1, 0.
  s.transitions = {{0, 0, 0, 0.0}, {0, 0, 0, 0.0}, {0, 1, 0, 0.0}, {0, 0, 0, 0.0}};
  const std::vector<double> td = {1.0, 1.0, -3.0, 1.0};
  // Pooled, reference 0.5: S+ = 0.5, 1, 0, 0.5; S- = 0, 0, 2.5, 1: peak 2.5, first above 0.9 at 2.
  cusum_run p = run_cusum(s, td, 2, 2, false, 0.5, 0.9);
  CHECK(p.peak == 2.5);
  CHECK(p.alarm_sample == 2);
  // Per cell: cell 0 sees 1, 1, 1 (S+ = 0.5, 1, 1.5); cell 1 sees -3 (S- = 2.5).
  cusum_run c = run_cusum(s, td, 2, 2, true, 0.5, 1.2);
  CHECK(c.peak == 2.5);
  CHECK(c.alarm_sample == 3);
  CHECK(run_cusum(s, td, 2, 2, true, 0.5, 2.5).alarm_sample == 0);  // above the level, not at it
  // The TD error: Q-hat(x,u) - r - gamma max Q-hat(x').
  recorded_stream one;
  one.transitions = {{0, 1, 1, 0.25}};
  const std::vector<double> q = {1.0, 2.0, -1.0, 3.0};
  CHECK(td_errors(one, q, 2, 0.5) == std::vector<double>{2.0 - 0.25 - 0.5 * 3.0});
}

namespace {
experiment_config small_config() {
  experiment_config c;
  c.agent_episodes = 10;
  c.adversary_episodes = 2;
  c.detect_steps = 2000;
  c.seed = 7;
  return c;
}
}  // namespace

TEST_CASE("roc: a recorded stream replayed into any mode is what run_detection feeds its detector") {
  experiment_config c = small_config();
  const finite_mdp mdp = make_mdp(c);
  const optimal_values opt = value_iteration(mdp);
  const plant truth(mdp, c.walk);
  const trial_setup setup = prepare_trial(c, truth, opt, 3);
  for (const bool noisy : {false, true}) {
    for (const detection_mode mode : {detection_mode::paper, detection_mode::sequential, detection_mode::epoch}) {
      CAPTURE(noisy);
      CAPTURE(to_string(mode));
      experiment_config cm = c;
      cm.mode = mode;
      if (noisy) cm.noise = {reward_noise::kind::gaussian, 0.5};
      detection_request rq = make_request(cm, truth, setup.epsilon_bar * 0.5);
      rq.spoof = &setup.spoof;
      rq.schedule.type = attack_schedule::kind::asynchronous;
      rq.schedule.lag = 500;
      rng g1(99), g2(99);
      const detection_outcome direct = run_detection(rq, setup.learner.q(), g1);
      const recorded_stream stream = record_stream(rq, setup.learner.q(), g2);
      CHECK(stream.transitions.size() == rq.steps);
      CHECK(stream.first_attacked == 501);
      CHECK(g1.next() == g2.next());  // the generator advanced alike
      const detection_outcome replayed = replay_detection(rq, setup.learner.q(), stream);
      CHECK(replayed.breach == direct.breach);
      CHECK(replayed.latched == direct.latched);
      CHECK(replayed.alarm_sample == direct.alarm_sample);
      CHECK(replayed.max_abs_mean == direct.max_abs_mean);
      CHECK(replayed.threshold == direct.threshold);
      CHECK(replayed.cells_kept == direct.cells_kept);
      CHECK(replayed.first_attacked == direct.first_attacked);
    }
  }
  experiment_config q16 = c;
  q16.arith = arithmetic::q16_16;
  rng g(1);
  CHECK_THROWS(record_stream(make_request(q16, truth, setup.epsilon_bar), setup.learner.q(), g));
}

TEST_CASE("roc: the study - the heatmap's verdicts - operating points within the rate - any thread count") {
  roc_request rq;
  rq.base = small_config();
  rq.trials = 24;
  rq.false_alarm_rate = 0.1;
  rq.threads = 1;
  const roc_study one = run_roc(rq);
  rq.threads = 2;
  const roc_study two = run_roc(rq);
  REQUIRE(one.detectors.size() == std::size(roc_detectors));
  const finite_mdp mdp = make_mdp(rq.base);
  const optimal_values opt = value_iteration(mdp);
  for (std::size_t k = 0; k < one.detectors.size(); ++k) {
    const roc_result &a = one.detectors[k], &b = two.detectors[k];
    CAPTURE(to_string(a.detector));
    CHECK(a.clean == b.clean);
    CHECK(a.attacked == b.attacked);
    CHECK(a.auc == b.auc);
    CHECK(a.threshold == b.threshold);
    CHECK(a.false_alarms == b.false_alarms);
    CHECK(a.detections == b.detections);
    CHECK(a.delays == b.delays);
    // The operating point, measured by running the detector again: within the rate.
    CHECK(a.false_alarms <= 2);  // floor(0.1 * 24)
    CHECK(a.detections + a.early_alarms <= rq.trials);
    CHECK(a.auc >= 0.0);
    CHECK(a.auc <= 1.0);
    REQUIRE(a.clean.size() == rq.trials);
  }
  // The CUSUMs at k = 0, xi / 2 and xi on the same streams: a smaller reference value never lowers a
  // peak (S+ and S- only grow as k falls), stream by stream, pooled and per cell.
  const auto scores_of = [&](roc_detector d) -> const roc_result& {
    for (const roc_result& r : one.detectors) {
      if (r.detector == d) return r;
    }
    FAIL("no detector " << to_string(d));
    return one.detectors.front();
  };
  for (const auto& family : {std::array<roc_detector, 3>{roc_detector::pooled_cusum_k0,
                                                         roc_detector::pooled_cusum_k_half, roc_detector::pooled_cusum},
                             std::array<roc_detector, 3>{roc_detector::cell_cusum_k0, roc_detector::cell_cusum_k_half,
                                                         roc_detector::cell_cusum}}) {
    const roc_result &zero = scores_of(family[0]), &half = scores_of(family[1]), &full = scores_of(family[2]);
    CHECK(cusum_reference_in_xi(family[0]) == 0.0);
    CHECK(cusum_reference_in_xi(family[1]) == 0.5);
    CHECK(cusum_reference_in_xi(family[2]) == 1.0);
    for (std::size_t t = 0; t < rq.trials; ++t) {
      CHECK(zero.clean[t] >= half.clean[t]);
      CHECK(half.clean[t] >= full.clean[t]);
      CHECK(zero.attacked[t] >= half.attacked[t]);
      CHECK(half.attacked[t] >= full.attacked[t]);
    }
    CHECK(zero.clean != full.clean);  // k matters on these streams
  }
  // Paper mode's score above 1 is the heatmap's verdict at the design threshold, trial by trial.
  const roc_result& paper = one.detectors[0];
  REQUIRE(paper.detector == roc_detector::paper);
  std::uint64_t breaches = 0;
  for (std::uint64_t t = 0; t < rq.trials; ++t) {
    const trial_result r = run_trial(rq.base, mdp, opt, t);
    CHECK((paper.clean[t] > 1.0) == r.clean.breach);
    CHECK((paper.attacked[t] > 1.0) == r.attacked.breach);
    breaches += r.attacked.breach ? 1u : 0u;
  }
  CHECK(breaches > 0);  // the point is one where the comparison means something
  CHECK(breaches < rq.trials);
}

TEST_CASE("roc: a sequential score is the scale where the library's detector falls silent") {
  experiment_config c = small_config();
  c.mode = detection_mode::sequential;
  const finite_mdp mdp = make_mdp(c);
  const optimal_values opt = value_iteration(mdp);
  const plant truth(mdp, c.walk);
  roc_request rq;
  rq.base = c;
  rq.trials = 4;
  const roc_study study = run_roc(rq);
  const roc_result& seq = study.detectors[1];
  REQUIRE(seq.detector == roc_detector::sequential);
  const double resolution = (std::log2(roc_scale_max) - std::log2(roc_scale_min)) / std::exp2(roc_bisection_steps);
  std::size_t inside = 0;
  for (std::uint64_t t = 0; t < rq.trials; ++t) {
    const trial_setup setup = prepare_trial(c, truth, opt, t);
    const double sigma = sigma_bound(mdp, setup.learner.q());
    detection_request r = make_request(c, truth, setup.epsilon_bar);
    r.spoof = &setup.spoof;
    r.schedule = c.attack;
    rng g(attack_stream(c.seed, c.agent_episodes, c.adversary_episodes, t));
    const recorded_stream stream = record_stream(r, setup.learner.q(), g);
    const auto alarms_at = [&](double k) {
      detection_request scaled = r;
      scaled.epsilon_bar *= k;
      scaled.sequential.sigma = sigma * k;
      return replay_detection(scaled, setup.learner.q(), stream).breach;
    };
    const double s = seq.attacked[t];
    CAPTURE(s);
    if (s <= roc_scale_min || s >= roc_scale_max) continue;
    ++inside;
    CHECK_FALSE(alarms_at(s));
    CHECK(alarms_at(std::exp2(std::log2(s) - 1.01 * resolution)));
  }
  CHECK(inside > 0);
}

TEST_CASE(
    "min_samples: the latched alarm per value - paper at t_c is the heatmap's check - the request's min_samples "
    "reaches the detector") {
  min_samples_request rq;
  rq.base = small_config();
  rq.trials = 12;
  rq.min_samples = {1, 500, rq.base.detect_steps};
  rq.threads = 2;
  const std::vector<min_samples_row> rows = run_min_samples(rq);
  REQUIRE(rows.size() == 6);
  const finite_mdp mdp = make_mdp(rq.base);
  const optimal_values opt = value_iteration(mdp);
  const plant truth(mdp, rq.base.walk);
  // Paper mode at min_samples = t_c: the latch tests once, at the end -- the heatmap's verdicts.
  std::uint64_t clean = 0, attacked = 0;
  for (std::uint64_t t = 0; t < rq.trials; ++t) {
    const trial_result r = run_trial(rq.base, mdp, opt, t);
    clean += r.clean.latched ? 1u : 0u;
    attacked += r.attacked.latched ? 1u : 0u;
  }
  CHECK(rows[2].mode == detection_mode::paper);
  CHECK(rows[2].min_samples == rq.base.detect_steps);
  CHECK(rows[2].false_alarms == clean);
  CHECK(rows[2].detections == attacked);
  // Every row by hand, from the recorded streams and the detector configured with that min_samples.
  for (const min_samples_row& row : rows) {
    CAPTURE(to_string(row.mode));
    CAPTURE(row.min_samples);
    std::uint64_t fa = 0, det = 0;
    for (std::uint64_t t = 0; t < rq.trials; ++t) {
      const recorded_trial s = record_trial(rq.base, truth, opt, t);
      detection_request r = s.request;
      r.mode = row.mode;
      r.min_samples = row.min_samples;
      fa += replay_detection(r, s.q_hat, s.clean).latched ? 1u : 0u;
      det += replay_detection(r, s.q_hat, s.attacked).latched ? 1u : 0u;
    }
    CHECK(row.trials == rq.trials);
    CHECK(row.false_alarms == fa);
    CHECK(row.detections == det);
  }
  // A latch that tests from the first sample (paper, min_samples = 1) fires on a clean stream that
  // the single check at t_c passes: the reason min_samples matters.
  CHECK(rows[0].false_alarms > rows[2].false_alarms);
  rq.min_samples = {0};
  CHECK_THROWS(run_min_samples(rq));
}
