// SPDX-License-Identifier: MIT
// examples/bdd-sim/common.hpp -- what the subcommands share: the experiment options (declared,
// documented in --help and parsed in one place), where outputs go, number formatting.
#ifndef BDD_SIM_COMMON_HPP
#define BDD_SIM_COMMON_HPP

#include <bdd/sim/experiment.hpp>
#include <bdd/sim/lqr.hpp>
#include <bdd/sim/plot.hpp>
#include <bdd/sim/roc.hpp>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "args.hpp"

namespace cli {

/// --help text of the options every simulating subcommand takes, and their names.
extern const char* const experiment_options;
extern const std::vector<std::string> experiment_flags;
/// Experiment flags a subcommand reads no value of (it sets them itself, or never uses them), and
/// why: refused when given (a flag accepted and ignored would be a silent lie about the run), and
/// left out of its --help.
struct not_taken {
  std::initializer_list<const char*> flags;
  const char* why = "";
};
/// Parses a simulating subcommand's arguments: the experiment options and `extra` flags, no
/// positional ones, none of `refused`. On --help prints `help` (examples/bdd-sim/help/NAME.txt), then
/// experiment_options (without `refused`'s), and returns nothing.
std::optional<args> experiment_command(int argc, char** argv, std::initializer_list<const char*> extra,
                                       const char* help, const not_taken& refused = {});
/// A study of the streams at one grid point (roc, min-samples): experiment_command with --mode and
/// --arith refused for `why` (a study runs its own modes, in double); then `out` gets the point
/// (default t_a = 10, t_b = 2) and --trials (default 200, at least `min_trials`).
std::optional<args> point_study_command(int argc, char** argv, std::initializer_list<const char*> extra,
                                        const char* help, const char* why, bdd::sim::point_streams& out,
                                        std::uint64_t min_trials);
/// The experiment configuration from those options (a usage_error names the flag on a bad value).
bdd::sim::experiment_config read_config(const args& a);
/// The agent's and the adversary's episode counts of a subcommand that runs at one grid point.
struct grid_point {
  std::size_t agent_episodes, adversary_episodes;
};
/// read_config(a) at one grid point: --agent-episodes and --adversary-episodes, each a single count,
/// `defaults` when absent.
bdd::sim::experiment_config read_config_at(const args& a, grid_point defaults);
/// DIR/file under --out-dir (created if missing).
std::string out_path(const args& a, const std::string& file);
/// Adds a file to the run's outputs (bdd::sim::output_batch); a failure is a usage_error. The files
/// reach their places together when the subcommand succeeds (commit_outputs), or none of them does.
void write_or_throw(const std::string& path, const std::string& text);
/// Moves the run's outputs into place and says so on stderr; false with a message if one cannot be.
bool commit_outputs(std::string& error);
/// Removes the run's outputs not yet committed (after an error).
void discard_outputs();
/// The least-squares slope of log y against log x over the points where both are positive (NaN
/// with fewer than two): a rate such as 1/sqrt(t_b)'s -0.5.
double log_log_slope(const std::vector<double>& x, const std::vector<double>& y);
/// The options of the subcommands that train and monitor a model-free LQR agent (lqr, plant-drift),
/// read in one order: --detect-steps (default and least as given), --calibration-steps, --bins (at
/// least 2 calibration steps a bin), --exploration, --deployment-exploration, --iterations, --alpha,
/// --calibration-alpha, --sigma-factor.
struct lqr_command_options {
  bdd::sim::lqr_run_options run;
  double exploration = 0.5;  ///< the training's exploration noise
  unsigned iterations = 20;  ///< policy iterations
};
lqr_command_options read_lqr_command_options(const args& a, std::uint64_t detect_steps_default,
                                             std::uint64_t detect_steps_least);
/// The two heatmaps of a detection grid beyond tables (t_b across, t_a down; lqr, cartpole), and
/// the drift the adversary's model leaves, against t_b, at the grid's last t_a.
struct detection_grid {
  bdd::sim::heatmap_chart detect, false_alarm;  ///< detect carries the P(detect) = 0.5 crossings
  std::vector<double> drift_by_tb;              ///< the RMS drift a t_b; NaN where no trial measured one
};
/// From one flag and one drift a trial (index (i * tb_list.size() + j) * trials + t; drift NaN where
/// not measured) and P(false alarm) a t_a row: P(detect) a point, with each row's crossings of
/// P(detect) = 0.5 interpolated between the grid's t_b. point(i, j, p_detect, rms_drift) is called
/// for every point, row by row (the caller's table).
detection_grid summarize_detection_grid(const std::vector<std::size_t>& ta_list,
                                        const std::vector<std::size_t>& tb_list, std::uint64_t trials,
                                        const std::vector<unsigned char>& detected, const std::vector<double>& drift,
                                        const std::vector<double>& p_false_alarm, const std::string& detect_title,
                                        const std::string& ta_label,
                                        const std::function<void(std::size_t, std::size_t, double, double)>& point);
/// A chart with both axes logarithmic.
bdd::sim::line_chart log_log_chart(const std::string& title, const std::string& x_label, const std::string& y_label);
/// The dashed 1/sqrt(x) line through (x[0], at_first): the rate the theorems predict.
bdd::sim::series root_rate_reference(const std::string& name, const std::vector<double>& x, double at_first);
/// The drift against t_b on log axes, with the line 1/sqrt(t_b) through its first point.
bdd::sim::line_chart drift_chart(const std::string& title, const std::string& y_label, const std::vector<double>& tbs,
                                 const std::vector<double>& drift_by_tb, const std::string& drift_label);
/// A number in printf format f.
std::string num(double v, const char* f = "%.6g");
/// The refusal of an MDP whose value iteration did not converge (gamma too close to 1).
std::string unsolved(const std::string& path, const bdd::sim::finite_mdp& m, const bdd::sim::optimal_values& opt);

}  // namespace cli

#endif
