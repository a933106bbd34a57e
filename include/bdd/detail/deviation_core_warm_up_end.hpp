// SPDX-License-Identifier: MIT
// bdd/detail/deviation_core_warm_up_end.hpp -- the warm-up's end (deviation_core_class.hpp declares it): the latch's
// first test, at t_c = latch_from = max(min_samples, 1), must decide for every cell, not only the
// updated one (deviation_core::breached() says why the test of the updated cell suffices after it).
//
// That decision is spread over the last cells + 1 samples up to latch_from, so that no call scans
// the table: each of them evaluates "kept at t_c = latch_from and over its threshold" for the cell
// it updates and for one more cell (a cursor), and keeps a bit per cell and their count. A cell's
// bit is then its verdict at latch_from as of its last evaluation, and at t_c = latch_from every
// cell has been evaluated since its last visit: by the cursor (which passes every cell within those
// samples), or at that visit, or -- a warm-up shorter than the table -- never visited at all
// (T = 0, pruned). So the count is non-zero exactly when check() would say breach, and the latch
// fires at that sample; conversely it fires only on a cell that is kept and over the bound at that
// very t_c. The record it reports is check()'s cell (the breaching cell of the largest |mean|, the
// lowest index among equals): the bits name every breaching cell, which the following samples
// compare one a sample (within 2 * cells samples), each cell before it is next updated; alarm()
// completes the comparison itself if asked sooner.
//
// None of it is on the armed path: a sample comes here only while the bank's clock (sample_clock.hpp)
// says the warm-up's end or a record's completion is due.
#ifndef BDD_DETAIL_DEVIATION_CORE_WARM_UP_END_HPP
#define BDD_DETAIL_DEVIATION_CORE_WARM_UP_END_HPP

#include <cstddef>
#include <cstdint>

#include "bdd/config.hpp"
#include "bdd/detail/deviation_core_class.hpp"
#include "bdd/status.hpp"
#include "bdd/verdict.hpp"

BDD_NAMESPACE_BEGIN

// ---- the latch's schedule: when the warm-up's end begins and the latch first tests ------------------

// Clears a bank's sums, counts, t_c and alarm; keeps its threshold table and the tables here.
template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
inline void detail::deviation_core<Rows, Cols, Value, Threshold>::restart(bank_type& b) noexcept {
  for (std::size_t i = 0; i < cell_count(); ++i) {
    b.sums[i] = accumulator_type{};
    b.visits[i] = 0;
  }
  b.alarm = {};
  if (&b == &bank_) clear_warm_up_end();
  resume(b, 0);
}

// The t_c of the latch's first test: max(min_samples, 1).
template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
inline std::uint64_t detail::deviation_core<Rows, Cols, Value, Threshold>::first_test_at() const noexcept {
  return min_samples_ > 1 ? min_samples_ : 1;
}

// The first t_c of the warm-up's end: the last cells + 1 samples up to `at` = first_test_at() (from
// the first sample if the warm-up is shorter). The cursor's pass then ends a sample before the
// latch's first test, so that the call which may raise the alarm evaluates only its own cell.
template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
inline std::uint64_t detail::deviation_core<Rows, Cols, Value, Threshold>::scan_from(std::uint64_t at) const noexcept {
  return at > cell_count() ? at - cell_count() : 1;
}

// Sets the t_c of a bank whose cells and alarm are in place (a restart, a restored snapshot): the
// latch tests from max(min_samples, 1) on, unless it has fired or the detector is unconfigured; for
// the detector's own bank, the warm-up's end is rebuilt from the cells.
template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
inline void detail::deviation_core<Rows, Cols, Value, Threshold>::resume(bank_type& b, std::uint64_t t_c) noexcept {
  const std::uint64_t at = first_test_at();
  if (visit_limit_ == 0 || b.alarm.raised || at > never) {
    b.clock.set(t_c, never, never, visit_limit_);
  } else {
    b.clock.set(t_c, scan_from(at), at, visit_limit_);
  }
  if (&b == &bank_ && at > 1) rebuild_warm_up_end(t_c);  // (at 1 there is no warm-up to end)
}

// ---- the warm-up's end ---------------------------------------------------------------------------------

