// SPDX-License-Identifier: MIT
// bdd/detail/deviation_core_class.hpp -- the class of the one statistical test of bdd, for every front end: per cell,
// the running mean of a deviation stream against a bound (bdd::detector and bdd::deviation_detector
// are its front ends; the epoch detector runs its banks).
//
// Cells are indexed 0 .. cells - 1 and laid out as Rows x Cols (row-major: a front end names a
// cell by its row and column, or by its index alone with one row). Per cell the core keeps a
// reference value, per row an offset, and a sample (cell i, input r, row k) adds
//     d = reference(i) - r - offset(k)
// to the cell: D[i] += d, T[i] += 1. For the tabular detector that is Q-hat(x,u) - r - gamma *
// V-hat(x') at i = x * A + u, k = x'; for the deviation detector reference(i) = mu_i, offset = 0 and
// r = d. The core takes d's parts, not d, so that each layout forms the sum where it is cheapest:
// floating cells add (reference - r) - offset, rounded as the tabular detector always has, and by
// default fixed-point cells sum r + offset, exactly, and form D = T * reference - R when read
// (numeric.hpp, bdd/layout.h). check() prunes cells with T <= t_c / (2 * cells) (paper mode) and
// declares a breach iff a kept cell's |D/T| exceeds its threshold (xi, or xi + r(T) in sequential
// mode); the latch tests the one cell a sample updates (breached() below gives the proof).
//
// What is not here is each front end's: the validation of its indices and input, and what its
// configuration computes the tables from (Q-hat, gamma and epsilon_bar; or a bound and references).
//
// Cost: a sample is O(1) -- no loop over cells, no division, no heap; check() is one pass over the
// cells with no division on the decision path (one division reports the winning cell's mean).
// State is a plain object the caller owns and places (static storage, stack, a linker section):
// its size is fixed at compile time and nothing is allocated.
#ifndef BDD_DETAIL_DEVIATION_CORE_CLASS_HPP
#define BDD_DETAIL_DEVIATION_CORE_CLASS_HPP

#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "bdd/config.hpp"
#include "bdd/detail/detector_bank.hpp"
#include "bdd/detail/float_bits.hpp"
#include "bdd/detail/table_entry.hpp"
#include "bdd/extents.hpp"
#include "bdd/numeric.hpp"
#include "bdd/status.hpp"
#include "bdd/threshold.hpp"
#include "bdd/verdict.hpp"

BDD_NAMESPACE_BEGIN

namespace detail {
struct detector_test_access;  // defined by the test suite only: starts counters near their limits
struct detector_snapshot;     // detail/detector_snapshot.hpp: saves and restores the state below
struct epoch_snapshot;        // detail/epoch_snapshot.hpp: the same for an epoch detector
struct deviation_snapshot;    // detail/deviation_snapshot.hpp
}  // namespace detail

template <std::size_t States, std::size_t Actions, typename Value, typename Threshold>
class detector;
template <std::size_t States, std::size_t Actions, typename Value>
class epoch_detector;
template <std::size_t Cells, typename Value, typename Threshold>
class deviation_detector;
template <std::size_t Cells, typename Value>
class deviation_epoch_detector;

