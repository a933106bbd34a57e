// SPDX-License-Identifier: MIT
// bdd/detail/detector_class.hpp -- the class bdd::detector (bdd/detector.hpp is the header to include):
// the tabular front end on the deviation core. It validates a transition (x, u, r, x'), names its
// cell x * Actions + u, and hands the core r and the row x' whose offset gamma * V-hat(x') is; it
// computes the core's tables from Q-hat, gamma and epsilon_bar (the references are Q-hat itself),
// and reads the core's cells by (x, u). Everything else -- the sums, the clock, the latch, check(),
// the alarm's record, the refusal counts, a run-time shape's storage -- is the core's
// (detail/deviation_core.hpp), with the same cost a sample: the core's add_sample() is inlined here.
#ifndef BDD_DETAIL_DETECTOR_CLASS_HPP
#define BDD_DETAIL_DETECTOR_CLASS_HPP

#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "bdd/config.hpp"
#include "bdd/detail/deviation_core.hpp"
#include "bdd/detail/float_bits.hpp"
#include "bdd/extents.hpp"
#include "bdd/numeric.hpp"
#include "bdd/status.hpp"
#include "bdd/threshold.hpp"
#include "bdd/verdict.hpp"

BDD_NAMESPACE_BEGIN

/// Threshold: paper_threshold<Value> (Algorithm 1, the default) or sequential_threshold<Value>
/// (the anytime-valid test); see threshold.hpp. States and Actions: the shape, or both
/// dynamic_extent for a shape given at run time with caller-owned storage (extents.hpp; the alias
/// dynamic_detector below).
template <std::size_t States, std::size_t Actions, typename Value, typename Threshold = paper_threshold<Value>>
class detector : detail::deviation_core<States, Actions, Value, Threshold> {
  using core = detail::deviation_core<States, Actions, Value, Threshold>;
  using traits = numeric_traits<Value>;

 public:
  using typename core::accumulator_type;
  using typename core::count_type;
  using typename core::threshold_options;
  using typename core::threshold_type;
  using typename core::value_type;
  /// Whether the shape is given at run time (init()).
  using core::dynamic;
  static constexpr std::size_t states = States;  ///< dynamic_extent for a run-time shape
  static constexpr std::size_t actions = Actions;
  using core::cells;
  /// The shape, at compile time or as init() set it (0 before).
  using core::action_count;
  using core::cell_count;
  using core::state_count;
  /// A cell's visit counter stops here (status::count_saturated); see numeric.hpp for why.
  using core::max_visits;
  /// Pruning factor: a cell is kept iff prune_factor() * T > t_c, i.e. T > t_c / (2*States*Actions)
  /// exactly as Algorithm 1's PRUNE, in integers, so T == t_c / (2*States*Actions) is pruned.
  using core::prune_factor;
  /// The largest t_c a detector can reach: every cell at max_visits. A min_samples beyond it would
  /// leave the latch unable to ever test, so configure refuses it (status::bad_min_samples).
  using core::max_samples;

  /// The bytes of caller storage a run-time detector of this shape needs (0 for a shape it does not
  /// take); see extents.hpp. The storage holds the cells, the warm-up bits and, unless the detector
  /// borrows them (table_storage::borrowed), Q-hat and gamma * V-hat.
  template <bool D = dynamic, typename = std::enable_if_t<D>>
  static constexpr std::size_t storage_bytes(std::size_t n_states, std::size_t n_actions,
                                             table_storage tables = table_storage::in_buffer) noexcept {
    return core::storage_bytes(n_states, n_actions, tables);
  }
  /// Gives a run-time detector its shape and storage: `bytes` at `storage` (at least
  /// storage_bytes(states, actions, tables), aligned to storage_alignment), which it clears. The
  /// detector is then unconfigured, its refusal counts zero. A refusal changes nothing.
  template <bool D = dynamic, typename = std::enable_if_t<D>>
  storage_status init(std::size_t n_states, std::size_t n_actions, void* storage, std::size_t bytes,
                      table_storage tables = table_storage::in_buffer) noexcept {
    return core::init(n_states, n_actions, storage, bytes, tables);
  }
  /// Whether the detector reads Q-hat and gamma * V-hat where the caller keeps them (a run-time shape
  /// initialised with table_storage::borrowed).
  bool borrows_tables() const noexcept { return core::borrows_tables(); }

