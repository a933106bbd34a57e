// SPDX-License-Identifier: MIT
#include "bdd/sim/shaped_monitor.hpp"

#include "bdd/sim/shaped_monitor_table.hpp"

namespace bdd::sim {

template <typename Value>
std::unique_ptr<shaped_monitor<Value>> make_shaped_monitor(monitor_kind kind, std::size_t states, std::size_t actions) {
  using namespace shaped_detail;
  maker<Value> make = nullptr;
  switch (kind) {
    case monitor_kind::paper:
      make = find_kind_maker<Value, monitor_kind::paper>(states, actions);
      break;
    case monitor_kind::sequential:
      make = find_kind_maker<Value, monitor_kind::sequential>(states, actions);
      break;
    case monitor_kind::epoch:
      make = find_kind_maker<Value, monitor_kind::epoch>(states, actions);
      break;
  }
  return make ? make() : nullptr;
}
template std::unique_ptr<shaped_monitor<double>> make_shaped_monitor<double>(monitor_kind, std::size_t, std::size_t);
template std::unique_ptr<shaped_monitor<float>> make_shaped_monitor<float>(monitor_kind, std::size_t, std::size_t);
template std::unique_ptr<shaped_monitor<bdd::q16_16>> make_shaped_monitor<bdd::q16_16>(monitor_kind, std::size_t,
                                                                                       std::size_t);

bool shape_supported(std::size_t states, std::size_t actions) {
  return shaped_detail::find_kind_maker<double, monitor_kind::paper>(states, actions) != nullptr;
}

std::string supported_shapes() {
  std::string s = "States <= 16 with Actions <= 4; Sx4 for S in {";
  const char* sep = "";
  for (const std::size_t n : shaped_detail::four_action_states) {
    s += sep + std::to_string(n);
    sep = ", ";
  }
  return s + "}; 64x8; 256x16";
}

}  // namespace bdd::sim
