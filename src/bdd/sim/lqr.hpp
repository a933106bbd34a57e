// SPDX-License-Identifier: MIT
// bdd/sim/lqr.hpp -- beyond tables: a linear-quadratic plant, a model-free agent, a learning
// adversary and the deviation detector (docs/harness.md, "Model-free LQR").
//
//   plant      x' = A x + B u + w, w ~ N(0, Sigma); reward r = -(x'Qx + u'Ru), discount gamma;
//              episodes of `horizon` steps from x0 with entry i uniform in [-start_i, start_i]
//   agent      least-squares policy iteration on quadratic features (Bradtke, Ydstie and Barto,
//              "Adaptive linear quadratic control using policy iteration", 1994; Lagoudakis and
//              Parr's LSTD-Q): Q-hat(x, u) = z'Hz + c, z = (x, u), from t_a transitions taken with
//              u = K0 x + exploration noise; the policy u = K x, K = -H_uu^-1 H_ux
//   adversary  eavesdrops t_b transitions of the deployed loop, fits (A-hat, B-hat) by least squares
//              and Sigma-hat from the residuals, then feeds the agent states drawn from its model
//              (the synchronous attack: from the first monitored sample on)
//   monitor    d = Q-hat(x, u) - r - gamma Q-hat(x', K x'), cell = the bin of V-hat(x) = Q-hat(x, Kx)
//              among `bins` quantile bins of a clean calibration run; the deviation detector in
//              sequential mode, calibrated on that run (bdd::calibrate)
#ifndef BDD_SIM_LQR_HPP
#define BDD_SIM_LQR_HPP

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "bdd/sim/rng.hpp"

