# SPDX-License-Identifier: MIT
# The bare-metal firmware example, built with a toolchain file from toolchain/:
#   cmake -S examples/firmware -B build/fw-m4 --toolchain toolchain/arm-cortex-m4f.cmake
#   cmake --build build/fw-m4 && ctest --test-dir build/fw-m4
cmake_minimum_required(VERSION 3.21)
project(bdd_firmware LANGUAGES CXX C)
if(NOT CMAKE_CROSSCOMPILING)
  message(FATAL_ERROR "configure the firmware with a toolchain file from toolchain/")
endif()
if(NOT TARGET bdd::bdd)  # built on its own; from the repository's root bdd::bdd exists already
  add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../.. bdd)  # bdd::bdd, nothing else (a subproject)
endif()

# The emulated board of each core: QEMU's machine, its linker script and the startup code, all in
# toolchain/arm/ and toolchain/riscv/. The toolchain files know only the core; the board is this
# example's choice.
if(BDD_CORE STREQUAL "cortex-m4f" OR BDD_CORE STREQUAL "cortex-m0plus")
  set(board_dir ${CMAKE_CURRENT_SOURCE_DIR}/../../toolchain/arm)
  if(BDD_CORE STREQUAL "cortex-m4f")
    set(BDD_QEMU_MACHINE mps2-an386)
  else()
    set(BDD_QEMU_MACHINE microbit)
  endif()
  set(qemu qemu-system-arm -M ${BDD_QEMU_MACHINE})
  set(board_script ${board_dir}/${BDD_QEMU_MACHINE}.ld)
elseif(BDD_CORE STREQUAL "rv32imac")
  set(board_dir ${CMAKE_CURRENT_SOURCE_DIR}/../../toolchain/riscv)
  set(BDD_QEMU_MACHINE virt)
  set(qemu qemu-system-riscv32 -M virt -bios none)
  set(board_script ${board_dir}/virt.ld)
else()
  message(FATAL_ERROR "the firmware example runs on the cores of toolchain/arm-cortex-m4f.cmake, "
                      "toolchain/arm-cortex-m0plus.cmake and toolchain/riscv-rv32imac.cmake (BDD_CORE is '${BDD_CORE}')")
endif()
set(BDD_FIRMWARE_TARGET "${BDD_QEMU_MACHINE}" CACHE STRING "name of the target in reports")
# ctest runs the firmware in QEMU; semihosting carries its output and its exit status.
set(CMAKE_CROSSCOMPILING_EMULATOR ${qemu} -nographic -monitor none -serial none
    -semihosting-config enable=on,target=native -kernel)
# No C library at all: the strictest proof that the library is freestanding. libgcc stays for the
# compiler's own helpers (64-bit multiply and divide on ARMv6-M, soft float).
set(board_link_options -nostdlib -nostartfiles -L${board_dir} -T${board_script})
set(BDD_BOARD_STARTUP ${board_dir}/startup.cpp)
function(bdd_board_executable name)
  add_executable(${name} ${ARGN} ${BDD_BOARD_STARTUP})
  set_target_properties(${name} PROPERTIES SUFFIX ".elf")
  target_link_options(${name} PRIVATE ${board_link_options})
  target_link_libraries(${name} PRIVATE bdd::bdd gcc)
endfunction()

set(fw_options -O2 -ffreestanding -fno-exceptions -fno-rtti -fno-threadsafe-statics -Wall -Wextra -Wpedantic -Wconversion
               -Wshadow -Werror)
bdd_board_executable(bdd_firmware main.cpp)
target_compile_options(bdd_firmware PRIVATE ${fw_options})
target_compile_features(bdd_firmware PRIVATE cxx_std_17)

# The C interface on the device: examples/c's C99 programs (the README example and the deviation
# detector through bdd.h).
# The C interface's two C++ files, compiled once for every program here that calls it.
add_library(bdd_c_objects OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/../c/bdd_c.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../c/bdd_c_deviation.cpp)
target_link_libraries(bdd_c_objects PRIVATE bdd::bdd)
target_compile_options(bdd_c_objects PRIVATE ${fw_options})
bdd_board_executable(bdd_c_example ${CMAKE_CURRENT_SOURCE_DIR}/../c/c_main.c ${CMAKE_CURRENT_SOURCE_DIR}/../c/example.c
                     ${CMAKE_CURRENT_SOURCE_DIR}/../c/deviation_example.c $<TARGET_OBJECTS:bdd_c_objects>)
