# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.21)
# cmake -DCXX=<compiler> -DSOURCE=<tests/layout> -DINCLUDE=<include> -DWORK=<dir> -P check_layout_link.cmake
# The layout macros (config.hpp) change a detector's layout, so they select bdd's inline namespace:
# two units built with the same settings link and run; built with different settings, the call
# across them must fail to link (an undefined reference), never run on a misread object.
file(MAKE_DIRECTORY ${WORK})
function(build_pair name feed_flags caller_flags out)
  foreach(unit feed caller)
    if(unit STREQUAL feed)
      set(flags ${feed_flags})
    else()
      set(flags ${caller_flags})
    endif()
    execute_process(COMMAND ${CXX} -std=c++17 -O1 -I${INCLUDE} ${flags} -c ${SOURCE}/${unit}.cpp
                            -o ${WORK}/${name}_${unit}.o
                    RESULT_VARIABLE rc ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "${name}: ${unit}.cpp does not compile:\n${err}")
    endif()
  endforeach()
  execute_process(COMMAND ${CXX} ${WORK}/${name}_feed.o ${WORK}/${name}_caller.o -o ${WORK}/${name}
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  set(${out} "${rc}" PARENT_SCOPE)
  set(${out}_log "${err}" PARENT_SCOPE)
endfunction()

# The same layout, each setting: links, and the program runs.
foreach(fold 0 1)
  foreach(returns 0 1)
    set(flags -DBDD_FOLD_CAP_INTO_T_C=${fold} -DBDD_FIXED_SUMS_RETURNS=${returns})
    build_pair(same_${fold}${returns} "${flags}" "${flags}" linked)
    if(NOT linked EQUAL 0)
      message(FATAL_ERROR "units of one layout (${flags}) do not link:\n${linked_log}")
    endif()
    execute_process(COMMAND ${WORK}/same_${fold}${returns} RESULT_VARIABLE ran)
    if(NOT ran EQUAL 0)
      message(FATAL_ERROR "units of one layout (${flags}) linked but the program failed (${ran})")
    endif()
  endforeach()
endforeach()

# Each macro alone differs: the link fails, on feed().
foreach(pair "-DBDD_FOLD_CAP_INTO_T_C=0;-DBDD_FOLD_CAP_INTO_T_C=1" "-DBDD_FIXED_SUMS_RETURNS=0;-DBDD_FIXED_SUMS_RETURNS=1")
  list(GET pair 0 feed_flags)
  list(GET pair 1 caller_flags)
  string(MAKE_C_IDENTIFIER "${feed_flags}" name)
  build_pair(mixed_${name} "${feed_flags}" "${caller_flags}" linked)
  if(linked EQUAL 0)
    message(FATAL_ERROR "units built with ${feed_flags} and ${caller_flags} linked: a detector would be misread")
  endif()
  if(NOT linked_log MATCHES "undefined reference to [^\n]*feed")
    message(FATAL_ERROR "units built with ${feed_flags} and ${caller_flags} failed to link, but not on feed():\n${linked_log}")
  endif()
endforeach()
message(STATUS "one layout links and runs; mixed layouts fail to link on the function that shares a detector")
