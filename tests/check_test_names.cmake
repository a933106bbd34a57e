# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.21)
# cmake -DDIR=<tests dir> -P check_test_names.cmake: no doctest case name holds ',' or ';'. CTest runs
# each case by name through doctest's --test-case filter, which splits on ',' (and CMake lists split
# on ';'): such a case would silently run nothing.
file(GLOB_RECURSE sources ${DIR}/*.cpp)
foreach(f IN LISTS sources)
  file(STRINGS ${f} lines REGEX "TEST_CASE(_TEMPLATE)?\\(\"")
  foreach(l IN LISTS lines)
    if(l MATCHES "TEST_CASE(_TEMPLATE)?\\(\"([^\"]*)\"")
      set(name "${CMAKE_MATCH_2}")
      if(name MATCHES "[,]")
        message(FATAL_ERROR "${f}: the test name '${name}' contains a comma")
      endif()
    endif()
  endforeach()
  file(READ ${f} text)
  if(text MATCHES "TEST_CASE(_TEMPLATE)?\\(\"[^\"]*;[^\"]*\"")
    message(FATAL_ERROR "${f}: a test name contains a semicolon")
  endif()
endforeach()
list(LENGTH sources n)
message(STATUS "${n} test sources: every case name is filterable")
