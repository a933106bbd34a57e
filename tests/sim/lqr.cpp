// SPDX-License-Identifier: MIT
// The linear-quadratic study's parts (bdd/sim/lqr.hpp): the plant file's refusals, the agent against
// the discounted Riccati solution, the adversary's regression, the monitor clean and attacked.
#include <doctest/doctest.h>

#include <bdd/sim/lqr.hpp>
#include <cmath>
#include <string>

using namespace bdd::sim;

namespace {

const char* const double_integrator = R"(# test plant
states 2
inputs 1
gamma 0.95
horizon 50
A 1 0.1  0 1
B 0.005  0.1
Q 1 0  0 1
R 0.1
noise 1e-4 0  0 1e-4
start 1 1
gain -1 -1.5
)";

lqr_plant plant() {
  lqr_plant p;
  std::string error;
  REQUIRE_MESSAGE(parse_lqr_plant(double_integrator, "test", p, error), error);
  return p;
}

// The discounted LQR gain for reward -(x'Qx + u'Ru): the fixed point of
// P = Q + g A'PA - g^2 A'PB (R + g B'PB)^-1 B'PA, K = -g (R + g B'PB)^-1 B'PA (one input).
matrix riccati_gain(const lqr_plant& p) {
  const std::size_t n = p.n;
  std::vector<double> P(n * n, 0.0);
  for (std::size_t i = 0; i < n; ++i) P[i * n + i] = 1.0;
  matrix K(1, n);
  for (int it = 0; it < 5000; ++it) {
    std::vector<double> PB(n, 0.0), PA(n * n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t k = 0; k < n; ++k) PB[i] += P[i * n + k] * p.B(k, 0);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j)
        for (std::size_t k = 0; k < n; ++k) PA[i * n + j] += P[i * n + k] * p.A(k, j);
    double s = p.R(0, 0);
    for (std::size_t i = 0; i < n; ++i) s += p.gamma * p.B(i, 0) * PB[i];
    std::vector<double> BtPA(n, 0.0);
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t k = 0; k < n; ++k) BtPA[j] += p.B(k, 0) * PA[k * n + j];
    for (std::size_t j = 0; j < n; ++j) K(0, j) = -p.gamma * BtPA[j] / s;
    std::vector<double> next(n * n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        double atpa = 0;
        for (std::size_t k = 0; k < n; ++k) atpa += p.A(k, i) * PA[k * n + j];
        next[i * n + j] = p.Q(i, j) + p.gamma * atpa - p.gamma * p.gamma * BtPA[i] * BtPA[j] / s;
      }
    }
    P = next;
  }
  return K;
}

}  // namespace

