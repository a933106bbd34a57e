// SPDX-License-Identifier: MIT
// tests/sim/experiment.cpp -- agent, adversary, detection runs, theorem limits, Monte Carlo.
#include <doctest/doctest.h>

#include <algorithm>
#include <bdd/sim/experiment.hpp>
#include <bdd/sim/montecarlo.hpp>
#include <bdd/sim/policy_walk.hpp>
#include <cmath>

#include "kernel_support.hpp"

using namespace bdd::sim;
using test_sim::same_kernel;

TEST_CASE("alias tables sample the kernel") {
  const finite_mdp m = make_random_walk({});
  const plant p(m, {});
  rng g(5);
  std::size_t counts[11] = {};
  constexpr int n = 1000000;
  for (int k = 0; k < n; ++k) counts[p.next_state.sample(5 * 3 + 2, static_cast<std::uint32_t>(g.next()))] += 1;
  for (std::size_t k = 0; k < 11; ++k) {
    const double want = m.p(5, 2, k), got = static_cast<double>(counts[k]) / n;
    CHECK(std::fabs(got - want) <= 5 * std::sqrt(want * (1 - want) / n) + 1e-12);  // 5 sigma
  }
}

TEST_CASE("the policy walk takes the step that alias sampling and the explorer take") {
  // The detection and eavesdropping loops walk policy_walk blocks; the results are only the
  // paper's if every (state, random bits) gives the x' of the plain path: u = choose(e, greedy[x]),
  // x' = the alias sample of row x*A + u. Checked on the true plant and on a learnt one, at the
  // exploration rates the harness uses and at both ends.
  const finite_mdp m = make_random_walk({});
  const plant truth(m, {});
  rng g(11);
  eavesdropper spy(truth, std::vector<double>(33, 0.0), 0.3, 4);
  spy.observe(1);
  const plant learnt(m, {}, spy.p_hat());
  const std::uint32_t greedy[11] = {2, 2, 2, 2, 2, 1, 0, 0, 0, 0, 1};
  // The random walk's compile-time layout and the runtime one that other MDPs use.
  const auto check_walk = [&](const plant* p, const auto& walk) {
    for (const double epsilon : {0.0, 0.2, 0.3, 1.0}) {
      CAPTURE(epsilon);
      const explorer explore(epsilon, 3);
      std::size_t mismatches = 0, explored = 0;
      for (std::uint32_t x = 0; x < 11; ++x) {
        for (int k = 0; k < 20000; ++k) {
          const std::uint64_t bits = g.next();
          const auto e = static_cast<std::uint32_t>(bits >> 40);
          const std::uint32_t u = explore.choose(e, greedy[x]);
          explored += e < explore.threshold ? 1u : 0u;
          const std::uint32_t want = p->next_state.sample(x * 3 + u, static_cast<std::uint32_t>(bits));
          const auto step = walk.next(walk.block(x), explore.slot(e), static_cast<std::uint32_t>(bits));
          // the random walk's columns are its states
          if (step.block != walk.block(want) || step.column != want || u >= 3) ++mismatches;
        }
      }
      CHECK(mismatches == 0);
      CHECK(static_cast<double>(explored) == doctest::Approx(epsilon * 220000).epsilon(0.02));
    }
  };
  for (const plant* p : {&truth, &learnt}) {
    check_walk(p, policy_walk<walk_shape>(*p, greedy));
    check_walk(p, policy_walk<runtime_shape>(*p, greedy, runtime_shape(11, 3)));
  }
}

TEST_CASE("streams are reproducible and keyed by coordinates only") {
  rng a(derive_seed(7, 1, 2, 3)), b(derive_seed(7, 1, 2, 3)), c(derive_seed(7, 1, 2, 4));
  bool all_equal = true, any_diff = false;
  for (int k = 0; k < 100; ++k) {
    const auto va = a.next(), vb = b.next(), vc = c.next();
    all_equal = all_equal && va == vb;
    any_diff = any_diff || va != vc;
  }
  CHECK(all_equal);
  CHECK(any_diff);
}

