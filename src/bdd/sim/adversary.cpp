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
    : world_(&world), exploration_(exploration), g_(stream_key) {
  const finite_mdp& m = *world.mdp;
  if (world.fixed_shape_loops) {
    estimator_ = std::make_unique<bdd::sample_distribution<walk_states, walk_actions>>();
  } else {
    visits_.assign(m.states * m.actions, 0);
    counts_.assign(m.states * m.actions * m.states, 0);
  }
  const runtime_shape shape(m.states, m.actions);
  for (std::size_t x = 0; x < m.states; ++x) greedy_.push_back(greedy_action(&q_hat[x * m.actions], shape));
  x_ = walker(world).start(g_);
}
eavesdropper::~eavesdropper() = default;

void eavesdropper::observe(std::size_t more_episodes) {
  if (estimator_) {
    observe_in(walk_shape{}, more_episodes);
  } else {
    observe_in(runtime_shape(world_->mdp->states, world_->mdp->actions), more_episodes);
  }
  episodes_ += more_episodes;
}

// Algorithm 2 over the agent's epsilon-greedy policy on the true plant.
template <typename Shape>
void eavesdropper::observe_in(const Shape& shape, std::size_t more_episodes) {
  // Locals, not members: the counts' stores would otherwise have the loop reload the members.
  per_state<Shape, std::uint32_t> greedy(shape);
  std::copy(greedy_.begin(), greedy_.end(), greedy.data());
  auto* const estimator = estimator_.get();
  std::uint32_t* const visits = visits_.data();
  std::uint32_t* const counts = counts_.data();
  const explorer explore(exploration_, shape.actions);
  const policy_walk<Shape> walk_of_policy(world_->next_state.data(), greedy.data(), shape);
  const policy_walk<Shape>* const policy = &walk_of_policy;
  const policy_walk_blocks<Shape> blocks{*policy};
  walker walk(*world_);
  walk.step_in_episode = step_in_episode_;
  std::uint32_t at = policy->block(x_);
  rng g = g_;
  const std::uint64_t steps = static_cast<std::uint64_t>(more_episodes) * world_->walk.episode_length;
  for (std::uint64_t t = 0; t < steps; ++t) {
    const std::uint64_t bits = g.next();
    const auto e = static_cast<std::uint32_t>(bits >> 40);
    const std::uint32_t next = policy->next(at, explore.slot(e), static_cast<std::uint32_t>(bits));
    const std::uint32_t x = policy->state(at), xn = policy->state(next);
    const std::uint32_t u = explore.choose(e, greedy[x]);
    BDD_ASSUME(x < shape.states && u < shape.actions && xn < shape.states);  // as in the detection loop
    if constexpr (Shape::fixed) {
      (void)estimator->observe(x, u, xn);  // indices in range (above); a count cannot fill in a run
    } else {
      const std::size_t pair = x * shape.actions + u;
      ++visits[pair];  // 2^32 visits of one pair would take days; the random walk's estimator counts them
      ++counts[pair * shape.states + xn];
    }
    at = walk.after(next, g, blocks);
  }
  x_ = policy->state(at);
  step_in_episode_ = walk.step_in_episode;
  g_ = g;
}

std::vector<double> eavesdropper::p_hat() const {
  const std::size_t n = world_->mdp->states, m = world_->mdp->actions;
  std::vector<double> out(n * m * n);
  for (std::size_t x = 0; x < n; ++x) {
    for (std::size_t u = 0; u < m; ++u) {
      double* row = &out[(x * m + u) * n];
      if (estimator_) {
        double walk_row[walk_states];
        (void)estimator_->row(x, u, walk_row);  // x and u in range by the loops
        std::copy(walk_row, walk_row + walk_states, row);
        continue;
      }
      // As sample_distribution::row: the empirical distribution, uniform for a pair never seen.
      const std::uint32_t visits = visits_[x * m + u];
      for (std::size_t k = 0; k < n; ++k) {
        row[k] = visits == 0 ? 1.0 / static_cast<double>(n)
                             : static_cast<double>(counts_[(x * m + u) * n + k]) / static_cast<double>(visits);
      }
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
