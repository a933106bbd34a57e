# SPDX-License-Identifier: MIT
find_package(doctest REQUIRED)  # the root turns the tests off, with a message, where it is missing
include(doctest)

# ---- unit suites --------------------------------------------------------------------------------
# doctest's main, compiled once for the five suites that take it (each compile of it costs 5 s).
add_library(bdd_doctest_main OBJECT main.cpp)
target_link_libraries(bdd_doctest_main PRIVATE doctest::doctest)
target_compile_definitions(bdd_doctest_main PRIVATE DOCTEST_CONFIG_NO_EXCEPTIONS_BUT_WITH_ALL_ASSERTS)
set(bdd_unit_sources $<TARGET_OBJECTS:bdd_doctest_main> fixed.cpp detector.cpp sample_distribution.cpp threshold.cpp window_table.cpp epoch_detector.cpp
                     fail_closed.cpp snapshot.cpp)
# The run-time shapes against the compile-time ones: in the two layouts targets build (the default, and
# ARMv6-M's below), not in the two mixed ones. It instantiates both detectors at three shapes in every
# mode and arithmetic, so the sanitizer trees build it at -O1 (clang's tree builds the rest at -O2;
# GCC's builds everything at -O1, CMakePresets.json): it takes -O2 twice as long to build.
set(bdd_dynamic_sources dynamic_extents.cpp)
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  set_source_files_properties(dynamic_extents.cpp PROPERTIES COMPILE_OPTIONS "-O1")
endif()
add_executable(bdd_tests ${bdd_unit_sources} ${bdd_dynamic_sources})
# The deviation detectors against the tabular ones, in the two layouts targets build (this one and
# ARMv6-M's below): they add no layout-dependent code of their own. Calibration reads a detector
# through its observers only, exact in every layout, and the epoch twin runs the epoch detector's
# own banks: each built once, here.
target_sources(bdd_tests PRIVATE deviation_detector.cpp deviation_epoch_detector.cpp calibration.cpp lifecycle.cpp)
target_link_libraries(bdd_tests PRIVATE bdd::bdd doctest::doctest bdd_warnings)
target_compile_definitions(bdd_tests PRIVATE DOCTEST_CONFIG_NO_EXCEPTIONS_BUT_WITH_ALL_ASSERTS)
doctest_discover_tests(bdd_tests TEST_PREFIX "unit: " PROPERTIES LABELS unit)
# Each discovered test runs one case by name; a name doctest's filter cannot match would run nothing
# and pass. The whole binary, once, with every case, closes that hole (a property of the names: the
# release tree checks it, and the sanitizer trees do not run every case twice).
if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  add_test(NAME "unit: every test case in one run" COMMAND bdd_tests)
  # (whole-run: the sanitizer trees leave the one-run repeats out; their tests run there one by one)
  set_tests_properties("unit: every test case in one run" PROPERTIES LABELS "unit;whole-run")
endif()
add_test(NAME "unit: test names are filterable"
         COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_test_names.cmake)
set_tests_properties("unit: test names are filterable" PROPERTIES LABELS unit)
# Code that exists in one build configuration only must be tested there too: the whole library suite
# again in every other combination of the two layout switches (config.hpp). All give the same
# results; the ARMv6-M default is cells storing D itself and every sample testing its cell's cap.
# Under the sanitizers, the two layouts targets build (the host's 11 above, ARMv6-M's 00): there
# each switch runs in both settings; the mixed combinations run in the release tree.
set(bdd_layouts 00 10 01)  # BDD_FIXED_SUMS_RETURNS, BDD_FOLD_CAP_INTO_T_C
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  set(bdd_layouts 00)
endif()
foreach(layout IN LISTS bdd_layouts)
  string(SUBSTRING ${layout} 0 1 sums_returns)
  string(SUBSTRING ${layout} 1 1 fold_cap)
  set(suite bdd_tests_sums_returns${sums_returns}_fold_cap${fold_cap})
  if(layout STREQUAL "00")
    add_executable(${suite} ${bdd_unit_sources} ${bdd_dynamic_sources} deviation_detector.cpp)
  else()
    add_executable(${suite} ${bdd_unit_sources})
  endif()
  target_link_libraries(${suite} PRIVATE bdd::bdd doctest::doctest bdd_warnings)
  target_compile_definitions(${suite} PRIVATE DOCTEST_CONFIG_NO_EXCEPTIONS_BUT_WITH_ALL_ASSERTS
                                              BDD_FIXED_SUMS_RETURNS=${sums_returns} BDD_FOLD_CAP_INTO_T_C=${fold_cap})
  set(name "unit: every test case with BDD_FIXED_SUMS_RETURNS=${sums_returns} BDD_FOLD_CAP_INTO_T_C=${fold_cap}")
  if(layout STREQUAL "00")
    string(APPEND name " (the ARMv6-M configuration)")
  endif()
  add_test(NAME "${name}" COMMAND ${suite})
  set_tests_properties("${name}" PROPERTIES LABELS unit)
