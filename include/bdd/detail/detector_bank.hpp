// SPDX-License-Identifier: MIT
// bdd/detail/detector_bank.hpp -- the state of a detector that changes with the samples: per-cell sums and
// counts, t_c (its clock), the latched alarm.
#ifndef BDD_DETAIL_DETECTOR_BANK_HPP
#define BDD_DETAIL_DETECTOR_BANK_HPP

#include <cstddef>
#include <cstdint>

#include "bdd/config.hpp"
#include "bdd/detail/sample_clock.hpp"
#include "bdd/extents.hpp"
#include "bdd/numeric.hpp"
#include "bdd/verdict.hpp"

BDD_NAMESPACE_BEGIN
namespace detail {

/// A cell, its D and its T: the crossing an alarm is recorded from, and check()'s candidates.
template <typename Accumulator>
struct cell_evidence {
  Accumulator deviation{};
  std::uint32_t cell = 0;
  std::uint32_t visits = 0;  // 0: no cell (a crossing cell has been visited)

  // `a.copy_from(b)` in place of `a = b` where it matters: GCC makes a 16-byte aggregate copy on
  // ARMv6-M a memcpy call, which a firmware's C library may run a byte at a time -- on the calls that
  // raise an alarm or complete its record, the largest ones a monitor makes.
  constexpr void copy_from(const cell_evidence& other) noexcept {
    deviation = other.deviation;
    cell = other.cell;
    visits = other.visits;
  }
};

/// The warm-up's end (detail/deviation_core_warm_up_end.hpp): a bit per cell (breaching at latch_from as
/// last evaluated; BitWords of them, or a pointer into a run-time shape's storage), how many are set,
/// the cursor, and the record being completed -- while the alarm is raised and some bit is still
/// set. All zero when idle (a static detector lands in .bss).
template <std::size_t BitWords, typename Accumulator>
struct warm_up_end_state {
  table<BitWords, std::uint32_t> bits{};
  std::uint32_t breaching = 0;
  std::uint32_t cursor = 0;
  cell_evidence<Accumulator> leader{};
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
struct detector_bank {
  /// Whether a sample below the trigger skips its cell's cap test (paper mode; sample_clock and
  /// BDD_FOLD_CAP_INTO_T_C in layout.h).
  static constexpr bool cap_folded = Threshold::prunes && BDD_FOLD_CAP_INTO_T_C != 0;
  using clock_type = sample_clock<cap_folded>;
  static constexpr std::uint64_t never = clock_type::never;

  /// t_c, the accepted transitions so far.
  constexpr std::uint64_t samples() const noexcept { return clock.samples(); }

  // t_c and when a sample next needs more than its sum (sample_clock states the invariant).
  clock_type clock{};
  // Sums and counts in two arrays, not an array of {sum, count}: no padding (12 bytes a cell, not 16,
  // for fixed point) and on x86-64 both are addressed by the index itself, without a multiply.
  table<Cells, typename numeric_traits<Value>::accumulator> sums{};
  table<Cells, std::uint32_t> visits{};
  latched_alarm<alarm_record<Value>, typename numeric_traits<Value>::accumulator> alarm{};
  Threshold threshold{};
};

}  // namespace detail
BDD_NAMESPACE_END

#endif  // BDD_DETAIL_DETECTOR_BANK_HPP
