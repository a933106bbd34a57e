/* SPDX-License-Identifier: MIT */
/* bdd/bdd.h -- the C interface (C99, freestanding: <stdbool.h>, <stddef.h>, <stdint.h> only).
 *
 * One family of functions for every shape, CMSIS-style: a detector is a buffer the caller owns,
 * of BDD_STORAGE_BYTES(arith, mode, states, actions) bytes, aligned to 8 (an array of uint64_t is),
 * and the functions of its arithmetic and mode:
 *
 *   static uint64_t storage[BDD_STORAGE_WORDS(BDD_Q16_16, BDD_PAPER, 11, 3)];
 *   bdd_detector* monitor = (bdd_detector*)storage;
 *   if (bdd_q16_paper_init(monitor, 11, 3, sizeof storage) != BDD_OK) { ... }
 *   bdd_q16_paper_configure_from_raw(monitor, &q_hat_raw[0][0], discounted_raw, bound_raw, 5000, NULL);
 *   if (bdd_q16_paper_update(monitor, x, u, reward_raw, x_next) != BDD_OK) { ... refused ... }
 *   if (bdd_q16_paper_breached(monitor)) { ... fail safe ... }
 *
 * Families: bdd_<arith>_<mode>_..., arith q16 (Q16.16, rewards as raw int32_t), f32 (float) or f64
 * (double); mode paper (Algorithm 1 with the latch), sequential (the anytime-valid test) or epoch
 * (two staggered sequential banks; `samples` is the window W). The C++ side of every function is
 * include/bdd/c_api.hpp: compile exactly one C++ file that includes it (examples/c/bdd_c.cpp).
 *
 * Storage: init checks the shape (1 to 2^24 cells), the buffer (not null, aligned to 8, at least
 * F_storage_bytes(states, actions) bytes: BDD_STORAGE_BYTES is that or more) and writes all of it.
 * A buffer init has not accepted -- never initialised, another family's, or copied to another
 * address -- is refused by every function: BDD_NOT_INITIALISED (snapshots: BDD_SNAPSHOT_NOT_CONFIGURED;
 * F_breached reads true: fail closed; F_samples 0). A handle's alignment is checked before any of it
 * is read, then its header (its first BDD_HANDLE_BYTES bytes) is compared with the family and the
 * whole address: a handle must point to at least BDD_HANDLE_BYTES readable bytes, which no function
 * can check without reading them. Functions of a family F (q_hat and the raw
 * tables row-major):
 *   size_t     F_storage_bytes(size_t states, size_t actions);   exact; 0 for a shape init refuses
 *   bdd_status F_init(bdd_detector*, size_t states, size_t actions, size_t bytes);   unconfigured
 *   bdd_status F_configure_from_double(bdd_detector*, const double* q_hat, double gamma,
 *                                      double epsilon_bar, uint64_t samples,
 *                                      const bdd_sequential_options* options);
 *              samples: min_samples (paper, sequential) or W (epoch); options: NULL for the
 *              defaults (alpha 0.05, sigma 1, rho 64), ignored in paper mode
 *   bdd_status F_configure_from_raw(bdd_detector*, const int32_t* q_hat_raw,
 *                                   const int32_t* discounted_raw, int32_t bound_raw,
 *                                   uint64_t samples, const bdd_sequential_options*);
 *              q16 only: the tables bdd-sim train exports, no double arithmetic in paper mode
 *   size_t     F_storage_bytes_borrowed(size_t states, size_t actions);   q16 only: exact
 *   bdd_status F_init_borrowed(bdd_detector*, size_t states, size_t actions, size_t bytes);
 *              q16 only: a buffer of the cells alone (BDD_Q16_BORROWED_STORAGE_BYTES); Q-hat and
 *              gamma * V-hat stay where the caller keeps them (e.g. const arrays in flash), lent by
 *              F_configure_from_raw and read in place: they must outlive the configuration unchanged.
 *              F_configure_from_double, which computes tables, refuses there (BDD_BAD_Q_TABLE).
 *   bdd_status F_configuration(const bdd_detector*);   BDD_OK once configured; before,
 *              BDD_NOT_CONFIGURED or why the last configure was refused (BDD_NOT_INITIALISED for a
 *              buffer init has not accepted)
 *   bdd_status F_update(bdd_detector*, size_t x, size_t u, REWARD r, size_t x_next);
 *   bool       F_breached(const bdd_detector*);
 *   bdd_status F_alarm(const bdd_detector*, bdd_alarm* out);       values in double
 *   bdd_status F_check(const bdd_detector*, bdd_verdict* out);     values in double
 *              (F_breached is true also for a detector not configured, or whose configuration was
 *              refused: fail closed; F_alarm and F_check then return BDD_NOT_CONFIGURED)
 *   bdd_status F_alarm_raw / F_check_raw(..., bdd_alarm_q16* / bdd_verdict_q16*)   q16 only: raw
 *              Q16.16 values, so that a Q16.16 monitor links no soft double
 *   bdd_status F_reset(bdd_detector*);                               keeps the configuration
 *   uint64_t   F_samples(const bdd_detector*);
 *   uint32_t   F_rejections(const bdd_detector*, int reason);        any int: one that names no
 *                                                                    bdd_status counts 0
 *   size_t     F_snapshot_size(const bdd_detector*);
 *   bdd_snapshot_status F_save(const bdd_detector*, uint8_t* buffer, size_t capacity);
 *   bdd_snapshot_status F_restore(bdd_detector*, const uint8_t* data, size_t size);
 *              the detector's whole state to bytes and back (bdd/snapshot.hpp: the format, what a
 *              restore checks; configure first, as at every boot); a refusal changes nothing
 * Semantics, validation and numeric contract are the C++ detector's (README); bdd_status is
 * bdd::status value for value, then the C interface's own. No call on one detector is reentrant. */
#ifndef BDD_BDD_H
#define BDD_BDD_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "bdd/layout.h"  /* BDD_FOLD_CAP_INTO_T_C: the object's bytes below, config.hpp's own */
#include "bdd/version.h" /* BDD_VERSION_MAJOR, _MINOR, _PATCH, _STRING: config.hpp's own */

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
  BDD_BAD_EPOCH_LENGTH, /* the epoch detector's window W is 0 or longer than max_visits / 2 */
  BDD_TOO_FEW_SAMPLES,  /* calibration: a cell of the clean run has too few samples */
  /* The C interface's own (init and the buffer): */
  BDD_BAD_SHAPE = 32,     /* no states or no actions, or more than 2^24 cells */
  BDD_NO_STORAGE,         /* a null buffer */
  BDD_MISALIGNED_STORAGE, /* not aligned to 8 */
  BDD_STORAGE_TOO_SMALL,  /* fewer bytes than F_storage_bytes(states, actions) */
  BDD_NOT_INITIALISED,    /* a buffer this family's init has not accepted at this address */
  /* Not statuses: they give the type the range of int in C++ too, so that any integer a C caller
   * passes where a bdd_status goes is a value of the type there, not undefined behaviour. */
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

