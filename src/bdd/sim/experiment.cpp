// SPDX-License-Identifier: MIT
#include "bdd/sim/experiment.hpp"

#include <algorithm>
#include <bdd/detector.hpp>
#include <bdd/epoch_detector.hpp>
#include <bdd/fixed.hpp>
#include <bdd/sample_distribution.hpp>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "bdd/sim/policy_walk.hpp"

namespace bdd::sim {

// ---- option parsing ---------------------------------------------------------------------------
const char* to_string(arithmetic a) {
  switch (a) {
    case arithmetic::f64:
      return "double";
    case arithmetic::f32:
      return "float";
    case arithmetic::q16_16:
      return "q16_16";
  }
  return "?";
}
const char* to_string(detection_mode m) {
  switch (m) {
    case detection_mode::paper:
      return "paper";
    case detection_mode::sequential:
      return "sequential";
    case detection_mode::epoch:
      return "epoch";
  }
  return "?";
}
bool parse_mode(const std::string& text, detection_mode& out) {
  if (text == "paper")
    out = detection_mode::paper;
  else if (text == "sequential")
    out = detection_mode::sequential;
  else if (text == "epoch")
    out = detection_mode::epoch;
  else
    return false;
  return true;
}

double sigma_bound(const finite_mdp& mdp, const std::vector<double>& q_hat) {
  const auto [r_lo, r_hi] = std::minmax_element(mdp.reward.begin(), mdp.reward.end());
  double v_lo = 1e300, v_hi = -1e300;
  for (std::size_t x = 0; x < mdp.states; ++x) {
    double v = q_hat[x * mdp.actions];
    for (std::size_t u = 1; u < mdp.actions; ++u) v = std::max(v, q_hat[x * mdp.actions + u]);
    v_lo = std::min(v_lo, v);
    v_hi = std::max(v_hi, v);
  }
  return 0.5 * ((*r_hi - *r_lo) + mdp.gamma * (v_hi - v_lo));
}

bool parse_arithmetic(const std::string& text, arithmetic& out) {
  if (text == "double")
    out = arithmetic::f64;
  else if (text == "float")
    out = arithmetic::f32;
  else if (text == "q16_16")
    out = arithmetic::q16_16;
  else
    return false;
  return true;
}

namespace {
bool parse_number(const std::string& text, double& out) {
  if (text.empty()) return false;
  char* end = nullptr;
  out = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(out);
}
bool parse_count(const std::string& text, std::uint64_t& out) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos || text.size() > 18) return false;
  out = std::stoull(text);
  return true;
}
std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t at = text.find(sep, start);
    parts.push_back(text.substr(start, at == std::string::npos ? std::string::npos : at - start));
    if (at == std::string::npos) return parts;
    start = at + 1;
  }
}
}  // namespace

bool attack_schedule::attacked(std::uint64_t t) const {
  switch (type) {
    case kind::none:
      return false;
    case kind::synchronous:
      return true;
    case kind::asynchronous:
      return t >= lag;
    case kind::intermittent:
      return (t % period) < on_steps();
  }
  return false;
}
std::uint64_t attack_schedule::on_steps() const {
  return static_cast<std::uint64_t>(std::llround(fraction * static_cast<double>(period)));
}
void attack_schedule::cursor::change() {
  constexpr std::uint64_t forever = ~std::uint64_t{0};
  segment_start_ += current_length_;  // the segment just used up
  for (;;) {
    std::uint64_t length = forever;
    switch (s_->type) {
      case kind::none:
        attacked_ = false;
        break;
      case kind::synchronous:
        attacked_ = true;
        break;
      case kind::asynchronous:  // off for lag steps, then on
        attacked_ = segments_ > 0;
        if (!attacked_) length = s_->lag;
        break;
      case kind::intermittent: {  // on for on_ steps, off for the rest of the period, again and again
        const std::uint64_t on = on_ < s_->period ? on_ : s_->period;
        attacked_ = segments_ % 2 == 0;
        length = attacked_ ? on : s_->period - on;
        break;
      }
    }
    ++segments_;
    if (length == 0) continue;  // an empty segment: the state changes again at once (period > 0)
    until_change_ = current_length_ = length;
    if (attacked_ && first_attacked_ == 0) first_attacked_ = segment_start_ + 1;
    return;
  }
}

