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
# The same image with no memset or memcpy of its own: it must fail to link on those two alone.
add_executable(app_no_c_library EXCLUDE_FROM_ALL app.cpp)
target_compile_definitions(app_no_c_library PRIVATE APP_PROVIDES_NO_C_LIBRARY=1)
target_link_libraries(app_no_c_library PRIVATE bdd::bdd gcc)
target_compile_options(app_no_c_library PRIVATE -O2 -fno-exceptions -fno-rtti)
target_link_options(app_no_c_library PRIVATE -nostdlib -nostartfiles -T${CMAKE_CURRENT_SOURCE_DIR}/app.ld)
# A program linked the usual way, with the toolchain's C library and startup code: what a user's
# project does with the toolchain file and nothing else (Arm: newlib-nano, libnewlib-arm-none-eabi;
# RISC-V: picolibc, through the toolchain file's specs).
add_executable(hosted hosted.cpp)
set_target_properties(hosted PROPERTIES SUFFIX ".elf")
target_link_libraries(hosted PRIVATE bdd::bdd)
target_compile_options(hosted PRIVATE -O2 -fno-exceptions -fno-rtti -Wall -Wextra -Werror)
if(CMAKE_SYSTEM_PROCESSOR STREQUAL "arm")
  target_link_options(hosted PRIVATE --specs=nano.specs --specs=nosys.specs)
endif()
