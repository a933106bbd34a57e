# SPDX-License-Identifier: MIT
# bdd as a Zephyr module: add the repository to the west manifest (or ZEPHYR_EXTRA_MODULES), then
# CONFIG_BDD=y for the C++ headers and CONFIG_BDD_C_API=y for bdd.h's functions (zephyr/Kconfig).
name: bdd
build:
  cmake: zephyr
  kconfig: zephyr/Kconfig
samples:
  - examples/zephyr