  /// Not configured: every update() is refused with status::not_configured until configure().
  constexpr detector() noexcept = default;

  /// A caller's Q-hat: `const T (&)[States][Actions]`, or for a run-time shape `const T*` to
  /// state_count() * action_count() entries, row-major; gamma * V-hat likewise, one entry a state.
  template <typename T>
  using matrix = detail::matrix_arg<States, Actions, T>;
  template <typename T>
  using vector = detail::vector_arg<States, T>;

  /// Configures from Q-hat, gamma and epsilon_bar in Value arithmetic: gamma * V-hat and
  /// xi = epsilon_bar + gamma * epsilon_bar round once per product in Value (see fixed.hpp).
  /// A refused configuration leaves an unconfigured detector; configuration() says why.
  template <bool D = dynamic, typename = std::enable_if_t<!D>>
  detector(matrix<Value> q_hat, Value gamma, Value epsilon_bar, std::uint64_t min_samples = 0,
           const threshold_options& options = {}) noexcept;

  /// Builds a detector of any Value type from double-precision Q-hat, gamma and epsilon_bar:
  /// V-hat, gamma * V-hat and xi = (1 + gamma) * epsilon_bar are computed in double and each
  /// rounded once to Value. Prefer this for fixed point: rounding gamma first costs precision
  /// (0.4 in Q16.16 is off by 6e-6, and that error is multiplied by V-hat).
  template <bool D = dynamic, typename = std::enable_if_t<!D>>
  static detector from_double(matrix<double> q_hat, double gamma, double epsilon_bar, std::uint64_t min_samples = 0,
                              const threshold_options& options = {}) noexcept;

  /// (Re)configures and resets. Validates everything before writing: a refused call returns the
  /// reason and changes nothing. The threshold options are checked too (bad_threshold_options).
  ///   gamma:        in [0, 1]                       else status::bad_gamma
  ///   epsilon_bar:  >= 0, and xi at most numeric_traits<Value>::largest_threshold() (half the
  ///                 largest accepted reward: some sample can always exceed it)
  ///                                                 else status::bad_epsilon_bar
  ///   Q-hat:        every entry accepted by Value (numeric.hpp; then so is every gamma * V-hat)
  ///                                                 else status::bad_q_table
  ///   min_samples:  at most max_samples()            else status::bad_min_samples
  /// min_samples: the latched alarm (breached()) starts testing once t_c reaches it.
  /// A run-time shape before init() refuses with not_configured, a null table with bad_q_table.
  status configure(matrix<Value> q_hat, Value gamma, Value epsilon_bar, std::uint64_t min_samples = 0,
                   const threshold_options& options = {}) noexcept;

  /// As from_double(), on an existing object (firmware: configure a detector in static storage).
  status configure_from_double(matrix<double> q_hat, double gamma, double epsilon_bar, std::uint64_t min_samples = 0,
                               const threshold_options& options = {}) noexcept;

  /// Configures from tables already rounded to Value -- Q-hat, gamma * V-hat(x) for every state and
  /// the bound xi = (1 + gamma) * epsilon_bar -- as `bdd-sim train` exports them: the very detector
  /// configure_from_double() gives from the same Q-hat, gamma and epsilon_bar, with no double
  /// arithmetic in paper mode (the sequential threshold computes its radius table in double, once).
  /// Validated as configure() (bad_q_table, bad_epsilon_bar, bad_min_samples); a refusal changes
  /// nothing. A detector that borrows its tables (table_storage::borrowed) keeps these very tables
  /// and reads them in place from now on (for fixed point, only configure_from_raw's raw tables: a
  /// fixed-point Value's are then bad_q_table).
  status configure_from_tables(matrix<Value> q_hat, vector<Value> discounted_value, Value bound,
                               std::uint64_t min_samples = 0, const threshold_options& options = {}) noexcept;
  /// The same from the raw values of a fixed-point Value (the exported header's q_hat_q16_16,
  /// discounted_value_q16_16 and bound_q16_16 for bdd::q16_16), read in place: no copy on the stack.
  template <typename Raw, typename V = Value, typename = std::enable_if_t<is_fixed_v<V>>>
  status configure_from_raw(matrix<Raw> q_hat, vector<Raw> discounted_value, Raw bound, std::uint64_t min_samples = 0,
                            const threshold_options& options = {}) noexcept;

