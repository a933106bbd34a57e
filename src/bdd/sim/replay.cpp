#include "bdd/sim/replay.hpp"

#include <bdd/detector.hpp>

#include <array>
#include <cstdio>
#include <memory>
#include <utility>

namespace bdd::sim {
namespace {

struct replay_input {
  const q_table* q;
  const std::vector<transition_record>* records;
  double gamma, epsilon_bar;
  std::uint64_t min_samples;
  replay_mode mode;
};

template <typename Options> Options options_of(const replay_mode&) { return {}; }
template <> bdd::sequential_options options_of<bdd::sequential_options>(const replay_mode& m) {
  bdd::sequential_options o;
  o.alpha = m.alpha;
  o.sigma = m.sigma;
  o.rho_samples = m.rho_samples;
  return o;
}

template <std::size_t S, std::size_t A, typename Value, typename Threshold>
bool run(const replay_input& in, replay_result& out, std::string& error) {
  using detector_type = bdd::detector<S, A, Value, Threshold>;
  using traits = bdd::numeric_traits<Value>;
  double q[S][A];
  for (std::size_t i = 0; i < S * A; ++i) q[i / A][i % A] = in.q->values[i];
  // Large shapes would crowd the stack: keep the detector on the heap here (host code).
  auto d = std::make_unique<detector_type>();
  if (const auto s = d->configure_from_double(q, in.gamma, in.epsilon_bar, in.min_samples,
                                              options_of<typename Threshold::options>(in.mode));
      s != bdd::status::ok) {
    error = std::string("the detector refused its configuration: ") + bdd::to_string(s);
    return false;
  }
  for (const auto& t : *in.records) d->update(t.x, t.u, traits::from_double(t.r), t.x_next);
  const auto v = d->check();
  out.breach = v.breach;
  out.max_abs_mean = traits::to_double(v.max_abs_mean);
  out.x = v.x;
  out.u = v.u;
  out.sign = v.sign;
  out.cells_kept = v.cells_kept;
  out.samples = v.samples;
  out.bound = traits::to_double(v.bound);
  for (std::uint8_t s = 1; s < bdd::status_count; ++s) {
    const auto n = d->rejections(static_cast<bdd::status>(s));
    if (n != 0) out.rejected.emplace_back(bdd::to_string(static_cast<bdd::status>(s)), n);
  }
  out.alarm = d->breached();
  out.alarm_sample = d->alarm().sample;
  out.alarm_x = d->alarm().x;
  out.alarm_u = d->alarm().u;
  out.alarm_sign = d->alarm().sign;
  out.alarm_statistic = traits::to_double(d->alarm().statistic);
  out.alarm_threshold = traits::to_double(d->alarm().threshold);
  out.threshold = traits::to_double(v.threshold);
  return true;
}

template <std::size_t S, std::size_t A, typename Value>
bool run_value(const replay_input& in, replay_result& out, std::string& error) {
  return in.mode.sequential ? run<S, A, Value, bdd::sequential_threshold<Value>>(in, out, error)
                            : run<S, A, Value, bdd::paper_threshold<Value>>(in, out, error);
}

template <std::size_t S, std::size_t A>
bool run_shape(const replay_input& in, arithmetic arith, replay_result& out, std::string& error) {
  switch (arith) {
    case arithmetic::f64: return run_value<S, A, double>(in, out, error);
    case arithmetic::f32: return run_value<S, A, float>(in, out, error);
    case arithmetic::q16_16: return run_value<S, A, bdd::q16_16>(in, out, error);
  }
  return false;
}

using shape_fn = bool (*)(const replay_input&, arithmetic, replay_result&, std::string&);
constexpr std::size_t max_small_states = 16, max_small_actions = 4;

template <std::size_t... I> constexpr std::array<shape_fn, sizeof...(I)> small_table(std::index_sequence<I...>) {
  return {&run_shape<I / max_small_actions + 1, I % max_small_actions + 1>...};
}
constexpr auto small_shapes = small_table(std::make_index_sequence<max_small_states * max_small_actions>{});

shape_fn find_shape(std::size_t states, std::size_t actions) {
  if (states >= 1 && states <= max_small_states && actions >= 1 && actions <= max_small_actions) {
    return small_shapes[(states - 1) * max_small_actions + (actions - 1)];
  }
  if (states == 64 && actions == 8) return &run_shape<64, 8>;
  if (states == 256 && actions == 16) return &run_shape<256, 16>;
  return nullptr;
}

}  // namespace

bool replay_shape_supported(std::size_t states, std::size_t actions) { return find_shape(states, actions) != nullptr; }
std::string replay_supported_shapes() { return "States <= 16 with Actions <= 4, 64x8, 256x16"; }

bool replay(const q_table& q, const std::vector<transition_record>& records, double gamma, double epsilon_bar,
            arithmetic arith, std::uint64_t min_samples, replay_result& out, std::string& error,
            const replay_mode& mode) {
  const shape_fn fn = find_shape(q.states, q.actions);
  if (fn == nullptr) {
    error = "a " + std::to_string(q.states) + "x" + std::to_string(q.actions) +
            " Q-table is not a shape replay is built for (" + replay_supported_shapes() + ")";
    return false;
  }
  out = replay_result{};
  return fn({&q, &records, gamma, epsilon_bar, min_samples, mode}, arith, out, error);
}

std::string format_replay(const replay_result& r) {
  char buf[128];
  std::string o;
  o += std::string("breach=") + (r.breach ? "1" : "0") + "\n";
  std::snprintf(buf, sizeof buf, "max_abs_mean=%.9g\n", r.max_abs_mean);
  o += buf;
  if (r.cells_kept > 0) {
    o += "x=" + std::to_string(r.x) + "\nu=" + std::to_string(r.u) + "\n";
  } else {
    o += "x=none\nu=none\n";
  }
  o += "sign=" + std::to_string(r.sign) + "\ncells_kept=" + std::to_string(r.cells_kept) +
       "\nsamples=" + std::to_string(r.samples) + "\n";
  std::snprintf(buf, sizeof buf, "bound=%.9g\nthreshold=%.9g\n", r.bound, r.threshold);
  o += buf;
  std::uint64_t total = 0;
  for (const auto& [reason, n] : r.rejected) {
    o += "rejected_" + reason + "=" + std::to_string(n) + "\n";
    total += n;
  }
  o += "rejected=" + std::to_string(total) + "\n";
  o += std::string("alarm=") + (r.alarm ? "1" : "0") + "\n";
  if (r.alarm) {
    o += "alarm_sample=" + std::to_string(r.alarm_sample) + "\nalarm_x=" + std::to_string(r.alarm_x) +
         "\nalarm_u=" + std::to_string(r.alarm_u) + "\nalarm_sign=" + std::to_string(r.alarm_sign) + "\n";
    std::snprintf(buf, sizeof buf, "alarm_statistic=%.9g\nalarm_threshold=%.9g\n", r.alarm_statistic, r.alarm_threshold);
    o += buf;
  }
  return o;
}

}  // namespace bdd::sim
