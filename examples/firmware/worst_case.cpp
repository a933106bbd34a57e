// SPDX-License-Identifier: MIT
// Firmware benchmark for the cost of every single update() call under QEMU: the counting plugin's
// entry= mode (toolchain/qemu/icount_plugin.cpp) records the instructions of each call, so the
// report shows the mean, the distribution and the worst call. Built per mode and shape:
//   WORST_MODE 0: paper mode -- the warm-up for the first half of the stream (its last cells
//                 samples the warm-up's end), then the latch armed, testing every sample;
//              1: sequential mode, the latch testing every sample;
//              2: the epoch detector, with W = samples / 8 (window restarts, and the next
//                 window's preparation, included);
//              3: paper mode as 0, through the C interface (bdd.h: bdd_q16_paper_update on a
//                 run-time shape in caller storage, the call a C program makes).
//   WORST_ALARM 0: no alarm: the bound is so large that none ends the latch's testing part way;
//               1: the alarm raised at the warm-up's end (paper mode: a tiny bound), its record then
//                  completed over the following calls;
//               2: the alarm raised by the latch armed: from three quarters of the stream on every
//                  reward is spoofed to -100, and a cell's mean crosses the bound (xi = 15, which no
//                  clean sample can exceed: |Q-hat - r - gamma V-hat| < 5 + 4 + 2.5).
//   WORST_STATES x WORST_ACTIONS: the table; Q16.16 throughout.
// A synthetic stream: uniform states and actions, rewards 0..4, Q-hat in [0, 5).
#include <bdd/bdd.h>

#include "monitor_mode.hpp"

extern "C" void bdd_semihost_write(const char* text);

namespace {
constexpr std::size_t states = WORST_STATES, actions = WORST_ACTIONS, cells = states * actions;
// At least 8 samples a cell, and 20,000 samples (where the window restarts of the epoch detector are
// a small share).
constexpr unsigned samples = 8 * cells > 20000 ? 8 * cells : 20000;
using value = bdd::q16_16;

double q_hat[states][actions];

// The monitor under measurement, behind one interface: configure(), update() on a raw Q16.16 reward
// (true: accepted) and breached(). update() calls through a volatile pointer, so that the measured
// function is the library's own, never inlined into the loop: the plugin counts from its entry. (A
// pointer outside the adapters: a volatile member-function pointer inside one is read with memcpy
// on the M0+, in the plugin's ranges between two calls.)
#if WORST_MODE == 3
// Paper mode through the C interface (bdd.h), on a run-time shape in caller storage.
bdd_status (*volatile update_fn)(bdd_detector*, std::size_t, std::size_t, std::int32_t,
                                 std::size_t) = &bdd_q16_paper_update;
struct c_monitor {
  std::uint64_t storage[BDD_STORAGE_WORDS(BDD_Q16_16, BDD_PAPER, states, actions)];
  bdd_detector* detector() { return reinterpret_cast<bdd_detector*>(storage); }
  bool configure(double epsilon_bar) {
    return bdd_q16_paper_init(detector(), states, actions, sizeof storage) == BDD_OK &&
           bdd_q16_paper_configure_from_double(detector(), &q_hat[0][0], 0.5, epsilon_bar, samples / 2, nullptr) ==
               BDD_OK;
  }
  bool update(std::size_t x, std::size_t u, std::int32_t raw, std::size_t x_next) {
    return update_fn(detector(), x, u, raw, x_next) == BDD_OK;
  }
  bool breached() { return bdd_q16_paper_breached(detector()); }
} monitor;
#else
using monitor_type = monitor_for_mode<WORST_MODE, states, actions, value>;
bdd::status (monitor_type::*volatile update_fn)(std::size_t, std::size_t, value, std::size_t) = &monitor_type::update;
struct cpp_monitor {
  monitor_type detector;
  bool configure(double epsilon_bar) {
#if WORST_MODE == 2
    return detector.configure_from_double(q_hat, 0.5, epsilon_bar, samples / 8, bdd::sequential_options{}) ==
           bdd::status::ok;
#elif WORST_MODE == 1
    return detector.configure_from_double(q_hat, 0.5, epsilon_bar, 0, bdd::sequential_options{}) == bdd::status::ok;
#else
    return detector.configure_from_double(q_hat, 0.5, epsilon_bar, samples / 2) == bdd::status::ok;
#endif
  }
  bool update(std::size_t x, std::size_t u, std::int32_t raw, std::size_t x_next) {
    return (detector.*update_fn)(x, u, value::from_raw(raw), x_next) == bdd::status::ok;
  }
  bool breached() const { return detector.breached(); }
} monitor;
#endif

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
  constexpr double epsilon_bar = WORST_ALARM == 0 ? 1000.0 : WORST_ALARM == 1 ? 0.01 : 10.0;
  if (!monitor.configure(epsilon_bar)) return 1;
  unsigned bad = 0;
  constexpr unsigned spoofed_from = WORST_ALARM == 2 ? samples / 4 * 3 : samples;
  for (unsigned k = 0; k < samples; ++k) {
    const std::size_t x = below(states), u = below(actions), x_next = below(states);
    const std::int32_t r = k < spoofed_from ? static_cast<std::int32_t>(below(5)) : -100;
    bad += monitor.update(x, u, r * 65536, x_next) ? 0u : 1u;
  }
  // The scenario is what it says: an alarm raised exactly when it should be.
  const bool alarmed = monitor.breached();
  const bool as_planned = WORST_ALARM == 0 ? !alarmed : alarmed;
  bdd_semihost_write(bad == 0 && as_planned ? "worst case done\n" : "worst case FAILED\n");
  return bad == 0 && as_planned ? 0 : 1;
}
