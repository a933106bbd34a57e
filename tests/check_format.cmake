# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.21)
# cmake -DCLANG_FORMAT=<clang-format> -DROOT=<source> -P check_format.cmake: every hand-written C++
# source is formatted as .clang-format says (the generated firmware data headers are left as written).
file(GLOB_RECURSE sources RELATIVE ${ROOT}
     ${ROOT}/include/*.hpp ${ROOT}/src/*.cpp ${ROOT}/src/*.hpp ${ROOT}/tests/*.cpp ${ROOT}/tests/*.hpp
     ${ROOT}/examples/*.cpp ${ROOT}/examples/*.hpp ${ROOT}/benchmarks/*.cpp ${ROOT}/benchmarks/*.hpp
     ${ROOT}/toolchain/*.cpp)
list(FILTER sources EXCLUDE REGEX "^examples/firmware/.*\\.hpp$")
execute_process(COMMAND ${CLANG_FORMAT} --dry-run -Werror ${sources} WORKING_DIRECTORY ${ROOT}
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "sources not formatted (run clang-format -i on them):\n${err}")
endif()
list(LENGTH sources n)
message(STATUS "${n} sources formatted")
