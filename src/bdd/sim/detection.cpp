// SPDX-License-Identifier: MIT
// bdd/sim/detection.cpp -- one detection run with the real bdd::detector (paper, sequential and epoch modes).
#include <algorithm>
#include <bdd/detector.hpp>
#include <bdd/epoch_detector.hpp>
#include <bdd/fixed.hpp>
#include <bdd/sample_distribution.hpp>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "bdd/sim/experiment.hpp"
#include "bdd/sim/policy_walk.hpp"
#include "bdd/sim/shaped_monitor.hpp"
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

// The request's min_samples, or the mode's own: paper mode t_c (the latch tests once, at the end,
// which is Algorithm 1's single check), sequential mode none (it tests from the first sample).
std::uint64_t min_samples_for(const detection_request& rq) {
  if (rq.min_samples != 0) return rq.min_samples;
  return rq.mode == detection_mode::paper ? rq.steps : 0;
}

std::uint64_t epoch_window(const detection_request& rq) {
  return rq.sequential.epoch_length ? rq.sequential.epoch_length : std::max<std::uint64_t>(1, rq.steps / 10);
}

// The random walk's detectors, inlined into the walk's loop: paper (Algorithm 1), sequential and
// epoch behind one interface, so that the walk below is written once.
template <typename Detector>
struct walk_monitor {
  using value_type = typename Detector::value_type;
  using shape_type = walk_shape;
  static constexpr bool checks_once = [] {
    if constexpr (is_epoch_detector<Detector>) {
      return false;
    } else {
      return Detector::threshold_type::prunes;
    }
  }();
  Detector d;
  explicit walk_monitor(const finite_mdp&) {}
  shape_type shape() const { return {}; }
  bdd::status configure(const std::vector<double>& q_hat, const detection_request& rq) {
    double q[walk_states][walk_actions];
    for (std::size_t i = 0; i < walk_states * walk_actions; ++i) q[i / walk_actions][i % walk_actions] = q_hat[i];
    const double gamma = rq.truth->mdp->gamma;
    if constexpr (is_epoch_detector<Detector>) {
      return d.configure_from_double(q, gamma, rq.epsilon_bar, epoch_window(rq), sequential_options_for(rq, q_hat));
    } else if constexpr (Detector::threshold_type::prunes) {
      return d.configure_from_double(q, gamma, rq.epsilon_bar, min_samples_for(rq));
    } else {
      return d.configure_from_double(q, gamma, rq.epsilon_bar, min_samples_for(rq), sequential_options_for(rq, q_hat));
    }
  }
  // r by value, as the detector takes it: a float, a double or a 4-byte fixed-point value.
  // cppcheck-suppress passedByValue
  bdd::status update(std::size_t x, std::size_t u, value_type r, std::size_t xn) { return d.update(x, u, r, xn); }
  bdd::verdict<value_type> check() const { return d.check(); }
  bool breached() const { return d.breached(); }
  std::uint64_t alarm_sample() const { return d.alarm().sample; }
  value_type mean(std::size_t x, std::size_t u) const { return d.mean(x, u); }  // epoch: the older bank
  std::uint32_t visits(std::size_t x, std::size_t u) const { return d.visits(x, u); }
};

// Any other MDP: the same detectors, of the MDP's shape, through shaped_monitor.
template <typename Value, detection_mode Mode>
struct shaped_walk_monitor {
  using value_type = Value;
  using shape_type = runtime_shape;
  static constexpr bool checks_once = Mode == detection_mode::paper;
  runtime_shape s;
  std::unique_ptr<shaped_monitor<Value>> d;
  explicit shaped_walk_monitor(const finite_mdp& m)
      : s(m.states, m.actions), d(make_shaped_monitor<Value>(Mode, m.states, m.actions)) {
    if (!d) {
      throw std::invalid_argument("the detector is not built for a " + std::to_string(m.states) + "x" +
                                  std::to_string(m.actions) + " table (" + supported_shapes() + ")");
    }
  }
  shape_type shape() const { return s; }
  bdd::status configure(const std::vector<double>& q_hat, const detection_request& rq) {
    const std::uint64_t samples = Mode == detection_mode::epoch ? epoch_window(rq) : min_samples_for(rq);
    return d->configure(q_hat.data(), rq.truth->mdp->gamma, rq.epsilon_bar, samples, sequential_options_for(rq, q_hat));
  }
  bdd::status update(std::size_t x, std::size_t u, Value r, std::size_t xn) { return d->update(x, u, r, xn); }
  bdd::verdict<Value> check() const { return d->check(); }
  bool breached() const { return d->breached(); }
  std::uint64_t alarm_sample() const { return d->alarm().sample; }
  Value mean(std::size_t x, std::size_t u) const { return d->mean(x, u); }
  std::uint32_t visits(std::size_t x, std::size_t u) const { return d->visits(x, u); }
};

