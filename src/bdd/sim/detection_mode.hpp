// SPDX-License-Identifier: MIT
// bdd/sim/detection_mode.hpp -- which of the library's detectors a run uses.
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

}  // namespace bdd::sim

#endif  // BDD_SIM_DETECTION_MODE_HPP
