// SPDX-License-Identifier: MIT
// bdd-sim: the paper's random-walk MITM experiment end to end, and the tools that take a trained
// Q-hat onto firmware. `bdd-sim SUBCOMMAND --help` describes each subcommand.
#include <unistd.h>

#include <algorithm>
#include <bdd/config.hpp>
#include <bdd/numeric.hpp>
#include <bdd/sim/experiment.hpp>
#include <bdd/sim/io.hpp>
#include <bdd/sim/mdp.hpp>
#include <bdd/sim/montecarlo.hpp>
#include <bdd/sim/plot.hpp>
#include <bdd/sim/replay.hpp>
#include <bdd/sim/snapshot_file.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "args.hpp"
#include "commands.hpp"

namespace {

using namespace bdd::sim;
using cli::usage_error;

constexpr const char* top_usage =
    "usage: bdd-sim SUBCOMMAND [options]\n"
    "  single    one instance with and without attack (the paper's Fig. 2)\n"
    "  heatmap   P(detect) and P(false alarm) over agent x adversary episodes (Fig. 3)\n"
    "  merge     combine heatmap shard files and draw the figures\n"
    "  theory    empirical BDPM against the theorems' limits; the adversary's drift against t_b\n"
    "  delay     late and intermittent attacks: detection against the attack lag and fraction, by mode\n"
    "  epsilon   a bootstrap epsilon_bar from the training data alone: coverage and detection against the oracle\n"
    "  replay    run the detector over a logged trajectory\n"
    "  train     train a Q-hat and export it as CSV and as a C++ header for firmware\n"
    "  snapshot  decode a detector's snapshot (bdd/snapshot.hpp), e.g. one a device saved\n"
    "Each takes --help. Exit status: 0 success (replay: no breach), 1 breach (replay), 2 bad input.\n";

constexpr const char* experiment_options =
    "  --seed N                  base seed (default 1): a seed gives bit-identical results on any thread count\n"
    "  --detect-steps N          t_c, transitions per detection run (default 10000)\n"
    "  --arith double|float|q16_16   the detector's arithmetic (default double)\n"
    "  --attack SPEC             none | sync | async:LAG | intermittent:NU[:PERIOD] (default sync)\n"
    "  --reward-noise SPEC       none | gaussian:SIGMA | cauchy:SCALE (default none)\n"
    "  --epsilon-bar SPEC        true (epsilon(t_a) = max|Q-hat - Q*|) | fixed:X | multiple:K |\n"
    "                            bootstrap[:B[:QUANTILE]] (from the training data alone) (default true)\n"
    "  --train-explore X         epsilon-greedy epsilon while the agent learns (default 1: uniform)\n"
    "  --detect-explore X        epsilon while the adversary eavesdrops and while detecting (default 0.3)\n"
    "  --reward next|current     r(x,u,x') = R(x') (default) or R(x)\n"
    "  --edge restart|stay       at an absorbing edge: restart at a random interior state (default) or stay\n"
    "  --episode-length N        steps per episode (default 1000)\n"
    "  --gamma X                 discount (default 0.4)\n"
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
    "mode",           "alpha",         "sigma",          "epoch-length"};

experiment_config read_config(const cli::args& a) {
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
  return c;
}

std::string out_path(const cli::args& a, const std::string& file) {
  const std::string dir = a.text("out-dir", ".");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw usage_error{"--out-dir '" + dir + "': " + ec.message()};
  return (std::filesystem::path(dir) / file).string();
}

void write_or_throw(const std::string& path, const std::string& text) {
  std::string error;
  if (!write_text_file(path, text, error)) throw usage_error{error};
  std::fprintf(stderr, "wrote %s\n", path.c_str());
}

