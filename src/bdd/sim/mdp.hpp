// SPDX-License-Identifier: MIT
// bdd/sim/mdp.hpp -- finite MDPs, value iteration, and the paper's random-walk MDP.
#ifndef BDD_SIM_MDP_HPP
#define BDD_SIM_MDP_HPP

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace bdd::sim {

/// P(.|x,u) for every pair (x, u) (cell x*M + u) as the pair's listed successors, in compressed
/// rows: cell c lists next[row_start[c] .. row_start[c+1]) in ascending order with their
/// probabilities. A successor not listed has probability 0. A cell flagged `uniform` is the uniform
/// row 1/N over every state whatever it lists (an adversary's estimate of a pair it never saw);
/// `uniform` is empty when no cell is. Memory: 8 (cells + 1) + 12 listed (+ cells) bytes.
struct transition_kernel {
  std::size_t states = 0, actions = 0;
  std::vector<std::uint64_t> row_start;  // cells + 1
  std::vector<std::uint32_t> next;       // per listed successor
  std::vector<double> probability;       // per listed successor
  std::vector<std::uint8_t> uniform;     // per cell, or empty

  std::size_t cells() const { return states * actions; }
  std::size_t begin(std::size_t cell) const { return static_cast<std::size_t>(row_start[cell]); }
  std::size_t end(std::size_t cell) const { return static_cast<std::size_t>(row_start[cell + 1]); }
  bool is_uniform(std::size_t cell) const { return !uniform.empty() && uniform[cell] != 0; }
  /// Where x' is listed in cell's row, or npos. O(log listed) (binary search).
  std::size_t find(std::size_t cell, std::size_t x_next) const;
  /// P(x'|x,u), whether listed or not.
  double p(std::size_t x, std::size_t u, std::size_t x_next) const;
  /// The most successors a cell lists.
  std::size_t widest_row() const;
  static constexpr std::size_t npos = ~std::size_t{0};
};

/// A finite MDP: its transition kernel P(x'|x,u) and the reward r(x,u,x') of every listed
/// transition (reward[i] belongs to transition.next[i]); a transition that is not listed has reward
/// 0 (and probability 0). A listed transition may have probability 0: it only sets a reward.
struct finite_mdp {
  std::size_t states = 0, actions = 0;
  transition_kernel transition;
  std::vector<double> reward;   // per listed transition
  std::vector<bool> absorbing;  // per state: every action stays
  double gamma = 0.0;

  double p(std::size_t x, std::size_t u, std::size_t xn) const { return transition.p(x, u, xn); }
  double r(std::size_t x, std::size_t u, std::size_t xn) const;
  /// Whether some (x, u, x') is not listed (its reward, 0, then counts among the rewards).
  bool has_unlisted() const { return transition.next.size() < states * actions * states; }
};

/// One listed transition, for building a model from rows in any order (make_mdp_rows).
struct listed_transition {
  std::uint32_t x, u, x_next;
  double p, r;
};
/// The rows of a model from its transitions in any order: sorted by (x, u, x'). Each (x, u, x') at
/// most once (the caller checks: a file reader says which line repeats one).
void set_rows(finite_mdp& mdp, std::vector<listed_transition> transitions);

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
