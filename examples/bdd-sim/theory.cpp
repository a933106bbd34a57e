// SPDX-License-Identifier: MIT
// bdd-sim theory: the empirical BDPM against the theorems' limits, the drift against t_b.

#include <algorithm>
#include <bdd/sim/experiment.hpp>
#include <bdd/sim/mdp.hpp>
#include <bdd/sim/plot.hpp>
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

namespace {}  // namespace

int cmd_theory(int argc, char** argv) {
  const auto parsed = experiment_command(
      argc, argv, {"trials", "detect-list", "adversary-list"}, help::theory,
      {{"detect-steps", "attack", "epsilon-bar", "mode", "alpha", "sigma", "epoch-length"},
       "it runs Algorithm 1's statistics at each t_c of --detect-list, clean and under a synchronous attack"});
  if (!parsed) return 0;  // --help
  const args& a = *parsed;
  experiment_config c = read_config_at(a, {20, 2});
  const auto tc_list = a.list("detect-list", {1000, 10000, 100000, 1000000});
  const auto tb_list = a.list("adversary-list", {1, 2, 5, 10, 20, 50, 100});
  // the slopes are fitted in log-log: a zero has no logarithm
  if (tc_list.front() == 0) throw usage_error{"--detect-list: every t_c must be at least 1"};
  if (tb_list.front() == 0) throw usage_error{"--adversary-list: every t_b must be at least 1"};
  const std::uint64_t trials = a.count("trials", 8, 1, 100000);
  const finite_mdp mdp = make_mdp(c);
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
      const double ec = max_error_over_kept(clean, lim.secure), ea = max_error_over_kept(attacked, lim.attacked);
      for (std::size_t i = 0; i < lim.secure.size(); ++i) {
        if (k + 1 == tc_list.size() && t == 0) {
          cells << t << ',' << tc_list[k] << ',' << i / mdp.actions << ',' << i % mdp.actions << ',' << clean.visits[i]
                << ',' << num(clean.means[i]) << ',' << num(lim.secure[i]) << ',' << attacked.visits[i] << ','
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
  const double slope_clean = log_log_slope(tcs, err_clean), slope_attack = log_log_slope(tcs, err_attack);
  std::ostringstream tc_csv;
  tc_csv << "t_c,max_error_no_attack,max_error_attack\n";
  for (std::size_t k = 0; k < tcs.size(); ++k)
    tc_csv << tcs[k] << ',' << num(err_clean[k]) << ',' << num(err_attack[k]) << '\n';
  tc_csv << "# log-log slopes: no attack " << num(slope_clean) << ", attack " << num(slope_attack)
         << " (expected -0.5)\n";
  write_or_throw(out_path(a, "theory_tc.csv"), tc_csv.str());
  std::printf("BDPM error vs t_c: log-log slope %.3f without attack, %.3f under attack (LLN rate: -0.5)\n", slope_clean,
              slope_attack);
  line_chart tc_chart = log_log_chart("max |BDPM - theorem limit| over kept cells vs t_c", "t_c (log)", "error (log)");
  tc_chart.lines = {{"no attack vs Theorem 1 (slope " + num(slope_clean, "%.2f") + ")", tcs, err_clean, "#1f77b4"},
                    {"attack vs Theorem 3 (slope " + num(slope_attack, "%.2f") + ")", tcs, err_attack, "#ff7f0e"},
                    root_rate_reference("1/sqrt(t_c)", tcs, err_clean.front())};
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
        if (mdp.absorbing[i / mdp.actions]) continue;  // edges are never left in restart mode: never estimated
        sq += d.drift[i] * d.drift[i];
        ++n;
      }
      total += std::sqrt(sq / static_cast<double>(n)) / static_cast<double>(trials);
    }
    tbs.push_back(static_cast<double>(tb_list[k]) * static_cast<double>(c.walk.episode_length));
    drift.push_back(total);
  }
  const double slope_tb = log_log_slope(tbs, drift);
  std::ostringstream tb_csv;
  tb_csv << "t_b,rms_drift\n";
  for (std::size_t k = 0; k < tbs.size(); ++k) tb_csv << tbs[k] << ',' << num(drift[k]) << '\n';
  tb_csv << "# log-log slope " << num(slope_tb) << " (Theorem 7: -0.5)\n";
  write_or_throw(out_path(a, "theory_tb.csv"), tb_csv.str());
  std::printf("adversary drift vs t_b: log-log slope %.3f (Theorem 7: -0.5)\n", slope_tb);
  line_chart tb_chart = log_log_chart("adversary's value drift |p~ (r + gamma v)| (RMS over interior cells) vs t_b",
                                      "t_b samples (log)", "drift (log)");
  tb_chart.lines = {{"drift (slope " + num(slope_tb, "%.2f") + ")", tbs, drift, "#d62728"},
                    root_rate_reference("1/sqrt(t_b)", tbs, drift.front())};
  write_or_throw(out_path(a, "theory_tb.svg"), render_svg(tb_chart));
  return 0;
}

}  // namespace cli
