/* SPDX-License-Identifier: MIT */
/* A C99 program on bdd::c: the 3x2 example's spoofed reward breaches; the version macros are bdd.h's. */
#include <bdd/bdd.h>
#include <stdio.h>

static uint64_t storage[BDD_STORAGE_WORDS(BDD_Q16_16, BDD_PAPER, 3, 2)];

int main(void) {
  static const double q_hat[6] = {4.0, 5.0, 6.0, 7.5, 5.0, 4.5};
  bdd_detector* d = (bdd_detector*)storage;
  int k;
  if (bdd_q16_paper_init(d, 3, 2, sizeof storage) != BDD_OK) return 2;
  if (bdd_q16_paper_configure_from_double(d, q_hat, 0.4, 0.2, 30, NULL) != BDD_OK) return 2;
  for (k = 0; k < 300; ++k) {
    if (bdd_q16_paper_update(d, (size_t)(k % 3), 1, 3 * 65536, (size_t)((k + 1) % 3)) != BDD_OK) return 2;
  }
  printf("bdd %s (%d.%d.%d) breach=%d\n", BDD_VERSION_STRING, BDD_VERSION_MAJOR, BDD_VERSION_MINOR, BDD_VERSION_PATCH,
         bdd_q16_paper_breached(d) ? 1 : 0);
#ifdef CONSUMER_EXIT_STATUS
  return CONSUMER_EXIT_STATUS; /* a test that an emulator hands the exit status on */
#else
  return bdd_q16_paper_breached(d) ? 0 : 1;
#endif
}