std::string num(double v, const char* f = "%.6g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// ---- single -------------------------------------------------------------------------------------
int cmd_single(int argc, char** argv) {
  cli::args a(argc, argv, 2, experiment_flags, {});
  a.no_positional();
  if (a.help()) {
    std::printf(
        "usage: bdd-sim single [options]\nOne instance of the experiment with and without attack "
        "(the paper's Fig. 2): prints epsilon, Phi_min, the bound and both verdicts, and writes\n"
        "single.csv and single.svg (the largest |BDPM| over time and the security bound).\n"
        "  --agent-episodes N        agent training episodes (default 5, as in the paper)\n"
        "  --adversary-episodes N    adversary eavesdropping episodes (default 1)\n%s",
        experiment_options);
    return 0;
  }
  experiment_config c = read_config(a);
  const auto agent = a.list("agent-episodes", {5}), adversary = a.list("adversary-episodes", {1});
  if (agent.size() != 1 || adversary.size() != 1) throw usage_error{"single takes one value of each --*-episodes"};
  c.agent_episodes = agent[0];
  c.adversary_episodes = adversary[0];
  const finite_mdp mdp = make_random_walk(c.walk);
  const optimal_values opt = value_iteration(mdp);
  trial_options o;
  o.trace_points = 160;
  o.keep_tables = true;
  const trial_result r = run_trial(c, mdp, opt, 0, o);
  const double nu = c.attack.attack_fraction(c.detect_steps);
  std::printf("model: %s\n", describe(c.walk).c_str());
  std::printf("agent_episodes=%zu adversary_episodes=%zu detect_steps=%llu arith=%s attack=%s\n", c.agent_episodes,
              c.adversary_episodes, static_cast<unsigned long long>(c.detect_steps), to_string(c.arith),
              c.attack.describe().c_str());
  std::printf("epsilon=%.6g epsilon_bar=%.6g bound=%.6g phi_min=%.6g attack_fraction=%.4g\n", r.epsilon, r.epsilon_bar,
              r.bound, r.phi_min, nu);
  std::printf("information_advantage: nu*phi_min=%.6g vs 2(1+gamma)epsilon_bar=%.6g -> %s\n", nu * r.phi_min,
              2 * r.bound, nu * r.phi_min > 2 * r.bound ? "met" : "not met");
  std::printf("mode=%s", to_string(c.mode));
  if (c.mode != detection_mode::paper) {
    std::printf(" alpha=%g sigma=%g", c.sequential.alpha,
                c.sequential.sigma > 0 ? c.sequential.sigma : sigma_bound(mdp, r.q_hat));
  }
  std::printf("\n");
  auto show = [](const char* name, const detection_outcome& d) {
    std::printf(
        "%s: breach=%d max_abs_mean=%.6g threshold=%.6g cell=(%zu,%zu) sign=%d cells_kept=%zu samples=%llu "
        "alarm_sample=%llu\n",
        name, d.breach ? 1 : 0, d.max_abs_mean, d.threshold, d.x, d.u, d.sign, d.cells_kept,
        static_cast<unsigned long long>(d.samples), static_cast<unsigned long long>(d.alarm_sample));
  };
  show("no_attack", r.clean);
  show("attack", r.attacked);

  // information-advantage report per cell: theorem limits next to the empirical means
  const theory_limits lim = bdpm_limits(mdp, r.q_hat, r.p_hat, nu);
  const drift_report drift = value_drift(mdp, r.p_hat, opt.v);
  std::ostringstream cells;
  cells << "x,u,visits_clean,bdpm_clean,limit_theorem1,visits_attack,bdpm_attack,limit_theorem3,limit_theorem9,drift\n";
  for (std::size_t i = 0; i < lim.secure.size(); ++i) {
    cells << i / 3 << ',' << i % 3 << ',' << r.clean.visits[i] << ',' << num(r.clean.means[i]) << ','
          << num(lim.secure[i]) << ',' << r.attacked.visits[i] << ',' << num(r.attacked.means[i]) << ','
          << num(lim.attacked[i]) << ',' << num(lim.intermittent[i]) << ',' << num(drift.drift[i]) << '\n';
  }
  write_or_throw(out_path(a, "single_cells.csv"), cells.str());

  std::ostringstream csv;
  csv << "samples,max_abs_bdpm_no_attack,max_abs_bdpm_attack,bound\n";
  for (std::size_t k = 0; k < r.clean.trace_time.size() && k < r.attacked.trace_time.size(); ++k) {
    csv << r.clean.trace_time[k] << ',' << num(r.clean.trace_max[k]) << ',' << num(r.attacked.trace_max[k]) << ','
        << num(r.bound) << '\n';
  }
  write_or_throw(out_path(a, "single.csv"), csv.str());
  line_chart chart;
  chart.title = "Largest |BDPM| over time (agent " + std::to_string(c.agent_episodes) + " ep., adversary " +
                std::to_string(c.adversary_episodes) + " ep.)";
  chart.x_label = "samples t_c (log)";
  chart.y_label = "max |BDPM| over kept cells (log)";
  chart.log_x = true;
  chart.log_y = true;  // early means are large and noisy; the converged ones sit near the bound
  series clean{"no attack", {}, {}, "#1f77b4"}, attacked{"attack", {}, {}, "#ff7f0e"};
  for (std::size_t k = 0; k < r.clean.trace_time.size(); ++k) {
    clean.x.push_back(static_cast<double>(r.clean.trace_time[k]));
    clean.y.push_back(r.clean.trace_max[k]);
  }
  for (std::size_t k = 0; k < r.attacked.trace_time.size(); ++k) {
    attacked.x.push_back(static_cast<double>(r.attacked.trace_time[k]));
    attacked.y.push_back(r.attacked.trace_max[k]);
  }
  series bound{
      "security bound (1+gamma) eps", {1.0, static_cast<double>(c.detect_steps)}, {r.bound, r.bound}, "#1f77b4", true};
  chart.lines = {clean, attacked, bound};
  write_or_throw(out_path(a, "single.svg"), render_svg(chart));
  return 0;
}

// ---- heatmap / merge ---------------------------------------------------------------------------
void draw_heatmaps(const cli::args& a, const std::vector<point_result>& points, const std::vector<std::size_t>& agent,
                   const std::vector<std::size_t>& adversary, const std::string& subtitle) {
  auto find = [&](std::size_t x, std::size_t y) -> const point_result* {
    for (const auto& p : points) {
      if (p.agent_episodes == x && p.adversary_episodes == y) return &p;
    }
    return nullptr;
  };
  std::ostringstream csv;
  csv << "agent_episodes,adversary_episodes,trials,p_detect,p_detect_low,p_detect_high,p_false_alarm,p_false_alarm_low,"
         "p_false_alarm_high,mean_epsilon,mean_phi_min,mean_bound,mean_false_alarm_time,censored_clean_runs,"
         "mean_detection_delay\n";
  heatmap_chart detect, false_alarm;
  for (auto* h : {&detect, &false_alarm}) {
    h->x_label = "agent training episodes (t_a / 1000)";
    h->y_label = "adversary learning episodes (t_b / 1000)";
    for (auto v : agent) h->x_values.push_back(static_cast<double>(v));
    for (auto v : adversary) h->y_values.push_back(static_cast<double>(v));
    h->values.assign(adversary.size(), std::vector<double>(agent.size(), NAN));
  }
  detect.title = "P(detect) " + subtitle;
  detect.colorbar_label = "P(detect)";
  false_alarm.title = "P(false alarm) " + subtitle;
  false_alarm.colorbar_label = "P(false alarm)";
  for (std::size_t ib = 0; ib < adversary.size(); ++ib) {
    for (std::size_t ia = 0; ia < agent.size(); ++ia) {
      const point_result* p = find(agent[ia], adversary[ib]);
      if (!p) continue;
      detect.values[ib][ia] = p->p_detect();
      false_alarm.values[ib][ia] = p->p_false_alarm();
      const interval d = wilson(p->detections, p->trials), f = wilson(p->false_alarms, p->trials);
      const double n = static_cast<double>(p->trials);
      csv << p->agent_episodes << ',' << p->adversary_episodes << ',' << p->trials << ',' << num(p->p_detect()) << ','
          << num(d.low) << ',' << num(d.high) << ',' << num(p->p_false_alarm()) << ',' << num(f.low) << ','
          << num(f.high) << ',' << num(p->sum_epsilon / n) << ',' << num(p->sum_phi_min / n) << ','
          << num(p->sum_bound / n) << ','
          << (p->false_alarms ? num(p->sum_false_alarm_time / static_cast<double>(p->false_alarms))
                              : std::string("nan"))
          << ',' << (p->trials - p->false_alarms) << ','
          << (p->detections ? num(p->sum_detection_delay / static_cast<double>(p->detections)) : std::string("nan"))
          << '\n';
    }
  }
  write_or_throw(out_path(a, "heatmap.csv"), csv.str());
  const boundary_fit fit = fit_boundary(points, agent, adversary);
  std::ostringstream b;
  b << "adversary_episodes,agent_episodes_at_p_detect_0.5\n";
  for (std::size_t i = 0; i < fit.agent.size(); ++i) b << num(fit.adversary[i]) << ',' << num(fit.agent[i]) << '\n';
  b << "# fit: agent = " << num(fit.slope) << " * adversary + " << num(fit.intercept)
    << ", R^2 = " << num(fit.r_squared) << ", crossings = " << fit.agent.size() << '\n';
  write_or_throw(out_path(a, "boundary.csv"), b.str());
  if (fit.ok) {
    detect.overlay_y = {detect.y_values.front(), detect.y_values.back()};
    detect.overlay_x = {fit.slope * detect.overlay_y[0] + fit.intercept,
                        fit.slope * detect.overlay_y[1] + fit.intercept};
    detect.overlay_label = "P=0.5 boundary: t_a = " + num(fit.slope, "%.3g") + " t_b + " + num(fit.intercept, "%.3g") +
                           " (R^2 " + num(fit.r_squared, "%.3f") + ")";
    detect.marker_x = fit.agent;
    detect.marker_y = fit.adversary;
    std::printf("boundary: agent_episodes = %.4g * adversary_episodes + %.4g, R^2 = %.4f (%zu crossings)\n", fit.slope,
                fit.intercept, fit.r_squared, fit.agent.size());
  } else {
    std::printf("boundary: fewer than three rows cross P(detect) = 0.5 on this grid; no line fitted\n");
  }
  write_or_throw(out_path(a, "heatmap_detect.svg"), render_svg(detect));
  write_or_throw(out_path(a, "heatmap_false_alarm.svg"), render_svg(false_alarm));
  double lo_d = 1, hi_d = 0, lo_f = 1, hi_f = 0;
  for (const auto& p : points) {
    lo_d = std::min(lo_d, p.p_detect());
    hi_d = std::max(hi_d, p.p_detect());
    lo_f = std::min(lo_f, p.p_false_alarm());
    hi_f = std::max(hi_f, p.p_false_alarm());
  }
  std::printf("p_detect in [%.3f, %.3f], p_false_alarm in [%.3f, %.3f] over %zu points\n", lo_d, hi_d, lo_f, hi_f,
              points.size());
}

const std::vector<std::size_t> default_agent_axis = {2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30};
const std::vector<std::size_t> default_adversary_axis = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};