/* The arithmetic and the mode, for the storage macros. */
enum bdd_arithmetic { BDD_Q16_16 = 1, BDD_F32 = 2, BDD_F64 = 3 };
enum bdd_mode { BDD_PAPER = 1, BDD_SEQUENTIAL = 2, BDD_EPOCH = 3 };

typedef struct bdd_sequential_options {
  double alpha;       /* bound on P(any false alarm, ever), over all cells */
  double sigma;       /* sub-Gaussian scale of a cell's TD error about its mean */
  double rho_samples; /* the mixture's tuning: tightest near T = rho_samples */
} bdd_sequential_options;

typedef struct bdd_verdict {
  bool breach;
  double statistic; /* |D/T| of the reported cell (0 if none kept), as in bdd_alarm */
  size_t x;         /* the reported cell; SIZE_MAX if none kept */
  size_t u;
  int sign;
  size_t cells_kept;
  uint64_t samples;
  double bound;     /* xi */
  double threshold; /* the reported cell's threshold: xi, or xi + r(T) */
} bdd_verdict;

typedef struct bdd_alarm {
  bool raised; /* the other fields are meaningful only when raised */
  uint64_t sample;
  uint64_t window; /* epoch mode: the window that crossed (0 otherwise) */
  unsigned bank;   /* epoch mode: its bank */
  size_t x;
  size_t u;
  int sign;
  double statistic;
  double threshold;
} bdd_alarm;

/* The same with Q16.16 values as raw int32_t (value * 65536). */
typedef struct bdd_verdict_q16 {
  bool breach;
  int32_t statistic;
  size_t x;
  size_t u;
  int sign;
  size_t cells_kept;
  uint64_t samples;
  int32_t bound;
  int32_t threshold;
} bdd_verdict_q16;

typedef struct bdd_alarm_q16 {
  bool raised;
  uint64_t sample;
  uint64_t window;
  unsigned bank;
  size_t x;
  size_t u;
  int sign;
  int32_t statistic;
  int32_t threshold;
} bdd_alarm_q16;

/* A detector: the caller's buffer, seen through this type (never complete: only pointers to it). */
typedef struct bdd_detector bdd_detector;
/* The least bytes a handle must point to: the header every function reads once the handle's
 * alignment has been checked. */
#define BDD_HANDLE_BYTES 16u

/* ---- storage --------------------------------------------------------------------------------------
 * What a detector's buffer holds: a 16-byte tag, the C++ object (at most BDD_OBJECT_BYTES_, which
 * c_api.hpp checks against sizeof on every target it is built for), then the tables as the C++
 * run-time detector lays them out (extents.hpp): per cell a sum (8 bytes) and a count (4), Q-hat (V
 * bytes a cell), gamma * V-hat (V a state), the warm-up bits (a 32-bit word per 32 cells), each
 * table at its alignment; the epoch detector adds two banks of sums and counts. V is 8 for f64, 4
 * otherwise. F_storage_bytes() is exact on every target. The macro equals it where the compiler's
 * predefined macros name a layout bdd knows (x86-64, and 32-bit Arm and RISC-V, as GCC and clang
 * predefine them; c_handle.hpp asserts the object's size there): elsewhere the object term is
 * x86-64's, a bound (at most 96 bytes over the need on a 32-bit core). */
#define BDD_ALIGN_UP_(n, a) ((((size_t)(n)) + (size_t)(a)-1u) / (size_t)(a) * (size_t)(a))
#define BDD_CELLS_(S, A) ((size_t)(S) * (size_t)(A))
#define BDD_VALUE_BYTES_(arith) ((arith) == BDD_F64 ? 8u : 4u)
#define BDD_SUM_ALIGN_(arith) ((arith) == BDD_F32 ? 4u : 8u)
/* The C++ object's bytes. Paper mode's holds 8 more where the cap is folded into t_c
 * (BDD_FOLD_CAP_INTO_T_C, bdd/layout.h). */
#define BDD_FOLD_CAP_BYTES_ ((BDD_FOLD_CAP_INTO_T_C) != 0 ? 8u : 0u)
#if defined(__arm__) || (defined(__riscv) && defined(__riscv_xlen) && (__riscv_xlen == 32))
/* 32-bit Arm (AAPCS) and RV32 (ilp32): 4-byte pointers and sizes, 8-byte int64_t and double. */
#define BDD_OBJECT_BYTES_EXACT_ 1
#define BDD_OBJECT_BYTES_(arith, mode)                                                   \
  ((mode) == BDD_PAPER        ? ((arith) == BDD_F64 ? 232u : 224u) + BDD_FOLD_CAP_BYTES_ \
   : (mode) == BDD_SEQUENTIAL ? ((arith) == BDD_F64 ? 536u : 400u)                       \
                              : ((arith) == BDD_F64 ? 2152u : 1728u))
#else
/* x86-64 (LP64): exact there; on a target bdd.h does not know, a bound. */
#if defined(__x86_64__)
#define BDD_OBJECT_BYTES_EXACT_ 1
#else
#define BDD_OBJECT_BYTES_EXACT_ 0
#endif
#define BDD_OBJECT_BYTES_(arith, mode)                                                   \
  ((mode) == BDD_PAPER        ? ((arith) == BDD_F64 ? 272u : 264u) + BDD_FOLD_CAP_BYTES_ \
   : (mode) == BDD_SEQUENTIAL ? ((arith) == BDD_F64 ? 576u : 440u)                       \
                              : ((arith) == BDD_F64 ? 2248u : 1824u))
#endif
/* The warm-up bits: a 32-bit word per 32 cells, the last table of either layout. */
#define BDD_WARM_UP_BITS_BYTES_(S, A) (4u * ((BDD_CELLS_(S, A) + 31u) / 32u))
/* In the buffer: the cells (12 bytes each), Q-hat and gamma * V-hat at V bytes an entry, the bits. */
#define BDD_TABLE_BYTES_(arith, S, A)                                             \
  (BDD_ALIGN_UP_(BDD_ALIGN_UP_(12u * BDD_CELLS_(S, A), BDD_VALUE_BYTES_(arith)) + \
                     BDD_VALUE_BYTES_(arith) * (BDD_CELLS_(S, A) + (size_t)(S)),  \
                 4u) +                                                            \
   BDD_WARM_UP_BITS_BYTES_(S, A))
#define BDD_BANK_BYTES_(arith, S, A, at) (BDD_ALIGN_UP_(at, BDD_SUM_ALIGN_(arith)) + 12u * BDD_CELLS_(S, A))
#define BDD_TABLES_BYTES_(arith, mode, S, A)                                                                       \
  ((mode) == BDD_EPOCH ? BDD_BANK_BYTES_(arith, S, A, BDD_BANK_BYTES_(arith, S, A, BDD_TABLE_BYTES_(arith, S, A))) \
                       : BDD_TABLE_BYTES_(arith, S, A))
/* Bytes of a detector's buffer (a compile-time constant: static storage can be sized with it). */
#define BDD_STORAGE_BYTES(arith, mode, S, A) \
  (16u + BDD_ALIGN_UP_(BDD_OBJECT_BYTES_(arith, mode), 8u) + BDD_TABLES_BYTES_(arith, mode, S, A))