namespace {
// A sparse model: a ring of 40 states, 2 actions, each pair listing 2 or 3 successors (x + 1 and
// x - 1 with 0.7 / 0.3 under action 0; x, x + 2 and x + 5 under action 1), state 0 absorbing.
finite_mdp ring_model() {
  finite_mdp m;
  m.states = 40;
  m.actions = 2;
  m.gamma = 0.7;
  m.absorbing.assign(40, false);
  m.absorbing[0] = true;
  std::vector<listed_transition> rows;
  for (std::uint32_t x = 0; x < 40; ++x) {
    const double r = static_cast<double>(x % 7) - 3.0;
    if (x == 0) {
      rows.push_back({0, 0, 0, 1.0, 0.0});
      rows.push_back({0, 1, 0, 1.0, 0.0});
      continue;
    }
    rows.push_back({x, 0, (x + 1) % 40, 0.7, r});
    rows.push_back({x, 0, (x + 39) % 40, 0.3, -r});
    rows.push_back({x, 1, x, 0.5, 1.0});
    rows.push_back({x, 1, (x + 2) % 40, 0.25, r});
    rows.push_back({x, 1, (x + 5) % 40, 0.25, 2.0});
  }
  set_rows(m, rows);
  return m;
}
}  // namespace

TEST_CASE("the sparse estimator gives the library's Algorithm 2 P-hat where both run") {
  // The same walk counted by bdd::sample_distribution (dense) and by one count per listed transition:
  // the same P-hat, value for value, unseen pairs (uniform) included -- on the random walk (compile-
  // time loops), on its runtime loops, and on a sparse model.
  const finite_mdp walk_model = make_random_walk({});
  const finite_mdp ring = ring_model();
  plant walk(walk_model, {}), walk_runtime(walk_model, {}), ring_plant(ring, {});
  walk_runtime.fixed_shape_loops = false;
  REQUIRE(walk.fixed_shape_loops);
  REQUIRE_FALSE(ring_plant.fixed_shape_loops);
  REQUIRE_FALSE(ring_plant.columns_are_states);
  CHECK(ring_plant.width == 3);
  for (const plant* p : {&walk, &walk_runtime, &ring_plant}) {
    const std::size_t cells = p->mdp->states * p->mdp->actions;
    const std::vector<double> q(cells, 0.0);
    for (const std::size_t episodes : {0u, 1u, 3u}) {
      CAPTURE(episodes);
      eavesdropper dense(*p, q, 0.3, 21), sparse(*p, q, 0.3, 21, true);
      CHECK(dense.library_estimator());
      CHECK_FALSE(sparse.library_estimator());
      dense.observe(episodes);
      sparse.observe(episodes);
      const transition_kernel a = dense.p_hat(), b = sparse.p_hat();
      CHECK(same_kernel(a, b));
      std::size_t unseen = 0;
      for (std::size_t c = 0; c < cells; ++c) unseen += a.is_uniform(c) ? 1u : 0u;
      if (episodes == 0) CHECK(unseen == cells);
      if (episodes == 3) CHECK(unseen < cells);
    }
  }
}

