/* SPDX-License-Identifier: MIT */
/* The README's example through the C interface (C99, no heap, no C library calls): the agent's
 * Q-hat, a spoofed reward that does not fit it, one update per transition, the latched alarm. Also
 * buffers init refuses, a buffer never initialised, sequential mode in float, the epoch detector,
 * raw Q16.16 configuration and observers, bad input, snapshots, reset. Runs on the host and under
 * QEMU. */
#include "example.h"

/* Static storage, sized at compile time for the shape; zero bytes are not a detector (init is). */
static uint64_t storage[BDD_STORAGE_WORDS(BDD_Q16_16, BDD_PAPER, 3, 2)];
static uint64_t resumed_storage[BDD_STORAGE_WORDS(BDD_Q16_16, BDD_PAPER, 3, 2)];
static uint64_t sequential_storage[BDD_STORAGE_WORDS(BDD_F32, BDD_SEQUENTIAL, 3, 2)];
static uint64_t epoch_storage[BDD_STORAGE_WORDS(BDD_Q16_16, BDD_EPOCH, 3, 2)];
static uint8_t saved[BDD_SNAPSHOT_SIZE(3, 2)]; /* e.g. RAM that survives a reset */

static const double q_hat[3][2] = {{4.0, 5.0}, {6.0, 7.5}, {5.0, 4.5}};

static int raw_tables_and_epoch(int32_t q_raw[3][2], int32_t discounted_raw[3]);

