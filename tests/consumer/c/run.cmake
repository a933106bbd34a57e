# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.21)
# Builds and runs tests/consumer/c, a C-only project, against bdd by MODE (add_subdirectory or
# fetchcontent), with the C compiler CC and the C++ compiler CXX that bdd enables for itself -- or,
# given TOOLCHAIN (a toolchain file, whose compilers CC names) and RUNNER (the command that runs a
# program, as a ;-list ending where the program's path goes), cross-built with CONFIG (-D options)
# and run under the emulator, which must hand on the program's output and exit status.
file(REMOVE_RECURSE ${WORK})
if(DEFINED TOOLCHAIN)
  set(compilers --toolchain ${TOOLCHAIN} ${CONFIG})
else()
  set(compilers -DCMAKE_C_COMPILER=${CC} -DCMAKE_CXX_COMPILER=${CXX})
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_LIST_DIR} -B ${WORK} -G ${GENERATOR}
                        ${compilers} -DMODE=${MODE} -DBDD_SOURCE=${BDD_SOURCE}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the C-only ${MODE} consumer failed:\n${out}\n${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK} --verbose RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building the C-only ${MODE} consumer failed:\n${out}\n${err}")
endif()
# The program is linked by the C compiler driver, with no C++ runtime library.
get_filename_component(cc_name ${CC} NAME)
if(NOT out MATCHES "${cc_name} [^\n]*-o c_consumer" OR out MATCHES "lstdc\\+\\+|libc\\+\\+")
  message(FATAL_ERROR "the C-only ${MODE} consumer was not linked as C alone:\n${out}")
endif()
# (QEMU's semihosting console writes to its standard error: both streams are read as one)
execute_process(COMMAND ${RUNNER} ${WORK}/c_consumer RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out
                TIMEOUT 60)
if(NOT rc EQUAL 0 OR NOT out MATCHES "bdd [0-9]+\\.[0-9]+\\.[0-9]+ \\([0-9]+\\.[0-9]+\\.[0-9]+\\) breach=1")
  message(FATAL_ERROR "the C-only ${MODE} consumer ran wrong (exit ${rc}): ${out}")
endif()
execute_process(COMMAND ${RUNNER} ${WORK}/c_consumer_status RESULT_VARIABLE status OUTPUT_VARIABLE status_out
                ERROR_VARIABLE status_out TIMEOUT 60)
if(NOT status EQUAL 5 OR NOT status_out MATCHES "breach=1")
  message(FATAL_ERROR "a program returning 5 ended with '${status}' (the run must hand its exit status on): ${status_out}")
endif()
message(STATUS "C-only ${MODE} consumer: ${out}")
