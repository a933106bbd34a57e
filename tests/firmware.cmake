# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.21)
# cmake -DTOOLCHAIN=<file> -DSOURCE=<bdd source> -DWORK=<dir> -DGENERATOR=<gen> -P firmware.cmake
# Cross-builds the firmware example and runs its CTest suite (QEMU run, freestanding symbols, cross
# header checks, size bounds).
foreach(tool IN LISTS TOOLS)
  find_program(found_${tool} ${tool})
  if(NOT found_${tool})
    message(FATAL_ERROR "${tool} is not installed: run toolchain/install-deps.sh cross (tests/run-all.sh does)")
  endif()
endforeach()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE}/examples/firmware -B ${WORK} -G ${GENERATOR}
                        --toolchain ${TOOLCHAIN} -DBDD_QEMU_PLUGIN=${PLUGIN} RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the firmware with ${TOOLCHAIN} failed")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building the firmware failed")
endif()
execute_process(COMMAND ${CMAKE_CTEST_COMMAND} --test-dir ${WORK} --output-on-failure -V RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE out)
message("${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the firmware tests failed")
endif()