namespace detail {

/// Threshold: paper_threshold<Value> (Algorithm 1) or sequential_threshold<Value> (the anytime-valid
/// test); see threshold.hpp. Rows and Cols: the shape, or both dynamic_extent for a shape given at
/// run time with caller-owned storage (extents.hpp).
template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
class deviation_core : extents<Rows, Cols, numeric_traits<Value>::max_visits>,
                       table_home<Rows == dynamic_extent, typename raw_entry<Value>::type> {
  using traits = numeric_traits<Value>;
  using shape = extents<Rows, Cols, numeric_traits<Value>::max_visits>;

 public:
  using value_type = Value;
  using threshold_type = Threshold;
  using threshold_options = typename Threshold::options;
  using count_type = std::uint32_t;
  using accumulator_type = typename traits::accumulator;
  /// Whether the shape is given at run time (init()).
  static constexpr bool dynamic = Rows == dynamic_extent;
  static constexpr std::size_t cells = dynamic ? dynamic_extent : Rows * Cols;
  /// The shape, at compile time or as init() set it (0 before): rows x columns = cells.
  using shape::action_count;
  using shape::cell_count;
  using shape::state_count;
  /// A cell's visit counter stops here (status::count_saturated); see numeric.hpp for why.
  static constexpr count_type max_visits = traits::max_visits;

  // (The shape asserts that t_c, the sum of every cell's visits, stays below 2^63: extents.hpp.)
  /// Pruning factor: a cell is kept iff prune_factor() * T > t_c, i.e. T > t_c / (2*cells)
  /// exactly as Algorithm 1's PRUNE, in integers, so T == t_c / (2*cells) is pruned.
  using shape::prune_factor;
  /// The largest t_c a detector can reach: every cell at max_visits. A min_samples beyond it would
  /// leave the latch unable to ever test, so configure refuses it (status::bad_min_samples).
  /// Both are static constexpr for a compile-time shape; for a run-time one, as init() set it.
  using shape::max_samples;

  /// The bytes of caller storage a run-time core of this shape needs (0 for a shape it does not
  /// take); see extents.hpp. The storage holds the cells, the warm-up bits and, unless the core
  /// borrows them (table_storage::borrowed), the references and the offsets.
  template <bool D = dynamic, typename = std::enable_if_t<D>>
  static constexpr std::size_t storage_bytes(std::size_t n_states, std::size_t n_actions,
                                             table_storage tables = table_storage::in_buffer) noexcept;
  /// Gives a run-time core its shape and storage: `bytes` at `storage` (at least
  /// storage_bytes(rows, cols, tables), aligned to storage_alignment), which it clears. The core is
  /// then unconfigured, its refusal counts zero. A refusal changes nothing.
  template <bool D = dynamic, typename = std::enable_if_t<D>>
  storage_status init(std::size_t n_states, std::size_t n_actions, void* storage, std::size_t bytes,
                      table_storage tables = table_storage::in_buffer) noexcept;
  /// Whether the core reads its references and offsets where the caller keeps them (a run-time
  /// shape initialised with table_storage::borrowed).
  bool borrows_tables() const noexcept;

  /// Not configured: every sample is refused with status::not_configured until configured.
  constexpr deviation_core() noexcept = default;

  /// Algorithm 1 at the current t_c.
  verdict<Value> check() const noexcept { return check_bank(bank_); }

  /// The latched alarm: true once check() would have declared a breach at some t_c >= min_samples.
  ///
  /// Why testing only the updated cell is enough: between two visits of a cell its mean D/T does
  /// not change, while the pruning boundary t_c / (2*cells) only rises, so a cell can go
  /// from kept to pruned between visits but never from pruned to kept. Hence if check() at time t
  /// finds cell k kept with |mean| > xi, then at k's last visit t_k <= t it had the same mean and was
  /// kept too (2*cells*T_k > t >= t_k), and the test after that update fired. The one exception is a
  /// last visit before the warm-up ended (t_k < min_samples <= t), which the test at t_c =
  /// min_samples must cover: it decides for every cell, not only the updated one.
  ///
  /// That test is spread over the warm-up's last cells + 1 samples, so that no call scans the table,
  /// and fires exactly when check() at t_c = min_samples would, on check()'s cell (the argument:
  /// detail/deviation_core_warm_up_end.hpp; tests/detector.cpp checks it, and the record, on random streams).
  ///
  /// In sequential mode the argument is simpler still: no cell is ever pruned, and a cell's
  /// statistic and threshold (which depends on T only) are constant between its visits.
  ///
  /// Fail closed: true too while the detector is not configured (never configured, zero-initialised
  /// in .bss, or its configuration refused), so that a caller polling breached() is never told all is
  /// well by a monitor that watches nothing. alarm() reports the latch alone (raised false before
  /// configuration), and configured() tells the two apart.
  bool breached() const noexcept { return bank_.alarm.raised || visit_limit_ == 0; }
  /// What the latch recorded. O(1) (one division forms the mean), except in the first 2 * cells
  /// samples at most after an alarm raised by the warm-up's end, while its record is being
  /// completed: then O(cells) (one pass over the bits).
  alarm_record<Value> alarm() const noexcept { return recorded_alarm(bank_); }
  const Threshold& threshold_policy() const noexcept { return bank_.threshold; }

  /// Clears D, T, t_c, the alarm and the refusal counts; keeps the configuration.
  void reset() noexcept {
    restart(bank_);
    for (std::size_t s = 0; s < refusal_counters; ++s) rejections_[s] = 0;
  }

  // ---- observers (the longer ones defined in detail/deviation_core_observers.hpp) ----------------------
  /// ok once configured; before, not_configured, or why the last configure was refused.
  status configuration() const noexcept;
  bool configured() const noexcept { return visit_limit_ != 0; }
  std::uint64_t samples() const noexcept { return bank_.samples(); }
  std::uint64_t min_samples() const noexcept { return min_samples_; }
  Value bound() const noexcept { return bound_; }
  /// Cell i's reference as stored (rounded to Value); 0 for an index out of range (or no table yet:
  /// a core that borrows its tables before its first configuration).
  Value reference(std::size_t i) const noexcept;
  /// Row k's offset as stored; 0 for an index out of range (or no table yet).
  Value offset(std::size_t k) const noexcept;
  /// T of cell i; 0 for a bad index.
  count_type visits(std::size_t i) const noexcept { return i < cell_count() ? bank_.visits[i] : 0; }
  /// D/T of cell i rounded to Value; NaN (the NaN marker for fixed) for an unvisited cell or a bad index.
  Value mean(std::size_t i) const noexcept { return mean_in(bank_, i); }
  /// D of cell i as a double (exact for fixed while |raw| < 2^53); NaN for a bad index.
  double sum_as_double(std::size_t i) const noexcept;
  /// Whether the test prunes cell i now (true for a bad index: it is not tested).
  bool pruned(std::size_t i) const noexcept { return i >= cell_count() || !kept(bank_, i); }
  /// The refused samples of one reason (saturating), and of all.
  std::uint32_t rejections(status reason) const noexcept;
  std::uint64_t rejected() const noexcept;

 protected:
  // The front ends and what reads the state (the snapshot codecs, the epoch detector, the tests).
  template <std::size_t, std::size_t, typename, typename>
  friend class ::bdd::detector;
  template <std::size_t, std::size_t, typename>
  friend class ::bdd::epoch_detector;
  template <std::size_t, typename, typename>
  friend class ::bdd::deviation_detector;
  template <std::size_t, typename>
  friend class ::bdd::deviation_epoch_detector;
  friend struct detector_test_access;
  friend struct detector_snapshot;
  friend struct epoch_snapshot;
  friend struct deviation_snapshot;

  /// A validated sample (i < cells, k < rows, r accepted by Value): the cell's cap and the sum, and
  /// from the latch's first test on, its test. A refused sample changes nothing but its count.
  status add_sample(std::size_t i, Value r, std::size_t k) noexcept {
    if constexpr (bank_type::cap_folded) {
      // Below the trigger (detail/sample_clock.hpp) no cell can be full and the latch does not test: the sum,
      // the visit and t_c are all this sample does.
      if (BDD_UNLIKELY(bank_.clock.count_sample())) return update_in_full(i, r, k);
      add_to_cell(bank_, i, r, k);
      return status::ok;
    } else {
      // Every sample tests its cell's cap (sequential mode tests the latch from its first sample on:
      // no accumulation path to shorten; ARMv6-M, BDD_FOLD_CAP_INTO_T_C).
      if (BDD_UNLIKELY(bank_.visits[i] >= visit_limit_)) return reject_full_cell();
      if (bank_.clock.count_sample()) {
        if (BDD_UNLIKELY(bank_.clock.before_armed())) return end_warm_up(i, r, k);
        add_to_cell(bank_, i, r, k);
        return test_cell(bank_, i);
      }
      add_to_cell(bank_, i, r, k);
      return status::ok;
    }
  }

  using bank_type = detail::detector_bank<cells, Value, Threshold>;
  static constexpr std::uint64_t never = bank_type::never;
  // A table entry: Value in a compile-time shape's arrays, Value's raw representation in a run-time
  // shape's (detail::raw_entry).
  using entry_traits = std::conditional_t<dynamic, detail::raw_entry<Value>, detail::raw_entry<Value, false>>;
  using entry_type = typename entry_traits::type;
  using lent_tables = detail::lent_tables<entry_type>;

  // A cell, its D and its T: the alarm's record is described from these.
  using candidate = detail::cell_evidence<accumulator_type>;
  static_assert(dynamic || cells <= 0xFFFFFFFFu, "a cell index fits 32 bits");
  static constexpr std::size_t bit_words = dynamic ? dynamic_extent : (detail::extent_or(cells, 0) + 31) / 32;
  using warm_up_end = detail::warm_up_end_state<bit_words, accumulator_type>;

  // D[i] += d, T[i] += 1: the one copy of the per-sample sum, for every path and both of the epoch
  // detector's banks. Inputs are validated, and t_c counted, by the caller.
  void add_to_cell(bank_type& b, std::size_t i, Value r, std::size_t k) noexcept {
    traits::accumulate(b.sums[i], q_entry(i), r, discounted_entry(k));
    ++b.visits[i];
  }
  // The same with the sample's term formed by the caller (traits::term), for a sample that goes to
  // more than one bank (the epoch detector's).
  using term_type = typename traits::term_type;
  term_type term(std::size_t i, Value r, std::size_t k) const noexcept {
    return traits::term(q_entry(i), r, discounted_entry(k));
  }
  void add_term_to_cell(bank_type& b, std::size_t i, const term_type& t) noexcept {
    traits::add_term(b.sums[i], t);
    ++b.visits[i];
  }
  // A sample counted at or past the trigger (paper mode, the cap folded): its cell's cap, then the
  // rest. visit_limit_ is max_visits once configured and 0 before, so the one comparison refuses
  // both a full counter and an unconfigured detector (whose trigger is 1: every sample comes here).
  status update_in_full(std::size_t i, Value r, std::size_t k) noexcept {
    // This path reads t_c and the cell's count again and forms the cell's addresses afresh, so that
    // the accumulation path neither keeps them in registers for it nor hoists the count's load out
    // of it: there GCC then adds to t_c and the count in memory (x86-64; no-ops elsewhere).
    BDD_RELOAD(bank_.clock.past_trigger);
    BDD_OPAQUE(i);
    if (BDD_UNLIKELY(bank_.visits[i] >= visit_limit_)) {
      bank_.clock.uncount_sample();  // a refused sample changes nothing
      return reject_full_cell();
    }
    // Decided before the sum, which the cold path does itself: the armed path is the sum and its
    // test alone (x86-64: 2 instructions fewer than deciding after it).
    if (BDD_UNLIKELY(bank_.clock.before_armed())) return end_warm_up(i, r, k);
    add_to_cell(bank_, i, r, k);
    return test_cell(bank_, i);
  }
  // ---- the latch's schedule (defined in detail/deviation_core_warm_up_end.hpp) -------------------------
  // Clears a bank's sums, counts, t_c and alarm; keeps its threshold table and the tables here.
  void restart(bank_type& b) noexcept;
  // The t_c of the latch's first test: max(min_samples, 1).
  std::uint64_t first_test_at() const noexcept;
  // The first t_c of the warm-up's end, the last cells + 1 samples up to `at` = first_test_at().
  std::uint64_t scan_from(std::uint64_t at) const noexcept;
  // Sets the t_c of a bank whose cells and alarm are in place (a restart, a restored snapshot).
  void resume(bank_type& b, std::uint64_t t_c) noexcept;
  // D/T of cell i of bank b (detail/deviation_core_observers.hpp).
  Value mean_in(const bank_type& b, std::size_t i) const noexcept;
  // D of cell i. Floating cells store D; fixed-point cells store, by default, the sum of the returns
  // and D is formed here, exactly (numeric.hpp and BDD_FIXED_SUMS_RETURNS in layout.h say why).
  accumulator_type deviation(const bank_type& b, std::size_t i) const noexcept {
    return traits::deviation(b.sums[i], b.visits[i], q_entry(i));
  }
  // Algorithm 1 at the bank's t_c (defined in detail/deviation_core_check.hpp). Out of line: a front end's
  // check() is its caller, and inlined there its frame and code would be each front end's and each
  // table size's to choose (the inliner weighs the loop's constant trip count).
  [[gnu::noinline]] verdict<Value> check_bank(const bank_type& b) const noexcept;

  // ---- configuration and storage (defined in detail/deviation_core_configuration.hpp) ------------------
  // Records the outcome of a configure call (configuration() reads it).
  status record(status s) noexcept;
  // The validation and writing every configure path shares, Q-hat as entry(k, j) row-major (an
  // array's rows, or a run-time shape's pointer); `accept` is the policy check beyond its own
  // configure() (detail::any_threshold), `lent` the caller's tables a detector that borrows them keeps.
  using any_threshold = detail::any_threshold;
  template <typename Entry, typename Discounted, typename Accept = any_threshold>
  status configure_in_tables(Entry q_hat, Discounted discounted_value, Value xi, std::uint64_t min_samples,
                             const threshold_options& options, Accept accept = {}, lent_tables lent = {}) noexcept;
  void finish_configuration(Value xi, std::uint64_t min_samples, const Threshold& threshold) noexcept;
  void unconfigure() noexcept;
  template <typename... Tables>
  status unreadable(const Tables&... tables) const noexcept;
  template <typename Q, typename V>
  static lent_tables borrowable(const Q& q_hat, const V& discounted_value) noexcept;
  static constexpr void lay_out(detail::storage_layout& layout, std::size_t n_states, std::size_t n_actions,
                                table_storage tables, deviation_core* d, bank_type* bank) noexcept;
  static constexpr void lay_out_bank(detail::storage_layout& layout, std::size_t n, bank_type* bank) noexcept;
  entry_type* writable_q_hat() noexcept;
  entry_type* writable_discounted_value() noexcept;
  void read_in_place(const lent_tables& lent) noexcept;
  bool has_tables() const noexcept;

  // The tables' entries as Value (a run-time shape's hold the raw representation).
  Value q_entry(std::size_t i) const noexcept { return entry_traits::value(q_hat_[i]); }
  Value discounted_entry(std::size_t k) const noexcept { return entry_traits::value(discounted_value_[k]); }
  static constexpr entry_type as_entry(Value v) noexcept { return entry_traits::entry(v); }
  static constexpr bool usable_threshold(Value xi) noexcept {
    return traits::accepts(xi) && !(xi < traits::zero()) && !(traits::largest_threshold() < xi);
  }
  bool kept(const bank_type& b, std::size_t i) const noexcept {
    return Threshold::kept(b.visits[i], b.samples(), prune_factor());
  }
  // |sum / visits| > |D_j / T_j|, exactly (detail/deviation_core_check.hpp).
  bool larger_mean(const bank_type& b, const accumulator_type& sum, count_type visits, std::size_t j,
                   const accumulator_type& cached_d_j) const noexcept;

  // The O(1) latch: only the cell just updated can have newly crossed the bound. Returns
  // status::ok from the end of every path, so that the cold alarm call is a tail call.
  status test_cell(bank_type& b, std::size_t i) noexcept {
    if (kept(b, i) && b.threshold.exceeds(deviation(b, i), b.visits[i], bound_)) return raise_alarm(b, i);
    return status::ok;
  }
  // The same test for the epoch detector's banks, which raise the epoch's alarm too. (test_cell does
  // not call it: written as a bool there, GCC adds an instruction to the armed path on the M4F.)
  bool crosses(const bank_type& b, std::size_t i) const noexcept {
    return kept_when_updated(b, i) && b.threshold.exceeds(deviation(b, i), b.visits[i], bound_);
  }
  // kept() of the cell a sample has just been added to (T >= 1): a threshold that never prunes keeps
  // every visited cell, so an epoch bank's test does not test T > 0 again. (Sequential mode's own
  // test_cell keeps the test: without it GCC lays the M4F's and RV32's sample path out worse, 0.8
  // instructions a sample more, for 2 fewer on the M0+.)
  bool kept_when_updated(const bank_type& b, std::size_t i) const noexcept {
    if constexpr (!Threshold::prunes) return true;
    return kept(b, i);
  }
  BDD_COLD status raise_alarm(bank_type& b, std::size_t i) noexcept {
    b.alarm.raised = true;
    b.alarm.sample = b.samples();
    latch_crossing(b.alarm, b, {deviation(b, i), static_cast<std::uint32_t>(i), b.visits[i]});
    b.clock.set(b.samples(), never, never, visit_limit_);
    return status::ok;
  }
  // The record from the crossing cell's D and T: its sign and threshold now, the rest (a division)
  // when the record is read (latched_alarm).
  template <typename Record>
  void latch_crossing(detail::latched_alarm<Record, accumulator_type>& a, const bank_type& b,
                      const candidate& c) const noexcept {
    a.sign = traits::sign(c.deviation);
    a.threshold = b.threshold.threshold(c.visits, bound_);
    a.crossing.copy_from(c);
  }
  // ---- the record read (defined in detail/deviation_core_alarm_record.hpp) ----------------------------
  template <typename Record>
  Record completed(const detail::latched_alarm<Record, accumulator_type>& latched) const noexcept;
  template <typename Record>
  void name_cell(Record& a, const candidate& c) const noexcept;
  alarm_record<Value> recorded_alarm(const bank_type& b) const noexcept;

  // ---- the warm-up's end (defined in detail/deviation_core_warm_up_end.hpp) ---------------------------
  // A sample counted from scan_from to latch_from, or one while an alarm raised at latch_from has
  // its record completed: it adds the sample to cell i itself (one call, not two, from the sample
  // path). At most two cell evaluations or two comparisons with the record's leader a call; no loop.
  BDD_COLD status end_warm_up(std::size_t i, Value r, std::size_t k) noexcept;
  bool completing() const noexcept;
  bool flagged(std::size_t i) const noexcept;
  // Inlined into the warm-up's end: the two evaluations of its costliest calls are then straight
  // code (out of line, their calls cost 10 to 20 instructions more on each core: docs/cost.md's
  // per-call tables).
  [[gnu::always_inline]] void set_flag(std::size_t i, bool breaching) noexcept;
  [[gnu::always_inline]] void evaluate(std::size_t i) noexcept;
  static void nominate(candidate& leader, const candidate& c) noexcept;
  candidate cell_now(std::size_t i) const noexcept;
  void nominate_and_clear(std::size_t i) noexcept;
  void clear_warm_up_end() noexcept;
  std::size_t bit_word_count() const noexcept { return (cell_count() + 31) / 32; }
  void rebuild_warm_up_end(std::uint64_t t_c) noexcept;
  // Out of line, it reads visit_limit_ again itself: the sample path then needs the limit only for
  // its comparison, which takes it straight from memory (x86-64: one instruction fewer).
  BDD_COLD status reject_full_cell() noexcept {
    return reject(visit_limit_ == 0 ? status::not_configured : status::count_saturated);
  }
  BDD_COLD status reject(status reason) noexcept {
    std::uint32_t& n = rejections_[static_cast<std::size_t>(reason)];
    if (n != std::numeric_limits<std::uint32_t>::max()) ++n;
    return reason;
  }

  // Hot data first: on ARMv6-M a load reaches only 124 bytes past its base register without help.
  count_type visit_limit_ = 0;  // max_visits once configured, 0 before: one comparison refuses both
  // The warm-up's end keeps a cell iff T > this: Threshold::kept at t_c = first_test_at() as one
  // comparison (set with min_samples by finish_configuration; it fills the padding before the bank).
  count_type warm_up_kept_above_ = 0;
  bank_type bank_{};
  // The references (Q-hat) and the offsets (gamma * V-hat); a run-time shape's are read-only: they
  // may be the caller's. (Named after the tabular front end's tables, which the snapshot codec writes.)
  detail::table<cells, entry_type, true> q_hat_{};
  detail::table<Rows, entry_type, true> discounted_value_{};
  Value bound_{};
  std::uint64_t min_samples_ = 0;
  std::uint32_t rejections_[refusal_counters]{};
  status refusal_ = status::ok;  // why the last configure of an unconfigured detector was refused
  warm_up_end end_{};
};

}  // namespace detail
BDD_NAMESPACE_END

#endif  // BDD_DETAIL_DEVIATION_CORE_CLASS_HPP
