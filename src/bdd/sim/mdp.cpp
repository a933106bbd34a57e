// SPDX-License-Identifier: MIT
#include "bdd/sim/mdp.hpp"

#include <algorithm>
#include <cmath>

namespace bdd::sim {

optimal_values value_iteration(const finite_mdp& mdp, double tolerance, int max_iterations) {
  const std::size_t n = mdp.states, m = mdp.actions;
  optimal_values out;
  out.q.assign(n * m, 0.0);
  out.v.assign(n, 0.0);
  std::vector<double> next(n * m);
  for (int it = 1; it <= max_iterations; ++it) {
    double change = 0.0;
    for (std::size_t x = 0; x < n; ++x) {
      for (std::size_t u = 0; u < m; ++u) {
        double sum = 0.0;
        for (std::size_t k = 0; k < n; ++k) sum += mdp.p(x, u, k) * (mdp.r(x, u, k) + mdp.gamma * out.v[k]);
        next[x * m + u] = sum;
        change = std::max(change, std::fabs(sum - out.q[x * m + u]));
      }
    }
    out.q.swap(next);
    for (std::size_t x = 0; x < n; ++x) {
      out.v[x] = *std::max_element(out.q.begin() + static_cast<std::ptrdiff_t>(x * m),
                                   out.q.begin() + static_cast<std::ptrdiff_t>(x * m + m));
    }
    out.iterations = it;
    out.residual = change;
    // A contraction by gamma: max |V_k - V*| <= gamma / (1 - gamma) * (the last change). Stop once
    // the change is at rounding level (it then stays there) and that bound is within
    // value_iteration_accuracy; with gamma near 1 the second takes (log accuracy) / (log gamma)
    // iterations, which max_iterations must allow.
    const double scale = std::max(1.0, *std::max_element(out.v.begin(), out.v.end()));
    out.error_bound = mdp.gamma < 1.0 ? mdp.gamma / (1.0 - mdp.gamma) * change : HUGE_VAL;
    if (change <= tolerance * scale && out.error_bound <= value_iteration_accuracy * scale) {
      out.converged = true;
      break;
    }
  }
  return out;
}

finite_mdp make_random_walk(const random_walk_options& options) {
  finite_mdp mdp;
  mdp.states = walk_states;
  mdp.actions = walk_actions;
  mdp.gamma = options.gamma;
  mdp.transition.assign(walk_states * walk_actions * walk_states, 0.0);
  mdp.reward.assign(walk_states * walk_actions * walk_states, 0.0);
  mdp.absorbing.assign(walk_states, false);
  mdp.absorbing.front() = mdp.absorbing.back() = true;
  const double kernel[5] = {0.05, 0.15, 0.60, 0.15, 0.05};
  auto big_r = [](int s) { return 5.0 - std::abs(s); };
  for (int s = -5; s <= 5; ++s) {
    const int state = s + 5;  // 0..10
    const auto x = static_cast<std::size_t>(state);
    for (int a = -1; a <= 1; ++a) {
      const int action = a + 1;  // 0..2
      const auto u = static_cast<std::size_t>(action);
      double* row = &mdp.transition[(x * walk_actions + u) * walk_states];
      if (mdp.absorbing[x]) {
        row[x] = 1.0;  // from an edge every action stays
      } else {
        for (int k = -2; k <= 2; ++k) {
          const int target = std::clamp(s + a + k, -5, 5);  // mass beyond an edge goes to the edge
          row[static_cast<std::size_t>(target + 5)] += kernel[k + 2];
        }
      }
      for (int sn = -5; sn <= 5; ++sn) {
        const int next = sn + 5;
        const auto xn = static_cast<std::size_t>(next);
        mdp.reward[(x * walk_actions + u) * walk_states + xn] =
            options.reward == random_walk_options::reward_of::next_state ? big_r(sn) : big_r(s);
      }
    }
  }
  return mdp;
}

std::string describe(const random_walk_options& o) {
  std::string s = "reward=";
  s += o.reward == random_walk_options::reward_of::next_state ? "R(x')" : "R(x)";
  s += " edge=";
  s += o.edge == random_walk_options::at_edge::restart ? "restart" : "stay";
  s += " episode=" + std::to_string(o.episode_length) + " gamma=" + std::to_string(o.gamma);
  return s;
}

}  // namespace bdd::sim