// Records the stream instead of watching it (record_stream): the same walk, with every transition
// kept as the detector would have been fed it.
struct recording_monitor {
  using value_type = double;
  using shape_type = runtime_shape;
  static constexpr bool checks_once = true;
  runtime_shape s;
  recorded_stream* out;
  recording_monitor(const finite_mdp& m, recorded_stream* into) : s(m.states, m.actions), out(into) {}
  shape_type shape() const { return s; }
  bdd::status configure(const std::vector<double>&, const detection_request& rq) {
    out->transitions.clear();
    out->transitions.reserve(static_cast<std::size_t>(rq.steps));
    return bdd::status::ok;
  }
  bdd::status update(std::size_t x, std::size_t u, double r, std::size_t xn) {
    out->transitions.push_back(
        {static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(u), static_cast<std::uint32_t>(xn), r});
    return bdd::status::ok;
  }
  bdd::verdict<double> check() const { return {}; }
  bool breached() const { return false; }
  std::uint64_t alarm_sample() const { return 0; }
  double mean(std::size_t, std::size_t) const { return 0.0; }
  std::uint32_t visits(std::size_t, std::size_t) const { return 0; }
};

// What a run ends with: the verdict at t_c and the latched alarm, in double.
template <typename Monitor>
void conclude(const Monitor& d, detection_outcome& out) {
  const auto v = d.check();
  // paper: Algorithm 1's check at t_c; sequential and epoch: an alarm at any t <= t_c.
  out.breach = Monitor::checks_once ? v.breach : d.breached();
  out.latched = d.breached();
  out.alarm_sample = d.breached() ? d.alarm_sample() : 0;
  out.threshold = as_double(v.threshold);
  out.max_abs_mean = as_double(v.statistic);
  out.x = v.x;
  out.u = v.u;
  out.sign = v.sign;
  out.cells_kept = v.cells_kept;
  out.samples = v.samples;
  out.bound = as_double(v.bound);
}

// Why the detector refused the configuration a trial gives it, in the terms of the run: the value
// out of the arithmetic's range and what to do about it.
template <typename Value>
std::runtime_error configuration_refused(bdd::status s, const std::vector<double>& q_hat, const detection_request& rq) {
  using traits = bdd::numeric_traits<Value>;
  const char* arith = to_string(rq.arith);
  std::string why = std::string("the detector refused its configuration (") + bdd::to_string(s) + ")";
  char buf[200];
  if (s == bdd::status::bad_epoch_length) {
    std::snprintf(buf, sizeof buf, ": --epoch-length %llu is more than %s's counters allow (at most %llu)",
                  static_cast<unsigned long long>(epoch_window(rq)), arith,
                  static_cast<unsigned long long>(bdd::dynamic_epoch_detector<Value>::max_epoch_length));
    return std::runtime_error(why + buf);
  }
  if (s == bdd::status::bad_epsilon_bar) {
    const double bound = (1.0 + rq.truth->mdp->gamma) * rq.epsilon_bar;
    std::snprintf(buf, sizeof buf,
                  ": the security bound (1 + gamma) * epsilon_bar = %.6g is more than %s can test (%.6g)", bound, arith,
                  traits::to_double(traits::largest_threshold()));
    why += buf;
  } else if (s == bdd::status::bad_q_table) {
    double largest = 0.0;
    for (const double q : q_hat) largest = std::max(largest, std::fabs(q));
    std::snprintf(buf, sizeof buf, ": a Q-hat entry of magnitude %.6g is out of %s's range", largest, arith);
    why += buf;
  }
  return std::runtime_error(why + "; the MDP's rewards are too large for --arith " + arith +
                            " (scale them down, or use --arith double)");
}

