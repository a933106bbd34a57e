# SPDX-License-Identifier: MIT
# RV32IMAC (ilp32, no FPU), bare metal, with Debian's riscv64-unknown-elf-gcc. Usable by any project:
# the compilers, the binary tools and the core's flags, nothing about a board (the firmware example
# runs it on QEMU's virt machine with toolchain/riscv/).
#
# Debian 12 ships no libstdc++ for riscv64-unknown-elf, only the C compiler's own freestanding
# <stddef.h> and <stdint.h> (and picolibc). bdd needs just four C++ headers -- <cstddef>, <cstdint>,
# <limits>, <type_traits> -- which are target-independent templates over those, so this file takes
# them from the arm-none-eabi copy of libstdc++ (libstdc++-arm-none-eabi-dev; its ARMv6-M
# c++config.h: 32-bit, no FPU). A toolchain with its own RISC-V libstdc++ sets BDD_RISCV_CXX_HEADERS
# empty (or to its own).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR riscv32)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
set(CMAKE_C_COMPILER riscv64-unknown-elf-gcc)
set(CMAKE_CXX_COMPILER riscv64-unknown-elf-g++)
set(CMAKE_ASM_COMPILER riscv64-unknown-elf-gcc)
find_program(CMAKE_NM riscv64-unknown-elf-nm)
find_program(CMAKE_OBJDUMP riscv64-unknown-elf-objdump)
find_program(BDD_SIZE riscv64-unknown-elf-size)
find_program(BDD_READELF riscv64-unknown-elf-readelf)
set(BDD_CORE rv32imac)
set(BDD_CPU_FLAGS "-march=rv32imac -mabi=ilp32")

if(NOT DEFINED BDD_RISCV_CXX_HEADERS)
  file(GLOB arm_cxx_versions LIST_DIRECTORIES true /usr/lib/arm-none-eabi/include/c++/*)
  list(SORT arm_cxx_versions)
  list(POP_BACK arm_cxx_versions arm_cxx)
  if(arm_cxx AND EXISTS ${arm_cxx}/arm-none-eabi/thumb/v6-m/nofp/bits/c++config.h)
    set(BDD_RISCV_CXX_HEADERS "-isystem ${arm_cxx} -isystem ${arm_cxx}/arm-none-eabi/thumb/v6-m/nofp")
  else()
    set(BDD_RISCV_CXX_HEADERS "")
  endif()
endif()

# The C library's headers for code that is not -ffreestanding (<stdint.h> needs them): Debian's
# picolibc-riscv64-unknown-elf, through its specs file, which also links picolibc unless the project
# links with -nostdlib.
if(NOT DEFINED BDD_RISCV_C_LIBRARY_FLAGS)
  execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=picolibc.specs OUTPUT_VARIABLE specs
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(IS_ABSOLUTE "${specs}" AND EXISTS "${specs}")
    set(BDD_RISCV_C_LIBRARY_FLAGS "--specs=picolibc.specs")
  else()
    set(BDD_RISCV_C_LIBRARY_FLAGS "")
  endif()
endif()

# Linking C++: g++ adds -lstdc++, which this toolchain does not have ("cannot find -lstdc++"), so C++
# programs are linked by the C driver, which adds the C library and libgcc only. bdd needs nothing of
# libstdc++ at link time (no exceptions, RTTI, heap or iostreams); a project that does needs a
# toolchain that has it, and sets BDD_RISCV_LINK_CXX_WITH_C OFF.
option(BDD_RISCV_LINK_CXX_WITH_C "Link C++ programs with the C driver (the toolchain has no libstdc++)" ON)
if(BDD_RISCV_LINK_CXX_WITH_C)
  set(CMAKE_CXX_LINK_EXECUTABLE
      "${CMAKE_C_COMPILER} <FLAGS> <CMAKE_CXX_LINK_FLAGS> <LINK_FLAGS> <OBJECTS> -o <TARGET> <LINK_LIBRARIES>")
endif()

# A program for QEMU's virt machine, run as
#   qemu-system-riscv32 -M virt -nographic -bios none -semihosting-config enable=on,target=native -kernel FILE
# (-DBDD_RISCV_QEMU_VIRT=ON): picolibc over semihosting, so printf writes to QEMU's console and the
# status main returns (or exit's) becomes QEMU's own exit status (its crt0-semihost, which calls exit
# after main; the default crt0 spins after main, so QEMU never ends), and picolibc's linker script on
# virt's DRAM at 0x80000000: the first 4 MiB for code and constants, the next 4 MiB for data, bss,
# heap and the stack at its top -- toolchain/riscv/virt.ld's map. Off by default: a board's project
# brings its own startup and linker script.
option(BDD_RISCV_QEMU_VIRT "Link programs for QEMU's RV32 virt machine: picolibc semihosting, its crt0 and memory map" OFF)
set(BDD_RISCV_VIRT_LINK_FLAGS "")
if(BDD_RISCV_QEMU_VIRT)
  if(BDD_RISCV_C_LIBRARY_FLAGS STREQUAL "")
    message(FATAL_ERROR "BDD_RISCV_QEMU_VIRT needs picolibc (Debian: picolibc-riscv64-unknown-elf), which "
                        "${CMAKE_C_COMPILER} does not find")
  endif()
  set(BDD_RISCV_VIRT_LINK_FLAGS
      "--oslib=semihost --crt0=semihost -T picolibc.ld -Wl,--defsym=__flash=0x80000000 -Wl,--defsym=__flash_size=0x400000 -Wl,--defsym=__ram=0x80400000 -Wl,--defsym=__ram_size=0x400000")
endif()

set(CMAKE_C_FLAGS_INIT "${BDD_CPU_FLAGS} ${BDD_RISCV_C_LIBRARY_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT
    "${BDD_CPU_FLAGS} ${BDD_RISCV_C_LIBRARY_FLAGS} ${BDD_RISCV_CXX_HEADERS} -ffunction-sections -fdata-sections")
set(CMAKE_ASM_FLAGS_INIT "${BDD_CPU_FLAGS}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${BDD_CPU_FLAGS} -Wl,--gc-sections ${BDD_RISCV_VIRT_LINK_FLAGS}")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
