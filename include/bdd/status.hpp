// SPDX-License-Identifier: MIT
// bdd/status.hpp -- what an operation of the library reports.
//
// Every call that can refuse its input returns a bdd::status; a refused call changes no table or
// counter of the object it was called on (only that object's count of refusals by reason).
#ifndef BDD_STATUS_HPP
#define BDD_STATUS_HPP

#include <cstdint>

#include "bdd/config.hpp"

BDD_NAMESPACE_BEGIN

// [[nodiscard]]: every function returning a status warns when its caller drops it (an error under
// -Werror): a refused configuration or sample ignored looks like a monitor that works. A caller
// that means to drop one says so with (void).
// (clang-format 14 reads "[[nodiscard]] name : type {" as a bit-field and breaks the body apart)
// clang-format off
enum class [[nodiscard]] status : std::uint8_t {
  ok = 0,
  // Per-sample input (detector::update, sample_distribution::observe), in the order they are tested:
  bad_state,            ///< x is not below States
  bad_action,           ///< u is not below Actions
  bad_next_state,       ///< x_next is not below States
  reward_not_finite,    ///< NaN or infinity (for fixed point: the NaN marker, raw minimum)
  reward_out_of_range,  ///< finite, but outside what the arithmetic type accepts (see numeric.hpp)
  count_saturated,      ///< the cell's visit counter is at its limit; the sample is not counted
  not_configured,       ///< the object was default-constructed or its configuration was refused
  // Configuration (detector::configure):
  bad_gamma,              ///< the discount is not in [0, 1] or not representable
  bad_epsilon_bar,        ///< the error over-estimate is negative, non-finite, or its bound overflows
  bad_q_table,            ///< an entry of Q-hat (or gamma * V-hat) is non-finite or out of range
  bad_threshold_options,  ///< the threshold policy's options are invalid (e.g. alpha not in (0, 1)),
                          ///< or give thresholds with which no cell could ever alarm
  bad_min_samples,        ///< the latch's warm-up is longer than any stream the table can count
  bad_epoch_length,       ///< the epoch detector's window W is 0 or longer than max_visits / 2
  // Calibration (bdd::calibrate):
  too_few_samples,  ///< a cell of the clean run has fewer samples than calibration needs
  // The same reasons under the names a deviation stream gives them (bdd::deviation_detector): one
  // value each, counted, saved and printed (to_string) as the tabular name it shares.
  bad_cell = bad_action,                        ///< the cell is not below Cells
  deviation_not_finite = reward_not_finite,     ///< d is NaN or infinite (fixed: the NaN marker)
  deviation_out_of_range = reward_out_of_range, ///< d is finite but outside what Value accepts
  bad_bound = bad_epsilon_bar,                  ///< xi is negative, non-finite, or above largest_threshold()
  bad_reference = bad_q_table,                  ///< a reference mean is non-finite or out of range
};
// clang-format on

/// Number of enumerators.
inline constexpr std::uint8_t status_count = 15;
/// The refusal counters an object keeps (rejections()), indexed by status: one for each of the first
/// 13 statuses, ok .. bad_min_samples -- the number a snapshot holds (snapshot_format.hpp). Only the
/// reasons update() and observe() give are ever counted; a status added later refuses a
/// configuration, which is never counted, and leaves the counters and the snapshot's bytes as they are.
inline constexpr std::uint8_t refusal_counters = static_cast<std::uint8_t>(status::bad_min_samples) + 1;
static_assert(refusal_counters == 13, "a snapshot holds 13 refusal counters (snapshot_format.hpp)");

/// A stable, lower-case name for logs and key=value output.
constexpr const char* to_string(status s) noexcept {
  switch (s) {
    case status::ok:
      return "ok";
    case status::bad_state:
      return "bad_state";
    case status::bad_action:
      return "bad_action";
    case status::bad_next_state:
      return "bad_next_state";
    case status::reward_not_finite:
      return "reward_not_finite";
    case status::reward_out_of_range:
      return "reward_out_of_range";
    case status::count_saturated:
      return "count_saturated";
    case status::not_configured:
      return "not_configured";
    case status::bad_gamma:
      return "bad_gamma";
    case status::bad_epsilon_bar:
      return "bad_epsilon_bar";
    case status::bad_q_table:
      return "bad_q_table";
    case status::bad_threshold_options:
      return "bad_threshold_options";
    case status::bad_min_samples:
      return "bad_min_samples";
    case status::bad_epoch_length:
      return "bad_epoch_length";
    case status::too_few_samples:
      return "too_few_samples";
  }
  return "unknown";
}

BDD_NAMESPACE_END

#endif  // BDD_STATUS_HPP