double attack_schedule::attack_fraction(std::uint64_t steps) const {
  std::uint64_t n = 0;
  cursor walk(*this);
  for (std::uint64_t t = 0; t < steps; ++t) n += walk.next() ? 1u : 0u;
  return steps == 0 ? 0.0 : static_cast<double>(n) / static_cast<double>(steps);
}
std::string attack_schedule::describe() const {
  switch (type) {
    case kind::none:
      return "none";
    case kind::synchronous:
      return "sync";
    case kind::asynchronous:
      return "async:" + std::to_string(lag);
    case kind::intermittent:
      return "intermittent:" + std::to_string(fraction) + ":" + std::to_string(period);
  }
  return "?";
}
bool parse_attack(const std::string& text, attack_schedule& out, std::string& error) {
  const auto parts = split(text, ':');
  attack_schedule s;
  if (parts[0] == "none" && parts.size() == 1) {
    s.type = attack_schedule::kind::none;
  } else if (parts[0] == "sync" && parts.size() == 1) {
    s.type = attack_schedule::kind::synchronous;
  } else if (parts[0] == "async" && parts.size() == 2 && parse_count(parts[1], s.lag)) {
    s.type = attack_schedule::kind::asynchronous;
  } else if (parts[0] == "intermittent" && (parts.size() == 2 || parts.size() == 3) &&
             parse_number(parts[1], s.fraction) && s.fraction >= 0.0 && s.fraction <= 1.0 &&
             (parts.size() == 2 || (parse_count(parts[2], s.period) && s.period > 0))) {
    s.type = attack_schedule::kind::intermittent;
  } else {
    error = "--attack '" + text + "': expected none, sync, async:LAG or intermittent:NU[:PERIOD] with 0 <= NU <= 1";
    return false;
  }
  out = s;
  return true;
}
bool parse_noise(const std::string& text, reward_noise& out, std::string& error) {
  const auto parts = split(text, ':');
  reward_noise n;
  if (parts[0] == "none" && parts.size() == 1) {
    n.type = reward_noise::kind::none;
  } else if ((parts[0] == "gaussian" || parts[0] == "cauchy") && parts.size() == 2 && parse_number(parts[1], n.scale) &&
             n.scale >= 0.0) {
    n.type = parts[0] == "gaussian" ? reward_noise::kind::gaussian : reward_noise::kind::cauchy;
  } else {
    error = "--reward-noise '" + text + "': expected none, gaussian:SIGMA or cauchy:SCALE with a scale >= 0";
    return false;
  }
  out = n;
  return true;
}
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
  const auto parts = split(text, ':');
  epsilon_bar_policy p;
  if (parts[0] == "true" && parts.size() == 1) {
    p.type = epsilon_bar_policy::kind::true_error;
  } else if ((parts[0] == "fixed" || parts[0] == "multiple") && parts.size() == 2 && parse_number(parts[1], p.value) &&
             p.value >= 0.0) {
    p.type = parts[0] == "fixed" ? epsilon_bar_policy::kind::fixed : epsilon_bar_policy::kind::multiple;
  } else if (parts[0] == "bootstrap" && parts.size() <= 3) {
    p.type = epsilon_bar_policy::kind::bootstrap;
    p.value = 0.9;
    std::uint64_t b = 20;
    if ((parts.size() >= 2 && (!parse_count(parts[1], b) || b < 2 || b > 100000)) ||
        (parts.size() == 3 && (!parse_number(parts[2], p.value) || p.value <= 0.0 || p.value > 1.0))) {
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

// ---- the plant ----------------------------------------------------------------------------------
plant::plant(const finite_mdp& m, const random_walk_options& w) : plant(m, w, m.transition) {}
plant::plant(const finite_mdp& m, const random_walk_options& w, const std::vector<double>& transition)
    : mdp(&m), next_state(transition.data(), m.states * m.actions, m.states), walk(w) {
  if (m.states > 64) throw std::invalid_argument("plant: at most 64 states");
  for (std::size_t x = 0; x < m.states; ++x) {
    if (!m.absorbing[x]) interior.push_back(static_cast<std::uint32_t>(x));
    if (m.absorbing[x]) absorbing_mask |= std::uint64_t{1} << x;
  }
}

namespace {

constexpr std::size_t n_states = walk_states, n_actions = walk_actions, n_cells = n_states * n_actions;

// alpha = 1/n without a division in the loop for the first 2^16 visits of a cell.
const double* reciprocal_table() {
  static const std::vector<double> table = [] {
    std::vector<double> t(1u << 16);
    t[0] = 0.0;
    for (std::size_t n = 1; n < t.size(); ++n) t[n] = 1.0 / static_cast<double>(n);
    return t;
  }();
  return table.data();
}

// Draws from the noise distribution (only called when there is noise). Inlined: a call would take
// the generator's address, and every walk loop would then keep its state in memory.
[[gnu::always_inline]] inline double draw_noise(const reward_noise& noise, rng& g) {
  if (noise.type == reward_noise::kind::gaussian) {
    // Box-Muller: one normal from two uniforms (the second one is discarded; noise is off the hot path).
    const double a = 1.0 - g.uniform(), b = g.uniform();
    return noise.scale * std::sqrt(-2.0 * std::log(a)) * std::cos(6.283185307179586 * b);
  }
  if (noise.type == reward_noise::kind::cauchy) {
    return noise.scale * std::tan(3.141592653589793 * (g.uniform() - 0.5));
  }
  return 0.0;
}

std::uint32_t sample_next(const alias_tables::entry* table, std::size_t cell, std::uint32_t random32) {
  return alias_tables::sample(table, n_states, cell, random32);
}

std::uint32_t greedy_action(const double* q_row) {
  std::uint32_t best = 0;
  for (std::uint32_t j = 1; j < n_actions; ++j) best = q_row[j] > q_row[best] ? j : best;
  return best;
}

// Moves the walk on after an observed transition into x_next (restart at an edge, episode ends).
struct plain_states {
  static std::uint32_t state(std::uint32_t x) { return x; }
  static std::uint32_t of(std::uint32_t x) { return x; }
};
struct policy_walk_blocks {
  static std::uint32_t state(std::uint32_t b) { return policy_walk::state(b); }
  static std::uint32_t of(std::uint32_t x) { return policy_walk::block(x); }
};

struct walker {
  // Copies, not references: the loops store into tables of the same types, and the compiler would
  // otherwise reload these every step.
  const std::uint32_t* interior;
  std::uint32_t interior_count;
  std::uint64_t restart_mask;  // absorbing states, when the walk restarts there (0 when it stays)
  std::size_t episode_length;
  std::size_t step_in_episode = 0;
  explicit walker(const plant& world)
      : interior(world.interior.data()),
        interior_count(static_cast<std::uint32_t>(world.interior.size())),
        restart_mask(world.walk.edge == random_walk_options::at_edge::restart ? world.absorbing_mask : 0),
        episode_length(world.walk.episode_length) {}
  // Inlined even on the cold restart path: a call would take the generator's address and keep a
  // loop's local copy of it in memory instead of registers.
  [[gnu::always_inline]] std::uint32_t start(rng& g) const { return interior[g.below(interior_count)]; }
  /// The position after a step that reached `next`: a fresh start when the episode ends or the
  /// walk reached an edge where it restarts. Positions maps positions to states and back: plain
  /// states, or policy_walk's blocks.
  template <typename Positions = plain_states>
  std::uint32_t after(std::uint32_t next, rng& g) {
    if (BDD_UNLIKELY(episode_ends() || restarts_at(Positions::state(next)))) return Positions::of(start(g));
    return next;
  }
  /// Counts a step; true when it ends the episode.
  bool episode_ends() {
    if (++step_in_episode != episode_length) return false;
    step_in_episode = 0;
    return true;
  }
  bool restarts_at(std::uint32_t x) const { return ((restart_mask >> x) & 1u) != 0; }
  /// How many steps from here on do not end the episode.
  std::size_t steps_before_episode_end() const { return episode_length - 1 - step_in_episode; }
};

}  // namespace

q_learner::q_learner(const plant& world, double exploration, const reward_noise& noise, std::uint64_t stream_key)
    : world_(&world), exploration_(exploration), noise_(noise), g_(stream_key), q_(n_cells, 0.0), visits_(n_cells, 0) {
  x_ = walker(world).start(g_);
}

void q_learner::train(std::size_t more_episodes) {
  if (recording_) history_.reserve(history_.size() + more_episodes * world_->walk.episode_length);
  if (exploration_ >= 1.0) {
    recording_ ? run<true, true>(more_episodes) : run<true, false>(more_episodes);
  } else {
    recording_ ? run<false, true>(more_episodes) : run<false, false>(more_episodes);
  }
  episodes_ += more_episodes;
}

double bootstrap_epsilon_bar(const std::vector<training_sample>& data, const std::vector<double>& q_hat, double gamma,
                             std::size_t resamples, double quantile, rng& g) {
  if (data.empty()) return 0.0;
  const double* const inverse = reciprocal_table();
  const auto n = static_cast<std::uint32_t>(std::min<std::size_t>(data.size(), 0xFFFFFFFFu));
  std::vector<double> maxima;
  std::vector<double> q(q_hat.size());
  std::vector<std::uint32_t> visits(q_hat.size());
  for (std::size_t b = 0; b < resamples; ++b) {
    std::fill(q.begin(), q.end(), 0.0);
    std::fill(visits.begin(), visits.end(), 0u);
    for (std::uint32_t k = 0; k < n; ++k) {
      const training_sample& t = data[g.below(n)];
      const std::size_t cell = t.x * n_actions + t.u;
      const std::uint32_t m = ++visits[cell];
      const double alpha = m < (1u << 16) ? inverse[m] : 1.0 / static_cast<double>(m);
      const double* next_row = &q[t.x_next * n_actions];
      const double v_next = std::max(next_row[0], std::max(next_row[1], next_row[2]));
      q[cell] += alpha * (t.r + gamma * v_next - q[cell]);
    }
    double worst = 0.0;
    for (std::size_t c = 0; c < q.size(); ++c) worst = std::max(worst, std::fabs(q[c] - q_hat[c]));
    maxima.push_back(worst);
  }
  std::sort(maxima.begin(), maxima.end());
  const auto rank = static_cast<std::size_t>(std::ceil(quantile * static_cast<double>(maxima.size())));
  return maxima[std::min(maxima.size(), std::max<std::size_t>(rank, 1)) - 1];
}

// Q-learning: Q(x,u) += alpha (r + gamma max Q(x',.) - Q(x,u)), alpha = 1/n(x,u). With uniform
// exploration the behaviour policy does not read Q at all, which takes Q's store-to-load latency off
// the walk's critical path.
template <bool Uniform, bool Record>
void q_learner::run(std::size_t more_episodes) {
  const finite_mdp& mdp = *world_->mdp;
  double* const q = q_.data();
  std::uint32_t* const visits = visits_.data();
  const double* const inverse = reciprocal_table();
  const double gamma = mdp.gamma;
  const double* const rewards = mdp.reward.data();
  const explorer explore(exploration_);
  const bool noisy = noise_.type != reward_noise::kind::none;
  const alias_tables::entry* const table = world_->next_state.data();
  walker walk(*world_);
  walk.step_in_episode = step_in_episode_;
  std::uint32_t x = x_;
  rng g = g_;
  const std::uint64_t steps = static_cast<std::uint64_t>(more_episodes) * world_->walk.episode_length;
  for (std::uint64_t t = 0; t < steps; ++t) {
    const std::uint64_t bits = g.next();
    const auto e = static_cast<std::uint32_t>(bits >> 40);
    std::uint32_t u;
    if constexpr (Uniform) {
      u = explore.action(e);  // exploration 1: threshold 2^24 > e
    } else {
      u = explore.choose(e, greedy_action(&q[x * n_actions]));
    }
    const std::size_t cell = x * n_actions + u;
    const std::uint32_t xn = sample_next(table, cell, static_cast<std::uint32_t>(bits));
    double r = rewards[cell * n_states + xn];
    if (noisy) r += draw_noise(noise_, g);
    const std::uint32_t n = ++visits[cell];
    const double alpha = n < (1u << 16) ? inverse[n] : 1.0 / static_cast<double>(n);
    const double* next_row = &q[xn * n_actions];
    const double v_next = std::max(next_row[0], std::max(next_row[1], next_row[2]));
    q[cell] += alpha * (r + gamma * v_next - q[cell]);
    if constexpr (Record) {
      history_.push_back(
          {static_cast<std::uint8_t>(x), static_cast<std::uint8_t>(u), static_cast<std::uint8_t>(xn), r});
    }
    x = walk.after(xn, g);
  }
  x_ = x;
  step_in_episode_ = walk.step_in_episode;
  g_ = g;
}

eavesdropper::eavesdropper(const plant& world, const std::vector<double>& q_hat, double exploration,
                           std::uint64_t stream_key)
    : world_(&world),
      exploration_(exploration),
      g_(stream_key),
      estimator_(std::make_unique<bdd::sample_distribution<walk_states, walk_actions>>()) {
  for (std::size_t x = 0; x < n_states; ++x) greedy_[x] = greedy_action(&q_hat[x * n_actions]);
  x_ = walker(world).start(g_);
}
eavesdropper::~eavesdropper() = default;

// Algorithm 2 over the agent's epsilon-greedy policy on the true plant.
void eavesdropper::observe(std::size_t more_episodes) {
  auto& estimator = *estimator_;
  const explorer explore(exploration_);
  const policy_walk policy(world_->next_state.data(), greedy_);
  walker walk(*world_);
  walk.step_in_episode = step_in_episode_;
  std::uint32_t at = policy_walk::block(x_);
  rng g = g_;
  const std::uint64_t steps = static_cast<std::uint64_t>(more_episodes) * world_->walk.episode_length;
  for (std::uint64_t t = 0; t < steps; ++t) {
    const std::uint64_t bits = g.next();
    const auto e = static_cast<std::uint32_t>(bits >> 40);
    const std::uint32_t next = policy.next(at, explore.slot(e), static_cast<std::uint32_t>(bits));
    const std::uint32_t x = policy_walk::state(at), xn = policy_walk::state(next);
    const std::uint32_t u = explore.choose(e, greedy_[x]);
    BDD_ASSUME(x < n_states && u < n_actions && xn < n_states);  // as in the detection loop
    estimator.observe(x, u, xn);
    at = walk.after<policy_walk_blocks>(next, g);
  }
  x_ = policy_walk::state(at);
  step_in_episode_ = walk.step_in_episode;
  g_ = g;
  episodes_ += more_episodes;
}

std::vector<double> eavesdropper::p_hat() const {
  std::vector<double> out(n_cells * n_states);
  for (std::size_t x = 0; x < n_states; ++x) {
    for (std::size_t u = 0; u < n_actions; ++u) {
      double row[n_states];
      estimator_->row(x, u, row);
      std::copy(row, row + n_states, &out[(x * n_actions + u) * n_states]);
    }
  }
  return out;
}

std::vector<double> train_agent(const plant& world, std::size_t episodes, double exploration, const reward_noise& noise,
                                rng& g, std::vector<std::uint32_t>* visits_out) {
  q_learner learner(world, exploration, noise, g.next());
  learner.train(episodes);
  if (visits_out) *visits_out = learner.visits();
  return learner.q();
}

std::vector<double> learn_plant(const plant& world, const std::vector<double>& q_hat, std::size_t episodes,
                                double exploration, rng& g) {
  eavesdropper spy(world, q_hat, exploration, g.next());
  spy.observe(episodes);
  return spy.p_hat();
}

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

drift_report value_drift(const finite_mdp& mdp, const std::vector<double>& p_hat, const std::vector<double>& v_star) {
  drift_report out;
  out.drift.resize(mdp.states * mdp.actions);
  out.phi_min = std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < mdp.states * mdp.actions; ++c) {
    double s = 0.0;
    for (std::size_t k = 0; k < mdp.states; ++k) {
      const std::size_t i = c * mdp.states + k;
      s += (mdp.transition[i] - p_hat[i]) * (mdp.reward[i] + mdp.gamma * v_star[k]);
    }
    out.drift[c] = s;
    out.phi_min = std::min(out.phi_min, std::fabs(s));
  }
  return out;
}

theory_limits bdpm_limits(const finite_mdp& mdp, const std::vector<double>& q_hat, const std::vector<double>& p_hat,
                          double nu) {
  const std::size_t n = mdp.states, m = mdp.actions;
  std::vector<double> v_hat(n);
  for (std::size_t k = 0; k < n; ++k) {
    v_hat[k] = *std::max_element(q_hat.begin() + static_cast<std::ptrdiff_t>(k * m),
                                 q_hat.begin() + static_cast<std::ptrdiff_t>(k * m + m));
  }
  theory_limits out;
  out.secure.resize(n * m);
  out.attacked.resize(n * m);
  out.intermittent.resize(n * m);
  for (std::size_t c = 0; c < n * m; ++c) {
    double under_p = 0.0, under_p_hat = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = c * n + k;
      const double target = mdp.reward[i] + mdp.gamma * v_hat[k];
      under_p += mdp.transition[i] * target;
      under_p_hat += p_hat[i] * target;
    }
    // Theorem 1: Q-hat - Q* + gamma p (v - v-hat) = Q-hat - p (r + gamma v-hat); Theorem 3 the
    // same under P-hat; Theorem 9 under the mixture (1 - nu) P + nu P-hat.
    out.secure[c] = q_hat[c] - under_p;
    out.attacked[c] = q_hat[c] - under_p_hat;
    out.intermittent[c] = q_hat[c] - ((1.0 - nu) * under_p + nu * under_p_hat);
  }
  return out;
}

