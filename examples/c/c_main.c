/* SPDX-License-Identifier: MIT */
/* The C examples as a program: exit status 0 when every check of example.c and deviation_example.c
 * holds, else the number of the first that failed. Built for the host by the tests and for the Cortex-M boards by
 * examples/firmware (the board's startup calls main and exits with its status). */
#include "example.h"

int main(void) {
  const int readme = run_readme_example();
  return readme != 0 ? readme : run_deviation_example();
}
