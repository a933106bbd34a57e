# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.21)
# Builds and runs tests/consumer/c, a C-only project, against bdd by MODE (add_subdirectory or
# fetchcontent), with the C compiler CC and the C++ compiler CXX that bdd enables for itself.
file(REMOVE_RECURSE ${WORK})
execute_process(COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_LIST_DIR} -B ${WORK} -G ${GENERATOR}
                        -DCMAKE_C_COMPILER=${CC} -DCMAKE_CXX_COMPILER=${CXX} -DMODE=${MODE} -DBDD_SOURCE=${BDD_SOURCE}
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
execute_process(COMMAND ${WORK}/c_consumer RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT out MATCHES "breach=1")
  message(FATAL_ERROR "the C-only ${MODE} consumer ran wrong (exit ${rc}): ${out}")
endif()
message(STATUS "C-only ${MODE} consumer: ${out}")
