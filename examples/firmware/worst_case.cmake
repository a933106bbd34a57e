# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.21)
# The cost of every single update() call, from the QEMU counting plugin's per-call mode over the
# worst-case benches (worst_case.cpp): mean, the largest call and their ratio per mode and shape.
# Writes REPORT and enforces BOUNDS (the largest call) and the contract that it is at most 4x the mean
# of its mode's steady state: the scenario without an alarm, what a deployed monitor runs. (After an
# alarm the latch stops testing and calls get cheaper, so a scenario's own mean falls with the length
# of the stream after it; the report shows that ratio too.)
#   -DNM= -DQEMU="qemu-system-arm;-M;..." -DPLUGIN= -DBIN_DIR= -DTARGET_NAME= -DSHAPES="11x3;32x4"
#   -DREPORT= -DBOUNDS=
include(${CMAKE_CURRENT_LIST_DIR}/../../benchmarks/hundredths.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/plugin_ranges.cmake)
list(REMOVE_ITEM QEMU "-kernel")

# The per-call statistics of update() in ELF: every bdd:: function, libgcc's helpers and the startup's
# memcpy/memset count toward the call in progress; a call starts at `entry_pattern`'s first
# instruction, which is counted too when it is not a bdd:: function (the C interface's update).
# OUT_TYPICAL: the most frequent call's instructions (the smaller of equally frequent ones).
function(per_call out_mean_x100 out_max out_calls out_typical elf entry_pattern)
  bdd_plugin_ranges(merged ${elf} "^(bdd::|__|memcpy$|memset$)|${entry_pattern}" "${entry_pattern}" entry)
  execute_process(COMMAND ${QEMU} -plugin ${merged},entry=${entry} -d plugin -kernel ${elf}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e TIMEOUT 600)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "QEMU with the counting plugin failed on ${elf} (${rc}): ${o} ${e}")
  endif()
  if(NOT "${o}${e}" MATCHES "icount calls=([0-9]+) total=([0-9]+) max=([0-9]+)\n")
    message(FATAL_ERROR "no per-call statistics from ${elf}: ${o} ${e}")
  endif()
  set(calls ${CMAKE_MATCH_1})
  set(total ${CMAKE_MATCH_2})
  set(max ${CMAKE_MATCH_3})
  if(calls EQUAL 0)
    message(FATAL_ERROR "no update() call counted in ${elf}")
  endif()
  math(EXPR mean_x100 "${total} * 100 / ${calls}")
  string(REGEX MATCHALL "icount calls_with insns=[0-9]+ count=[0-9]+" histogram "${o}${e}")
  set(typical 0)
  set(typical_count 0)
  foreach(bar IN LISTS histogram)
    string(REGEX MATCH "insns=([0-9]+) count=([0-9]+)" _ "${bar}")
    if(CMAKE_MATCH_2 GREATER typical_count)
      set(typical ${CMAKE_MATCH_1})
      set(typical_count ${CMAKE_MATCH_2})
    endif()
  endforeach()
  if(typical_count EQUAL 0)
    message(FATAL_ERROR "no per-call distribution from ${elf}: ${o} ${e}")
  endif()
  set(${out_typical} ${typical} PARENT_SCOPE)
  set(${out_mean_x100} ${mean_x100} PARENT_SCOPE)
  set(${out_max} ${max} PARENT_SCOPE)
  set(${out_calls} ${calls} PARENT_SCOPE)
endfunction()

set(names "paper (warm-up, then armed)" "sequential" "epoch" "paper, the alarm at the warm-up's end"
          "paper, the alarm raised armed" "sequential, the alarm raised" "epoch, the alarm raised"
          "paper through the C interface (warm-up, then armed)"
          "paper through the C interface, the alarm at the warm-up's end")
