// SPDX-License-Identifier: MIT
// bdd-sim roc: detection against false alarms for BDD's three modes and two CUSUM baselines.
#include <algorithm>
#include <bdd/sim/montecarlo.hpp>
#include <bdd/sim/plot.hpp>
#include <bdd/sim/roc.hpp>
#include <cmath>
#include <cstdio>
#include <iterator>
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

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : (v[h - 1] + v[h]) / 2;
}
double mean(const std::vector<double>& v) {
  double s = 0;
  for (const double d : v) s += d;
  return v.empty() ? NAN : s / static_cast<double>(v.size());
}

}  // namespace

int cmd_roc(int argc, char** argv) {
  roc_request rq;
  const auto parsed =
      point_study_command(argc, argv, {"trials", "false-alarm"}, help::roc, "it runs every mode, in double", rq, 2);
  if (!parsed) return 0;  // --help
  const args& a = *parsed;
  rq.false_alarm_rate = a.real("false-alarm", 0.05, 0.0, 0.5);
  const roc_study study = run_roc(rq);

  std::ostringstream curves, summary;
  curves << "detector,threshold,p_false_alarm,p_false_alarm_low,p_false_alarm_high,p_detect,p_detect_low,"
            "p_detect_high,auc\n";
  summary << "detector,auc,false_alarm_target,threshold,trials,p_false_alarm,p_detect,p_detect_low,p_detect_high,"
             "alarms_before_attack,median_delay,mean_delay\n";
  line_chart chart;
  chart.title = "ROC, t_a = " + std::to_string(rq.base.agent_episodes) +
                " episodes, t_b = " + std::to_string(rq.base.adversary_episodes) + ", " + rq.base.attack.describe() +
                ", " + std::to_string(rq.trials) + " trials";
  chart.x_label = "P(false alarm) on the clean streams";
  chart.y_label = "P(detect) on the attacked streams";
  const char* colours[] = {"#2ca02c", "#1f77b4", "#d62728", "#c5b0d5", "#a55194",
                           "#9467bd", "#ffbb78", "#e6550d", "#ff7f0e"};  // CUSUMs: k = 0, xi / 2, xi, lighter to darker
  static_assert(std::size(colours) == std::size(roc_detectors));
  std::size_t colour = 0;
  for (const roc_result& r : study.detectors) {
    series line{std::string(to_string(r.detector)) + " (AUC " + num(r.auc, "%.3f") + ")", {}, {}, colours[colour++]};
    band shade{{}, {}, {}, line.color};
    for (const roc_point& p : r.curve) {
      curves << to_string(r.detector) << ',' << num(p.threshold) << ',' << num(p.p_false_alarm) << ','
             << num(p.false_alarm.low) << ',' << num(p.false_alarm.high) << ',' << num(p.p_detect) << ','
             << num(p.detect.low) << ',' << num(p.detect.high) << ',' << num(r.auc) << '\n';
      line.x.push_back(p.p_false_alarm);
      line.y.push_back(p.p_detect);
      shade.x.push_back(p.p_false_alarm);
      shade.low.push_back(p.detect.low);
      shade.high.push_back(p.detect.high);
    }
    chart.lines.push_back(line);
    chart.bands.push_back(shade);
    const double n = static_cast<double>(study.trials);
    const interval d = wilson(r.detections, study.trials);
    summary << to_string(r.detector) << ',' << num(r.auc) << ',' << num(rq.false_alarm_rate) << ',' << num(r.threshold)
            << ',' << study.trials << ',' << num(static_cast<double>(r.false_alarms) / n) << ','
            << num(static_cast<double>(r.detections) / n) << ',' << num(d.low) << ',' << num(d.high) << ','
            << r.early_alarms << ',' << num(median(r.delays)) << ',' << num(mean(r.delays)) << '\n';
    std::printf("%-15s auc=%.4f threshold=%s p_false_alarm=%.3f p_detect=%.3f median_delay=%s\n", to_string(r.detector),
                r.auc, num(r.threshold).c_str(), static_cast<double>(r.false_alarms) / n,
                static_cast<double>(r.detections) / n, num(median(r.delays)).c_str());
  }
  series chance{"chance", {0.0, 1.0}, {0.0, 1.0}, "#999999", true, false};
  chart.lines.push_back(chance);
  write_or_throw(out_path(a, "roc.csv"), curves.str());
  write_or_throw(out_path(a, "roc_summary.csv"), summary.str());
  write_or_throw(out_path(a, "roc.svg"), render_svg(chart));
  return 0;
}

}  // namespace cli
