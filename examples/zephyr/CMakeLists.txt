# SPDX-License-Identifier: MIT
# A Zephyr application in C on bdd's C interface (the module's CONFIG_BDD_C_API):
#   west build -b <board> examples/zephyr -- -DZEPHYR_EXTRA_MODULES=<path to bdd>
cmake_minimum_required(VERSION 3.20.0)
find_package(Zephyr REQUIRED HINTS $ENV{ZEPHYR_BASE})
project(bdd_zephyr_monitor C)
target_sources(app PRIVATE src/main.c)
