# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.21)
# Exact instructions per detector::update() and per check() cell on the emulated core, from the QEMU
# counting plugin over bench variants (see bench.cpp). Writes REPORT and enforces BOUNDS.
#   -DNM= -DQEMU="qemu-system-arm;-M;..." -DPLUGIN= -DBIN_DIR= -DTARGET_NAME= -DREPORT= -DBOUNDS=
include(${CMAKE_CURRENT_LIST_DIR}/../../benchmarks/hundredths.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/plugin_ranges.cmake)
list(REMOVE_ITEM QEMU "-kernel")
function(count_in out elf function)
  # the function itself and the compiler's helpers (libgcc)
  bdd_plugin_total(total ${elf} "^(__|(bdd::[a-z_]+::(detail::deviation_core|detector)<.*>|baseline::(float_)?floor_loop<.*>)::${function})")
  set(${out} ${total} PARENT_SCOPE)
endfunction()

# Instructions per update() of bench variant V (hundredths): bench_V_u2 runs 2 more rounds of 4000
# updates than bench_V_u1, so their difference is 8000 calls' worth, start-up cancelled out.
function(update_x100 out variant)
  # update() and the latch's test, should the compiler keep that out of line
  count_in(u1 ${BIN_DIR}/bench_${variant}_u1.elf "(update|test_for_alarm)")
  count_in(u2 ${BIN_DIR}/bench_${variant}_u2.elf "(update|test_for_alarm)")
  math(EXPR x100 "(${u2} - ${u1}) * 100 / 8000")
  set(${out} ${x100} PARENT_SCOPE)
endfunction()

set(report "| ${TARGET_NAME} instructions (QEMU plugin, exact) | q16_16 | float | q16_16 sequential | q16_16, latch armed | q16_16, run-time shape | floor (q16_16 / float) |\n|---|---|---|---|---|---|---|\n")
set(row_u "| update(), incl. validation and helpers |")
set(row_c "| check(), per cell (11x3), incl. helpers |")
# A column of both rows for bench variant ARITH: ARITH_update_x100 and ARITH_cell_x100 (a macro: it
# appends to the rows and sets the figures in the caller's scope).
macro(update_and_cell_column arith)
  update_x100(${arith}_update_x100 ${arith})
  count_in(c1 ${BIN_DIR}/bench_${arith}_c1.elf check)
  count_in(c2 ${BIN_DIR}/bench_${arith}_c2.elf check)
  # c2 runs 50 more check() calls than c1
  math(EXPR ${arith}_cell_x100 "(${c2} - ${c1}) * 100 / (50 * 33)")
  bdd_hundredths(ab ${${arith}_update_x100})
  bdd_hundredths(cd ${${arith}_cell_x100})
  string(APPEND row_u " ${ab} |")
  string(APPEND row_c " ${cd} |")
endmacro()
foreach(arith q16 f32 q16s)
  update_and_cell_column(${arith})
endforeach()
# Algorithm 1 after its warm-up (min_samples reached): the latch tests the updated cell every sample.
update_x100(q16a_update_x100 q16a)
bdd_hundredths(ab ${q16a_update_x100})
string(APPEND row_u " ${ab} |")
string(APPEND row_c " (as q16_16) |")
# The same paper-mode stream on dynamic_detector (shape from init(), tables in a buffer): what a
# compile-time shape saves, and what the C interface's detectors pay.
update_and_cell_column(q16d)
# The floors (benchmarks/floor_model.hpp): the per-sample work no detector avoids, called the same way.
set(floors "")
foreach(kind floor floorf)
  update_x100(x100 ${kind})
  bdd_hundredths(ab ${x100})
  list(APPEND floors "${ab}")
endforeach()
list(JOIN floors " / " floors)
string(APPEND row_u " ${floors} |")
string(APPEND row_c " |")
string(APPEND report "${row_u}\n${row_c}\n")
file(WRITE ${REPORT} "${report}")
message(STATUS "\n${report}")
include(${BOUNDS})
foreach(v q16_update q16_cell f32_update f32_cell q16s_update q16s_cell q16a_update q16d_update q16d_cell)
  set(bound "${${TARGET_NAME}_${v}_max_x100}")
  if(bound STREQUAL "")
    message(FATAL_ERROR "no bound ${TARGET_NAME}_${v}_max_x100 in ${BOUNDS}")
  endif()
  if(${v}_x100 GREATER bound)
    message(FATAL_ERROR "${TARGET_NAME} ${v}: ${${v}_x100}/100 instructions exceeds the bound ${bound}/100")
  endif()
endforeach()
