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
  lqr_run_options o;
  o.detect_steps = a.count("detect-steps", 5000, 1, 10000000);
  o.calibration_steps = a.count("calibration-steps", 20000, 100, 10000000);
  o.bins = a.count("bins", 8, 1, 1024);
  if (o.calibration_steps < 2 * o.bins) throw usage_error{"--calibration-steps: at least 2 per bin (--bins)"};
  const double exploration = a.real("exploration", 0.5, 0.0, 1e6);
  o.deployment_exploration = a.real("deployment-exploration", 0.1, 0.0, 1e6);
  const unsigned iterations = static_cast<unsigned>(a.count("iterations", 20, 1, 1000));
  o.alpha = a.real("alpha", 0.05, 1e-12, 0.999999);
  o.calibration_alpha = a.real("calibration-alpha", 0.05, 1e-12, 0.999999);
  o.sigma_factor = a.real("sigma-factor", 1.0, 1e-6, 1e6);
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
  heatmap_chart det, fa;
  det.title = "P(detect), model-free LQR, deviation detector (sequential)";
  fa.title = "P(false alarm), the same monitors on the clean plant";
  for (auto* c : {&det, &fa}) {
    c->x_label = "t_b (adversary's transitions)";
    c->y_label = "t_a (agent's training transitions)";
    c->colorbar_label = c == &det ? "P(detect)" : "P(false alarm)";
    for (auto tb : tb_list) c->x_values.push_back(static_cast<double>(tb));
    for (auto ta : ta_list) c->y_values.push_back(static_cast<double>(ta));
    c->values.assign(na, std::vector<double>(nb, 0.0));
  }
  std::vector<double> drift_by_tb(nb, 0.0);
  for (std::size_t i = 0; i < na; ++i) {
    double false_alarms = 0, unstable = 0, uncalibrated = 0;
    for (std::uint64_t t = 0; t < trials; ++t) {
      const agent_result& r = agents[i * trials + t];
      false_alarms += r.false_alarm ? 1 : 0;
      unstable += r.stable ? 0 : 1;
      uncalibrated += r.setup.valid ? 0 : 1;
    }
    const double p_fa = false_alarms / static_cast<double>(trials);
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
      det.values[i][j] = p_det;
      fa.values[i][j] = p_fa;
      if (i + 1 == na && nd > 0) {  // the drift against t_b at the best-trained agents
        drift_by_tb[j] = rms;
      }
      // the P(detect) = 0.5 crossing along the row, interpolated between the grid's t_b
      if (j > 0 && previous >= 0.5 && p_det < 0.5) {
        const double f = (previous - 0.5) / (previous - p_det);
        det.overlay_x.push_back(det.x_values[j - 1] + f * (det.x_values[j] - det.x_values[j - 1]));
        det.overlay_y.push_back(det.y_values[i]);
      }
      previous = p_det;
      csv << ta_list[i] << ',' << tb_list[j] << ',' << trials << ',' << num(p_det) << ',' << num(p_fa) << ','
          << unstable << ',' << uncalibrated << ',' << num(rms) << '\n';
    }
  }
  det.marker_x = det.overlay_x;
  det.marker_y = det.overlay_y;
  det.overlay_label = "P(detect) = 0.5";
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
  write_or_throw(out_path(a, "lqr_detect.svg"), render_svg(det));
  write_or_throw(out_path(a, "lqr_false_alarm.svg"), render_svg(fa));
  line_chart dc;
  dc.title = "the adversary's drift against t_b (t_a = " + std::to_string(ta_list.back()) + ")";
  dc.x_label = "t_b (log)";
  dc.y_label = "RMS gamma (E_model V(x') - E_plant V(x')) (log)";
  dc.log_x = dc.log_y = true;
  std::vector<double> reference;
  for (double tb : tbs) reference.push_back(drift_by_tb.front() * std::sqrt(tbs.front() / tb));
  dc.lines = {{"drift (slope " + num(slope, "%.2f") + "; " + num(tail_slope, "%.2f") +
                   " from t_b = " + std::to_string(10 * dim) + ")",
               tbs, drift_by_tb, "#1f77b4", false, true},
              {"1/sqrt(t_b)", tbs, reference, "#777", true}};
  write_or_throw(out_path(a, "lqr_drift.svg"), render_svg(dc));
  std::printf(
      "lqr %s: drift against t_b, log-log slope %.3f over every t_b, %.3f over t_b >= %zu (1/sqrt(t_b): -0.5)\n",
      plant_path.c_str(), slope, tail_slope, 10 * dim);
  for (std::size_t i = 0; i < na; ++i) {
    std::printf("t_a = %zu: P(false alarm) %.3f, P(detect) at t_b = %zu: %.3f, at t_b = %zu: %.3f\n", ta_list[i],
                fa.values[i][0], tb_list.front(), det.values[i].front(), tb_list.back(), det.values[i].back());
  }
  return 0;
}

}  // namespace cli
