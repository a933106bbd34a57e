/* SPDX-License-Identifier: MIT */
/* The deviation detector through the C interface (C99, no heap, no C library calls): a controller
 * that is not a Q-table forms its own TD error d and a cell for it (here four cells with clean
 * means mu), feeds (cell, d), and is attacked in one cell. Q16.16 paper mode with references from raw
 * values, a snapshot across a reset, bad input, another family's handle; then float sequential mode.
 * Runs on the host and under QEMU. */
#include "example.h"

#define CELLS 4u

static uint64_t monitor_storage[BDD_DEVIATION_STORAGE_WORDS(BDD_Q16_16, BDD_PAPER, CELLS)];
static uint64_t resumed_storage[BDD_DEVIATION_STORAGE_WORDS(BDD_Q16_16, BDD_PAPER, CELLS)];
static uint64_t sequential_storage[BDD_DEVIATION_STORAGE_WORDS(BDD_F32, BDD_SEQUENTIAL, CELLS)];
static uint64_t tabular_storage[BDD_STORAGE_WORDS(BDD_Q16_16, BDD_PAPER, 1, CELLS)];
static uint64_t clean_storage[BDD_DEVIATION_STORAGE_WORDS(BDD_Q16_16, BDD_PAPER, CELLS)];
static uint64_t epoch_storage[BDD_DEVIATION_STORAGE_WORDS(BDD_Q16_16, BDD_EPOCH, CELLS)];
static uint8_t saved[BDD_DEVIATION_SNAPSHOT_SIZE(CELLS)];

/* The clean means, in Q16.16 raw (value * 65536): 0.5, -0.25, 0, 1. */
static const int32_t reference_raw[CELLS] = {32768, -16384, 0, 65536};
static const double reference[CELLS] = {0.5, -0.25, 0.0, 1.0};
#define BOUND_RAW 13107  /* 0.2 */
#define EIGHTH_RAW 8192  /* 0.125 */
#define ATTACK_RAW 32768 /* 0.5 in cell 2, whose clean mean is 0 */

/* Sample k of the stream: cell k mod 4, its clean mean +- 1/8 in turn; from `attack_from` on, cell 2
 * reads 0.5. */
static int32_t deviation_raw(unsigned k, unsigned attack_from) {
  const unsigned cell = k % CELLS;
  if (cell == 2u && k >= attack_from) return ATTACK_RAW;
  return reference_raw[cell] + (((k / CELLS) % 2u) != 0u ? EIGHTH_RAW : -EIGHTH_RAW);
}

static int sequential_float(void);
static int calibrated(void);
static int epoch(void);

