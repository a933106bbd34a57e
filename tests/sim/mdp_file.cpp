// SPDX-License-Identifier: MIT
// tests/sim/mdp_file.cpp -- MDP files, the shaped monitors, and the simulation on an MDP of any shape.
#include <doctest/doctest.h>

#include <algorithm>
#include <bdd/fixed.hpp>
#include <bdd/sim/experiment.hpp>
#include <bdd/sim/io.hpp>
#include <bdd/sim/mdp_file.hpp>
#include <bdd/sim/montecarlo.hpp>
#include <bdd/sim/rng.hpp>
#include <bdd/sim/shaped_monitor.hpp>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "kernel_support.hpp"

using namespace bdd::sim;

namespace {

using test_sim::same_bits;
using test_sim::same_kernel;
bool same_double(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
// The same model: P and r bit for bit at every (x, u, x'), listed or not (a listed transition of
// probability 0 and reward 0 is the same as none).
bool same_mdp(const finite_mdp& a, const finite_mdp& b) {
  if (!(a.states == b.states && a.actions == b.actions && a.absorbing == b.absorbing && same_double(a.gamma, b.gamma)))
    return false;
  for (std::size_t x = 0; x < a.states; ++x) {
    for (std::size_t u = 0; u < a.actions; ++u) {
      for (std::size_t k = 0; k < a.states; ++k) {
        if (!same_double(a.p(x, u, k), b.p(x, u, k)) || !same_double(a.r(x, u, k), b.r(x, u, k))) return false;
      }
    }
  }
  return true;
}
// A model from dense P and r (row-major (x*M + u)*N + x'), listing every transition.
finite_mdp dense_model(std::size_t states, std::size_t actions, double gamma, const std::vector<double>& p,
                       const std::vector<double>& r, std::vector<bool> absorbing) {
  finite_mdp m;
  m.states = states;
  m.actions = actions;
  m.gamma = gamma;
  m.absorbing = std::move(absorbing);
  std::vector<listed_transition> rows;
  for (std::size_t i = 0; i < p.size(); ++i) {
    rows.push_back({static_cast<std::uint32_t>(i / actions / states), static_cast<std::uint32_t>(i / states % actions),
                    static_cast<std::uint32_t>(i % states), p[i], r[i]});
  }
  set_rows(m, std::move(rows));
  return m;
}

// The example, completed: 6 states, 2 actions, state 5 absorbing.
const char* const small_mdp =
    "# bdd MDP v1\n"
    "states 6\n"
    "actions 2\n"
    "gamma 0.6\n"
    "absorbing 5          # every action stays\n"
    "# x,u,x_next,probability,reward\n"
    "0,0,0,0.9,0.0\n0,0,1,0.1,0.5\n0,1,1,1,0.5\n"
    "1,0,0,0.5,0\n1,0,2,0.5,1\n1,1,2,0.8,1\n1,1,3,0.2,1.5\n"
    "2,0,1,0.7,0.5\n2,0,3,0.3,1.5\n2,1,3,0.9,1.5\n2,1,4,0.1,2\n"
    "3,0,2,0.6,1\n3,0,4,0.4,2\n3,1,4,0.75,2\n3,1,5,0.25,-1\n"
    "4,0,3,1,1.5\n4,1,5,0.5,-1\n4,1,0,0.5,0\n";

std::string parse_error(const std::string& text) {
  finite_mdp m;
  m.states = 99;
  std::string error;
  if (parse_mdp(text, "m.mdp", m, error)) return "accepted";
  CHECK(m.states == 99);  // a refusal leaves the output as it was
  return error;
}

}  // namespace

TEST_CASE("MDP files: the random walk round-trips bit for bit - in both reward readings and any gamma") {
  for (const auto reward :
       {random_walk_options::reward_of::next_state, random_walk_options::reward_of::current_state}) {
    for (const double gamma : {0.4, 0.9, 0.1 + 0.2}) {
      random_walk_options o;
      o.reward = reward;
      o.gamma = gamma;
      const finite_mdp walk = make_random_walk(o);
      finite_mdp back;
      std::string error;
      REQUIRE_MESSAGE(parse_mdp(format_mdp(walk, "a comment\non two lines"), "walk", back, error), error);
      CHECK(same_mdp(walk, back));
    }
  }
}

TEST_CASE("MDP files: the shipped random walk is the built-in one - and the shipped gridworld reads") {
  finite_mdp shipped;
  std::string error;
  REQUIRE_MESSAGE(read_mdp_file(BDD_SOURCE_DIR "/examples/mdp/random-walk.mdp", shipped, error), error);
  CHECK(same_mdp(shipped, make_random_walk({})));
  finite_mdp grid;
  REQUIRE_MESSAGE(read_mdp_file(BDD_SOURCE_DIR "/examples/mdp/gridworld-5x5.mdp", grid, error), error);
  CHECK(grid.states == 25);
  CHECK(grid.actions == 4);
  CHECK(grid.absorbing[12]);
  CHECK(grid.absorbing[24]);
  CHECK(shape_supported(25, 4));
}

TEST_CASE("MDP files: the example parses - absorbing rows stay - a transition without a row has reward 0") {
  finite_mdp m;
  std::string error;
  REQUIRE_MESSAGE(parse_mdp(small_mdp, "small", m, error), error);
  CHECK(m.states == 6);
  CHECK(m.actions == 2);
  CHECK(m.gamma == 0.6);
  CHECK(m.absorbing == std::vector<bool>{false, false, false, false, false, true});
  CHECK(m.p(0, 0, 1) == 0.1);
  CHECK(m.r(3, 1, 5) == -1.0);  // rewards may be negative
  CHECK(m.p(5, 0, 5) == 1.0);
  CHECK(m.p(5, 1, 5) == 1.0);
  CHECK(m.r(0, 0, 4) == 0.0);
  // CRLF line ends, blanks around fields, a comment after a row
  std::string crlf;
  for (const char c : std::string(small_mdp)) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  finite_mdp same;
  REQUIRE_MESSAGE(parse_mdp(crlf, "crlf", same, error), error);
  CHECK(same_mdp(m, same));
  const std::string spaced = std::string(small_mdp) + "5, 0 ,5, 1, 0  # the absorbing self-loop may be given\n";
  REQUIRE_MESSAGE(parse_mdp(spaced, "spaced", same, error), error);
  CHECK(same_mdp(m, same));
}

TEST_CASE("MDP files: every malformed file is refused with its line and the problem") {
  const std::string head = "# bdd MDP v1\nstates 2\nactions 1\ngamma 0.5\n";
  const std::string good_rows = "0,0,1,1,0\n1,0,0,1,0\n";
  REQUIRE(parse_error(head + good_rows) == "accepted");
  struct bad_case {
    std::string text, message;
  };
  const bad_case cases[] = {
      {"", "m.mdp: empty file"},
      {"states 2\n", "m.mdp:1: not a bdd MDP file: the first line must be '# bdd MDP v1'"},
      {"# bdd MDP v2\nstates 2\n", "m.mdp:1: not a bdd MDP file"},
      {head + "colour blue\n" + good_rows, "m.mdp:5: unknown key 'colour'"},
      {head + "states 3\n" + good_rows, "m.mdp:5: 'states' given twice"},
      {"# bdd MDP v1\nstates 0\n", "m.mdp:2: 'states' needs one integer from 1 to 16777216"},
      {"# bdd MDP v1\nstates 16777217\n", "m.mdp:2: 'states' needs one integer from 1 to 16777216"},
      {"# bdd MDP v1\nstates 8388609\nactions 2\n",
       "m.mdp:3: states x actions = 16777218 is more than the 16777216 pairs a model may have"},
      {"# bdd MDP v1\nactions 2\nstates 8388609\n", "m.mdp:3: states x actions = 16777218"},
      {"# bdd MDP v1\nstates -2\n", "m.mdp:2: 'states' needs one integer"},
      {"# bdd MDP v1\nstates 2 3\n", "m.mdp:2: 'states' needs one integer"},
      {"# bdd MDP v1\nactions 257\n", "m.mdp:2: 'actions' needs one integer from 1 to 256"},
      {"# bdd MDP v1\nstates 2\nactions 1\ngamma 1\n", "m.mdp:4: 'gamma' needs one number in [0, 1)"},
      {"# bdd MDP v1\nstates 2\nactions 1\ngamma nan\n", "m.mdp:4: 'gamma' needs one number in [0, 1)"},
      {"# bdd MDP v1\nstates 2\nactions 1\ngamma -0.1\n", "m.mdp:4: 'gamma' needs one number"},
      {"# bdd MDP v1\nabsorbing 1\n", "m.mdp:2: 'absorbing' before 'states'"},
      {head + "absorbing 2\n", "m.mdp:5: absorbing state '2' is not a state index below 2"},
      {head + "absorbing 1 1\n", "m.mdp:5: absorbing state 1 listed twice"},
      {head + "absorbing 0 1\n" + "0,0,0,1,0\n", "m.mdp: every state is absorbing"},
      {"# bdd MDP v1\nstates 2\nactions 1\n0,0,1,1,0\n",
       "m.mdp:4: a transition row before 'states', 'actions' and 'gamma'"},
      {head + good_rows + "gamma 0.2\n", "m.mdp:7: 'gamma' after the first transition row"},
      {head + "0,0,1,1\n", "m.mdp:5: a row has 5 fields x,u,x_next,probability,reward; this one has 4"},
      {head + "0,0,1,1,0,0\n", "this one has 6"},
      {head + "2,0,1,1,0\n", "m.mdp:5: x '2' is not a state index below 2"},
      {head + "0,1,1,1,0\n", "m.mdp:5: u '1' is not an action index below 1"},
      {head + "0,0,-1,1,0\n", "m.mdp:5: x_next '-1' is not a state index"},
      {head + "0,0,0x1,1,0\n", "m.mdp:5: x_next '0x1' is not a state index"},
      {head + "0,0,1,-0.5,0\n", "m.mdp:5: probability '-0.5' is not a finite number in [0, 1]"},
      {head + "0,0,1,1.5,0\n", "m.mdp:5: probability '1.5'"},
      {head + "0,0,1,nan,0\n", "m.mdp:5: probability 'nan'"},
      {head + "0,0,1,1,inf\n", "m.mdp:5: reward 'inf' is not a finite number of magnitude at most 1e6"},
      {head + "0,0,1,1,2e6\n", "m.mdp:5: reward '2e6'"},
      {head + "0,0,1,1,five\n", "m.mdp:5: reward 'five'"},
      {head + "0,0,1,0.5,0\n0,0,1,0.5,0\n", "m.mdp:6: a second row for 0,0,1"},
      {head + "0,0,1,1,0\n", "m.mdp: no rows with probability for the pair x=1 u=0"},
      {head + "0,0,1,0.6,0\n0,0,0,0.3,0\n1,0,0,1,0\n",
       "m.mdp:5: the probabilities of x=0 u=0 sum to 0.9, not 1 within 1e-9"},
      {head + "0,0,1,0.5,0\n0,0,0,0.5000001,0\n1,0,0,1,0\n", "sum to 1.0000001"},
      {head + "absorbing 1\n0,0,1,1,0\n1,0,0,1,0\n", "m.mdp:7: state 1 is absorbing: its rows are the self-loop"},
      {head + "0,0,1,1,0\n1,0,0,1,0\x01\n", "m.mdp:6: reward '0?' is not a finite number"},
      {head + std::string("0,0,1,1,0\n1,0,0,1,\0\n", 21), "m.mdp:6: a NUL byte"},
      {head + "\n# nothing but comments\n", "m.mdp: no transition rows"},
  };
  for (const auto& c : cases) {
    CAPTURE(c.text);
    const std::string error = parse_error(c.text);
    CHECK_MESSAGE(error.find(c.message) != std::string::npos, error);
  }
  // 1e-9 is the tolerance on a row's sum
  CHECK(parse_error(head + "0,0,1,0.5,0\n0,0,0,0.5000000005,0\n1,0,0,1,0\n") == "accepted");
}

TEST_CASE("shaped monitors: the library's run-time shape gives the bdd::detector of that shape's bits") {
  CHECK(shape_supported(1, 1));
  CHECK(shape_supported(17, 4));
  CHECK(shape_supported(100, 4));
  CHECK(shape_supported(500, 6));
  CHECK(shape_supported(max_monitor_states, 1));
  CHECK(shape_supported(65536, max_monitor_actions));  // 2^24 cells: the library's most
  CHECK_FALSE(shape_supported(65537, max_monitor_actions));
  CHECK_FALSE(shape_supported(0, 4));
  CHECK_FALSE(shape_supported(4, 0));
  CHECK_FALSE(shape_supported(max_monitor_states + 1, 1));
  CHECK_FALSE(shape_supported(1, max_monitor_actions + 1));
  CHECK(make_shaped_monitor<double>(detection_mode::paper, 1, max_monitor_actions + 1) == nullptr);
  CHECK(make_shaped_monitor<float>(detection_mode::epoch, 500, 6) != nullptr);
  // The same stream through a shaped 25x4 monitor and through the detector itself: same verdicts,
  // same alarm and the same snapshot bytes, in each kind and arithmetic.
  constexpr std::size_t S = 25, A = 4;
  rng g(5);
  std::vector<double> q(S * A);
  double table[S][A];
  for (std::size_t i = 0; i < q.size(); ++i) table[i / A][i % A] = q[i] = 3.0 * g.uniform();
  bdd::sequential_options options;
  options.sigma = 2.0;
  const auto stream = [&](auto& d) {
    rng s(9);
    for (int t = 0; t < 5000; ++t) {
      const auto x = s.below(S), u = s.below(A), xn = s.below(S);
      using V = typename std::decay_t<decltype(d)>::value_type;
      REQUIRE(d.update(x, u, bdd::numeric_traits<V>::from_double(2.0 * s.uniform() + (t > 2500 ? 1.5 : 0.0)), xn) ==
              bdd::status::ok);
    }
  };
  struct wrapped {  // a shaped monitor with the detector's update() signature, for `stream`
    using value_type = bdd::q16_16;
    shaped_monitor<bdd::q16_16>& m;
    bdd::status update(std::size_t x, std::size_t u, bdd::q16_16 r, std::size_t xn) { return m.update(x, u, r, xn); }
  };
  {
    bdd::detector<S, A, bdd::q16_16, bdd::sequential_threshold<bdd::q16_16>> direct;
    REQUIRE(direct.configure_from_double(table, 0.6, 0.1, 0, options) == bdd::status::ok);
    const auto shaped = make_shaped_monitor<bdd::q16_16>(detection_mode::sequential, S, A);
    REQUIRE(shaped != nullptr);
    REQUIRE(shaped->configure(q.data(), 0.6, 0.1, 0, options) == bdd::status::ok);
    wrapped w{*shaped};
    stream(direct);
    stream(w);
    CHECK(direct.breached());
    CHECK(shaped->breached() == direct.breached());
    CHECK(shaped->alarm().sample == direct.alarm().sample);
    CHECK(shaped->check().statistic == direct.check().statistic);
    std::vector<std::uint8_t> bytes(bdd::snapshot_size<decltype(direct)>());
    REQUIRE(bdd::save_snapshot(direct, bytes.data(), bytes.size()) == bdd::snapshot_status::ok);
    CHECK(shaped->save() == bytes);
    CHECK(shaped->mean(3, 2) == direct.mean(3, 2));
    CHECK(shaped->visits(3, 2) == direct.visits(3, 2));
  }
  {
    bdd::epoch_detector<S, A, bdd::q16_16> direct;
    REQUIRE(direct.configure_from_double(table, 0.6, 0.1, 1000, options) == bdd::status::ok);
    const auto shaped = make_shaped_monitor<bdd::q16_16>(detection_mode::epoch, S, A);
    REQUIRE(shaped->configure(q.data(), 0.6, 0.1, 1000, options) == bdd::status::ok);
    wrapped w{*shaped};
    stream(direct);
    stream(w);
    CHECK(shaped->breached() == direct.breached());
    CHECK(shaped->alarm().sample == direct.alarm().sample);
    std::vector<std::uint8_t> bytes(bdd::snapshot_size<decltype(direct)>());
    REQUIRE(bdd::save_snapshot(direct, bytes.data(), bytes.size()) == bdd::snapshot_status::ok);
    CHECK(shaped->save() == bytes);
  }
}

TEST_CASE("the runtime-shape loops give the random walk's compile-time loops' bits") {
  // The random walk through both: the agent's Q-hat, the adversary's P-hat, and every detection
  // outcome in every mode and arithmetic, clean and attacked.
  const finite_mdp m = make_random_walk({});
  plant fixed(m, {}), runtime(m, {});
  REQUIRE(fixed.fixed_shape_loops);
  runtime.fixed_shape_loops = false;
  for (const bool uniform : {true, false}) {
    q_learner a(fixed, uniform ? 1.0 : 0.3, {}, 17), b(runtime, uniform ? 1.0 : 0.3, {}, 17);
    a.train(3);
    b.train(3);
    CHECK(same_bits(a.q(), b.q()));
    CHECK(a.visits() == b.visits());
  }
  q_learner agent(fixed, 1.0, {}, 3);
  agent.train(4);
  eavesdropper spy_a(fixed, agent.q(), 0.3, 8), spy_b(runtime, agent.q(), 0.3, 8);
  spy_a.observe(1);
  spy_b.observe(1);
  REQUIRE(same_kernel(spy_a.p_hat(), spy_b.p_hat()));
  const transition_kernel p_hat = spy_a.p_hat();
  plant spoof_fixed(m, {}, p_hat), spoof_runtime(m, {}, p_hat);
  spoof_runtime.fixed_shape_loops = false;
  for (const auto mode : {detection_mode::paper, detection_mode::sequential, detection_mode::epoch}) {
    for (const auto arith : {arithmetic::f64, arithmetic::f32, arithmetic::q16_16}) {
      for (const bool attacked : {false, true}) {
        CAPTURE(to_string(mode));
        CAPTURE(to_string(arith));
        CAPTURE(attacked);
        experiment_config c;
        c.mode = mode;
        c.arith = arith;
        c.detect_steps = 3000;
        detection_request ra = make_request(c, fixed, 0.3), rb = make_request(c, runtime, 0.3);
        if (attacked) {
          ra.spoof = &spoof_fixed;
          rb.spoof = &spoof_runtime;
          ra.schedule = rb.schedule = c.attack;
        }
        rng ga(21), gb(21);
        const detection_outcome oa = run_detection(ra, agent.q(), ga), ob = run_detection(rb, agent.q(), gb);
        CHECK(oa.breach == ob.breach);
        CHECK(oa.alarm_sample == ob.alarm_sample);
        CHECK(oa.max_abs_mean == ob.max_abs_mean);
        CHECK(oa.x == ob.x);
        CHECK(oa.cells_kept == ob.cells_kept);
        CHECK(same_bits(oa.means, ob.means));
        CHECK(oa.visits == ob.visits);
        CHECK(ga.next() == gb.next());
      }
    }
  }
}

TEST_CASE("an MDP of another shape runs end to end - a grid is reproducible on 1 and 2 threads") {
  auto model = std::make_shared<finite_mdp>();
  std::string error;
  REQUIRE_MESSAGE(parse_mdp(small_mdp, "small", *model, error), error);
  grid_request rq;
  rq.base.model = model;
  rq.base.detect_steps = 4000;
  rq.agent_episodes = {2, 8};
  rq.adversary_episodes = {1, 4};
  rq.trials = 12;
  rq.threads = 1;
  const auto one = run_grid(rq);
  rq.threads = 2;
  const auto two = run_grid(rq);
  REQUIRE(one.size() == 4);
  CHECK(format_points(one) == format_points(two));
  std::uint64_t detections = 0;
  for (const auto& p : one) detections += p.detections;
  CHECK(detections > 0);  // the attack is seen somewhere on the grid
  // one trial in detail: tables of the MDP's shape
  experiment_config c = rq.base;
  c.agent_episodes = 8;
  const optimal_values opt = value_iteration(*model);
  const trial_result t = run_trial(c, *model, opt, 0, {0, true});
  CHECK(t.q_hat.size() == 12);
  CHECK(t.p_hat.cells() == 12);
  CHECK(t.p_hat.next.size() == model->transition.next.size());
  CHECK(t.attacked.means.size() == 12);
  CHECK(t.attacked.samples == 4000);
}

TEST_CASE("MDP files: a refusal quotes no more than 40 printable characters of the file whatever it holds") {
  // a key after the rows, a megabyte long with control bytes in it
  std::string key(1 << 20, 'k');
  key[3] = '\x1b';
  key[7] = '\r';
  const std::string error = parse_error(std::string(small_mdp) + key + " 1\n");
  CHECK(error.find("m.mdp:25: ") == 0);
  CHECK(error.find("after the first transition row") != std::string::npos);
  CHECK(error.size() < 120);
  for (const char c : error) CHECK((c >= 0x20 && c < 0x7F));
  // an index given with leading zeros is reported as the index
  const std::string twice = std::string(small_mdp) + std::string(10, '0') + "4,0,3,0,0\n";
  const std::string e2 = parse_error(twice);
  CHECK(e2.find("a second row for 4,0,3") != std::string::npos);
  CHECK(e2.size() < 120);
}

TEST_CASE("value iteration: converged within its accuracy - its work bounded before it starts") {
  random_walk_options o;
  o.gamma = 0.4;
  const optimal_values quick = value_iteration(make_random_walk(o));
  CHECK(quick.converged);
  CHECK(quick.refusal.empty());
  CHECK(quick.error_bound <= value_iteration_accuracy * 5.0 / 0.6);  // the scale: max |r| / (1 - gamma)
  CHECK(quick.iterations <= value_iteration_sweeps(0.4));
  // gamma = 0.99999 on a one-state chain with reward 1: V* = 1 / (1 - gamma) = 100000, within the
  // sweeps the contraction bound gives
  finite_mdp m = dense_model(2, 1, 0.99999, {1.0, 0.0, 0.0, 1.0}, {1.0, 0.0, 0.0, 0.0}, {false, true});
  const optimal_values full = value_iteration(m);
  REQUIRE(full.converged);
  CHECK(full.iterations <= value_iteration_sweeps(m.gamma));
  CHECK(full.v[0] == doctest::Approx(100000.0).epsilon(1e-9));
  CHECK(std::fabs(full.v[0] - 100000.0) <= full.error_bound + 1e-6);
  // the bound: gamma^k <= accuracy and gamma^(k-1) <= tolerance / (1 - gamma), 10% and 10 more
  const double g = 0.99999;
  const double k =
      std::max(std::log(value_iteration_accuracy) / std::log(g), 1 + std::log(1e-15 / (1 - g)) / std::log(g));
  CHECK(value_iteration_sweeps(g) == std::ceil(1.1 * k) + 10);
  CHECK(value_iteration_sweeps(0.0) == 1.0);
  // rewards of -10^6 whose values are all at most 0: judged at their own scale, 10^7
  m = dense_model(2, 1, 0.9, {1.0, 0.0, 0.0, 1.0}, {-1e6, 0.0, 0.0, 0.0}, {false, true});
  const optimal_values large = value_iteration(m);
  REQUIRE(large.converged);
  CHECK(large.v[0] == doctest::Approx(-1e7).epsilon(1e-12));
  // more work than the budget: refused before the first sweep, with the figures (the work is
  // sweeps x listed transitions: 1,000 here)
  finite_mdp chain;
  chain.states = 1000;
  chain.actions = 1;
  chain.gamma = 0.9999999;
  chain.absorbing.assign(1000, false);
  std::vector<listed_transition> rows;
  for (std::uint32_t x = 0; x < 1000; ++x) rows.push_back({x, 0, x + 1 < 1000 ? x + 1 : x, 1.0, 0.0});
  set_rows(chain, rows);
  const optimal_values refused = value_iteration(chain);
  CHECK_FALSE(refused.converged);
  CHECK(refused.iterations == 0);
  CHECK(refused.refusal.find("more than the 1e+11") != std::string::npos);
  CHECK(value_iteration_sweeps(chain.gamma) * 1000 > value_iteration_budget);
  // one transition fewer a sweep's worth under the budget: it runs
  chain.gamma = 0.9;
  CHECK(value_iteration(chain).converged);
}

TEST_CASE("MDP reader's size limits: pairs - the limit exactly") {
  // states x actions at most max_mdp_cells (2^24): exactly the limit is read up to its first row
  const auto head = [](std::size_t states, std::size_t actions) {
    return "# bdd MDP v1\nstates " + std::to_string(states) + "\nactions " + std::to_string(actions) + "\n";
  };
  finite_mdp m;
  std::string error;
  CHECK_FALSE(parse_mdp(head(max_mdp_cells / 256, 256), "m.mdp", m, error));
  CHECK(error.find("no transition rows") != std::string::npos);  // the shape itself was taken
  CHECK_FALSE(parse_mdp(head(max_mdp_cells / 256 + 1, 256), "m.mdp", m, error));
  CHECK(error == "m.mdp:3: states x actions = 16777472 is more than the 16777216 pairs a model may have");
  CHECK_FALSE(parse_mdp(head(max_mdp_states + 1, 1), "m.mdp", m, error));
  CHECK(error.find("'states' needs one integer from 1 to 16777216") != std::string::npos);
}
