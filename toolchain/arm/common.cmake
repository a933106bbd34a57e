# SPDX-License-Identifier: MIT
# Shared part of the bare-metal Arm toolchain files (included by arm-cortex-*.cmake): the compilers,
# the binary tools and the core's flags, nothing about a board. A project brings its own startup code
# and linker script (the firmware example takes the emulated boards' from toolchain/arm/), and its
# own choice of C library: these files add no -nostdlib, -T or -specs (newlib-nano, for
# --specs=nano.specs: Debian's libnewlib-arm-none-eabi and libstdc++-arm-none-eabi-newlib, which
# toolchain/install-deps.sh cross installs).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
find_program(CMAKE_NM arm-none-eabi-nm)
find_program(CMAKE_OBJDUMP arm-none-eabi-objdump)
find_program(BDD_SIZE arm-none-eabi-size)
find_program(BDD_READELF arm-none-eabi-readelf)

set(CMAKE_C_FLAGS_INIT "${BDD_CPU_FLAGS} -ffunction-sections -fdata-sections")
# -Wno-psabi: GCC notes, for every function taking a class such as bdd::fixed<16, long> by value,
# that its parameter passing changed in GCC 7.1. That matters only when objects built by GCC older
# than 7.1 are linked with newer ones, which no build with this file does: noise, silenced.
set(CMAKE_CXX_FLAGS_INIT "${BDD_CPU_FLAGS} -ffunction-sections -fdata-sections -Wno-psabi")
set(CMAKE_ASM_FLAGS_INIT "${BDD_CPU_FLAGS}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${BDD_CPU_FLAGS} -Wl,--gc-sections")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
