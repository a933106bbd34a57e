// SPDX-License-Identifier: MIT
// bdd-sim single: one instance with and without attack (the paper's Fig. 2).

#include <bdd/sim/experiment.hpp>
#include <bdd/sim/mdp.hpp>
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

int cmd_single(int argc, char** argv) {
  const auto parsed = experiment_command(argc, argv, {}, help::single);
  if (!parsed) return 0;  // --help
  const args& a = *parsed;
  experiment_config c = read_config_at(a, {5, 1});
  const finite_mdp mdp = make_mdp(c);
  const optimal_values opt = value_iteration(mdp);
  trial_options o;
  o.trace_points = 160;
  o.keep_tables = true;
  const trial_result r = run_trial(c, mdp, opt, 0, o);
  const double nu = c.attack.attack_fraction(c.detect_steps);
  std::printf("model: %s\n", describe_plant(c).c_str());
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

}  // namespace cli
