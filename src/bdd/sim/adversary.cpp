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
                           std::uint64_t stream_key, bool sparse_only)
    : world_(&world), exploration_(exploration), g_(stream_key) {
  const finite_mdp& m = *world.mdp;
  using estimator = bdd::dynamic_sample_distribution<>;
  const bool dense_fits = m.states <= dense_estimator_counts / (m.states * m.actions);
  if (sparse_only || !dense_fits) {
    // One count per listed transition (an observed successor is a listed one), one per pair.
    sparse_counts_.assign(m.transition.next.size(), 0);
    sparse_visits_.assign(m.states * m.actions, 0);
  } else if (world.fixed_shape_loops) {
    estimator_ = std::make_unique<bdd::sample_distribution<walk_states, walk_actions>>();
  } else {
    const std::size_t bytes = estimator::storage_bytes(m.states, m.actions);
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
  const bool sparse = !sparse_counts_.empty();
  if (world_->fixed_shape_loops) {
    sparse ? observe_in<walk_shape, true>(walk_shape{}, more_episodes)
           : observe_in<walk_shape, false>(walk_shape{}, more_episodes);
  } else {
    const runtime_shape shape(world_->mdp->states, world_->mdp->actions);
    sparse ? observe_in<runtime_shape, true>(shape, more_episodes)
           : observe_in<runtime_shape, false>(shape, more_episodes);
  }
  episodes_ += more_episodes;
}

// Algorithm 2 over the agent's epsilon-greedy policy on the true plant.
template <typename Shape, bool Sparse>
void eavesdropper::observe_in(const Shape& shape, std::size_t more_episodes) {
  // Locals, not members: the counts' stores would otherwise have the loop reload the members.
  per_state<Shape, std::uint32_t> greedy(shape);
  std::copy(greedy_.begin(), greedy_.end(), greedy.data());
  auto* const estimator = estimator_.get();
  auto* const shaped_estimator = shaped_estimator_.get();
  const explorer explore(exploration_, shape.actions);
  std::uint32_t* const counts = sparse_counts_.data();
  std::uint32_t* const pair_visits = sparse_visits_.data();
  const std::uint64_t* const row_start = world_->mdp->transition.row_start.data();
  const policy_walk<Shape> walk_of_policy(*world_, greedy.data(), shape);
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
    const auto step = policy->next(at, explore.slot(e), static_cast<std::uint32_t>(bits));
    const std::uint32_t next = step.block;
    const std::uint32_t x = policy->state(at), xn = policy->state(next);
    const std::uint32_t u = explore.choose(e, greedy[x]);
    BDD_ASSUME(x < shape.states && u < shape.actions && xn < shape.states);  // as in the detection loop
    const std::size_t cell = x * shape.actions + u;
    // Indices in range (above); a pair's count fills only after 2^32 visits, days of eavesdropping,
    // and would then be refused, not wrapped (the sparse counts likewise stop at the library's cap).
    if constexpr (Sparse) {
      if (BDD_LIKELY(pair_visits[cell] != 0xFFFFFFFFu)) {
        ++pair_visits[cell];
        ++counts[row_start[cell] + step.column];
      }
    } else if constexpr (Shape::fixed) {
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

transition_kernel eavesdropper::p_hat() const {
  const transition_kernel& listing = world_->mdp->transition;
  const std::size_t n = listing.states, m = listing.actions;
  transition_kernel out;
  out.states = n;
  out.actions = m;
  out.row_start = listing.row_start;
  out.next = listing.next;
  out.probability.resize(listing.next.size());
  for (std::size_t x = 0; x < n; ++x) {
    for (std::size_t u = 0; u < m; ++u) {
      const std::size_t cell = x * m + u;
      std::uint64_t visits = 0;
      if (estimator_) {
        visits = estimator_->visits(x, u);
      } else if (shaped_estimator_) {
        visits = shaped_estimator_->visits(x, u);
      } else {
        visits = sparse_visits_[cell];
      }
      if (visits == 0) {
        if (out.uniform.empty()) out.uniform.assign(n * m, 0);
        out.uniform[cell] = 1;
      }
      for (std::size_t i = listing.begin(cell); i < listing.end(cell); ++i) {
        // As the library's probability(): n(x,u,x') / n(x,u), or 1/N for a pair never seen.
        if (estimator_) {
          out.probability[i] = estimator_->probability(x, u, listing.next[i]);
        } else if (shaped_estimator_) {
          out.probability[i] = shaped_estimator_->probability(x, u, listing.next[i]);
        } else {
          out.probability[i] = visits == 0 ? 1.0 / static_cast<double>(n)
                                           : static_cast<double>(sparse_counts_[i]) / static_cast<double>(visits);
        }
      }
    }
  }
  return out;
}

transition_kernel learn_plant(const plant& world, const std::vector<double>& q_hat, std::size_t episodes,
                              double exploration, rng& g) {
  eavesdropper spy(world, q_hat, exploration, g.next());
  spy.observe(episodes);
  return spy.p_hat();
}

drift_report value_drift(const finite_mdp& mdp, const transition_kernel& p_hat, const std::vector<double>& v_star) {
  const transition_kernel& k = mdp.transition;
  drift_report out;
  out.drift.resize(mdp.states * mdp.actions);
  out.phi_min = std::numeric_limits<double>::infinity();
  double v_total = 0.0;
  for (const double v : v_star) v_total += v;
  for (std::size_t c = 0; c < mdp.states * mdp.actions; ++c) {
    double s = 0.0;
    if (p_hat.is_uniform(c) && k.end(c) - k.begin(c) != mdp.states) {
      // P-hat is 1/N on every state, listed or not (an unlisted x' has reward 0 and P = 0).
      double rewards = 0.0;
      for (std::size_t i = k.begin(c); i < k.end(c); ++i) {
        s += k.probability[i] * (mdp.reward[i] + mdp.gamma * v_star[k.next[i]]);
        rewards += mdp.reward[i];
      }
      s -= (rewards + mdp.gamma * v_total) / static_cast<double>(mdp.states);
    } else {
      for (std::size_t i = k.begin(c); i < k.end(c); ++i) {
        s += (k.probability[i] - p_hat.probability[i]) * (mdp.reward[i] + mdp.gamma * v_star[k.next[i]]);
      }
    }
    out.drift[c] = s;
    out.phi_min = std::min(out.phi_min, std::fabs(s));
  }
  return out;
}

}  // namespace bdd::sim
