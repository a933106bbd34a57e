// SPDX-License-Identifier: MIT
// bdd-sim min-samples: how the latch's first test (min_samples) trades false alarms against detection.
#include <bdd/sim/montecarlo.hpp>
#include <bdd/sim/plot.hpp>
#include <bdd/sim/roc.hpp>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "args.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "help_texts.hpp"

namespace cli {

using namespace bdd::sim;

int cmd_min_samples(int argc, char** argv) {
  min_samples_request rq;
  const auto parsed = point_study_command(argc, argv, {"trials", "min-samples"}, help::min_samples,
                                          "it runs paper and sequential mode, in double", rq, 1);
  if (!parsed) return 0;  // --help
  const args& a = *parsed;
  for (const std::size_t m : a.list("min-samples", {1, 10, 100, 300, 1000, 3000, 10000})) {
    if (m == 0) throw usage_error{"--min-samples: every value at least 1"};
    rq.min_samples.push_back(m);
  }
  const std::vector<min_samples_row> rows = run_min_samples(rq);

  std::ostringstream csv;
  csv << "mode,min_samples,trials,p_false_alarm,p_false_alarm_low,p_false_alarm_high,p_detect,p_detect_low,"
         "p_detect_high\n";
  line_chart chart;
  chart.title = "Latched alarm by t_c = " + std::to_string(rq.base.detect_steps) +
                " against min_samples (t_a = " + std::to_string(rq.base.agent_episodes) +
                ", t_b = " + std::to_string(rq.base.adversary_episodes) + ", " + std::to_string(rq.trials) + " trials)";
  chart.x_label = "min_samples (the t_c of the latch's first test)";
  chart.y_label = "probability";
  chart.log_x = true;
  series paper_fa{"paper: P(false alarm)", {}, {}, "#2ca02c", true, false},
      paper_det{"paper: P(detect)", {}, {}, "#2ca02c", false, false},
      seq_fa{"sequential: P(false alarm)", {}, {}, "#1f77b4", true, false},
      seq_det{"sequential: P(detect)", {}, {}, "#1f77b4", false, false};
  for (const min_samples_row& r : rows) {
    const double n = static_cast<double>(r.trials);
    const double fa = static_cast<double>(r.false_alarms) / n, det = static_cast<double>(r.detections) / n;
    const interval wf = wilson(r.false_alarms, r.trials), wd = wilson(r.detections, r.trials);
    csv << to_string(r.mode) << ',' << r.min_samples << ',' << r.trials << ',' << num(fa) << ',' << num(wf.low) << ','
        << num(wf.high) << ',' << num(det) << ',' << num(wd.low) << ',' << num(wd.high) << '\n';
    const bool paper = r.mode == detection_mode::paper;
    for (series* s : {paper ? &paper_fa : &seq_fa, paper ? &paper_det : &seq_det}) {
      s->x.push_back(static_cast<double>(r.min_samples));
      s->y.push_back(s == &paper_fa || s == &seq_fa ? fa : det);
    }
    std::printf("mode=%s min_samples=%llu p_false_alarm=%.3f p_detect=%.3f\n", to_string(r.mode),
                static_cast<unsigned long long>(r.min_samples), fa, det);
  }
  chart.lines = {paper_det, paper_fa, seq_det, seq_fa};
  write_or_throw(out_path(a, "min_samples.csv"), csv.str());
  write_or_throw(out_path(a, "min_samples.svg"), render_svg(chart));
  return 0;
}

}  // namespace cli
