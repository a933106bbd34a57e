// SPDX-License-Identifier: MIT
// bdd-sim epsilon: a bootstrap epsilon_bar from the training data alone.

#include <bdd/sim/experiment.hpp>
#include <bdd/sim/mdp.hpp>
#include <bdd/sim/montecarlo.hpp>
#include <cstdio>
#include <sstream>

#include "args.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "help_texts.hpp"

namespace cli {

using namespace bdd::sim;

int cmd_epsilon(int argc, char** argv) {
  const auto parsed = experiment_command(argc, argv, {"trials"}, help::epsilon);
  if (!parsed) return 0;  // --help
  const args& a = *parsed;
  experiment_config c = read_config(a);
  if (!a.has("epsilon-bar")) {
    c.epsilon_bar.type = epsilon_bar_policy::kind::bootstrap;
    c.epsilon_bar.value = 0.9;
    c.epsilon_bar.resamples = 20;
  }
  if (c.epsilon_bar.type != epsilon_bar_policy::kind::bootstrap)
    throw usage_error{"epsilon compares a bootstrap --epsilon-bar"};
  const auto agents = a.list("agent-episodes", {5, 10, 20, 30});
  const std::size_t b = a.one_of_list("adversary-episodes", 2);
  const std::uint64_t trials = a.count("trials", 100, 1, 1000000);
  const finite_mdp mdp = make_mdp(c);
  const optimal_values opt = value_iteration(mdp);
  const plant truth(mdp, c.walk);
  std::ostringstream csv;
  csv << "agent_episodes,trials,coverage,coverage_low,coverage_high,mean_true_epsilon,mean_bootstrap_epsilon_bar,"
         "p_detect_oracle,p_false_alarm_oracle,p_detect_bootstrap,p_false_alarm_bootstrap\n";
  for (std::size_t agent : agents) {
    std::uint64_t covered = 0, d_oracle = 0, fa_oracle = 0, d_boot = 0, fa_boot = 0;
    double sum_true = 0, sum_boot = 0;
    for (std::uint64_t t = 0; t < trials; ++t) {
      experiment_config ca = c;
      ca.agent_episodes = agent;
      ca.adversary_episodes = b;
      const trial_setup setup = prepare_trial(ca, truth, opt, t);
      const auto& q_hat = setup.learner.q();
      const double truth_eps = setup.epsilon;
      const double boot = setup.epsilon_bar;
      covered += boot >= truth_eps ? 1u : 0u;
      sum_true += truth_eps;
      sum_boot += boot;
      const plant& spoof = setup.spoof;
      for (int which = 0; which < 2; ++which) {
        detection_request rq = make_request(c, truth, which == 0 ? truth_eps : boot);
        rng g1(clean_stream(c.seed, agent, t)), g2(attack_stream(c.seed, agent, b, t));
        const bool fa = run_detection(rq, q_hat, g1).breach;
        rq.spoof = &spoof;
        rq.schedule = c.attack;
        const bool det = run_detection(rq, q_hat, g2).breach;
        (which == 0 ? fa_oracle : fa_boot) += fa ? 1u : 0u;
        (which == 0 ? d_oracle : d_boot) += det ? 1u : 0u;
      }
    }
    const double n = static_cast<double>(trials);
    const interval w = wilson(covered, trials);
    csv << agent << ',' << trials << ',' << num(static_cast<double>(covered) / n) << ',' << num(w.low) << ','
        << num(w.high) << ',' << num(sum_true / n) << ',' << num(sum_boot / n) << ','
        << num(static_cast<double>(d_oracle) / n) << ',' << num(static_cast<double>(fa_oracle) / n) << ','
        << num(static_cast<double>(d_boot) / n) << ',' << num(static_cast<double>(fa_boot) / n) << '\n';
    std::printf(
        "agent_episodes=%zu coverage=%.3f [%.3f, %.3f] mean_epsilon=%.4g mean_bootstrap=%.4g | oracle: "
        "P_D=%.3f P_FA=%.3f | bootstrap: P_D=%.3f P_FA=%.3f\n",
        agent, static_cast<double>(covered) / n, w.low, w.high, sum_true / n, sum_boot / n,
        static_cast<double>(d_oracle) / n, static_cast<double>(fa_oracle) / n, static_cast<double>(d_boot) / n,
        static_cast<double>(fa_boot) / n);
  }
  write_or_throw(out_path(a, "epsilon.csv"), csv.str());
  return 0;
}

}  // namespace cli