/* Bytes of a Q16.16 detector's buffer when F_init_borrowed leaves its tables with the caller: the
 * tag, the object and the cells only (sums, counts and the warm-up bits; the epoch detector's two
 * more banks). */
#define BDD_BORROWED_TABLES_BYTES_(mode, S, A)                                                                       \
  ((mode) == BDD_EPOCH ? BDD_BANK_BYTES_(BDD_Q16_16, S, A, BDD_BANK_BYTES_(BDD_Q16_16, S, A, BDD_CELL_BYTES_(S, A))) \
                       : BDD_CELL_BYTES_(S, A))
/* Borrowed: the cells and the bits only. */
#define BDD_CELL_BYTES_(S, A) (BDD_ALIGN_UP_(12u * BDD_CELLS_(S, A), 4u) + BDD_WARM_UP_BITS_BYTES_(S, A))
#define BDD_Q16_BORROWED_STORAGE_BYTES(mode, S, A) \
  (16u + BDD_ALIGN_UP_(BDD_OBJECT_BYTES_(BDD_Q16_16, mode), 8u) + BDD_BORROWED_TABLES_BYTES_(mode, S, A))
#define BDD_Q16_BORROWED_STORAGE_WORDS(mode, S, A) ((BDD_Q16_BORROWED_STORAGE_BYTES(mode, S, A) + 7u) / 8u)
/* The same in uint64_t words (an array of them is aligned as the buffer needs). */
#define BDD_STORAGE_WORDS(arith, mode, S, A) ((BDD_STORAGE_BYTES(arith, mode, S, A) + 7u) / 8u)
/* Bytes of a detector's snapshot, an upper bound in any arithmetic and mode (F_snapshot_size() is
 * exact): a header, 12 bytes a cell, t_c, the alarm and the refusal counts; twice the cells and
 * more for the epoch detector. */
#define BDD_SNAPSHOT_SIZE(S, A) (24u * BDD_CELLS_(S, A) + 256u)

/* ---- the families ------------------------------------------------------------------------------- */
/* bdd_q16_paper */
size_t bdd_q16_paper_storage_bytes(size_t states, size_t actions);
bdd_status bdd_q16_paper_init(bdd_detector* d, size_t states, size_t actions, size_t bytes);
bdd_status bdd_q16_paper_configure_from_double(bdd_detector* d, const double* q_hat, double gamma, double epsilon_bar,
                                               uint64_t samples, const bdd_sequential_options* options);
bdd_status bdd_q16_paper_update(bdd_detector* d, size_t x, size_t u, int32_t r, size_t x_next);
bdd_status bdd_q16_paper_configuration(const bdd_detector* d);
bool bdd_q16_paper_breached(const bdd_detector* d);
bdd_status bdd_q16_paper_alarm(const bdd_detector* d, bdd_alarm* out);
bdd_status bdd_q16_paper_check(const bdd_detector* d, bdd_verdict* out);
uint64_t bdd_q16_paper_samples(const bdd_detector* d);
uint32_t bdd_q16_paper_rejections(const bdd_detector* d, int reason);
size_t bdd_q16_paper_snapshot_size(const bdd_detector* d);
bdd_snapshot_status bdd_q16_paper_save(const bdd_detector* d, uint8_t* buffer, size_t capacity);
bdd_snapshot_status bdd_q16_paper_restore(bdd_detector* d, const uint8_t* data, size_t size);
bdd_status bdd_q16_paper_reset(bdd_detector* d);
size_t bdd_q16_paper_storage_bytes_borrowed(size_t states, size_t actions);
bdd_status bdd_q16_paper_init_borrowed(bdd_detector* d, size_t states, size_t actions, size_t bytes);
bdd_status bdd_q16_paper_configure_from_raw(bdd_detector* d, const int32_t* q_hat_raw, const int32_t* discounted_raw,
                                            int32_t bound_raw, uint64_t samples, const bdd_sequential_options* options);
bdd_status bdd_q16_paper_alarm_raw(const bdd_detector* d, bdd_alarm_q16* out);
bdd_status bdd_q16_paper_check_raw(const bdd_detector* d, bdd_verdict_q16* out);

/* bdd_q16_sequential */
size_t bdd_q16_sequential_storage_bytes(size_t states, size_t actions);
bdd_status bdd_q16_sequential_init(bdd_detector* d, size_t states, size_t actions, size_t bytes);
bdd_status bdd_q16_sequential_configure_from_double(bdd_detector* d, const double* q_hat, double gamma,
                                                    double epsilon_bar, uint64_t samples,
                                                    const bdd_sequential_options* options);
bdd_status bdd_q16_sequential_update(bdd_detector* d, size_t x, size_t u, int32_t r, size_t x_next);
bdd_status bdd_q16_sequential_configuration(const bdd_detector* d);
bool bdd_q16_sequential_breached(const bdd_detector* d);
bdd_status bdd_q16_sequential_alarm(const bdd_detector* d, bdd_alarm* out);
bdd_status bdd_q16_sequential_check(const bdd_detector* d, bdd_verdict* out);
uint64_t bdd_q16_sequential_samples(const bdd_detector* d);
uint32_t bdd_q16_sequential_rejections(const bdd_detector* d, int reason);
size_t bdd_q16_sequential_snapshot_size(const bdd_detector* d);
bdd_snapshot_status bdd_q16_sequential_save(const bdd_detector* d, uint8_t* buffer, size_t capacity);
bdd_snapshot_status bdd_q16_sequential_restore(bdd_detector* d, const uint8_t* data, size_t size);
bdd_status bdd_q16_sequential_reset(bdd_detector* d);
size_t bdd_q16_sequential_storage_bytes_borrowed(size_t states, size_t actions);
bdd_status bdd_q16_sequential_init_borrowed(bdd_detector* d, size_t states, size_t actions, size_t bytes);
bdd_status bdd_q16_sequential_configure_from_raw(bdd_detector* d, const int32_t* q_hat_raw,
                                                 const int32_t* discounted_raw, int32_t bound_raw, uint64_t samples,
                                                 const bdd_sequential_options* options);
bdd_status bdd_q16_sequential_alarm_raw(const bdd_detector* d, bdd_alarm_q16* out);
bdd_status bdd_q16_sequential_check_raw(const bdd_detector* d, bdd_verdict_q16* out);

/* bdd_q16_epoch */
size_t bdd_q16_epoch_storage_bytes(size_t states, size_t actions);
bdd_status bdd_q16_epoch_init(bdd_detector* d, size_t states, size_t actions, size_t bytes);
bdd_status bdd_q16_epoch_configure_from_double(bdd_detector* d, const double* q_hat, double gamma, double epsilon_bar,
                                               uint64_t samples, const bdd_sequential_options* options);
