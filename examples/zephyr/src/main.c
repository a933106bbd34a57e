/* SPDX-License-Identifier: MIT */
/* A Zephyr application's monitor in C: the 3x2 example, whose spoofed reward must breach. On Zephyr
   printk writes the console; built elsewhere (bdd's packaging test) printf stands in for it. */
#include <bdd/bdd.h>
#ifdef __ZEPHYR__
#include <zephyr/sys/printk.h>
#define BDD_SAMPLE_PRINT printk
#else
#include <stdio.h>
#define BDD_SAMPLE_PRINT printf
#endif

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
  BDD_SAMPLE_PRINT("bdd %s breach=%d\n", BDD_VERSION_STRING, bdd_q16_paper_breached(d) ? 1 : 0);
  return bdd_q16_paper_breached(d) ? 0 : 1;
}