int cmd_heatmap(int argc, char** argv) {
  auto flags = experiment_flags;
  for (const char* f : {"trials", "threads", "shard", "shard-out"}) flags.push_back(f);
  cli::args a(argc, argv, 2, flags, {});
  a.no_positional();
  if (a.help()) {
    std::printf(
        "usage: bdd-sim heatmap [options]\nThe Monte Carlo grid (the paper's Fig. 3): for every agent x adversary\n"
        "point, --trials trials of one clean and one attacked run. Writes heatmap.csv (P(detect), P(false alarm)\n"
        "with 95%% Wilson intervals, mean epsilon, Phi_min, bound), boundary.csv (where P(detect) crosses 0.5 and\n"
        "the fitted line t_a = c t_b + b), heatmap_detect.svg and heatmap_false_alarm.svg.\n"
        "  --agent-episodes LIST     default 2..30:2 (a LIST is 1,2,5 or 1..10 or 10..100:10)\n"
        "  --adversary-episodes LIST default 1..10\n"
        "  --trials N                trials per point (default 1000)\n"
        "  --threads N               worker threads (default: all cores)\n"
        "  --shard I/N               run only points p with p %% N == I and write a shard file\n"
        "  --shard-out FILE          the shard file (default shard-I-of-N.csv in --out-dir); combine with merge\n%s",
        experiment_options);
    return 0;
  }
  grid_request rq;
  rq.base = read_config(a);
  rq.agent_episodes = a.list("agent-episodes", default_agent_axis);
  rq.adversary_episodes = a.list("adversary-episodes", default_adversary_axis);
  rq.trials = a.count("trials", 1000, 1, 100000000);
  rq.threads = static_cast<unsigned>(a.count("threads", 0, 0, 1024));
  bool sharded = false;
  if (a.has("shard")) {
    const std::string s = a.text("shard", "");
    const auto slash = s.find('/');
    std::uint64_t index = 0, count = 0;
    // plain decimal digits on both sides of one slash: no sign, blank, prefix or second slash
    if (slash == std::string::npos || !cli::parse_decimal(s.substr(0, slash), index) ||
        !cli::parse_decimal(s.substr(slash + 1), count) || count == 0 || index >= count || count > 1000000) {
      throw usage_error{"--shard '" + cli::shown(s) + "': expected I/N with 0 <= I < N <= 1000000"};
    }
    rq.shard_index = static_cast<std::size_t>(index);
    rq.shard_count = static_cast<std::size_t>(count);
    sharded = true;
  }
  const bool tty = isatty(2);
  const auto start = std::chrono::steady_clock::now();
  // At most one redraw per percent on a terminal, one line per tenth elsewhere; nothing for an empty
  // shard (no points: nothing to count, and 0/0 would be no percentage).
  std::uint64_t last_shown = UINT64_MAX;
  rq.progress = [&](std::uint64_t done, std::uint64_t total) {
    if (total == 0 || done > total) return;
    const std::uint64_t step = tty ? done * 100 / total : done * 10 / total;
    if (step == last_shown) return;
    last_shown = step;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double eta = done ? elapsed * static_cast<double>(total - done) / static_cast<double>(done) : 0.0;
    const auto pct = static_cast<int>(done * 100 / total);  // 0..100
    if (tty) {
      const int bar = pct / 4;
      std::fprintf(stderr, "\r[%.*s%*s] %3d%%  %.1fs elapsed  ETA %.1fs ", bar, "=========================", 25 - bar,
                   "", pct, elapsed, eta);
      if (done == total) std::fprintf(stderr, "\n");
    } else {
      std::fprintf(stderr, "progress: %llu/%llu trials, %.1fs elapsed, ETA %.1fs\n",
                   static_cast<unsigned long long>(done), static_cast<unsigned long long>(total), elapsed, eta);
    }
  };
  const auto points = run_grid(rq);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("grid: %zu points x %llu trials, t_c=%llu, arith=%s, attack=%s, mode=%s: %.2f s\n", points.size(),
              static_cast<unsigned long long>(rq.trials), static_cast<unsigned long long>(rq.base.detect_steps),
              to_string(rq.base.arith), rq.base.attack.describe().c_str(), to_string(rq.base.mode), seconds);
  if (sharded) {
    const std::string file = a.text("shard-out", out_path(a, "shard-" + std::to_string(rq.shard_index) + "-of-" +
                                                                 std::to_string(rq.shard_count) + ".csv"));
    // the run: this version and every option but where the output goes and how many threads run it
    const std::string options = std::string("bdd-sim " BDD_VERSION_STRING " heatmap\n") +
                                a.canonical({"shard", "shard-out", "threads", "out-dir"});
    std::uint64_t hash = 0xcbf29ce484222325ull;  // FNV-1a
    for (const char c : options) hash = (hash ^ static_cast<unsigned char>(c)) * 0x100000001b3ull;
    char run[17];
    std::snprintf(run, sizeof run, "%016llx", static_cast<unsigned long long>(hash));
    write_or_throw(file, format_shard(points, {rq.shard_index, rq.shard_count, run}));
    return 0;
  }
  std::string subtitle = std::string(to_string(rq.base.mode)) + " mode, " + std::to_string(rq.trials) +
                         " trials, t_c = " + std::to_string(rq.base.detect_steps);
  if (rq.base.mode != detection_mode::paper) subtitle += ", alpha = " + num(rq.base.sequential.alpha, "%g");
  draw_heatmaps(a, points, rq.agent_episodes, rq.adversary_episodes, "(" + subtitle + ")");
  return 0;
}

