// SPDX-License-Identifier: MIT
// bdd/sim/shaped_monitor_table.hpp -- internal to shaped_monitor_*.cpp: the implementation for one
// shape and the table of shapes.
#ifndef BDD_SIM_SHAPED_MONITOR_TABLE_HPP
#define BDD_SIM_SHAPED_MONITOR_TABLE_HPP

#include <array>
#include <bdd/epoch_detector.hpp>
#include <bdd/fixed.hpp>
#include <utility>

#include "bdd/sim/shaped_monitor.hpp"

namespace bdd::sim::shaped_detail {

template <std::size_t S, std::size_t A, typename Value, typename Detector>
class monitor_of_shape final : public shaped_monitor<Value> {
 public:
  std::size_t states() const override { return S; }
  std::size_t actions() const override { return A; }
  bdd::status configure(const double* q_hat, double gamma, double epsilon_bar, std::uint64_t samples,
                        const bdd::sequential_options& options) override {
    // On the heap: a 256x16 table of doubles would crowd a worker thread's stack.
    const auto q = std::make_unique<double[][A]>(S);
    for (std::size_t i = 0; i < S * A; ++i) q[i / A][i % A] = q_hat[i];
    const double(&table)[S][A] = *reinterpret_cast<const double(*)[S][A]>(q.get());
    if constexpr (is_epoch_detector<Detector>) {
      return d_.configure_from_double(table, gamma, epsilon_bar, samples, options);
    } else if constexpr (Detector::threshold_type::prunes) {
      return d_.configure_from_double(table, gamma, epsilon_bar, samples);
    } else {
      return d_.configure_from_double(table, gamma, epsilon_bar, samples, options);
    }
  }
  bdd::status update(std::size_t x, std::size_t u, Value r, std::size_t x_next) override {
    return d_.update(x, u, r, x_next);
  }
  bdd::verdict<Value> check() const override { return d_.check(); }
  bool breached() const override { return d_.breached(); }
  bdd::alarm_record<Value> alarm() const override {
    const auto& a = d_.alarm();
    return {a.raised, a.sample, a.x, a.u, a.sign, a.statistic, a.threshold};
  }
  Value mean(std::size_t x, std::size_t u) const override { return d_.mean(x, u); }
  std::uint32_t visits(std::size_t x, std::size_t u) const override { return d_.visits(x, u); }
  std::uint32_t rejections(bdd::status reason) const override { return d_.rejections(reason); }
  std::vector<std::uint8_t> save() const override {
    std::vector<std::uint8_t> out(bdd::snapshot_size<Detector>);
    (void)bdd::save_snapshot(d_, out.data(), out.size());  // ok once configured; unconfigured: refused
    return out;
  }
  bdd::snapshot_status restore(const std::uint8_t* data, std::size_t size) override {
    return bdd::restore_snapshot(d_, data, size);
  }

 private:
  Detector d_;
};

template <std::size_t S, std::size_t A, typename Value, monitor_kind Kind>
using detector_for = std::conditional_t<
    Kind == monitor_kind::epoch, bdd::epoch_detector<S, A, Value>,
    std::conditional_t<Kind == monitor_kind::paper, bdd::detector<S, A, Value, bdd::paper_threshold<Value>>,
                       bdd::detector<S, A, Value, bdd::sequential_threshold<Value>>>>;

template <typename Value, monitor_kind Kind, std::size_t S, std::size_t A>
std::unique_ptr<shaped_monitor<Value>> make_one() {
  return std::make_unique<monitor_of_shape<S, A, Value, detector_for<S, A, Value, Kind>>>();
}
template <typename Value>
using maker = std::unique_ptr<shaped_monitor<Value>> (*)();

inline constexpr std::size_t small_states = 16, small_actions = 4;
inline constexpr std::size_t four_action_states[] = {20, 24, 25, 30, 32, 36, 40, 48, 49, 64};

template <typename Value, monitor_kind Kind, std::size_t... I>
constexpr std::array<maker<Value>, sizeof...(I)> small_makers(std::index_sequence<I...>) {
  return {&make_one<Value, Kind, I / small_actions + 1, I % small_actions + 1>...};
}
template <typename Value, monitor_kind Kind, std::size_t... I>
constexpr std::array<maker<Value>, sizeof...(I)> four_action_makers(std::index_sequence<I...>) {
  return {&make_one<Value, Kind, four_action_states[I], 4>...};
}

/// The maker for a shape, or nullptr.
template <typename Value, monitor_kind Kind>
maker<Value> find_maker(std::size_t states, std::size_t actions) {
  static constexpr auto small = small_makers<Value, Kind>(std::make_index_sequence<small_states * small_actions>{});
  static constexpr auto four =
      four_action_makers<Value, Kind>(std::make_index_sequence<std::size(four_action_states)>{});
  if (states >= 1 && states <= small_states && actions >= 1 && actions <= small_actions) {
    return small[(states - 1) * small_actions + (actions - 1)];
  }
  if (actions == 4) {
    for (std::size_t i = 0; i < four.size(); ++i) {
      if (four_action_states[i] == states) return four[i];
    }
  }
  if (states == 64 && actions == 8) return &make_one<Value, Kind, 64, 8>;
  if (states == 256 && actions == 16) return &make_one<Value, Kind, 256, 16>;
  return nullptr;
}

/// find_maker for one kind, compiled in that kind's translation unit (shaped_monitor_<kind>.cpp).
template <typename Value, monitor_kind Kind>
maker<Value> find_kind_maker(std::size_t states, std::size_t actions);

#define BDD_SIM_SHAPED_MONITOR_KIND(KIND)                                               \
  template <>                                                                           \
  maker<double> find_kind_maker<double, KIND>(std::size_t s, std::size_t a) {           \
    return find_maker<double, KIND>(s, a);                                              \
  }                                                                                     \
  template <>                                                                           \
  maker<float> find_kind_maker<float, KIND>(std::size_t s, std::size_t a) {             \
    return find_maker<float, KIND>(s, a);                                               \
  }                                                                                     \
  template <>                                                                           \
  maker<bdd::q16_16> find_kind_maker<bdd::q16_16, KIND>(std::size_t s, std::size_t a) { \
    return find_maker<bdd::q16_16, KIND>(s, a);                                         \
  }

}  // namespace bdd::sim::shaped_detail

#endif
