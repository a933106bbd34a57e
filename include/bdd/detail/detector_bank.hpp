// SPDX-License-Identifier: MIT
// bdd/detail/detector_bank.hpp -- the state of a detector that changes with the samples: per-cell sums and
// counts, t_c with the events that take a sample off the accumulation path, the latched alarm.
#ifndef BDD_DETAIL_DETECTOR_BANK_HPP
#define BDD_DETAIL_DETECTOR_BANK_HPP

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "bdd/config.hpp"
#include "bdd/extents.hpp"
#include "bdd/numeric.hpp"
#include "bdd/verdict.hpp"

BDD_NAMESPACE_BEGIN
namespace detail {

// How far past the trigger the latch starts (detector_bank): stored where the trigger can come from
// the cells' cap; otherwise always 0, the trigger moving to each sample that needs the slow path.
template <bool CapFolded>
struct latch_offset {
  std::int64_t latch_after = 0;
};
template <>
struct latch_offset<false> {
  static constexpr std::int64_t latch_after = 0;
};

/// A cell, its D and its T: the crossing an alarm is recorded from, and check()'s candidates.
template <typename Accumulator>
struct cell_evidence {
  Accumulator deviation{};
  std::uint32_t cell = 0;
  std::uint32_t visits = 0;  // 0: no cell (a crossing cell has been visited)
};

/// A latched alarm: the record (a bank's, or the epoch detector's), and the crossing it was raised
/// on while the record's mean and cell are not yet written. The update that raises the alarm writes
/// the record's sign and threshold (no division); alarm() and snapshots form the mean, a division,
/// and the cell's (x, u) from the crossing -- so that the call that raises the alarm costs about
/// what any call costs. Reset as one: clearing the record clears the crossing.
template <typename Record, typename Accumulator>
struct latched_alarm : Record {
  cell_evidence<Accumulator> crossing{};  // visits 0: nothing pending (x, u, statistic written)
};

/// The state that changes with the samples -- per-cell sums and counts, t_c, the latch, and the
/// threshold table (which the epoch detector rebuilds per window). A detector holds one bank next
/// to its tables (Q-hat, gamma * V-hat, xi); the epoch detector runs a second bank on the same tables.
template <std::size_t Cells, typename Value, typename Threshold>
struct detector_bank : latch_offset<Threshold::prunes && BDD_FOLD_CAP_INTO_T_C != 0> {
  /// A t_c the latch can never reach: t_c <= cells * max_visits < 2^63 (the detector asserts it, or
  /// for a run-time shape max_dynamic_cells keeps it).
  static constexpr std::uint64_t never = std::uint64_t{1} << 63;
  /// Whether a sample below the trigger skips its cell's cap test (paper mode; see below and
  /// BDD_FOLD_CAP_INTO_T_C in config.hpp).
  static constexpr bool cap_folded = Threshold::prunes && BDD_FOLD_CAP_INTO_T_C != 0;
  using latch_offset<cap_folded>::latch_after;

