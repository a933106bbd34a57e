// SPDX-License-Identifier: MIT
// benchmarks/sim_workloads.hpp -- the harness's three walks as units of work: 10 episodes of 1000
// steps of Q-learning (uniform exploration), of Algorithm 2's eavesdropping, and one detection run
// of t_c = 10,000 steps, on the paper's random walk. The Google Benchmark rows time them and the
// count driver counts their instructions, so both measure the same code by construction.
#ifndef BDD_BENCHMARKS_SIM_WORKLOADS_HPP
#define BDD_BENCHMARKS_SIM_WORKLOADS_HPP

#include <bdd/sim/experiment.hpp>
#include <bdd/sim/mdp.hpp>
#include <cstdint>

namespace workload {

inline constexpr std::uint64_t steps_per_unit = 10000;

struct random_walk_harness {
  bdd::sim::finite_mdp mdp = bdd::sim::make_random_walk({});
  bdd::sim::plant truth{mdp, {}};
  bdd::sim::optimal_values opt = bdd::sim::value_iteration(mdp);

  /// Returns something of the result, for the caller to keep alive.
  double training(std::uint64_t key) const {
    bdd::sim::q_learner learner(truth, 1.0, {}, key);
    learner.train(10);
    return learner.q()[5 * 3 + 1];
  }
  std::size_t eavesdropping(std::uint64_t key) const {
    bdd::sim::eavesdropper spy(truth, opt.q, 0.3, key);
    spy.observe(10);
    return spy.episodes();
  }
  /// A clean detection run with the detector in the given arithmetic, epsilon_bar 0.2.
  bdd::sim::detection_request detection_request(bdd::sim::arithmetic arith) const {
    bdd::sim::experiment_config c;
    c.arith = arith;
    return bdd::sim::make_request(c, truth, 0.2);
  }
  bool detection(const bdd::sim::detection_request& rq, bdd::sim::rng& g) const {
    return bdd::sim::run_detection(rq, opt.q, g).breach;
  }
};

}  // namespace workload

#endif  // BDD_BENCHMARKS_SIM_WORKLOADS_HPP
