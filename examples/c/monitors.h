/* SPDX-License-Identifier: MIT */
/* The C example's detector types: the README's 3x2 example in Q16.16, and in float sequential mode. */
#ifndef BDD_TESTS_C_API_MONITORS_H
#define BDD_TESTS_C_API_MONITORS_H

#include <bdd/bdd.h>

BDD_C_DECLARE(readme_monitor, 3, 2, int32_t);
BDD_C_DECLARE(sequential_monitor, 3, 2, float);

/* What the README example must find, whatever the API (the C++ test checks the C++ API against it). */
#define README_ALARM_SAMPLE 30u
#define README_CELL_X 1u
#define README_CELL_U 1u

int run_readme_example(void); /* 0 when the C API reaches the expected verdicts */

#endif
