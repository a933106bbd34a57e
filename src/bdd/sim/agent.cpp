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
    : world_(&world), exploration_(exploration), noise_(noise), g_(stream_key), q_(n_cells, 0.0), visits_(n_cells, 0) {
  x_ = walker(world).start(g_);
}

void q_learner::train(std::size_t more_episodes) {
  if (recording_) history_.reserve(history_.size() + more_episodes * world_->walk.episode_length);
  if (exploration_ >= 1.0) {
    recording_ ? run<true, true>(more_episodes) : run<true, false>(more_episodes);
  } else {
    recording_ ? run<false, true>(more_episodes) : run<false, false>(more_episodes);
  }
  episodes_ += more_episodes;
}

double bootstrap_epsilon_bar(const std::vector<training_sample>& data, const std::vector<double>& q_hat, double gamma,
                             std::size_t resamples, double quantile, rng& g) {
  if (data.empty()) return 0.0;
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
      const std::size_t cell = t.x * n_actions + t.u;
      const std::uint32_t m = ++visits[cell];
      const double alpha = m < (1u << 16) ? inverse[m] : 1.0 / static_cast<double>(m);
      const double* next_row = &q[t.x_next * n_actions];
      const double v_next = std::max(next_row[0], std::max(next_row[1], next_row[2]));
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

// Q-learning: Q(x,u) += alpha (r + gamma max Q(x',.) - Q(x,u)), alpha = 1/n(x,u). With uniform
// exploration the behaviour policy does not read Q at all, which takes Q's store-to-load latency off
// the walk's critical path.
template <bool Uniform, bool Record>
void q_learner::run(std::size_t more_episodes) {
  const finite_mdp& mdp = *world_->mdp;
  double* const q = q_.data();
  std::uint32_t* const visits = visits_.data();
  const double* const inverse = reciprocal_table();
  const double gamma = mdp.gamma;
  const double* const rewards = mdp.reward.data();
  const explorer explore(exploration_);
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
      u = explore.choose(e, greedy_action(&q[x * n_actions]));
    }
    const std::size_t cell = x * n_actions + u;
    const std::uint32_t xn = sample_next(table, cell, static_cast<std::uint32_t>(bits));
    double r = rewards[cell * n_states + xn];
    if (noisy) r += draw_noise(noise_, g);
    const std::uint32_t n = ++visits[cell];
    const double alpha = n < (1u << 16) ? inverse[n] : 1.0 / static_cast<double>(n);
    const double* next_row = &q[xn * n_actions];
    const double v_next = std::max(next_row[0], std::max(next_row[1], next_row[2]));
    q[cell] += alpha * (r + gamma * v_next - q[cell]);
    if constexpr (Record) {
      history_.push_back(
          {static_cast<std::uint8_t>(x), static_cast<std::uint8_t>(u), static_cast<std::uint8_t>(xn), r});
    }
    x = walk.after(xn, g);
  }
  x_ = x;
  step_in_episode_ = walk.step_in_episode;
  g_ = g;
}

}  // namespace bdd::sim