// A sample counted from scan_from to latch_from, or one while an alarm raised at latch_from has its
// record completed; its cell i is updated, `before` is its sum before. Per call: at most two cell
// evaluations (this cell's and the cursor's), or two comparisons with the record's leader; no loop.
// (Not `inline`: it is declared BDD_COLD, never inlined; a template's definition needs no `inline`.)
template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
status detail::deviation_core<Rows, Cols, Value, Threshold>::end_warm_up(std::size_t i, Value r,
                                                                         std::size_t x_next) noexcept {
  const accumulator_type before = bank_.sums[i];
  add_to_cell(bank_, i, r, x_next);
  if (completing()) {
    // One comparison a call: the updated cell's, if it is still to be compared (its D and T at
    // latch_from are those before this update), else the cursor's, which then moves on. Each call
    // clears a bit or moves the cursor, so the record is complete within 2 * cells calls.
    if (flagged(i)) {
      const count_type n = bank_.visits[i] - 1;
      nominate(end_.leader, {traits::deviation(before, n, q_entry(i)), static_cast<std::uint32_t>(i), n});
      set_flag(i, false);
    } else if (end_.cursor < cell_count()) {
      if (flagged(end_.cursor)) nominate_and_clear(end_.cursor);
      ++end_.cursor;
    }
    if (end_.breaching == 0) {  // every breaching cell compared: the record is complete
      latch_crossing(bank_.alarm, bank_, end_.leader);
      bank_.clock.set(bank_.samples(), never, never, visit_limit_);
    } else {
      bank_.clock.keep_scanning(bank_.samples());  // (the raising call gave scan_from t_c + 1, latch_from never)
    }
    return status::ok;
  }
  // A latched alarm whose record is complete: the latch is disarmed, and the sum is all a sample
  // does. A sample comes here so only past the cells' cap, where paper mode's folded clock sends
  // every sample to the full path (sample_clock.hpp); testing it would raise the alarm again and
  // overwrite the first alarm's record.
  if (bank_.alarm.raised) return status::ok;
  const std::uint64_t t_c = bank_.samples(), at = first_test_at();
  // No warm-up (or a bank of the epoch detector just restarted): the one sample so far is this
  // cell's, and testing it is the whole test.
  if (at == 1) return test_cell(bank_, i);
  if (t_c < scan_from(at)) return status::ok;  // here only for the cap's sake (t_c >= 2^30)
  evaluate(i);
  if (end_.cursor < cell_count()) evaluate(end_.cursor++);
  if (t_c < at) {
    bank_.clock.keep_scanning(t_c);
    return status::ok;
  }
  if (end_.breaching == 0) {  // clean at latch_from: armed from the next sample on
    bank_.clock.set(t_c, scan_from(at), at, visit_limit_);
    return status::ok;
  }
  bank_.alarm.raised = true;
  bank_.alarm.sample = t_c;
  end_.cursor = 0;
  end_.leader = candidate{};
  bank_.clock.set(t_c, t_c + 1, never, visit_limit_);  // every sample comes here until complete
  return status::ok;
}

// Whether the alarm raised at latch_from still has breaching cells to compare for its record.
template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
inline bool detail::deviation_core<Rows, Cols, Value, Threshold>::completing() const noexcept {
  return end_.breaching != 0 && bank_.alarm.raised;
}

template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
inline bool detail::deviation_core<Rows, Cols, Value, Threshold>::flagged(std::size_t i) const noexcept {
  return ((end_.bits[i / 32] >> (i % 32)) & 1u) != 0;
}

// Cell i's bit, and the count of set bits with it.
template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
inline void detail::deviation_core<Rows, Cols, Value, Threshold>::set_flag(std::size_t i, bool breaching) noexcept {
  if (breaching == flagged(i)) return;
  end_.bits[i / 32] ^= std::uint32_t{1} << (i % 32);
  if (breaching) {
    ++end_.breaching;
  } else {
    --end_.breaching;
  }
}

// Cell i's verdict at t_c = latch_from, from its D and T now.
template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
inline void detail::deviation_core<Rows, Cols, Value, Threshold>::evaluate(std::size_t i) noexcept {
  const count_type n = bank_.visits[i];
  set_flag(i, n > warm_up_kept_above_ && bank_.threshold.exceeds(deviation(bank_, i), n, bound_));
}

// check()'s order: the larger |D/T| wins, and among equal means the lower index.
template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
inline void detail::deviation_core<Rows, Cols, Value, Threshold>::nominate(candidate& leader,
                                                                           const candidate& c) noexcept {
  if (leader.visits != 0) {
    // One exact three-way comparison of the cross products decides both the mean and the tie.
    const int order = traits::compare_abs_means(c.deviation, c.visits, leader.deviation, leader.visits);
    if (order < 0 || (order == 0 && c.cell > leader.cell)) return;
  }
  leader.copy_from(c);
}

template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
inline auto detail::deviation_core<Rows, Cols, Value, Threshold>::cell_now(std::size_t i) const noexcept -> candidate {
  return {deviation(bank_, i), static_cast<std::uint32_t>(i), bank_.visits[i]};
}

template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
inline void detail::deviation_core<Rows, Cols, Value, Threshold>::nominate_and_clear(std::size_t i) noexcept {
  nominate(end_.leader, cell_now(i));
  set_flag(i, false);
}

// Every bit clear, nothing counted, no record begun (member by member for a run-time shape, whose
// bits are a pointer into its storage).
template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
inline void detail::deviation_core<Rows, Cols, Value, Threshold>::clear_warm_up_end() noexcept {
  if constexpr (dynamic) {
    for (std::size_t w = 0; w < bit_word_count(); ++w) end_.bits[w] = 0;
    end_.breaching = 0;
    end_.cursor = 0;
    end_.leader = candidate{};
  } else {
    end_ = warm_up_end{};
  }
}

// From the cells alone (a restart, a restored snapshot): every bit as the cursor would have left it.
template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
inline void detail::deviation_core<Rows, Cols, Value, Threshold>::rebuild_warm_up_end(std::uint64_t t_c) noexcept {
  clear_warm_up_end();
  const std::uint64_t at = first_test_at();
  if (bank_.alarm.raised || t_c < scan_from(at) || t_c >= at) return;
  for (std::size_t i = 0; i < cell_count(); ++i) evaluate(i);
  end_.cursor = static_cast<std::uint32_t>(cell_count());
}

BDD_NAMESPACE_END

#endif  // BDD_DETAIL_DEVIATION_CORE_WARM_UP_END_HPP
