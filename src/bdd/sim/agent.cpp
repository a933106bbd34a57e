// SPDX-License-Identifier: MIT
// bdd/sim/agent.cpp -- the Q-learning agent that learns Q-hat on the plant.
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

q_learner::q_learner(const plant& world, double exploration, const reward_noise& noise, std::uint64_t stream_key)
    : world_(&world),
      exploration_(exploration),
      noise_(noise),
      g_(stream_key),
      q_(world.mdp->states * world.mdp->actions, 0.0),
      visits_(world.mdp->states * world.mdp->actions, 0) {
  x_ = walker(world).start(g_);
}

void q_learner::train(std::size_t more_episodes) {
  if (recording_) history_.reserve(history_.size() + more_episodes * world_->walk.episode_length);
  const auto with_shape = [&](const auto& shape) {
    using shape_type = std::decay_t<decltype(shape)>;
    if (exploration_ >= 1.0) {
      recording_ ? run<shape_type, true, true>(shape, more_episodes)
                 : run<shape_type, true, false>(shape, more_episodes);
    } else {
      recording_ ? run<shape_type, false, true>(shape, more_episodes)
                 : run<shape_type, false, false>(shape, more_episodes);
    }
  };
  if (world_->fixed_shape_loops) {
    with_shape(walk_shape{});
  } else {
    with_shape(runtime_shape(world_->mdp->states, world_->mdp->actions));
  }
  episodes_ += more_episodes;
}

namespace {
template <typename Shape>
double bootstrap_in_shape(const Shape& shape, const std::vector<training_sample>& data,
                          const std::vector<double>& q_hat, double gamma, std::size_t resamples, double quantile,
                          rng& g) {
  const double* const inverse = reciprocal_table();
  const auto n = static_cast<std::uint32_t>(std::min<std::size_t>(data.size(), 0xFFFFFFFFu));
  std::vector<double> maxima;
  std::vector<double> q(q_hat.size());
  std::vector<std::uint32_t> visits(q_hat.size());
  for (std::size_t b = 0; b < resamples; ++b) {
    std::fill(q.begin(), q.end(), 0.0);
    std::fill(visits.begin(), visits.end(), 0u);
    for (std::uint32_t k = 0; k < n; ++k) {
      const training_sample& t = data[g.below(n)];
      const std::size_t cell = t.x * shape.actions + t.u;
      const std::uint32_t m = ++visits[cell];
      const double alpha = m < (1u << 16) ? inverse[m] : 1.0 / static_cast<double>(m);
      const double v_next = row_max(&q[t.x_next * shape.actions], shape);
      q[cell] += alpha * (t.r + gamma * v_next - q[cell]);
    }
    double worst = 0.0;
    for (std::size_t c = 0; c < q.size(); ++c) worst = std::max(worst, std::fabs(q[c] - q_hat[c]));
    maxima.push_back(worst);
  }
  std::sort(maxima.begin(), maxima.end());
  const auto rank = static_cast<std::size_t>(std::ceil(quantile * static_cast<double>(maxima.size())));
  return maxima[std::min(maxima.size(), std::max<std::size_t>(rank, 1)) - 1];
}
}  // namespace

double bootstrap_epsilon_bar(const std::vector<training_sample>& data, const std::vector<double>& q_hat,
                             std::size_t actions, double gamma, std::size_t resamples, double quantile, rng& g) {
  if (data.empty() || actions == 0) return 0.0;
  if (actions == walk_actions && q_hat.size() == walk_states * walk_actions) {
    return bootstrap_in_shape(walk_shape{}, data, q_hat, gamma, resamples, quantile, g);
  }
  return bootstrap_in_shape(runtime_shape(q_hat.size() / actions, actions), data, q_hat, gamma, resamples, quantile, g);
}

// Q-learning: Q(x,u) += alpha (r + gamma max Q(x',.) - Q(x,u)), alpha = 1/n(x,u). With uniform
// exploration the behaviour policy does not read Q at all, which takes Q's store-to-load latency off
// the walk's critical path.
template <typename Shape, bool Uniform, bool Record>
void q_learner::run(const Shape& shape, std::size_t more_episodes) {
  const finite_mdp& mdp = *world_->mdp;
  double* const q = q_.data();
  std::uint32_t* const visits = visits_.data();
  const double* const inverse = reciprocal_table();
  const double gamma = mdp.gamma;
  const double* const rewards = world_->column_reward.data();
  const std::uint32_t* const states = world_->column_state.data();
  const std::size_t width = Shape::fixed ? shape.states : world_->width;  // a constant for the walk
  const explorer explore(exploration_, shape.actions);
  const bool noisy = noise_.type != reward_noise::kind::none;
  const alias_tables::entry* const table = world_->next_state.data();
  walker walk(*world_);
  walk.step_in_episode = step_in_episode_;
  std::uint32_t x = x_;
  rng g = g_;
  const std::uint64_t steps = static_cast<std::uint64_t>(more_episodes) * world_->walk.episode_length;
  for (std::uint64_t t = 0; t < steps; ++t) {
    const std::uint64_t bits = g.next();
    const auto e = static_cast<std::uint32_t>(bits >> 40);
    std::uint32_t u;
    if constexpr (Uniform) {
      u = explore.action(e);  // exploration 1: threshold 2^24 > e
    } else {
      u = explore.choose(e, greedy_action(&q[x * shape.actions], shape));
    }
    const std::size_t cell = x * shape.actions + u;
    const std::uint32_t column = alias_tables::sample(table, width, cell, static_cast<std::uint32_t>(bits));
    // The walk's columns are its states (fixed_shape_loops); any other plant's are looked up.
    const std::uint32_t xn = Shape::fixed ? column : states[cell * width + column];
    double r = rewards[cell * width + column];
    if (noisy) r += draw_noise(noise_, g);
    const std::uint32_t n = ++visits[cell];
    const double alpha = n < (1u << 16) ? inverse[n] : 1.0 / static_cast<double>(n);
    const double v_next = row_max(&q[xn * shape.actions], shape);
    q[cell] += alpha * (r + gamma * v_next - q[cell]);
    if constexpr (Record) {
      history_.push_back({x, u, xn, r});
    }
    x = walk.after(xn, g);
  }
  x_ = x;
  step_in_episode_ = walk.step_in_episode;
  g_ = g;
}

std::vector<double> train_agent(const plant& world, std::size_t episodes, double exploration, const reward_noise& noise,
                                rng& g, std::vector<std::uint32_t>* visits_out) {
  q_learner learner(world, exploration, noise, g.next());
  learner.train(episodes);
  if (visits_out) *visits_out = learner.visits();
  return learner.q();
}

}  // namespace bdd::sim