endforeach()

# ---- libFuzzer targets (clang; the asan-clang preset turns them on) ---------------------------------
option(BDD_BUILD_FUZZERS "Build the libFuzzer targets and run each briefly in CTest (needs clang)" OFF)
if(BDD_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# ---- the C interface: a C99 program (warnings as errors) against the C++ API -------------------------
enable_language(C)
add_library(bdd_c_example OBJECT ${PROJECT_SOURCE_DIR}/examples/c/example.c ${PROJECT_SOURCE_DIR}/examples/c/deviation_example.c)
target_link_libraries(bdd_c_example PRIVATE bdd::bdd)
set_target_properties(bdd_c_example PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(bdd_c_example PRIVATE -Wall -Wextra -Wpedantic -Werror)
add_executable(bdd_c_api_tests $<TARGET_OBJECTS:bdd_doctest_main> c_api/c_api.cpp c_api/deviation_c_api.cpp
                               ${PROJECT_SOURCE_DIR}/examples/c/bdd_c.cpp ${PROJECT_SOURCE_DIR}/examples/c/bdd_c_deviation.cpp
                               $<TARGET_OBJECTS:bdd_c_example>)
target_include_directories(bdd_c_api_tests PRIVATE ${PROJECT_SOURCE_DIR}/examples/c)
target_link_libraries(bdd_c_api_tests PRIVATE bdd::bdd doctest::doctest bdd_warnings)
target_compile_definitions(bdd_c_api_tests PRIVATE DOCTEST_CONFIG_NO_EXCEPTIONS_BUT_WITH_ALL_ASSERTS)
add_test(NAME "unit: the C interface (C99 example against the C++ API)" COMMAND bdd_c_api_tests)
set_tests_properties("unit: the C interface (C99 example against the C++ API)" PROPERTIES LABELS unit)
add_test(NAME "C API: every C function is written out in bdd.h and defined"
         COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DBINARY=$<TARGET_FILE:bdd_c_api_tests>
                 -DHEADER=${PROJECT_SOURCE_DIR}/include/bdd/bdd.h -P ${CMAKE_CURRENT_SOURCE_DIR}/check_c_prototypes.cmake)
set_tests_properties("C API: every C function is written out in bdd.h and defined" PROPERTIES LABELS unit)
# bdd.h alone, as strict C99 and freestanding
add_test(NAME "freestanding: bdd/bdd.h as C99"
         COMMAND ${CMAKE_C_COMPILER} -std=c99 -ffreestanding -fsyntax-only -Wall -Wextra -Wpedantic -Werror
                 -I${PROJECT_SOURCE_DIR}/include -x c ${PROJECT_SOURCE_DIR}/include/bdd/bdd.h)
set_tests_properties("freestanding: bdd/bdd.h as C99" PROPERTIES LABELS freestanding)

# ---- the simulation library ------------------------------------------------------------------------
if(TARGET bdd_sim)
  add_executable(bdd_sim_tests main.cpp sim/mdp.cpp sim/mdp_file.cpp sim/experiment.cpp sim/io.cpp sim/lqr.cpp sim/cartpole.cpp
                               sim/roc.cpp sim/snapshot_file.cpp)
  target_link_libraries(bdd_sim_tests PRIVATE bdd::sim doctest::doctest bdd_warnings)
  target_compile_definitions(bdd_sim_tests PRIVATE BDD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  doctest_discover_tests(bdd_sim_tests TEST_PREFIX "sim: " PROPERTIES LABELS sim)
  add_test(NAME "sim: every test case in one run" COMMAND bdd_sim_tests)
  set_tests_properties("sim: every test case in one run" PROPERTIES LABELS "sim;whole-run")
  add_executable(bdd_output_signals sim/output_signals.cpp)
  target_link_libraries(bdd_output_signals PRIVATE bdd::sim bdd_warnings)
  add_test(NAME "sim: a run ended by SIGINT - SIGTERM or SIGHUP leaves no temporaries"
           COMMAND bdd_output_signals ${CMAKE_CURRENT_BINARY_DIR}/output-signals)
  set_tests_properties("sim: a run ended by SIGINT - SIGTERM or SIGHUP leaves no temporaries" PROPERTIES LABELS sim)
endif()
if(TARGET bdd-sim)
  add_test(NAME "cli: bdd-sim end to end"
           COMMAND ${CMAKE_COMMAND} -DSIM=$<TARGET_FILE:bdd-sim> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli
                   -DSOURCE=${PROJECT_SOURCE_DIR} -DCC=${CMAKE_C_COMPILER} -DCXX=${CMAKE_CXX_COMPILER}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/sim/cli.cmake)
  set_tests_properties("cli: bdd-sim end to end" PROPERTIES LABELS sim)
  find_program(BDD_PYTHON3 python3)
  set(python_arg "")
  if(BDD_PYTHON3)
    set(python_arg -DPYTHON=${BDD_PYTHON3})
  endif()
  add_test(NAME "cli: the standard benchmarks (FrozenLake - CliffWalking - Taxi) run end to end"
           COMMAND ${CMAKE_COMMAND} -DSIM=$<TARGET_FILE:bdd-sim> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/standard-mdps
                   -DSOURCE=${PROJECT_SOURCE_DIR} ${python_arg} -P ${CMAKE_CURRENT_SOURCE_DIR}/sim/standard_mdps.cmake)
  set_tests_properties("cli: the standard benchmarks (FrozenLake - CliffWalking - Taxi) run end to end" PROPERTIES
                       LABELS sim)
  find_program(BDD_GNU_PARALLEL parallel)
  if(BDD_GNU_PARALLEL)
    add_test(NAME "cli: a grid in 4 shards under GNU parallel merges to the unsharded files"
             COMMAND ${CMAKE_COMMAND} -DSIM=$<TARGET_FILE:bdd-sim>
                     -DSCRIPT=${PROJECT_SOURCE_DIR}/examples/cluster/sharded-heatmap.sh
                     -DWORK=${CMAKE_CURRENT_BINARY_DIR}/parallel-shards -P ${CMAKE_CURRENT_SOURCE_DIR}/sim/parallel_shards.cmake)
    set_tests_properties("cli: a grid in 4 shards under GNU parallel merges to the unsharded files" PROPERTIES
                         LABELS sim)
  else()
    message(WARNING "GNU parallel not found (toolchain/install-deps.sh installs it): the sharding test is off")
  endif()
endif()

# ---- the usage snippet in README.md is compiled and run --------------------------------------------
set(readme ${PROJECT_SOURCE_DIR}/README.md)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${readme})
file(READ ${readme} readme_text)
string(REGEX MATCH "<!-- usage-snippet -->[ \n]*```cpp\n(.*)\n```[ \n]*<!-- /usage-snippet -->" _ "${readme_text}")
if(NOT CMAKE_MATCH_1)
  message(FATAL_ERROR "README.md has no <!-- usage-snippet --> ```cpp block")
endif()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/readme_usage.cpp "${CMAKE_MATCH_1}\n")
add_executable(bdd_readme_usage ${CMAKE_CURRENT_BINARY_DIR}/readme_usage.cpp)
target_link_libraries(bdd_readme_usage PRIVATE bdd::bdd bdd_warnings)
add_test(NAME "readme: usage snippet runs" COMMAND bdd_readme_usage)
set_tests_properties("readme: usage snippet runs" PROPERTIES LABELS unit)

# ---- freestanding: every public header compiles alone, without the hosted library ----------------
file(GLOB_RECURSE public_headers RELATIVE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/include/bdd/*.hpp)
foreach(header IN LISTS public_headers)
  add_test(NAME "freestanding: ${header}"
           COMMAND ${CMAKE_CXX_COMPILER} -std=c++17 -ffreestanding -fno-exceptions -fno-rtti -fsyntax-only
                   -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wshadow -Werror
                   -I${PROJECT_SOURCE_DIR}/include -x c++ ${PROJECT_SOURCE_DIR}/include/${header})
  set_tests_properties("freestanding: ${header}" PROPERTIES LABELS freestanding)
endforeach()
add_test(NAME "freestanding: the includes of include/bdd form a DAG, and bdd/detector.hpp parses no epoch machinery"
         COMMAND ${CMAKE_COMMAND} -DDIR=${PROJECT_SOURCE_DIR}/include -P ${CMAKE_CURRENT_SOURCE_DIR}/check_include_graph.cmake)
set_tests_properties("freestanding: the includes of include/bdd form a DAG, and bdd/detector.hpp parses no epoch machinery"
                     PROPERTIES LABELS freestanding)
add_test(NAME "freestanding: no hosted header is included"
         COMMAND ${CMAKE_COMMAND} -DDIR=${PROJECT_SOURCE_DIR}/include -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.cmake)
set_tests_properties("freestanding: no hosted header is included" PROPERTIES LABELS freestanding)

# ---- what must not compile: a compile-time shape beyond what the layout's offsets can address, a constant size of none
add_test(NAME "freestanding: a compile-time epoch detector over 4 GiB does not compile"
         COMMAND ${CMAKE_CXX_COMPILER} -std=c++17 -fsyntax-only -I${PROJECT_SOURCE_DIR}/include
                 ${CMAKE_CURRENT_SOURCE_DIR}/must_not_compile/epoch_detector_over_4_gib.cpp)
# The message itself, not the exit status: a file that failed for another reason would pass otherwise.
set_tests_properties("freestanding: a compile-time epoch detector over 4 GiB does not compile"
                     PROPERTIES LABELS freestanding PASS_REGULAR_EXPRESSION "a bank's distance from the primary's is 32 bits")
add_test(NAME "freestanding: the constant snapshot size of a run-time shape does not compile"
         COMMAND ${CMAKE_CXX_COMPILER} -std=c++17 -fsyntax-only -I${PROJECT_SOURCE_DIR}/include
                 ${CMAKE_CURRENT_SOURCE_DIR}/must_not_compile/run_time_shape_constant_snapshot_size.cpp)
set_tests_properties("freestanding: the constant snapshot size of a run-time shape does not compile"
                     PROPERTIES LABELS freestanding PASS_REGULAR_EXPRESSION "a run-time shape's snapshot size is snapshot_size")

# ---- warnings: every public template instantiated, g++ and clang++, host and both Cortex-M targets --
add_test(NAME "warnings: every public template compiles warning-free with g++ and clang++, host and Cortex-M"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_warnings.sh ${PROJECT_SOURCE_DIR})
# COST (seconds, as measured): ctest -j starts the long tests first, so that the short ones fill the
# other core meanwhile instead of one long test running alone at the end.
set_tests_properties("warnings: every public template compiles warning-free with g++ and clang++, host and Cortex-M"
                     PROPERTIES LABELS freestanding COST 160)

# ---- no heap, no exceptions: the symbols of a freestanding instantiation ---------------------------
add_library(bdd_freestanding_object OBJECT freestanding_instantiation.cpp)
target_link_libraries(bdd_freestanding_object PRIVATE bdd::bdd bdd_warnings)
target_compile_options(bdd_freestanding_object PRIVATE -ffreestanding -fno-exceptions -fno-rtti -O2)
add_test(NAME "freestanding: no heap or exception symbols"
         COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} "-DOBJECTS=$<TARGET_OBJECTS:bdd_freestanding_object>"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.cmake)
set_tests_properties("freestanding: no heap or exception symbols" PROPERTIES LABELS freestanding)

# ---- the layout macros select an inline namespace: mismatched translation units fail to link -------
add_test(NAME "freestanding: units built with different layout macros fail to link"
         COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/layout
                 -DINCLUDE=${PROJECT_SOURCE_DIR}/include -DWORK=${CMAKE_CURRENT_BINARY_DIR}/layout_link
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layout_link.cmake)
set_tests_properties("freestanding: units built with different layout macros fail to link" PROPERTIES LABELS freestanding)

# ---- a C-only project: bdd::c through add_subdirectory and FetchContent ------------------------------
foreach(mode add_subdirectory fetchcontent)
  add_test(NAME "consumer: a C-only project links bdd::c, ${mode}"
           COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DBDD_SOURCE=${PROJECT_SOURCE_DIR} -DCC=${CMAKE_C_COMPILER}
                   -DCXX=${CMAKE_CXX_COMPILER} -DGENERATOR=${CMAKE_GENERATOR}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/c-consumer-${mode} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/c/run.cmake)
  set_tests_properties("consumer: a C-only project links bdd::c, ${mode}" PROPERTIES LABELS consumer)
endforeach()

# ---- pkg-config from an install prefix, and Meson projects with bdd as a subproject -------------------
find_program(BDD_PKGCONF NAMES pkgconf pkg-config)
if(BDD_PKGCONF)
  add_test(NAME "consumer: pkg-config from an installed prefix"
           COMMAND ${CMAKE_COMMAND} -DBDD_BUILD=${PROJECT_BINARY_DIR} -DPKGCONF=${BDD_PKGCONF} -DCXX=${CMAKE_CXX_COMPILER}
                   -DVERSION=${PROJECT_VERSION} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer-pkgconfig
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/pkgconfig.cmake)
  set_tests_properties("consumer: pkg-config from an installed prefix" PROPERTIES LABELS consumer)
else()
  message(WARNING "pkgconf not found (toolchain/install-deps.sh installs it): the pkg-config test is off")
endif()
find_program(BDD_MESON meson)
if(BDD_MESON)
  add_test(NAME "consumer: Meson projects in C++ and in C with bdd as a subproject"
           COMMAND ${CMAKE_COMMAND} -E env CXX=${CMAKE_CXX_COMPILER} CC=${CMAKE_C_COMPILER}
                   ${CMAKE_COMMAND} -DMESON=${BDD_MESON} -DBDD_SOURCE=${PROJECT_SOURCE_DIR}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer-meson -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/meson.cmake)
  set_tests_properties("consumer: Meson projects in C++ and in C with bdd as a subproject" PROPERTIES LABELS consumer)
else()
  message(WARNING "meson not found (toolchain/install-deps.sh installs it): the Meson test is off")
endif()
# The packaging files name the release's version
# PlatformIO, Zephyr, vcpkg and Conan are not installable here: their manifests are parsed and their
# builds emulated from the tools' rules (tests/check_packages.py says how far); meson is the real one.
add_test(NAME "consumer: the package manifests (meson, PlatformIO, Zephyr, vcpkg, Conan) name the version and build"
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_packages.py ${PROJECT_SOURCE_DIR} ${PROJECT_VERSION}
                 ${CMAKE_CURRENT_BINARY_DIR}/packages ${CMAKE_COMMAND} ${CMAKE_C_COMPILER} ${CMAKE_CXX_COMPILER})
set_tests_properties("consumer: the package manifests (meson, PlatformIO, Zephyr, vcpkg, Conan) name the version and build"
                     PROPERTIES LABELS consumer COST 30)

# ---- CMake consumers: find_package from an install prefix, add_subdirectory, FetchContent ----------
foreach(mode find_package add_subdirectory fetchcontent)
  add_test(NAME "consumer: ${mode}"
           COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DBDD_SOURCE=${PROJECT_SOURCE_DIR}
                   -DBDD_BUILD=${PROJECT_BINARY_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer-${mode}
                   -DCXX=${CMAKE_CXX_COMPILER} -DGENERATOR=${CMAKE_GENERATOR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
  set_tests_properties("consumer: ${mode}" PROPERTIES LABELS consumer)
endforeach()

# ---- firmware: cross-built for Cortex-M4F and Cortex-M0+, run under QEMU -------------------------
# The QEMU plugin that counts the firmware's instructions is a host library.
add_library(bdd_qemu_icount MODULE ${PROJECT_SOURCE_DIR}/toolchain/qemu/icount_plugin.cpp)
set_target_properties(bdd_qemu_icount PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden)
target_compile_features(bdd_qemu_icount PRIVATE cxx_std_17)
foreach(target arm-cortex-m4f arm-cortex-m0plus riscv-rv32imac)
  if(target MATCHES "^riscv")
    set(tools "riscv64-unknown-elf-g++;qemu-system-riscv32")
  else()
    set(tools "arm-none-eabi-g++;qemu-system-arm")
  endif()
  add_test(NAME "firmware: ${target}"
           COMMAND ${CMAKE_COMMAND} -DTOOLCHAIN=${PROJECT_SOURCE_DIR}/toolchain/${target}.cmake "-DTOOLS=${tools}"
                   -DPLUGIN=$<TARGET_FILE:bdd_qemu_icount>
                   -DSOURCE=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/firmware-${target}
                   -DGENERATOR=${CMAKE_GENERATOR} -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware.cmake)
  set_tests_properties("firmware: ${target}" PROPERTIES LABELS firmware TIMEOUT 600 COST 40)
endforeach()

# The toolchain files serve a project of its own: its own startup and linker script, bdd::bdd linked.
find_program(BDD_ARM_READELF_FOR_TESTS arm-none-eabi-readelf)
find_program(BDD_RISCV_READELF_FOR_TESTS riscv64-unknown-elf-readelf)
foreach(target arm-cortex-m4f arm-cortex-m0plus riscv-rv32imac)
  set(readelf ${BDD_ARM_READELF_FOR_TESTS})
  if(target MATCHES "^riscv")
    set(readelf ${BDD_RISCV_READELF_FOR_TESTS})
  endif()
  add_test(NAME "consumer: a firmware project of its own with toolchain/${target}.cmake"
           COMMAND ${CMAKE_COMMAND} -DTOOLCHAIN=${PROJECT_SOURCE_DIR}/toolchain/${target}.cmake
                   -DBDD_SOURCE=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cross-consumer-${target}
                   -DGENERATOR=${CMAKE_GENERATOR} -DREADELF=${readelf}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/cross/run.cmake)
  set_tests_properties("consumer: a firmware project of its own with toolchain/${target}.cmake" PROPERTIES
                       LABELS firmware)
endforeach()

# A user's own C project on RV32 with the toolchain file's QEMU virt option: printf over semihosting,
# the virt memory map, an exit that ends QEMU with main's status, the C interface from bdd::c.
find_program(BDD_QEMU_RISCV32_FOR_TESTS qemu-system-riscv32)
add_test(NAME "consumer: a C project of its own on RV32 under QEMU virt (printf, exit status, bdd::c)"
         COMMAND ${CMAKE_COMMAND} -DMODE=add_subdirectory -DBDD_SOURCE=${PROJECT_SOURCE_DIR}
                 -DTOOLCHAIN=${PROJECT_SOURCE_DIR}/toolchain/riscv-rv32imac.cmake -DCONFIG=-DBDD_RISCV_QEMU_VIRT=ON
                 -DCC=riscv64-unknown-elf-gcc -DGENERATOR=${CMAKE_GENERATOR}
                 "-DRUNNER=${BDD_QEMU_RISCV32_FOR_TESTS};-M;virt;-nographic;-bios;none;-semihosting-config;enable=on,target=native;-kernel"
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/c-consumer-rv32-virt -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/c/run.cmake)
set_tests_properties("consumer: a C project of its own on RV32 under QEMU virt (printf, exit status, bdd::c)"
                     PROPERTIES LABELS firmware)

# The root configures without doctest (tests off, with a message) and cross-builds with a toolchain file.
foreach(mode no-doctest cross)
  add_test(NAME "consumer: the repository root, ${mode}"
           COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/root-${mode}
                   -DGENERATOR=${CMAKE_GENERATOR} -DMODE=${mode} -P ${CMAKE_CURRENT_SOURCE_DIR}/root_configurations.cmake)
  set_tests_properties("consumer: the repository root, ${mode}" PROPERTIES LABELS consumer TIMEOUT 600 COST 30)
endforeach()

# ---- the firmware's committed data headers are what the host generator writes today ---------------
if(TARGET make_firmware_data AND TARGET bdd-sim)
  add_test(NAME "firmware: committed data matches the generator"
           COMMAND ${CMAKE_COMMAND} -DGEN=$<TARGET_FILE:make_firmware_data> -DSIM=$<TARGET_FILE:bdd-sim>
                   -DDATA=${PROJECT_SOURCE_DIR}/examples/firmware -DWORK=${CMAKE_CURRENT_BINARY_DIR}/firmware-data
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware_data.cmake)
  set_tests_properties("firmware: committed data matches the generator" PROPERTIES LABELS sim)
endif()

# ---- deterministic instruction counts of the hot path (callgrind) -----------------------------------
find_program(BDD_VALGRIND valgrind)
function(bdd_count_test name driver script)
  if(TARGET ${driver} AND BDD_VALGRIND)
    add_test(NAME "counts: ${name}"
             COMMAND ${CMAKE_COMMAND} -DVALGRIND=${BDD_VALGRIND} -DDRIVER=$<TARGET_FILE:${driver}>
                     -DBOUNDS=${PROJECT_SOURCE_DIR}/benchmarks/instruction_bounds.cmake
                     -DDOC=${PROJECT_SOURCE_DIR}/docs/cost.md -P ${PROJECT_SOURCE_DIR}/benchmarks/${script})
    set_tests_properties("counts: ${name}" PROPERTIES LABELS counts)
  endif()
endfunction()
bdd_count_test("x86-64 instructions per update() and per check() cell" bdd_count_driver instruction_counts.cmake)
bdd_count_test("x86-64 instructions per simulated step of the harness" bdd_sim_count_driver sim_instruction_counts.cmake)

# ---- the benchmarks time what they name (a run, not a timing) ----------------------------------------
# Each update()/check() loop skips with an error when its detector refused the configuration or a
# sample (it would time the refusal path, as the Q16.16 loops once did); this fails CI on that.
foreach(bench IN ITEMS bdd_benchmarks bdd_layout_0)
  if(TARGET ${bench})
    set(name "bench: ${bench} runs every loop on a configured detector, no sample refused (untimed)")
    add_test(NAME "${name}" COMMAND ${bench} --benchmark_min_time=0.0001 --benchmark_filter=^[^s])
    set_tests_properties("${name}" PROPERTIES LABELS bench FAIL_REGULAR_EXPRESSION "ERROR OCCURRED")
  endif()
endforeach()

# ---- license: LICENSE is MIT and every hand-written source file says so -----------------------------
add_test(NAME "lint: every source file carries SPDX-License-Identifier: MIT"
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_license.cmake)
set_tests_properties("lint: every source file carries SPDX-License-Identifier: MIT" PROPERTIES LABELS lint)

# ---- coding rules: what docs/coding-rules.md says the library follows, and its named deviations --------
add_test(NAME "lint: the library follows docs/coding-rules.md"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_coding_rules.sh ${PROJECT_SOURCE_DIR})
set_tests_properties("lint: the library follows docs/coding-rules.md" PROPERTIES LABELS lint)
add_test(NAME "lint: docs and comments describe the code as it is (no history)"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_history.sh)
set_tests_properties("lint: docs and comments describe the code as it is (no history)" PROPERTIES LABELS lint)

find_program(BDD_PYTHON3 python3)
if(BDD_PYTHON3)
  add_test(NAME "lint: docs/cost.md's generated sections are rewritten in place and a missing one is refused"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_write_section.sh)
  set_tests_properties("lint: docs/cost.md's generated sections are rewritten in place and a missing one is refused"
                       PROPERTIES LABELS lint)
endif()

# ---- static analysis: clang-tidy (.clang-tidy's checks) and cppcheck over the library and src/ ------
find_program(BDD_CLANG_TIDY clang-tidy)
find_program(BDD_CPPCHECK cppcheck)
# (once, in the release tree: the analysis reads the sources, not the build, and costs a minute)
if(BDD_CLANG_TIDY AND BDD_CPPCHECK AND NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  add_test(NAME "lint: clang-tidy and cppcheck find nothing"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/static-analysis.sh)
  set_tests_properties("lint: clang-tidy and cppcheck find nothing" PROPERTIES LABELS lint COST 200)
endif()

# ---- MISRA C:2012 over the C interface: every finding a documented deviation ------------------------
if(BDD_CPPCHECK)
  add_test(NAME "lint: MISRA C:2012 over bdd.h and the C example, every finding a documented deviation"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_misra.sh ${BDD_CPPCHECK})
  set_tests_properties("lint: MISRA C:2012 over bdd.h and the C example, every finding a documented deviation"
                       PROPERTIES LABELS lint)
endif()

# ---- formatting: the committed .clang-format holds for every hand-written source -------------------
find_program(BDD_CLANG_FORMAT clang-format)
if(BDD_CLANG_FORMAT)
  add_test(NAME "lint: clang-format"
           COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${BDD_CLANG_FORMAT} -DROOT=${PROJECT_SOURCE_DIR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_format.cmake)
  set_tests_properties("lint: clang-format" PROPERTIES LABELS lint)
endif()
