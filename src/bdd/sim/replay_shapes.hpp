// SPDX-License-Identifier: MIT
// bdd/sim/replay_shapes.hpp -- internal to replay: the detector run for one shape, arithmetic and mode.
// Split over replay_paper.cpp and replay_sequential.cpp so that the ~400 instantiations compile in
// parallel.
#ifndef BDD_SIM_REPLAY_SHAPES_HPP
#define BDD_SIM_REPLAY_SHAPES_HPP

#include <array>
#include <bdd/detector.hpp>
#include <bdd/snapshot.hpp>
#include <memory>
#include <string>
#include <utility>

#include "bdd/sim/replay.hpp"

namespace bdd::sim::replay_detail {

struct replay_input {
  const q_table* q;
  const std::vector<transition_record>* records;
  double gamma, epsilon_bar;
  std::uint64_t min_samples;
  replay_mode mode;
};

inline bdd::paper_options options_for(const replay_mode&, bdd::paper_options) { return {}; }
inline bdd::sequential_options options_for(const replay_mode& m, bdd::sequential_options) {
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
                                              options_for(in.mode, typename Threshold::options{}));
      s != bdd::status::ok) {
    error = std::string("the detector refused its configuration: ") + bdd::to_string(s);
    return false;
  }
  if (!in.mode.resume_from.empty()) {
    const auto& b = in.mode.resume_from;
    if (const auto s = bdd::restore_snapshot(*d, b.data(), b.size()); s != bdd::snapshot_status::ok) {
      error = std::string("the detector refused the snapshot: ") + bdd::to_string(s) +
              (s == bdd::snapshot_status::other_configuration
                   ? " (it was taken under another Q-hat, gamma, epsilon_bar, min_samples or options)"
                   : "");
      return false;
    }
  }
  for (const auto& t : *in.records) d->update(t.x, t.u, traits::from_double(t.r), t.x_next);
  out.snapshot.resize(bdd::snapshot_size<detector_type>);
  (void)bdd::save_snapshot(*d, out.snapshot.data(), out.snapshot.size());  // ok: configured, sized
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

using shape_fn = bool (*)(const replay_input&, arithmetic, replay_result&, std::string&);
inline constexpr std::size_t max_small_states = 16, max_small_actions = 4;

template <std::size_t S, std::size_t A, template <class> class Threshold>
bool run_shape(const replay_input& in, arithmetic arith, replay_result& out, std::string& error) {
  switch (arith) {
    case arithmetic::f64:
      return run<S, A, double, Threshold<double>>(in, out, error);
    case arithmetic::f32:
      return run<S, A, float, Threshold<float>>(in, out, error);
    case arithmetic::q16_16:
      return run<S, A, bdd::q16_16, Threshold<bdd::q16_16>>(in, out, error);
  }
  return false;
}

template <template <class> class Threshold, std::size_t... I>
constexpr std::array<shape_fn, sizeof...(I)> small_table(std::index_sequence<I...>) {
  return {&run_shape<I / max_small_actions + 1, I % max_small_actions + 1, Threshold>...};
}

/// The function for a shape, or nullptr: defined in replay_paper.cpp and replay_sequential.cpp.
shape_fn find_paper_shape(std::size_t states, std::size_t actions);
shape_fn find_sequential_shape(std::size_t states, std::size_t actions);

template <template <class> class Threshold>
shape_fn find_shape(std::size_t states, std::size_t actions) {
  static constexpr auto small =
      small_table<Threshold>(std::make_index_sequence<max_small_states * max_small_actions>{});
  if (states >= 1 && states <= max_small_states && actions >= 1 && actions <= max_small_actions) {
    return small[(states - 1) * max_small_actions + (actions - 1)];
  }
  if (states == 64 && actions == 8) return &run_shape<64, 8, Threshold>;
  if (states == 256 && actions == 16) return &run_shape<256, 16, Threshold>;
  return nullptr;
}

}  // namespace bdd::sim::replay_detail

#endif
