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
#include <string>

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
    using estimator = bdd::dynamic_sample_distribution<>;
    const std::size_t bytes = estimator::storage_bytes(m.states, m.actions);
    if (bytes == 0) {
      throw std::invalid_argument("Algorithm 2's estimator takes at most " +
                                  std::to_string(bdd::max_dynamic_transition_counts) + " transition counts, not " +
                                  std::to_string(m.states) + "x" + std::to_string(m.actions) + "x" +
                                  std::to_string(m.states));
    }
    storage_.assign((bytes + sizeof(std::uint64_t) - 1) / sizeof(std::uint64_t), 0);
    shaped_estimator_ = std::make_unique<estimator>();
    if (shaped_estimator_->init(m.states, m.actions, storage_.data(), storage_.size() * sizeof(std::uint64_t)) !=
        bdd::storage_status::ok) {
      throw std::logic_error("eavesdropper: the estimator refused the storage sized for it");
    }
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
  auto* const shaped_estimator = shaped_estimator_.get();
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
    // Indices in range (above); a pair's count fills only after 2^32 visits, days of eavesdropping,
    // and would then be refused, not wrapped.
    if constexpr (Shape::fixed) {
      (void)estimator->observe(x, u, xn);
    } else {
      (void)shaped_estimator->observe(x, u, xn);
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
      } else {
        (void)shaped_estimator_->row<double>(x, u, row);
      }
    }
  }
  return out;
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