int run_deviation_example(void) {
  bdd_deviation_detector* monitor = (bdd_deviation_detector*)monitor_storage;
  bdd_deviation_detector* resumed = (bdd_deviation_detector*)resumed_storage;
  bdd_detector* tabular = (bdd_detector*)tabular_storage;
  bdd_deviation_alarm_q16 a;
  bdd_deviation_verdict_q16 v;
  unsigned k;
  /* before init: refused, breached (fail closed) */
  if (bdd_dev_q16_paper_update(monitor, 0, 0) != BDD_NOT_INITIALISED) return 101;
  if (!bdd_dev_q16_paper_breached(monitor)) return 102;
  if (bdd_dev_q16_paper_storage_bytes(CELLS) > sizeof monitor_storage) return 103;
  if (bdd_dev_q16_paper_storage_bytes(0) != 0) return 104;
  if (bdd_dev_q16_paper_init(monitor, 0, sizeof monitor_storage) != BDD_BAD_SHAPE) return 105;
  if (bdd_dev_q16_paper_init(monitor, CELLS, bdd_dev_q16_paper_storage_bytes(CELLS) - 1u) != BDD_STORAGE_TOO_SMALL) {
    return 106;
  }
  if (bdd_dev_q16_paper_init(monitor, CELLS, sizeof monitor_storage) != BDD_OK) return 107;
  /* initialised, not configured: still fail closed, no record to report */
  if (!bdd_dev_q16_paper_breached(monitor)) return 108;
  if (bdd_dev_q16_paper_alarm_raw(monitor, &a) != BDD_NOT_CONFIGURED) return 109;
  if (bdd_dev_q16_paper_update(monitor, 0, 0) != BDD_NOT_CONFIGURED) return 110;
  /* a tabular detector's buffer is not a deviation detector, nor the reverse */
  if (bdd_q16_paper_init(tabular, 1, CELLS, sizeof tabular_storage) != BDD_OK) return 111;
  if (bdd_dev_q16_paper_update((bdd_deviation_detector*)tabular, 0, 0) != BDD_NOT_INITIALISED) return 112;
  if (bdd_q16_paper_update((bdd_detector*)monitor, 0, 0, 0, 0) != BDD_NOT_INITIALISED) return 113;
  /* configure: references and bound in raw Q16.16, the latch from t_c = 16 */
  if (bdd_dev_q16_paper_configure_with_reference_from_raw(monitor, reference_raw, -1, 16, NULL) != BDD_BAD_EPSILON_BAR) {
    return 114;
  }
  if (bdd_dev_q16_paper_configure_with_reference_from_raw(monitor, NULL, BOUND_RAW, 16, NULL) != BDD_BAD_Q_TABLE) return 115;
  if (bdd_dev_q16_paper_configure_with_reference_from_raw(monitor, reference_raw, BOUND_RAW, 16, NULL) != BDD_OK) return 116;
  if (bdd_dev_q16_paper_breached(monitor)) return 117;
  /* bad input: refused, counted, nothing else changes */
  if (bdd_dev_q16_paper_update(monitor, CELLS, 0) != BDD_BAD_ACTION) return 118;
  if (bdd_dev_q16_paper_update(monitor, 0, INT32_MIN) != BDD_REWARD_NOT_FINITE) return 119;
  if (bdd_dev_q16_paper_update(monitor, 0, INT32_MAX) != BDD_REWARD_OUT_OF_RANGE) return 120;
  if (bdd_dev_q16_paper_samples(monitor) != 0u) return 121;
  if (bdd_dev_q16_paper_rejections(monitor, BDD_BAD_ACTION) != 1u) return 122;
  /* the clean stream: every cell at its reference mean, no alarm */
  for (k = 0; k < 64u; ++k) {
    if (bdd_dev_q16_paper_update(monitor, k % CELLS, deviation_raw(k, 64u)) != BDD_OK) return 123;
  }
  if (bdd_dev_q16_paper_breached(monitor)) return 124;
  if (bdd_dev_q16_paper_check_raw(monitor, &v) != BDD_OK || v.breach || v.cells_kept != CELLS) return 125;
  /* a snapshot of the clean state, restored into a second detector configured alike */
  if (bdd_dev_q16_paper_save(monitor, saved, sizeof saved) != BDD_SNAPSHOT_OK) return 126;
  if (bdd_dev_q16_paper_init(resumed, CELLS, sizeof resumed_storage) != BDD_OK) return 127;
  if (bdd_dev_q16_paper_configure_from_raw(resumed, BOUND_RAW, 16, NULL) != BDD_OK) return 128; /* no references */
  if (bdd_dev_q16_paper_restore(resumed, saved, sizeof saved) != BDD_SNAPSHOT_OTHER_CONFIGURATION) return 129;
  if (bdd_dev_q16_paper_configure_with_reference_from_raw(resumed, reference_raw, BOUND_RAW, 16, NULL) != BDD_OK) return 130;
  if (bdd_dev_q16_paper_restore(resumed, saved, sizeof saved) != BDD_SNAPSHOT_OK) return 131;
  /* the attack: cell 2 reads 0.5 where its clean mean is 0; both raise the alarm at the same sample */
  for (k = 64u; k < 200u; ++k) {
    if (bdd_dev_q16_paper_update(monitor, k % CELLS, deviation_raw(k, 64u)) != BDD_OK) return 132;
    if (bdd_dev_q16_paper_update(resumed, k % CELLS, deviation_raw(k, 64u)) != BDD_OK) return 133;
  }
  if (!bdd_dev_q16_paper_breached(monitor) || !bdd_dev_q16_paper_breached(resumed)) return 134;
  if (bdd_dev_q16_paper_alarm_raw(monitor, &a) != BDD_OK) return 135;
  if (!a.raised || a.sample != DEVIATION_ALARM_SAMPLE || a.cell != 2u || a.sign != 1) return 136;
  if (a.reference != 0 || a.threshold != BOUND_RAW || a.statistic <= BOUND_RAW) return 137;
  {
    bdd_deviation_alarm_q16 b;
    if (bdd_dev_q16_paper_alarm_raw(resumed, &b) != BDD_OK || b.sample != a.sample || b.cell != a.cell) return 138;
  }
  if (bdd_dev_q16_paper_check_raw(monitor, &v) != BDD_OK || !v.breach || v.cell != 2u) return 139;
  if (bdd_dev_q16_paper_reset(monitor) != BDD_OK || bdd_dev_q16_paper_breached(monitor)) return 140;
  if (bdd_dev_q16_paper_samples(monitor) != 0u || bdd_dev_q16_paper_rejections(monitor, BDD_BAD_ACTION) != 0u) {
    return 141;
  }
  return sequential_float();
}