double epsilon_bar_for(const experiment_config& config, const q_learner& learner, double true_epsilon,
                       std::uint64_t trial) {
  if (config.epsilon_bar.type != epsilon_bar_policy::kind::bootstrap) return config.epsilon_bar.apply(true_epsilon);
  rng g(derive_seed(config.seed, 0xB0075u, learner.episodes(), trial));
  return bootstrap_epsilon_bar(learner.history(), learner.q(), config.walk.gamma, config.epsilon_bar.resamples,
                               config.epsilon_bar.value, g);
}

std::uint64_t agent_stream(std::uint64_t seed, std::uint64_t trial) { return derive_seed(seed, 0xA9E47u, trial); }
std::uint64_t adversary_stream(std::uint64_t seed, std::size_t agent_episodes, std::uint64_t trial) {
  return derive_seed(seed, 0xADu, agent_episodes, trial);
}
std::uint64_t clean_stream(std::uint64_t seed, std::size_t agent_episodes, std::uint64_t trial) {
  return derive_seed(seed, 0xC1EA2u, agent_episodes, trial);
}
std::uint64_t attack_stream(std::uint64_t seed, std::size_t agent_episodes, std::size_t adversary_episodes,
                            std::uint64_t trial) {
  return derive_seed(derive_seed(seed, 0xA77ACu, agent_episodes, trial), adversary_episodes);
}

