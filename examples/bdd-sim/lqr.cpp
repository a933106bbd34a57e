// SPDX-License-Identifier: MIT
// bdd-sim lqr: beyond tables -- a model-free LQR agent, a least-squares adversary and the deviation
// detector, P(detect) and P(false alarm) over (t_a, t_b) and the adversary's drift against t_b.

#include <bdd/sim/lqr.hpp>
#include <bdd/sim/parallel.hpp>
#include <bdd/sim/plot.hpp>
#include <bdd/sim/rng.hpp>
#include <cmath>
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

namespace {

// Per (t_a, trial): the agent, its monitor and the clean run's verdict.
struct agent_result {
  quadratic_q q;
  lqr_monitor_setup setup;
  bool stable = false, false_alarm = true;
};

}  // namespace

int cmd_lqr(int argc, char** argv) {
  const args a(argc, argv, 2,
               {"plant", "train-list", "adversary-list", "trials", "detect-steps", "calibration-steps", "bins",
                "exploration", "deployment-exploration", "iterations", "alpha", "calibration-alpha", "sigma-factor",
                "seed", "threads", "out-dir"},
               {});
  if (a.help()) {
    std::fputs(help::lqr, stdout);
    return 0;
  }
  a.no_positional();
  if (!a.has("plant")) throw usage_error{"--plant: a plant file is needed (examples/lqr/*.lqr)"};
  const std::string plant_path = a.text("plant", "");
  lqr_plant p;
  std::string error;
  if (!read_lqr_plant(plant_path, p, error)) throw usage_error{"--plant: " + error};
  const auto ta_list = a.list("train-list", {100, 200, 500, 1000, 2000, 5000});
  const auto tb_list = a.list("adversary-list", {10, 20, 50, 100, 200, 500, 1000, 2000});
  const std::size_t dim = p.n + p.m;
  if (ta_list.front() < dim * (dim + 1) / 2 + 1) {
    throw usage_error{"--train-list: every t_a must be at least " + std::to_string(dim * (dim + 1) / 2 + 1) +
                      ", the agent's feature count for this plant"};
  }
  if (tb_list.front() < dim + 2) {
    throw usage_error{"--adversary-list: every t_b must be at least " + std::to_string(dim + 2) +
                      " (states + inputs + 2), for the adversary's regression and its noise estimate"};
  }
  if (ta_list.back() > 1000000 || tb_list.back() > 1000000) {
    throw usage_error{"--train-list, --adversary-list: at most 1000000 transitions"};
  }
  const std::uint64_t trials = a.count("trials", 100, 1, 100000);
  const lqr_command_options lqr_options = read_lqr_command_options(a, 5000, 1);
  const lqr_run_options& o = lqr_options.run;
  const double exploration = lqr_options.exploration;
  const unsigned iterations = lqr_options.iterations;
  const std::uint64_t seed = a.count("seed", 1);
  const unsigned threads = static_cast<unsigned>(a.count("threads", 0, 0, 1024));

  // Phase 1, per (t_a, trial): train, check stability, calibrate, a clean monitored run.
  const std::size_t na = ta_list.size(), nb = tb_list.size();
  std::vector<agent_result> agents(na * trials);
  parallel_for(
      na * trials, threads,
      [&](std::uint64_t k) {
        const std::size_t i = static_cast<std::size_t>(k / trials);
        const std::uint64_t t = k % trials;
        agent_result& r = agents[k];
        rng train_stream(derive_seed(seed, 31, i, t)), calibration_stream(derive_seed(seed, 32, i, t)),
            clean_stream(derive_seed(seed, 33, i, t));
        r.q = train_lqr_agent(p, ta_list[i], exploration, iterations, train_stream);
        r.stable = r.q.valid && closed_loop_stable(p, r.q.K);
        r.setup = calibrate_lqr_monitor(p, r.q, o, calibration_stream);
        r.false_alarm = monitored_run(p, r.q, r.setup, o, nullptr, clean_stream);
      },
      [](std::uint64_t) {});

  // Phase 2, per (t_a, t_b, trial): eavesdrop, fit, attack; the drift of the fitted model.
  std::vector<unsigned char> detected(na * nb * trials, 0);
  std::vector<double> drift(na * nb * trials, std::nan(""));
  parallel_for(
      na * nb * trials, threads,
      [&](std::uint64_t k) {
        const std::size_t i = static_cast<std::size_t>(k / (nb * trials)),
                          j = static_cast<std::size_t>(k / trials % nb);
        const std::uint64_t t = k % trials;
        const agent_result& r = agents[i * trials + t];
        rng listen_stream(derive_seed(seed, 34, i * nb + j, t)), attack_stream(derive_seed(seed, 35, i * nb + j, t)),
            drift_stream(derive_seed(seed, 36, i, t));
        const auto seen = eavesdrop(p, r.q, tb_list[j], o.deployment_exploration, listen_stream);
        const linear_model model = fit_linear_model(seen, p.n, p.m);
        detected[k] = monitored_run(p, r.q, r.setup, o, &model, attack_stream) ? 1 : 0;
        if (r.q.valid && model.valid) {
          const auto states = eavesdrop(p, r.q, 1000, o.deployment_exploration, drift_stream);
          drift[k] = lqr_drift(p, r.q, model, states);
        }
      },
      [](std::uint64_t) {});

  // The table: a row per (t_a, t_b).
  std::ostringstream csv;
  csv << "t_a,t_b,trials,p_detect,p_false_alarm,agents_unstable,monitors_uncalibrated,drift_rms\n";
  std::vector<double> p_fa(na), unstable(na), uncalibrated(na);
  for (std::size_t i = 0; i < na; ++i) {
    double false_alarms = 0;
    for (std::uint64_t t = 0; t < trials; ++t) {
      const agent_result& r = agents[i * trials + t];
      false_alarms += r.false_alarm ? 1 : 0;
      unstable[i] += r.stable ? 0 : 1;
      uncalibrated[i] += r.setup.valid ? 0 : 1;
    }
    p_fa[i] = false_alarms / static_cast<double>(trials);
  }
  const detection_grid grid = summarize_detection_grid(
      ta_list, tb_list, trials, detected, drift, p_fa, "P(detect), model-free LQR, deviation detector (sequential)",
      "t_a (agent's training transitions)", [&](std::size_t i, std::size_t j, double p_det, double rms) {
        csv << ta_list[i] << ',' << tb_list[j] << ',' << trials << ',' << num(p_det) << ',' << num(p_fa[i]) << ','
            << unstable[i] << ',' << uncalibrated[i] << ',' << num(rms) << '\n';
      });
  const std::vector<double>& drift_by_tb = grid.drift_by_tb;
  std::vector<double> tbs;
  for (auto tb : tb_list) tbs.push_back(static_cast<double>(tb));
  const double slope = log_log_slope(tbs, drift_by_tb);
  // and over the t_b where the regression is well determined (at least 10 samples a regressor)
  std::vector<double> tail_tb, tail_drift;
  for (std::size_t j = 0; j < nb; ++j) {
    if (tbs[j] >= 10.0 * static_cast<double>(dim)) {
      tail_tb.push_back(tbs[j]);
      tail_drift.push_back(drift_by_tb[j]);
    }
  }
  const double tail_slope = log_log_slope(tail_tb, tail_drift);
  csv << "# drift_rms against t_b at t_a = " << ta_list.back() << ": log-log slope " << num(slope)
      << " over every t_b, " << num(tail_slope) << " over t_b >= " << 10 * dim
      << " (Theorem 7's rate for tables: -0.5)\n";
  write_or_throw(out_path(a, "lqr.csv"), csv.str());
  write_or_throw(out_path(a, "lqr_detect.svg"), render_svg(grid.detect));
  write_or_throw(out_path(a, "lqr_false_alarm.svg"), render_svg(grid.false_alarm));
  const line_chart dc = drift_chart("the adversary's drift against t_b (t_a = " + std::to_string(ta_list.back()) + ")",
                                    "RMS gamma (E_model V(x') - E_plant V(x')) (log)", tbs, drift_by_tb,
                                    "drift (slope " + num(slope, "%.2f") + "; " + num(tail_slope, "%.2f") +
                                        " from t_b = " + std::to_string(10 * dim) + ")");
  write_or_throw(out_path(a, "lqr_drift.svg"), render_svg(dc));
  std::printf(
      "lqr %s: drift against t_b, log-log slope %.3f over every t_b, %.3f over t_b >= %zu (1/sqrt(t_b): -0.5)\n",
      plant_path.c_str(), slope, tail_slope, 10 * dim);
  for (std::size_t i = 0; i < na; ++i) {
    std::printf("t_a = %zu: P(false alarm) %.3f, P(detect) at t_b = %zu: %.3f, at t_b = %zu: %.3f\n", ta_list[i],
                p_fa[i], tb_list.front(), grid.detect.values[i].front(), tb_list.back(), grid.detect.values[i].back());
  }
  return 0;
}

}  // namespace cli