int cmd_merge(int argc, char** argv) {
  cli::args a(argc, argv, 2, {"out-dir"}, {});
  if (a.help() || a.positional().empty()) {
    std::printf(
        "usage: bdd-sim merge [--out-dir DIR] SHARD.csv...\nAdds the points of heatmap shard files and draws "
        "the heatmap figures (as heatmap does).\n");
    return a.help() ? 0 : 2;
  }
  std::vector<std::vector<point_result>> shards;
  std::vector<shard_identity> ids;
  for (const auto& file : a.positional()) {
    std::string text, error;
    std::vector<point_result> pts;
    shard_identity id;
    if (!read_text_file(file, text, error) || !parse_shard(text, file, pts, id, error)) throw usage_error{error};
    shards.push_back(pts);
    ids.push_back(id);
  }
  std::vector<point_result> merged;
  if (std::string error; !merge_shards(shards, ids, a.positional(), merged, error)) throw usage_error{error};
  std::vector<std::size_t> agent, adversary;
  for (const auto& p : merged) {
    agent.push_back(p.agent_episodes);
    adversary.push_back(p.adversary_episodes);
  }
  for (auto* v : {&agent, &adversary}) {
    std::sort(v->begin(), v->end());
    v->erase(std::unique(v->begin(), v->end()), v->end());
  }
  write_or_throw(out_path(a, "merged.csv"), format_points(merged));
  draw_heatmaps(a, merged, agent, adversary, "(merged)");
  return 0;
}

// ---- theory -------------------------------------------------------------------------------------
double fit_log_slope(const std::vector<double>& x, const std::vector<double>& y) {
  double mx = 0, my = 0, n = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i] <= 0 || y[i] <= 0) continue;
    mx += std::log(x[i]);
    my += std::log(y[i]);
    n += 1;
  }
  mx /= n;
  my /= n;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i] <= 0 || y[i] <= 0) continue;
    sxx += (std::log(x[i]) - mx) * (std::log(x[i]) - mx);
    sxy += (std::log(x[i]) - mx) * (std::log(y[i]) - my);
  }
  return sxy / sxx;
}

