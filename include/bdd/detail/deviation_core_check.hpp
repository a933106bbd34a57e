// SPDX-License-Identifier: MIT
// bdd/detail/deviation_core_check.hpp -- Algorithm 1 at the current t_c (deviation_core_class.hpp declares it): one
// pass over the cells, pruning those with T <= t_c / (2*cells), the largest |D/T| of the
// rest against the threshold. No division decides anything: cells are ordered by exact cross
// products, and one division reports the winning cell's mean. Not on the per-sample path.
#ifndef BDD_DETAIL_DEVIATION_CORE_CHECK_HPP
#define BDD_DETAIL_DEVIATION_CORE_CHECK_HPP

#include <cstddef>

#include "bdd/config.hpp"
#include "bdd/detail/deviation_core_class.hpp"
#include "bdd/verdict.hpp"

BDD_NAMESPACE_BEGIN

// (Not `inline`: it is declared noinline; a template's definition needs no `inline`.)
template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
verdict<Value> detail::deviation_core<Rows, Cols, Value, Threshold>::check_bank(const bank_type& b) const noexcept {
  verdict<Value> v;
  v.samples = b.samples();
  v.bound = bound_;
  if (BDD_UNLIKELY(visit_limit_ == 0)) {  // fail closed: an unconfigured detector watches nothing
    v.breach = true;
    return v;
  }
  std::size_t best = no_cell, best_breach = no_cell;
  accumulator_type best_sum{}, best_breach_sum{};  // their D (see larger_mean)
  for (std::size_t i = 0; i < cell_count(); ++i) {
    const count_type visits = b.visits[i];
    if (!kept(b, i)) continue;
    ++v.cells_kept;
    const accumulator_type sum = deviation(b, i);
    if (best == no_cell || larger_mean(b, sum, visits, best, best_sum)) {
      best = i;
      best_sum = sum;
    }
    if (b.threshold.exceeds(sum, visits, bound_)) {
      v.breach = true;
      // With one threshold for every cell (paper mode) the largest mean is the largest breaching
      // one whenever any cell breaches; only per-cell thresholds need the second argmax.
      if constexpr (!Threshold::prunes) {
        if (best_breach == no_cell || larger_mean(b, sum, visits, best_breach, best_breach_sum)) {
          best_breach = i;
          best_breach_sum = sum;
        }
      }
    }
  }
  const std::size_t shown = best_breach != no_cell ? best_breach : best;
  if (shown != no_cell) {
    const accumulator_type sum = deviation(b, shown);
    v.statistic = traits::abs(traits::mean(sum, b.visits[shown]));
    v.sign = traits::sign(sum);
    v.x = shown / action_count();
    v.u = shown % action_count();
    v.threshold = b.threshold.threshold(b.visits[shown], bound_);
  }
  return v;
}

// |sum / visits| > |D_j / T_j|, exactly for fixed point (cross products, no division). D_j is the
// cached copy where forming it again would cost a multiply (fixed point); floating cells hold D
// already, and re-reading it beats keeping the copy live (the copy's stores are then dead).
template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
inline bool detail::deviation_core<Rows, Cols, Value, Threshold>::larger_mean(
    const bank_type& b, const accumulator_type& sum, count_type visits, std::size_t j,
    const accumulator_type& cached_d_j) const noexcept {
  if constexpr (traits::stores_deviation) {
    return traits::abs_mean_greater(sum, visits, b.sums[j], b.visits[j]);
  } else {
    return traits::abs_mean_greater(sum, visits, cached_d_j, b.visits[j]);
  }
}

BDD_NAMESPACE_END

#endif  // BDD_DETAIL_DEVIATION_CORE_CHECK_HPP
