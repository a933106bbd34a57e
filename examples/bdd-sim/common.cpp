// SPDX-License-Identifier: MIT
#include "common.hpp"

#include <algorithm>
#include <bdd/sim/mdp_file.hpp>
#include <bdd/sim/output_files.hpp>
#include <bdd/sim/policy_walk.hpp>
#include <bdd/sim/shaped_monitor.hpp>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace cli {

using namespace bdd::sim;

namespace {
// experiment_options without the entries of `omitted`: an entry is a line "  --FLAG ..." and the
// lines indented further below it.
std::string options_without(const std::vector<std::string>& omitted) {
  std::string out;
  bool keep = true;
  for (std::size_t at = 0; at < std::strlen(experiment_options);) {
    const char* text = experiment_options;
    const std::size_t end = std::string(text).find('\n', at);
    const std::string line(text + at, text + end + 1);
    at = end + 1;
    if (line.compare(0, 4, "  --") == 0) {
      const std::string flag = line.substr(4, line.find(' ', 4) - 4);
      keep = std::find(omitted.begin(), omitted.end(), flag) == omitted.end();
    }
    if (keep) out += line;
  }
  return out;
}
}  // namespace

std::optional<args> experiment_command(int argc, char** argv, std::initializer_list<const char*> extra,
                                       const char* help, const not_taken& refused) {
  std::vector<std::string> flags = experiment_flags;
  flags.insert(flags.end(), extra.begin(), extra.end());
  const std::vector<std::string> omitted(refused.flags.begin(), refused.flags.end());
  args a(argc, argv, 2, flags, {});
  a.no_positional();
  if (a.help()) {
    std::fputs(help, stdout);
    std::fputs(options_without(omitted).c_str(), stdout);
    return std::nullopt;
  }
  const std::string subcommand = argc > 1 ? argv[1] : "";
  for (const std::string& flag : omitted) {
    if (a.has(flag)) throw usage_error{"--" + flag + " does not apply to " + subcommand + ": " + refused.why};
  }
  return a;
}

const char* const experiment_options =
    "  --seed N                  base seed (default 1): a seed gives bit-identical results on any thread count\n"
    "  --detect-steps N          t_c, transitions per detection run (default 10000)\n"
    "  --arith double|float|q16_16   the detector's arithmetic (default double)\n"
    "  --attack SPEC             none | sync | async:LAG | intermittent:NU[:PERIOD] (default sync)\n"
    "  --reward-noise SPEC       none | gaussian:SIGMA | cauchy:SCALE (default none)\n"
    "  --epsilon-bar SPEC        true (epsilon(t_a) = max|Q-hat - Q*|) | fixed:X | multiple:K |\n"
    "                            bootstrap[:B[:QUANTILE]] (from the training data alone) (default true)\n"
    "  --train-explore X         epsilon-greedy epsilon while the agent learns (default 1: uniform)\n"
    "  --detect-explore X        epsilon while the adversary eavesdrops and while detecting (default 0.3)\n"
    "  --mdp FILE                the plant: an MDP file ('# bdd MDP v1', docs/harness.md) instead of the\n"
    "                            paper's random walk; it gives gamma and the rewards (no --gamma, --reward)\n"
    "  --reward next|current     random walk: r(x,u,x') = R(x') (default) or R(x)\n"
    "  --edge restart|stay       at an absorbing state: restart at a random non-absorbing state (default) or stay\n"
    "  --episode-length N        steps per episode (default 1000)\n"
    "  --gamma X                 random walk: discount (default 0.4)\n"
    "  --mode paper|sequential|epoch  Algorithm 1 checked once at t_c (default), the anytime-valid test\n"
    "                            checked after every sample, or two staggered sequential banks of 2W samples\n"
    "  --alpha X                 sequential/epoch: bound on P(any false alarm) (default 0.05)\n"
    "  --sigma X                 sequential/epoch: sub-Gaussian scale of the TD error (default: derived\n"
    "                            from the reward range and Q-hat, (r_max - r_min + gamma (V_max - V_min)) / 2)\n"
    "  --epoch-length N          epoch: W (default t_c / 10)\n"
    "  --out-dir DIR             where files go (default: the current folder)\n";

