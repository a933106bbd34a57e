/* SPDX-License-Identifier: MIT */
/* The C example as a program: exit status 0 when every check of example.c holds, else the number of
 * the first that failed. Built for the host by the tests and for the Cortex-M boards by
 * examples/firmware (the board's startup calls main and exits with its status). */
#include "example.h"

int main(void) { return run_readme_example(); }
