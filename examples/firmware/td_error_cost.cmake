# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.21)
# Exact instructions to form a quadratic Q-function's TD error (td_error_probe.cpp) and to feed it to
# the deviation detector, per call, on the emulated core: the QEMU counting plugin over the probe
# built with 1000 and 2000 calls, the difference divided by 1000. Writes REPORT.
#   -DNM= -DQEMU="qemu-system-arm;-M;..." -DPLUGIN= -DBIN_DIR= -DTARGET_NAME= -DREPORT=
include(${CMAKE_CURRENT_LIST_DIR}/../../benchmarks/hundredths.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/plugin_ranges.cmake)
list(REMOVE_ITEM QEMU "-kernel")
function(count_in out elf regex)
  bdd_plugin_total(total ${elf} "${regex}" "td probe done")
  set(${out} ${total} PARENT_SCOPE)
endfunction()
set(report "| ${TARGET_NAME}: a controller's own TD error (QEMU plugin, exact, per call) | instructions |\n|---|---|\n")
function(per_call out what regex)
  count_in(one ${BIN_DIR}/td_error_${what}_1000.elf "${regex}")
  count_in(two ${BIN_DIR}/td_error_${what}_2000.elf "${regex}")
  math(EXPR x100 "(${two} - ${one}) * 100 / 1000")
  bdd_hundredths(shown ${x100})
  set(${out} ${shown} PARENT_SCOPE)
endfunction()
per_call(d2 2 "^(__|(float )?td_probe::deviation<)")
per_call(d4 4 "^(__|(float )?td_probe::deviation<)")
per_call(u update "^(__|bdd::[a-z_]+::((deviation_)?detector|detail::deviation_core)<.*>::(update|add_sample|test_for_alarm))")
string(APPEND report "| forming d = Q-hat(x, u) - r - gamma Q-hat(x', Kx') in float, 2 states and 1 input (the double integrator), helpers included | ${d2} |\n")
string(APPEND report "| the same, 4 states and 1 input (the linearised cart-pole) | ${d4} |\n")
string(APPEND report "| feeding it: `deviation_detector<32, float>::update(cell, d)`, paper mode, accumulating, helpers included | ${u} |\n")
file(WRITE ${REPORT} "${report}")
message(STATUS "\n${report}")
