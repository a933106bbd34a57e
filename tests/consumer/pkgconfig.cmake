# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.21)
# cmake -DBDD_BUILD=<configured bdd build> -DPKGCONF=<pkgconf> -DCXX=<c++> -DVERSION=<x.y.z> -DWORK=<dir>
#       -P pkgconfig.cmake: `cmake --install` to a prefix, then pkgconf finds bdd there (its version, its
# flags) and tests/consumer/main.cpp built with those flags alone runs.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BDD_BUILD} --prefix ${WORK}/prefix RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "installing bdd to ${WORK}/prefix failed")
endif()
set(ENV{PKG_CONFIG_PATH} ${WORK}/prefix/share/pkgconfig)
execute_process(COMMAND ${PKGCONF} --modversion bdd RESULT_VARIABLE rc OUTPUT_VARIABLE version ERROR_VARIABLE err
                OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT rc EQUAL 0 OR NOT version STREQUAL VERSION)
  message(FATAL_ERROR "pkgconf --modversion bdd: '${version}' (exit ${rc}), expected ${VERSION}: ${err}")
endif()
execute_process(COMMAND ${PKGCONF} --cflags bdd RESULT_VARIABLE rc OUTPUT_VARIABLE cflags OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT rc EQUAL 0 OR NOT cflags MATCHES "-I")
  message(FATAL_ERROR "pkgconf --cflags bdd: '${cflags}' (exit ${rc})")
endif()
separate_arguments(flags UNIX_COMMAND "${cflags}")
execute_process(COMMAND ${CXX} -std=c++17 ${flags} ${CMAKE_CURRENT_LIST_DIR}/main.cpp -o ${WORK}/consumer
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building tests/consumer/main.cpp with pkgconf's flags (${cflags}) failed: ${err}")
endif()
execute_process(COMMAND ${WORK}/consumer RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT out MATCHES "breach=1")
  message(FATAL_ERROR "the pkg-config consumer ran wrong (exit ${rc}): ${out}")
endif()
message(STATUS "pkg-config consumer (bdd ${version}, ${cflags}): ${out}")