const std::vector<std::string> experiment_flags = {
    "seed",           "detect-steps",  "arith",          "attack",         "reward-noise",
    "epsilon-bar",    "train-explore", "detect-explore", "reward",         "edge",
    "episode-length", "gamma",         "out-dir",        "agent-episodes", "adversary-episodes",
    "mode",           "alpha",         "sigma",          "epoch-length",   "mdp"};

std::string unsolved(const std::string& path, const finite_mdp& m, const optimal_values& opt) {
  if (!opt.refusal.empty()) return shown(path) + ": " + opt.refusal;
  return shown(path) + ": value iteration did not converge for gamma = " + num(m.gamma, "%.17g") + " (after " +
         std::to_string(opt.iterations) + " iterations max |V - V*| <= " + num(opt.error_bound, "%.3g") +
         ", not yet within " + num(value_iteration_accuracy, "%g") + "): a gamma this close to 1 is not supported";
}

namespace {
// --mdp FILE: the model replaces the random walk; what only the random walk reads is refused.
void read_model(const args& a, experiment_config& c) {
  for (const char* walk_only : {"reward", "gamma"}) {
    if (a.has(walk_only)) {
      throw usage_error{std::string("--") + walk_only +
                        " applies to the random walk only: the MDP file (--mdp) gives " +
                        (std::string(walk_only) == "gamma" ? "gamma" : "the rewards r(x,u,x')")};
    }
  }
  const std::string path = a.text("mdp", "");
  auto model = std::make_shared<finite_mdp>();
  std::string error;
  if (!read_mdp_file(path, *model, error)) throw usage_error{"--mdp: " + error};
  if (!has_walk_shape(*model) && !shape_supported(model->states, model->actions)) {
    throw usage_error{"--mdp " + shown(path) + ": a " + std::to_string(model->states) + "x" +
                      std::to_string(model->actions) + " MDP is not a shape the detector takes (" + supported_shapes() +
                      ")"};
  }
  if (const optimal_values opt = value_iteration(*model); !opt.converged)
    throw usage_error{unsolved(path, *model, opt)};
  c.model = std::move(model);
  c.model_name = path;
}
}  // namespace

experiment_config read_config_at(const args& a, grid_point defaults) {
  experiment_config c = read_config(a);
  c.agent_episodes = a.one_of_list("agent-episodes", defaults.agent_episodes);
  c.adversary_episodes = a.one_of_list("adversary-episodes", defaults.adversary_episodes);
  return c;
}

std::optional<args> point_study_command(int argc, char** argv, std::initializer_list<const char*> extra,
                                        const char* help, const char* why, point_streams& out,
                                        std::uint64_t min_trials) {
  std::optional<args> parsed = experiment_command(argc, argv, extra, help, {{"mode", "arith"}, why});
  if (parsed) {
    out.base = read_config_at(*parsed, {10, 2});
    out.trials = parsed->count("trials", 200, min_trials, 1000000);
    if (out.base.detect_steps > bdd::sim::max_recorded_steps) {
      throw usage_error{"--detect-steps " + std::to_string(out.base.detect_steps) +
                        ": this study records each trial's two streams (64 bytes a step, per thread); at most " +
                        std::to_string(bdd::sim::max_recorded_steps)};
    }
  }
  return parsed;
}

