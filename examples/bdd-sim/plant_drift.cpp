// SPDX-License-Identifier: MIT
// bdd-sim plant-drift: the dual safety problem -- no adversary, the plant itself changes after
// training; the detection delay of the sequential and the epoch deviation detector against the
// change's size, and their false alarms on the unchanged plant.

#include <algorithm>
#include <bdd/sim/lqr.hpp>
#include <bdd/sim/parallel.hpp>
#include <bdd/sim/plot.hpp>
#include <bdd/sim/rng.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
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

// "0.005,0.01": positive finite reals, ascending, at most 100 of them.
std::vector<double> real_list(const args& a, const std::string& flag, const std::string& fallback) {
  const std::string text = a.text(flag, fallback);
  std::vector<double> out;
  std::string item;
  std::istringstream in(text);
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(v) || !(v > 0) || v > 10) {
      throw usage_error{"--" + flag + " '" + shown(text) + "': expected sizes in (0, 10], comma-separated"};
    }
    if (!out.empty() && !(v > out.back())) throw usage_error{"--" + flag + " '" + shown(text) + "': sizes must ascend"};
    out.push_back(v);
    if (out.size() > 100) throw usage_error{"--" + flag + ": at most 100 sizes"};
  }
  if (out.empty() || text.back() == ',') throw usage_error{"--" + flag + " '" + shown(text) + "': expected sizes"};
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : (v[h - 1] + v[h]) / 2.0;
}

}  // namespace

