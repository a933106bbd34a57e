// SPDX-License-Identifier: MIT
// bdd/sim/policy_walk.hpp -- the epsilon-greedy policy's random walk on a plant: the explorer that
// turns random bits into an action, and the alias rows laid out so that a step is one dependent load.
#ifndef BDD_SIM_POLICY_WALK_HPP
#define BDD_SIM_POLICY_WALK_HPP

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "bdd/sim/alias.hpp"
#include "bdd/sim/mdp.hpp"

namespace bdd::sim {

// Exploration from 24 random bits e: explore iff e < threshold; the action is then (e*mult) >> 32,
// uniform over the actions to within 1/threshold.
struct explorer {
  std::uint32_t threshold = 0;
  std::uint64_t mult = 0;
  explicit explorer(double epsilon) {
    const double t = std::clamp(epsilon, 0.0, 1.0) * 16777216.0;
    threshold = static_cast<std::uint32_t>(std::llround(t));
    if (threshold > 0) mult = (static_cast<std::uint64_t>(walk_actions) << 32) / threshold;
  }
  /// The explored action, for e < threshold only (every caller masks or knows it): there
  /// e * mult <= (threshold - 1) * (A * 2^32 / threshold) < A * 2^32, so the action is below A with
  /// no clamp (GCC compiled the clamp into a branch taken on every greedy step, at random).
  std::uint32_t action(std::uint32_t e) const { return static_cast<std::uint32_t>((e * mult) >> 32); }
  /// e < threshold ? action(e) : greedy, without a branch (exploring is a coin flip the predictor
  /// cannot learn, and a mispredict costs more than the whole step).
  std::uint32_t choose(std::uint32_t e, std::uint32_t greedy) const {
    const std::uint32_t mask = 0u - static_cast<std::uint32_t>(e < threshold);
    return greedy ^ ((action(e) ^ greedy) & mask);
  }
  /// The row slot of policy_walk that choose(e, greedy) selects: 0 for the greedy action, 1 + a
  /// for an explored action a. It does not depend on the state.
  std::uint32_t slot(std::uint32_t e) const {
    const std::uint32_t mask = 0u - static_cast<std::uint32_t>(e < threshold);
    return (action(e) + 1u) & mask;
  }
};

// The walk's critical path runs x -> the row of P(.|x,u) -> x': every step waits for the one
// before, so its latency, not the instruction count, sets the pace. Under an epsilon-greedy policy
// the plain path is x -> greedy[x] -> u -> row x*A + u -> entry -> x', two dependent loads and the
// index arithmetic between them. policy_walk lays out, for every state, the alias rows its policy
// samples from (slot 0: the greedy action's row, slot 1 + a: action a's row) in a block of
// 2^block_shift entries, and stores each alias as the index of its state's block. The walk then
// carries x's block index: the row, column and slot come from the random bits alone (off the path),
// so a step is one load at block + offset and a select. x itself, u and x' are formed off the path.
// The same bits pick the same row, column and coin as alias_tables::sample on the plant's rows with
// explorer::choose: results are bit-identical.
class policy_walk {
 public:
  static constexpr std::size_t n_states = walk_states, n_actions = walk_actions;
  static constexpr std::size_t slots = n_actions + 1;
  static constexpr std::uint32_t block_shift = 6;  // 64 >= slots * n_states entries: a block is a shift
  static_assert(slots * n_states <= (std::size_t{1} << block_shift), "a state's rows must fit in its block");

  policy_walk(const alias_tables::entry* plant_rows, const std::uint32_t* greedy) {
    for (std::size_t x = 0; x < n_states; ++x) {
      for (std::size_t k = 0; k < slots; ++k) {
        const std::size_t u = k == 0 ? greedy[x] : k - 1;
        for (std::size_t c = 0; c < n_states; ++c) {
          const alias_tables::entry e = plant_rows[(x * n_actions + u) * n_states + c];
          entries_[block(static_cast<std::uint32_t>(x)) + k * n_states + c] = {e.threshold, block(e.alias)};
        }
      }
    }
  }
  static constexpr std::uint32_t block(std::uint32_t x) noexcept { return x << block_shift; }
  static constexpr std::uint32_t state(std::uint32_t block) noexcept { return block >> block_shift; }
  /// The block of x' from x's block; slot from explorer::slot, random32 as alias_tables::sample takes it.
  std::uint32_t next(std::uint32_t x_block, std::uint32_t slot, std::uint32_t random32) const noexcept {
    const std::uint64_t c = static_cast<std::uint64_t>(random32) * n_states;
    const auto column = static_cast<std::uint32_t>(c >> 32);
    const alias_tables::entry* const row = entries_ + slot * n_states + column;  // off the path
    const alias_tables::entry e = row[x_block];
    // The coin is a fair guess for a branch predictor on most rows: a select, not a branch (GCC
    // turns a ternary into a branch here, and a mispredict costs more than the step).
    const std::uint32_t keep = 0u - static_cast<std::uint32_t>(static_cast<std::uint32_t>(c) < e.threshold);
    return e.alias ^ ((block(column) ^ e.alias) & keep);
  }

 private:
  alias_tables::entry entries_[n_states << block_shift] = {};
};

}  // namespace bdd::sim

#endif  // BDD_SIM_POLICY_WALK_HPP
