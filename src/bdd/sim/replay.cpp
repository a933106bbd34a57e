// SPDX-License-Identifier: MIT
#include "bdd/sim/replay.hpp"

#include <cstdio>

#include "bdd/sim/shaped_monitor.hpp"

namespace bdd::sim {
namespace {

template <typename Value>
bool run(const q_table& q, const std::vector<transition_record>& records, double gamma, double epsilon_bar,
         std::uint64_t min_samples, const replay_mode& mode, replay_result& out, std::string& error) {
  using traits = bdd::numeric_traits<Value>;
  const auto d = make_shaped_monitor<Value>(mode.sequential ? detection_mode::sequential : detection_mode::paper,
                                            q.states, q.actions);
  bdd::sequential_options options;
  options.alpha = mode.alpha;
  options.sigma = mode.sigma;
  options.rho_samples = mode.rho_samples;
  if (const auto s = d->configure(q.values.data(), gamma, epsilon_bar, min_samples, options); s != bdd::status::ok) {
    error = std::string("the detector refused its configuration: ") + bdd::to_string(s);
    return false;
  }
  if (!mode.resume_from.empty()) {
    const auto& b = mode.resume_from;
    if (const auto s = d->restore(b.data(), b.size()); s != bdd::snapshot_status::ok) {
      error = std::string("the detector refused the snapshot: ") + bdd::to_string(s) +
              (s == bdd::snapshot_status::other_configuration
                   ? " (it was taken under another Q-hat, gamma, epsilon_bar, min_samples or options)"
                   : "");
      return false;
    }
  }
  // A refused record (a NaN reward, say) is counted by reason and reported from the counts: not fatal.
  for (const auto& t : records) (void)d->update(t.x, t.u, traits::from_double(t.r), t.x_next);
  out.snapshot = d->save();
  const auto v = d->check();
  out.verdict = {v.breach, v.samples, v.x, v.u, v.sign, traits::to_double(v.statistic), traits::to_double(v.threshold)};
  out.cells_kept = v.cells_kept;
  out.bound = traits::to_double(v.bound);
  for (std::uint8_t s = 1; s < bdd::status_count; ++s) {
    const auto n = d->rejections(static_cast<bdd::status>(s));
    if (n != 0) out.rejected.emplace_back(bdd::to_string(static_cast<bdd::status>(s)), n);
  }
  const auto a = d->alarm();
  out.alarm = {a.raised, a.sample, a.x, a.u, a.sign, traits::to_double(a.statistic), traits::to_double(a.threshold)};
  return true;
}

}  // namespace

bool replay_shape_supported(std::size_t states, std::size_t actions) {
  return states <= max_q_table_states && shape_supported(states, actions);
}
std::string replay_supported_shapes() {
  return "1 to " + std::to_string(max_q_table_states) + " states, 1 to " + std::to_string(max_q_table_actions) +
         " actions";
}

bool replay(const q_table& q, const std::vector<transition_record>& records, double gamma, double epsilon_bar,
            arithmetic arith, std::uint64_t min_samples, replay_result& out, std::string& error,
            const replay_mode& mode) {
  if (!replay_shape_supported(q.states, q.actions)) {
    error = "a " + std::to_string(q.states) + "x" + std::to_string(q.actions) +
            " Q-table is not a shape replay takes (" + replay_supported_shapes() + ")";
    return false;
  }
  out = replay_result{};
  switch (arith) {
    case arithmetic::f64:
      return run<double>(q, records, gamma, epsilon_bar, min_samples, mode, out, error);
    case arithmetic::f32:
      return run<float>(q, records, gamma, epsilon_bar, min_samples, mode, out, error);
    case arithmetic::q16_16:
      return run<bdd::q16_16>(q, records, gamma, epsilon_bar, min_samples, mode, out, error);
  }
  return false;
}

std::string format_replay(const replay_result& r) {
  char buf[128];
  std::string o;
  const cell_report& v = r.verdict;
  o += std::string("breach=") + (v.raised ? "1" : "0") + "\n";
  std::snprintf(buf, sizeof buf, "max_abs_mean=%.9g\n", v.statistic);
  o += buf;
  if (r.cells_kept > 0) {
    o += "x=" + std::to_string(v.x) + "\nu=" + std::to_string(v.u) + "\n";
  } else {
    o += "x=none\nu=none\n";
  }
  o += "sign=" + std::to_string(v.sign) + "\ncells_kept=" + std::to_string(r.cells_kept) +
       "\nsamples=" + std::to_string(v.samples) + "\n";
  std::snprintf(buf, sizeof buf, "bound=%.9g\nthreshold=%.9g\n", r.bound, v.threshold);
  o += buf;
  std::uint64_t total = 0;
  for (const auto& [reason, n] : r.rejected) {
    o += "rejected_" + reason + "=" + std::to_string(n) + "\n";
    total += n;
  }
  o += "rejected=" + std::to_string(total) + "\n";
  const cell_report& a = r.alarm;
  o += std::string("alarm=") + (a.raised ? "1" : "0") + "\n";
  if (a.raised) {
    o += "alarm_sample=" + std::to_string(a.samples) + "\nalarm_x=" + std::to_string(a.x) +
         "\nalarm_u=" + std::to_string(a.u) + "\nalarm_sign=" + std::to_string(a.sign) + "\n";
    std::snprintf(buf, sizeof buf, "alarm_statistic=%.9g\nalarm_threshold=%.9g\n", a.statistic, a.threshold);
    o += buf;
  }
  return o;
}

}  // namespace bdd::sim
