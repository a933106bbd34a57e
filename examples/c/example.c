/* SPDX-License-Identifier: MIT */
/* The README's example through the C interface (C99, no heap, no C library calls): the agent's
 * Q-hat, a spoofed reward that does not fit it, one update per transition, the latched alarm. Also a
 * sequential-mode detector in float, bad input, reset. Runs on the host and under QEMU. */
#include "monitors.h"

static readme_monitor monitor; /* zero bytes: unconfigured, in .bss */
static readme_monitor resumed;
static sequential_monitor sequential;
static uint8_t saved[BDD_C_SNAPSHOT_BYTES(3, 2)]; /* e.g. RAM that survives a reset */

static const double q_hat[3][2] = {{4.0, 5.0}, {6.0, 7.5}, {5.0, 4.5}};

int run_readme_example(void) {
  unsigned k;
  bdd_verdict v;
  bdd_alarm a;
  bdd_sequential_options options = {0.05, 1.0, 64.0};
  if (readme_monitor_update(&monitor, 0, 0, 0, 0) != BDD_NOT_CONFIGURED) return 1;
  if (readme_monitor_configure(&monitor, &q_hat[0][0], 1.5, 0.2, 30, NULL) != BDD_BAD_GAMMA) return 2;
  if (readme_monitor_configure(&monitor, &q_hat[0][0], 0.4, 0.2, 30, NULL) != BDD_OK) return 3;
  for (k = 0; k < 300; ++k) {
    const size_t x = k % 3, x_next = (k + 1) % 3;
    if (readme_monitor_update(&monitor, x, 1, 3 * 65536, x_next) != BDD_OK) return 4; /* reward 3.0 in Q16.16 */
    if (readme_monitor_breached(&monitor)) break;
  }
  a = readme_monitor_alarm(&monitor);
  if (!a.raised || a.sample != README_ALARM_SAMPLE || a.x != README_CELL_X || a.u != README_CELL_U) return 5;
  v = readme_monitor_check(&monitor);
  if (!v.breach || v.samples != README_ALARM_SAMPLE || v.x != README_CELL_X || v.u != README_CELL_U) return 6;
  if (!(v.bound > 0.2799 && v.bound < 0.2801)) return 7; /* (1 + 0.4) * 0.2 */
  /* bad input is refused, counted, and changes nothing */
  if (readme_monitor_update(&monitor, 3, 0, 0, 0) != BDD_BAD_STATE) return 8;
  if (readme_monitor_update(&monitor, 0, 0, INT32_MIN, 0) != BDD_REWARD_NOT_FINITE) return 9; /* the NaN marker */
  if (readme_monitor_rejections(&monitor, BDD_BAD_STATE) != 1 || readme_monitor_samples(&monitor) != 30) return 10;
  /* any integer is a safe reason: one that names no status counts nothing (not 257 - 256 = bad_state) */
  if (readme_monitor_rejections(&monitor, (bdd_status)999) != 0 ||
      readme_monitor_rejections(&monitor, (bdd_status)257) != 0 ||
      readme_monitor_rejections(&monitor, (bdd_status)-1) != 0) {
    return 26;
  }
  /* a snapshot carries the evidence, the alarm and the counts to a freshly configured detector */
  if (readme_monitor_snapshot_size() > sizeof saved) return 19;
  if (readme_monitor_save(&monitor, saved, sizeof saved) != BDD_SNAPSHOT_OK) return 20;
  if (readme_monitor_restore(&resumed, saved, sizeof saved) != BDD_SNAPSHOT_NOT_CONFIGURED) return 21;
  if (readme_monitor_configure(&resumed, &q_hat[0][0], 0.4, 0.2, 30, NULL) != BDD_OK) return 22;
  if (readme_monitor_restore(&resumed, saved, sizeof saved) != BDD_SNAPSHOT_OK) return 23;
  if (!readme_monitor_breached(&resumed) || readme_monitor_samples(&resumed) != README_ALARM_SAMPLE ||
      readme_monitor_rejections(&resumed, BDD_BAD_STATE) != 1) {
    return 24;
  }
  saved[40] ^= 1u; /* one bit of the evidence */
  if (readme_monitor_restore(&resumed, saved, sizeof saved) != BDD_SNAPSHOT_BAD_CHECKSUM) return 25;
  readme_monitor_reset(&monitor);
  if (readme_monitor_breached(&monitor) || readme_monitor_samples(&monitor) != 0) return 11;
  /* sequential mode, float rewards: a deviation of 4 on every sample alarms at once */
  sequential_monitor_init(&sequential);
  if (sequential_monitor_configure(&sequential, &q_hat[0][0], 0.4, 0.2, 0, &options) != BDD_OK) return 12;
  for (k = 0; k < 50 && !sequential_monitor_breached(&sequential); ++k) {
    if (sequential_monitor_update(&sequential, 0, 0, 0.0f, 0) != BDD_OK) return 13; /* d = 4 - 0 - 0.4*5 = 2 */
  }
  if (!sequential_monitor_breached(&sequential)) return 14;
  /* the same from the raw Q16.16 tables bdd-sim train exports: no double arithmetic */
  {
    int32_t q_raw[3][2], discounted_raw[3];
    size_t x, u;
    for (x = 0; x < 3; ++x) {
      const double v_hat = q_hat[x][0] > q_hat[x][1] ? q_hat[x][0] : q_hat[x][1];
      for (u = 0; u < 2; ++u) q_raw[x][u] = (int32_t)(q_hat[x][u] * 65536.0); /* exact here */
      discounted_raw[x] = (int32_t)(0.4 * v_hat * 65536.0 + 0.5);             /* rounded, > 0 */
    }
    if (readme_monitor_configure_raw(&monitor, &q_raw[0][0], discounted_raw, 18350, 30, NULL) != BDD_OK) return 15;
    for (k = 0; k < 300 && !readme_monitor_breached(&monitor); ++k) {
      if (readme_monitor_update(&monitor, k % 3, 1, 3 * 65536, (k + 1) % 3) != BDD_OK) return 16;
    }
    a = readme_monitor_alarm(&monitor);
    if (!a.raised || a.sample != README_ALARM_SAMPLE || a.x != README_CELL_X || a.u != README_CELL_U) return 17;
    if (sequential_monitor_configure_raw(&sequential, &q_raw[0][0], discounted_raw, 18350, 30, NULL) !=
        BDD_NOT_CONFIGURED) {
      return 18; /* float takes no raw tables */
    }
  }
  return 0;
}