int cmd_plant_drift(int argc, char** argv) {
  const args a(argc, argv, 2,
               {"plant",
                "train",
                "trials",
                "detect-steps",
                "change-at",
                "entry",
                "sizes",
                "ramp",
                "window",
                "calibration-steps",
                "bins",
                "exploration",
                "deployment-exploration",
                "iterations",
                "alpha",
                "calibration-alpha",
                "sigma-factor",
                "seed",
                "threads",
                "out-dir"},
               {});
  if (a.help()) {
    std::fputs(help::plant_drift, stdout);
    return 0;
  }
  a.no_positional();
  if (!a.has("plant")) throw usage_error{"--plant: a plant file is needed (examples/lqr/*.lqr)"};
  const std::string plant_path = a.text("plant", "");
  lqr_plant p;
  std::string error;
  if (!read_lqr_plant(plant_path, p, error)) throw usage_error{"--plant: " + error};
  const std::size_t dim = p.n + p.m;
  const std::uint64_t ta = a.count("train", 2000, dim * (dim + 1) / 2 + 1, 1000000);
  const std::uint64_t trials = a.count("trials", 100, 1, 100000);
  const lqr_command_options lqr_options = read_lqr_command_options(a, 20000, 2);
  const lqr_run_options& o = lqr_options.run;
  const double exploration = lqr_options.exploration;
  const unsigned iterations = lqr_options.iterations;
  plant_change change;
  change.at = a.count("change-at", o.detect_steps / 4, 1, o.detect_steps - 1);
  change.ramp = a.count("ramp", 0, 0, 10000000);
  const std::uint64_t window = a.count("window", 2000, 1, 10000000);
  // ROW,COLUMN: two decimal indices (any order: a list flag's would have to ascend)
  const std::string entry = a.text("entry", std::to_string(p.n - 1) + "," + std::to_string(p.n - 1));
  const auto comma = entry.find(',');
  std::uint64_t row = 0, col = 0;
  if (comma == std::string::npos || !parse_decimal(entry.substr(0, comma), row) ||
      !parse_decimal(entry.substr(comma + 1), col) || row >= p.n || col >= p.n) {
    throw usage_error{"--entry '" + shown(entry) + "': expected ROW,COLUMN of A, each below the plant's " +
                      std::to_string(p.n) + " states"};
  }
  change.row = static_cast<std::size_t>(row);
  change.col = static_cast<std::size_t>(col);
  const std::vector<double> sizes = real_list(a, "sizes", "0.002,0.005,0.01,0.02,0.05");
  const std::uint64_t seed = a.count("seed", 1);
  const unsigned threads = static_cast<unsigned>(a.count("threads", 0, 0, 1024));

  // Per trial: one agent and its calibrated monitors; then one stream per size (index 0: the
  // unchanged plant), every size on the same random numbers, so that before t_0 they are one stream.
  const std::size_t ns = sizes.size() + 1;
  std::vector<change_alarms> alarms(trials * ns);
  parallel_for(
      trials, threads,
      [&](std::uint64_t t) {
        rng train_stream(derive_seed(seed, 41, t)), calibration_stream(derive_seed(seed, 42, t));
        const quadratic_q q = train_lqr_agent(p, ta, exploration, iterations, train_stream);
        const lqr_monitor_setup setup = calibrate_lqr_monitor(p, q, o, calibration_stream);
        for (std::size_t s = 0; s < ns; ++s) {
          plant_change c = change;
          c.size = s == 0 ? 0.0 : sizes[s - 1];
          rng stream(derive_seed(seed, 43, t));
          alarms[t * ns + s] = first_alarms(p, q, setup, o, c, window, stream);
        }
      },
      [](std::uint64_t) {});

  std::ostringstream csv;
  csv << "size,detector,trials,p_detect,p_false_alarm,delay,mean_delay\n";
  line_chart delay_chart, detect_chart;
  delay_chart.title = "detection delay after the plant changes at t_0 = " + std::to_string(change.at);
  delay_chart.x_label = "change of A(" + std::to_string(change.row) + "," + std::to_string(change.col) + ") (log)";
  delay_chart.y_label = "median delay, samples (log)";
  delay_chart.log_x = delay_chart.log_y = true;
  detect_chart.title = "P(detect within the run) after the change";
  detect_chart.x_label = delay_chart.x_label;
  detect_chart.y_label = "P(detect)";
  detect_chart.log_x = true;
  const char* const names[2] = {"sequential", "epoch"};
  const char* const colors[2] = {"#1f77b4", "#ff7f0e"};
  for (int m = 0; m < 2; ++m) {
    series delay_line{std::string(names[m]) + (m == 1 ? " (W = " + std::to_string(window) + ")" : ""),
                      {},
                      {},
                      colors[m],
                      false,
                      true};
    series detect_line = delay_line;
    for (std::size_t s = 0; s < ns; ++s) {
      double detected = 0, early = 0;
      std::vector<double> delays;
      for (std::uint64_t t = 0; t < trials; ++t) {
        const change_alarms& c = alarms[t * ns + s];
        const std::uint64_t at = m == 0 ? c.sequential : c.epoch;
        if (at == 0) continue;  // no alarm within the run
        if (s == 0 || at <= change.at) {
          early += 1;  // the unchanged plant's alarms, and any before the change: false alarms
        } else {
          detected += 1;  // the first changed sample is number change.at + 1
          delays.push_back(static_cast<double>(at - change.at));
        }
      }
      double mean_delay = 0;
      for (double d : delays) mean_delay += d / static_cast<double>(delays.size());
      if (delays.empty()) mean_delay = std::nan("");
      const double n = static_cast<double>(trials);
      // the unchanged plant's row: every alarm of the run is a false alarm, none a detection
      const double p_detect = detected / n, p_false = early / n, med = median(delays);
      const double size = s == 0 ? 0.0 : sizes[s - 1];
      csv << num(size) << ',' << names[m] << ',' << trials << ',' << num(p_detect) << ',' << num(p_false) << ','
          << num(med) << ',' << num(mean_delay) << '\n';
      if (s > 0) {
        detect_line.x.push_back(size);
        detect_line.y.push_back(p_detect);
        if (std::isfinite(med)) {
          delay_line.x.push_back(size);
          delay_line.y.push_back(med);
        }
      }
    }
    delay_chart.lines.push_back(delay_line);
    detect_chart.lines.push_back(detect_line);
  }
  write_or_throw(out_path(a, "drift.csv"), csv.str());
  write_or_throw(out_path(a, "drift_delay.svg"), render_svg(delay_chart));
  write_or_throw(out_path(a, "drift_detect.svg"), render_svg(detect_chart));
  std::printf("plant-drift %s: A(%zu,%zu) changed at sample %llu of %llu, %llu trials: drift.csv\n", plant_path.c_str(),
              change.row, change.col, static_cast<unsigned long long>(change.at),
              static_cast<unsigned long long>(o.detect_steps), static_cast<unsigned long long>(trials));
  return 0;
}

}  // namespace cli
