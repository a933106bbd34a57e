/* SPDX-License-Identifier: MIT */
/* bdd/layout.h -- the two macros that choose how a detector lays out its state, and their defaults,
 * one definition for C (bdd.h sizes the C++ object by them) and C++ (config.hpp names the layout's
 * inline namespace after them). Both settings of each give the same results; only the cost and the
 * object's bytes move. Set one on the compiler's command line, the same for every translation unit
 * of a program (units built with different settings fail to link: config.hpp). */
#ifndef BDD_LAYOUT_H
#define BDD_LAYOUT_H

/* Whether paper mode's update() skips a cell's cap test while t_c is below the cap
 * (detail/sample_clock.hpp): while t_c < max_visits no cell can be full, so below
 * min(latch_from, max_visits) one sign test of t_c does the cap and the latch, and a sample is its
 * sum, its count and t_c. Default 1, except on ARMv6-M: there the second, full path that it needs
 * from the trigger on costs more than it saves once the latch is armed (on the Cortex-M0+ it
 * shortens the accumulation path but lengthens the armed latch's and grows update()'s code;
 * docs/cost.md has the counts of the setting in use). The library suite runs under each. Paper
 * mode's object holds 8 bytes more with it (the trigger). */
#ifndef BDD_FOLD_CAP_INTO_T_C
#if defined(__ARM_ARCH_6M__)
#define BDD_FOLD_CAP_INTO_T_C 0
#else
#define BDD_FOLD_CAP_INTO_T_C 1
#endif
#endif

/* How a fixed-point cell stores its deviation sum D (numeric.hpp): as the sum of the returns
 * R = sum(r + gamma*V-hat), D = T*Q-hat - R formed on reading (1, fewer instructions per sample),
 * or as D itself (0). Both are exact and give bit-identical results; only the cost moves. Forming D
 * needs a 32x32->64-bit multiply, which ARMv6-M (Cortex-M0/M0+/M1) lacks -- there it is a libgcc
 * call, and the latch, which forms D after every sample, gets slower than the sum it saves -- so
 * the default is 0 on ARMv6-M and 1 elsewhere. */
#ifndef BDD_FIXED_SUMS_RETURNS
#if defined(__ARM_ARCH_6M__)
#define BDD_FIXED_SUMS_RETURNS 0
#else
#define BDD_FIXED_SUMS_RETURNS 1
#endif
#endif

#if ((BDD_FOLD_CAP_INTO_T_C != 0) && (BDD_FOLD_CAP_INTO_T_C != 1)) || \
    ((BDD_FIXED_SUMS_RETURNS != 0) && (BDD_FIXED_SUMS_RETURNS != 1))
#error "bdd: BDD_FOLD_CAP_INTO_T_C and BDD_FIXED_SUMS_RETURNS are 0 or 1"
#endif

#endif /* BDD_LAYOUT_H */