  /// Accumulates one transition. Tests, in this order: x, u, x_next, r (finite and in range), the
  /// cell's visit counter (an unconfigured detector refuses an otherwise valid sample there, with
  /// status::not_configured). A refused sample changes no table, counter or alarm; only the count of
  /// refusals for its reason goes up (saturating).
  status update(std::size_t x, std::size_t u, Value r, std::size_t x_next) noexcept {
    if (BDD_UNLIKELY(x >= state_count())) return reject(status::bad_state);
    if (BDD_UNLIKELY(u >= action_count())) return reject(status::bad_action);
    if (BDD_UNLIKELY(x_next >= state_count())) return reject(status::bad_next_state);
    if (BDD_UNLIKELY(!traits::accepts(r))) return reject(traits::classify_rejected(r));
    return add_sample(x * action_count() + u, r, x_next);
  }

  /// Algorithm 1 at the current t_c.
  verdict<Value> check() const noexcept { return core::check(); }
  /// The latched alarm: true once check() would have declared a breach at some t_c >= min_samples
  /// (the proof that testing the updated cell suffices: detail/deviation_core_class.hpp). Fail
  /// closed: true too while the detector is not configured; alarm() reports the latch alone.
  bool breached() const noexcept { return core::breached(); }
  /// What the latch recorded. O(1), except in the first 2 * cells samples at most after an alarm
  /// raised by the warm-up's end, while its record is being completed: then O(cells).
  alarm_record<Value> alarm() const noexcept { return core::alarm(); }
  const Threshold& threshold_policy() const noexcept { return core::threshold_policy(); }
  /// Clears D, T, t_c, the alarm and the refusal counts; keeps the configuration.
  void reset() noexcept { core::reset(); }

  // ---- observers ----------------------------------------------------------------------------------
  /// configuration(): ok once configured; before, not_configured, or why the last configure was refused.
  status configuration() const noexcept { return core::configuration(); }
  bool configured() const noexcept { return core::configured(); }
  std::uint64_t samples() const noexcept { return core::samples(); }
  std::uint64_t min_samples() const noexcept { return core::min_samples(); }
  Value bound() const noexcept { return core::bound(); }
  /// Q-hat(x,u) as stored (rounded to Value); 0 for an index out of range (or no table yet: a
  /// detector that borrows its tables before its first configuration).
  Value q_hat(std::size_t x, std::size_t u) const noexcept {
    return in_range(x, u) ? core::reference(x * action_count() + u) : traits::zero();
  }
  /// gamma * V-hat(x) as stored; 0 for an index out of range (or no table yet).
  Value discounted_value(std::size_t x) const noexcept { return core::offset(x); }
  /// T of the cell; 0 for a bad index.
  count_type visits(std::size_t x, std::size_t u) const noexcept {
    return in_range(x, u) ? core::visits(x * action_count() + u) : 0;
  }
  /// D/T rounded to Value; NaN (the NaN marker for fixed) for an unvisited cell or a bad index.
  Value mean(std::size_t x, std::size_t u) const noexcept {
    return in_range(x, u) ? core::mean(x * action_count() + u) : traits::nan();
  }
  /// D as a double (exact for fixed while |raw| < 2^53); NaN for a bad index.
  double sum_as_double(std::size_t x, std::size_t u) const noexcept {
    return in_range(x, u) ? core::sum_as_double(x * action_count() + u) : std::numeric_limits<double>::quiet_NaN();
  }
  /// Whether Algorithm 1 would prune the cell now (true for a bad index: it is not tested).
  bool pruned(std::size_t x, std::size_t u) const noexcept {
    return !in_range(x, u) || core::pruned(x * action_count() + u);
  }
  /// The refused samples of one reason (saturating), and of all.
  std::uint32_t rejections(status reason) const noexcept { return core::rejections(reason); }
  std::uint64_t rejected() const noexcept { return core::rejected(); }

 private:
  friend struct detail::detector_test_access;
  friend struct detail::detector_snapshot;
  friend struct detail::epoch_snapshot;
  template <std::size_t, std::size_t, typename>
  friend class epoch_detector;
  template <std::size_t, typename>
  friend class deviation_epoch_detector;  // its epoch twin configures this one as the epoch detector's primary