int run_readme_example(void) {
  bdd_detector* monitor = (bdd_detector*)storage;
  bdd_detector* resumed = (bdd_detector*)resumed_storage;
  bdd_detector* sequential = (bdd_detector*)sequential_storage;
  unsigned k;
  bdd_verdict v;
  bdd_alarm a;
  bdd_sequential_options options = {0.05, 1.0, 64.0};
  /* before init every call is refused, and the latch reads as breached (fail closed) */
  if (bdd_q16_paper_update(monitor, 0, 0, 0, 0) != BDD_NOT_INITIALISED) return 1;
  if (!bdd_q16_paper_breached(monitor)) return 27;
  /* init checks the shape and the buffer before it writes */
  if (bdd_q16_paper_storage_bytes(3, 2) > sizeof storage) return 28;
  /* every core this runs on (x86-64, the Cortex-M4F and M0+, RV32) is one whose layout bdd.h knows:
   * there the macros are the exact need */
  if (BDD_STORAGE_BYTES(BDD_Q16_16, BDD_PAPER, 3, 2) != bdd_q16_paper_storage_bytes(3, 2)) return 46;
  if (BDD_STORAGE_BYTES(BDD_F32, BDD_SEQUENTIAL, 3, 2) != bdd_f32_sequential_storage_bytes(3, 2)) return 47;
  if (BDD_STORAGE_BYTES(BDD_Q16_16, BDD_EPOCH, 3, 2) != bdd_q16_epoch_storage_bytes(3, 2)) return 48;
  if (bdd_q16_paper_init(monitor, 0, 2, sizeof storage) != BDD_BAD_SHAPE) return 29;
  if (bdd_q16_paper_init(monitor, 3, 2, bdd_q16_paper_storage_bytes(3, 2) - 1) != BDD_STORAGE_TOO_SMALL) return 30;
  if (bdd_q16_paper_init((bdd_detector*)((unsigned char*)storage + 4), 3, 2, sizeof storage - 8) !=
      BDD_MISALIGNED_STORAGE) {
    return 31;
  }
  if (bdd_q16_paper_init(NULL, 3, 2, sizeof storage) != BDD_NO_STORAGE) return 32;
  if (bdd_q16_paper_init(monitor, 3, 2, sizeof storage) != BDD_OK) return 33;
  /* another family's functions do not take it */
  if (bdd_q16_sequential_update(monitor, 0, 0, 0, 0) != BDD_NOT_INITIALISED) return 34;
  if (bdd_q16_paper_update(monitor, 0, 0, 0, 0) != BDD_NOT_CONFIGURED) return 35;
  /* initialised but not configured: it watches nothing, so it reads as breached (fail closed), and
   * there is no alarm record or verdict to report */
  if (!bdd_q16_paper_breached(monitor)) return 43;
  if (bdd_q16_paper_alarm(monitor, &a) != BDD_NOT_CONFIGURED ||
      bdd_q16_paper_check(monitor, &v) != BDD_NOT_CONFIGURED) {
    return 44;
  }
  if (bdd_q16_paper_configure_from_double(monitor, &q_hat[0][0], 1.5, 0.2, 30, NULL) != BDD_BAD_GAMMA) return 2;
  if (!bdd_q16_paper_breached(monitor)) return 45; /* a refused configuration leaves it unconfigured */
  if (bdd_q16_paper_configuration(monitor) != BDD_BAD_GAMMA) return 49;           /* and says why */
  if (bdd_q16_paper_configure_from_double(monitor, &q_hat[0][0], 0.4, 0.2, 30, NULL) != BDD_OK) return 3;
  if (bdd_q16_paper_configuration(monitor) != BDD_OK) return 50;
  for (k = 0; k < 300; ++k) {
    const size_t x = k % 3, x_next = (k + 1) % 3;
    if (bdd_q16_paper_update(monitor, x, 1, 3 * 65536, x_next) != BDD_OK) return 4; /* reward 3.0 in Q16.16 */
    if (bdd_q16_paper_breached(monitor)) {
      break;
    }
  }
  if (bdd_q16_paper_alarm(monitor, &a) != BDD_OK) return 5;
  if (!a.raised || a.sample != README_ALARM_SAMPLE || a.x != README_CELL_X || a.u != README_CELL_U) return 5;
  if (bdd_q16_paper_check(monitor, &v) != BDD_OK) return 6;
  if (!v.breach || v.samples != README_ALARM_SAMPLE || v.x != README_CELL_X || v.u != README_CELL_U) return 6;
  if (!(v.bound > 0.2799 && v.bound < 0.2801)) return 7; /* (1 + 0.4) * 0.2 */
  /* bad input is refused, counted, and changes nothing */
  if (bdd_q16_paper_update(monitor, 3, 0, 0, 0) != BDD_BAD_STATE) return 8;
  if (bdd_q16_paper_update(monitor, 0, 0, INT32_MIN, 0) != BDD_REWARD_NOT_FINITE) return 9; /* the NaN marker */
  if (bdd_q16_paper_rejections(monitor, BDD_BAD_STATE) != 1 || bdd_q16_paper_samples(monitor) != 30) return 10;
  /* any integer is a safe reason: one that names no status counts nothing (not 257 - 256 = bad_state) */
  if (bdd_q16_paper_rejections(monitor, 999) != 0 || bdd_q16_paper_rejections(monitor, 257) != 0 ||
      bdd_q16_paper_rejections(monitor, -1) != 0) {
    return 26;
  }
  /* a snapshot carries the evidence, the alarm and the counts to a freshly configured detector */
  if (bdd_q16_paper_snapshot_size(monitor) > sizeof saved) return 19;
  if (bdd_q16_paper_save(monitor, saved, sizeof saved) != BDD_SNAPSHOT_OK) return 20;
  if (bdd_q16_paper_restore(resumed, saved, sizeof saved) != BDD_SNAPSHOT_NOT_CONFIGURED) return 21;
  if (bdd_q16_paper_init(resumed, 3, 2, sizeof resumed_storage) != BDD_OK) return 22;
  if (bdd_q16_paper_configure_from_double(resumed, &q_hat[0][0], 0.4, 0.2, 30, NULL) != BDD_OK) return 22;
  if (bdd_q16_paper_restore(resumed, saved, sizeof saved) != BDD_SNAPSHOT_OK) return 23;
  if (!bdd_q16_paper_breached(resumed) || bdd_q16_paper_samples(resumed) != README_ALARM_SAMPLE ||
      bdd_q16_paper_rejections(resumed, BDD_BAD_STATE) != 1) {
    return 24;
  }
  saved[40] ^= 1u; /* one bit of the evidence */
  if (bdd_q16_paper_restore(resumed, saved, sizeof saved) != BDD_SNAPSHOT_BAD_CHECKSUM) return 25;
  /* a copy of a detector's bytes elsewhere is not a detector */
  for (k = 0; k < sizeof storage / sizeof storage[0]; ++k) resumed_storage[k] = storage[k];
  if (bdd_q16_paper_update(resumed, 0, 0, 0, 0) != BDD_NOT_INITIALISED) return 36;
  if (bdd_q16_paper_reset(monitor) != BDD_OK) return 11;
  if (bdd_q16_paper_breached(monitor) || bdd_q16_paper_samples(monitor) != 0) return 11;
  /* sequential mode, float rewards: a deviation of 4 on every sample alarms at once */
  if (bdd_f32_sequential_init(sequential, 3, 2, sizeof sequential_storage) != BDD_OK) return 12;
  if (bdd_f32_sequential_configure_from_double(sequential, &q_hat[0][0], 0.4, 0.2, 0, &options) != BDD_OK) return 12;
  for (k = 0; k < 50 && !bdd_f32_sequential_breached(sequential); ++k) {
    if (bdd_f32_sequential_update(sequential, 0, 0, 0.0f, 0) != BDD_OK) return 13; /* d = 4 - 0 - 0.4*5 = 2 */
  }
  if (!bdd_f32_sequential_breached(sequential)) return 14;
  /* the same from the raw Q16.16 tables bdd-sim train exports: no double arithmetic */
  {
    int32_t q_raw[3][2];
    int32_t discounted_raw[3];
    size_t x;
    size_t u;
    for (x = 0; x < 3; ++x) {
      const double v_hat = q_hat[x][0] > q_hat[x][1] ? q_hat[x][0] : q_hat[x][1];
      const double discounted = 0.4 * v_hat * 65536.0 + 0.5; /* rounded below, > 0 */
      for (u = 0; u < 2; ++u) {
        const double scaled = q_hat[x][u] * 65536.0; /* exact here */
        q_raw[x][u] = (int32_t)scaled;
      }
      discounted_raw[x] = (int32_t)discounted;
    }
    return raw_tables_and_epoch(q_raw, discounted_raw);
  }
}

