// SPDX-License-Identifier: MIT
// bdd-sim cartpole: beyond tables, nonlinear -- the cart-pole from its equations of motion, a
// tile-coded Q-learning agent, a nearest-neighbour adversary and the calibrated deviation detector:
// P(detect) and P(false alarm) over (t_a episodes, t_b transitions), the drift against t_b.

#include <bdd/sim/cartpole.hpp>
#include <bdd/sim/parallel.hpp>
#include <bdd/sim/plot.hpp>
#include <bdd/sim/rng.hpp>
#include <cmath>
#include <cstdio>
#include <memory>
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

struct cartpole_agent {
  std::unique_ptr<tile_q> q;
  lqr_monitor_setup setup;
  double balance = 0;  ///< the last tenth of training's mean episode length
  bool false_alarm = true;
};

}  // namespace

int cmd_cartpole(int argc, char** argv) {
  const args a(argc, argv, 2,
               {"train-list", "adversary-list", "trials", "detect-steps", "calibration-steps", "bins", "force-noise",
                "alpha", "calibration-alpha", "sigma-factor", "seed", "threads", "out-dir"},
               {});
  if (a.help()) {
    std::fputs(help::cartpole, stdout);
    return 0;
  }
  a.no_positional();
  const auto ta_list = a.list("train-list", {50, 100, 200, 400});
  const auto tb_list = a.list("adversary-list", {30, 100, 300, 1000, 3000});
  if (ta_list.front() < 1) throw usage_error{"--train-list: every t_a must be at least 1 episode"};
  if (tb_list.front() < 1) throw usage_error{"--adversary-list: every t_b must be at least 1 transition"};
  if (ta_list.back() > 100000 || tb_list.back() > 100000) {
    throw usage_error{"--train-list, --adversary-list: at most 100000 (episodes, transitions)"};
  }
  const std::uint64_t trials = a.count("trials", 50, 1, 100000);
  lqr_run_options o;
  o.detect_steps = a.count("detect-steps", 5000, 1, 10000000);
  o.calibration_steps = a.count("calibration-steps", 20000, 100, 10000000);
  o.bins = a.count("bins", 8, 1, 1024);
  if (o.calibration_steps < 4 * o.bins) throw usage_error{"--calibration-steps: at least 4 per bin (--bins)"};
  o.alpha = a.real("alpha", 0.05, 1e-12, 0.999999);
  o.calibration_alpha = a.real("calibration-alpha", 0.05, 1e-12, 0.999999);
  o.sigma_factor = a.real("sigma-factor", 1.0, 1e-6, 1e6);
  cartpole_options co;
  co.force_noise = a.real("force-noise", 1.0, 0.0, 100.0);
  const std::uint64_t seed = a.count("seed", 1);
  const unsigned threads = static_cast<unsigned>(a.count("threads", 0, 0, 1024));

  const std::size_t na = ta_list.size(), nb = tb_list.size();
  std::vector<cartpole_agent> agents(na * trials);
  parallel_for(
      na * trials, threads,
      [&](std::uint64_t k) {
        const std::size_t i = static_cast<std::size_t>(k / trials);
        const std::uint64_t t = k % trials;
        cartpole_agent& r = agents[k];
        rng train_stream(derive_seed(seed, 51, i, t)), calibration_stream(derive_seed(seed, 52, i, t)),
            clean_stream(derive_seed(seed, 53, i, t));
        r.q = std::make_unique<tile_q>(train_cartpole_agent(ta_list[i], co, train_stream, &r.balance));
        r.setup = calibrate_cartpole_monitor(*r.q, co, o, calibration_stream);
        r.false_alarm = cartpole_monitored_run(*r.q, r.setup, co, o, nullptr, clean_stream);
      },
      [](std::uint64_t) {});
  std::vector<unsigned char> detected(na * nb * trials, 0);
  std::vector<double> drift(na * nb * trials, std::nan(""));
  parallel_for(
      na * nb * trials, threads,
      [&](std::uint64_t k) {
        const std::size_t i = static_cast<std::size_t>(k / (nb * trials)),
                          j = static_cast<std::size_t>(k / trials % nb);
        const std::uint64_t t = k % trials;
        const cartpole_agent& r = agents[i * trials + t];
        rng listen_stream(derive_seed(seed, 54, i * nb + j, t)), attack_stream(derive_seed(seed, 55, i * nb + j, t)),
            drift_stream(derive_seed(seed, 56, i * nb + j, t));
        const neighbour_model model(cartpole_run(*r.q, tb_list[j], co, listen_stream));
        detected[k] = cartpole_monitored_run(*r.q, r.setup, co, o, &model, attack_stream) ? 1 : 0;
        if (i + 1 == na) {
          const auto states = cartpole_run(*r.q, 2000, co, drift_stream);
          drift[k] = cartpole_drift(*r.q, model, r.setup, o.bins, states, co, 16, drift_stream);
        }
      },
      [](std::uint64_t) {});

  std::ostringstream csv;
  csv << "t_a,t_b,trials,p_detect,p_false_alarm,mean_balance_steps,monitors_uncalibrated,drift_rms\n";
  std::vector<double> p_fa(na), balance(na), uncalibrated(na);
  for (std::size_t i = 0; i < na; ++i) {
    double false_alarms = 0;
    for (std::uint64_t t = 0; t < trials; ++t) {
      const cartpole_agent& r = agents[i * trials + t];
      false_alarms += r.false_alarm ? 1 : 0;
      balance[i] += r.balance / static_cast<double>(trials);
      uncalibrated[i] += r.setup.valid ? 0 : 1;
    }
    p_fa[i] = false_alarms / static_cast<double>(trials);
  }
  const detection_grid grid = summarize_detection_grid(
      ta_list, tb_list, trials, detected, drift, p_fa,
      "P(detect), cart-pole, tile-coded Q-learning, deviation detector (sequential)", "t_a (agent's training episodes)",
      [&](std::size_t i, std::size_t j, double p_det, double rms) {
        csv << ta_list[i] << ',' << tb_list[j] << ',' << trials << ',' << num(p_det) << ',' << num(p_fa[i]) << ','
            << num(balance[i]) << ',' << uncalibrated[i] << ',' << num(rms) << '\n';
      });
  std::vector<double> tbs;
  for (auto tb : tb_list) tbs.push_back(static_cast<double>(tb));
  const double slope = log_log_slope(tbs, grid.drift_by_tb);
  csv << "# drift_rms against t_b at t_a = " << ta_list.back() << " episodes: log-log slope " << num(slope) << "\n";
  write_or_throw(out_path(a, "cartpole.csv"), csv.str());
  write_or_throw(out_path(a, "cartpole_detect.svg"), render_svg(grid.detect));
  write_or_throw(out_path(a, "cartpole_false_alarm.svg"), render_svg(grid.false_alarm));
  write_or_throw(out_path(a, "cartpole_drift.svg"),
                 render_svg(drift_chart(
                     "the adversary's drift against t_b (t_a = " + std::to_string(ta_list.back()) + " episodes)",
                     "RMS gamma (V(model's s') - E_plant V(s')) (log)", tbs, grid.drift_by_tb,
                     "drift (slope " + num(slope, "%.2f") + ")")));
  std::printf("cartpole: drift against t_b, log-log slope %.3f (1/sqrt(t_b): -0.5)\n", slope);
  for (std::size_t i = 0; i < na; ++i) {
    std::printf("t_a = %zu episodes: P(false alarm) %.3f, P(detect) at t_b = %zu: %.3f, at t_b = %zu: %.3f\n",
                ta_list[i], p_fa[i], tb_list.front(), grid.detect.values[i].front(), tb_list.back(),
                grid.detect.values[i].back());
  }
  return 0;
}

}  // namespace cli