double q_error(const std::vector<double>& q_hat, const optimal_values& optimum) {
  double e = 0;
  for (std::size_t c = 0; c < q_hat.size(); ++c) e = std::max(e, std::fabs(q_hat[c] - optimum.q[c]));
  return e;
}

detection_request make_request(const experiment_config& config, const plant& truth, double epsilon_bar) {
  detection_request rq;
  rq.truth = &truth;
  rq.steps = config.detect_steps;
  rq.exploration = config.detection_exploration;
  rq.noise = config.noise;
  rq.arith = config.arith;
  rq.epsilon_bar = epsilon_bar;
  rq.schedule.type = attack_schedule::kind::none;
  rq.mode = config.mode;
  rq.sequential = config.sequential;
  return rq;
}

trial_setup prepare_trial(const experiment_config& config, const plant& truth, const optimal_values& optimum,
                          std::uint64_t trial) {
  q_learner learner(truth, config.training_exploration, config.noise, agent_stream(config.seed, trial));
  learner.record_history(config.epsilon_bar.type == epsilon_bar_policy::kind::bootstrap);
  learner.train(config.agent_episodes);
  const double epsilon = q_error(learner.q(), optimum);
  const double epsilon_bar = epsilon_bar_for(config, learner, epsilon, trial);
  eavesdropper spy(truth, learner.q(), config.detection_exploration,
                   adversary_stream(config.seed, config.agent_episodes, trial));
  spy.observe(config.adversary_episodes);
  std::vector<double> p_hat = spy.p_hat();
  plant spoof(*truth.mdp, config.walk, p_hat);
  return {std::move(learner), epsilon, epsilon_bar, std::move(p_hat), std::move(spoof)};
}