target_compile_options(bdd_c_example PRIVATE $<$<COMPILE_LANGUAGE:CXX>:${fw_options}>
                                             $<$<COMPILE_LANGUAGE:C>:-O2 -ffreestanding -Wall -Wextra -Wpedantic -Werror>)
set_target_properties(bdd_c_example PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
add_test(NAME firmware_c_interface COMMAND bdd_c_example)
set_tests_properties(firmware_c_interface PROPERTIES TIMEOUT 120)

# A minimal monitor configured from raw tables, and from double, and from raw tables with snapshots
# saved and restored: the size report compares them.
foreach(mode raw double snapshot)
  bdd_board_executable(bdd_config_${mode} config_probe.cpp)
  target_compile_options(bdd_config_${mode} PRIVATE ${fw_options})
  target_compile_definitions(bdd_config_${mode} PRIVATE BDD_CONFIG_RAW=$<NOT:$<STREQUAL:${mode},double>>
                                                        BDD_CONFIG_SNAPSHOT=$<STREQUAL:${mode},snapshot>)
endforeach()

add_library(bdd_size_probe OBJECT size_probe.cpp)
target_link_libraries(bdd_size_probe PRIVATE bdd::bdd)
target_compile_options(bdd_size_probe PRIVATE ${fw_options} -fstack-usage)

enable_testing()
# The emulator (CMAKE_CROSSCOMPILING_EMULATOR) runs it; QEMU's exit status is the firmware's.
add_test(NAME firmware_matches_host COMMAND bdd_firmware)
set_tests_properties(firmware_matches_host PROPERTIES TIMEOUT 120)

add_test(NAME firmware_freestanding_symbols
         COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DREADELF=${BDD_READELF} -DELF=$<TARGET_FILE:bdd_firmware>
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_firmware.cmake)

file(GLOB_RECURSE bdd_headers ${CMAKE_CURRENT_SOURCE_DIR}/../../include/bdd/*.hpp)
foreach(h IN LISTS bdd_headers)
  get_filename_component(name ${h} NAME)
  separate_arguments(cpu_flags UNIX_COMMAND "${BDD_CPU_FLAGS} ${BDD_RISCV_CXX_HEADERS}")
  add_test(NAME "cross_header_${name}"
           COMMAND ${CMAKE_CXX_COMPILER} ${cpu_flags} -std=c++17 -ffreestanding -fno-exceptions -fno-rtti -fsyntax-only
                   -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wshadow -Werror
                   -I${CMAKE_CURRENT_SOURCE_DIR}/../../include -x c++ ${h})
endforeach()

add_test(NAME firmware_size_report
         COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DSIZE=${BDD_SIZE} -DELF=$<TARGET_FILE:bdd_firmware>
                 "-DPROBE=$<TARGET_OBJECTS:bdd_size_probe>" -DSTACK_DIR=${CMAKE_CURRENT_BINARY_DIR}
                 -DTARGET_NAME=${BDD_FIRMWARE_TARGET} -DREPORT=${CMAKE_CURRENT_BINARY_DIR}/size-report.md
                 -DBOUNDS=${CMAKE_CURRENT_SOURCE_DIR}/size_bounds.cmake
                 -DCONFIG_RAW_ELF=$<TARGET_FILE:bdd_config_raw> -DCONFIG_DOUBLE_ELF=$<TARGET_FILE:bdd_config_double>
                 -DCONFIG_SNAPSHOT_ELF=$<TARGET_FILE:bdd_config_snapshot>
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/size_report.cmake)

# ---- exact instruction counts under QEMU (needs the host-built plugin: -DBDD_QEMU_PLUGIN=path) -------
foreach(arith q16 f32 q16s q16a q16d floor floorf)
  set(variants u1 u2 c1 c2)
  if(arith MATCHES "^floor|q16a")
    set(variants u1 u2)  # the floor has no check(); the armed latch's check() is q16's
  endif()
  foreach(variant IN LISTS variants)
    set(rounds 1)
    set(checks 0)
    if(variant STREQUAL "u2")
      set(rounds 3)
    elseif(variant STREQUAL "c1")
      set(checks 50)
    elseif(variant STREQUAL "c2")
      set(checks 100)
    endif()
    set(t bench_${arith}_${variant})
    bdd_board_executable(${t} bench.cpp)
    target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../benchmarks)  # floor_model.hpp
    target_compile_options(${t} PRIVATE ${fw_options})
    target_compile_definitions(${t} PRIVATE BENCH_ROUNDS=${rounds} BENCH_CHECKS=${checks}
                                            BENCH_FLOAT=$<IF:$<STREQUAL:${arith},f32>,1,0>
                                            BENCH_SEQUENTIAL=$<IF:$<STREQUAL:${arith},q16s>,1,0>
                                            BENCH_ARMED=$<IF:$<STREQUAL:${arith},q16a>,1,0>
                                            BENCH_DYNAMIC=$<IF:$<STREQUAL:${arith},q16d>,1,0>
                                            BENCH_FLOOR=$<IF:$<STREQUAL:${arith},floor>,1,$<IF:$<STREQUAL:${arith},floorf>,2,0>>)
    list(APPEND bench_targets ${t})
  endforeach()
endforeach()
# The cost of every single update() call (worst_case.cpp): each mode at each table size the board's
# RAM holds.
set(worst_shapes 11x3 32x4)
if(NOT BDD_QEMU_MACHINE STREQUAL "microbit")  # 16 KiB of RAM: no 256 x 16 table
  list(APPEND worst_shapes 256x16)
endif()
# Scenarios (worst_case.cpp): mode:alarm -- paper, sequential, epoch without an alarm; paper raising it
# at the warm-up's end and while armed; sequential and epoch raising it; paper mode through the C
# interface without an alarm and raising it at the warm-up's end (worst_case.cmake names them).
set(worst_scenarios 0:0 1:0 2:0 0:1 0:2 1:2 2:2 3:0 3:1)
foreach(scenario IN LISTS worst_scenarios)
  list(FIND worst_scenarios ${scenario} k)
  string(REPLACE ":" ";" parts ${scenario})
  list(GET parts 0 mode)
  list(GET parts 1 alarm)
  foreach(shape IN LISTS worst_shapes)
    string(REPLACE "x" ";" dims ${shape})
    list(GET dims 0 s)
    list(GET dims 1 a)
    set(t worst_${k}_${shape})
    if(mode EQUAL 3)
      bdd_board_executable(${t} worst_case.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../c/bdd_c.cpp)
    else()
      bdd_board_executable(${t} worst_case.cpp)
    endif()
    target_compile_options(${t} PRIVATE ${fw_options})
    target_compile_definitions(${t} PRIVATE WORST_MODE=${mode} WORST_ALARM=${alarm} WORST_STATES=${s}
                                            WORST_ACTIONS=${a})
  endforeach()
endforeach()

# The stack of every public call, callees included (stack_probe.cpp): each mode and arithmetic at
# each table size the board's RAM holds.
foreach(mode 0 1 2)
  foreach(value 0 1)
    foreach(shape IN LISTS worst_shapes)
      string(REPLACE "x" ";" dims ${shape})
      list(GET dims 0 s)
      list(GET dims 1 a)
      set(t stack_${mode}_${value}_${shape})
      bdd_board_executable(${t} stack_probe.cpp)
      target_compile_options(${t} PRIVATE ${fw_options})
      target_compile_definitions(${t} PRIVATE STACK_MODE=${mode} STACK_VALUE=${value} STACK_STATES=${s}
                                              STACK_ACTIONS=${a})
    endforeach()
  endforeach()
endforeach()
add_test(NAME firmware_stack_per_call
         COMMAND ${CMAKE_COMMAND} "-DQEMU=${CMAKE_CROSSCOMPILING_EMULATOR}" -DBIN_DIR=${CMAKE_CURRENT_BINARY_DIR}
                 -DTARGET_NAME=${BDD_FIRMWARE_TARGET} "-DSHAPES=${worst_shapes}"
                 -DREPORT=${CMAKE_CURRENT_BINARY_DIR}/stack.md -P ${CMAKE_CURRENT_SOURCE_DIR}/stack_report.cmake)
set_tests_properties(firmware_stack_per_call PROPERTIES TIMEOUT 600)

# The stack of every C-interface call, all eighteen families in one program (c_stack_probe.cpp).
bdd_board_executable(bdd_c_stack_probe c_stack_probe.cpp $<TARGET_OBJECTS:bdd_c_objects>)
target_compile_options(bdd_c_stack_probe PRIVATE ${fw_options})
add_test(NAME firmware_c_stack_per_call
         COMMAND ${CMAKE_COMMAND} "-DQEMU=${CMAKE_CROSSCOMPILING_EMULATOR}" -DELF=$<TARGET_FILE:bdd_c_stack_probe>
                 -DTARGET_NAME=${BDD_FIRMWARE_TARGET} -DREPORT=${CMAKE_CURRENT_BINARY_DIR}/c-stack.md
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/c_stack_report.cmake)
set_tests_properties(firmware_c_stack_per_call PROPERTIES TIMEOUT 600)

# What a controller other than a Q-table pays to form its TD error and feed it (td_error_probe.cpp).
foreach(what 2 4 update)  # forming d at 2 and 4 states, and the detector's update() alone
  foreach(calls 1000 2000)
    set(t td_error_${what}_${calls})
    bdd_board_executable(${t} td_error_probe.cpp)
    target_compile_options(${t} PRIVATE ${fw_options})
    if(what STREQUAL "update")
      target_compile_definitions(${t} PRIVATE TD_STATES=2 TD_FORM=0 TD_CALLS=${calls})
    else()
      target_compile_definitions(${t} PRIVATE TD_STATES=${what} TD_FORM=1 TD_CALLS=${calls})
    endif()
  endforeach()
endforeach()
if(BDD_QEMU_PLUGIN)
  add_test(NAME firmware_td_error_cost
           COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} "-DQEMU=${CMAKE_CROSSCOMPILING_EMULATOR}"
                   -DPLUGIN=${BDD_QEMU_PLUGIN} -DBIN_DIR=${CMAKE_CURRENT_BINARY_DIR} -DTARGET_NAME=${BDD_FIRMWARE_TARGET}
                   -DREPORT=${CMAKE_CURRENT_BINARY_DIR}/td-error.md -P ${CMAKE_CURRENT_SOURCE_DIR}/td_error_cost.cmake)
endif()

if(BDD_QEMU_PLUGIN)
  add_test(NAME firmware_worst_case_per_call
           COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} "-DQEMU=${CMAKE_CROSSCOMPILING_EMULATOR}"
                   -DPLUGIN=${BDD_QEMU_PLUGIN} -DBIN_DIR=${CMAKE_CURRENT_BINARY_DIR} -DTARGET_NAME=${BDD_FIRMWARE_TARGET}
                   "-DSHAPES=${worst_shapes}" -DREPORT=${CMAKE_CURRENT_BINARY_DIR}/worst-case.md
                   -DBOUNDS=${CMAKE_CURRENT_SOURCE_DIR}/worst_case_bounds.cmake
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/worst_case.cmake)
  set_tests_properties(firmware_worst_case_per_call PROPERTIES TIMEOUT 900)
  add_test(NAME firmware_instruction_counts
           COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} "-DQEMU=${CMAKE_CROSSCOMPILING_EMULATOR}"
                   -DPLUGIN=${BDD_QEMU_PLUGIN} -DBIN_DIR=${CMAKE_CURRENT_BINARY_DIR} -DTARGET_NAME=${BDD_FIRMWARE_TARGET}
                   -DREPORT=${CMAKE_CURRENT_BINARY_DIR}/instruction-counts.md
                   -DBOUNDS=${CMAKE_CURRENT_SOURCE_DIR}/instruction_bounds.cmake
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/instruction_counts.cmake)
endif()
