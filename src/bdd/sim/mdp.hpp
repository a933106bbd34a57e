// SPDX-License-Identifier: MIT
// bdd/sim/mdp.hpp -- finite MDPs, value iteration, and the paper's random-walk MDP.
#ifndef BDD_SIM_MDP_HPP
#define BDD_SIM_MDP_HPP

#include <cstddef>
#include <string>
#include <vector>

namespace bdd::sim {

/// A finite MDP with transition tensor P(x'|x,u) and reward r(x,u,x'), stored row-major:
/// index (x*M + u)*N + x'.
struct finite_mdp {
  std::size_t states = 0, actions = 0;
  std::vector<double> transition;  // P(x'|x,u)
  std::vector<double> reward;      // r(x,u,x')
  std::vector<bool> absorbing;     // per state: every action stays
  double gamma = 0.0;

  double p(std::size_t x, std::size_t u, std::size_t xn) const { return transition[(x * actions + u) * states + xn]; }
  double r(std::size_t x, std::size_t u, std::size_t xn) const { return reward[(x * actions + u) * states + xn]; }
  const double* row(std::size_t x, std::size_t u) const { return &transition[(x * actions + u) * states]; }
};

/// The accuracy value iteration guarantees, relative to the values' scale S = max(1, R / (1 - gamma)),
/// R = max |r| (|V*| <= R / (1 - gamma)): max |V - V*| at most this times S.
inline constexpr double value_iteration_accuracy = 1e-9;
/// The most multiply-adds value iteration may spend (about a minute on one core): a model whose
/// contraction bound needs more is refused before the first sweep.
inline constexpr double value_iteration_budget = 1e11;

/// The sweeps value iteration needs from V = 0 at discount gamma: the contraction gives
/// |Q_k - Q_{k-1}| <= gamma^(k-1) R and |V_k - V*| <= gamma / (1 - gamma) |Q_k - Q_{k-1}|, so the
/// stopping test (below) holds once gamma^k <= value_iteration_accuracy and gamma^(k-1) <=
/// tolerance / (1 - gamma); 10% and 10 sweeps more for rounding. Independent of R: both tests are
/// relative to S. 1 for gamma = 0.
double value_iteration_sweeps(double gamma, double tolerance = 1e-15);

/// Q* and V* of an MDP, by value iteration to machine precision: until the last change is at most
/// `tolerance` times S and the contraction bound gamma / (1 - gamma) * change puts V within
/// value_iteration_accuracy * S of V*. Refused before it starts (`refusal` says why, nothing is
/// computed) if value_iteration_sweeps(gamma) sweeps of states x actions x states entries exceed
/// value_iteration_budget; stopped after that many sweeps. `converged` says whether the test held; a
/// caller uses the values only if it did.
struct optimal_values {
  std::vector<double> q;  // x*M + u
  std::vector<double> v;  // x
  int iterations = 0;
  double residual = 0.0;     // max |Q - T Q| at the end
  double error_bound = 0.0;  // gamma / (1 - gamma) * residual: max |V - V*| at most this
  bool converged = false;
  std::string refusal;  // why it did not start ("" if it did)
};
optimal_values value_iteration(const finite_mdp& mdp, double tolerance = 1e-15);

/// Where the paper's experiment section is silent, the harness reads it one way by default and
/// offers the other as an option. All readings live here.
struct random_walk_options {
  /// r(x,u,x') = R(x') (default: the refined model, so that P-hat's error also shifts the reward)
  /// or R(x) (reward of the state left).
  enum class reward_of { next_state, current_state } reward = reward_of::next_state;
  /// When a walk reaches an absorbing edge: restart at a uniformly random interior state (default;
  /// every sample stays informative) or stay there until the episode ends.
  enum class at_edge { restart, stay } edge = at_edge::restart;
  /// Steps per episode; every episode starts at a uniformly random interior state.
  std::size_t episode_length = 1000;
  double gamma = 0.4;
};

/// States -5..5 (index s+5), actions -1/0/+1 (index a+1), kernel 0.05/0.15/0.60/0.15/0.05 around s+a
/// with mass beyond an edge assigned to the edge, edges absorbing, R(s) = 5 - |s|.
finite_mdp make_random_walk(const random_walk_options& options);

inline constexpr std::size_t walk_states = 11;
inline constexpr std::size_t walk_actions = 3;

std::string describe(const random_walk_options& options);

}  // namespace bdd::sim

#endif  // BDD_SIM_MDP_HPP
