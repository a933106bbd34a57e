// SPDX-License-Identifier: MIT
// bdd/sim/policy_walk.hpp -- the epsilon-greedy policy's random walk on a plant: the explorer that
// turns random bits into an action, and the alias rows laid out so that a step is one dependent load.
#ifndef BDD_SIM_POLICY_WALK_HPP
#define BDD_SIM_POLICY_WALK_HPP

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

#include "bdd/sim/alias.hpp"
#include "bdd/sim/mdp.hpp"

namespace bdd::sim {

/// A plant's table shape where the simulation's loops read it. fixed_shape<S, A>: compile-time
/// constants, so that the random walk's loops are unrolled and its tables sized as before;
/// runtime_shape: an MDP read from a file. Both are read as shape.states and shape.actions.
template <std::size_t S, std::size_t A>
struct fixed_shape {
  static constexpr bool fixed = true;
  static constexpr std::size_t states = S, actions = A, cells = S * A;
};
struct runtime_shape {
  static constexpr bool fixed = false;
  std::size_t states, actions, cells;
  runtime_shape(std::size_t s, std::size_t a) : states(s), actions(a), cells(s * a) {}
};
using walk_shape = fixed_shape<walk_states, walk_actions>;
/// Whether an MDP runs in walk_shape (the random walk's shape, whatever its numbers).
inline bool has_walk_shape(const finite_mdp& m) { return m.states == walk_states && m.actions == walk_actions; }

/// A table of one T per state: a local array for a fixed shape (the loops then know it aliases
/// nothing they store to), a vector for a runtime one.
template <typename Shape, typename T, bool Fixed = Shape::fixed>
struct per_state {
  std::vector<T> values;
  explicit per_state(const Shape& s) : values(s.states) {}
  T* data() { return values.data(); }
  T& operator[](std::size_t x) { return values[x]; }
};
template <typename Shape, typename T>
struct per_state<Shape, T, true> {
  std::array<T, Shape::states> values{};
  explicit per_state(const Shape&) {}
  T* data() { return values.data(); }
  T& operator[](std::size_t x) { return values[x]; }
};

/// The greedy action of a row of Q (the first of equal maxima).
template <typename Shape>
std::uint32_t greedy_action(const double* q_row, const Shape& shape) {
  std::uint32_t best = 0;
  for (std::uint32_t j = 1; j < shape.actions; ++j) best = q_row[j] > q_row[best] ? j : best;
  return best;
}
/// max_u Q(x, u), folded from the right: max(q0, max(q1, q2)) for three actions.
template <typename Shape>
double row_max(const double* q_row, const Shape& shape) {
  double v = q_row[shape.actions - 1];
  for (std::size_t j = shape.actions - 1; j-- > 0;) v = std::max(q_row[j], v);
  return v;
}

// Exploration from 24 random bits e: explore iff e < threshold; the action is then (e*mult) >> 32,
// uniform over the actions to within 1/threshold.
struct explorer {
  std::uint32_t threshold = 0;
  std::uint64_t mult = 0;
  explorer(double epsilon, std::size_t actions) {
    const double t = std::clamp(epsilon, 0.0, 1.0) * 16777216.0;
    threshold = static_cast<std::uint32_t>(std::llround(t));
    if (threshold > 0) mult = (static_cast<std::uint64_t>(actions) << 32) / threshold;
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
//
// A block is 2^shift entries with shift = ceil(log2((A + 1) * K)), K the plant's row width: 6 for
// the random walk (K = S = 11). For a fixed shape the rows are the dense model's (a column is its
// state), the shift and the table compile-time (a member array) and an entry the alias table's own
// {threshold, alias}; for a runtime shape they are members (the table a vector), and an entry
// carries both of its outcomes, block and column, since a column is not a state there.
namespace policy_walk_detail {
constexpr std::uint32_t ceil_log2(std::size_t n) {
  std::uint32_t k = 0;
  while ((std::size_t{1} << k) < n) ++k;
  return k;
}
// A runtime shape's entry: keep (the column drawn) or alias, as blocks and as columns.
struct sparse_entry {
  std::uint32_t threshold, keep_block, alias_block;
  std::uint16_t keep_column, alias_column;
};
template <typename Shape, bool Fixed = Shape::fixed>
struct layout {
  static constexpr std::uint32_t shift = ceil_log2((Shape::actions + 1) * Shape::states);
  using entry = alias_tables::entry;
  std::array<entry, (Shape::states << shift)> entries{};
  explicit layout(const Shape&, std::size_t) {}
};
template <typename Shape>
struct layout<Shape, false> {
  std::uint32_t shift;
  using entry = sparse_entry;
  std::vector<entry> entries;
  layout(const Shape& s, std::size_t width)
      : shift(ceil_log2((s.actions + 1) * width)), entries(s.states << ceil_log2((s.actions + 1) * width)) {}
};
}  // namespace policy_walk_detail

/// The column a step reports for a row drawn uniformly over the states (plant::uniform): the caller
/// draws x' itself.
inline constexpr std::uint32_t uniform_column = 0xFFFF;

template <typename Shape>
class policy_walk {
 public:
  /// Over `rows`, the plant's alias tables (K = width columns a row; for a fixed shape K = S and
  /// a column is its state), `column_state` (cells x K), `uniform` (per cell, or empty).
  policy_walk(const alias_tables::entry* rows, std::size_t width, const std::uint32_t* column_state,
              const std::uint8_t* uniform, const std::uint32_t* greedy, const Shape& shape = {})
      : shape_(shape), width_(Shape::fixed ? shape.states : width), layout_(shape, width_) {
    const std::size_t n = shape_.states, slots = shape_.actions + 1, k_width = width_;
    for (std::size_t x = 0; x < n; ++x) {
      for (std::size_t k = 0; k < slots; ++k) {
        const std::size_t u = k == 0 ? greedy[x] : k - 1;
        const std::size_t cell = x * shape_.actions + u;
        for (std::size_t c = 0; c < k_width; ++c) {
          const alias_tables::entry e = rows[cell * k_width + c];
          auto& out = layout_.entries[block(static_cast<std::uint32_t>(x)) + k * k_width + c];
          if constexpr (Shape::fixed) {
            out = {e.threshold, block(e.alias)};
          } else if (uniform != nullptr && uniform[cell] != 0) {
            out = {0, 0, 0, static_cast<std::uint16_t>(uniform_column), static_cast<std::uint16_t>(uniform_column)};
          } else {
            out = {e.threshold, block(column_state[cell * k_width + c]), block(column_state[cell * k_width + e.alias]),
                   static_cast<std::uint16_t>(c), static_cast<std::uint16_t>(e.alias)};
          }
        }
      }
    }
  }
  /// The walk of a plant whose loops take this shape.
  template <typename Plant, typename = decltype(std::declval<const Plant&>().column_state)>
  policy_walk(const Plant& p, const std::uint32_t* greedy, const Shape& shape = {})
      : policy_walk(p.next_state.data(), p.width, p.column_state.data(), p.uniform.empty() ? nullptr : p.uniform.data(),
                    greedy, shape) {}
  std::uint32_t block(std::uint32_t x) const noexcept { return x << layout_.shift; }
  std::uint32_t state(std::uint32_t block) const noexcept { return block >> layout_.shift; }
  std::size_t width() const noexcept {
    if constexpr (Shape::fixed) {
      return Shape::states;  // a compile-time constant for the step's multiply
    } else {
      return width_;
    }
  }
  /// A step: the block of x' and the column of the row it took (for a fixed shape, x' itself;
  /// uniform_column for a row drawn uniformly, whose block is then 0).
  struct step {
    std::uint32_t block, column;
  };
  /// The step from x's block; slot from explorer::slot, random32 as alias_tables::sample takes it.
  step next(std::uint32_t x_block, std::uint32_t slot, std::uint32_t random32) const noexcept {
    const std::uint64_t c = static_cast<std::uint64_t>(random32) * width();
    const auto column = static_cast<std::uint32_t>(c >> 32);
    const auto* const row = layout_.entries.data() + slot * width() + column;  // off the path
    const auto e = row[x_block];
    // The coin is a fair guess for a branch predictor on most rows: a select, not a branch (GCC
    // turns a ternary into a branch here, and a mispredict costs more than the step).
    const std::uint32_t keep = 0u - static_cast<std::uint32_t>(static_cast<std::uint32_t>(c) < e.threshold);
    if constexpr (Shape::fixed) {
      const std::uint32_t b = e.alias ^ ((block(column) ^ e.alias) & keep);
      return {b, state(b)};
    } else {
      return {e.alias_block ^ ((e.keep_block ^ e.alias_block) & keep),
              std::uint32_t{e.alias_column} ^ ((std::uint32_t{e.keep_column} ^ e.alias_column) & keep)};
    }
  }

 private:
  Shape shape_;
  std::size_t width_;
  policy_walk_detail::layout<Shape> layout_;
};

}  // namespace bdd::sim

#endif  // BDD_SIM_POLICY_WALK_HPP
