# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.21)
# cmake -DSOURCE=<bdd> -DWORK=<dir> -DGENERATOR=<gen> -DMODE=no-doctest|cross -P root_configurations.cmake
# no-doctest: configuring the root without doctest turns the tests off with a message, it does not fail.
# cross: the root configured with a toolchain file builds the library and the firmware example (and
#        skips the host parts with one message); its ctest runs the firmware under QEMU. The example's
#        probes and reports are the "firmware: <target>" tests' business: only the firmware is built.
file(REMOVE_RECURSE ${WORK})
if(MODE STREQUAL "no-doctest")
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE} -B ${WORK} -G ${GENERATOR} -DCMAKE_DISABLE_FIND_PACKAGE_doctest=ON
                          -DBDD_BUILD_BENCHMARKS=OFF
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT err MATCHES "doctest not found.*the tests are off")
    message(FATAL_ERROR "configure without doctest: exit ${rc}\n${out}\n${err}")
  endif()
elseif(MODE STREQUAL "cross")
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE} -B ${WORK} -G ${GENERATOR}
                          --toolchain ${SOURCE}/toolchain/arm-cortex-m4f.cmake
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "cross-compiling for arm")
    message(FATAL_ERROR "cross configure of the root: exit ${rc}\n${out}\n${err}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK} --target bdd_firmware RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "cross build of the root failed:\n${out}")
  endif()
  execute_process(COMMAND ${CMAKE_CTEST_COMMAND} --test-dir ${WORK} --no-tests=error -R "^firmware_matches_host$"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "firmware_matches_host")
    message(FATAL_ERROR "the cross-built root's tests failed:\n${out}")
  endif()
endif()
message(STATUS "root configuration '${MODE}': as expected")