TEST_CASE("a sparse plant walks as its rows say - the estimate's unseen pairs drawn uniformly") {
  // Every step of the runtime policy walk on a sparse plant is the alias sample of its row, and its
  // column names the listed successor; an estimate's unseen pair reports uniform_column.
  const finite_mdp ring = ring_model();
  const plant truth(ring, {});
  std::vector<std::uint32_t> greedy(40);
  for (std::uint32_t x = 0; x < 40; ++x) greedy[x] = x % 2;
  const policy_walk<runtime_shape> walk(truth, greedy.data(), runtime_shape(40, 2));
  const explorer explore(0.3, 2);
  rng g(3);
  std::size_t mismatches = 0;
  double frequency[3] = {};
  for (int k = 0; k < 200000; ++k) {
    const std::uint64_t bits = g.next();
    const auto e = static_cast<std::uint32_t>(bits >> 40);
    const std::uint32_t x = 1 + static_cast<std::uint32_t>(k % 39), u = explore.choose(e, greedy[x]);
    const std::size_t cell = x * 2 + u;
    const std::uint32_t column = truth.next_state.sample(cell, static_cast<std::uint32_t>(bits));
    const auto step = walk.next(walk.block(x), explore.slot(e), static_cast<std::uint32_t>(bits));
    if (step.column != column || walk.state(step.block) != truth.column_state[cell * 3 + column]) ++mismatches;
    if (u == 1) frequency[column] += 1;
  }
  CHECK(mismatches == 0);
  // column 0 of action 1's rows, over the states visited: x (0.5) where the ring does not wrap, else
  // the wrapped successor (0.25); the share of its draws within 4 standard errors
  const double ones = frequency[0] + frequency[1] + frequency[2];
  double want = 0.0;
  for (std::uint32_t x = 1; x < 40; ++x) want += ring.transition.probability[ring.transition.begin(x * 2 + 1)] / 39.0;
  CHECK(std::fabs(frequency[0] / ones - want) <= 4.0 * std::sqrt(want * (1.0 - want) / ones));
  // an estimate that has seen nothing: every pair uniform, and the walk says so
  transition_kernel none = ring.transition;
  none.uniform.assign(80, 1);
  const plant guess(ring, {}, none);
  const policy_walk<runtime_shape> blind(guess, greedy.data(), runtime_shape(40, 2));
  CHECK(blind.next(blind.block(5), 0, 12345u).column == uniform_column);
  CHECK(blind.next(blind.block(5), 2, 0xFFFFFFFFu).column == uniform_column);
}

TEST_CASE("Algorithm 2 in the harness: P-hat converges to P as t_b grows") {
  const finite_mdp m = make_random_walk({});
  const plant truth(m, {});
  rng g(9);
  const std::vector<double> q(33, 0.0);  // the greedy policy of a zero table: action 0, plus exploration
  double previous = 1e9;
  for (std::size_t episodes : {1u, 10u, 100u}) {
    const auto p_hat = learn_plant(truth, q, episodes, 1.0, g);
    double worst = 0;
    for (std::size_t c = 3; c < 30; ++c) {  // interior cells only: edges are never left in restart mode
      for (std::size_t k = 0; k < 11; ++k)
        worst = std::max(worst, std::fabs(p_hat.p(c / 3, c % 3, k) - m.p(c / 3, c % 3, k)));
    }
    CHECK(worst < previous);
    previous = worst;
  }
  CHECK(previous < 0.05);
}

TEST_CASE("under no attack and long runs the BDPM sits at the Theorem 1 limit - under attack at Theorem 3's") {
  experiment_config c;
  c.agent_episodes = 20;
  c.adversary_episodes = 2;
  const finite_mdp m = make_random_walk(c.walk);
  const plant truth(m, c.walk);
  rng ga(1), gb(2), g1(3), g2(4);
  const auto q_hat = train_agent(truth, c.agent_episodes, 1.0, {}, ga);
  const auto p_hat = learn_plant(truth, q_hat, c.adversary_episodes, 0.3, gb);
  const plant spoof(m, c.walk, p_hat);
  const theory_limits lim = bdpm_limits(m, q_hat, p_hat, 1.0);
  detection_request rq;
  rq.truth = &truth;
  rq.spoof = &spoof;
  rq.steps = 2000000;
  rq.exploration = 0.3;
  rq.epsilon_bar = 1.0;
  rq.schedule.type = attack_schedule::kind::none;
  const auto clean = run_detection(rq, q_hat, g1);
  rq.schedule.type = attack_schedule::kind::synchronous;
  const auto attacked = run_detection(rq, q_hat, g2);
  int tested = 0;
  for (std::size_t i = 0; i < 33; ++i) {
    // Tolerance: the TD error's spread per sample is below 6 here (rewards 0..5, values < 9), so the
    // mean of T samples is off by more than 6 * 5 / sqrt(T) with negligible probability (5 sigma).
    if (clean.visits[i] >= 10000) {
      CHECK(std::fabs(clean.means[i] - lim.secure[i]) <= 30.0 / std::sqrt(double(clean.visits[i])));
      ++tested;
    }
    if (attacked.visits[i] >= 10000) {
      CHECK(std::fabs(attacked.means[i] - lim.attacked[i]) <= 30.0 / std::sqrt(double(attacked.visits[i])));
      ++tested;
    }
  }
  CHECK(tested >= 30);
  // and the two limits differ where P-hat is wrong: the drift is what the detector sees
  double largest_gap = 0;
  for (std::size_t i = 3; i < 30; ++i) largest_gap = std::max(largest_gap, std::fabs(lim.attacked[i] - lim.secure[i]));
  CHECK(largest_gap > 0.05);
}

