// SPDX-License-Identifier: MIT
// bdd/sim/detection_mode.hpp -- which of the library's detectors a run uses, in which arithmetic.
#ifndef BDD_SIM_DETECTION_MODE_HPP
#define BDD_SIM_DETECTION_MODE_HPP

#include <string>

namespace bdd::sim {

/// paper: Algorithm 1 with its latch (bdd::detector with paper_threshold), checked once at t_c.
/// sequential: the anytime-valid test checked after every sample (sequential_threshold; an alarm at
/// any t <= t_c counts). epoch: two staggered sequential banks of 2W samples (bdd::epoch_detector).
enum class detection_mode { paper, sequential, epoch };
const char* to_string(detection_mode m);
bool parse_mode(const std::string& text, detection_mode& out);

/// The detector's Value: double, float or bdd::q16_16.
enum class arithmetic { f64, f32, q16_16 };
const char* to_string(arithmetic a);
bool parse_arithmetic(const std::string& text, arithmetic& out);

}  // namespace bdd::sim

#endif  // BDD_SIM_DETECTION_MODE_HPP
