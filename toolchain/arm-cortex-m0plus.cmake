# Cortex-M0+, soft float, no hardware divide. QEMU has no M0+ model: the code runs on the Cortex-M0 of
# the micro:bit board (same ARMv6-M instruction set).
set(BDD_ARM_CPU_FLAGS "-mcpu=cortex-m0plus -mthumb -mfloat-abi=soft")
set(BDD_ARM_LINKER_SCRIPT "${CMAKE_CURRENT_LIST_DIR}/arm/microbit.ld")
set(BDD_ARM_QEMU_MACHINE "microbit")
set(BDD_ARM_FPU 0)
include(${CMAKE_CURRENT_LIST_DIR}/arm/common.cmake)
