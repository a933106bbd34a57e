# SPDX-License-Identifier: MIT
# Cortex-M0+, soft float, no hardware divide. Usable by any project; QEMU has no M0+ model, so the
# firmware example runs it on the Cortex-M0 of the micro:bit board (same ARMv6-M instruction set).
set(BDD_CORE cortex-m0plus)
set(BDD_CPU_FLAGS "-mcpu=cortex-m0plus -mthumb -mfloat-abi=soft")
include(${CMAKE_CURRENT_LIST_DIR}/arm/common.cmake)
