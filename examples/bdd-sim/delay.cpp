// SPDX-License-Identifier: MIT
// bdd-sim delay: late and intermittent attacks: detection against the lag and the fraction.

#include <algorithm>
#include <bdd/sim/experiment.hpp>
#include <bdd/sim/mdp.hpp>
#include <bdd/sim/montecarlo.hpp>
#include <bdd/sim/plot.hpp>
#include <cstdio>
#include <sstream>
#include <string>

#include "args.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "help_texts.hpp"

namespace cli {

using namespace bdd::sim;

int cmd_delay(int argc, char** argv) {
  const auto parsed = experiment_command(
      argc, argv, {"trials", "lags", "horizon", "fractions"}, help::delay,
      {{"attack", "mode", "detect-steps"},
       "it sets the attack (async:LAG, intermittent:NU), the modes and the run lengths (--lags, --horizon)"});
  if (!parsed) return 0;  // --help
  const args& a = *parsed;
  experiment_config c = read_config_at(a, {20, 2});
  const std::uint64_t trials = a.count("trials", 50, 1, 1000000);
  const auto lags = a.list("lags", {0, 5000, 20000, 50000, 100000});
  const std::uint64_t horizon = a.count("horizon", 20000, 1, 100000000);
  const auto fractions = a.list("fractions", {10, 25, 50, 100});
  for (auto f : fractions) {
    if (f == 0 || f > 100) throw usage_error{"--fractions: percentages between 1 and 100"};
  }
  if (c.sequential.epoch_length == 0) c.sequential.epoch_length = std::max<std::uint64_t>(1, horizon / 2);
  const finite_mdp mdp = make_mdp(c);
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

}  // namespace cli
