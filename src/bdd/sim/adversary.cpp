// SPDX-License-Identifier: MIT
// bdd/sim/adversary.cpp -- Algorithm 2: the eavesdropper that learns P-hat, and the value drift it leaves (Theorem 7).
#include <algorithm>
#include <bdd/detector.hpp>
#include <bdd/epoch_detector.hpp>
#include <bdd/fixed.hpp>
#include <bdd/sample_distribution.hpp>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "bdd/sim/experiment.hpp"
#include "bdd/sim/policy_walk.hpp"
#include "bdd/sim/walk.hpp"

namespace bdd::sim {

using namespace walk_detail;

eavesdropper::eavesdropper(const plant& world, const std::vector<double>& q_hat, double exploration,
                           std::uint64_t stream_key)
    : world_(&world),
      exploration_(exploration),
      g_(stream_key),
      estimator_(std::make_unique<bdd::sample_distribution<walk_states, walk_actions>>()) {
  for (std::size_t x = 0; x < n_states; ++x) greedy_[x] = greedy_action(&q_hat[x * n_actions]);
  x_ = walker(world).start(g_);
}
eavesdropper::~eavesdropper() = default;

// Algorithm 2 over the agent's epsilon-greedy policy on the true plant.
void eavesdropper::observe(std::size_t more_episodes) {
  auto& estimator = *estimator_;
  const explorer explore(exploration_);
  const policy_walk policy(world_->next_state.data(), greedy_);
  walker walk(*world_);
  walk.step_in_episode = step_in_episode_;
  std::uint32_t at = policy_walk::block(x_);
  rng g = g_;
  const std::uint64_t steps = static_cast<std::uint64_t>(more_episodes) * world_->walk.episode_length;
  for (std::uint64_t t = 0; t < steps; ++t) {
    const std::uint64_t bits = g.next();
    const auto e = static_cast<std::uint32_t>(bits >> 40);
    const std::uint32_t next = policy.next(at, explore.slot(e), static_cast<std::uint32_t>(bits));
    const std::uint32_t x = policy_walk::state(at), xn = policy_walk::state(next);
    const std::uint32_t u = explore.choose(e, greedy_[x]);
    BDD_ASSUME(x < n_states && u < n_actions && xn < n_states);  // as in the detection loop
    estimator.observe(x, u, xn);
    at = walk.after<policy_walk_blocks>(next, g);
  }
  x_ = policy_walk::state(at);
  step_in_episode_ = walk.step_in_episode;
  g_ = g;
  episodes_ += more_episodes;
}

std::vector<double> eavesdropper::p_hat() const {
  std::vector<double> out(n_cells * n_states);
  for (std::size_t x = 0; x < n_states; ++x) {
    for (std::size_t u = 0; u < n_actions; ++u) {
      double row[n_states];
      estimator_->row(x, u, row);
      std::copy(row, row + n_states, &out[(x * n_actions + u) * n_states]);
    }
  }
  return out;
}

std::vector<double> train_agent(const plant& world, std::size_t episodes, double exploration, const reward_noise& noise,
                                rng& g, std::vector<std::uint32_t>* visits_out) {
  q_learner learner(world, exploration, noise, g.next());
  learner.train(episodes);
  if (visits_out) *visits_out = learner.visits();
  return learner.q();
}

std::vector<double> learn_plant(const plant& world, const std::vector<double>& q_hat, std::size_t episodes,
                                double exploration, rng& g) {
  eavesdropper spy(world, q_hat, exploration, g.next());
  spy.observe(episodes);
  return spy.p_hat();
}

drift_report value_drift(const finite_mdp& mdp, const std::vector<double>& p_hat, const std::vector<double>& v_star) {
  drift_report out;
  out.drift.resize(mdp.states * mdp.actions);
  out.phi_min = std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < mdp.states * mdp.actions; ++c) {
    double s = 0.0;
    for (std::size_t k = 0; k < mdp.states; ++k) {
      const std::size_t i = c * mdp.states + k;
      s += (mdp.transition[i] - p_hat[i]) * (mdp.reward[i] + mdp.gamma * v_star[k]);
    }
    out.drift[c] = s;
    out.phi_min = std::min(out.phi_min, std::fabs(s));
  }
  return out;
}

}  // namespace bdd::sim
