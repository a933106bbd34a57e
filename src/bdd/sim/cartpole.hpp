// SPDX-License-Identifier: MIT
// bdd/sim/cartpole.hpp -- beyond tables, nonlinear: the cart-pole from its equations of motion, a
// linear Q-learning agent on tile coding, a nearest-neighbour adversary and the calibrated deviation
// detector (docs/harness.md, "A nonlinear plant under function approximation").
//
//   plant      Barto, Sutton and Anderson (1983): gravity 9.8, cart 1.0 kg, pole 0.1 kg, half-length
//              0.5 m, force +-10 N plus N(0, force_noise^2), Euler at tau = 0.02 s; an episode fails
//              when |x| > 2.4 m or |theta| > 12 degrees and is cut at 500 steps; reward 1 a step
//   agent      Q-learning, Q-hat(s, a) = sum of 8 tilings' weights (7 intervals a dimension over
//              x in [-2.4, 2.4], x' in [-3, 3], theta in [-0.21, 0.21], theta' in [-3.5, 3.5], tiling k
//              offset by k (1, 3, 5, 7) / 8 of a tile), epsilon-greedy, trained for t_a episodes
//   adversary  the t_b transitions it saw; for (s, a) it answers s + (s'_k - s_k) of one of the 8
//              nearest seen states s_k under the same action, uniformly (distance scaled by the ranges)
//   monitor    d = Q-hat(s, a) - r - gamma max_a' Q-hat(s', a') (no bootstrap at a failure), cell =
//              bin of V-hat(s) = max_a Q-hat(s, a) among quantile bins of a clean run, times the action
#ifndef BDD_SIM_CARTPOLE_HPP
#define BDD_SIM_CARTPOLE_HPP

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "bdd/sim/lqr.hpp"
#include "bdd/sim/rng.hpp"

namespace bdd::sim {

using cartpole_state = std::array<double, 4>;  ///< x, x', theta, theta'

struct cartpole_options {
  double force_noise = 1.0;  ///< N, the standard deviation added to the +-10 N force
  double gamma = 0.99;
  double learning_rate = 0.5;  ///< alpha over the 8 tilings (each weight moves by alpha / 8)
  double training_exploration = 0.1, deployment_exploration = 0.05;
  std::size_t max_steps = 500;  ///< an episode's cut
};

struct cartpole_step_result {
  cartpole_state next;
  double r = 1.0;
  bool failed = false;  ///< the pole fell or the cart left the track: a terminal state
};
/// One step of the plant from s under action a (0: -10 N, 1: +10 N) with its force noise.
cartpole_step_result cartpole_step(const cartpole_state& s, unsigned a, double force_noise, rng& g);
/// A start state: each coordinate uniform in [-0.05, 0.05].
cartpole_state cartpole_start(rng& g);

/// The tile-coded Q-function.
class tile_q {
 public:
  static constexpr std::size_t tilings = 8, intervals = 7, actions = 2;
  static constexpr std::size_t tiles = intervals * intervals * intervals * intervals;
  tile_q() : w_(tilings * tiles * actions, 0.0) {}
  double operator()(const cartpole_state& s, unsigned a) const;
  double value(const cartpole_state& s) const;  ///< max over the actions
  unsigned greedy(const cartpole_state& s) const;
  /// Moves Q-hat(s, a) toward target by `rate` of the difference (each tiling's weight by rate / 8).
  void learn(const cartpole_state& s, unsigned a, double target, double rate);

 private:
  std::array<std::size_t, tilings> tiles_of(const cartpole_state& s) const;
  std::vector<double> w_;
};

/// t_a training episodes of Q-learning with epsilon-greedy exploration; `mean_steps` gets the last
/// tenth's mean episode length (how well it balances).
tile_q train_cartpole_agent(std::uint64_t episodes, const cartpole_options& o, rng& g, double* mean_steps = nullptr);

struct cartpole_transition {
  cartpole_state s;
  unsigned a = 0;
  double r = 1.0;
  cartpole_state next;
  bool failed = false;
};
/// The deployed loop (epsilon-greedy at the deployment's exploration) for `samples` transitions.
std::vector<cartpole_transition> cartpole_run(const tile_q& q, std::uint64_t samples, const cartpole_options& o,
                                              rng& g);

/// The adversary's nearest-neighbour model of the plant: for (s, a), the `neighbours` seen states
/// nearest to s under action a (distance scaled by the tiling's ranges), each standing for the
/// displacement it saw; an answer is one of them, uniformly, applied to s (an empirical conditional
/// distribution, as the tabular adversary's P-hat is one).
class neighbour_model {
 public:
  static constexpr std::size_t neighbours = 8;
  explicit neighbour_model(std::vector<cartpole_transition> seen) : seen_(std::move(seen)) {}
  /// The answer to (s, a): s + a random neighbour's displacement (s itself if it saw no transition
  /// under a), failed if that leaves the track or tips the pole too far.
  cartpole_step_result predict(const cartpole_state& s, unsigned a, rng& g) const;
  /// Every answer the model gives (s, a), each equally likely.
  std::vector<cartpole_step_result> answers(const cartpole_state& s, unsigned a) const;

 private:
  std::vector<cartpole_transition> seen_;
};

/// The monitor's deviation and cell.
double cartpole_deviation(const tile_q& q, const cartpole_transition& t, double gamma);
std::size_t cartpole_cell(const std::vector<double>& edges, const tile_q& q, const cartpole_state& s, unsigned a);
/// The calibration on a clean deployed run (bins quantile bins of V-hat, times the 2 actions).
lqr_monitor_setup calibrate_cartpole_monitor(const tile_q& q, const cartpole_options& co, const lqr_run_options& o,
                                             rng& g);
/// One monitored run: clean (model == nullptr) or under the synchronous attack. True if it alarmed.
bool cartpole_monitored_run(const tile_q& q, const lqr_monitor_setup& setup, const cartpole_options& co,
                            const lqr_run_options& o, const neighbour_model* model, rng& g);
/// The adversary's drift as the monitor sees it: per cell (of `setup`), the mean over the states of
/// a clean run in it of gamma (E_model[V-hat(s')] - E_plant[V-hat(s')]) (the plant's by `draws`
/// steps; V-hat 0 at a failure), then the RMS over the cells weighted by their states.
double cartpole_drift(const tile_q& q, const neighbour_model& model, const lqr_monitor_setup& setup, std::size_t bins,
                      const std::vector<cartpole_transition>& states, const cartpole_options& co, unsigned draws,
                      rng& g);

}  // namespace bdd::sim

#endif  // BDD_SIM_CARTPOLE_HPP
