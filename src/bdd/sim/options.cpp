// SPDX-License-Identifier: MIT
// bdd/sim/options.cpp -- the harness's option values: arithmetic, detection mode, reward noise, the sequential scale.
#include <algorithm>
#include <bdd/detector.hpp>
#include <bdd/epoch_detector.hpp>
#include <bdd/fixed.hpp>
#include <bdd/sample_distribution.hpp>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "bdd/sim/enum_names.hpp"
#include "bdd/sim/experiment.hpp"
#include "bdd/sim/text_fields.hpp"

namespace bdd::sim {

// ---- option parsing ---------------------------------------------------------------------------
constexpr enum_name<arithmetic> arithmetic_names[] = {
    {arithmetic::f64, "double"}, {arithmetic::f32, "float"}, {arithmetic::q16_16, "q16_16"}};
constexpr enum_name<detection_mode> mode_names[] = {
    {detection_mode::paper, "paper"}, {detection_mode::sequential, "sequential"}, {detection_mode::epoch, "epoch"}};

const char* to_string(arithmetic a) { return name_in(arithmetic_names, a); }
const char* to_string(detection_mode m) { return name_in(mode_names, m); }
bool parse_mode(const std::string& text, detection_mode& out) { return value_in(mode_names, text, out); }
bool parse_arithmetic(const std::string& text, arithmetic& out) { return value_in(arithmetic_names, text, out); }

double sigma_bound(const finite_mdp& mdp, const std::vector<double>& q_hat) {
  // Over every (x, u, x'): the listed rewards, and 0 where a transition is not listed.
  const auto [lo, hi] = std::minmax_element(mdp.reward.begin(), mdp.reward.end());
  const double r_lo = mdp.has_unlisted() ? std::min(*lo, 0.0) : *lo;
  const double r_hi = mdp.has_unlisted() ? std::max(*hi, 0.0) : *hi;
  double v_lo = 1e300, v_hi = -1e300;
  for (std::size_t x = 0; x < mdp.states; ++x) {
    double v = q_hat[x * mdp.actions];
    for (std::size_t u = 1; u < mdp.actions; ++u) v = std::max(v, q_hat[x * mdp.actions + u]);
    v_lo = std::min(v_lo, v);
    v_hi = std::max(v_hi, v);
  }
  return 0.5 * ((r_hi - r_lo) + mdp.gamma * (v_hi - v_lo));
}

bool parse_noise(const std::string& text, reward_noise& out, std::string& error) {
  using kind = reward_noise::kind;
  using text_fields::spec_args;
  constexpr auto scale = [](const spec_args& a, reward_noise& n) {
    return text_fields::parse_number(a[0], n.scale) && n.scale >= 0.0;
  };
  return text_fields::parse_spec<reward_noise>(
      "--reward-noise", text,
      {{"none", kind::none}, {"gaussian", kind::gaussian, 1, 1, scale}, {"cauchy", kind::cauchy, 1, 1, scale}},
      "expected none, gaussian:SIGMA or cauchy:SCALE with a scale >= 0", out, error);
}

}  // namespace bdd::sim