bdd_status bdd_q16_epoch_update(bdd_detector* d, size_t x, size_t u, int32_t r, size_t x_next);
bdd_status bdd_q16_epoch_configuration(const bdd_detector* d);
bool bdd_q16_epoch_breached(const bdd_detector* d);
bdd_status bdd_q16_epoch_alarm(const bdd_detector* d, bdd_alarm* out);
bdd_status bdd_q16_epoch_check(const bdd_detector* d, bdd_verdict* out);
uint64_t bdd_q16_epoch_samples(const bdd_detector* d);
uint32_t bdd_q16_epoch_rejections(const bdd_detector* d, int reason);
size_t bdd_q16_epoch_snapshot_size(const bdd_detector* d);
bdd_snapshot_status bdd_q16_epoch_save(const bdd_detector* d, uint8_t* buffer, size_t capacity);
bdd_snapshot_status bdd_q16_epoch_restore(bdd_detector* d, const uint8_t* data, size_t size);
bdd_status bdd_q16_epoch_reset(bdd_detector* d);
size_t bdd_q16_epoch_storage_bytes_borrowed(size_t states, size_t actions);
bdd_status bdd_q16_epoch_init_borrowed(bdd_detector* d, size_t states, size_t actions, size_t bytes);
bdd_status bdd_q16_epoch_configure_from_raw(bdd_detector* d, const int32_t* q_hat_raw, const int32_t* discounted_raw,
                                            int32_t bound_raw, uint64_t samples, const bdd_sequential_options* options);
bdd_status bdd_q16_epoch_alarm_raw(const bdd_detector* d, bdd_alarm_q16* out);
bdd_status bdd_q16_epoch_check_raw(const bdd_detector* d, bdd_verdict_q16* out);

/* bdd_f32_paper */
size_t bdd_f32_paper_storage_bytes(size_t states, size_t actions);
bdd_status bdd_f32_paper_init(bdd_detector* d, size_t states, size_t actions, size_t bytes);
bdd_status bdd_f32_paper_configure_from_double(bdd_detector* d, const double* q_hat, double gamma, double epsilon_bar,
                                               uint64_t samples, const bdd_sequential_options* options);
bdd_status bdd_f32_paper_update(bdd_detector* d, size_t x, size_t u, float r, size_t x_next);
bdd_status bdd_f32_paper_configuration(const bdd_detector* d);
bool bdd_f32_paper_breached(const bdd_detector* d);
bdd_status bdd_f32_paper_alarm(const bdd_detector* d, bdd_alarm* out);
bdd_status bdd_f32_paper_check(const bdd_detector* d, bdd_verdict* out);
uint64_t bdd_f32_paper_samples(const bdd_detector* d);
uint32_t bdd_f32_paper_rejections(const bdd_detector* d, int reason);
size_t bdd_f32_paper_snapshot_size(const bdd_detector* d);
bdd_snapshot_status bdd_f32_paper_save(const bdd_detector* d, uint8_t* buffer, size_t capacity);
bdd_snapshot_status bdd_f32_paper_restore(bdd_detector* d, const uint8_t* data, size_t size);
bdd_status bdd_f32_paper_reset(bdd_detector* d);

/* bdd_f32_sequential */
size_t bdd_f32_sequential_storage_bytes(size_t states, size_t actions);
bdd_status bdd_f32_sequential_init(bdd_detector* d, size_t states, size_t actions, size_t bytes);
bdd_status bdd_f32_sequential_configure_from_double(bdd_detector* d, const double* q_hat, double gamma,
                                                    double epsilon_bar, uint64_t samples,
                                                    const bdd_sequential_options* options);
bdd_status bdd_f32_sequential_update(bdd_detector* d, size_t x, size_t u, float r, size_t x_next);
bdd_status bdd_f32_sequential_configuration(const bdd_detector* d);
bool bdd_f32_sequential_breached(const bdd_detector* d);
bdd_status bdd_f32_sequential_alarm(const bdd_detector* d, bdd_alarm* out);
bdd_status bdd_f32_sequential_check(const bdd_detector* d, bdd_verdict* out);
uint64_t bdd_f32_sequential_samples(const bdd_detector* d);
uint32_t bdd_f32_sequential_rejections(const bdd_detector* d, int reason);
size_t bdd_f32_sequential_snapshot_size(const bdd_detector* d);
bdd_snapshot_status bdd_f32_sequential_save(const bdd_detector* d, uint8_t* buffer, size_t capacity);
bdd_snapshot_status bdd_f32_sequential_restore(bdd_detector* d, const uint8_t* data, size_t size);
bdd_status bdd_f32_sequential_reset(bdd_detector* d);

/* bdd_f32_epoch */
size_t bdd_f32_epoch_storage_bytes(size_t states, size_t actions);
bdd_status bdd_f32_epoch_init(bdd_detector* d, size_t states, size_t actions, size_t bytes);
bdd_status bdd_f32_epoch_configure_from_double(bdd_detector* d, const double* q_hat, double gamma, double epsilon_bar,
                                               uint64_t samples, const bdd_sequential_options* options);
bdd_status bdd_f32_epoch_update(bdd_detector* d, size_t x, size_t u, float r, size_t x_next);
bdd_status bdd_f32_epoch_configuration(const bdd_detector* d);
bool bdd_f32_epoch_breached(const bdd_detector* d);
bdd_status bdd_f32_epoch_alarm(const bdd_detector* d, bdd_alarm* out);
bdd_status bdd_f32_epoch_check(const bdd_detector* d, bdd_verdict* out);
uint64_t bdd_f32_epoch_samples(const bdd_detector* d);
uint32_t bdd_f32_epoch_rejections(const bdd_detector* d, int reason);
size_t bdd_f32_epoch_snapshot_size(const bdd_detector* d);
bdd_snapshot_status bdd_f32_epoch_save(const bdd_detector* d, uint8_t* buffer, size_t capacity);
bdd_snapshot_status bdd_f32_epoch_restore(bdd_detector* d, const uint8_t* data, size_t size);
bdd_status bdd_f32_epoch_reset(bdd_detector* d);

/* bdd_f64_paper */
size_t bdd_f64_paper_storage_bytes(size_t states, size_t actions);
bdd_status bdd_f64_paper_init(bdd_detector* d, size_t states, size_t actions, size_t bytes);
bdd_status bdd_f64_paper_configure_from_double(bdd_detector* d, const double* q_hat, double gamma, double epsilon_bar,
                                               uint64_t samples, const bdd_sequential_options* options);
bdd_status bdd_f64_paper_update(bdd_detector* d, size_t x, size_t u, double r, size_t x_next);
bdd_status bdd_f64_paper_configuration(const bdd_detector* d);
bool bdd_f64_paper_breached(const bdd_detector* d);
bdd_status bdd_f64_paper_alarm(const bdd_detector* d, bdd_alarm* out);
bdd_status bdd_f64_paper_check(const bdd_detector* d, bdd_verdict* out);
uint64_t bdd_f64_paper_samples(const bdd_detector* d);
uint32_t bdd_f64_paper_rejections(const bdd_detector* d, int reason);
size_t bdd_f64_paper_snapshot_size(const bdd_detector* d);
bdd_snapshot_status bdd_f64_paper_save(const bdd_detector* d, uint8_t* buffer, size_t capacity);
bdd_snapshot_status bdd_f64_paper_restore(bdd_detector* d, const uint8_t* data, size_t size);
bdd_status bdd_f64_paper_reset(bdd_detector* d);

