// SPDX-License-Identifier: MIT
// bdd/deviation_detector.hpp -- the detector's statistical test for any controller: per cell, the
// running mean of a deviation stream against a bound.
//
// A controller that is not a Q-table -- a DQN, linear or tile-coded Q-learning, the quadratic
// Q-function of a model-free LQR -- forms its own temporal-difference error d for each transition
// and a cell for it (a state-action pair, a tile, a region of the state space). For every (cell, d)
// the detector adds d to its cell: D[i] += d, T[i] += 1, and tests exactly as bdd::detector does:
//   paper mode       cells with T <= t_c / (2*Cells) are pruned; breach iff some kept cell has
//                    |D/T - mu_i| > xi (Algorithm 1 with cells in place of state-action pairs)
//   sequential mode  no pruning; breach iff |D/T - mu_i| > xi + r(T) (sequential.md)
// with mu_i the cell's reference mean: 0 unless configured (the paper's case: a correct Q-hat's
// Bellman deviation has mean 0), or the clean mean a calibration found. The verdict and the alarm's
// record carry the reference of the cell they report, so a reader sees what the statistic is
// measured against.
//
// How: this is the front end of the deviation core (detail/deviation_core.hpp) that feeds it d
// itself: one row of Cells cells, the reference of cell i is mu_i and the row's offset 0, and a
// sample (cell, d) is the core's (cell, r = d, row 0). The core then accumulates mu_i - d -- exactly,
// in every arithmetic: negation is exact and IEEE rounding and the fixed-point mean are symmetric
// about 0, so |D|, every decision, the latch and its record are those of a stream of d - mu_i; the
// reports here give the sign back. So it is the same code firmware runs for a Q-table (the latch's
// proof, the warm-up's end spread over cells + 1 samples, the visit cap, the snapshot's restore
// checks), with the tabular detector's cost a sample less its table reads.
// Fed the tabular front end's own deviations d = Q-hat(x,u) - r - gamma * V-hat(x') at cell x*A + u,
// it gives that detector's statuses, latch and check() bit for bit (tests/deviation_detector.cpp,
// and the fuzz target tests/fuzz/fuzz_detector.cpp), but for the sign of a zero statistic: where
// Q-hat(x,u) - r is -0 the tabular D is -0 and its |D/T| reads -0, mu - d here is +0.
//
// Numerics, per Value (numeric.hpp for the accumulators):
//   float, double  d finite with |d| < 2^64, else deviation_not_finite / deviation_out_of_range.
//   fixed<F, S>    d with -max < raw < max (the NaN marker, raw minimum, is deviation_not_finite;
//                  +-max, a conversion that may have saturated, deviation_out_of_range). Every
//                  sum is exact in int64: |d - mu| < 2 * max a term, within the cap's budget.
//                  The tabular front end forms deviations up to 3 * max: a d that does not fit the
//                  Value is refused, not clipped; a controller whose deviations can exceed the
//                  format's range (Q16.16: 32768) scales them, or takes a format with more integer bits.
// Memory: the cells' sums and counts as bdd::detector's (12 bytes a cell for Q16.16, 12 for float,
// 12 for double) plus one reference mean a cell (a Value) and the one row's offset (0).
#ifndef BDD_DEVIATION_DETECTOR_HPP
#define BDD_DEVIATION_DETECTOR_HPP

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "bdd/config.hpp"
#include "bdd/detail/deviation_core.hpp"
#include "bdd/extents.hpp"
#include "bdd/fixed.hpp"
#include "bdd/numeric.hpp"
#include "bdd/status.hpp"
#include "bdd/threshold.hpp"
#include "bdd/verdict.hpp"

BDD_NAMESPACE_BEGIN

namespace detail {
struct deviation_snapshot;     // detail/deviation_snapshot.hpp
struct deviation_test_access;  // defined by the test suite only: reaches the core underneath
}  // namespace detail

