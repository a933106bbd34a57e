// SPDX-License-Identifier: MIT
// bdd/sim/walk.hpp -- internal to the simulation: what the agent, the adversary and the detection run
// share to walk the plant fast (the table shape, next-state sampling, the greedy action, episode and
// edge handling, reward noise).
#ifndef BDD_SIM_WALK_HPP
#define BDD_SIM_WALK_HPP

#include <bdd/config.hpp>
#include <cmath>
#include <cstdint>
#include <vector>

#include "bdd/sim/experiment.hpp"
#include "bdd/sim/policy_walk.hpp"

namespace bdd::sim::walk_detail {

// alpha = 1/n without a division in the loop for the first 2^16 visits of a cell.
inline const double* reciprocal_table() {
  static const std::vector<double> table = [] {
    std::vector<double> t(1u << 16);
    t[0] = 0.0;
    for (std::size_t n = 1; n < t.size(); ++n) t[n] = 1.0 / static_cast<double>(n);
    return t;
  }();
  return table.data();
}

// Draws from the noise distribution (only called when there is noise). Inlined: a call would take
// the generator's address, and every walk loop would then keep its state in memory.
[[gnu::always_inline]] inline double draw_noise(const reward_noise& noise, rng& g) {
  if (noise.type == reward_noise::kind::gaussian) {
    // Box-Muller: one normal from two uniforms (the second one is discarded; noise is off the hot path).
    const double a = 1.0 - g.uniform(), b = g.uniform();
    return noise.scale * std::sqrt(-2.0 * std::log(a)) * std::cos(6.283185307179586 * b);
  }
  if (noise.type == reward_noise::kind::cauchy) {
    return noise.scale * std::tan(3.141592653589793 * (g.uniform() - 0.5));
  }
  return 0.0;
}

// How a loop's position maps to a state and back: the state itself, or policy_walk's block.
struct plain_states {
  static std::uint32_t state(std::uint32_t x) { return x; }
  static std::uint32_t of(std::uint32_t x) { return x; }
};
template <typename Shape>
struct policy_walk_blocks {
  const policy_walk<Shape>& walk;
  std::uint32_t state(std::uint32_t b) const { return walk.state(b); }
  std::uint32_t of(std::uint32_t x) const { return walk.block(x); }
};

// Moves the walk on after an observed transition into x_next (restart at an edge, episode ends).

struct walker {
  // Copies, not references: the loops store into tables of the same types, and the compiler would
  // otherwise reload these every step.
  const std::uint32_t* interior;
  std::uint32_t interior_count;
  const std::uint8_t* restarts;  // per state: 1 where the walk restarts (absorbing, at_edge::restart)
  std::size_t episode_length;
  std::size_t step_in_episode = 0;
  explicit walker(const plant& world)
      : interior(world.interior.data()),
        interior_count(static_cast<std::uint32_t>(world.interior.size())),
        restarts(world.restarts.data()),
        episode_length(world.walk.episode_length) {}
  // Inlined even on the cold restart path: a call would take the generator's address and keep a
  // loop's local copy of it in memory instead of registers.
  [[gnu::always_inline]] std::uint32_t start(rng& g) const { return interior[g.below(interior_count)]; }
  /// The position after a step that reached `next`: a fresh start when the episode ends or the
  /// walk reached an edge where it restarts. Positions maps positions to states and back: plain
  /// states, or policy_walk's blocks.
  template <typename Positions = plain_states>
  std::uint32_t after(std::uint32_t next, rng& g, const Positions& positions = {}) {
    if (BDD_UNLIKELY(episode_ends() || restarts_at(positions.state(next)))) return positions.of(start(g));
    return next;
  }
  /// Counts a step; true when it ends the episode.
  bool episode_ends() {
    if (++step_in_episode != episode_length) return false;
    step_in_episode = 0;
    return true;
  }
  bool restarts_at(std::uint32_t x) const { return restarts[x] != 0; }
  /// How many steps from here on do not end the episode.
  std::size_t steps_before_episode_end() const { return episode_length - 1 - step_in_episode; }
};

}  // namespace bdd::sim::walk_detail

#endif