/* bdd_f64_sequential */
size_t bdd_f64_sequential_storage_bytes(size_t states, size_t actions);
bdd_status bdd_f64_sequential_init(bdd_detector* d, size_t states, size_t actions, size_t bytes);
bdd_status bdd_f64_sequential_configure_from_double(bdd_detector* d, const double* q_hat, double gamma,
                                                    double epsilon_bar, uint64_t samples,
                                                    const bdd_sequential_options* options);
bdd_status bdd_f64_sequential_update(bdd_detector* d, size_t x, size_t u, double r, size_t x_next);
bdd_status bdd_f64_sequential_configuration(const bdd_detector* d);
bool bdd_f64_sequential_breached(const bdd_detector* d);
bdd_status bdd_f64_sequential_alarm(const bdd_detector* d, bdd_alarm* out);
bdd_status bdd_f64_sequential_check(const bdd_detector* d, bdd_verdict* out);
uint64_t bdd_f64_sequential_samples(const bdd_detector* d);
uint32_t bdd_f64_sequential_rejections(const bdd_detector* d, int reason);
size_t bdd_f64_sequential_snapshot_size(const bdd_detector* d);
bdd_snapshot_status bdd_f64_sequential_save(const bdd_detector* d, uint8_t* buffer, size_t capacity);
bdd_snapshot_status bdd_f64_sequential_restore(bdd_detector* d, const uint8_t* data, size_t size);
bdd_status bdd_f64_sequential_reset(bdd_detector* d);

/* bdd_f64_epoch */
size_t bdd_f64_epoch_storage_bytes(size_t states, size_t actions);
bdd_status bdd_f64_epoch_init(bdd_detector* d, size_t states, size_t actions, size_t bytes);
bdd_status bdd_f64_epoch_configure_from_double(bdd_detector* d, const double* q_hat, double gamma, double epsilon_bar,
                                               uint64_t samples, const bdd_sequential_options* options);
bdd_status bdd_f64_epoch_update(bdd_detector* d, size_t x, size_t u, double r, size_t x_next);
bdd_status bdd_f64_epoch_configuration(const bdd_detector* d);
bool bdd_f64_epoch_breached(const bdd_detector* d);
bdd_status bdd_f64_epoch_alarm(const bdd_detector* d, bdd_alarm* out);
bdd_status bdd_f64_epoch_check(const bdd_detector* d, bdd_verdict* out);
uint64_t bdd_f64_epoch_samples(const bdd_detector* d);
uint32_t bdd_f64_epoch_rejections(const bdd_detector* d, int reason);
size_t bdd_f64_epoch_snapshot_size(const bdd_detector* d);
bdd_snapshot_status bdd_f64_epoch_save(const bdd_detector* d, uint8_t* buffer, size_t capacity);
bdd_snapshot_status bdd_f64_epoch_restore(bdd_detector* d, const uint8_t* data, size_t size);
bdd_status bdd_f64_epoch_reset(bdd_detector* d);

/* ---- the deviation detector (bdd/deviation_detector.hpp) -----------------------------------------
 * For a controller that forms its own TD error d and a cell for it (a DQN, tile-coded or linear
 * Q-learning, a model-free LQR): per cell the running mean of d, against the bound xi and, if
 * configured, a reference mean mu per cell (the statistic is then |D/T - mu|). Families
 * bdd_dev_<arith>_<mode>, arith q16 (deviations as raw int32_t Q16.16), f32 or f64, mode paper,
 * sequential or epoch (its `samples` is the window W, and it has no F_calibrate: calibrate with a
 * paper or sequential family's clean run). A handle is a bdd_deviation_detector: a tabular handle
 * passed here does not compile without a cast, and with one it is refused (BDD_NOT_INITIALISED).
 * Storage, handles, fail closed,
 * snapshots and the numeric contract as above; a cell index out of range is BDD_BAD_ACTION (C++
 * bdd::status::bad_cell, one value), a d that is NaN (q16: INT32_MIN) BDD_REWARD_NOT_FINITE, a d
 * outside Value's range (q16: +-INT32_MAX; float/double: |d| >= 2^64) BDD_REWARD_OUT_OF_RANGE.
 *   F_init(d, cells, bytes): as the tabular F_init, with the cell count for the shape
 *   F_configure_from_double(d, bound, min_samples, options): every mu 0 (the paper's case); bound
 *              in double, rounded once; options NULL for the defaults, ignored in paper mode
 *   F_configure_with_reference_from_double(d, reference, bound, ...): reference = cell_count()
 *              doubles (NULL, or one not finite or out of range: BDD_BAD_Q_TABLE, C++ bad_reference)
 *   q16 only: F_configure_from_raw(d, bound_raw, ...) and F_configure_with_reference_from_raw(d,
 *              reference_raw, bound_raw, ...) from raw Q16.16, with no double arithmetic in paper mode
 *   F_configuration(d): as the tabular one
 *   F_alarm / F_check: the cell and its mu, values in double (q16: F_alarm_raw / F_check_raw, raw)
 *   F_calibrate(clean, options, reference, bound): from a clean run (a detector of the family fed the
 *              unattacked stream), each cell's mean into reference[cell_count()] and the bound xi
 *              (bdd/calibration.hpp: P(some mean off by more than xi) <= alpha); options NULL for
 *              alpha 0.05, sigma 1, min_samples 2. BDD_TOO_FEW_SAMPLES if a cell has fewer samples,
 *              BDD_BAD_THRESHOLD_OPTIONS for bad options or a null output, BDD_BAD_EPSILON_BAR if xi
 *              does not fit; a refusal writes nothing. q16 also F_calibrate_raw (raw Q16.16 outputs).
 *   bdd_paper_bound(xi, cells, sigma, t_c, alpha): the bound for a paper-mode monitor testing at t_c
 *              with calibrated references (NaN for arguments out of range) */
typedef struct bdd_deviation_detector bdd_deviation_detector;

typedef struct bdd_calibration_options {
  double alpha;         /* P(some reference mean is off by more than the bound) */
  double sigma;         /* sub-Gaussian scale of a cell's clean d about its mean */
  uint32_t min_samples; /* a cell with fewer clean samples is refused (0 counts as 1) */
} bdd_calibration_options;

double bdd_paper_bound(double calibrated_bound, size_t cells, double sigma, uint64_t samples, double alpha);

typedef struct bdd_deviation_verdict {
  bool breach;
  double statistic; /* |D/T - mu| of the reported cell (0 if none kept) */
  size_t cell;      /* the reported cell; SIZE_MAX if none kept */
  int sign;         /* of D/T - mu */
  double reference; /* mu of that cell */
  size_t cells_kept;
  uint64_t samples;
  double bound;     /* xi */
  double threshold; /* the reported cell's threshold: xi, or xi + r(T) */
} bdd_deviation_verdict;

typedef struct bdd_deviation_alarm {
  bool raised; /* the other fields are meaningful only when raised */
  uint64_t sample;
  uint64_t window; /* epoch mode: the window that crossed (0 otherwise) */
  unsigned bank;   /* epoch mode: its bank */
  size_t cell;
  int sign;
  double statistic;
  double threshold;
  double reference;
} bdd_deviation_alarm;

