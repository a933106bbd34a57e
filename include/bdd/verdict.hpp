// SPDX-License-Identifier: MIT
// bdd/verdict.hpp -- what a detector reports: check()'s verdict at one instant, and the latched
// alarm's record of the instant it first fired.
#ifndef BDD_VERDICT_HPP
#define BDD_VERDICT_HPP

#include <cstddef>
#include <cstdint>

#include "bdd/config.hpp"

BDD_NAMESPACE_BEGIN

/// The index reported when there is no cell to report (nothing kept, no alarm raised).
inline constexpr std::size_t no_cell = static_cast<std::size_t>(-1);

/// The result of Algorithm 1 (or the sequential test) at one instant.
template <typename Value>
struct verdict {
  bool breach = false;  ///< some kept cell is over its threshold (decided without division)
  /// |D/T| of the reported cell, rounded to Value (0 if none kept). The reported cell is the
  /// breaching cell with the largest |D/T| or, without a breach, the kept cell with the largest |D/T|.
  Value statistic{};
  std::size_t x = no_cell;  ///< the reported cell (no_cell if none kept)
  std::size_t u = no_cell;
  int sign = 0;  ///< sign of that cell's mean D/T: +1, -1, or 0
  std::size_t cells_kept = 0;
  std::uint64_t samples = 0;  ///< t_c: accepted transitions so far
  Value bound{};              ///< xi = (1 + gamma) * epsilon_bar
  Value threshold{};          ///< the reported cell's threshold: xi (paper mode) or xi + r(T)
};

/// What the latched alarm recorded when it first fired. All zero until it is raised (so that a
/// detector in static storage is all zero bytes, in .bss): read the fields only when `raised`.
template <typename Value>
struct alarm_record {
  bool raised = false;
  std::uint64_t sample = 0;  ///< t_c at which it fired
  std::size_t x = 0;         ///< the cell that crossed
  std::size_t u = 0;
  int sign = 0;
  Value statistic{};  ///< |D/T| of the cell then, rounded
  Value threshold{};  ///< the threshold it crossed: xi, or xi + r(T) in sequential mode
};

BDD_NAMESPACE_END

#endif  // BDD_VERDICT_HPP