/* The same stream in float, sequential mode (sigma = 1/8: the clean deviations' spread about mu). */
static int sequential_float(void) {
  bdd_deviation_detector* monitor = (bdd_deviation_detector*)sequential_storage;
  const bdd_sequential_options options = {0.05, 0.125, 64.0};
  bdd_deviation_alarm a;
  unsigned k;
  if (bdd_dev_f32_sequential_init(monitor, CELLS, sizeof sequential_storage) != BDD_OK) return 150;
  if (bdd_dev_f32_sequential_configure_with_reference_from_double(monitor, reference, 0.2, 0, &options) != BDD_OK) return 151;
  for (k = 0; k < 64u; ++k) {
    const float d = (float)deviation_raw(k, 64u) / 65536.0f;
    if (bdd_dev_f32_sequential_update(monitor, k % CELLS, d) != BDD_OK) return 152;
  }
  if (bdd_dev_f32_sequential_breached(monitor)) return 153;
  for (k = 64u; k < 400u && !bdd_dev_f32_sequential_breached(monitor); ++k) {
    const float d = (float)deviation_raw(k, 64u) / 65536.0f;
    if (bdd_dev_f32_sequential_update(monitor, k % CELLS, d) != BDD_OK) return 154;
  }
  if (bdd_dev_f32_sequential_alarm(monitor, &a) != BDD_OK) return 155;
  if (!a.raised || a.cell != 2u || a.sign != 1 || a.sample <= 64u || a.reference != 0.0) return 156;
  if (a.statistic < a.threshold || !(a.threshold > 0.2)) return 157;
  return calibrated();
}

/* Calibration: a clean run (the first 64 samples, each cell at its mean +- 1/8) gives the references
 * back exactly and a bound; a paper-mode monitor configured with them and bdd_paper_bound() for its
 * t_c stays quiet on the clean samples. */