typedef struct bdd_deviation_verdict_q16 {
  bool breach;
  int32_t statistic;
  size_t cell;
  int sign;
  int32_t reference;
  size_t cells_kept;
  uint64_t samples;
  int32_t bound;
  int32_t threshold;
} bdd_deviation_verdict_q16;

typedef struct bdd_deviation_alarm_q16 {
  bool raised;
  uint64_t sample;
  uint64_t window;
  unsigned bank;
  size_t cell;
  int sign;
  int32_t statistic;
  int32_t threshold;
  int32_t reference;
} bdd_deviation_alarm_q16;

/* A deviation detector's core is laid out as a tabular detector's of one state and `cells` actions
 * (the references in Q-hat's place): its buffer and snapshot are that shape's. */
#define BDD_DEVIATION_STORAGE_BYTES(arith, mode, cells) BDD_STORAGE_BYTES(arith, mode, 1u, cells)
#define BDD_DEVIATION_STORAGE_WORDS(arith, mode, cells) BDD_STORAGE_WORDS(arith, mode, 1u, cells)
#define BDD_DEVIATION_SNAPSHOT_SIZE(cells) BDD_SNAPSHOT_SIZE(1u, cells)

/* bdd_dev_q16_paper */
size_t bdd_dev_q16_paper_storage_bytes(size_t cells);
bdd_status bdd_dev_q16_paper_init(bdd_deviation_detector* d, size_t cells, size_t bytes);
bdd_status bdd_dev_q16_paper_configure_from_double(bdd_deviation_detector* d, double bound, uint64_t min_samples,
                                                   const bdd_sequential_options* options);
bdd_status bdd_dev_q16_paper_configure_with_reference_from_double(bdd_deviation_detector* d, const double* reference,
                                                                  double bound, uint64_t min_samples,
                                                                  const bdd_sequential_options* options);
bdd_status bdd_dev_q16_paper_configure_from_raw(bdd_deviation_detector* d, int32_t bound_raw, uint64_t min_samples,
                                                const bdd_sequential_options* options);
bdd_status bdd_dev_q16_paper_configure_with_reference_from_raw(bdd_deviation_detector* d, const int32_t* reference_raw,
                                                               int32_t bound_raw, uint64_t min_samples,
                                                               const bdd_sequential_options* options);
bdd_status bdd_dev_q16_paper_update(bdd_deviation_detector* d, size_t cell, int32_t deviation);
bdd_status bdd_dev_q16_paper_configuration(const bdd_deviation_detector* d);
bool bdd_dev_q16_paper_breached(const bdd_deviation_detector* d);
bdd_status bdd_dev_q16_paper_alarm(const bdd_deviation_detector* d, bdd_deviation_alarm* out);
bdd_status bdd_dev_q16_paper_check(const bdd_deviation_detector* d, bdd_deviation_verdict* out);
bdd_status bdd_dev_q16_paper_alarm_raw(const bdd_deviation_detector* d, bdd_deviation_alarm_q16* out);
bdd_status bdd_dev_q16_paper_check_raw(const bdd_deviation_detector* d, bdd_deviation_verdict_q16* out);
bdd_status bdd_dev_q16_paper_reset(bdd_deviation_detector* d);
uint64_t bdd_dev_q16_paper_samples(const bdd_deviation_detector* d);
uint32_t bdd_dev_q16_paper_rejections(const bdd_deviation_detector* d, int reason);
size_t bdd_dev_q16_paper_snapshot_size(const bdd_deviation_detector* d);
bdd_snapshot_status bdd_dev_q16_paper_save(const bdd_deviation_detector* d, uint8_t* buffer, size_t capacity);
bdd_snapshot_status bdd_dev_q16_paper_restore(bdd_deviation_detector* d, const uint8_t* data, size_t size);
bdd_status bdd_dev_q16_paper_calibrate(const bdd_deviation_detector* clean, const bdd_calibration_options* options,
                                       double* reference, double* bound);
bdd_status bdd_dev_q16_paper_calibrate_raw(const bdd_deviation_detector* clean, const bdd_calibration_options* options,
                                           int32_t* reference_raw, int32_t* bound_raw);
/* bdd_dev_q16_sequential */
size_t bdd_dev_q16_sequential_storage_bytes(size_t cells);
bdd_status bdd_dev_q16_sequential_init(bdd_deviation_detector* d, size_t cells, size_t bytes);
bdd_status bdd_dev_q16_sequential_configure_from_double(bdd_deviation_detector* d, double bound, uint64_t min_samples,
                                                        const bdd_sequential_options* options);
bdd_status bdd_dev_q16_sequential_configure_with_reference_from_double(bdd_deviation_detector* d,
                                                                       const double* reference, double bound,
                                                                       uint64_t min_samples,
                                                                       const bdd_sequential_options* options);
bdd_status bdd_dev_q16_sequential_configure_from_raw(bdd_deviation_detector* d, int32_t bound_raw, uint64_t min_samples,
                                                     const bdd_sequential_options* options);
bdd_status bdd_dev_q16_sequential_configure_with_reference_from_raw(bdd_deviation_detector* d,
                                                                    const int32_t* reference_raw, int32_t bound_raw,
                                                                    uint64_t min_samples,
                                                                    const bdd_sequential_options* options);
bdd_status bdd_dev_q16_sequential_update(bdd_deviation_detector* d, size_t cell, int32_t deviation);
bdd_status bdd_dev_q16_sequential_configuration(const bdd_deviation_detector* d);
bool bdd_dev_q16_sequential_breached(const bdd_deviation_detector* d);
bdd_status bdd_dev_q16_sequential_alarm(const bdd_deviation_detector* d, bdd_deviation_alarm* out);
bdd_status bdd_dev_q16_sequential_check(const bdd_deviation_detector* d, bdd_deviation_verdict* out);
bdd_status bdd_dev_q16_sequential_alarm_raw(const bdd_deviation_detector* d, bdd_deviation_alarm_q16* out);
bdd_status bdd_dev_q16_sequential_check_raw(const bdd_deviation_detector* d, bdd_deviation_verdict_q16* out);
bdd_status bdd_dev_q16_sequential_reset(bdd_deviation_detector* d);
uint64_t bdd_dev_q16_sequential_samples(const bdd_deviation_detector* d);
uint32_t bdd_dev_q16_sequential_rejections(const bdd_deviation_detector* d, int reason);
size_t bdd_dev_q16_sequential_snapshot_size(const bdd_deviation_detector* d);
bdd_snapshot_status bdd_dev_q16_sequential_save(const bdd_deviation_detector* d, uint8_t* buffer, size_t capacity);
bdd_snapshot_status bdd_dev_q16_sequential_restore(bdd_deviation_detector* d, const uint8_t* data, size_t size);
bdd_status bdd_dev_q16_sequential_calibrate(const bdd_deviation_detector* clean, const bdd_calibration_options* options,
                                            double* reference, double* bound);
bdd_status bdd_dev_q16_sequential_calibrate_raw(const bdd_deviation_detector* clean,
                                                const bdd_calibration_options* options, int32_t* reference_raw,
                                                int32_t* bound_raw);
