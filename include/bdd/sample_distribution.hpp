// SPDX-License-Identifier: MIT
// bdd/sample_distribution.hpp -- Algorithm 2 of the paper: the sample distribution estimator.
//
// The adversary's system identification (and anyone's empirical transition model): it counts
// F[x][u][x'] over observed transitions and estimates P-hat(x'|x,u) = F[x][u][x'] / sum_k F[x][u][k],
// with the uniform prior 1/States for a pair never observed, exactly as Algorithm 2 says.
//
// Counts are integers and exact. A pair whose visit count reaches the Count type's maximum refuses
// further transitions with status::count_saturated (so the row keeps summing to visits(x, u) and
// nothing wraps). probability() divides once, in the caller's floating type.
//
// Shapes: compile-time (sample_distribution<11, 3>: the counts are arrays inside the object), or
// given at run time (dynamic_sample_distribution<>: both extents bdd::dynamic_extent, the counts in
// a buffer the caller owns, as a run-time detector's tables are; extents.hpp states the storage
// contract). One implementation serves both, so they count and estimate alike.
#ifndef BDD_SAMPLE_DISTRIBUTION_HPP
#define BDD_SAMPLE_DISTRIBUTION_HPP

#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "bdd/config.hpp"
#include "bdd/extents.hpp"
#include "bdd/status.hpp"

BDD_NAMESPACE_BEGIN

/// The most counts F[x][u][x'] a run-time shape may have: 2^28 (1 GiB of 32-bit counts), so that its
/// storage's size fits a 32-bit size_t.
inline constexpr std::size_t max_dynamic_transition_counts = std::size_t{1} << 28;

template <std::size_t States, std::size_t Actions, typename Count = std::uint32_t>
class sample_distribution : private detail::extents<States, Actions> {
  using shape = detail::extents<States, Actions>;
  static constexpr bool dynamic = States == dynamic_extent;
  // (extents.hpp asserts that both extents are given at compile time or both at run time, and >= 1)
  static_assert(std::is_integral_v<Count> && std::is_unsigned_v<Count>, "Count must be an unsigned integer");
  static_assert(dynamic || States <= std::numeric_limits<std::size_t>::max() / Actions / States,
                "table size overflows");
  static constexpr std::size_t pair_extent = dynamic ? dynamic_extent : States * Actions;
  static constexpr std::size_t count_extent = dynamic ? dynamic_extent : States * Actions * States;

 public:
  using count_type = Count;
  static constexpr std::size_t states = States;    ///< dynamic_extent for a run-time shape: state_count()
  static constexpr std::size_t actions = Actions;  ///< likewise: action_count()
  static constexpr Count max_visits = std::numeric_limits<Count>::max();
  using shape::action_count;
  using shape::state_count;

  /// Whether states x actions is a shape a run-time estimator takes: at least one of each, at most
  /// max_dynamic_cells pairs and max_dynamic_transition_counts counts.
  static constexpr bool shape_valid(std::size_t n_states, std::size_t n_actions) noexcept {
    return detail::extents<dynamic_extent, dynamic_extent>::valid(n_states, n_actions) &&
           n_states <= max_dynamic_transition_counts / (n_states * n_actions);
  }
  /// The bytes of caller storage a run-time estimator of this shape needs (0 for a shape it does not
  /// take): the visit counts, then the transition counts.
  template <bool D = dynamic, typename = std::enable_if_t<D>>
  static constexpr std::size_t storage_bytes(std::size_t n_states, std::size_t n_actions) noexcept {
    if (!shape_valid(n_states, n_actions)) return 0;
    detail::storage_layout layout;
    (void)layout.take<Count>(n_states * n_actions);
    (void)layout.take<Count>(n_states * n_actions * n_states);
    return layout.used();
  }
  /// Gives a run-time estimator its shape and storage: `bytes` at `storage` (at least
  /// storage_bytes(states, actions), aligned to storage_alignment), which it clears: nothing
  /// observed, no refusal counted. A refusal changes nothing.
  template <bool D = dynamic, typename = std::enable_if_t<D>>
  storage_status init(std::size_t n_states, std::size_t n_actions, void* storage, std::size_t bytes) noexcept {
    const storage_status s =
        detail::check_storage(shape_valid(n_states, n_actions), storage, bytes, storage_bytes(n_states, n_actions));
    if (s != storage_status::ok) return s;
    detail::storage_layout layout{static_cast<unsigned char*>(storage)};
    visits_ = layout.take<Count>(n_states * n_actions);
    counts_ = layout.take<Count>(n_states * n_actions * n_states);
    this->set(n_states, n_actions);
    for (std::size_t k = 0; k < refusal_counters; ++k) rejections_[k] = 0;
    observed_ = 0;
    return storage_status::ok;
  }

