# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.21)
# cmake -DNM=<nm> -DOBJECTS=<a;b> -P check_symbols.cmake
# Fails if the objects reference the heap, exceptions, RTTI or unwinding.
execute_process(COMMAND ${NM} -C ${OBJECTS} OUTPUT_VARIABLE symbols RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "nm failed on ${OBJECTS}")
endif()
string(REGEX MATCHALL "[^\n]*(malloc|calloc|realloc|free|operator new|operator delete|__cxa_|__gxx_personality|_Unwind_|typeinfo|abort|__assert)[^\n]*"
       bad "${symbols}")
if(bad)
  string(REPLACE ";" "\n" bad "${bad}")
  message(FATAL_ERROR "forbidden symbols in the freestanding build:\n${bad}")
endif()
string(REGEX MATCHALL "bdd::[a-z_]+::detector<11ul?, 3ul?, [^\n]*update" found "${symbols}")
if(NOT found)
  message(FATAL_ERROR "the instantiation object holds no detector::update: the check would prove nothing")
endif()
message(STATUS "no heap, exception or RTTI symbols in ${OBJECTS}")
