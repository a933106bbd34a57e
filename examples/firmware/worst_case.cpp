// SPDX-License-Identifier: MIT
// Firmware benchmark for the cost of every single update() call under QEMU: the counting plugin's
// entry= mode (toolchain/qemu/icount_plugin.cpp) records the instructions of each call, so the
// report shows the mean, the distribution and the worst call. Built per mode and shape:
//   WORST_MODE 0: paper mode -- the warm-up for the first half of the stream (its last cells
//                 samples the warm-up's end), then the latch armed, testing every sample;
//              1: sequential mode, the latch testing every sample;
//              2: the epoch detector, with W = samples / 8 (window restarts, and the next
//                 window's preparation, included).
//   WORST_STATES x WORST_ACTIONS: the table; Q16.16 throughout.
// A synthetic stream: uniform states and actions, rewards 0..4, Q-hat in [0, 5); the bound is so
// large that no alarm ends the latch's testing part way.
#include <bdd/detector.hpp>
#include <bdd/epoch_detector.hpp>

extern "C" void bdd_semihost_write(const char* text);

namespace {
constexpr std::size_t states = WORST_STATES, actions = WORST_ACTIONS, cells = states * actions;
// At least 8 samples a cell, and 20,000 samples (where the window restarts of the epoch detector are
// a small share).
constexpr unsigned samples = 8 * cells > 20000 ? 8 * cells : 20000;
using value = bdd::q16_16;

#if WORST_MODE == 2
using monitor_type = bdd::epoch_detector<states, actions, value>;
#elif WORST_MODE == 1
using monitor_type = bdd::detector<states, actions, value, bdd::sequential_threshold<value> >;
#else
using monitor_type = bdd::detector<states, actions, value>;
#endif
monitor_type monitor;
bdd::status (monitor_type::*volatile update_fn)(std::size_t, std::size_t, value, std::size_t) = &monitor_type::update;

double q_hat[states][actions];
std::uint32_t lcg = 12345;
// A uniform number below n <= 2^16, with no division: on ARMv6-M a modulo is a libgcc call, which
// the plugin would count toward the update() in progress.
std::size_t below(std::uint32_t n) {
  lcg = lcg * 1664525u + 1013904223u;
  return ((lcg >> 16) * n) >> 16;
}
}  // namespace

int main() {
  for (std::size_t x = 0; x < states; ++x) {
    for (std::size_t u = 0; u < actions; ++u) q_hat[x][u] = static_cast<double>((x * 7 + u * 3) % 20) / 4.0;
  }
  bdd::status s;
#if WORST_MODE == 2
  s = monitor.configure_from_double(q_hat, 0.5, 1000.0, samples / 8, bdd::sequential_options{});
#elif WORST_MODE == 1
  s = monitor.configure_from_double(q_hat, 0.5, 1000.0, 0, bdd::sequential_options{});
#else
  s = monitor.configure_from_double(q_hat, 0.5, 1000.0, samples / 2);
#endif
  if (s != bdd::status::ok) return 1;
  unsigned bad = 0;
  for (unsigned k = 0; k < samples; ++k) {
    const std::size_t x = below(states), u = below(actions), x_next = below(states);
    const auto reward = value::from_raw(static_cast<std::int32_t>(below(5) << 16));
    bad += (monitor.*update_fn)(x, u, reward, x_next) != bdd::status::ok;
  }
  bdd_semihost_write(bad == 0 ? "worst case done\n" : "worst case FAILED\n");
  return bad == 0 ? 0 : 1;
}
