# SPDX-License-Identifier: MIT
# A firmware project of its own (its own startup and linker script, no board of bdd's) built with
# bdd's toolchain file: the image must be this project's, not an empty one.
cmake_minimum_required(VERSION 3.21)
project(bdd_cross_consumer LANGUAGES CXX)
add_subdirectory(${BDD_SOURCE} bdd)
add_executable(app app.cpp)
set_target_properties(app PROPERTIES SUFFIX ".elf")
target_link_libraries(app PRIVATE bdd::bdd gcc)
target_compile_options(app PRIVATE -O2 -fno-exceptions -fno-rtti -Wall -Wextra -Werror)
target_link_options(app PRIVATE -nostdlib -nostartfiles -T${CMAKE_CURRENT_SOURCE_DIR}/app.ld)
