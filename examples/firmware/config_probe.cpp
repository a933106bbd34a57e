// SPDX-License-Identifier: MIT
// A minimal Q16.16 monitor, configured from the exported raw tables (BDD_CONFIG_RAW=1) or from the
// double ones: the size report compares the two images' flash, and checks that the raw one links no
// soft-float routine (no double arithmetic at all). BDD_CONFIG_SNAPSHOT=1 adds a snapshot saved and
// restored: the report shows what save_snapshot and restore_snapshot cost in flash.
#include <bdd/detector.hpp>
#if BDD_CONFIG_SNAPSHOT
#include <bdd/snapshot.hpp>
#endif

#include "q_hat.hpp"

namespace {
bdd::detector<11, 3, bdd::q16_16> monitor;
#if BDD_CONFIG_SNAPSHOT
std::uint8_t retained[bdd::snapshot_size<decltype(monitor)>()];
#endif
}  // namespace

int main() {
#if BDD_CONFIG_RAW
  const bdd::status s = monitor.configure_from_raw(
      bdd_firmware_q::q_hat_q16_16, bdd_firmware_q::discounted_value_q16_16, bdd_firmware_q::bound_q16_16);
#else
  const bdd::status s =
      monitor.configure_from_double(bdd_firmware_q::q_hat, bdd_firmware_q::gamma, bdd_firmware_q::epsilon_bar);
#endif
  if (s != bdd::status::ok) return 1;
  for (unsigned k = 0; k < 100; ++k)
    (void)monitor.update(k % 11, k % 3, bdd::q16_16(static_cast<int>(k % 5)), (k + 1) % 11);
#if BDD_CONFIG_SNAPSHOT
  if (bdd::save_snapshot(monitor, retained, sizeof retained) != bdd::snapshot_status::ok) return 3;
  if (bdd::restore_snapshot(monitor, retained, sizeof retained) != bdd::snapshot_status::ok) return 4;
#endif
  return monitor.check().breach ? 2 : 0;
}