/// check()'s verdict for a deviation stream: the tabular verdict's fields with one cell index, and
/// the reference mean the reported cell's statistic |D/T - mu| is measured against.
template <typename Value>
struct deviation_verdict {
  bool breach = false;  ///< some kept cell is over its threshold (decided without division)
  /// |D/T - mu| of the reported cell, rounded to Value (0 if none kept): the breaching cell with the
  /// largest one or, without a breach, the kept cell with the largest one (the lowest index of equals).
  Value statistic{};
  std::size_t cell = no_cell;  ///< the reported cell (no_cell if none kept)
  int sign = 0;                ///< the sign of D/T - mu for that cell: +1, -1, or 0
  Value reference{};           ///< mu of that cell (0 if none kept, or no references configured)
  std::size_t cells_kept = 0;
  std::uint64_t samples = 0;  ///< t_c: accepted samples so far
  Value bound{};              ///< xi
  Value threshold{};          ///< the reported cell's threshold: xi (paper mode) or xi + r(T)
};

/// What the latched alarm recorded when it first fired. All zero until it is raised.
template <typename Value>
struct deviation_alarm {
  bool raised = false;
  std::uint64_t sample = 0;  ///< t_c at which it fired
  std::size_t cell = 0;      ///< the cell that crossed
  int sign = 0;              ///< the sign of D/T - mu then
  Value statistic{};         ///< |D/T - mu| of the cell then, rounded
  Value threshold{};         ///< the threshold it crossed: xi, or xi + r(T) in sequential mode
  Value reference{};         ///< mu of the cell
};

namespace detail {
// The core's report as the deviation stream's: the one row's column is the cell, the sign of mu - d
// turned back to d - mu's, and the reported cell's reference added (0 for no cell).
template <typename Value>
deviation_verdict<Value> deviation_report(const verdict<Value>& v, Value reference) noexcept {
  deviation_verdict<Value> out;
  out.breach = v.breach;
  out.statistic = v.statistic;
  out.cell = v.u;
  out.sign = -v.sign;
  out.reference = reference;
  out.cells_kept = v.cells_kept;
  out.samples = v.samples;
  out.bound = v.bound;
  out.threshold = v.threshold;
  return out;
}
// The same for a latched record (alarm_record, or the epoch detector's epoch_alarm_record), given the
// reference of its cell.
template <typename Out, typename Record, typename Value>
void deviation_record(Out& out, const Record& a, Value reference) noexcept {
  out.raised = a.raised;
  out.sample = a.sample;
  out.cell = a.u;
  out.sign = -a.sign;
  out.statistic = a.statistic;
  out.threshold = a.threshold;
  out.reference = a.raised ? reference : numeric_traits<Value>::zero();
}
}  // namespace detail

/// Cells: the number of cells, or dynamic_extent for a count given at run time with caller-owned
/// storage (the alias dynamic_deviation_detector below). Threshold: paper_threshold<Value> (the
/// default) or sequential_threshold<Value>, as for bdd::detector.
template <std::size_t Cells, typename Value, typename Threshold = paper_threshold<Value>>
class deviation_detector {
  static constexpr bool is_dynamic = Cells == dynamic_extent;
  // The core over one row of Cells cells (a run-time shape: both dynamic).
  using core_type = detail::deviation_core<is_dynamic ? dynamic_extent : 1, Cells, Value, Threshold>;
  using traits = numeric_traits<Value>;

 public:
  using value_type = Value;
  using threshold_type = Threshold;
  using threshold_options = typename Threshold::options;
  using count_type = std::uint32_t;
  static constexpr bool dynamic = is_dynamic;
  static constexpr std::size_t cells = Cells;  ///< dynamic_extent for a run-time count
  /// A cell's visit counter stops here (status::count_saturated), as bdd::detector's.
  static constexpr count_type max_visits = core_type::max_visits;
  /// Reference means, one a cell: `const T (&)[Cells]`, or for a run-time count `const T*`.
  template <typename T>
  using reference_table = detail::vector_arg<Cells, T>;

  constexpr deviation_detector() noexcept = default;

  // ---- a run-time count of cells (dynamic_deviation_detector) ------------------------------------
  /// The bytes of caller storage init(n_cells, ...) needs (0 for a count it does not take).
  template <bool D = dynamic, typename = std::enable_if_t<D>>
  static constexpr std::size_t storage_bytes(std::size_t n_cells) noexcept {
    return core_type::storage_bytes(1, n_cells);
  }
  /// Gives the detector its cell count and storage (storage_bytes(n_cells) bytes, aligned to
  /// storage_alignment), which it clears; the detector is then unconfigured. A refusal changes nothing.
  template <bool D = dynamic, typename = std::enable_if_t<D>>
  storage_status init(std::size_t n_cells, void* storage, std::size_t bytes) noexcept {
    return core_.init(1, n_cells, storage, bytes);
  }

