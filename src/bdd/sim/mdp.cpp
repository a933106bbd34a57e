// SPDX-License-Identifier: MIT
#include "bdd/sim/mdp.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace bdd::sim {

double value_iteration_sweeps(double gamma, double tolerance) {
  if (!(gamma > 0.0)) return 1.0;
  const double log_gamma = std::log(gamma);  // < 0
  const double for_accuracy = std::log(value_iteration_accuracy) / log_gamma;
  const double for_change = 1.0 + std::log(tolerance / (1.0 - gamma)) / log_gamma;
  return std::ceil(1.1 * std::max(for_accuracy, for_change)) + 10.0;
}

std::size_t transition_kernel::find(std::size_t cell, std::size_t x_next) const {
  const auto first = next.begin() + static_cast<std::ptrdiff_t>(begin(cell));
  const auto last = next.begin() + static_cast<std::ptrdiff_t>(end(cell));
  const auto it = std::lower_bound(first, last, x_next);
  return it != last && *it == x_next ? static_cast<std::size_t>(it - next.begin()) : npos;
}
double transition_kernel::p(std::size_t x, std::size_t u, std::size_t x_next) const {
  const std::size_t cell = x * actions + u;
  if (is_uniform(cell)) return 1.0 / static_cast<double>(states);
  const std::size_t i = find(cell, x_next);
  return i == npos ? 0.0 : probability[i];
}
std::size_t transition_kernel::widest_row() const {
  std::size_t widest = 0;
  for (std::size_t c = 0; c < cells(); ++c) widest = std::max(widest, end(c) - begin(c));
  return widest;
}
double finite_mdp::r(std::size_t x, std::size_t u, std::size_t xn) const {
  const std::size_t i = transition.find(x * actions + u, xn);
  return i == transition_kernel::npos ? 0.0 : reward[i];
}

void set_rows(finite_mdp& mdp, std::vector<listed_transition> rows) {
  const auto before = [](const listed_transition& a, const listed_transition& b) {
    return a.x != b.x ? a.x < b.x : a.u != b.u ? a.u < b.u : a.x_next < b.x_next;
  };
  if (!std::is_sorted(rows.begin(), rows.end(), before)) std::sort(rows.begin(), rows.end(), before);
  transition_kernel& k = mdp.transition;
  k.states = mdp.states;
  k.actions = mdp.actions;
  k.row_start.assign(mdp.states * mdp.actions + 1, 0);
  k.next.resize(rows.size());
  k.probability.resize(rows.size());
  k.uniform.clear();
  mdp.reward.resize(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    ++k.row_start[std::size_t{rows[i].x} * mdp.actions + rows[i].u + 1];
    k.next[i] = rows[i].x_next;
    k.probability[i] = rows[i].p;
    mdp.reward[i] = rows[i].r;
  }
  for (std::size_t c = 0; c < mdp.states * mdp.actions; ++c) k.row_start[c + 1] += k.row_start[c];
}

optimal_values value_iteration(const finite_mdp& mdp, double tolerance) {
  const std::size_t n = mdp.states, m = mdp.actions;
  const transition_kernel& kernel = mdp.transition;
  optimal_values out;
  const double sweeps = value_iteration_sweeps(mdp.gamma, tolerance);
  const double work = sweeps * static_cast<double>(kernel.next.size());
  if (!(mdp.gamma < 1.0) || !(work <= value_iteration_budget)) {
    char text[256];
    std::snprintf(text, sizeof text,
                  "value iteration would need about %.3g sweeps (the contraction bound at gamma = %.17g) of %zu "
                  "listed transitions, %.3g multiply-adds: more than the %.3g a run may spend",
                  sweeps, mdp.gamma, kernel.next.size(), work, value_iteration_budget);
    out.refusal = text;
    return out;
  }
  double largest_reward = 0.0;
  for (const double r : mdp.reward) largest_reward = std::max(largest_reward, std::fabs(r));
  // The values' scale: |V*| <= R / (1 - gamma). Both tests are relative to it, so that rewards of
  // 10^6 whose values cancel to about 0 are judged at their own rounding level, not at 1.
  const double scale = std::max(1.0, largest_reward / (1.0 - mdp.gamma));
  const int max_iterations = static_cast<int>(std::min(sweeps, 2147483647.0));
  out.q.assign(n * m, 0.0);
  out.v.assign(n, 0.0);
  std::vector<double> next(n * m);
  for (int it = 1; it <= max_iterations; ++it) {
    double change = 0.0;
    for (std::size_t x = 0; x < n; ++x) {
      for (std::size_t u = 0; u < m; ++u) {
        // Over the listed successors in ascending order: the dense sum's terms, less its exact zeros.
        double sum = 0.0;
        const std::size_t cell = x * m + u;
        for (std::size_t i = kernel.begin(cell); i < kernel.end(cell); ++i) {
          sum += kernel.probability[i] * (mdp.reward[i] + mdp.gamma * out.v[kernel.next[i]]);
        }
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
    // value_iteration_accuracy of the scale.
    out.error_bound = mdp.gamma / (1.0 - mdp.gamma) * change;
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
  mdp.absorbing.assign(walk_states, false);
  mdp.absorbing.front() = mdp.absorbing.back() = true;
  const double kernel[5] = {0.05, 0.15, 0.60, 0.15, 0.05};
  auto big_r = [](int s) { return 5.0 - std::abs(s); };
  // Every row lists all 11 successors (most with probability 0): R is defined for every x', and a
  // row as wide as the states keeps the alias tables, hence the draws, of the dense model.
  std::vector<listed_transition> rows;
  for (int s = -5; s <= 5; ++s) {
    const int state = s + 5;  // 0..10
    const auto x = static_cast<std::size_t>(state);
    for (int a = -1; a <= 1; ++a) {
      const int action = a + 1;  // 0..2
      double row[walk_states] = {};
      if (mdp.absorbing[x]) {
        row[x] = 1.0;  // from an edge every action stays
      } else {
        for (int k = -2; k <= 2; ++k) {
          const int target = std::clamp(s + a + k, -5, 5);  // mass beyond an edge goes to the edge
          row[static_cast<std::size_t>(target + 5)] += kernel[k + 2];
        }
      }
      for (int sn = -5; sn <= 5; ++sn) {
        const double r = options.reward == random_walk_options::reward_of::next_state ? big_r(sn) : big_r(s);
        rows.push_back({static_cast<std::uint32_t>(state), static_cast<std::uint32_t>(action),
                        static_cast<std::uint32_t>(sn + 5), row[sn + 5], r});
      }
    }
  }
  set_rows(mdp, std::move(rows));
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