experiment_config read_config(const args& a) {
  experiment_config c;
  c.seed = a.count("seed", 1);
  c.detect_steps = a.count("detect-steps", 10000, 1, 4000000000ull);
  if (!parse_arithmetic(a.text("arith", "double"), c.arith)) {
    throw usage_error{"--arith '" + a.text("arith", "") + "': expected double, float or q16_16"};
  }
  std::string error;
  if (!parse_attack(a.text("attack", "sync"), c.attack, error)) throw usage_error{error};
  if (!parse_noise(a.text("reward-noise", "none"), c.noise, error)) throw usage_error{error};
  if (!parse_epsilon_bar(a.text("epsilon-bar", "true"), c.epsilon_bar, error)) throw usage_error{error};
  c.training_exploration = a.real("train-explore", 1.0, 0.0, 1.0);
  c.detection_exploration = a.real("detect-explore", 0.3, 0.0, 1.0);
  const std::string reward = a.text("reward", "next");
  if (reward != "next" && reward != "current") throw usage_error{"--reward '" + reward + "': expected next or current"};
  c.walk.reward =
      reward == "next" ? random_walk_options::reward_of::next_state : random_walk_options::reward_of::current_state;
  const std::string edge = a.text("edge", "restart");
  if (edge != "restart" && edge != "stay") throw usage_error{"--edge '" + edge + "': expected restart or stay"};
  c.walk.edge = edge == "restart" ? random_walk_options::at_edge::restart : random_walk_options::at_edge::stay;
  c.walk.episode_length = a.count("episode-length", 1000, 1, 100000000);
  c.walk.gamma = a.real("gamma", 0.4, 0.0, 0.999);
  if (!parse_mode(a.text("mode", "paper"), c.mode)) {
    throw usage_error{"--mode '" + a.text("mode", "") + "': expected paper, sequential or epoch"};
  }
  c.sequential.alpha = a.real("alpha", 0.05, 1e-12, 0.999999);
  c.sequential.sigma = a.real("sigma", 0.0, 0.0, 1e6);
  c.sequential.epoch_length = a.count("epoch-length", 0, 0, 4000000000ull);
  if (a.has("mdp")) read_model(a, c);
  return c;
}

lqr_command_options read_lqr_command_options(const args& a, std::uint64_t detect_steps_default,
                                             std::uint64_t detect_steps_least) {
  lqr_command_options c;
  bdd::sim::lqr_run_options& o = c.run;
  o.detect_steps = a.count("detect-steps", detect_steps_default, detect_steps_least, 10000000);
  o.calibration_steps = a.count("calibration-steps", 20000, 100, 10000000);
  o.bins = a.count("bins", 8, 1, 1024);
  if (o.calibration_steps < 2 * o.bins) throw usage_error{"--calibration-steps: at least 2 per bin (--bins)"};
  c.exploration = a.real("exploration", 0.5, 0.0, 1e6);
  o.deployment_exploration = a.real("deployment-exploration", 0.1, 0.0, 1e6);
  c.iterations = static_cast<unsigned>(a.count("iterations", 20, 1, 1000));
  o.alpha = a.real("alpha", 0.05, 1e-12, 0.999999);
  o.calibration_alpha = a.real("calibration-alpha", 0.05, 1e-12, 0.999999);
  o.sigma_factor = a.real("sigma-factor", 1.0, 1e-6, 1e6);
  return c;
}

