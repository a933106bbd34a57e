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
  switch (type) {
    case kind::true_error:
      return true_epsilon;
    case kind::fixed:
      return value;
    case kind::multiple:
      return value * true_epsilon;
    case kind::bootstrap:
      throw std::logic_error("epsilon_bar_policy::apply: a bootstrap needs the training data");
  }
  return true_epsilon;
}
bool parse_epsilon_bar(const std::string& text, epsilon_bar_policy& out, std::string& error) {
  const auto parts = text_fields::split(text, ':');
  epsilon_bar_policy p;
  if (parts[0] == "true" && parts.size() == 1) {
    p.type = epsilon_bar_policy::kind::true_error;
  } else if ((parts[0] == "fixed" || parts[0] == "multiple") && parts.size() == 2 &&
             text_fields::parse_number(parts[1], p.value) && p.value >= 0.0) {
    p.type = parts[0] == "fixed" ? epsilon_bar_policy::kind::fixed : epsilon_bar_policy::kind::multiple;
  } else if (parts[0] == "bootstrap" && parts.size() <= 3) {
    p.type = epsilon_bar_policy::kind::bootstrap;
    p.value = 0.9;
    std::uint64_t b = 20;
    if ((parts.size() >= 2 && (!text_fields::parse_count(parts[1], b) || b < 2 || b > 100000)) ||
        (parts.size() == 3 && (!text_fields::parse_number(parts[2], p.value) || p.value <= 0.0 || p.value > 1.0))) {
      error = "--epsilon-bar '" + text + "': bootstrap[:B[:QUANTILE]] takes 2 <= B <= 100000 and 0 < QUANTILE <= 1";
      return false;
    }
    p.resamples = static_cast<std::size_t>(b);
  } else {
    error = "--epsilon-bar '" + text + "': expected true, fixed:X, multiple:K (X, K >= 0) or bootstrap[:B[:QUANTILE]]";
    return false;
  }
  out = p;
  return true;
}

double epsilon_bar_for(const experiment_config& config, const q_learner& learner, double true_epsilon,
                       std::uint64_t trial) {
  if (config.epsilon_bar.type != epsilon_bar_policy::kind::bootstrap) return config.epsilon_bar.apply(true_epsilon);
  rng g(derive_seed(config.seed, 0xB0075u, learner.episodes(), trial));
  return bootstrap_epsilon_bar(learner.history(), learner.q(), learner.world().mdp->actions, learner.world().mdp->gamma,
                               config.epsilon_bar.resamples, config.epsilon_bar.value, g);
}

}  // namespace bdd::sim
