# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.21)
# cmake -DSOURCE=<bdd> -DVERSION=<x.y.z> -P check_packaging.cmake: every packaging file names the
# release's version (CMakeLists.txt's, which bdd/version.h must equal).
file(READ ${SOURCE}/meson.build meson)
if(NOT meson MATCHES "project\\('bdd', 'cpp', version : '([0-9.]+)'")
  message(FATAL_ERROR "meson.build: no project('bdd', 'cpp', version : '...') line")
endif()
if(NOT CMAKE_MATCH_1 STREQUAL VERSION)
  message(FATAL_ERROR "meson.build names version ${CMAKE_MATCH_1}, the project is ${VERSION}")
endif()
message(STATUS "meson.build: version ${VERSION}")