  // ---- configuration ----------------------------------------------------------------------------
  /// Configures with the bound xi and every reference mean 0, and resets. Validated before anything
  /// is written (a refusal returns the reason and changes nothing):
  ///   bound:        >= 0 and at most numeric_traits<Value>::largest_threshold() (half the largest
  ///                 accepted deviation: some sample can always exceed it)   else status::bad_bound
  ///   min_samples:  at most max_samples()                                    else bad_min_samples
  ///   options:      the threshold policy's                                   else bad_threshold_options
  /// min_samples: the latched alarm (breached()) starts testing once t_c reaches it. Before init(),
  /// a run-time count refuses with not_configured.
  status configure(Value bound, std::uint64_t min_samples = 0, const threshold_options& options = {}) noexcept {
    if (const status s = core_.unreadable(); s != status::ok) return core_.record(s);
    return core_.record(configure_core([](std::size_t) { return traits::zero(); }, bound, min_samples, options));
  }
  /// As configure(), the bound given as a double and rounded once to Value.
  status configure_from_double(double bound, std::uint64_t min_samples = 0,
                               const threshold_options& options = {}) noexcept {
    if (!detail::is_finite(bound) || bound < 0.0) return core_.record(status::bad_bound);
    return configure(traits::from_double(bound), min_samples, options);
  }
  /// Configures with a reference mean mu_i for every cell (`const Value (&)[Cells]`, or for a
  /// run-time count a pointer to cell_count() values): each accepted by Value (numeric.hpp), else
  /// status::bad_reference (a null pointer too); the rest as configure().
  status configure_with_reference(reference_table<Value> reference, Value bound, std::uint64_t min_samples = 0,
                                  const threshold_options& options = {}) noexcept {
    if (const status s = core_.unreadable(reference); s != status::ok) return core_.record(s);
    return core_.record(configure_core([&](std::size_t i) { return reference[i]; }, bound, min_samples, options));
  }
  /// As configure_with_reference(), from doubles each rounded once to Value (a non-finite one, or
  /// one outside Value's range, is bad_reference).
  status configure_with_reference_from_double(reference_table<double> reference, double bound,
                                              std::uint64_t min_samples = 0,
                                              const threshold_options& options = {}) noexcept {
    if (const status s = core_.unreadable(reference); s != status::ok) return core_.record(s);
    if (!detail::is_finite(bound) || bound < 0.0) return core_.record(status::bad_bound);
    return core_.record(configure_core([&](std::size_t i) { return traits::from_double(reference[i]); },
                                       traits::from_double(bound), min_samples, options));
  }

  /// The same from the raw values of a fixed-point Value (references and bound as `bdd-sim train`
  /// would export them for bdd::q16_16): no double arithmetic. A reference at the NaN marker or +-max
  /// is bad_reference.
  template <typename Raw, typename V = Value, typename = std::enable_if_t<is_fixed_v<V>>>
  status configure_with_reference_from_raw(reference_table<Raw> reference, Raw bound, std::uint64_t min_samples = 0,
                                           const threshold_options& options = {}) noexcept {
    static_assert(std::is_same_v<Raw, typename V::storage_type>, "raw values of the detector's own fixed type");
    if (const status s = core_.unreadable(reference); s != status::ok) return core_.record(s);
    return core_.record(configure_core([&](std::size_t i) { return V::from_raw(reference[i]); }, V::from_raw(bound),
                                       min_samples, options));
  }

  // ---- the stream ---------------------------------------------------------------------------------
  /// Accumulates one deviation. Tests, in this order: the cell (bad_cell), d finite and in range
  /// (deviation_not_finite, deviation_out_of_range), the cell's visit counter (count_saturated; an
  /// unconfigured detector refuses an otherwise valid sample there with not_configured). A refused
  /// sample changes no sum, counter or alarm; only the count of refusals for its reason goes up.
  status update(std::size_t cell, Value deviation) noexcept {
    // (Before init() a run-time count has no cells: not_configured, as a compile-time count says of
    // a detector never configured.)
    if (BDD_UNLIKELY(cell >= core_.cell_count())) return refuse_cell();
    if (BDD_UNLIKELY(!traits::accepts(deviation))) return core_.reject(traits::classify_rejected(deviation));
    return core_.add_sample(cell, deviation, 0);  // mu_cell - d - 0: the core's one row
  }

