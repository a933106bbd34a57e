/* SPDX-License-Identifier: MIT */
/* The C example (example.c): what it must find, whatever the API (the C++ test checks the C++ API
 * against it). */
#ifndef BDD_EXAMPLES_C_EXAMPLE_H
#define BDD_EXAMPLES_C_EXAMPLE_H

#include <bdd/bdd.h>

#define README_ALARM_SAMPLE 30u
#define README_CELL_X 1u
#define README_CELL_U 1u

int run_readme_example(void); /* 0 when the C API reaches the expected verdicts, else the failed check */

/* deviation_example.c: the Q16.16 paper monitor's alarm (t_c), on cell 2 */
#define DEVIATION_ALARM_SAMPLE 107u
int run_deviation_example(void); /* 0, or the failed check (from 101) */

#endif
