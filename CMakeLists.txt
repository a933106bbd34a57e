# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.21)  # PROJECT_IS_TOP_LEVEL
project(bdd VERSION 0.4.0 DESCRIPTION "Bellman Deviation Detection: MITM attack detection for RL controllers"
        LANGUAGES CXX)
include(GNUInstallDirs)
# One version: the header's macros must say what the project says.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/include/bdd/version.h bdd_header_version REGEX "^#define BDD_VERSION_STRING ")
if(NOT bdd_header_version MATCHES "\"${PROJECT_VERSION}\"")
  message(FATAL_ERROR "include/bdd/version.h says ${bdd_header_version}, CMakeLists.txt ${PROJECT_VERSION}")
endif()

# ---- the library: header-only, freestanding -------------------------------------------------------
add_library(bdd INTERFACE)
add_library(bdd::bdd ALIAS bdd)
target_include_directories(bdd INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(bdd INTERFACE cxx_std_17)

# ---- bdd::c: the C interface as a static library, for projects in C --------------------------------
# The C++ side of bdd.h (c_api.hpp for the tabular families, c_deviation_api.hpp for the deviation
# ones, each in a translation unit of its own) compiled once, with this build's toolchain (a cross build gets a
# cross-compiled archive), freestanding and without exceptions or RTTI: the archive needs no C++
# runtime, so a C-only project links it with its C linker. A C++ compiler is needed at build time only.
# Built only when something links it. Not installed: an archive is per toolchain (find_package users
# compile examples/c/bdd_c.cpp and bdd_c_deviation.cpp, one line each, in their own project).
add_library(bdd_c STATIC EXCLUDE_FROM_ALL ${CMAKE_CURRENT_SOURCE_DIR}/examples/c/bdd_c.cpp
                                          ${CMAKE_CURRENT_SOURCE_DIR}/examples/c/bdd_c_deviation.cpp)
add_library(bdd::c ALIAS bdd_c)
# The headers' directory for the consumer, and C++17 for this file only: a C consumer must not inherit
# bdd::bdd's cxx_std_17 (CMake refuses a C++ feature in a directory without C++).
target_link_libraries(bdd_c PRIVATE bdd)
target_include_directories(bdd_c PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_options(bdd_c PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-exceptions -fno-rtti -ffreestanding>)
# A C-only consumer links it with its C compiler driver: its objects call nothing of the C++ runtime
# (tests/consumer/c checks the link line, and the link fails if they do).

option(BDD_BUILD_TESTS "Build the bdd test suite" ${PROJECT_IS_TOP_LEVEL})
option(BDD_BUILD_EXAMPLES "Build the bdd examples and the bdd-sim harness" ${PROJECT_IS_TOP_LEVEL})
option(BDD_BUILD_BENCHMARKS "Build the bdd benchmarks (needs Google Benchmark)" ${PROJECT_IS_TOP_LEVEL})
option(BDD_INSTALL "Generate the install and export rules" ${PROJECT_IS_TOP_LEVEL})

# Warnings as errors on the project's own targets only, never on consumers of bdd::bdd.
option(BDD_WARNINGS_AS_ERRORS "Turn warnings into errors on the project's own targets" ON)
add_library(bdd_warnings INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(bdd_warnings INTERFACE -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wshadow
                                                $<$<BOOL:${BDD_WARNINGS_AS_ERRORS}>:-Werror>)
endif()

# ---- cross-compiling: the library and the firmware example, nothing of the host's ---------------
if(CMAKE_CROSSCOMPILING AND PROJECT_IS_TOP_LEVEL)
  message(STATUS "bdd: cross-compiling for ${CMAKE_SYSTEM_PROCESSOR}: building the library and the firmware "
                 "example (ctest runs it under QEMU); bdd-sim, the host tests and the benchmarks are skipped")
  set(BDD_BUILD_TESTS OFF)
  set(BDD_BUILD_EXAMPLES OFF)
  set(BDD_BUILD_BENCHMARKS OFF)
  if(DEFINED BDD_CORE)
    enable_testing()
    add_subdirectory(examples/firmware)
  endif()
endif()
# The test suite needs doctest; without it the tests are off, with a message (not a failed configure).
if(BDD_BUILD_TESTS)
  find_package(doctest QUIET)
  if(NOT doctest_FOUND)
    message(WARNING "bdd: doctest not found (Debian: doctest-dev; toolchain/install-deps.sh installs it): "
                    "the tests are off")
    set(BDD_BUILD_TESTS OFF)
  endif()
endif()

# ---- host-only code -----------------------------------------------------------------------------
if(BDD_BUILD_EXAMPLES OR BDD_BUILD_TESTS OR BDD_BUILD_BENCHMARKS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/CMakeLists.txt)
    add_subdirectory(src)
  endif()
endif()
if(BDD_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(BDD_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/CMakeLists.txt)
  add_subdirectory(benchmarks)
endif()
if(BDD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# ---- install and export: find_package(bdd) gives bdd::bdd -----------------------------------------
if(BDD_INSTALL)
  include(CMakePackageConfigHelpers)
  install(TARGETS bdd EXPORT bddTargets)
  install(DIRECTORY include/bdd DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT bddTargets NAMESPACE bdd:: DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/bdd)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/bddConfig.cmake.in
       "@PACKAGE_INIT@\ninclude(\"\${CMAKE_CURRENT_LIST_DIR}/bddTargets.cmake\")\ncheck_required_components(bdd)\n")
  configure_package_config_file(${CMAKE_CURRENT_BINARY_DIR}/bddConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/bddConfig.cmake
                                INSTALL_DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/bdd)
  # Header-only and architecture-independent: any 32- or 64-bit consumer may use it.
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/bddConfigVersion.cmake
                                   COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)  # 0.x: a minor may break
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/bddConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/bddConfigVersion.cmake
          DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/bdd)
  # pkg-config: header-only, so one architecture-independent file under share/, relocatable (the
  # prefix is found from the file's own place).
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/bdd.pc
       "prefix=\${pcfiledir}/../..\nincludedir=\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}\n\nName: bdd\n"
       "Description: ${PROJECT_DESCRIPTION}\nVersion: ${PROJECT_VERSION}\n"
       "Cflags: -I\${includedir}\n")
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/bdd.pc DESTINATION ${CMAKE_INSTALL_DATADIR}/pkgconfig)
endif()
