// SPDX-License-Identifier: MIT
// bdd/sim/detection.cpp -- one detection run with the real bdd::detector (paper, sequential and epoch modes).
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
#include "bdd/sim/policy_walk.hpp"
#include "bdd/sim/walk.hpp"

namespace bdd::sim {

using namespace walk_detail;

namespace {

template <typename Value>
double as_double(Value v) {
  return bdd::numeric_traits<Value>::to_double(v);
}

// The three detection modes behind one interface, so the walk below is written once.
bdd::sequential_options sequential_options_for(const detection_request& rq, const std::vector<double>& q_hat) {
  bdd::sequential_options o;
  o.alpha = rq.sequential.alpha;
  o.sigma = rq.sequential.sigma > 0 ? rq.sequential.sigma : sigma_bound(*rq.truth->mdp, q_hat);
  o.rho_samples = rq.sequential.rho_samples;
  return o;
}

template <typename Value>
struct paper_monitor {
  using value_type = Value;
  using detector_type = bdd::detector<n_states, n_actions, Value>;
  detector_type d;
  // min_samples = t_c: the latch tests once, at the end, which is Algorithm 1's single check.
  bdd::status configure(const double (&q)[n_states][n_actions], const detection_request& rq,
                        const std::vector<double>&) {
    return d.configure_from_double(q, rq.truth->mdp->gamma, rq.epsilon_bar, rq.steps);
  }
  bdd::status update(std::size_t x, std::size_t u, Value r, std::size_t xn) { return d.update(x, u, r, xn); }
  bdd::verdict<Value> check() const { return d.check(); }
  bool final_breach(const bdd::verdict<Value>& v) const { return v.breach; }
  bool breached() const { return d.breached(); }
  std::uint64_t alarm_sample() const { return d.alarm().sample; }
  const detector_type& cells() const { return d; }
};

template <typename Value>
struct sequential_monitor {
  using value_type = Value;
  using detector_type = bdd::detector<n_states, n_actions, Value, bdd::sequential_threshold<Value>>;
  detector_type d;
  bdd::status configure(const double (&q)[n_states][n_actions], const detection_request& rq,
                        const std::vector<double>& q_hat) {
    return d.configure_from_double(q, rq.truth->mdp->gamma, rq.epsilon_bar, 0, sequential_options_for(rq, q_hat));
  }
  bdd::status update(std::size_t x, std::size_t u, Value r, std::size_t xn) { return d.update(x, u, r, xn); }
  bdd::verdict<Value> check() const { return d.check(); }
  bool final_breach(const bdd::verdict<Value>&) const { return d.breached(); }
  bool breached() const { return d.breached(); }
  std::uint64_t alarm_sample() const { return d.alarm().sample; }
  const detector_type& cells() const { return d; }
};

template <typename Value>
struct epoch_monitor {
  using value_type = Value;
  bdd::epoch_detector<n_states, n_actions, Value> d;
  bdd::status configure(const double (&q)[n_states][n_actions], const detection_request& rq,
                        const std::vector<double>& q_hat) {
    const std::uint64_t w =
        rq.sequential.epoch_length ? rq.sequential.epoch_length : std::max<std::uint64_t>(1, rq.steps / 10);
    return d.configure_from_double(q, rq.truth->mdp->gamma, rq.epsilon_bar, w, sequential_options_for(rq, q_hat));
  }
  bdd::status update(std::size_t x, std::size_t u, Value r, std::size_t xn) { return d.update(x, u, r, xn); }
  bdd::verdict<Value> check() const { return d.check(); }
  bool final_breach(const bdd::verdict<Value>&) const { return d.breached(); }
  bool breached() const { return d.breached(); }
  std::uint64_t alarm_sample() const { return d.alarm().sample; }
  const auto& cells() const { return d; }  // mean() and visits() of the bank that has run longer
};

template <typename Monitor, bool Noisy>
detection_outcome detect(const detection_request& rq, const std::vector<double>& q_hat, rng& g) {
  using Value = typename Monitor::value_type;
  using traits = bdd::numeric_traits<Value>;
  const finite_mdp& mdp = *rq.truth->mdp;
  double q[n_states][n_actions];
  for (std::size_t i = 0; i < n_cells; ++i) q[i / n_actions][i % n_actions] = q_hat[i];
  Monitor d;
  if (const bdd::status s = d.configure(q, rq, q_hat); s != bdd::status::ok) {
    throw std::runtime_error(std::string("detector configuration refused: ") + bdd::to_string(s));
  }
  std::uint32_t greedy[n_states];
  for (std::size_t x = 0; x < n_states; ++x) greedy[x] = greedy_action(&q_hat[x * n_actions]);
  std::vector<Value> reward(mdp.reward.size());
  for (std::size_t i = 0; i < reward.size(); ++i) reward[i] = traits::from_double(mdp.reward[i]);

  // Log-spaced trace points.
  std::vector<std::uint64_t> trace_at;
  for (std::size_t k = 0; k < rq.trace_points; ++k) {
    const double f = rq.trace_points == 1 ? 1.0 : static_cast<double>(k) / static_cast<double>(rq.trace_points - 1);
    const auto t = static_cast<std::uint64_t>(std::llround(std::pow(static_cast<double>(rq.steps), f)));
    if (trace_at.empty() || t > trace_at.back()) trace_at.push_back(std::max<std::uint64_t>(t, 1));
  }
  std::size_t next_trace = 0;

  detection_outcome out;
  const explorer explore(rq.exploration);
  const plant* spoof = rq.schedule.type == attack_schedule::kind::none ? rq.truth : rq.spoof;
  attack_schedule::cursor schedule(rq.schedule);
  // The walks of the true plant and of the adversary's (5.6 KB each, so on the heap rather than on
  // a worker thread's stack); a clean run walks the true one throughout.
  const auto truth_walk = std::make_unique<policy_walk>(rq.truth->next_state.data(), greedy);
  const auto spoof_walk = spoof != rq.truth ? std::make_unique<policy_walk>(spoof->next_state.data(), greedy) : nullptr;
  const policy_walk& attacked_walk = spoof_walk ? *spoof_walk : *truth_walk;
  std::uint64_t attacked_steps = 0;
  std::uint64_t next_trace_at = trace_at.empty() ? ~std::uint64_t{0} : trace_at[0];
  walker walk(*rq.truth);
  // One transition from the block of x on the given plant, fed to the detector; returns x''s block.
  const auto transition = [&](std::uint32_t at, const policy_walk& plant, rng& gen) {
    const std::uint64_t bits = gen.next();
    const auto e = static_cast<std::uint32_t>(bits >> 40);
    const std::uint32_t next = plant.next(at, explore.slot(e), static_cast<std::uint32_t>(bits));
    const std::uint32_t x = policy_walk::state(at), xn = policy_walk::state(next);
    const std::uint32_t u = explore.choose(e, greedy[x]);
    const std::size_t cell = x * n_actions + u;
    Value r;
    if constexpr (Noisy) {
      r = traits::from_double(mdp.reward[cell * n_states + xn] + draw_noise(rq.noise, gen));
    } else {
      r = reward[cell * n_states + xn];
    }
    // The walk's invariants (the walker starts inside, the blocks hold n_states columns, the
    // explorer's action is below A): the detector's range tests on them then compile away here. It
    // still tests r, and everything, for every other caller.
    BDD_ASSUME(x < n_states && u < n_actions && xn < n_states);
    d.update(x, u, r, xn);  // a refusal (e.g. a Cauchy outlier beyond Q16.16) is counted, not fatal
    return next;
  };
  std::uint32_t at = policy_walk::block(walk.start(g));
  std::uint64_t t = 0;
  while (t < rq.steps) {
    // The steps before the next event (the schedule changes state, a trace point is due after the
    // step, the episode ends with it) run in a loop that tests none of these: one counter per step
    // instead of four, and the generator in registers. The event's step takes the full path below.
    const attack_schedule::cursor::run run = schedule.current();
    const std::uint64_t quiet =
        std::min({run.steps, rq.steps - t, next_trace_at - 1 - t, std::uint64_t{walk.steps_before_episode_end()}});
    if (quiet > 0) {
      const policy_walk& plant = run.attacked ? attacked_walk : *truth_walk;
      rng local = g;
      for (std::uint64_t i = 0; i < quiet; ++i) {
        std::uint32_t next = transition(at, plant, local);
        if (BDD_UNLIKELY(walk.restarts_at(policy_walk::state(next)))) next = policy_walk::block(walk.start(local));
        at = next;
      }
      g = local;
      schedule.take(quiet);
      attacked_steps += run.attacked ? quiet : 0;
      walk.step_in_episode += quiet;
      t += quiet;
      continue;
    }
    const bool attacked = schedule.next();
    attacked_steps += attacked ? 1u : 0u;
    const std::uint32_t next = transition(at, attacked ? attacked_walk : *truth_walk, g);
    if (t + 1 == next_trace_at) {
      out.trace_time.push_back(t + 1);
      out.trace_max.push_back(as_double(d.check().max_abs_mean));
      ++next_trace;
      next_trace_at = next_trace < trace_at.size() ? trace_at[next_trace] : ~std::uint64_t{0};
    }
    at = walk.after<policy_walk_blocks>(next, g);
    ++t;
  }
  out.attacked_steps = attacked_steps;
  out.first_attacked = schedule.first_attacked();
  const auto v = d.check();
  out.breach = d.final_breach(v);
  out.latched = d.breached();
  out.alarm_sample = d.breached() ? d.alarm_sample() : 0;
  out.threshold = as_double(v.threshold);
  out.max_abs_mean = as_double(v.max_abs_mean);
  out.x = v.x;
  out.u = v.u;
  out.sign = v.sign;
  out.cells_kept = v.cells_kept;
  out.samples = v.samples;
  out.bound = as_double(v.bound);
  out.means.resize(n_cells);
  out.visits.resize(n_cells);
  for (std::size_t i = 0; i < n_cells; ++i) {
    out.means[i] = as_double(d.cells().mean(i / n_actions, i % n_actions));
    out.visits[i] = d.cells().visits(i / n_actions, i % n_actions);
  }
  return out;
}

template <typename Monitor>
detection_outcome detect_noise(const detection_request& rq, const std::vector<double>& q_hat, rng& g) {
  return rq.noise.type == reward_noise::kind::none ? detect<Monitor, false>(rq, q_hat, g)
                                                   : detect<Monitor, true>(rq, q_hat, g);
}
template <typename Value>
detection_outcome detect_dispatch(const detection_request& rq, const std::vector<double>& q_hat, rng& g) {
  switch (rq.mode) {
    case detection_mode::paper:
      return detect_noise<paper_monitor<Value>>(rq, q_hat, g);
    case detection_mode::sequential:
      return detect_noise<sequential_monitor<Value>>(rq, q_hat, g);
    case detection_mode::epoch:
      return detect_noise<epoch_monitor<Value>>(rq, q_hat, g);
  }
  throw std::invalid_argument("run_detection: unknown mode");
}

}  // namespace

detection_outcome run_detection(const detection_request& rq, const std::vector<double>& q_hat, rng& g) {
  if (rq.truth == nullptr || q_hat.size() != n_cells || rq.truth->mdp->states != n_states ||
      rq.truth->mdp->actions != n_actions) {
    throw std::invalid_argument("run_detection: the harness runs the 11x3 random walk");
  }
  if (rq.schedule.type != attack_schedule::kind::none && rq.spoof == nullptr) {
    throw std::invalid_argument("run_detection: an attack needs the adversary's plant");
  }
  switch (rq.arith) {
    case arithmetic::f64:
      return detect_dispatch<double>(rq, q_hat, g);
    case arithmetic::f32:
      return detect_dispatch<float>(rq, q_hat, g);
    case arithmetic::q16_16:
      return detect_dispatch<bdd::q16_16>(rq, q_hat, g);
  }
  throw std::invalid_argument("run_detection: unknown arithmetic");
}

}  // namespace bdd::sim