TEST_CASE("theory's error is taken over the cells Algorithm 1 keeps for the run's own shape - FrozenLake 4x4") {
  // 16 x 4 cells, t_c = 1024: kept iff 2 * 64 * T > 1024, i.e. T >= 9 (T = 8 is the boundary, pruned).
  // The random walk's 2 * 11 * 3 = 66 would keep only T >= 16 here and report 0.1.
  detection_outcome run;
  run.samples = 1024;
  run.visits.assign(64, 0);
  run.means.assign(64, std::nan(""));
  std::vector<double> limit(64, 1.0);
  const auto set = [&](std::size_t i, std::uint32_t visits, double error) {
    run.visits[i] = visits;
    run.means[i] = limit[i] + error;
  };
  set(3, 8, 7.0);     // on the boundary: pruned
  set(17, 9, -0.3);   // just kept
  set(40, 100, 0.1);  // kept by either rule
  set(63, 2, 50.0);   // pruned
  CHECK(max_error_over_kept(run, limit) == doctest::Approx(0.3));
  set(17, 8, -0.3);
  CHECK(max_error_over_kept(run, limit) == doctest::Approx(0.1));
  // the random walk's own shape: 33 cells, 66 T > t_c
  detection_outcome walk;
  walk.samples = 660;
  walk.visits.assign(33, 0);
  walk.means.assign(33, 0.0);
  walk.visits[5] = 10;  // 660: the boundary
  walk.means[5] = 2.0;
  walk.visits[6] = 11;
  walk.means[6] = 0.5;
  CHECK(max_error_over_kept(walk, std::vector<double>(33, 0.0)) == doctest::Approx(0.5));
}

TEST_CASE("the detection run uses the same verdict in every arithmetic on a clear case") {
  experiment_config c;
  c.agent_episodes = 10;
  c.adversary_episodes = 1;
  const finite_mdp m = make_random_walk(c.walk);
  const optimal_values opt = value_iteration(m);
  for (auto arith : {arithmetic::f64, arithmetic::f32, arithmetic::q16_16}) {
    c.arith = arith;
    const trial_result r = run_trial(c, m, opt, 12345);
    CHECK(r.attacked.samples == c.detect_steps);
    CHECK(r.clean.latched == r.clean.breach);  // min_samples = t_c: the latch is Algorithm 1's one check
    CHECK(r.attacked.latched == r.attacked.breach);
  }
  // identical streams: the three arithmetics see the same trajectory, so their means agree closely
  c.arith = arithmetic::f64;
  const trial_result d = run_trial(c, m, opt, 777);
  c.arith = arithmetic::q16_16;
  const trial_result q = run_trial(c, m, opt, 777);
  CHECK(d.attacked.cells_kept == q.attacked.cells_kept);
  CHECK(std::fabs(d.attacked.max_abs_mean - q.attacked.max_abs_mean) <= 4 * std::ldexp(1.0, -17));
}