int cmd_theory(int argc, char** argv) {
  auto flags = experiment_flags;
  for (const char* f : {"trials", "detect-list", "adversary-list"}) flags.push_back(f);
  cli::args a(argc, argv, 2, flags, {});
  a.no_positional();
  if (a.help()) {
    std::printf(
        "usage: bdd-sim theory [options]\nLong detection runs: per cell the empirical BDPM against the limits of\n"
        "Theorem 1 (no attack) and Theorem 3 (attack), and the largest error against t_c (expected slope -1/2 on\n"
        "log-log); and the adversary's drift |p~ (r + gamma v)| against t_b (Theorem 7: slope -1/2).\n"
        "Writes theory_cells.csv, theory_tc.csv/.svg, theory_tb.csv/.svg.\n"
        "  --agent-episodes N        (default 20)   --adversary-episodes N  (default 2)\n"
        "  --detect-list LIST        t_c values (default 1000,10000,100000,1000000)\n"
        "  --adversary-list LIST     t_b values in episodes (default 1,2,5,10,20,50,100)\n"
        "  --trials N                runs averaged per point (default 8)\n%s",
        experiment_options);
    return 0;
  }
  experiment_config c = read_config(a);
  c.agent_episodes = a.one_of_list("agent-episodes", 20);
  c.adversary_episodes = a.one_of_list("adversary-episodes", 2);
  const auto tc_list = a.list("detect-list", {1000, 10000, 100000, 1000000});
  const auto tb_list = a.list("adversary-list", {1, 2, 5, 10, 20, 50, 100});
  // the slopes are fitted in log-log: a zero has no logarithm
  if (tc_list.front() == 0) throw usage_error{"--detect-list: every t_c must be at least 1"};
  if (tb_list.front() == 0) throw usage_error{"--adversary-list: every t_b must be at least 1"};
  const std::uint64_t trials = a.count("trials", 8, 1, 100000);
  const finite_mdp mdp = make_random_walk(c.walk);
  const optimal_values opt = value_iteration(mdp);
  const plant truth(mdp, c.walk);

  // error of the BDPM against the limits, as t_c grows (same Q-hat and P-hat per trial)
  std::vector<double> tcs, err_clean, err_attack;
  std::ostringstream cells;
  cells << "trial,t_c,x,u,visits_clean,bdpm_clean,limit_theorem1,visits_attack,bdpm_attack,limit_theorem3\n";
  for (std::size_t k = 0; k < tc_list.size(); ++k) {
    double e_clean = 0, e_attack = 0;
    for (std::uint64_t t = 0; t < trials; ++t) {
      rng agent_stream(derive_seed(c.seed, 11, t)), adv_stream(derive_seed(c.seed, 12, t));
      const auto q_hat = train_agent(truth, c.agent_episodes, c.training_exploration, c.noise, agent_stream);
      const auto p_hat = learn_plant(truth, q_hat, c.adversary_episodes, c.detection_exploration, adv_stream);
      const plant spoof(mdp, c.walk, p_hat);
      const theory_limits lim = bdpm_limits(mdp, q_hat, p_hat, 1.0);
      detection_request rq;
      rq.truth = &truth;
      rq.spoof = &spoof;
      rq.steps = tc_list[k];
      rq.exploration = c.detection_exploration;
      rq.noise = c.noise;
      rq.arith = c.arith;
      rq.epsilon_bar = 1.0;
      rq.schedule.type = attack_schedule::kind::none;
      rng s1(derive_seed(c.seed, 13, t, k)), s2(derive_seed(c.seed, 14, t, k));
      const auto clean = run_detection(rq, q_hat, s1);
      rq.schedule.type = attack_schedule::kind::synchronous;
      const auto attacked = run_detection(rq, q_hat, s2);
      // the largest error over the cells Algorithm 1 keeps (pruned cells are not tested)
      double ec = 0, ea = 0;
      for (std::size_t i = 0; i < lim.secure.size(); ++i) {
        if (clean.visits[i] * 66ull > clean.samples) ec = std::max(ec, std::fabs(clean.means[i] - lim.secure[i]));
        if (attacked.visits[i] * 66ull > attacked.samples)
          ea = std::max(ea, std::fabs(attacked.means[i] - lim.attacked[i]));
        if (k + 1 == tc_list.size() && t == 0) {
          cells << t << ',' << tc_list[k] << ',' << i / 3 << ',' << i % 3 << ',' << clean.visits[i] << ','
                << num(clean.means[i]) << ',' << num(lim.secure[i]) << ',' << attacked.visits[i] << ','
                << num(attacked.means[i]) << ',' << num(lim.attacked[i]) << '\n';
        }
      }
      e_clean += ec / static_cast<double>(trials);
      e_attack += ea / static_cast<double>(trials);
    }
    tcs.push_back(static_cast<double>(tc_list[k]));
    err_clean.push_back(e_clean);
    err_attack.push_back(e_attack);
  }
  write_or_throw(out_path(a, "theory_cells.csv"), cells.str());
  const double slope_clean = fit_log_slope(tcs, err_clean), slope_attack = fit_log_slope(tcs, err_attack);
  std::ostringstream tc_csv;
  tc_csv << "t_c,max_error_no_attack,max_error_attack\n";
  for (std::size_t k = 0; k < tcs.size(); ++k)
    tc_csv << tcs[k] << ',' << num(err_clean[k]) << ',' << num(err_attack[k]) << '\n';
  tc_csv << "# log-log slopes: no attack " << num(slope_clean) << ", attack " << num(slope_attack)
         << " (expected -0.5)\n";
  write_or_throw(out_path(a, "theory_tc.csv"), tc_csv.str());
  std::printf("BDPM error vs t_c: log-log slope %.3f without attack, %.3f under attack (LLN rate: -0.5)\n", slope_clean,
              slope_attack);
  line_chart tc_chart;
  tc_chart.title = "max |BDPM - theorem limit| over kept cells vs t_c";
  tc_chart.x_label = "t_c (log)";
  tc_chart.y_label = "error (log)";
  tc_chart.log_x = tc_chart.log_y = true;
  std::vector<double> ref;
  for (double t : tcs) ref.push_back(err_clean.front() * std::sqrt(tcs.front() / t));
  tc_chart.lines = {{"no attack vs Theorem 1 (slope " + num(slope_clean, "%.2f") + ")", tcs, err_clean, "#1f77b4"},
                    {"attack vs Theorem 3 (slope " + num(slope_attack, "%.2f") + ")", tcs, err_attack, "#ff7f0e"},
                    {"1/sqrt(t_c)", tcs, ref, "#777", true}};
  write_or_throw(out_path(a, "theory_tc.svg"), render_svg(tc_chart));

  // the adversary's drift against t_b: RMS over interior cells of p~ (r + gamma v)
  std::vector<double> tbs, drift;
  for (std::size_t k = 0; k < tb_list.size(); ++k) {
    double total = 0;
    for (std::uint64_t t = 0; t < trials; ++t) {
      rng agent_stream(derive_seed(c.seed, 21, t)), adv_stream(derive_seed(c.seed, 22, t, k));
      const auto q_hat = train_agent(truth, c.agent_episodes, c.training_exploration, c.noise, agent_stream);
      const auto p_hat = learn_plant(truth, q_hat, tb_list[k], c.detection_exploration, adv_stream);
      const drift_report d = value_drift(mdp, p_hat, opt.v);
      double sq = 0;
      std::size_t n = 0;
      for (std::size_t i = 0; i < d.drift.size(); ++i) {
        if (mdp.absorbing[i / 3]) continue;  // edges are never left in restart mode: never estimated
        sq += d.drift[i] * d.drift[i];
        ++n;
      }
      total += std::sqrt(sq / static_cast<double>(n)) / static_cast<double>(trials);
    }
    tbs.push_back(static_cast<double>(tb_list[k]) * static_cast<double>(c.walk.episode_length));
    drift.push_back(total);
  }
  const double slope_tb = fit_log_slope(tbs, drift);
  std::ostringstream tb_csv;
  tb_csv << "t_b,rms_drift\n";
  for (std::size_t k = 0; k < tbs.size(); ++k) tb_csv << tbs[k] << ',' << num(drift[k]) << '\n';
  tb_csv << "# log-log slope " << num(slope_tb) << " (Theorem 7: -0.5)\n";
  write_or_throw(out_path(a, "theory_tb.csv"), tb_csv.str());
  std::printf("adversary drift vs t_b: log-log slope %.3f (Theorem 7: -0.5)\n", slope_tb);
  line_chart tb_chart;
  tb_chart.title = "adversary's value drift |p~ (r + gamma v)| (RMS over interior cells) vs t_b";
  tb_chart.x_label = "t_b samples (log)";
  tb_chart.y_label = "drift (log)";
  tb_chart.log_x = tb_chart.log_y = true;
  std::vector<double> ref_tb;
  for (double t : tbs) ref_tb.push_back(drift.front() * std::sqrt(tbs.front() / t));
  tb_chart.lines = {{"drift (slope " + num(slope_tb, "%.2f") + ")", tbs, drift, "#d62728"},
                    {"1/sqrt(t_b)", tbs, ref_tb, "#777", true}};
  write_or_throw(out_path(a, "theory_tb.svg"), render_svg(tb_chart));
  return 0;
}