  /// Counts one transition (x, u) -> x_next. O(1). Tests x, u, x_next, then the pair's counter;
  /// a refused transition changes no count (only the refusal count for its reason).
  status observe(std::size_t x, std::size_t u, std::size_t x_next) noexcept {
    if (BDD_UNLIKELY(x >= state_count())) return reject(status::bad_state);
    if (BDD_UNLIKELY(u >= action_count())) return reject(status::bad_action);
    if (BDD_UNLIKELY(x_next >= state_count())) return reject(status::bad_next_state);
    const std::size_t pair = x * action_count() + u;
    if (BDD_UNLIKELY(visits_[pair] == max_visits)) return reject(status::count_saturated);
    ++visits_[pair];
    ++counts_[pair * state_count() + x_next];
    ++observed_;
    return status::ok;
  }

  /// sum over x' of F[x][u][x']; 0 for a bad index.
  Count visits(std::size_t x, std::size_t u) const noexcept {
    return x < state_count() && u < action_count() ? visits_[x * action_count() + u] : 0;
  }
  /// F[x][u][x_next]; 0 for a bad index.
  Count count(std::size_t x, std::size_t u, std::size_t x_next) const noexcept {
    return x < state_count() && u < action_count() && x_next < state_count()
               ? counts_[(x * action_count() + u) * state_count() + x_next]
               : 0;
  }
  /// Transitions counted so far.
  std::uint64_t observed() const noexcept { return observed_; }

  /// P-hat(x_next | x, u): the empirical frequency, or 1/States for an unvisited pair. NaN (which is
  /// no probability) for a bad index.
  template <typename Real = double>
  Real probability(std::size_t x, std::size_t u, std::size_t x_next) const noexcept {
    static_assert(std::is_floating_point_v<Real>, "probabilities are returned in a floating type");
    if (!(x < state_count() && u < action_count() && x_next < state_count()))
      return std::numeric_limits<Real>::quiet_NaN();
    const Count n = visits_[x * action_count() + u];
    if (n == 0) return Real(1) / static_cast<Real>(state_count());
    return static_cast<Real>(counts_[(x * action_count() + u) * state_count() + x_next]) / static_cast<Real>(n);
  }

  /// Writes the row P-hat(. | x, u) into out. On a bad index returns the reason and writes nothing.
  template <typename Real, bool D = dynamic, typename = std::enable_if_t<!D>>
  status row(std::size_t x, std::size_t u, Real (&out)[D ? 1 : States]) const noexcept {
    return write_row<Real>(x, u, out);
  }
  /// The same for a run-time shape: out holds state_count() entries.
  template <typename Real, bool D = dynamic, typename = std::enable_if_t<D>>
  status row(std::size_t x, std::size_t u, Real* out) const noexcept {
    return write_row<Real>(x, u, out);
  }

  std::uint32_t rejections(status reason) const noexcept {
    const auto s = static_cast<std::size_t>(reason);
    return s < refusal_counters ? rejections_[s] : 0;
  }

  void reset() noexcept {
    const std::size_t pairs = state_count() * action_count();
    for (std::size_t i = 0; i < pairs; ++i) visits_[i] = 0;
    for (std::size_t i = 0; i < pairs * state_count(); ++i) counts_[i] = 0;
    for (std::size_t s = 0; s < refusal_counters; ++s) rejections_[s] = 0;
    observed_ = 0;
  }

 private:
  template <typename Real>
  status write_row(std::size_t x, std::size_t u, Real* out) const noexcept {
    static_assert(std::is_floating_point_v<Real>, "probabilities are written in a floating type");
    if (x >= state_count()) return status::bad_state;
    if (u >= action_count()) return status::bad_action;
    const std::size_t pair = x * action_count() + u;
    const Count n = visits_[pair];
    for (std::size_t k = 0; k < state_count(); ++k) {
      out[k] = n == 0 ? Real(1) / static_cast<Real>(state_count())
                      : static_cast<Real>(counts_[pair * state_count() + k]) / static_cast<Real>(n);
    }
    return status::ok;
  }
  BDD_COLD status reject(status reason) noexcept {
    std::uint32_t& n = rejections_[static_cast<std::size_t>(reason)];
    if (n != std::numeric_limits<std::uint32_t>::max()) ++n;
    return reason;
  }

  // A run-time shape's point into its storage, from init() on: until then its shape is 0 x 0 and
  // every index is refused before a table is read.
  detail::table<pair_extent, Count> visits_{};
  detail::table<count_extent, Count> counts_{};
  std::uint64_t observed_ = 0;
  std::uint32_t rejections_[refusal_counters]{};
};

/// Algorithm 2 for a shape given at run time, on caller-owned storage (see init()).
template <typename Count = std::uint32_t>
using dynamic_sample_distribution = sample_distribution<dynamic_extent, dynamic_extent, Count>;

BDD_NAMESPACE_END

#endif  // BDD_SAMPLE_DISTRIBUTION_HPP