static int calibrated(void) {
  bdd_deviation_detector* clean = (bdd_deviation_detector*)clean_storage;
  bdd_deviation_detector* monitor = (bdd_deviation_detector*)monitor_storage;
  const bdd_calibration_options options = {0.05, 0.125, 2u};
  int32_t mu[CELLS];
  int32_t xi = -1;
  unsigned k;
  if (bdd_dev_q16_paper_init(clean, CELLS, sizeof clean_storage) != BDD_OK) return 160;
  if (bdd_dev_q16_paper_calibrate_raw(clean, &options, mu, &xi) != BDD_NOT_CONFIGURED || xi != -1) return 161;
  if (bdd_dev_q16_paper_configure_from_raw(clean, BOUND_RAW, 0, NULL) != BDD_OK) return 162;
  for (k = 0; k < 6u; ++k) {
    if (bdd_dev_q16_paper_update(clean, k % CELLS, deviation_raw(k, 64u)) != BDD_OK) return 163;
  }
  /* cells 2 and 3 have one sample each: too few, and nothing written */
  if (bdd_dev_q16_paper_calibrate_raw(clean, &options, mu, &xi) != BDD_TOO_FEW_SAMPLES || xi != -1) return 164;
  for (k = 6u; k < 64u; ++k) {
    if (bdd_dev_q16_paper_update(clean, k % CELLS, deviation_raw(k, 64u)) != BDD_OK) return 165;
  }
  if (bdd_dev_q16_paper_calibrate_raw(clean, &options, NULL, &xi) != BDD_BAD_THRESHOLD_OPTIONS) return 166;
  if (bdd_dev_q16_paper_calibrate_raw(clean, &options, mu, &xi) != BDD_OK) return 167;
  for (k = 0; k < CELLS; ++k) {
    if (mu[k] != reference_raw[k]) return 168;
  }
  if (xi <= 0 || xi > 65536) return 169; /* sigma 1/8 over 16 samples a cell: about 0.1 */
  /* paper mode tests at t_c = 64: the bound adds the means' spread there to the references' error */
  {
    const double bound = bdd_paper_bound((double)xi / 65536.0, CELLS, 0.125, 64u, 0.05);
    const int32_t bound_raw = (int32_t)(bound * 65536.0) + 1; /* rounded up */
    if (!(bound > (double)xi / 65536.0) || bound > 1.0) return 170;
    if (bdd_dev_q16_paper_configure_with_reference_from_raw(monitor, mu, bound_raw, 64u, NULL) != BDD_OK) return 171;
  }
  for (k = 0; k < 64u; ++k) {
    if (bdd_dev_q16_paper_update(monitor, k % CELLS, deviation_raw(k, 64u)) != BDD_OK) return 172;
  }
  if (bdd_dev_q16_paper_breached(monitor)) return 173;
  return epoch();
}

/* The epoch mode: windows of W = 64 samples, the references from the raw table; the attack from
 * sample 512 on is seen by a window that opened after it. */
static int epoch(void) {
  bdd_deviation_detector* monitor = (bdd_deviation_detector*)epoch_storage;
  const bdd_sequential_options options = {0.05, 0.125, 64.0};
  bdd_deviation_alarm_q16 a;
  unsigned k;
  if (bdd_dev_q16_epoch_init(monitor, CELLS, sizeof epoch_storage) != BDD_OK) return 180;
  if (bdd_dev_q16_epoch_configure_with_reference_from_raw(monitor, reference_raw, BOUND_RAW, 0, &options) !=
      BDD_BAD_EPOCH_LENGTH) {
    return 181;
  }
  if (bdd_dev_q16_epoch_configure_with_reference_from_raw(monitor, reference_raw, BOUND_RAW, 64, &options) != BDD_OK) return 182;
  for (k = 0; k < 2048u && !bdd_dev_q16_epoch_breached(monitor); ++k) {
    if (bdd_dev_q16_epoch_update(monitor, k % CELLS, deviation_raw(k, 512u)) != BDD_OK) return 183;
  }
  if (bdd_dev_q16_epoch_alarm_raw(monitor, &a) != BDD_OK) return 184;
  if (!a.raised || a.cell != 2u || a.sample <= 512u || a.window < 2u || a.reference != 0) return 185;
  return 0;
}