TEST_CASE("the schedule cursor walks exactly attacked(t) and finds the first attacked step") {
  for (const char* text : {"none", "sync", "async:0", "async:1", "async:37", "intermittent:0:5", "intermittent:1:5",
                           "intermittent:0.4:5", "intermittent:0.25:8", "intermittent:0.5:1", "intermittent:0.3:1"}) {
    CAPTURE(text);
    attack_schedule s;
    std::string error;
    REQUIRE(parse_attack(text, s, error));
    attack_schedule::cursor walk(s);
    std::uint64_t first = 0;
    bool same = true;
    for (std::uint64_t t = 0; t < 200; ++t) {
      const bool on = walk.next();
      same = same && on == s.attacked(t);
      if (on && first == 0) first = t + 1;
      if (walk.first_attacked() != first) same = false;
    }
    CHECK(same);
    CHECK(walk.first_attacked() == first);
  }
}

TEST_CASE("attack schedules") {
  attack_schedule s;
  std::string error;
  REQUIRE(parse_attack("intermittent:0.25:8", s, error));
  CHECK(s.attack_fraction(800) == 0.25);
  CHECK(s.attacked(0));
  CHECK(s.attacked(1));
  CHECK_FALSE(s.attacked(2));
  CHECK(s.attacked(8));
  REQUIRE(parse_attack("async:100", s, error));
  CHECK_FALSE(s.attacked(99));
  CHECK(s.attacked(100));
  CHECK(s.attack_fraction(400) == 0.75);
  CHECK_FALSE(parse_attack("intermittent:1.5", s, error));
  CHECK(error.find("intermittent") != std::string::npos);
  CHECK_FALSE(parse_attack("async:-3", s, error));
  CHECK_FALSE(parse_attack("sometimes", s, error));
  reward_noise n;
  CHECK(parse_noise("cauchy:0.5", n, error));
  CHECK_FALSE(parse_noise("gaussian:", n, error));
  epsilon_bar_policy p;
  CHECK(parse_epsilon_bar("multiple:2", p, error));
  CHECK(p.apply(0.5) == 1.0);
  CHECK_FALSE(parse_epsilon_bar("fixed:-1", p, error));
}

TEST_CASE("Monte Carlo: results are bit-identical on 1 and 2 threads and independent of the grid") {
  grid_request rq;
  rq.base.detect_steps = 2000;
  rq.agent_episodes = {2, 4};
  rq.adversary_episodes = {1, 2};
  rq.trials = 60;
  rq.threads = 1;
  const auto one = run_grid(rq);
  rq.threads = 2;
  const auto two = run_grid(rq);
  REQUIRE(format_points(one) == format_points(two));
  // a point's result does not depend on the other points of the grid
  rq.agent_episodes = {4};
  rq.adversary_episodes = {2};
  const auto alone = run_grid(rq);
  REQUIRE(alone.size() == 1);
  CHECK(alone[0].detections == one[3].detections);
  CHECK(alone[0].sum_epsilon == one[3].sum_epsilon);
  // shards merge back into the whole
  rq.agent_episodes = {2, 4};
  rq.adversary_episodes = {1, 2};
  rq.shard_count = 3;
  std::vector<std::vector<point_result>> shards;
  for (std::size_t i = 0; i < 3; ++i) {
    rq.shard_index = i;
    shards.push_back(run_grid(rq));
  }
  CHECK(format_points(merge_points(shards)) == format_points(merge_points({one})));
  // and every point equals its trials run one by one from scratch (the grid's prefix sharing is exact)
  const finite_mdp m = make_random_walk(rq.base.walk);
  const optimal_values opt = value_iteration(m);
  experiment_config c = rq.base;
  c.agent_episodes = 4;
  c.adversary_episodes = 2;
  std::uint64_t detections = 0, false_alarms = 0;
  double sum_epsilon = 0;
  for (std::uint64_t t = 0; t < rq.trials; ++t) {
    const trial_result r = run_trial(c, m, opt, t);
    detections += r.attacked.breach ? 1u : 0u;
    false_alarms += r.clean.breach ? 1u : 0u;
    sum_epsilon += r.epsilon;
  }
  CHECK(one[3].agent_episodes == 4);
  CHECK(one[3].adversary_episodes == 2);
  CHECK(one[3].detections == detections);
  CHECK(one[3].false_alarms == false_alarms);
  CHECK(one[3].sum_epsilon == sum_epsilon);
  CHECK(detections > 0);
}

