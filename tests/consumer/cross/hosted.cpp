// SPDX-License-Identifier: MIT
// A consumer's program linked the usual way: the toolchain's C library and its startup code
// (newlib-nano with --specs=nano.specs on Arm, picolibc on RISC-V), no startup or linker script of
// its own. An external function takes bdd::q16_16 by value, where GCC would note (-Wpsabi) that
// such parameter passing changed in GCC 7.1: the toolchain files silence that note.
#include <bdd/detector.hpp>

bdd::q16_16 shifted_reward(bdd::q16_16 r, bdd::q16_16 by);
bdd::q16_16 shifted_reward(bdd::q16_16 r, bdd::q16_16 by) { return r + by; }

int main() {
  static const double q_hat[3][2] = {{4.0, 5.0}, {6.0, 7.5}, {5.0, 4.5}};
  static bdd::detector<3, 2, bdd::q16_16> monitor;
  if (monitor.configure_from_double(q_hat, 0.4, 0.2, 30) != bdd::status::ok) return 2;
  for (int k = 0; k < 300 && !monitor.breached(); ++k) {
    const auto x = static_cast<std::size_t>(k % 3), next = static_cast<std::size_t>((k + 1) % 3);
    if (monitor.update(x, 1, shifted_reward(bdd::q16_16(2), bdd::q16_16(1)), next) != bdd::status::ok) return 3;
  }
  return monitor.breached() ? 0 : 1;
}
