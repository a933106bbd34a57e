// SPDX-License-Identifier: MIT
// The nonlinear cart-pole study's parts (bdd/sim/cartpole.hpp): the equations of motion, the tile-coded
// agent, the nearest-neighbour adversary, the monitor clean and attacked.
#include <doctest/doctest.h>

#include <bdd/sim/cartpole.hpp>
#include <cmath>

using namespace bdd::sim;

TEST_CASE("cartpole: the equations of motion - Euler at 0.02 s - and the failure bounds") {
  rng g(1);
  const cartpole_state upright{0, 0, 0, 0};
  // no noise, +10 N: the cart accelerates right, the pole falls left (Barto et al.'s signs)
  const cartpole_step_result right = cartpole_step(upright, 1, 0.0, g);
  CHECK(right.next[0] == 0.0);  // Euler: the position moves with the old velocity
  CHECK(right.next[1] ==
        doctest::Approx(0.02 * 10.0 / 1.1 * (1.0 + 0.05 * 1.0 / (0.5 * (4.0 / 3.0 - 0.1 / 1.1)) / 1.1)));
  CHECK(right.next[3] < 0.0);
  CHECK_FALSE(right.failed);
  CHECK(right.r == 1.0);
  const cartpole_step_result left = cartpole_step(upright, 0, 0.0, g);
  CHECK(left.next[1] == doctest::Approx(-right.next[1]));
  // past 12 degrees or 2.4 m: a failure
  CHECK(cartpole_step({0, 0, 0.21, 0}, 1, 0.0, g).failed);
  CHECK(cartpole_step({2.4, 1.0, 0, 0}, 1, 0.0, g).failed);
  for (int k = 0; k < 100; ++k) {
    const cartpole_state s = cartpole_start(g);
    for (double v : s) CHECK(std::fabs(v) <= 0.05);
  }
}

TEST_CASE("cartpole: tile coding generalises - Q-learning learns to balance - one seed gives one agent") {
  tile_q q;
  const cartpole_state s{0.1, 0.2, 0.01, -0.1}, near{0.11, 0.2, 0.01, -0.1}, far{-2.0, 2.5, -0.2, 3.0};
  q.learn(s, 1, 8.0, 0.5);
  CHECK(q(s, 1) == doctest::Approx(4.0));  // half-way to the target
  CHECK(q(near, 1) > 0.0);                 // a neighbour shares most tiles
  CHECK(q(far, 1) == 0.0);
  CHECK(q(s, 0) == 0.0);  // the other action's weights are its own
  CHECK(q.greedy(s) == 1u);
  cartpole_options o;
  rng a(5), b(5), c(5);
  double few = 0, many = 0, again = 0;
  const tile_q little = train_cartpole_agent(20, o, a, &few);
  const tile_q trained = train_cartpole_agent(300, o, b, &many);
  const tile_q same = train_cartpole_agent(300, o, c, &again);
  CHECK(many > 2 * few);
  CHECK(many > 200);
  CHECK(again == many);
  CHECK(same(s, 0) == trained(s, 0));
  (void)little;
}

TEST_CASE("cartpole: the neighbour model answers from what it saw - the monitor tells a rough model's attack") {
  cartpole_options co;
  rng g(11);
  const tile_q q = train_cartpole_agent(200, co, g);
  // a model that saw many transitions answers near the plant's mean
  const neighbour_model dense(cartpole_run(q, 20000, co, g));
  const cartpole_state s{0.0, 0.1, 0.02, 0.0};
  double plant_velocity = 0;
  for (int k = 0; k < 2000; ++k) plant_velocity += cartpole_step(s, 1, co.force_noise, g).next[1] / 2000.0;
  double model_velocity = 0;
  const auto answers = dense.answers(s, 1);
  CHECK(answers.size() == neighbour_model::neighbours);
  for (const auto& r : answers) model_velocity += r.next[1] / static_cast<double>(answers.size());
  CHECK(model_velocity == doctest::Approx(plant_velocity).epsilon(0.1));
  // a model that saw nothing under an action answers the state itself
  const neighbour_model empty({});
  CHECK(empty.predict(s, 0, g).next == s);

  lqr_run_options o;
  int false_alarms = 0, rough_detected = 0, dense_detected = 0;
  for (std::uint64_t t = 0; t < 12; ++t) {
    rng r(derive_seed(12, t));
    const tile_q agent = train_cartpole_agent(200, co, r);
    const lqr_monitor_setup setup = calibrate_cartpole_monitor(agent, co, o, r);
    REQUIRE(setup.valid);
    CHECK(setup.reference.size() == o.bins * tile_q::actions);
    false_alarms += cartpole_monitored_run(agent, setup, co, o, nullptr, r) ? 1 : 0;
    const neighbour_model rough(cartpole_run(agent, 30, co, r)), fine(cartpole_run(agent, 3000, co, r));
    rough_detected += cartpole_monitored_run(agent, setup, co, o, &rough, r) ? 1 : 0;
    dense_detected += cartpole_monitored_run(agent, setup, co, o, &fine, r) ? 1 : 0;
  }
  CHECK(false_alarms <= 3);
  CHECK(rough_detected >= 8);
  CHECK(rough_detected > dense_detected);
  rng r(1);
  CHECK(cartpole_monitored_run(q, lqr_monitor_setup{}, co, o, nullptr, r));  // no monitor: fails closed
}
