// SPDX-License-Identifier: MIT
// bdd/sim/cartpole.cpp -- the nonlinear cart-pole study's plant, agent, adversary and monitor
// (cartpole.hpp).
#include "bdd/sim/cartpole.hpp"

#include <algorithm>
#include <bdd/deviation_detector.hpp>
#include <cmath>
#include <limits>

namespace bdd::sim {

namespace {
// Barto, Sutton and Anderson's constants.
constexpr double gravity = 9.8, cart_mass = 1.0, pole_mass = 0.1, half_length = 0.5, force_magnitude = 10.0, tau = 0.02;
constexpr double total_mass = cart_mass + pole_mass, pole_moment = pole_mass * half_length;
constexpr double x_limit = 2.4, theta_limit = 12.0 * 2.0 * 3.141592653589793 / 360.0;
// The tiling's ranges, per coordinate (states outside are clipped to them).
constexpr double low[4] = {-2.4, -3.0, -0.21, -3.5}, high[4] = {2.4, 3.0, 0.21, 3.5};
constexpr double offsets[4] = {1, 3, 5, 7};

bool fails(const cartpole_state& s) { return std::fabs(s[0]) > x_limit || std::fabs(s[2]) > theta_limit; }
}  // namespace

cartpole_step_result cartpole_step(const cartpole_state& s, unsigned a, double force_noise, rng& g) {
  const double force = (a == 1 ? force_magnitude : -force_magnitude) + force_noise * standard_normal(g);
  const double cos_t = std::cos(s[2]), sin_t = std::sin(s[2]);
  const double temp = (force + pole_moment * s[3] * s[3] * sin_t) / total_mass;
  const double theta_acc =
      (gravity * sin_t - cos_t * temp) / (half_length * (4.0 / 3.0 - pole_mass * cos_t * cos_t / total_mass));
  const double x_acc = temp - pole_moment * theta_acc * cos_t / total_mass;
  cartpole_step_result out;
  out.next = {s[0] + tau * s[1], s[1] + tau * x_acc, s[2] + tau * s[3], s[3] + tau * theta_acc};
  out.failed = fails(out.next);
  out.r = 1.0;
  return out;
}

cartpole_state cartpole_start(rng& g) {
  cartpole_state s;
  for (double& v : s) v = 0.1 * g.uniform() - 0.05;
  return s;
}

namespace {
// Each coordinate's interval width and each tiling's shift: they depend on neither the state nor the
// weights, so they are computed once (a libm fmod per tiling and coordinate was most of a call).
struct tiling_grid {
  double width[4] = {};
  double shift[tile_q::tilings][4] = {};
  tiling_grid() {
    for (std::size_t i = 0; i < 4; ++i) width[i] = (high[i] - low[i]) / static_cast<double>(tile_q::intervals - 1);
    for (std::size_t k = 0; k < tile_q::tilings; ++k)
      for (std::size_t i = 0; i < 4; ++i)
        shift[k][i] = std::fmod(static_cast<double>(k) * offsets[i] / static_cast<double>(tile_q::tilings), 1.0);
  }
};
const tiling_grid& grid() {
  static const tiling_grid g;
  return g;
}
}  // namespace

std::array<std::size_t, tile_q::tilings> tile_q::tiles_of(const cartpole_state& s) const {
  const tiling_grid& g = grid();
  std::array<std::size_t, tilings> out{};
  for (std::size_t k = 0; k < tilings; ++k) {
    std::size_t index = 0;
    for (std::size_t i = 0; i < 4; ++i) {
      const double clipped = std::min(high[i], std::max(low[i], s[i]));
      std::size_t c = static_cast<std::size_t>((clipped - low[i]) / g.width[i] + g.shift[k][i]);
      if (c >= intervals) c = intervals - 1;
      index = index * intervals + c;
    }
    out[k] = (k * tiles + index) * actions;
  }
  return out;
}

double tile_q::operator()(const cartpole_state& s, unsigned a) const {
  double sum = 0;
  for (std::size_t t : tiles_of(s)) sum += w_[t + a];
  return sum;
}
double tile_q::value(const cartpole_state& s) const { return std::max((*this)(s, 0), (*this)(s, 1)); }
unsigned tile_q::greedy(const cartpole_state& s) const { return (*this)(s, 1) > (*this)(s, 0) ? 1u : 0u; }
void tile_q::learn(const cartpole_state& s, unsigned a, double target, double rate) {
  const auto t = tiles_of(s);
  double q = 0;
  for (std::size_t i : t) q += w_[i + a];
  const double step = rate / static_cast<double>(tilings) * (target - q);
  for (std::size_t i : t) w_[i + a] += step;
}

namespace {
unsigned choose(const tile_q& q, const cartpole_state& s, double exploration, rng& g) {
  if (g.uniform() < exploration) return g.below(2);
  return q.greedy(s);
}
}  // namespace

tile_q train_cartpole_agent(std::uint64_t episodes, const cartpole_options& o, rng& g, double* mean_steps) {
  tile_q q;
  double tail_steps = 0, tail_count = 0;
  for (std::uint64_t e = 0; e < episodes; ++e) {
    cartpole_state s = cartpole_start(g);
    std::size_t steps = 0;
    for (; steps < o.max_steps; ++steps) {
      const unsigned a = choose(q, s, o.training_exploration, g);
      const cartpole_step_result next = cartpole_step(s, a, o.force_noise, g);
      const double target = next.r + (next.failed ? 0.0 : o.gamma * q.value(next.next));
      q.learn(s, a, target, o.learning_rate);
      if (next.failed) {
        ++steps;
        break;
      }
      s = next.next;
    }
    if (e >= episodes - episodes / 10 - 1) {
      tail_steps += static_cast<double>(steps);
      tail_count += 1;
    }
  }
  if (mean_steps != nullptr) *mean_steps = tail_count > 0 ? tail_steps / tail_count : 0.0;
  return q;
}

std::vector<cartpole_transition> cartpole_run(const tile_q& q, std::uint64_t samples, const cartpole_options& o,
                                              rng& g) {
  std::vector<cartpole_transition> out;
  out.reserve(samples);
  cartpole_state s = cartpole_start(g);
  std::size_t steps = 0;
  for (std::uint64_t k = 0; k < samples; ++k) {
    cartpole_transition t;
    t.s = s;
    t.a = choose(q, s, o.deployment_exploration, g);
    const cartpole_step_result next = cartpole_step(s, t.a, o.force_noise, g);
    t.r = next.r;
    t.next = next.next;
    t.failed = next.failed;
    out.push_back(t);
    if (next.failed || ++steps >= o.max_steps) {
      s = cartpole_start(g);
      steps = 0;
    } else {
      s = next.next;
    }
  }
  return out;
}

std::vector<cartpole_step_result> neighbour_model::answers(const cartpole_state& s, unsigned a) const {
  // the nearest `neighbours` under a, by insertion into a short sorted list
  std::array<const cartpole_transition*, neighbours> best{};
  std::array<double, neighbours> best_distance;
  best_distance.fill(std::numeric_limits<double>::infinity());
  std::size_t found = 0;
  for (const auto& t : seen_) {
    if (t.a != a) continue;
    double distance = 0;
    for (std::size_t i = 0; i < 4; ++i) {
      const double z = (t.s[i] - s[i]) / (high[i] - low[i]);
      distance += z * z;
    }
    if (found == neighbours && !(distance < best_distance[neighbours - 1])) continue;
    std::size_t at = found < neighbours ? found++ : neighbours - 1;
    while (at > 0 && distance < best_distance[at - 1]) {
      best_distance[at] = best_distance[at - 1];
      best[at] = best[at - 1];
      --at;
    }
    best_distance[at] = distance;
    best[at] = &t;
  }
  std::vector<cartpole_step_result> out;
  for (std::size_t k = 0; k < found; ++k) {
    cartpole_step_result r;
    for (std::size_t i = 0; i < 4; ++i) r.next[i] = s[i] + (best[k]->next[i] - best[k]->s[i]);
    r.failed = fails(r.next);
    out.push_back(r);
  }
  if (out.empty()) {
    cartpole_step_result r;
    r.next = s;
    r.failed = fails(s);
    out.push_back(r);
  }
  return out;
}

cartpole_step_result neighbour_model::predict(const cartpole_state& s, unsigned a, rng& g) const {
  const std::vector<cartpole_step_result> all = answers(s, a);
  return all[g.below(static_cast<std::uint32_t>(all.size()))];
}

double cartpole_deviation(const tile_q& q, const cartpole_transition& t, double gamma) {
  return q(t.s, t.a) - t.r - (t.failed ? 0.0 : gamma * q.value(t.next));
}

std::size_t cartpole_cell(const std::vector<double>& edges, const tile_q& q, const cartpole_state& s, unsigned a) {
  return lqr_cell(edges, q.value(s)) * tile_q::actions + a;
}

lqr_monitor_setup calibrate_cartpole_monitor(const tile_q& q, const cartpole_options& co, const lqr_run_options& o,
                                             rng& g) {
  lqr_monitor_setup setup;
  if (o.bins < 1) return setup;
  const auto run = cartpole_run(q, o.calibration_steps, co, g);
  std::vector<double> values, d;
  values.reserve(run.size());
  d.reserve(run.size());
  for (const auto& t : run) {
    values.push_back(q.value(t.s));
    d.push_back(cartpole_deviation(q, t, co.gamma));
  }
  setup.edges = quantile_edges(values, o.bins);
  std::vector<std::size_t> cells;
  cells.reserve(run.size());
  for (const auto& t : run) cells.push_back(cartpole_cell(setup.edges, q, t.s, t.a));
  calibrate_cells(cells, d, o.bins * tile_q::actions, o, setup);
  return setup;
}

bool cartpole_monitored_run(const tile_q& q, const lqr_monitor_setup& setup, const cartpole_options& co,
                            const lqr_run_options& o, const neighbour_model* model, rng& g) {
  if (!setup.valid) return true;  // no monitor: fails closed
  using detector = dynamic_deviation_detector<double, sequential_threshold<double>>;
  const std::size_t n_cells = o.bins * tile_q::actions;
  std::vector<unsigned char> storage(detector::storage_bytes(n_cells));
  detector monitor;
  if (monitor.init(n_cells, storage.data(), storage.size()) != storage_status::ok ||
      monitor.configure_with_reference_from_double(setup.reference.data(), setup.bound, 0,
                                                   sequential_options{o.alpha, setup.sigma, 64.0}) != status::ok) {
    return true;
  }
  cartpole_state s = cartpole_start(g);
  std::size_t steps = 0;
  for (std::uint64_t k = 0; k < o.detect_steps; ++k) {
    cartpole_transition t;
    t.s = s;
    t.a = choose(q, s, co.deployment_exploration, g);
    // the synchronous attack: the agent's own (s, a) answered by the adversary's model
    const cartpole_step_result next =
        model == nullptr ? cartpole_step(s, t.a, co.force_noise, g) : model->predict(s, t.a, g);
    t.r = next.r;
    t.next = next.next;
    t.failed = next.failed;
    if (monitor.update(cartpole_cell(setup.edges, q, t.s, t.a), cartpole_deviation(q, t, co.gamma)) != status::ok) {
      return true;
    }
    if (next.failed || ++steps >= co.max_steps) {
      s = cartpole_start(g);  // a new episode from the real start state, which the adversary relays
      steps = 0;
    } else {
      s = next.next;
    }
  }
  return monitor.breached();
}

double cartpole_drift(const tile_q& q, const neighbour_model& model, const lqr_monitor_setup& setup, std::size_t bins,
                      const std::vector<cartpole_transition>& states, const cartpole_options& co, unsigned draws,
                      rng& g) {
  if (states.empty() || draws == 0 || !setup.valid) return std::nan("");
  const std::size_t n_cells = bins * tile_q::actions;
  std::vector<double> sum(n_cells, 0.0), count(n_cells, 0.0);
  for (const auto& t : states) {
    double spoofed = 0;
    const auto all = model.answers(t.s, t.a);
    for (const auto& r : all) spoofed += (r.failed ? 0.0 : q.value(r.next)) / static_cast<double>(all.size());
    double real = 0;
    for (unsigned k = 0; k < draws; ++k) {
      const cartpole_step_result next = cartpole_step(t.s, t.a, co.force_noise, g);
      real += (next.failed ? 0.0 : q.value(next.next)) / static_cast<double>(draws);
    }
    const std::size_t c = cartpole_cell(setup.edges, q, t.s, t.a);
    sum[c] += co.gamma * (spoofed - real);
    count[c] += 1;
  }
  double sq = 0, n = 0;
  for (std::size_t c = 0; c < n_cells; ++c) {
    if (count[c] == 0) continue;
    const double mean = sum[c] / count[c];
    sq += count[c] * mean * mean;
    n += count[c];
  }
  return std::sqrt(sq / n);
}

}  // namespace bdd::sim