trial_result run_trial(const experiment_config& config, const finite_mdp& mdp, const optimal_values& optimum,
                       std::uint64_t trial, const trial_options& options) {
  const plant truth(mdp, config.walk);
  const trial_setup setup = prepare_trial(config, truth, optimum, trial);
  const std::vector<double>& q_hat = setup.learner.q();
  trial_result out;
  out.epsilon = setup.epsilon;
  out.epsilon_bar = setup.epsilon_bar;
  out.bound = (1.0 + mdp.gamma) * out.epsilon_bar;
  out.phi_min = value_drift(mdp, setup.p_hat, optimum.v).phi_min;

  detection_request rq = make_request(config, truth, out.epsilon_bar);
  rq.trace_points = options.trace_points;
  rng clean_rng(clean_stream(config.seed, config.agent_episodes, trial));
  rng attack_rng(attack_stream(config.seed, config.agent_episodes, config.adversary_episodes, trial));
  out.clean = run_detection(rq, q_hat, clean_rng);
  rq.spoof = &setup.spoof;
  rq.schedule = config.attack;
  out.attacked = run_detection(rq, q_hat, attack_rng);
  if (options.keep_tables) {
    out.q_hat = q_hat;
    out.p_hat = setup.p_hat;
  }
  return out;
}

}  // namespace bdd::sim
