# Cortex-M4F, hard float (fpv4-sp-d16), run under QEMU's mps2-an386 board.
set(BDD_ARM_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16")
set(BDD_ARM_LINKER_SCRIPT "${CMAKE_CURRENT_LIST_DIR}/arm/mps2-an386.ld")
set(BDD_ARM_QEMU_MACHINE "mps2-an386")
set(BDD_ARM_FPU 1)
include(${CMAKE_CURRENT_LIST_DIR}/arm/common.cmake)
