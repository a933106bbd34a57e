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

# The document shows what this build measures: every table the firmware's tests generate appears,
# verbatim, in docs/cost.md, so that no figure there can drift from the code. The counts and sizes
# are exact and the compilers Debian's; a change that moves one fails here until
# `bash toolchain/size-report.sh` (or `bash benchmarks/run.sh`, which runs it) regenerates them.
set(docs_failures "")
file(READ ${SOURCE}/docs/cost.md text)
foreach(fragment size-report.md instruction-counts.md worst-case.md stack.md c-stack.md td-error.md)
  if(NOT EXISTS ${WORK}/${fragment})
    continue()
  endif()
  file(READ ${WORK}/${fragment} measured)
  string(FIND "${text}" "${measured}" at)
  if(at EQUAL -1)
    string(APPEND docs_failures "  docs/cost.md does not show ${WORK}/${fragment}:\n${measured}\n")
  endif()
endforeach()
if(docs_failures)
  message(FATAL_ERROR "docs/cost.md disagrees with the build (regenerate it: bash toolchain/size-report.sh):\n${docs_failures}")
endif()
