# SPDX-License-Identifier: MIT
# bdd_hundredths(out x100): formats a count kept in hundredths (integer CMake arithmetic) as "a.bc".
# Shared by the host (callgrind) and the firmware (QEMU) instruction-count scripts.
function(bdd_hundredths out x100)
  math(EXPR whole "${x100} / 100")
  math(EXPR frac "${x100} % 100")
  if(frac LESS 10)
    set(frac "0${frac}")
  endif()
  set(${out} "${whole}.${frac}" PARENT_SCOPE)
endfunction()

# bdd_report_counts(report name...): prints the report, writes it to REPORT when that is set, fails
# when DOC is set and does not hold the report verbatim, and, when BOUNDS names a bounds file, fails
# if any measured ${name}_x100 exceeds its ${name}_max_x100.
# Shared by the host count scripts (callgrind per call, and per simulated step).
function(bdd_report_counts report)
  message(STATUS "\n${report}")
  if(DEFINED REPORT)
    file(WRITE ${REPORT} "${report}")
  endif()
  if(DEFINED DOC)  # the document that quotes these counts must show them as measured, verbatim
    file(READ ${DOC} text)
    string(FIND "${text}" "${report}" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "${DOC} does not show these counts (the build's are above): regenerate it with "
                          "bash benchmarks/run.sh")
    endif()
  endif()
  if(NOT DEFINED BOUNDS)
    return()
  endif()
  include(${BOUNDS})
  foreach(name IN LISTS ARGN)
    if(NOT DEFINED ${name}_max_x100)
      message(FATAL_ERROR "no bound ${name}_max_x100 in ${BOUNDS}")
    endif()
    if(${name}_x100 GREATER ${name}_max_x100)
      message(FATAL_ERROR "${name}: ${${name}_x100}/100 instructions exceeds the bound ${${name}_max_x100}/100")
    endif()
  endforeach()
endfunction()
