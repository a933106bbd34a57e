# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.21)
# cmake -DDIR=<include dir> -P check_includes.cmake: no header under include/bdd includes a hosted header.
file(GLOB_RECURSE headers ${DIR}/bdd/*.hpp)
# <new>: placement new starts the lifetime of a run-time shape's tables in caller storage (freestanding
# in C++17, [compliance]).
set(allowed cstddef cstdint limits new type_traits utility climits cfloat)
foreach(h IN LISTS headers)
  file(STRINGS ${h} lines REGEX "^[ \t]*#[ \t]*include[ \t]*<")
  foreach(line IN LISTS lines)
    string(REGEX REPLACE ".*<([^>]+)>.*" "\\1" name "${line}")
    if(NOT name IN_LIST allowed)
      message(FATAL_ERROR "${h} includes <${name}>, which is not a freestanding header bdd allows")
    endif()
  endforeach()
endforeach()
list(LENGTH headers n)
message(STATUS "${n} headers include only freestanding headers")
