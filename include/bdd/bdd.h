/* SPDX-License-Identifier: MIT */
/* bdd/bdd.h -- the C interface (C99, freestanding: <stdbool.h>, <stddef.h>, <stdint.h> only).
 *
 * A C program chooses each detector's shape, arithmetic and mode at compile time, as the C++ API
 * does, and owns its storage: no heap. Two macros make a detector type NAME:
 *
 *   in a header the C code includes (C or C++):
 *       BDD_C_DECLARE(plant_monitor, 11, 3, int32_t)      reward type: int32_t (Q16.16 raw), float or double
 *   in one C++ source file of the firmware (it instantiates the C++ detector behind the functions):
 *       #include <bdd/c_api.hpp>
 *       #include "plant_monitor.h"
 *       BDD_C_DEFINE(plant_monitor, 11, 3, bdd::q16_16, bdd::paper_threshold)   or bdd::sequential_threshold
 *
 * and then, in C:
 *       static plant_monitor monitor;                     zero bytes: an unconfigured detector, in .bss
 *       plant_monitor_configure(&monitor, &q_hat[0][0], 0.4, 0.2, 5000, NULL);
 *       if (plant_monitor_update(&monitor, x, u, reward_raw, x_next) != BDD_OK) { ... refused ... }
 *       if (plant_monitor_breached(&monitor)) { ... fail safe ... }
 *
 * Storage must start as zero bytes (static storage, or `= {0}`) or be passed to NAME_init first;
 * zero bytes are an unconfigured detector. Functions of NAME (every pointer must be valid; q_hat and
 * the raw tables are row-major):
 *   void       NAME_init(NAME*);              an unconfigured detector, as zero bytes are
 *   bdd_status NAME_configure(NAME*, const double* q_hat, double gamma, double epsilon_bar,
 *                             uint64_t min_samples, const bdd_sequential_options* options);
 *              options: NULL for the defaults (alpha 0.05, sigma 1, rho 64); ignored in paper mode
 *   bdd_status NAME_configure_raw(NAME*, const int32_t* q_hat_raw, const int32_t* discounted_raw,
 *                                 int32_t bound_raw, uint64_t min_samples, const bdd_sequential_options*);
 *              Q16.16 only (the tables bdd-sim train exports), no double arithmetic in paper mode;
 *              other arithmetic: BDD_NOT_CONFIGURED
 *   bdd_status NAME_update(NAME*, size_t x, size_t u, REWARD r, size_t x_next);
 *   bool       NAME_breached(const NAME*);
 *   bdd_alarm  NAME_alarm(const NAME*);
 *   bdd_verdict NAME_check(const NAME*);      values in double (check() is rare)
 *   void       NAME_reset(NAME*);
 *   uint64_t   NAME_samples(const NAME*);
 *   uint32_t   NAME_rejections(const NAME*, bdd_status reason);   any int: one that names no status counts 0
 *   size_t     NAME_snapshot_size(void);      bytes of a snapshot (at most BDD_C_SNAPSHOT_BYTES)
 *   bdd_snapshot_status NAME_save(const NAME*, uint8_t* buffer, size_t capacity);
 *   bdd_snapshot_status NAME_restore(NAME*, const uint8_t* data, size_t size);
 *              the detector's whole state to bytes and back (bdd/snapshot.hpp: the format, what a
 *              restore checks; configure first, as at every boot); a refusal changes nothing
 * Semantics, validation and numeric contract are the C++ detector's (README); the statuses are
 * bdd::status's, value for value. Concurrency as in C++: no call on one object is reentrant. */
#ifndef BDD_BDD_H
#define BDD_BDD_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum bdd_status {
  BDD_OK = 0,
  BDD_BAD_STATE,
  BDD_BAD_ACTION,
  BDD_BAD_NEXT_STATE,
  BDD_REWARD_NOT_FINITE,
  BDD_REWARD_OUT_OF_RANGE,
  BDD_COUNT_SATURATED,
  BDD_NOT_CONFIGURED,
  BDD_BAD_GAMMA,
  BDD_BAD_EPSILON_BAR,
  BDD_BAD_Q_TABLE,
  BDD_BAD_THRESHOLD_OPTIONS,
  BDD_BAD_MIN_SAMPLES,
  /* Not statuses: they give the type the range of int in C++ too, so that any integer a C caller
   * passes as a bdd_status (NAME_rejections) is a value of the type there, not undefined behaviour. */
  BDD_STATUS_RANGE_MIN_ = -0x7FFFFFFF - 1,
  BDD_STATUS_RANGE_MAX_ = 0x7FFFFFFF
} bdd_status;