template <typename Monitor, bool Noisy, typename... MonitorArgs>
detection_outcome detect(const detection_request& rq, const std::vector<double>& q_hat, rng& g,
                         MonitorArgs... monitor_args) {
  using Value = typename Monitor::value_type;
  using traits = bdd::numeric_traits<Value>;
  using Shape = typename Monitor::shape_type;
  const finite_mdp& mdp = *rq.truth->mdp;
  Monitor d(mdp, monitor_args...);
  const Shape shape = d.shape();
  if (const bdd::status s = d.configure(q_hat, rq); s != bdd::status::ok)
    throw configuration_refused<Value>(s, q_hat, rq);
  per_state<Shape, std::uint32_t> greedy(shape);
  for (std::size_t x = 0; x < shape.states; ++x) greedy[x] = greedy_action(&q_hat[x * shape.actions], shape);
  // Per cell and column, as the plant's rows hold them (both plants list the same transitions).
  const std::vector<double>& column_reward = rq.truth->column_reward;
  const std::size_t width = Shape::fixed ? shape.states : rq.truth->width;  // a constant for the walk
  std::vector<Value> reward(column_reward.size());
  for (std::size_t i = 0; i < reward.size(); ++i) reward[i] = traits::from_double(column_reward[i]);

  // Log-spaced trace points.
  std::vector<std::uint64_t> trace_at;
  for (std::size_t k = 0; k < rq.trace_points; ++k) {
    const double f = rq.trace_points == 1 ? 1.0 : static_cast<double>(k) / static_cast<double>(rq.trace_points - 1);
    const auto t = static_cast<std::uint64_t>(std::llround(std::pow(static_cast<double>(rq.steps), f)));
    if (trace_at.empty() || t > trace_at.back()) trace_at.push_back(std::max<std::uint64_t>(t, 1));
  }
  std::size_t next_trace = 0;

  detection_outcome out;
  const explorer explore(rq.exploration, shape.actions);
  const plant* spoof = rq.schedule.type == attack_schedule::kind::none ? rq.truth : rq.spoof;
  attack_schedule::cursor schedule(rq.schedule);
  // The walks of the true plant and of the adversary's (5.6 KB each for the random walk, so on the
  // heap rather than on a worker thread's stack); a clean run walks the true one throughout.
  using walk_type = policy_walk<Shape>;
  const auto truth_walk = std::make_unique<walk_type>(*rq.truth, greedy.data(), shape);
  const auto spoof_walk = spoof != rq.truth ? std::make_unique<walk_type>(*spoof, greedy.data(), shape) : nullptr;
  const walk_type& attacked_walk = spoof_walk ? *spoof_walk : *truth_walk;
  const policy_walk_blocks<Shape> blocks{*truth_walk};  // the same layout for both plants
  std::uint64_t attacked_steps = 0;
  std::uint64_t next_trace_at = trace_at.empty() ? ~std::uint64_t{0} : trace_at[0];
  walker walk(*rq.truth);
  // One transition from the block of x on the given plant, fed to the detector; returns x''s block.
  const auto transition = [&](std::uint32_t at, const walk_type& plant, rng& gen) {
    const std::uint64_t bits = gen.next();
    const auto e = static_cast<std::uint32_t>(bits >> 40);
    const auto step = plant.next(at, explore.slot(e), static_cast<std::uint32_t>(bits));
    const std::uint32_t x = blocks.state(at);
    const std::uint32_t u = explore.choose(e, greedy[x]);
    const std::size_t cell = x * shape.actions + u;
    std::uint32_t next = step.block, xn;
    Value r;
    if (!Shape::fixed && BDD_UNLIKELY(step.column == uniform_column)) {
      // An estimate's row for a pair the adversary never saw, which lists fewer than every state:
      // x' uniform over the states, its reward looked up (0 where the model lists none).
      xn = gen.below(static_cast<std::uint32_t>(shape.states));
      next = blocks.of(xn);
      double reward_now = mdp.r(x, u, xn);
      if constexpr (Noisy) reward_now += draw_noise(rq.noise, gen);
      r = traits::from_double(reward_now);
    } else {
      xn = blocks.state(next);
      if constexpr (Noisy) {
        r = traits::from_double(column_reward[cell * width + step.column] + draw_noise(rq.noise, gen));
      } else {
        r = reward[cell * width + step.column];
      }
    }
    // The walk's invariants (the walker starts inside, the blocks hold the plant's columns, the
    // explorer's action is below A): the detector's range tests on them then compile away here. It
    // still tests r, and everything, for every other caller.
    BDD_ASSUME(x < shape.states && u < shape.actions && xn < shape.states);
    (void)d.update(x, u, r, xn);  // a refusal (e.g. a Cauchy outlier beyond Q16.16) is counted, not fatal
    return next;
  };
  std::uint32_t at = blocks.of(walk.start(g));
  std::uint64_t t = 0;
  while (t < rq.steps) {
    // The steps before the next event (the schedule changes state, a trace point is due after the
    // step, the episode ends with it) run in a loop that tests none of these: one counter per step
    // instead of four, and the generator in registers. The event's step takes the full path below.
    const attack_schedule::cursor::run run = schedule.current();
    const std::uint64_t quiet =
        std::min({run.steps, rq.steps - t, next_trace_at - 1 - t, std::uint64_t{walk.steps_before_episode_end()}});
    if (quiet > 0) {
      const walk_type& plant = run.attacked ? attacked_walk : *truth_walk;
      rng local = g;
      for (std::uint64_t i = 0; i < quiet; ++i) {
        std::uint32_t next = transition(at, plant, local);
        if (BDD_UNLIKELY(walk.restarts_at(blocks.state(next)))) next = blocks.of(walk.start(local));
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
      out.trace_max.push_back(as_double(d.check().statistic));
      ++next_trace;
      next_trace_at = next_trace < trace_at.size() ? trace_at[next_trace] : ~std::uint64_t{0};
    }
    at = walk.after(next, g, blocks);
    ++t;
  }
  out.attacked_steps = attacked_steps;
  out.first_attacked = schedule.first_attacked();
  conclude(d, out);
  out.means.resize(shape.cells);
  out.visits.resize(shape.cells);
  for (std::size_t i = 0; i < shape.cells; ++i) {
    out.means[i] = as_double(d.mean(i / shape.actions, i % shape.actions));
    out.visits[i] = d.visits(i / shape.actions, i % shape.actions);
  }
  return out;
}

template <typename Monitor, typename... MonitorArgs>
detection_outcome detect_noise(const detection_request& rq, const std::vector<double>& q_hat, rng& g,
                               MonitorArgs... monitor_args) {
  return rq.noise.type == reward_noise::kind::none ? detect<Monitor, false>(rq, q_hat, g, monitor_args...)
                                                   : detect<Monitor, true>(rq, q_hat, g, monitor_args...);
}

template <detection_mode Mode>
detection_outcome replay_as(const detection_request& rq, const std::vector<double>& q_hat,
                            const recorded_stream& stream) {
  shaped_walk_monitor<double, Mode> d(*rq.truth->mdp);
  if (const bdd::status s = d.configure(q_hat, rq); s != bdd::status::ok)
    throw configuration_refused<double>(s, q_hat, rq);
  for (const observed_transition& o : stream.transitions) (void)d.update(o.x, o.u, o.r, o.x_next);  // as detect()
  detection_outcome out;
  out.first_attacked = stream.first_attacked;
  conclude(d, out);
  return out;
}
template <typename Value>
detection_outcome detect_dispatch(const detection_request& rq, const std::vector<double>& q_hat, rng& g) {
  constexpr std::size_t S = walk_states, A = walk_actions;
  const bool walk = rq.truth->fixed_shape_loops;
  switch (rq.mode) {
    case detection_mode::paper:
      return walk ? detect_noise<walk_monitor<bdd::detector<S, A, Value>>>(rq, q_hat, g)
                  : detect_noise<shaped_walk_monitor<Value, detection_mode::paper>>(rq, q_hat, g);
    case detection_mode::sequential:
      return walk ? detect_noise<walk_monitor<bdd::detector<S, A, Value, bdd::sequential_threshold<Value>>>>(rq, q_hat,
                                                                                                             g)
                  : detect_noise<shaped_walk_monitor<Value, detection_mode::sequential>>(rq, q_hat, g);
    case detection_mode::epoch:
      return walk ? detect_noise<walk_monitor<bdd::epoch_detector<S, A, Value>>>(rq, q_hat, g)
                  : detect_noise<shaped_walk_monitor<Value, detection_mode::epoch>>(rq, q_hat, g);
  }
  throw std::invalid_argument("run_detection: unknown mode");
}

}  // namespace