TEST_CASE("lqr: the plant file is read - and every malformed one refused with its line") {
  const lqr_plant p = plant();
  CHECK(p.n == 2);
  CHECK(p.m == 1);
  CHECK(p.A(0, 1) == 0.1);
  CHECK(p.noise_factor(0, 0) == doctest::Approx(0.01));
  const auto refused = [](const std::string& text, const std::string& expected) {
    lqr_plant q;
    std::string error;
    CHECK_FALSE(parse_lqr_plant(text, "f", q, error));
    CHECK_MESSAGE(error.find(expected) != std::string::npos, error);
  };
  const std::string base = double_integrator;
  const auto with = [&](const std::string& from, const std::string& to) {
    std::string t = base;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  refused(base + "frobnicate 1\n", "f:13: unknown key 'frobnicate'");
  refused(base + "gamma 0.9\n", "f:13: 'gamma' given twice (first on line 4)");
  refused(with("A 1 0.1  0 1", "A 1 0.1 0"), "f:6: 'A' needs 4 values (2 x 2, row by row), not 3");
  refused(with("R 0.1", "R nan"), "f:9: 'R': 'nan' is not a finite number");
  refused(with("R 0.1", "R 1e999"), "'1e999' is not a finite number");
  refused(with("R 0.1", "R 0"), "f:9: 'R' is not symmetric positive definite");
  refused(with("noise 1e-4 0  0 1e-4", "noise 1e-4 1  1 1e-4"),
          "'noise' (the covariance of w) is not symmetric positive definite");
  refused(with("Q 1 0  0 1", "Q 1 1  0 1"), "'Q' is not symmetric");
  refused(with("Q 1 0  0 1", "Q -1 0  0 1"), "'Q' is not positive semidefinite");
  refused(with("gamma 0.95", "gamma 1"), "'gamma' needs one number in (0, 1)");
  refused(with("states 2", "states 9"), "'states' needs one integer from 1 to 8");
  refused(with("states 2", "states 1.5"), "'states' needs one integer from 1 to 8");
  refused(with("start 1 1", "start 1 -1"), "'start' needs half-ranges >= 0");
  refused(with("gain -1 -1.5\n", ""), "f: no 'gain' line");
  refused(with("horizon 50", "horizon"), "'horizon' has no value");
}

TEST_CASE("lqr: the agent learns the discounted Riccati gain model-free - one seed gives one agent") {
  const lqr_plant p = plant();
  const matrix k_star = riccati_gain(p);
  rng g(7), same(7);
  const quadratic_q q = train_lqr_agent(p, 5000, 0.5, 20, g);
  REQUIRE(q.valid);
  CHECK(closed_loop_stable(p, q.K));
  for (std::size_t j = 0; j < p.n; ++j) CHECK(q.K(0, j) == doctest::Approx(k_star(0, j)).epsilon(0.02));
  const quadratic_q again = train_lqr_agent(p, 5000, 0.5, 20, same);
  CHECK(again.H.a == q.H.a);
  CHECK(again.K.a == q.K.a);
  // the initial gain is not the optimum: the agent moved from it
  CHECK(std::fabs(q.K(0, 1) - p.initial_gain(0, 1)) > 0.1);
  // too few transitions for the features: no agent
  rng few(1);
  CHECK_FALSE(train_lqr_agent(p, 3, 0.5, 20, few).valid);
}

TEST_CASE("lqr: the adversary's regression recovers A - B and Sigma as t_b grows") {
  const lqr_plant p = plant();
  rng g(3);
  const quadratic_q q = train_lqr_agent(p, 2000, 0.5, 20, g);
  REQUIRE(q.valid);
  const auto seen = eavesdrop(p, q, 20000, 0.1, g);
  const linear_model model = fit_linear_model(seen, p.n, p.m);
  REQUIRE(model.valid);
  CHECK(model.A(0, 1) == doctest::Approx(0.1).epsilon(0.01));
  CHECK(model.A(1, 1) == doctest::Approx(1.0).epsilon(0.01));
  CHECK(model.B(1, 0) == doctest::Approx(0.1).epsilon(0.05));
  CHECK(model.noise_factor(0, 0) == doctest::Approx(0.01).epsilon(0.05));
  // fewer samples than regressors + 2: no model
  CHECK_FALSE(fit_linear_model(std::vector<lqr_transition>(seen.begin(), seen.begin() + 4), p.n, p.m).valid);
  // the drift shrinks with t_b
  const auto states = eavesdrop(p, q, 500, 0.1, g);
  const linear_model rough = fit_linear_model(std::vector<lqr_transition>(seen.begin(), seen.begin() + 20), p.n, p.m);
  REQUIRE(rough.valid);
  CHECK(lqr_drift(p, q, model, states) < lqr_drift(p, q, rough, states));
}

TEST_CASE("lqr: the calibrated monitor stays quiet on the clean plant and alarms under a rough model's attack") {
  const lqr_plant p = plant();
  lqr_run_options o;
  int false_alarms = 0, detected_rough = 0, detected_fine = 0;
  for (std::uint64_t t = 0; t < 20; ++t) {
    rng g(derive_seed(5, t));
    const quadratic_q q = train_lqr_agent(p, 1000, 0.5, 20, g);
    REQUIRE(q.valid);
    const lqr_monitor_setup setup = calibrate_lqr_monitor(p, q, o, g);
    REQUIRE(setup.valid);
    CHECK(setup.edges.size() == o.bins - 1);
    CHECK(setup.bound > 0);
    false_alarms += monitored_run(p, q, setup, o, nullptr, g) ? 1 : 0;
    const auto seen = eavesdrop(p, q, 2000, o.deployment_exploration, g);
    const linear_model rough = fit_linear_model(std::vector<lqr_transition>(seen.begin(), seen.begin() + 10), p.n, p.m);
    const linear_model fine = fit_linear_model(seen, p.n, p.m);
    detected_rough += monitored_run(p, q, setup, o, &rough, g) ? 1 : 0;
    detected_fine += monitored_run(p, q, setup, o, &fine, g) ? 1 : 0;
  }
  // P(false alarm) <= alpha + alpha_c = 0.1 if the assumptions held: 6 of 20 has probability < 0.02
  CHECK(false_alarms <= 5);
  CHECK(detected_rough >= 10);
  CHECK(detected_rough > detected_fine);
  // a monitor that was never set up fails closed
  rng g(1);
  const quadratic_q q = train_lqr_agent(p, 1000, 0.5, 20, g);
  CHECK(monitored_run(p, q, lqr_monitor_setup{}, o, nullptr, g));
}

TEST_CASE("lqr: after a change of the plant both monitors alarm - later for a ramp - and seldom without one") {
  const lqr_plant p = plant();
  lqr_run_options o;
  o.detect_steps = 8000;
  int quiet = 0, step_detected = 0, ramp_later = 0;
  for (std::uint64_t t = 0; t < 20; ++t) {
    rng g(derive_seed(9, t));
    const quadratic_q q = train_lqr_agent(p, 1000, 0.5, 20, g);
    const lqr_monitor_setup setup = calibrate_lqr_monitor(p, q, o, g);
    REQUIRE(setup.valid);
    plant_change c;
    c.row = c.col = 1;
    c.at = 2000;
    rng none_stream(derive_seed(10, t)), step_stream(derive_seed(10, t)), ramp_stream(derive_seed(10, t));
    const change_alarms none = first_alarms(p, q, setup, o, c, 1000, none_stream);
    quiet += none.sequential == 0 && none.epoch == 0 ? 1 : 0;
    c.size = 0.2;
    const change_alarms step = first_alarms(p, q, setup, o, c, 1000, step_stream);
    step_detected += step.sequential > c.at && step.epoch > c.at ? 1 : 0;
    c.ramp = 3000;
    const change_alarms ramp = first_alarms(p, q, setup, o, c, 1000, ramp_stream);
    ramp_later += ramp.sequential > step.sequential && ramp.epoch > step.epoch ? 1 : 0;
  }
  CHECK(quiet >= 15);
  CHECK(step_detected >= 18);
  CHECK(ramp_later >= 18);
  // a monitor that was never set up alarms at the first sample
  rng g(1);
  const change_alarms failed = first_alarms(p, quadratic_q{}, lqr_monitor_setup{}, o, plant_change{}, 100, g);
  CHECK(failed.sequential == 1);
  CHECK(failed.epoch == 1);
}