detection_grid summarize_detection_grid(const std::vector<std::size_t>& ta_list,
                                        const std::vector<std::size_t>& tb_list, std::uint64_t trials,
                                        const std::vector<unsigned char>& detected, const std::vector<double>& drift,
                                        const std::vector<double>& p_false_alarm, const std::string& detect_title,
                                        const std::string& ta_label,
                                        const std::function<void(std::size_t, std::size_t, double, double)>& point) {
  const std::size_t na = ta_list.size(), nb = tb_list.size();
  detection_grid g;
  g.detect.title = detect_title;
  g.false_alarm.title = "P(false alarm), the same monitors on the clean plant";
  for (auto* c : {&g.detect, &g.false_alarm}) {
    c->x_label = "t_b (adversary's transitions)";
    c->y_label = ta_label;
    c->colorbar_label = c == &g.detect ? "P(detect)" : "P(false alarm)";
    for (auto tb : tb_list) c->x_values.push_back(static_cast<double>(tb));
    for (auto ta : ta_list) c->y_values.push_back(static_cast<double>(ta));
    c->values.assign(na, std::vector<double>(nb, 0.0));
  }
  g.drift_by_tb.assign(nb, std::nan(""));
  for (std::size_t i = 0; i < na; ++i) {
    double previous = 1.0;
    for (std::size_t j = 0; j < nb; ++j) {
      double hits = 0, sq = 0, nd = 0;
      for (std::uint64_t t = 0; t < trials; ++t) {
        const std::size_t k = (i * nb + j) * trials + t;
        hits += detected[k];
        if (std::isfinite(drift[k])) {
          sq += drift[k] * drift[k];
          nd += 1;
        }
      }
      const double p_det = hits / static_cast<double>(trials), rms = nd > 0 ? std::sqrt(sq / nd) : std::nan("");
      g.detect.values[i][j] = p_det;
      g.false_alarm.values[i][j] = p_false_alarm[i];
      if (i + 1 == na) g.drift_by_tb[j] = rms;  // at the best-trained agents
      // the P(detect) = 0.5 crossing along the row, interpolated between the grid's t_b
      if (j > 0 && previous >= 0.5 && p_det < 0.5) {
        const double f = (previous - 0.5) / (previous - p_det);
        g.detect.overlay_x.push_back(g.detect.x_values[j - 1] + f * (g.detect.x_values[j] - g.detect.x_values[j - 1]));
        g.detect.overlay_y.push_back(g.detect.y_values[i]);
      }
      previous = p_det;
      point(i, j, p_det, rms);
    }
  }
  g.detect.marker_x = g.detect.overlay_x;
  g.detect.marker_y = g.detect.overlay_y;
  g.detect.overlay_label = "P(detect) = 0.5";
  return g;
}

bdd::sim::line_chart log_log_chart(const std::string& title, const std::string& x_label, const std::string& y_label) {
  bdd::sim::line_chart c;
  c.title = title;
  c.x_label = x_label;
  c.y_label = y_label;
  c.log_x = c.log_y = true;
  return c;
}

bdd::sim::series root_rate_reference(const std::string& name, const std::vector<double>& x, double at_first) {
  std::vector<double> y;
  for (double t : x) y.push_back(at_first * std::sqrt(x.front() / t));
  return {name, x, y, "#777", true};
}

bdd::sim::line_chart drift_chart(const std::string& title, const std::string& y_label, const std::vector<double>& tbs,
                                 const std::vector<double>& drift_by_tb, const std::string& drift_label) {
  bdd::sim::line_chart dc = log_log_chart(title, "t_b (log)", y_label);
  dc.lines = {{drift_label, tbs, drift_by_tb, "#1f77b4", false, true},
              root_rate_reference("1/sqrt(t_b)", tbs, drift_by_tb.front())};
  return dc;
}

double log_log_slope(const std::vector<double>& x, const std::vector<double>& y) {
  double mx = 0, my = 0, n = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(x[i] > 0) || !(y[i] > 0)) continue;
    mx += std::log(x[i]);
    my += std::log(y[i]);
    n += 1;
  }
  if (n < 2) return std::nan("");
  mx /= n;
  my /= n;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(x[i] > 0) || !(y[i] > 0)) continue;
    sxx += (std::log(x[i]) - mx) * (std::log(x[i]) - mx);
    sxy += (std::log(x[i]) - mx) * (std::log(y[i]) - my);
  }
  return sxy / sxx;
}

std::string out_path(const args& a, const std::string& file) {
  const std::string dir = a.text("out-dir", ".");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw usage_error{"--out-dir '" + dir + "': " + ec.message()};
  return (std::filesystem::path(dir) / file).string();
}

namespace {
output_batch& run_outputs() {
  static output_batch batch;
  return batch;
}
}  // namespace

void write_or_throw(const std::string& path, const std::string& text) {
  std::string error;
  if (!run_outputs().add(path, text, error)) throw usage_error{error};
}

bool commit_outputs(std::string& error) {
  const bool ok = run_outputs().commit(error);
  for (const auto& path : run_outputs().committed()) std::fprintf(stderr, "wrote %s\n", path.c_str());
  return ok;
}

void discard_outputs() { run_outputs().discard(); }

std::string num(double v, const char* f) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace cli