/* bdd_dev_f32_paper */
size_t bdd_dev_f32_paper_storage_bytes(size_t cells);
bdd_status bdd_dev_f32_paper_init(bdd_deviation_detector* d, size_t cells, size_t bytes);
bdd_status bdd_dev_f32_paper_configure_from_double(bdd_deviation_detector* d, double bound, uint64_t min_samples,
                                                   const bdd_sequential_options* options);
bdd_status bdd_dev_f32_paper_configure_with_reference_from_double(bdd_deviation_detector* d, const double* reference,
                                                                  double bound, uint64_t min_samples,
                                                                  const bdd_sequential_options* options);
bdd_status bdd_dev_f32_paper_update(bdd_deviation_detector* d, size_t cell, float deviation);
bdd_status bdd_dev_f32_paper_configuration(const bdd_deviation_detector* d);
bool bdd_dev_f32_paper_breached(const bdd_deviation_detector* d);
bdd_status bdd_dev_f32_paper_alarm(const bdd_deviation_detector* d, bdd_deviation_alarm* out);
bdd_status bdd_dev_f32_paper_check(const bdd_deviation_detector* d, bdd_deviation_verdict* out);
bdd_status bdd_dev_f32_paper_reset(bdd_deviation_detector* d);
uint64_t bdd_dev_f32_paper_samples(const bdd_deviation_detector* d);
uint32_t bdd_dev_f32_paper_rejections(const bdd_deviation_detector* d, int reason);
size_t bdd_dev_f32_paper_snapshot_size(const bdd_deviation_detector* d);
bdd_snapshot_status bdd_dev_f32_paper_save(const bdd_deviation_detector* d, uint8_t* buffer, size_t capacity);
bdd_snapshot_status bdd_dev_f32_paper_restore(bdd_deviation_detector* d, const uint8_t* data, size_t size);
bdd_status bdd_dev_f32_paper_calibrate(const bdd_deviation_detector* clean, const bdd_calibration_options* options,
                                       double* reference, double* bound);
/* bdd_dev_f32_sequential */
size_t bdd_dev_f32_sequential_storage_bytes(size_t cells);
bdd_status bdd_dev_f32_sequential_init(bdd_deviation_detector* d, size_t cells, size_t bytes);
bdd_status bdd_dev_f32_sequential_configure_from_double(bdd_deviation_detector* d, double bound, uint64_t min_samples,
                                                        const bdd_sequential_options* options);
bdd_status bdd_dev_f32_sequential_configure_with_reference_from_double(bdd_deviation_detector* d,
                                                                       const double* reference, double bound,
                                                                       uint64_t min_samples,
                                                                       const bdd_sequential_options* options);
bdd_status bdd_dev_f32_sequential_update(bdd_deviation_detector* d, size_t cell, float deviation);
bdd_status bdd_dev_f32_sequential_configuration(const bdd_deviation_detector* d);
bool bdd_dev_f32_sequential_breached(const bdd_deviation_detector* d);
bdd_status bdd_dev_f32_sequential_alarm(const bdd_deviation_detector* d, bdd_deviation_alarm* out);
bdd_status bdd_dev_f32_sequential_check(const bdd_deviation_detector* d, bdd_deviation_verdict* out);
bdd_status bdd_dev_f32_sequential_reset(bdd_deviation_detector* d);
uint64_t bdd_dev_f32_sequential_samples(const bdd_deviation_detector* d);
uint32_t bdd_dev_f32_sequential_rejections(const bdd_deviation_detector* d, int reason);
size_t bdd_dev_f32_sequential_snapshot_size(const bdd_deviation_detector* d);
bdd_snapshot_status bdd_dev_f32_sequential_save(const bdd_deviation_detector* d, uint8_t* buffer, size_t capacity);
bdd_snapshot_status bdd_dev_f32_sequential_restore(bdd_deviation_detector* d, const uint8_t* data, size_t size);
bdd_status bdd_dev_f32_sequential_calibrate(const bdd_deviation_detector* clean, const bdd_calibration_options* options,
                                            double* reference, double* bound);
/* bdd_dev_f64_paper */
size_t bdd_dev_f64_paper_storage_bytes(size_t cells);
bdd_status bdd_dev_f64_paper_init(bdd_deviation_detector* d, size_t cells, size_t bytes);
bdd_status bdd_dev_f64_paper_configure_from_double(bdd_deviation_detector* d, double bound, uint64_t min_samples,
                                                   const bdd_sequential_options* options);
bdd_status bdd_dev_f64_paper_configure_with_reference_from_double(bdd_deviation_detector* d, const double* reference,
                                                                  double bound, uint64_t min_samples,
                                                                  const bdd_sequential_options* options);
bdd_status bdd_dev_f64_paper_update(bdd_deviation_detector* d, size_t cell, double deviation);
bdd_status bdd_dev_f64_paper_configuration(const bdd_deviation_detector* d);
bool bdd_dev_f64_paper_breached(const bdd_deviation_detector* d);
bdd_status bdd_dev_f64_paper_alarm(const bdd_deviation_detector* d, bdd_deviation_alarm* out);
bdd_status bdd_dev_f64_paper_check(const bdd_deviation_detector* d, bdd_deviation_verdict* out);
bdd_status bdd_dev_f64_paper_reset(bdd_deviation_detector* d);
uint64_t bdd_dev_f64_paper_samples(const bdd_deviation_detector* d);
uint32_t bdd_dev_f64_paper_rejections(const bdd_deviation_detector* d, int reason);
size_t bdd_dev_f64_paper_snapshot_size(const bdd_deviation_detector* d);
bdd_snapshot_status bdd_dev_f64_paper_save(const bdd_deviation_detector* d, uint8_t* buffer, size_t capacity);
bdd_snapshot_status bdd_dev_f64_paper_restore(bdd_deviation_detector* d, const uint8_t* data, size_t size);
bdd_status bdd_dev_f64_paper_calibrate(const bdd_deviation_detector* clean, const bdd_calibration_options* options,
                                       double* reference, double* bound);
/* bdd_dev_f64_sequential */
size_t bdd_dev_f64_sequential_storage_bytes(size_t cells);
bdd_status bdd_dev_f64_sequential_init(bdd_deviation_detector* d, size_t cells, size_t bytes);
bdd_status bdd_dev_f64_sequential_configure_from_double(bdd_deviation_detector* d, double bound, uint64_t min_samples,
                                                        const bdd_sequential_options* options);
bdd_status bdd_dev_f64_sequential_configure_with_reference_from_double(bdd_deviation_detector* d,
                                                                       const double* reference, double bound,
                                                                       uint64_t min_samples,
                                                                       const bdd_sequential_options* options);