// ---- delay --------------------------------------------------------------------------------------
int cmd_delay(int argc, char** argv) {
  auto flags = experiment_flags;
  for (const char* f : {"trials", "lags", "horizon", "fractions"}) flags.push_back(f);
  cli::args a(argc, argv, 2, flags, {});
  a.no_positional();
  if (a.help()) {
    std::printf(
        "usage: bdd-sim delay [options]\nLate and intermittent attacks. For each attack lag t_L (async:t_L, run for\n"
        "t_L + horizon samples) the cumulative sequential detector and the epoch detector watch the same\n"
        "trajectory: P(detect after the attack starts), the mean delay from the first attacked transition, and\n"
        "false alarms before it. Then P(detect) against the attack fraction nu (intermittent:nu:100, horizon\n"
        "samples) for the paper, sequential and epoch modes. Writes delay_lag.csv/.svg, delay_fraction.csv/.svg.\n"
        "  --agent-episodes N  (default 20)   --adversary-episodes N  (default 2)   --trials N (default 50)\n"
        "  --lags LIST         default 0,5000,20000,50000,100000\n"
        "  --horizon N         samples after the attack starts (default 20000)\n"
        "  --fractions LIST    attack fractions in percent (default 10,25,50,100)\n"
        "  (--epoch-length defaults to horizon / 2 here)\n%s",
        experiment_options);
    return 0;
  }
  experiment_config c = read_config(a);
  c.agent_episodes = a.one_of_list("agent-episodes", 20);
  c.adversary_episodes = a.one_of_list("adversary-episodes", 2);
  const std::uint64_t trials = a.count("trials", 50, 1, 1000000);
  const auto lags = a.list("lags", {0, 5000, 20000, 50000, 100000});
  const std::uint64_t horizon = a.count("horizon", 20000, 1, 100000000);
  const auto fractions = a.list("fractions", {10, 25, 50, 100});
  for (auto f : fractions) {
    if (f == 0 || f > 100) throw usage_error{"--fractions: percentages between 1 and 100"};
  }
  if (c.sequential.epoch_length == 0) c.sequential.epoch_length = std::max<std::uint64_t>(1, horizon / 2);
  const finite_mdp mdp = make_random_walk(c.walk);
  const optimal_values opt = value_iteration(mdp);
  const plant truth(mdp, c.walk);
  struct tally {
    std::uint64_t detected = 0, early_alarms = 0;
    double delay_sum = 0;
  };
  auto run = [&](detection_mode mode, const attack_schedule& schedule, std::uint64_t steps, std::uint64_t t,
                 std::uint64_t key, tally& out) {
    const trial_setup setup = prepare_trial(c, truth, opt, t);
    experiment_config cm = c;
    cm.mode = mode;
    cm.detect_steps = steps;
    detection_request rq = make_request(cm, truth, setup.epsilon_bar);
    rq.spoof = &setup.spoof;
    rq.schedule = schedule;
    rng g(derive_seed(c.seed, 0xDE1A7u, t, key));  // the same trajectory for every mode
    const detection_outcome r = run_detection(rq, setup.learner.q(), g);
    if (r.breach && r.first_attacked > 0 && (mode == detection_mode::paper || r.alarm_sample >= r.first_attacked)) {
      ++out.detected;
      out.delay_sum += mode == detection_mode::paper ? static_cast<double>(steps - r.first_attacked + 1)
                                                     : static_cast<double>(r.alarm_sample - r.first_attacked + 1);
    } else if (r.breach) {
      ++out.early_alarms;
    }
  };
  std::ostringstream lag_csv;
  lag_csv << "lag,mode,trials,p_detect,p_detect_low,p_detect_high,mean_delay,alarms_before_attack\n";
  series seq_line{"sequential (cumulative)", {}, {}, "#1f77b4"},
      epoch_line{"epoch (W = " + std::to_string(c.sequential.epoch_length ? c.sequential.epoch_length : 0) + ")",
                 {},
                 {},
                 "#d62728"};
  for (std::size_t li = 0; li < lags.size(); ++li) {
    attack_schedule s;
    s.type = attack_schedule::kind::asynchronous;
    s.lag = lags[li];
    for (detection_mode mode : {detection_mode::sequential, detection_mode::epoch}) {
      tally t;
      for (std::uint64_t k = 0; k < trials; ++k) run(mode, s, lags[li] + horizon, k, li, t);
      const interval w = wilson(t.detected, trials);
      const double p = static_cast<double>(t.detected) / static_cast<double>(trials);
      lag_csv << lags[li] << ',' << to_string(mode) << ',' << trials << ',' << num(p) << ',' << num(w.low) << ','
              << num(w.high) << ',' << (t.detected ? num(t.delay_sum / static_cast<double>(t.detected)) : "nan") << ','
              << t.early_alarms << '\n';
      auto& line = mode == detection_mode::sequential ? seq_line : epoch_line;
      line.x.push_back(static_cast<double>(lags[li]));
      line.y.push_back(p);
      std::printf("lag=%llu mode=%s p_detect=%.3f mean_delay=%s alarms_before_attack=%llu\n",
                  static_cast<unsigned long long>(lags[li]), to_string(mode), p,
                  t.detected ? num(t.delay_sum / static_cast<double>(t.detected)).c_str() : "nan",
                  static_cast<unsigned long long>(t.early_alarms));
    }
  }
  write_or_throw(out_path(a, "delay_lag.csv"), lag_csv.str());
  line_chart lag_chart;
  lag_chart.title = "P(detect within " + std::to_string(horizon) + " samples of the attack) vs attack lag t_L";
  lag_chart.x_label = "attack lag t_L (clean samples before the attack)";
  lag_chart.y_label = "P(detect)";
  lag_chart.lines = {seq_line, epoch_line};
  write_or_throw(out_path(a, "delay_lag.svg"), render_svg(lag_chart));

  std::ostringstream nu_csv;
  nu_csv << "attack_fraction,mode,trials,p_alarm,p_alarm_low,p_alarm_high\n";
  line_chart nu_chart;
  nu_chart.title = "P(detect) vs attack fraction nu (" + std::to_string(horizon) + " samples)";
  nu_chart.x_label = "attack fraction nu";
  nu_chart.y_label = "P(detect)";
  const char* colours[3] = {"#2ca02c", "#1f77b4", "#d62728"};
  int ci = 0;
  for (detection_mode mode : {detection_mode::paper, detection_mode::sequential, detection_mode::epoch}) {
    series line{std::string(to_string(mode)) + " mode", {}, {}, colours[ci++]};
    for (std::size_t fi = 0; fi < fractions.size(); ++fi) {
      attack_schedule s;
      s.type = attack_schedule::kind::intermittent;
      s.fraction = static_cast<double>(fractions[fi]) / 100.0;
      s.period = 100;
      tally t;
      for (std::uint64_t k = 0; k < trials; ++k) run(mode, s, horizon, k, 1000 + fi, t);
      const interval w = wilson(t.detected + t.early_alarms, trials);
      const double p = static_cast<double>(t.detected + t.early_alarms) / static_cast<double>(trials);
      nu_csv << s.fraction << ',' << to_string(mode) << ',' << trials << ',' << num(p) << ',' << num(w.low) << ','
             << num(w.high) << "\n";
      line.x.push_back(s.fraction);
      line.y.push_back(p);
    }
    nu_chart.lines.push_back(line);
  }
  write_or_throw(out_path(a, "delay_fraction.csv"), nu_csv.str());
  write_or_throw(out_path(a, "delay_fraction.svg"), render_svg(nu_chart));
  return 0;
}

