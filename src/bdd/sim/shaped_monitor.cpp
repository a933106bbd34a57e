// SPDX-License-Identifier: MIT
#include "bdd/sim/shaped_monitor.hpp"

#include <bdd/fixed.hpp>

namespace bdd::sim {
namespace {

// One run-time-shaped detector (bdd::dynamic_detector or bdd::dynamic_epoch_detector) on storage
// this object owns: the library's own code for every shape, as firmware with a run-time shape runs it.
template <typename Value, typename Detector>
class runtime_monitor final : public shaped_monitor<Value> {
 public:
  // The shape is one shape_supported() accepts (make_shaped_monitor checks it), so init succeeds.
  runtime_monitor(std::size_t states, std::size_t actions)
      : storage_((Detector::storage_bytes(states, actions) + sizeof(std::uint64_t) - 1) / sizeof(std::uint64_t)) {
    static_assert(alignof(std::uint64_t) >= bdd::storage_alignment, "a vector of words is aligned for the tables");
    init_ = d_.init(states, actions, storage_.data(), storage_.size() * sizeof(std::uint64_t));
  }
  bool usable() const { return init_ == bdd::storage_status::ok; }
  // The epoch detector and sequential mode take the sequential options; paper mode (which prunes) does not.
  static constexpr bool takes_options = [] {
    if constexpr (is_epoch_detector<Detector>) {
      return true;
    } else {
      return !Detector::threshold_type::prunes;
    }
  }();
  std::size_t states() const override { return d_.state_count(); }
  std::size_t actions() const override { return d_.action_count(); }
  bdd::status configure(const double* q_hat, double gamma, double epsilon_bar, std::uint64_t samples,
                        const bdd::sequential_options& options) override {
    if constexpr (takes_options) {
      return d_.configure_from_double(q_hat, gamma, epsilon_bar, samples, options);
    } else {
      return d_.configure_from_double(q_hat, gamma, epsilon_bar, samples);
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
    std::vector<std::uint8_t> out(bdd::snapshot_size(d_));
    (void)bdd::save_snapshot(d_, out.data(), out.size());  // ok once configured; unconfigured: refused
    return out;
  }
  bdd::snapshot_status restore(const std::uint8_t* data, std::size_t size) override {
    return bdd::restore_snapshot(d_, data, size);
  }

 private:
  std::vector<std::uint64_t> storage_;
  Detector d_;
  bdd::storage_status init_;
};

template <typename Value, typename Detector>
std::unique_ptr<shaped_monitor<Value>> make(std::size_t states, std::size_t actions) {
  auto m = std::make_unique<runtime_monitor<Value, Detector>>(states, actions);
  if (!m->usable()) return nullptr;
  return m;
}

}  // namespace

bool shape_supported(std::size_t states, std::size_t actions) {
  return states >= 1 && states <= max_monitor_states && actions >= 1 && actions <= max_monitor_actions &&
         states * actions <= bdd::max_dynamic_cells;
}

template <typename Value>
std::unique_ptr<shaped_monitor<Value>> make_shaped_monitor(detection_mode mode, std::size_t states,
                                                           std::size_t actions) {
  if (!shape_supported(states, actions)) return nullptr;
  switch (mode) {
    case detection_mode::paper:
      return make<Value, bdd::dynamic_detector<Value, bdd::paper_threshold<Value>>>(states, actions);
    case detection_mode::sequential:
      return make<Value, bdd::dynamic_detector<Value, bdd::sequential_threshold<Value>>>(states, actions);
    case detection_mode::epoch:
      return make<Value, bdd::dynamic_epoch_detector<Value>>(states, actions);
  }
  return nullptr;
}
template std::unique_ptr<shaped_monitor<double>> make_shaped_monitor<double>(detection_mode, std::size_t, std::size_t);
template std::unique_ptr<shaped_monitor<float>> make_shaped_monitor<float>(detection_mode, std::size_t, std::size_t);
template std::unique_ptr<shaped_monitor<bdd::q16_16>> make_shaped_monitor<bdd::q16_16>(detection_mode, std::size_t,
                                                                                       std::size_t);

std::string supported_shapes() {
  return "1 to " + std::to_string(max_monitor_states) + " states, 1 to " + std::to_string(max_monitor_actions) +
         " actions, at most " + std::to_string(bdd::max_dynamic_cells) + " cells";
}

}  // namespace bdd::sim