TEST_CASE("Monte Carlo: Wilson intervals and the boundary fit") {
  const interval w = wilson(50, 100);
  CHECK(w.low == doctest::Approx(0.4038).epsilon(1e-3));
  CHECK(w.high == doctest::Approx(0.5962).epsilon(1e-3));
  CHECK(wilson(0, 10).low == doctest::Approx(0.0));
  CHECK(wilson(10, 10).high == doctest::Approx(1.0).epsilon(1e-12));
  // P(detect) = clamp((a - 2b) / 4 + 0.5): crosses 0.5 exactly at a = 2b
  std::vector<point_result> pts;
  std::vector<std::size_t> agent = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, adv = {1, 2, 3, 4};
  for (auto a : agent) {
    for (auto b : adv) {
      point_result p;
      p.agent_episodes = a;
      p.adversary_episodes = b;
      p.trials = 1000;
      const double pd = std::clamp((double(a) - 2.0 * double(b)) / 4.0 + 0.5, 0.0, 1.0);
      p.detections = static_cast<std::uint64_t>(std::llround(pd * 1000));
      pts.push_back(p);
    }
  }
  const boundary_fit fit = fit_boundary(pts, agent, adv);
  REQUIRE(fit.ok);
  CHECK(fit.slope == doctest::Approx(2.0));
  CHECK(fit.intercept == doctest::Approx(0.0).epsilon(1e-9));
  CHECK(fit.r_squared == doctest::Approx(1.0));
}

TEST_CASE("shard files: malformed input is refused with file and line") {
  std::vector<point_result> pts;
  std::string error;
  CHECK_FALSE(parse_points("", "s.csv", pts, error));
  CHECK(error == "s.csv: empty file");
  CHECK_FALSE(parse_points("a,b\n", "s.csv", pts, error));
  CHECK(error.find("s.csv:1:") == 0);
  const std::string header = std::string(shard_header) + "\n";
  CHECK_FALSE(parse_points(header + "1,2,3\n", "s.csv", pts, error));
  CHECK(error == "s.csv:2: expected 10 columns, found 3");
  CHECK_FALSE(parse_points(header + "1,2,x,0,0,0,0,0,0,0\n", "s.csv", pts, error));
  CHECK(error == "s.csv:2: a column is not a number");
  CHECK_FALSE(parse_points(header + "1,2,3,4,0,0,0,0,0,0\n", "s.csv", pts, error));
  CHECK(error.find("more detections") != std::string::npos);
  CHECK(parse_points(header + "1,2,3,1,0,0.5,0.25,1,0,2500\n", "s.csv", pts, error));
  CHECK(pts.size() == 1);
}