  // The core's configuration and refusal paths, which the configure family and update() end in.
  using core::add_sample;
  using core::borrowable;
  using core::configure_in_tables;
  using core::record;
  using core::reject;
  using core::unreadable;
  using typename core::any_threshold;
  // A caller's Q-hat as entry(k, j); V-hat(k) = max_j Q-hat(k, j).
  template <typename Table>
  auto entries(const Table& q_hat) const noexcept;
  template <typename Entry>
  constexpr auto row_max(Entry q_hat, std::size_t k) const noexcept;
  // The configure paths from Q-hat: gamma * V-hat and xi computed in Value or in double, then the
  // core's validation and writing (configure_in_tables). `accept` is the policy check beyond its
  // own configure() (detail::any_threshold).
  template <typename Entry, typename Accept = any_threshold>
  status configure_in_value_arithmetic(Entry q_hat, Value gamma, Value epsilon_bar, std::uint64_t min_samples,
                                       const threshold_options& options, Accept accept = {}) noexcept;
  template <typename Entry, typename Accept = any_threshold>
  status configure_in_double(Entry q_hat, double gamma, double epsilon_bar, std::uint64_t min_samples,
                             const threshold_options& options, Accept accept = {}) noexcept;
  constexpr bool in_range(std::size_t x, std::size_t u) const noexcept {
    return x < state_count() && u < action_count();
  }
};

/// A detector whose shape is given at run time, on caller-owned storage (extents.hpp): init(), then
/// configure as any detector, with Q-hat as a row-major pointer.
template <typename Value, typename Threshold = paper_threshold<Value>>
using dynamic_detector = detector<dynamic_extent, dynamic_extent, Value, Threshold>;

// ---- a caller's Q-hat as entry(k, j), and V-hat(k) = max_j Q-hat(k, j) ------------------------

// (By reference: an array is not copied, and a pointer is the caller's argument, which outlives
// the configure call that uses this.)
template <std::size_t States, std::size_t Actions, typename Value, typename Threshold>
template <typename Table>
inline auto detector<States, Actions, Value, Threshold>::entries(const Table& q_hat) const noexcept {
  const std::size_t columns = action_count();
  return [=, &q_hat](std::size_t k, std::size_t j) { return detail::entry(q_hat, k, j, columns); };
}
template <std::size_t States, std::size_t Actions, typename Value, typename Threshold>
template <typename Entry>
constexpr auto detector<States, Actions, Value, Threshold>::row_max(Entry q_hat, std::size_t k) const noexcept {
  auto m = q_hat(k, 0);
  for (std::size_t j = 1; j < action_count(); ++j) m = q_hat(k, j) > m ? q_hat(k, j) : m;
  return m;
}

// ---- the configure family (declared, with its contracts, in the class above) ----------------------

template <std::size_t States, std::size_t Actions, typename Value, typename Threshold>
template <bool D, typename>
inline detector<States, Actions, Value, Threshold>::detector(matrix<Value> q_hat, Value gamma, Value epsilon_bar,
                                                             std::uint64_t min_samples,
                                                             const threshold_options& options) noexcept {
  (void)configure(q_hat, gamma, epsilon_bar, min_samples, options);  // configuration() keeps the status
}

template <std::size_t States, std::size_t Actions, typename Value, typename Threshold>
template <bool D, typename>
inline detector<States, Actions, Value, Threshold> detector<States, Actions, Value, Threshold>::from_double(
    matrix<double> q_hat, double gamma, double epsilon_bar, std::uint64_t min_samples,
    const threshold_options& options) noexcept {
  detector d;
  (void)d.configure_from_double(q_hat, gamma, epsilon_bar, min_samples, options);  // d.configuration() keeps it
  return d;
}

template <std::size_t States, std::size_t Actions, typename Value, typename Threshold>
inline status detector<States, Actions, Value, Threshold>::configure(matrix<Value> q_hat, Value gamma,
                                                                     Value epsilon_bar, std::uint64_t min_samples,
                                                                     const threshold_options& options) noexcept {
  if (const status s = unreadable(q_hat); s != status::ok) return record(s);
  return record(configure_in_value_arithmetic(entries(q_hat), gamma, epsilon_bar, min_samples, options));
}