bdd_status bdd_dev_f64_sequential_update(bdd_deviation_detector* d, size_t cell, double deviation);
bdd_status bdd_dev_f64_sequential_configuration(const bdd_deviation_detector* d);
bool bdd_dev_f64_sequential_breached(const bdd_deviation_detector* d);
bdd_status bdd_dev_f64_sequential_alarm(const bdd_deviation_detector* d, bdd_deviation_alarm* out);
bdd_status bdd_dev_f64_sequential_check(const bdd_deviation_detector* d, bdd_deviation_verdict* out);
bdd_status bdd_dev_f64_sequential_reset(bdd_deviation_detector* d);
uint64_t bdd_dev_f64_sequential_samples(const bdd_deviation_detector* d);
uint32_t bdd_dev_f64_sequential_rejections(const bdd_deviation_detector* d, int reason);
size_t bdd_dev_f64_sequential_snapshot_size(const bdd_deviation_detector* d);
bdd_snapshot_status bdd_dev_f64_sequential_save(const bdd_deviation_detector* d, uint8_t* buffer, size_t capacity);
bdd_snapshot_status bdd_dev_f64_sequential_restore(bdd_deviation_detector* d, const uint8_t* data, size_t size);
bdd_status bdd_dev_f64_sequential_calibrate(const bdd_deviation_detector* clean, const bdd_calibration_options* options,
                                            double* reference, double* bound);

/* bdd_dev_q16_epoch: samples is the window W */
size_t bdd_dev_q16_epoch_storage_bytes(size_t cells);
bdd_status bdd_dev_q16_epoch_init(bdd_deviation_detector* d, size_t cells, size_t bytes);
bdd_status bdd_dev_q16_epoch_configure_from_double(bdd_deviation_detector* d, double bound, uint64_t samples,
                                                   const bdd_sequential_options* options);
bdd_status bdd_dev_q16_epoch_configure_with_reference_from_double(bdd_deviation_detector* d, const double* reference,
                                                                  double bound, uint64_t samples,
                                                                  const bdd_sequential_options* options);
bdd_status bdd_dev_q16_epoch_configure_from_raw(bdd_deviation_detector* d, int32_t bound_raw, uint64_t samples,
                                                const bdd_sequential_options* options);
bdd_status bdd_dev_q16_epoch_configure_with_reference_from_raw(bdd_deviation_detector* d, const int32_t* reference_raw,
                                                               int32_t bound_raw, uint64_t samples,
                                                               const bdd_sequential_options* options);
bdd_status bdd_dev_q16_epoch_update(bdd_deviation_detector* d, size_t cell, int32_t deviation);
bdd_status bdd_dev_q16_epoch_configuration(const bdd_deviation_detector* d);
bool bdd_dev_q16_epoch_breached(const bdd_deviation_detector* d);
bdd_status bdd_dev_q16_epoch_alarm(const bdd_deviation_detector* d, bdd_deviation_alarm* out);
bdd_status bdd_dev_q16_epoch_check(const bdd_deviation_detector* d, bdd_deviation_verdict* out);
bdd_status bdd_dev_q16_epoch_alarm_raw(const bdd_deviation_detector* d, bdd_deviation_alarm_q16* out);
bdd_status bdd_dev_q16_epoch_check_raw(const bdd_deviation_detector* d, bdd_deviation_verdict_q16* out);
bdd_status bdd_dev_q16_epoch_reset(bdd_deviation_detector* d);
uint64_t bdd_dev_q16_epoch_samples(const bdd_deviation_detector* d);
uint32_t bdd_dev_q16_epoch_rejections(const bdd_deviation_detector* d, int reason);
size_t bdd_dev_q16_epoch_snapshot_size(const bdd_deviation_detector* d);
bdd_snapshot_status bdd_dev_q16_epoch_save(const bdd_deviation_detector* d, uint8_t* buffer, size_t capacity);
bdd_snapshot_status bdd_dev_q16_epoch_restore(bdd_deviation_detector* d, const uint8_t* data, size_t size);
/* bdd_dev_f32_epoch: samples is the window W */
size_t bdd_dev_f32_epoch_storage_bytes(size_t cells);
bdd_status bdd_dev_f32_epoch_init(bdd_deviation_detector* d, size_t cells, size_t bytes);
bdd_status bdd_dev_f32_epoch_configure_from_double(bdd_deviation_detector* d, double bound, uint64_t samples,
                                                   const bdd_sequential_options* options);
bdd_status bdd_dev_f32_epoch_configure_with_reference_from_double(bdd_deviation_detector* d, const double* reference,
                                                                  double bound, uint64_t samples,
                                                                  const bdd_sequential_options* options);
bdd_status bdd_dev_f32_epoch_update(bdd_deviation_detector* d, size_t cell, float deviation);
bdd_status bdd_dev_f32_epoch_configuration(const bdd_deviation_detector* d);
bool bdd_dev_f32_epoch_breached(const bdd_deviation_detector* d);
bdd_status bdd_dev_f32_epoch_alarm(const bdd_deviation_detector* d, bdd_deviation_alarm* out);
bdd_status bdd_dev_f32_epoch_check(const bdd_deviation_detector* d, bdd_deviation_verdict* out);
bdd_status bdd_dev_f32_epoch_reset(bdd_deviation_detector* d);
uint64_t bdd_dev_f32_epoch_samples(const bdd_deviation_detector* d);
uint32_t bdd_dev_f32_epoch_rejections(const bdd_deviation_detector* d, int reason);
size_t bdd_dev_f32_epoch_snapshot_size(const bdd_deviation_detector* d);
bdd_snapshot_status bdd_dev_f32_epoch_save(const bdd_deviation_detector* d, uint8_t* buffer, size_t capacity);
bdd_snapshot_status bdd_dev_f32_epoch_restore(bdd_deviation_detector* d, const uint8_t* data, size_t size);
/* bdd_dev_f64_epoch: samples is the window W */
size_t bdd_dev_f64_epoch_storage_bytes(size_t cells);
bdd_status bdd_dev_f64_epoch_init(bdd_deviation_detector* d, size_t cells, size_t bytes);
bdd_status bdd_dev_f64_epoch_configure_from_double(bdd_deviation_detector* d, double bound, uint64_t samples,
                                                   const bdd_sequential_options* options);
bdd_status bdd_dev_f64_epoch_configure_with_reference_from_double(bdd_deviation_detector* d, const double* reference,
                                                                  double bound, uint64_t samples,
                                                                  const bdd_sequential_options* options);
bdd_status bdd_dev_f64_epoch_update(bdd_deviation_detector* d, size_t cell, double deviation);
bdd_status bdd_dev_f64_epoch_configuration(const bdd_deviation_detector* d);
bool bdd_dev_f64_epoch_breached(const bdd_deviation_detector* d);
bdd_status bdd_dev_f64_epoch_alarm(const bdd_deviation_detector* d, bdd_deviation_alarm* out);
bdd_status bdd_dev_f64_epoch_check(const bdd_deviation_detector* d, bdd_deviation_verdict* out);
bdd_status bdd_dev_f64_epoch_reset(bdd_deviation_detector* d);
uint64_t bdd_dev_f64_epoch_samples(const bdd_deviation_detector* d);
uint32_t bdd_dev_f64_epoch_rejections(const bdd_deviation_detector* d, int reason);
size_t bdd_dev_f64_epoch_snapshot_size(const bdd_deviation_detector* d);
bdd_snapshot_status bdd_dev_f64_epoch_save(const bdd_deviation_detector* d, uint8_t* buffer, size_t capacity);
bdd_snapshot_status bdd_dev_f64_epoch_restore(bdd_deviation_detector* d, const uint8_t* data, size_t size);

#ifdef __cplusplus
}
#endif

#endif /* BDD_BDD_H */
