// SPDX-License-Identifier: MIT
// bdd-sim replay: the detector over a logged trajectory.

#include <bdd/sim/experiment.hpp>
#include <bdd/sim/io.hpp>
#include <bdd/sim/replay.hpp>
#include <bdd/sim/snapshot_file.hpp>
#include <cstdio>
#include <string>
#include <vector>

#include "args.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "help_texts.hpp"

namespace cli {

using namespace bdd::sim;

int cmd_replay(int argc, char** argv) {
  cli::args a(argc, argv, 2,
              {"q", "trajectory", "gamma", "epsilon-bar", "arith", "min-samples", "mode", "alpha", "sigma", "resume",
               "snapshot-out"},
              {});
  a.no_positional();
  if (a.help()) {
    std::fputs(help::replay, stdout);
    return 0;
  }
  for (const char* required : {"q", "trajectory", "gamma", "epsilon-bar"}) {
    if (!a.has(required)) throw usage_error{std::string("replay needs --") + required};
  }
  arithmetic arith;
  if (!parse_arithmetic(a.text("arith", "double"), arith)) {
    throw usage_error{"--arith '" + a.text("arith", "") + "': expected double, float or q16_16"};
  }
  const double gamma = a.real("gamma", 0, 0.0, 1.0);
  const double eps = a.real("epsilon-bar", 0, 0.0, 1e300);
  q_table q;
  std::vector<transition_record> records;
  std::string error;
  if (!read_q_table(a.text("q", ""), q, error)) throw usage_error{error};
  if (!replay_shape_supported(q.states, q.actions)) {
    throw usage_error{a.text("q", "") + ": a " + std::to_string(q.states) + "x" + std::to_string(q.actions) +
                      " table is not a shape replay takes (" + replay_supported_shapes() + ")"};
  }
  if (!read_trajectory(a.text("trajectory", ""), q.states, q.actions, records, error)) throw usage_error{error};
  replay_mode mode;
  const std::string mode_text = a.text("mode", "paper");
  if (mode_text != "paper" && mode_text != "sequential") {
    throw usage_error{"--mode '" + mode_text + "': replay takes paper or sequential"};
  }
  mode.sequential = mode_text == "sequential";
  if (mode.sequential && !a.has("sigma")) throw usage_error{"--mode sequential needs --sigma"};
  mode.alpha = a.real("alpha", 0.05, 1e-12, 0.999999);
  mode.sigma = a.real("sigma", 1.0, 1e-12, 1e12);
  if (a.has("resume") && !read_binary_file(a.text("resume", ""), max_snapshot_file_bytes, mode.resume_from, error)) {
    throw usage_error{"--resume " + error};
  }
  if (a.has("resume") && mode.resume_from.empty())
    throw usage_error{"--resume " + a.text("resume", "") + ": empty file"};
  // Paper mode's default warm-up is the whole trajectory: the latch then tests once, at its end, and the
  // verdict is Algorithm 1's at t_c -- the paper's own procedure. A latch testing from the first sample
  // compares single early samples with a bound meant for long-run means and calls almost every clean log
  // attacked (docs/firmware.md, "Choosing min_samples"). Sequential mode's threshold holds at every T:
  // its default is 0. A resumed stream must name the warm-up its snapshot was taken under.
  std::uint64_t min_samples = 0;
  if (a.has("min-samples")) {
    min_samples = a.count("min-samples", 0);
  } else if (!mode.sequential) {
    if (a.has("resume")) {
      throw usage_error{"--resume in paper mode needs --min-samples: the one the snapshot was taken under"};
    }
    min_samples = records.size();
  }
  replay_result r;
  if (!replay(q, records, gamma, eps, arith, min_samples, r, error, mode)) {
    throw usage_error{(a.has("resume") ? a.text("resume", "") + ": " : std::string()) + error};
  }
  if (a.has("snapshot-out")) {
    write_or_throw(a.text("snapshot-out", ""), std::string(r.snapshot.begin(), r.snapshot.end()));
  }
  std::fputs(format_replay(r).c_str(), stdout);
  std::printf("min_samples=%llu\n", static_cast<unsigned long long>(min_samples));
  // A latched alarm is a breach that was declared, even if the stream's end no longer shows it.
  return r.verdict.raised || r.alarm.raised ? 1 : 0;
}

}  // namespace cli