namespace {
void check_request(const detection_request& rq, const std::vector<double>& q_hat, const char* who) {
  if (rq.truth == nullptr || q_hat.size() != rq.truth->mdp->states * rq.truth->mdp->actions) {
    throw std::invalid_argument(std::string(who) + ": Q-hat does not have the plant's shape");
  }
  if (rq.schedule.type != attack_schedule::kind::none && rq.spoof == nullptr) {
    throw std::invalid_argument(std::string(who) + ": an attack needs the adversary's plant");
  }
}
}  // namespace

recorded_stream record_stream(const detection_request& rq, const std::vector<double>& q_hat, rng& g) {
  check_request(rq, q_hat, "record_stream");
  if (rq.arith != arithmetic::f64) throw std::invalid_argument("record_stream: the rewards are recorded in double");
  recorded_stream stream;
  stream.first_attacked = detect_noise<recording_monitor>(rq, q_hat, g, &stream).first_attacked;
  return stream;
}

detection_outcome replay_detection(const detection_request& rq, const std::vector<double>& q_hat,
                                   const recorded_stream& stream) {
  check_request(rq, q_hat, "replay_detection");
  switch (rq.mode) {
    case detection_mode::paper:
      return replay_as<detection_mode::paper>(rq, q_hat, stream);
    case detection_mode::sequential:
      return replay_as<detection_mode::sequential>(rq, q_hat, stream);
    case detection_mode::epoch:
      return replay_as<detection_mode::epoch>(rq, q_hat, stream);
  }
  throw std::invalid_argument("replay_detection: unknown mode");
}

detection_outcome run_detection(const detection_request& rq, const std::vector<double>& q_hat, rng& g) {
  check_request(rq, q_hat, "run_detection");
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