  /// t_c, the accepted transitions so far.
  constexpr std::uint64_t samples() const noexcept { return static_cast<std::uint64_t>(past_trigger) + trigger; }
  /// Counts one more sample; true once t_c >= trigger.
  constexpr bool count_sample() noexcept { return ++past_trigger >= 0; }
  /// Takes back the count of a sample refused after it was counted.
  constexpr void uncount_sample() noexcept { --past_trigger; }
  /// Whether a sample counted past the trigger goes to the warm-up's end (t_c <= latch_from, or an
  /// alarm's record still being completed) rather than to the armed latch's test.
  constexpr bool before_armed() const noexcept { return past_trigger <= latch_after; }
  /// Sets t_c, the t_c from which samples leave the accumulation path for the warm-up's end
  /// (1 <= scan_from <= latch_from), the t_c at which the latch first tests (latch_from <= never:
  /// never, it does not) and the cells' cap (0: not configured).
  constexpr void set_samples(std::uint64_t t_c, std::uint64_t scan_from, std::uint64_t latch_from,
                             std::uint32_t cap) noexcept {
    if constexpr (cap_folded) {
      // A cell holds at most t_c visits: while t_c (this sample counted) is below the cap, none is
      // full. Unconfigured (cap 0), the first sample already takes the full path, which refuses it.
      const std::uint32_t first_full = cap > 0 ? cap : 1;
      trigger = scan_from < first_full ? static_cast<std::uint32_t>(scan_from) : first_full;
      this->latch_after = static_cast<std::int64_t>(latch_from - trigger);  // < 2^63: trigger >= 1
    } else {
      // The trigger is the next t_c that needs more than the armed test (before_armed: t_c ==
      // trigger): the next sample while the warm-up's end lasts, else latch_from itself.
      (void)cap;
      const std::uint64_t next = t_c + 1 > scan_from ? t_c + 1 : scan_from;
      trigger = t_c < latch_from ? next : latch_from;
    }
    // t_c - trigger as a signed number: both are at most 2^63, so it lies in [-2^63, 2^63).
    past_trigger =
        t_c >= trigger ? static_cast<std::int64_t>(t_c - trigger) : -static_cast<std::int64_t>(trigger - t_c - 1) - 1;
  }
  /// set_samples(t_c, scan_from, latch_from, cap) again, for a sample of the warm-up's end or of its
  /// alarm's completion (scan_from <= t_c < latch_from) after set_samples gave those three: the next
  /// sample comes to the warm-up's end too. Folded, nothing changes (the trigger is min(scan_from, cap) <= t_c
  /// throughout); unfolded, the trigger moves to the next sample.
  constexpr void keep_scanning(std::uint64_t t_c) noexcept {
    if constexpr (!cap_folded) {
      trigger = t_c + 1;
      past_trigger = -1;
    }
  }

  // t_c is stored as t_c - trigger, signed. In paper mode trigger = min(scan_from, cap): below it a
  // sample needs neither the latch nor its cell's cap test (a cell holds at most t_c visits), so
  // one 64-bit increment and its sign test do t_c, the cap and the latch's "time to test?" together
  // (x86-64: add $1, mem; jns) and the count's increment is a plain one. From the trigger on -- the
  // warm-up's last cells + 1 samples, the latch armed, or t_c at the cap (2^30 or more samples) -- a
  // sample takes the full path: the cap, then up to latch_from = trigger + latch_after the warm-up's
  // end (detector::end_warm_up), after it the sum and the latch's test. Sequential mode tests
  // the latch from its first sample, with nothing to skip, and ARMv6-M does not fold the cap
  // (BDD_FOLD_CAP_INTO_T_C): there trigger = scan_from, and every sample tests its cell's cap.
  // Unconfigured, every member is zero (a static detector lands in .bss): t_c = 0 and the trigger 0,
  // so that folded, the first sample takes the full path, whose cap test refuses it (the visit limit
  // is 0); unfolded, the cap test refuses it first.
  std::int64_t past_trigger = 0;
  // Sums and counts in two arrays, not an array of {sum, count}: no padding (12 bytes a cell, not 16,
  // for fixed point) and on x86-64 both are addressed by the index itself, without a multiply.
  table<Cells, typename numeric_traits<Value>::accumulator> sums{};
  table<Cells, std::uint32_t> visits{};
  // After the counts: with an odd number of cells the 32-bit one (at most the cap) fills their padding.
  std::conditional_t<cap_folded, std::uint32_t, std::uint64_t> trigger = 0;
  latched_alarm<alarm_record<Value>, typename numeric_traits<Value>::accumulator> alarm{};
  Threshold threshold{};
};

}  // namespace detail
BDD_NAMESPACE_END

#endif  // BDD_DETAIL_DETECTOR_BANK_HPP