static int raw_tables_and_epoch(int32_t q_raw[3][2], int32_t discounted_raw[3]) {
  bdd_detector* monitor = (bdd_detector*)storage;
  bdd_detector* epoch = (bdd_detector*)epoch_storage;
  bdd_alarm_q16 a;
  bdd_verdict_q16 v;
  unsigned k;
  if (bdd_q16_paper_configure_from_raw(monitor, &q_raw[0][0], discounted_raw, 18350, 30, NULL) != BDD_OK) return 15;
  for (k = 0; k < 300 && !bdd_q16_paper_breached(monitor); ++k) {
    if (bdd_q16_paper_update(monitor, k % 3, 1, 3 * 65536, (k + 1) % 3) != BDD_OK) return 16;
  }
  if (bdd_q16_paper_alarm_raw(monitor, &a) != BDD_OK) return 17;
  if (!a.raised || a.sample != README_ALARM_SAMPLE || a.x != README_CELL_X || a.u != README_CELL_U) return 17;
  if (a.threshold != 18350 || a.statistic <= a.threshold) return 18; /* raw Q16.16: xi = 0.28 */
  if (bdd_q16_paper_check_raw(monitor, &v) != BDD_OK || !v.breach || v.bound != 18350) return 37;
  /* the epoch detector (window W = 100), from the same raw tables */
  if (bdd_q16_epoch_init(epoch, 3, 2, sizeof epoch_storage) != BDD_OK) return 38;
  if (bdd_q16_epoch_configure_from_raw(epoch, &q_raw[0][0], discounted_raw, 18350, 0, NULL) != BDD_BAD_EPOCH_LENGTH) {
    return 39; /* W = 0 */
  }
  if (bdd_q16_epoch_configure_from_raw(epoch, &q_raw[0][0], discounted_raw, 18350, 100, NULL) != BDD_OK) return 40;
  for (k = 0; k < 1000 && !bdd_q16_epoch_breached(epoch); ++k) {
    if (bdd_q16_epoch_update(epoch, k % 3, 1, 3 * 65536, (k + 1) % 3) != BDD_OK) return 41;
  }
  if (bdd_q16_epoch_alarm_raw(epoch, &a) != BDD_OK || !a.raised || a.window == 0) return 42;
  return 0;
}
