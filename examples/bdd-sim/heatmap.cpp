// SPDX-License-Identifier: MIT
// bdd-sim heatmap: the Monte Carlo grid (Fig. 3), its shards and their merge.
#include <unistd.h>

#include <algorithm>
#include <bdd/config.hpp>
#include <bdd/sim/experiment.hpp>
#include <bdd/sim/io.hpp>
#include <bdd/sim/mdp_file.hpp>
#include <bdd/sim/montecarlo.hpp>
#include <bdd/sim/plot.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "args.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "help_texts.hpp"

namespace cli {

using namespace bdd::sim;

namespace {

void draw_heatmaps(const cli::args& a, const std::vector<point_result>& points, const std::vector<std::size_t>& agent,
                   const std::vector<std::size_t>& adversary, const std::string& subtitle) {
  const point_index index(points);
  auto find = [&](std::size_t x, std::size_t y) { return index.find(x, y); };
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

}  // namespace

int cmd_heatmap(int argc, char** argv) {
  const auto parsed = experiment_command(argc, argv, {"trials", "threads", "shard", "shard-out"}, help::heatmap);
  if (!parsed) return 0;  // --help
  const args& a = *parsed;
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
        !cli::parse_decimal(s.substr(slash + 1), count) || count == 0 || index >= count || count > max_shards) {
      throw usage_error{"--shard '" + cli::shown(s) +
                        "': expected I/N with 0 <= I < N <= " + std::to_string(max_shards)};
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
    // Workers report as they finish, not in order: a count below one already shown is late news,
    // and showing it would repeat a step (the lines are then at most 11, whatever the timing).
    const std::uint64_t step = tty ? done * 100 / total : done * 10 / total;
    if (last_shown != UINT64_MAX && step <= last_shown) return;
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
                                a.canonical({"shard", "shard-out", "threads", "out-dir"}) +
                                (rq.base.model ? "mdp content:\n" + format_mdp(*rq.base.model, "") : "");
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
  if (rq.base.model) subtitle = std::filesystem::path(rq.base.model_name).filename().string() + ", " + subtitle;
  draw_heatmaps(a, points, rq.agent_episodes, rq.adversary_episodes, "(" + subtitle + ")");
  return 0;
}

int cmd_merge(int argc, char** argv) {
  cli::args a(argc, argv, 2, {"out-dir"}, {});
  if (a.help() || a.positional().empty()) {
    std::fputs(help::merge, stdout);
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
  grid_axes(merged, agent, adversary);
  write_or_throw(out_path(a, "merged.csv"), format_points(merged));
  draw_heatmaps(a, merged, agent, adversary, "(merged)");
  return 0;
}

}  // namespace cli
