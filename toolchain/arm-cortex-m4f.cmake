# SPDX-License-Identifier: MIT
# Cortex-M4F, hard float (fpv4-sp-d16). Usable by any project; the firmware example runs it on
# QEMU's mps2-an386 board.
set(BDD_CORE cortex-m4f)
set(BDD_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16")
include(${CMAKE_CURRENT_LIST_DIR}/arm/common.cmake)