/* bdd::snapshot_status, value for value. */
typedef enum bdd_snapshot_status {
  BDD_SNAPSHOT_OK = 0,
  BDD_SNAPSHOT_BUFFER_TOO_SMALL,
  BDD_SNAPSHOT_NOT_CONFIGURED,
  BDD_SNAPSHOT_NOT_A_SNAPSHOT,
  BDD_SNAPSHOT_OTHER_VERSION,
  BDD_SNAPSHOT_TRUNCATED,
  BDD_SNAPSHOT_BAD_CHECKSUM,
  BDD_SNAPSHOT_OTHER_KIND,
  BDD_SNAPSHOT_OTHER_SHAPE,
  BDD_SNAPSHOT_OTHER_VALUE_TYPE,
  BDD_SNAPSHOT_OTHER_MODE,
  BDD_SNAPSHOT_OTHER_CONFIGURATION,
  BDD_SNAPSHOT_BAD_CONTENTS
} bdd_snapshot_status;

typedef struct bdd_sequential_options {
  double alpha;       /* bound on P(any false alarm, ever), over all cells */
  double sigma;       /* sub-Gaussian scale of a cell's TD error about its mean */
  double rho_samples; /* the mixture's tuning: tightest near T = rho_samples */
} bdd_sequential_options;

typedef struct bdd_verdict {
  bool breach;
  double max_abs_mean; /* |D/T| of the reported cell (0 if none kept) */
  size_t x, u;         /* the reported cell; SIZE_MAX if none kept */
  int sign;
  size_t cells_kept;
  uint64_t samples;
  double bound;     /* xi */
  double threshold; /* the reported cell's threshold: xi, or xi + r(T) */
} bdd_verdict;

typedef struct bdd_alarm {
  bool raised; /* the other fields are meaningful only when raised */
  uint64_t sample;
  size_t x, u;
  int sign;
  double statistic, threshold;
} bdd_alarm;

#ifdef __cplusplus
#define BDD_C_LINKAGE extern "C"
#else
#define BDD_C_LINKAGE
#endif

/* Bytes of storage a detector of States x Actions cells takes, in any arithmetic and mode: an upper
 * bound (the C++ side checks at compile time that its object fits). */
#define BDD_C_BYTES(States, Actions) (24u * (size_t)(States) * (size_t)(Actions) + 8u * (size_t)(States) + 640u)

/* Bytes of a detector's snapshot, an upper bound in any arithmetic and mode (NAME_snapshot_size()
 * is exact): a header, 12 bytes a cell, t_c, the alarm and the refusal counts. */
#define BDD_C_SNAPSHOT_BYTES(States, Actions) (12u * (size_t)(States) * (size_t)(Actions) + 136u)

/* Declares the detector type NAME and its functions (see above). REWARD: int32_t (Q16.16 raw),
 * float or double, as the definition's arithmetic. */
#define BDD_C_DECLARE(NAME, States, Actions, REWARD)                                                              \
  typedef union NAME {                                                                                           \
    uint64_t align_u64;                                                                                          \
    double align_double;                                                                                         \
    unsigned char bytes[BDD_C_BYTES(States, Actions)];                                                          \
  } NAME;                                                                                                        \
  BDD_C_LINKAGE void NAME##_init(NAME* d);                                                                       \
  BDD_C_LINKAGE bdd_status NAME##_configure(NAME* d, const double* q_hat, double gamma, double epsilon_bar, uint64_t min_samples, \
                              const bdd_sequential_options* options);                                            \
  BDD_C_LINKAGE bdd_status NAME##_configure_raw(NAME* d, const int32_t* q_hat_raw, const int32_t* discounted_raw,              \
                                  int32_t bound_raw, uint64_t min_samples, const bdd_sequential_options* options); \
  BDD_C_LINKAGE bdd_status NAME##_update(NAME* d, size_t x, size_t u, REWARD r, size_t x_next);                                \
  BDD_C_LINKAGE bool NAME##_breached(const NAME* d);                                                                           \
  BDD_C_LINKAGE bdd_alarm NAME##_alarm(const NAME* d);                                                                         \
  BDD_C_LINKAGE bdd_verdict NAME##_check(const NAME* d);                                                                       \
  BDD_C_LINKAGE void NAME##_reset(NAME* d);                                                                                    \
  BDD_C_LINKAGE uint64_t NAME##_samples(const NAME* d);                                                                        \
  BDD_C_LINKAGE uint32_t NAME##_rejections(const NAME* d, bdd_status reason);                                                 \
  BDD_C_LINKAGE size_t NAME##_snapshot_size(void);                                                                             \
  BDD_C_LINKAGE bdd_snapshot_status NAME##_save(const NAME* d, uint8_t* buffer, size_t capacity);                              \
  BDD_C_LINKAGE bdd_snapshot_status NAME##_restore(NAME* d, const uint8_t* data, size_t size)

#ifdef __cplusplus
}
#endif

#endif /* BDD_BDD_H */
