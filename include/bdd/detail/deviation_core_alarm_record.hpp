// SPDX-License-Identifier: MIT
// bdd/detail/deviation_core_alarm_record.hpp -- reading the latched alarm (deviation_core_class.hpp declares it): the
// call that raises an alarm keeps the crossing cell's D, index and T and its threshold, no division
// (deviation_core::latch_crossing); alarm(), snapshots and the epoch detector's alarm() form the record's
// mean and (x, u) here from that crossing. For the detector's own bank while the record of an alarm
// raised at the warm-up's end is still being compared (detail/deviation_core_warm_up_end.hpp), the
// comparison is finished here first.
#ifndef BDD_DETAIL_DEVIATION_CORE_ALARM_RECORD_HPP
#define BDD_DETAIL_DEVIATION_CORE_ALARM_RECORD_HPP

#include <cstddef>
#include <cstdint>

#include "bdd/config.hpp"
#include "bdd/detail/deviation_core_class.hpp"
#include "bdd/verdict.hpp"

BDD_NAMESPACE_BEGIN

// The record with every field written (the mean and the cell formed from a pending crossing).
template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
template <typename Record>
inline Record detail::deviation_core<Rows, Cols, Value, Threshold>::completed(
    const detail::latched_alarm<Record, accumulator_type>& latched) const noexcept {
  Record a = latched;
  if (latched.crossing.visits != 0) name_cell(a, latched.crossing);
  return a;
}

// The fields that name the cell and its mean, from its D and T when it crossed.
template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
template <typename Record>
inline void detail::deviation_core<Rows, Cols, Value, Threshold>::name_cell(Record& a,
                                                                            const candidate& c) const noexcept {
  a.x = c.cell / action_count();
  a.u = c.cell % action_count();
  a.statistic = traits::abs(traits::mean(c.deviation, c.visits));
}

// The bank's record, every field written; for the detector's own bank while it is being completed,
// completed here (one pass over the bits).
template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
inline alarm_record<Value> detail::deviation_core<Rows, Cols, Value, Threshold>::recorded_alarm(
    const bank_type& b) const noexcept {
  if (&b != &bank_ || !completing()) return completed(b.alarm);
  candidate leader = end_.leader;
  for (std::size_t i = 0; i < cell_count(); ++i) {
    if (flagged(i)) nominate(leader, cell_now(i));
  }
  auto a = b.alarm;
  latch_crossing(a, b, leader);
  return completed(a);
}

BDD_NAMESPACE_END

#endif  // BDD_DETAIL_DEVIATION_CORE_ALARM_RECORD_HPP
