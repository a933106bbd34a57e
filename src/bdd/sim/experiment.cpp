// SPDX-License-Identifier: MIT
// bdd/sim/experiment.cpp -- the plant, the theorems' limits, the streams, and a whole trial assembled from the parts.
#include "bdd/sim/experiment.hpp"

#include <algorithm>
#include <bdd/detector.hpp>
#include <bdd/epoch_detector.hpp>
#include <bdd/fixed.hpp>
#include <bdd/sample_distribution.hpp>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "bdd/sim/policy_walk.hpp"
#include "bdd/sim/walk.hpp"

namespace bdd::sim {

// ---- the plant ----------------------------------------------------------------------------------
finite_mdp make_mdp(const experiment_config& config) {
  return config.model ? *config.model : make_random_walk(config.walk);
}
std::string describe_plant(const experiment_config& c) {
  if (!c.model) return describe(c.walk);
  return "mdp=" + c.model_name + " (" + std::to_string(c.model->states) + "x" + std::to_string(c.model->actions) +
         ") edge=" + (c.walk.edge == random_walk_options::at_edge::restart ? "restart" : "stay") +
         " episode=" + std::to_string(c.walk.episode_length) + " gamma=" + std::to_string(c.model->gamma);
}

namespace {
// Whether every row lists every state, in order: a column is then its state.
bool lists_every_state(const finite_mdp& m) {
  const transition_kernel& k = m.transition;
  if (k.next.size() != m.states * m.actions * m.states) return false;
  for (std::size_t i = 0; i < k.next.size(); ++i) {
    if (k.next[i] != i % m.states) return false;
  }
  return true;
}
}  // namespace

plant::plant(const finite_mdp& m, const random_walk_options& w) : plant(m, w, m.transition) {}
plant::plant(const finite_mdp& m, const random_walk_options& w, const transition_kernel& estimate)
    : mdp(&m), width(m.transition.widest_row()), columns_are_states(lists_every_state(m)), walk(w) {
  const transition_kernel& listing = m.transition;
  if (estimate.next.size() != listing.next.size() || estimate.row_start != listing.row_start) {
    throw std::invalid_argument("plant: the estimate does not list the model's transitions");
  }
  if (width > max_plant_width) {
    throw std::invalid_argument("a pair lists " + std::to_string(width) + " successors: the walk takes at most " +
                                std::to_string(max_plant_width));
  }
  // The policy walk numbers its entries in 32 bits: states x 2^ceil(log2((A + 1) K)) of them.
  const std::uint64_t walk_entries =
      std::uint64_t{m.states} << policy_walk_detail::ceil_log2((m.actions + 1) * std::max<std::size_t>(width, 1));
  if (walk_entries > 0xFFFFFFFFu) {
    throw std::invalid_argument(std::to_string(m.states) + " states of " + std::to_string(m.actions) +
                                " actions with rows of up to " + std::to_string(width) +
                                " successors need a policy walk of " + std::to_string(walk_entries) +
                                " entries: more than 2^32");
  }
  const std::size_t cells = m.states * m.actions;
  std::vector<double> padded(cells * width, 0.0);
  column_state.assign(cells * width, 0);
  column_reward.assign(cells * width, 0.0);
  for (std::size_t c = 0; c < cells; ++c) {
    // An unseen pair's uniform row is its listed entries (1/N each) where they are every state;
    // otherwise it is drawn as such, and its columns are not used.
    const bool drawn_uniform = estimate.is_uniform(c) && !columns_are_states;
    if (drawn_uniform) {
      if (uniform.empty()) uniform.assign(cells, 0);
      uniform[c] = 1;
    }
    for (std::size_t i = listing.begin(c), col = 0; i < listing.end(c); ++i, ++col) {
      padded[c * width + col] = drawn_uniform ? 1.0 : estimate.probability[i];
      column_state[c * width + col] = listing.next[i];
      column_reward[c * width + col] = m.reward[i];
    }
    // Padding columns: probability 0, never drawn; they name the row's first state.
    for (std::size_t col = listing.end(c) - listing.begin(c); col < width; ++col) {
      column_state[c * width + col] = listing.next[listing.begin(c)];
    }
  }
  next_state = alias_tables(padded.data(), cells, width);
  fixed_shape_loops = has_walk_shape(m) && columns_are_states;
  const bool restart = w.edge == random_walk_options::at_edge::restart;
  restarts.assign(m.states, 0);
  for (std::size_t x = 0; x < m.states; ++x) {
    if (!m.absorbing[x]) interior.push_back(static_cast<std::uint32_t>(x));
    if (m.absorbing[x] && restart) restarts[x] = 1;
  }
}

namespace {
// sum over every x' of P-hat(x'|cell) (r(cell, x') + gamma v[x']), for an estimate listing what mdp
// lists: over the listed entries, or for a uniform row that does not list every state, (sum of the
// listed rewards + gamma * sum of v) / N (unlisted rewards are 0).
double expected_target(const finite_mdp& mdp, const transition_kernel& p_hat, std::size_t cell,
                       const std::vector<double>& v, double v_total) {
  const transition_kernel& k = mdp.transition;
  if (p_hat.is_uniform(cell) && k.end(cell) - k.begin(cell) != mdp.states) {
    double rewards = 0.0;
    for (std::size_t i = k.begin(cell); i < k.end(cell); ++i) rewards += mdp.reward[i];
    return (rewards + mdp.gamma * v_total) / static_cast<double>(mdp.states);
  }
  double sum = 0.0;
  for (std::size_t i = k.begin(cell); i < k.end(cell); ++i) {
    sum += p_hat.probability[i] * (mdp.reward[i] + mdp.gamma * v[k.next[i]]);
  }
  return sum;
}
double total(const std::vector<double>& v) {
  double s = 0.0;
  for (const double x : v) s += x;
  return s;
}
}  // namespace

theory_limits bdpm_limits(const finite_mdp& mdp, const std::vector<double>& q_hat, const transition_kernel& p_hat,
                          double nu) {
  const std::size_t n = mdp.states, m = mdp.actions;
  std::vector<double> v_hat(n);
  for (std::size_t k = 0; k < n; ++k) {
    v_hat[k] = *std::max_element(q_hat.begin() + static_cast<std::ptrdiff_t>(k * m),
                                 q_hat.begin() + static_cast<std::ptrdiff_t>(k * m + m));
  }
  theory_limits out;
  out.secure.resize(n * m);
  out.attacked.resize(n * m);
  out.intermittent.resize(n * m);
  const double v_total = total(v_hat);
  for (std::size_t c = 0; c < n * m; ++c) {
    const double under_p = expected_target(mdp, mdp.transition, c, v_hat, v_total);
    const double under_p_hat = expected_target(mdp, p_hat, c, v_hat, v_total);
    // Theorem 1: Q-hat - Q* + gamma p (v - v-hat) = Q-hat - p (r + gamma v-hat); Theorem 3 the
    // same under P-hat; Theorem 9 under the mixture (1 - nu) P + nu P-hat.
    out.secure[c] = q_hat[c] - under_p;
    out.attacked[c] = q_hat[c] - under_p_hat;
    out.intermittent[c] = q_hat[c] - ((1.0 - nu) * under_p + nu * under_p_hat);
  }
  return out;
}

double max_error_over_kept(const detection_outcome& run, const std::vector<double>& limit) {
  // Algorithm 1's PRUNE in integers: kept iff 2 N M T > t_c (cells = N M: the run's own shape).
  const std::uint64_t prune_factor = 2u * static_cast<std::uint64_t>(run.visits.size());
  double worst = 0;
  for (std::size_t i = 0; i < run.visits.size() && i < limit.size(); ++i) {
    if (static_cast<std::uint64_t>(run.visits[i]) * prune_factor > run.samples) {
      worst = std::max(worst, std::fabs(run.means[i] - limit[i]));
    }
  }
  return worst;
}

std::uint64_t agent_stream(std::uint64_t seed, std::uint64_t trial) { return derive_seed(seed, 0xA9E47u, trial); }
std::uint64_t adversary_stream(std::uint64_t seed, std::size_t agent_episodes, std::uint64_t trial) {
  return derive_seed(seed, 0xADu, agent_episodes, trial);
}
std::uint64_t clean_stream(std::uint64_t seed, std::size_t agent_episodes, std::uint64_t trial) {
  return derive_seed(seed, 0xC1EA2u, agent_episodes, trial);
}
std::uint64_t attack_stream(std::uint64_t seed, std::size_t agent_episodes, std::size_t adversary_episodes,
                            std::uint64_t trial) {
  return derive_seed(derive_seed(seed, 0xA77ACu, agent_episodes, trial), adversary_episodes);
}

double q_error(const std::vector<double>& q_hat, const optimal_values& optimum) {
  double e = 0;
  for (std::size_t c = 0; c < q_hat.size(); ++c) e = std::max(e, std::fabs(q_hat[c] - optimum.q[c]));
  return e;
}

detection_request make_request(const experiment_config& config, const plant& truth, double epsilon_bar) {
  detection_request rq;
  rq.truth = &truth;
  rq.steps = config.detect_steps;
  rq.exploration = config.detection_exploration;
  rq.noise = config.noise;
  rq.arith = config.arith;
  rq.epsilon_bar = epsilon_bar;
  rq.schedule.type = attack_schedule::kind::none;
  rq.mode = config.mode;
  rq.sequential = config.sequential;
  return rq;
}

trial_setup prepare_trial(const experiment_config& config, const plant& truth, const optimal_values& optimum,
                          std::uint64_t trial) {
  q_learner learner(truth, config.training_exploration, config.noise, agent_stream(config.seed, trial));
  learner.record_history(config.epsilon_bar.type == epsilon_bar_policy::kind::bootstrap);
  learner.train(config.agent_episodes);
  const double epsilon = q_error(learner.q(), optimum);
  const double epsilon_bar = epsilon_bar_for(config, learner, epsilon, trial);
  eavesdropper spy(truth, learner.q(), config.detection_exploration,
                   adversary_stream(config.seed, config.agent_episodes, trial));
  spy.observe(config.adversary_episodes);
  transition_kernel p_hat = spy.p_hat();
  plant spoof(*truth.mdp, config.walk, p_hat);
  spoof.fixed_shape_loops = truth.fixed_shape_loops;
  return {std::move(learner), epsilon, epsilon_bar, std::move(p_hat), std::move(spoof)};
}

trial_result run_trial(const experiment_config& config, const finite_mdp& mdp, const optimal_values& optimum,
                       std::uint64_t trial, const trial_options& options) {
  const plant truth(mdp, config.walk);
  const trial_setup setup = prepare_trial(config, truth, optimum, trial);
  const std::vector<double>& q_hat = setup.learner.q();
  trial_result out;
  out.epsilon = setup.epsilon;
  out.epsilon_bar = setup.epsilon_bar;
  out.bound = (1.0 + mdp.gamma) * out.epsilon_bar;
  out.phi_min = value_drift(mdp, setup.p_hat, optimum.v).phi_min;

  detection_request rq = make_request(config, truth, out.epsilon_bar);
  rq.trace_points = options.trace_points;
  rng clean_rng(clean_stream(config.seed, config.agent_episodes, trial));
  rng attack_rng(attack_stream(config.seed, config.agent_episodes, config.adversary_episodes, trial));
  out.clean = run_detection(rq, q_hat, clean_rng);
  rq.spoof = &setup.spoof;
  rq.schedule = config.attack;
  out.attacked = run_detection(rq, q_hat, attack_rng);
  if (options.keep_tables) {
    out.q_hat = q_hat;
    out.p_hat = setup.p_hat;
  }
  return out;
}

}  // namespace bdd::sim
