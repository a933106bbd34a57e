// SPDX-License-Identifier: MIT
// bdd/sim/epsilon_bar.cpp -- the error over-estimate the detector is given: the true error, a multiple, a constant, or
// a bootstrap from the training data.
#include <algorithm>
#include <bdd/detector.hpp>
#include <bdd/epoch_detector.hpp>
#include <bdd/fixed.hpp>
#include <bdd/sample_distribution.hpp>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "bdd/sim/experiment.hpp"
#include "bdd/sim/text_fields.hpp"

namespace bdd::sim {

double epsilon_bar_policy::apply(double true_epsilon) const {
  if (type == kind::bootstrap) throw std::logic_error("epsilon_bar_policy::apply: a bootstrap needs the training data");
  if (type == kind::fixed) return value;
  return type == kind::multiple ? value * true_epsilon : true_epsilon;
}
bool parse_epsilon_bar(const std::string& text, epsilon_bar_policy& out, std::string& error) {
  using kind = epsilon_bar_policy::kind;
  using text_fields::parse_count, text_fields::parse_number, text_fields::spec_args;
  constexpr auto value = [](const spec_args& a, epsilon_bar_policy& p) {
    return parse_number(a[0], p.value) && p.value >= 0.0;
  };
  constexpr auto resampling = [](const spec_args& a, epsilon_bar_policy& p) {
    p.value = 0.9;
    std::uint64_t b = 20;
    if (!a.empty() && (!parse_count(a[0], b) || b < 2 || b > 100000)) return false;
    if (a.size() == 2 && (!parse_number(a[1], p.value) || p.value <= 0.0 || p.value > 1.0)) return false;
    p.resamples = static_cast<std::size_t>(b);
    return true;
  };
  return text_fields::parse_spec<epsilon_bar_policy>(
      "--epsilon-bar", text,
      {{"true", kind::true_error},
       {"fixed", kind::fixed, 1, 1, value},
       {"multiple", kind::multiple, 1, 1, value},
       {"bootstrap", kind::bootstrap, 0, 2, resampling,
        "bootstrap[:B[:QUANTILE]] takes 2 <= B <= 100000 and 0 < QUANTILE <= 1"}},
      "expected true, fixed:X, multiple:K (X, K >= 0) or bootstrap[:B[:QUANTILE]]", out, error);
}

double epsilon_bar_for(const experiment_config& config, const q_learner& learner, double true_epsilon,
                       std::uint64_t trial) {
  if (config.epsilon_bar.type != epsilon_bar_policy::kind::bootstrap) return config.epsilon_bar.apply(true_epsilon);
  rng g(derive_seed(config.seed, 0xB0075u, learner.episodes(), trial));
  return bootstrap_epsilon_bar(learner.history(), learner.q(), learner.world().mdp->actions, learner.world().mdp->gamma,
                               config.epsilon_bar.resamples, config.epsilon_bar.value, g);
}

}  // namespace bdd::sim