namespace bdd::sim {

/// A row-major dense matrix of doubles.
struct matrix {
  std::size_t rows = 0, cols = 0;
  std::vector<double> a;
  matrix() = default;
  matrix(std::size_t r, std::size_t c) : rows(r), cols(c), a(r * c, 0.0) {}
  double& operator()(std::size_t i, std::size_t j) { return a[i * cols + j]; }
  double operator()(std::size_t i, std::size_t j) const { return a[i * cols + j]; }
};

inline constexpr std::size_t max_lqr_states = 8, max_lqr_inputs = 4;

struct lqr_plant {
  std::size_t n = 0, m = 0;   ///< states, inputs
  matrix A, B, Q, R, noise;   ///< noise: Sigma, the covariance of w
  matrix noise_factor;        ///< L with L L' = Sigma (Cholesky)
  matrix initial_gain;        ///< K0 (m x n): the behaviour policy's gain while the agent learns
  std::vector<double> start;  ///< x0's half-ranges
  double gamma = 0.0;
  std::size_t horizon = 0;  ///< steps per episode
};

/// Parses a plant file (docs/harness.md gives the format): false with "NAME:LINE: what" on a
/// malformed one (unknown or repeated key, a count of values that does not fit the shape, a value
/// not finite, Sigma not positive definite, gamma not in (0, 1), ...).
bool parse_lqr_plant(const std::string& text, const std::string& name, lqr_plant& out, std::string& error);
bool read_lqr_plant(const std::string& path, lqr_plant& out, std::string& error);

/// One standard normal (Box-Muller from two uniforms, the second discarded).
double standard_normal(rng& g);

/// The learned Q-function: Q-hat(x, u) = z'Hz + c over z = (x, u), and its greedy gain.
struct quadratic_q {
  matrix H;  ///< (n + m) x (n + m), symmetric
  double c = 0.0;
  matrix K;            ///< m x n: u = K x
  bool valid = false;  ///< H_uu positive definite at every iteration (else the agent failed)
  double operator()(const std::vector<double>& x, const std::vector<double>& u) const;
  /// V-hat(x) = Q-hat(x, K x)
  double value(const std::vector<double>& x) const;
};

struct lqr_transition {
  std::vector<double> x, u;
  double r = 0.0;
  std::vector<double> x_next;
};

/// The plant's next state and reward from (x, u), with its own noise.
void plant_step(const lqr_plant& p, const std::vector<double>& x, const std::vector<double>& u, rng& g,
                std::vector<double>& x_next, double& r);
/// A start state of an episode.
std::vector<double> start_state(const lqr_plant& p, rng& g);

/// The agent: `samples` transitions with u = K0 x + N(0, exploration^2) per input, in episodes of the
/// plant's horizon, then least-squares policy iteration (at most `iterations`) on them.
quadratic_q train_lqr_agent(const lqr_plant& p, std::uint64_t samples, double exploration, unsigned iterations, rng& g);

/// The adversary's model: (A-hat, B-hat) by least squares, Sigma-hat from the residuals.
struct linear_model {
  matrix A, B, noise_factor;  ///< noise_factor: Cholesky factor of Sigma-hat
  bool valid = false;         ///< the regression was solvable and Sigma-hat positive definite
};
linear_model fit_linear_model(const std::vector<lqr_transition>& seen, std::size_t n, std::size_t m);

/// Whether x' = (A + B K) x is stable (the spectral radius below 1, by ||(A+BK)^256|| < 1).
bool closed_loop_stable(const lqr_plant& p, const matrix& K);

/// A trial's monitor: the cells' edges, the references and the bound from a clean calibration run.
struct lqr_monitor_setup {
  std::vector<double> edges;  ///< bins - 1 ascending V-hat values
  std::vector<double> reference;
  double bound = 0.0, sigma = 0.0;
  bool valid = false;  ///< calibration accepted
};
struct lqr_run_options {
  std::uint64_t calibration_steps = 20000, detect_steps = 5000;
  std::size_t bins = 8;
  double deployment_exploration = 0.1;  ///< the deployed loop's own exploration noise (per input)
  double alpha = 0.05, calibration_alpha = 0.05;
  double sigma_factor = 1.0;  ///< sigma = factor * the largest per-cell sample standard deviation of d
};
/// Cell of a state among the edges.
std::size_t lqr_cell(const std::vector<double>& edges, double value);
/// The edges of `bins` quantile bins of the values (the k/bins quantiles, k = 1 .. bins - 1).
std::vector<double> quantile_edges(std::vector<double> values, std::size_t bins);
/// Calibrates a monitor of n_cells cells from a clean run's (cell, d): sigma = o.sigma_factor times the
/// largest per-cell sample standard deviation, then bdd::calibrate with o.calibration_alpha and at
/// least 2 samples a cell; setup.edges are left as they are. False (setup.valid false) if refused.
bool calibrate_cells(const std::vector<std::size_t>& cells, const std::vector<double>& d, std::size_t n_cells,
                     const lqr_run_options& o, lqr_monitor_setup& setup);
/// Runs the calibration (clean plant, the deployed policy) and returns the monitor's setup.
lqr_monitor_setup calibrate_lqr_monitor(const lqr_plant& p, const quadratic_q& q, const lqr_run_options& o, rng& g);
/// The transitions an eavesdropper sees on the deployed loop.
std::vector<lqr_transition> eavesdrop(const lqr_plant& p, const quadratic_q& q, std::uint64_t samples,
                                      double exploration, rng& g);
/// One monitored run of detect_steps samples: clean (model == nullptr) or under the synchronous
/// attack with the adversary's model. True if the monitor alarmed.
bool monitored_run(const lqr_plant& p, const quadratic_q& q, const lqr_monitor_setup& setup, const lqr_run_options& o,
                   const linear_model* model, rng& g);
/// The dual problem, no adversary: the plant itself changes after training. From sample `at` on,
/// A(row, col) is A(row, col) + size * min(1, (k - at + 1) / ramp) (ramp 0: a step).
struct plant_change {
  std::size_t row = 0, col = 0;
  double size = 0.0;
  std::uint64_t at = 0, ramp = 0;
};
/// The samples (counted from 1) at which the two monitors of one stream first alarm -- the
/// sequential deviation detector and the epoch detector with windows of `window` samples, both with
/// the setup's references and bound -- 0 for no alarm within detect_steps. A monitor that could not
/// be set up alarms at sample 1; a refused sample is an alarm there.
struct change_alarms {
  std::uint64_t sequential = 0, epoch = 0;
};
change_alarms first_alarms(const lqr_plant& p, const quadratic_q& q, const lqr_monitor_setup& setup,
                           const lqr_run_options& o, const plant_change& change, std::uint64_t window, rng& g);

/// The adversary's drift: the RMS over the states of a clean run of
/// gamma (E_model[V-hat(x')] - E_plant[V-hat(x')]) at (x, u) -- what the attack adds to d's mean.
double lqr_drift(const lqr_plant& p, const quadratic_q& q, const linear_model& model,
                 const std::vector<lqr_transition>& states);

}  // namespace bdd::sim

#endif  // BDD_SIM_LQR_HPP