template <std::size_t States, std::size_t Actions, typename Value, typename Threshold>
inline status detector<States, Actions, Value, Threshold>::configure_from_double(
    matrix<double> q_hat, double gamma, double epsilon_bar, std::uint64_t min_samples,
    const threshold_options& options) noexcept {
  if (const status s = unreadable(q_hat); s != status::ok) return record(s);
  return record(configure_in_double(entries(q_hat), gamma, epsilon_bar, min_samples, options));
}

template <std::size_t States, std::size_t Actions, typename Value, typename Threshold>
inline status detector<States, Actions, Value, Threshold>::configure_from_tables(
    matrix<Value> q_hat, vector<Value> discounted_value, Value bound, std::uint64_t min_samples,
    const threshold_options& options) noexcept {
  if (const status s = unreadable(q_hat, discounted_value); s != status::ok) return record(s);
  return record(configure_in_tables(
      entries(q_hat), [&](std::size_t k) { return discounted_value[k]; }, bound, min_samples, options, any_threshold{},
      borrowable(q_hat, discounted_value)));
}

template <std::size_t States, std::size_t Actions, typename Value, typename Threshold>
template <typename Raw, typename V, typename>
inline status detector<States, Actions, Value, Threshold>::configure_from_raw(
    matrix<Raw> q_hat, vector<Raw> discounted_value, Raw bound, std::uint64_t min_samples,
    const threshold_options& options) noexcept {
  static_assert(std::is_same_v<Raw, typename V::storage_type>, "raw values of the detector's own fixed type");
  if (const status s = unreadable(q_hat, discounted_value); s != status::ok) return record(s);
  const auto raw = entries(q_hat);
  return record(configure_in_tables([&](std::size_t k, std::size_t j) { return V::from_raw(raw(k, j)); },
                                    [&](std::size_t k) { return V::from_raw(discounted_value[k]); }, V::from_raw(bound),
                                    min_samples, options, any_threshold{}, borrowable(q_hat, discounted_value)));
}

// Q-hat as entry(k, j), row-major for every path: an array's rows, or a run-time shape's pointer.
template <std::size_t States, std::size_t Actions, typename Value, typename Threshold>
template <typename Entry, typename Accept>
inline status detector<States, Actions, Value, Threshold>::configure_in_value_arithmetic(
    Entry q_hat, Value gamma, Value epsilon_bar, std::uint64_t min_samples, const threshold_options& options,
    Accept accept) noexcept {
  if (!traits::accepts(gamma) || gamma < traits::zero() || gamma > Value(1)) return status::bad_gamma;
  if (min_samples > max_samples()) return status::bad_min_samples;
  if (!traits::accepts(epsilon_bar) || epsilon_bar < traits::zero()) return status::bad_epsilon_bar;
  const Value xi = epsilon_bar + gamma * epsilon_bar;  // not (1 + gamma): 1 + gamma may not fit Value
  return configure_in_tables(
      q_hat, [&](std::size_t k) { return gamma * row_max(q_hat, k); }, xi, min_samples, options, accept);
}

template <std::size_t States, std::size_t Actions, typename Value, typename Threshold>
template <typename Entry, typename Accept>
inline status detector<States, Actions, Value, Threshold>::configure_in_double(Entry q_hat, double gamma,
                                                                               double epsilon_bar,
                                                                               std::uint64_t min_samples,
                                                                               const threshold_options& options,
                                                                               Accept accept) noexcept {
  if (!detail::is_finite(gamma) || gamma < 0.0 || gamma > 1.0) return status::bad_gamma;
  if (min_samples > max_samples()) return status::bad_min_samples;
  if (!detail::is_finite(epsilon_bar) || epsilon_bar < 0.0) return status::bad_epsilon_bar;
  // A non-finite entry converts to a value Value does not accept, so the tables' test refuses it.
  return configure_in_tables([&](std::size_t k, std::size_t j) { return traits::from_double(q_hat(k, j)); },
                             [&](std::size_t k) { return traits::from_double(gamma * row_max(q_hat, k)); },
                             traits::from_double((1.0 + gamma) * epsilon_bar), min_samples, options, accept);
}

BDD_NAMESPACE_END

#endif  // BDD_DETAIL_DETECTOR_CLASS_HPP