  /// Algorithm 1 (or the sequential test) at the current t_c.
  deviation_verdict<Value> check() const noexcept {
    const verdict<Value> v = core_.check();
    return detail::deviation_report(v, reference(v.u));  // (0 for no cell)
  }
  /// The latched alarm; fail closed: true too while the detector is not configured (detector.hpp's
  /// breached() gives the latch's proof).
  bool breached() const noexcept { return core_.breached(); }
  /// What the latch recorded (raised false before configuration). O(1) but for the samples after an
  /// alarm raised at the warm-up's end, as detector::alarm().
  deviation_alarm<Value> alarm() const noexcept {
    deviation_alarm<Value> out;
    const alarm_record<Value> a = core_.alarm();
    detail::deviation_record(out, a, reference(a.u));
    return out;
  }
  /// Clears D, T, t_c, the alarm and the refusal counts; keeps the configuration.
  void reset() noexcept { core_.reset(); }

  // ---- observers ----------------------------------------------------------------------------------
  /// ok once configured; before, not_configured, or why the last configure was refused.
  status configuration() const noexcept { return core_.configuration(); }
  bool configured() const noexcept { return core_.configured(); }
  const Threshold& threshold_policy() const noexcept { return core_.threshold_policy(); }
  std::size_t cell_count() const noexcept { return core_.cell_count(); }
  /// The largest t_c: every cell at max_visits (configure refuses a longer min_samples).
  std::uint64_t max_samples() const noexcept { return core_.max_samples(); }
  std::uint64_t samples() const noexcept { return core_.samples(); }
  std::uint64_t min_samples() const noexcept { return core_.min_samples(); }
  Value bound() const noexcept { return core_.bound(); }
  /// mu of the cell as stored (rounded to Value); 0 for a bad index.
  Value reference(std::size_t cell) const noexcept { return core_.reference(cell); }
  /// T of the cell; 0 for a bad index.
  count_type visits(std::size_t cell) const noexcept { return core_.visits(cell); }
  /// D/T - mu of the cell rounded to Value; NaN (the NaN marker for fixed) for an unvisited cell or
  /// a bad index.
  Value mean(std::size_t cell) const noexcept {
    const Value m = core_.mean(cell);
    return traits::is_nan(m) ? m : traits::zero() - m;
  }
  /// D - T * mu as a double (exact for fixed while |raw| < 2^53); NaN for a bad index.
  double sum_as_double(std::size_t cell) const noexcept { return -core_.sum_as_double(cell); }
  /// Whether the test prunes the cell now (true for a bad index: it is not tested).
  bool pruned(std::size_t cell) const noexcept { return core_.pruned(cell); }
  /// The refused samples of one reason (saturating), and of all.
  std::uint32_t rejections(status reason) const noexcept { return core_.rejections(reason); }
  std::uint64_t rejected() const noexcept { return core_.rejected(); }

 private:
  friend struct detail::deviation_snapshot;
  friend struct detail::deviation_test_access;

  BDD_COLD status refuse_cell() noexcept {
    return core_.reject(core_.cell_count() == 0 ? status::not_configured : status::bad_cell);
  }
  template <typename Reference>
  status configure_core(Reference reference, Value bound, std::uint64_t min_samples,
                        const threshold_options& options) noexcept {
    // gamma * V-hat = 0 is accepted by every Value; a reference Value refuses is bad_reference.
    return core_.configure_in_tables([&](std::size_t, std::size_t i) { return reference(i); },
                                     [](std::size_t) { return traits::zero(); }, bound, min_samples, options);
  }

  core_type core_{};
};

/// A deviation detector whose cell count is given at run time, on caller-owned storage: init(),
/// then configure as any deviation detector, with references as a pointer.
template <typename Value, typename Threshold = paper_threshold<Value>>
using dynamic_deviation_detector = deviation_detector<dynamic_extent, Value, Threshold>;

BDD_NAMESPACE_END

#endif  // BDD_DEVIATION_DETECTOR_HPP