TEST_CASE("detection modes: sequential and epoch runs report alarm times - the same trajectory in every mode") {
  experiment_config c;
  c.agent_episodes = 20;
  c.adversary_episodes = 1;
  c.detect_steps = 30000;
  c.sequential.sigma = 1.5;
  const finite_mdp m = make_random_walk(c.walk);
  const optimal_values opt = value_iteration(m);
  const plant truth(m, c.walk);
  q_learner learner(truth, 1.0, {}, agent_stream(c.seed, 0));
  learner.train(c.agent_episodes);
  eavesdropper spy(truth, learner.q(), 0.3, adversary_stream(c.seed, 20, 0));
  spy.observe(1);
  const plant spoof(m, c.walk, spy.p_hat());
  int sequential_alarms = 0;
  for (std::uint64_t trial = 0; trial < 8; ++trial) {
    for (auto mode : {detection_mode::paper, detection_mode::sequential, detection_mode::epoch}) {
      c.mode = mode;
      detection_request rq = make_request(c, truth, q_error(learner.q(), opt));
      rq.spoof = &spoof;
      rq.schedule.type = attack_schedule::kind::synchronous;
      rng g(derive_seed(5, trial));
      const detection_outcome r = run_detection(rq, learner.q(), g);
      CHECK(r.first_attacked == 1);
      CHECK(r.attacked_steps == c.detect_steps);
      CHECK((r.alarm_sample > 0) == r.latched);
      CHECK(r.alarm_sample <= c.detect_steps);  // (r.samples is the reporting bank's count in epoch mode)
      if (mode == detection_mode::paper) {
        CHECK((r.latched ? r.alarm_sample == c.detect_steps : true));  // paper: one check, at t_c
      } else {
        CHECK(r.breach == r.latched);
        sequential_alarms += mode == detection_mode::sequential && r.breach ? 1 : 0;
      }
    }
  }
  CHECK(sequential_alarms >= 2);  // the attack is visible to the sequential test at this length
}

TEST_CASE("sigma_bound: half the width of the TD error's range - from rewards and Q-hat only") {
  const finite_mdp m = make_random_walk({});
  const optimal_values opt = value_iteration(m);
  double v_lo = 1e9, v_hi = -1e9;
  for (double v : opt.v) {
    v_lo = std::min(v_lo, v);
    v_hi = std::max(v_hi, v);
  }
  CHECK(sigma_bound(m, opt.q) == doctest::Approx(0.5 * (5.0 + 0.4 * (v_hi - v_lo))));
}

TEST_CASE("bootstrap epsilon_bar: from the training data alone - reproducible - of the order of the true error") {
  epsilon_bar_policy p;
  std::string error;
  REQUIRE(parse_epsilon_bar("bootstrap:30:0.95", p, error));
  CHECK(p.type == epsilon_bar_policy::kind::bootstrap);
  CHECK(p.resamples == 30);
  CHECK(p.value == 0.95);
  CHECK_FALSE(parse_epsilon_bar("bootstrap:1", p, error));
  CHECK_FALSE(parse_epsilon_bar("bootstrap:20:1.5", p, error));
  const finite_mdp m = make_random_walk({});
  const optimal_values opt = value_iteration(m);
  const plant truth(m, {});
  int covered = 0;
  for (std::uint64_t t = 0; t < 30; ++t) {
    q_learner learner(truth, 1.0, {}, agent_stream(3, t));
    learner.record_history(true);
    learner.train(10);
    REQUIRE(learner.history().size() == 10000);
    // the recorded history replays to the learner's own Q-hat: the data are what it learned from
    if (t == 0) {
      std::vector<double> q(33, 0.0);
      std::vector<std::uint32_t> n(33, 0);
      for (const auto& s : learner.history()) {
        const std::size_t c = s.x * 3u + s.u;
        const std::size_t nx = s.x_next * 3u;
        const double v = std::max(q[nx], std::max(q[nx + 1], q[nx + 2]));
        q[c] += (1.0 / ++n[c]) * (s.r + 0.4 * v - q[c]);
      }
      for (std::size_t c = 0; c < 33; ++c) CHECK(q[c] == doctest::Approx(learner.q()[c]).epsilon(1e-12));
    }
    rng g1(99), g2(99);
    const double a = bootstrap_epsilon_bar(learner.history(), learner.q(), 3, 0.4, 20, 0.9, g1);
    const double b = bootstrap_epsilon_bar(learner.history(), learner.q(), 3, 0.4, 20, 0.9, g2);
    CHECK(a == b);
    const double eps = q_error(learner.q(), opt);
    CHECK(a > 0.2 * eps);
    CHECK(a < 5.0 * eps);
    covered += a >= eps ? 1 : 0;
  }
  CHECK(covered >= 15);  // measured 83% at 10 episodes over 100 trials (bdd-sim epsilon); a loose floor
}