// ---- epsilon ------------------------------------------------------------------------------------
int cmd_epsilon(int argc, char** argv) {
  auto flags = experiment_flags;
  flags.push_back("trials");
  cli::args a(argc, argv, 2, flags, {});
  a.no_positional();
  if (a.help()) {
    std::printf(
        "usage: bdd-sim epsilon [options]\nepsilon_bar without Q*: for each agent episode count, the bootstrap\n"
        "estimate (--epsilon-bar bootstrap[:B[:QUANTILE]], default bootstrap:20:0.9) against the true\n"
        "epsilon(t_a): its coverage (the share of trials where it is >= the true error), and what the detector\n"
        "achieves with it against the oracle epsilon_bar on the same trajectories (P(detect), P(false alarm)).\n"
        "Writes epsilon.csv.\n"
        "  --agent-episodes LIST   (default 5,10,20,30)   --adversary-episodes N  (default 2)\n"
        "  --trials N              (default 100)\n%s",
        experiment_options);
    return 0;
  }
  experiment_config c = read_config(a);
  if (!a.has("epsilon-bar")) {
    c.epsilon_bar.type = epsilon_bar_policy::kind::bootstrap;
    c.epsilon_bar.value = 0.9;
    c.epsilon_bar.resamples = 20;
  }
  if (c.epsilon_bar.type != epsilon_bar_policy::kind::bootstrap)
    throw usage_error{"epsilon compares a bootstrap --epsilon-bar"};
  const auto agents = a.list("agent-episodes", {5, 10, 20, 30});
  const std::size_t b = a.one_of_list("adversary-episodes", 2);
  const std::uint64_t trials = a.count("trials", 100, 1, 1000000);
  const finite_mdp mdp = make_random_walk(c.walk);
  const optimal_values opt = value_iteration(mdp);
  const plant truth(mdp, c.walk);
  std::ostringstream csv;
  csv << "agent_episodes,trials,coverage,coverage_low,coverage_high,mean_true_epsilon,mean_bootstrap_epsilon_bar,"
         "p_detect_oracle,p_false_alarm_oracle,p_detect_bootstrap,p_false_alarm_bootstrap\n";
  for (std::size_t agent : agents) {
    std::uint64_t covered = 0, d_oracle = 0, fa_oracle = 0, d_boot = 0, fa_boot = 0;
    double sum_true = 0, sum_boot = 0;
    for (std::uint64_t t = 0; t < trials; ++t) {
      experiment_config ca = c;
      ca.agent_episodes = agent;
      ca.adversary_episodes = b;
      const trial_setup setup = prepare_trial(ca, truth, opt, t);
      const auto& q_hat = setup.learner.q();
      const double truth_eps = setup.epsilon;
      const double boot = setup.epsilon_bar;
      covered += boot >= truth_eps ? 1u : 0u;
      sum_true += truth_eps;
      sum_boot += boot;
      const plant& spoof = setup.spoof;
      for (int which = 0; which < 2; ++which) {
        detection_request rq = make_request(c, truth, which == 0 ? truth_eps : boot);
        rng g1(clean_stream(c.seed, agent, t)), g2(attack_stream(c.seed, agent, b, t));
        const bool fa = run_detection(rq, q_hat, g1).breach;
        rq.spoof = &spoof;
        rq.schedule = c.attack;
        const bool det = run_detection(rq, q_hat, g2).breach;
        (which == 0 ? fa_oracle : fa_boot) += fa ? 1u : 0u;
        (which == 0 ? d_oracle : d_boot) += det ? 1u : 0u;
      }
    }
    const double n = static_cast<double>(trials);
    const interval w = wilson(covered, trials);
    csv << agent << ',' << trials << ',' << num(static_cast<double>(covered) / n) << ',' << num(w.low) << ','
        << num(w.high) << ',' << num(sum_true / n) << ',' << num(sum_boot / n) << ','
        << num(static_cast<double>(d_oracle) / n) << ',' << num(static_cast<double>(fa_oracle) / n) << ','
        << num(static_cast<double>(d_boot) / n) << ',' << num(static_cast<double>(fa_boot) / n) << '\n';
    std::printf(
        "agent_episodes=%zu coverage=%.3f [%.3f, %.3f] mean_epsilon=%.4g mean_bootstrap=%.4g | oracle: "
        "P_D=%.3f P_FA=%.3f | bootstrap: P_D=%.3f P_FA=%.3f\n",
        agent, static_cast<double>(covered) / n, w.low, w.high, sum_true / n, sum_boot / n,
        static_cast<double>(d_oracle) / n, static_cast<double>(fa_oracle) / n, static_cast<double>(d_boot) / n,
        static_cast<double>(fa_boot) / n);
  }
  write_or_throw(out_path(a, "epsilon.csv"), csv.str());
  return 0;
}

// ---- replay -------------------------------------------------------------------------------------
int cmd_replay(int argc, char** argv) {
  cli::args a(argc, argv, 2,
              {"q", "trajectory", "gamma", "epsilon-bar", "arith", "min-samples", "mode", "alpha", "sigma", "resume",
               "snapshot-out"},
              {});
  a.no_positional();
  if (a.help()) {
    std::printf(
        "usage: bdd-sim replay --q FILE --trajectory FILE --gamma X --epsilon-bar X [--arith double|float|q16_16]\n"
        "                      [--min-samples N]\n"
        "Runs bdd::detector over a logged trajectory and prints the verdict as key=value lines.\n"
        "  --q FILE           States rows x Actions columns of numbers (comma or blank separated)\n"
        "  --trajectory FILE  one transition per line: x, u, r, x_next ('#' starts a comment)\n"
        "  --min-samples N    warm-up of the latched alarm (default 0)\n"
        "  --mode paper|sequential  Algorithm 1 (default) or the anytime-valid threshold; sequential needs\n"
        "                     --sigma X (the TD error's sub-Gaussian scale) and takes --alpha X (default 0.05)\n"
        "  --resume FILE      restore this snapshot (bdd/snapshot.hpp, e.g. saved by a device) first and continue\n"
        "                     its stream; it must have been taken under the same Q-hat, gamma, epsilon_bar,\n"
        "                     --min-samples, --arith and --mode\n"
        "  --snapshot-out FILE  write the detector's snapshot after the trajectory\n"
        "The latched alarm's diagnostics are printed: alarm_sample, alarm_x, alarm_u, alarm_sign, alarm_statistic\n"
        "(|D/T| then) and alarm_threshold (the threshold it crossed).\n"
        "Exit status: 0 no breach, 1 breach, 2 bad input. Lines the detector refuses (a non-finite reward, one\n"
        "out of the arithmetic's range) are counted by reason, not fatal.\n");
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
                      " table is not a shape replay is built for (" + replay_supported_shapes() + ")"};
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
  replay_result r;
  if (!replay(q, records, gamma, eps, arith, a.count("min-samples", 0), r, error, mode)) {
    throw usage_error{(a.has("resume") ? a.text("resume", "") + ": " : std::string()) + error};
  }
  if (a.has("snapshot-out")) {
    write_or_throw(a.text("snapshot-out", ""), std::string(r.snapshot.begin(), r.snapshot.end()));
  }
  std::fputs(format_replay(r).c_str(), stdout);
  return r.breach ? 1 : 0;
}

