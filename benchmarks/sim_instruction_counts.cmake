# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.21)
# cmake -DVALGRIND=<valgrind> -DDRIVER=<bdd_sim_count_driver> [-DBOUNDS=file] [-DREPORT=file] -P sim_instruction_counts.cmake
# Exact x86-64 instructions per simulated step of the harness's walks: callgrind's program totals
# for 4 and for 8 units of 10,000 steps; their difference is 40,000 steps, setup cancelled out.
include(${CMAKE_CURRENT_LIST_DIR}/hundredths.cmake)
function(total_instructions out walk units)
  execute_process(COMMAND ${VALGRIND} --tool=callgrind --callgrind-out-file=/dev/null ${DRIVER} ${walk} ${units}
                  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE log)
  if(NOT rc EQUAL 0 OR NOT log MATCHES "Collected : ([0-9]+)")
    message(FATAL_ERROR "callgrind failed on ${DRIVER} ${walk} ${units}:\n${log}")
  endif()
  set(${out} ${CMAKE_MATCH_1} PARENT_SCOPE)
endfunction()

set(report "| x86-64 instructions per simulated step (callgrind, exact) | |\n|---|---|\n")
foreach(walk training eavesdropping detection_double detection_q16_16)
  total_instructions(few ${walk} 4)
  total_instructions(more ${walk} 8)
  math(EXPR x100 "(${more} - ${few}) * 100 / 40000")
  set(${walk}_step_x100 ${x100})
  bdd_hundredths(shown ${x100})
  string(APPEND report "| ${walk} | ${shown} |\n")
endforeach()
bdd_report_counts("${report}" training_step eavesdropping_step detection_double_step detection_q16_16_step)