set(report "| ${TARGET_NAME}, Q16.16, per update() call | table | calls | mean | max | max / mean | max / the mode's mean without an alarm |\n|---|---|---|---|---|---|---|\n")
set(steady_mode 0 1 2 0 0 1 2 7 7)  # each scenario's mode, as its scenario without an alarm
# The largest call over that mean, at most (hundredths): 4x in every scenario, the calls that raise an
# alarm or complete its record included (the measured ratios: docs/cost.md).
set(ratio_limit 400)
include(${BOUNDS})
foreach(mode 0 1 2 3 4 5 6 7 8)  # the scenarios of CMakeLists.txt's worst_scenarios, in order
  list(GET names ${mode} name)
  foreach(shape IN LISTS SHAPES)
    if(mode EQUAL 2 OR mode EQUAL 6)
      set(entry "^bdd::[a-z_]+::epoch_detector<.*>::update\\(")
    elseif(mode GREATER 6)
      set(entry "^bdd_q16_paper_update$")  # (the C function; the C++ update it calls is counted in it)
    else()
      set(entry "^bdd::[a-z_]+::detector<.*>::update\\(")
    endif()
    per_call(mean_x100 max calls typical ${BIN_DIR}/worst_${mode}_${shape}.elf "${entry}")
    set(typical_${mode}_${shape} ${typical})
    list(GET steady_mode ${mode} steady)
    if(steady EQUAL mode)
      set(steady_mean_x100_${mode}_${shape} ${mean_x100})
    endif()
    set(steady_mean_x100 ${steady_mean_x100_${steady}_${shape}})
    math(EXPR own_ratio_x100 "${max} * 10000 / ${mean_x100}")
    math(EXPR ratio_x100 "${max} * 10000 / ${steady_mean_x100}")
    bdd_hundredths(mean ${mean_x100})
    bdd_hundredths(own_ratio ${own_ratio_x100})
    bdd_hundredths(ratio ${ratio_x100})
    string(APPEND report "| ${name} | ${shape} | ${calls} | ${mean} | ${max} | ${own_ratio} | ${ratio} |\n")
    set(bound "${${TARGET_NAME}_worst_${mode}_${shape}_max}")
    if(bound STREQUAL "")
      set(failed "${failed}no bound ${TARGET_NAME}_worst_${mode}_${shape}_max in ${BOUNDS} (measured ${max})\n")
    elseif(max GREATER bound)
      set(failed "${failed}${TARGET_NAME} ${name} ${shape}: the largest update() call took ${max} instructions, above the bound ${bound}\n")
    endif()
    # The real-time contract (README): no call costs more than 4x the mode's mean call (see above).
    if(ratio_x100 GREATER ratio_limit)
      bdd_hundredths(shown_limit ${ratio_limit})
      set(failed "${failed}${TARGET_NAME} ${name} ${shape}: the largest update() call is ${ratio}x its mode's mean, above ${shown_limit}x\n")
    endif()
  endforeach()
endforeach()
# The epoch detector against sequential mode: it runs two sequential banks per sample, so its floor
# is its most frequent call (both banks, no step of the next window's preparation); the
# preparation (clearing cells, the table's steps) is what its mean adds to that floor, at most
# prep_limit percent.
set(prep_limit 25)
string(APPEND report "\n| ${TARGET_NAME}, Q16.16, epoch detector against sequential mode | table | epoch mean / sequential mean | floor: epoch's most frequent call / sequential mean | epoch mean / its floor |\n|---|---|---|---|---|\n")
foreach(shape IN LISTS SHAPES)
  set(epoch_x100 ${steady_mean_x100_2_${shape}})
  set(sequential_x100 ${steady_mean_x100_1_${shape}})
  math(EXPR to_sequential_x100 "${epoch_x100} * 100 / ${sequential_x100}")
  math(EXPR floor_x100 "${typical_2_${shape}} * 10000 / ${sequential_x100}")
  math(EXPR to_floor_x100 "${epoch_x100} / ${typical_2_${shape}}")
  bdd_hundredths(to_sequential ${to_sequential_x100})
  bdd_hundredths(floor ${floor_x100})
  bdd_hundredths(to_floor ${to_floor_x100})
  string(APPEND report "| epoch, W = calls / 8 | ${shape} | ${to_sequential} | ${floor} | ${to_floor} |\n")
  math(EXPR prep_limit_x100 "100 + ${prep_limit}")
  if(to_floor_x100 GREATER prep_limit_x100)
    bdd_hundredths(shown_limit ${prep_limit_x100})
    set(failed "${failed}${TARGET_NAME} epoch ${shape}: the mean call is ${to_floor}x its floor (both banks), above ${shown_limit}x\n")
  endif()
endforeach()
file(WRITE ${REPORT} "${report}")
message(STATUS "\n${report}")
if(failed)
  message(FATAL_ERROR "${failed}")
endif()