// ---- train --------------------------------------------------------------------------------------
bool is_cpp_keyword(const std::string& s) {
  static const char* const keywords[] = {
      "alignas",     "alignof",   "and",        "and_eq",    "asm",      "auto",         "bitand",
      "bitor",       "bool",      "break",      "case",      "catch",    "char",         "char8_t",
      "char16_t",    "char32_t",  "class",      "compl",     "concept",  "const",        "consteval",
      "constexpr",   "constinit", "const_cast", "continue",  "co_await", "co_return",    "co_yield",
      "decltype",    "default",   "delete",     "do",        "double",   "dynamic_cast", "else",
      "enum",        "explicit",  "export",     "extern",    "false",    "float",        "for",
      "friend",      "goto",      "if",         "inline",    "int",      "long",         "mutable",
      "namespace",   "new",       "noexcept",   "not",       "not_eq",   "nullptr",      "operator",
      "or",          "or_eq",     "private",    "protected", "public",   "register",     "reinterpret_cast",
      "requires",    "return",    "short",      "signed",    "sizeof",   "static",       "static_assert",
      "static_cast", "struct",    "switch",     "template",  "this",     "thread_local", "throw",
      "true",        "try",       "typedef",    "typeid",    "typename", "union",        "unsigned",
      "using",       "virtual",   "void",       "volatile",  "wchar_t",  "while",        "xor",
      "xor_eq",      "std",       "bdd"};
  for (const char* k : keywords) {
    if (s == k) return true;
  }
  return false;
}

// What bdd::detector's configure_from_double and configure_from_raw refuse, for the exported tables.
bool exportable_configuration(const q_table& q, double gamma, double epsilon_bar, std::string& refusal) {
  if (!std::isfinite(epsilon_bar) || epsilon_bar < 0) {
    refusal = "epsilon_bar = " + num(epsilon_bar) + " is not a finite non-negative number";
    return false;
  }
  using traits = bdd::numeric_traits<bdd::q16_16>;
  const double bound = (1 + gamma) * epsilon_bar;
  if (!traits::accepts(traits::from_double(bound)) || traits::largest_threshold() < traits::from_double(bound)) {
    refusal = "the bound (1 + gamma) * epsilon_bar = " + num(bound) + " is above what a Q16.16 detector takes (" +
              num(traits::to_double(traits::largest_threshold())) + ")";
    return false;
  }
  for (const double v : q.values) {
    if (!std::isfinite(v) || !traits::accepts(traits::from_double(v))) {
      refusal = "a Q-hat entry " + num(v) + " does not fit Q16.16 (|v| < 32768)";
      return false;
    }
  }
  return true;
}

int cmd_train(int argc, char** argv) {
  auto flags = experiment_flags;
  flags.push_back("namespace");
  cli::args a(argc, argv, 2, flags, {});
  a.no_positional();
  if (a.help()) {
    std::printf(
        "usage: bdd-sim train [--agent-episodes N] [--seed N] [--namespace NAME] [--out-dir DIR] [options]\n"
        "Trains a Q-hat and writes q_hat.csv and q_hat.hpp (constexpr double and Q16.16 raw tables, gamma,\n"
        "epsilon_bar and the bound, for firmware). epsilon_bar follows --epsilon-bar (default: the true error;\n"
        "--epsilon-bar bootstrap estimates it from the training data alone, as a deployment must).\n"
        "  --agent-episodes N   (default 5)   --namespace NAME  C++ namespace of the header (default bdd_export)\n%s",
        experiment_options);
    return 0;
  }
  experiment_config c = read_config(a);
  c.agent_episodes = a.one_of_list("agent-episodes", 5);
  const std::string ns = a.text("namespace", "bdd_export");
  if (ns.empty() || !(std::isalpha(static_cast<unsigned char>(ns[0])) || ns[0] == '_') ||
      ns.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_") != std::string::npos) {
    throw usage_error{"--namespace '" + cli::shown(ns) + "': expected a C++ identifier"};
  }
  if (is_cpp_keyword(ns) || ns.find("__") != std::string::npos ||
      (ns[0] == '_' && std::isupper(static_cast<unsigned char>(ns[1])))) {
    throw usage_error{"--namespace '" + ns + "': a C++ keyword or a name reserved to the implementation"};
  }
  const finite_mdp mdp = make_random_walk(c.walk);
  const optimal_values opt = value_iteration(mdp);
  const plant truth(mdp, c.walk);
  // The same agent as trial 0 of the experiment with this seed.
  q_learner learner(truth, c.training_exploration, c.noise, agent_stream(c.seed, 0));
  learner.record_history(c.epsilon_bar.type == epsilon_bar_policy::kind::bootstrap);
  learner.train(c.agent_episodes);
  q_table q{mdp.states, mdp.actions, learner.q()};
  const double epsilon = q_error(q.values, opt);
  const double eps_bar = epsilon_bar_for(c, learner, epsilon, 0);
  // The header must configure a detector: refuse what bdd::detector would (in double, and in the
  // Q16.16 tables it carries) rather than export a file that does not work.
  {
    std::string refusal;
    if (!exportable_configuration(q, mdp.gamma, eps_bar, refusal)) {
      throw usage_error{"the trained configuration cannot be exported (--epsilon-bar " + a.text("epsilon-bar", "true") +
                        "): " + refusal};
    }
  }
  write_or_throw(out_path(a, "q_hat.csv"), format_q_table(q));
  const std::string provenance = "agent_episodes=" + std::to_string(c.agent_episodes) +
                                 " seed=" + std::to_string(c.seed) + " " + describe(c.walk) +
                                 " epsilon=" + num(epsilon);
  write_or_throw(out_path(a, "q_hat.hpp"), format_firmware_header(q, mdp.gamma, eps_bar, ns, provenance));
  std::printf("epsilon=%.9g epsilon_bar=%.9g bound=%.9g gamma=%.9g\n", epsilon, eps_bar, (1 + mdp.gamma) * eps_bar,
              mdp.gamma);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::fputs(top_usage, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  const std::string sub = argv[1];
  try {
    if (sub == "single") return cmd_single(argc, argv);
    if (sub == "heatmap") return cmd_heatmap(argc, argv);
    if (sub == "merge") return cmd_merge(argc, argv);
    if (sub == "theory") return cmd_theory(argc, argv);
    if (sub == "delay") return cmd_delay(argc, argv);
    if (sub == "epsilon") return cmd_epsilon(argc, argv);
    if (sub == "replay") return cmd_replay(argc, argv);
    if (sub == "train") return cmd_train(argc, argv);
    if (sub == "snapshot") return cli::cmd_snapshot(argc, argv);
    std::fprintf(stderr, "bdd-sim: unknown subcommand '%s'\n%s", cli::shown(sub).c_str(), top_usage);
    return 2;
  } catch (const usage_error& e) {
    // Whatever the message quotes from the command line or a file, the terminal gets no control byte
    // and no megabytes: escaped, and cut at 1000 characters.
    std::string message;
    for (const char c : e.message) {
      if (message.size() >= 1000) {
        message += "...";
        break;
      }
      message +=
          (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) ? cli::shown(std::string(1, c)) : std::string(1, c);
    }
    std::fprintf(stderr, "bdd-sim %s: %s\n", cli::shown(sub).c_str(), message.c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bdd-sim %s: %s\n", sub.c_str(), e.what());
    return 2;
  }
}
