// SPDX-License-Identifier: MIT
#include "bdd/sim/replay.hpp"

#include <cstdio>

#include "bdd/sim/replay_shapes.hpp"

namespace bdd::sim {

using namespace replay_detail;

bool replay_shape_supported(std::size_t states, std::size_t actions) {
  return find_paper_shape(states, actions) != nullptr;
}
std::string replay_supported_shapes() { return "States <= 16 with Actions <= 4, 64x8, 256x16"; }

bool replay(const q_table& q, const std::vector<transition_record>& records, double gamma, double epsilon_bar,
            arithmetic arith, std::uint64_t min_samples, replay_result& out, std::string& error,
            const replay_mode& mode) {
  const shape_fn fn =
      mode.sequential ? find_sequential_shape(q.states, q.actions) : find_paper_shape(q.states, q.actions);
  if (fn == nullptr) {
    error = "a " + std::to_string(q.states) + "x" + std::to_string(q.actions) +
            " Q-table is not a shape replay is built for (" + replay_supported_shapes() + ")";
    return false;
  }
  out = replay_result{};
  return fn({&q, &records, gamma, epsilon_bar, min_samples, mode}, arith, out, error);
}

std::string format_replay(const replay_result& r) {
  char buf[128];
  std::string o;
  o += std::string("breach=") + (r.breach ? "1" : "0") + "\n";
  std::snprintf(buf, sizeof buf, "max_abs_mean=%.9g\n", r.max_abs_mean);
  o += buf;
  if (r.cells_kept > 0) {
    o += "x=" + std::to_string(r.x) + "\nu=" + std::to_string(r.u) + "\n";
  } else {
    o += "x=none\nu=none\n";
  }
  o += "sign=" + std::to_string(r.sign) + "\ncells_kept=" + std::to_string(r.cells_kept) +
       "\nsamples=" + std::to_string(r.samples) + "\n";
  std::snprintf(buf, sizeof buf, "bound=%.9g\nthreshold=%.9g\n", r.bound, r.threshold);
  o += buf;
  std::uint64_t total = 0;
  for (const auto& [reason, n] : r.rejected) {
    o += "rejected_" + reason + "=" + std::to_string(n) + "\n";
    total += n;
  }
  o += "rejected=" + std::to_string(total) + "\n";
  o += std::string("alarm=") + (r.alarm ? "1" : "0") + "\n";
  if (r.alarm) {
    o += "alarm_sample=" + std::to_string(r.alarm_sample) + "\nalarm_x=" + std::to_string(r.alarm_x) +
         "\nalarm_u=" + std::to_string(r.alarm_u) + "\nalarm_sign=" + std::to_string(r.alarm_sign) + "\n";
    std::snprintf(buf, sizeof buf, "alarm_statistic=%.9g\nalarm_threshold=%.9g\n", r.alarm_statistic,
                  r.alarm_threshold);
    o += buf;
  }
  return o;
}

}  // namespace bdd::sim
