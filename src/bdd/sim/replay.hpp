// SPDX-License-Identifier: MIT
// bdd/sim/replay.hpp -- the detector over a logged trajectory, for a Q-table read from a file.
//
// The detector takes the Q-table's shape at run time (shaped_monitor.hpp): 1 to 65,536 states and
// 1 to 256 actions.
#ifndef BDD_SIM_REPLAY_HPP
#define BDD_SIM_REPLAY_HPP

#include <cstdint>
#include <string>
#include <vector>

#include "bdd/sim/experiment.hpp"
#include "bdd/sim/io.hpp"

namespace bdd::sim {

/// One cell as the detector reports it: check()'s verdict now, or the latched alarm's record.
struct cell_report {
  bool raised = false;        ///< a breach now; the alarm latched
  std::uint64_t samples = 0;  ///< t_c now; the t_c it latched at
  std::size_t x = 0, u = 0;
  int sign = 0;
  double statistic = 0;  ///< |D/T| of the cell (now; when it latched)
  double threshold = 0;  ///< the cell's threshold (now; the one it crossed)
};

struct replay_result {
  cell_report verdict;  ///< check() after the records
  std::size_t cells_kept = 0;
  double bound = 0;
  std::vector<std::pair<std::string, std::uint32_t>> rejected;  ///< reason, count (non-zero only)
  cell_report alarm;                                            ///< the latched alarm
  std::vector<std::uint8_t> snapshot;                           ///< the detector's snapshot after the records
};

/// The test to replay with: Algorithm 1 (paper) or the anytime-valid sequential threshold.
struct replay_mode {
  bool sequential = false;
  double alpha = 0.05, sigma = 1.0, rho_samples = 64.0;
  /// A snapshot (bdd/snapshot.hpp) to restore before the records, e.g. one a device saved: the
  /// replay continues its stream. Empty: start afresh.
  std::vector<std::uint8_t> resume_from;
};

bool replay_shape_supported(std::size_t states, std::size_t actions);
std::string replay_supported_shapes();

/// Runs bdd::detector<S, A, arith> configured from_double(q, gamma, epsilon_bar, min_samples) over
/// the records (after restoring mode.resume_from, if given). Returns false (with a message) only if
/// the shape is unsupported, the detector refuses its configuration or the snapshot.
bool replay(const q_table& q, const std::vector<transition_record>& records, double gamma, double epsilon_bar,
            arithmetic arith, std::uint64_t min_samples, replay_result& out, std::string& error,
            const replay_mode& mode = {});

std::string format_replay(const replay_result& r);

}  // namespace bdd::sim

#endif  // BDD_SIM_REPLAY_HPP
