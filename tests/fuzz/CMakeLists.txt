# SPDX-License-Identifier: MIT
# libFuzzer targets (clang only): each asserts the contract of what it drives, not only the absence of
# crashes. CTest runs each for a short fixed time from its committed seed corpus (corpus/NAME/), under
# the sanitizers the build was configured with (the asan-clang preset: address, undefined and
# float-cast-overflow). tests/fuzz/run.sh runs them for longer.
set(BDD_FUZZ_SECONDS 10 CACHE STRING "How long CTest runs each fuzz target")
foreach(target IN ITEMS detector fixed epoch readers snapshot args c_api output c_families restore)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE bdd::bdd bdd_warnings)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  if(target STREQUAL "readers" OR target STREQUAL "snapshot" OR target STREQUAL "output")
    target_link_libraries(fuzz_${target} PRIVATE bdd::sim)
  endif()
  if(target STREQUAL "args")  # the command line's parser, from the bdd-sim sources
    target_sources(fuzz_args PRIVATE ${PROJECT_SOURCE_DIR}/examples/bdd-sim/args.cpp)
    target_include_directories(fuzz_args PRIVATE ${PROJECT_SOURCE_DIR}/examples/bdd-sim)
  endif()
  if(target STREQUAL "c_api" OR target STREQUAL "c_families")  # the C interface's functions, defined in C++
    target_sources(fuzz_${target} PRIVATE ${PROJECT_SOURCE_DIR}/examples/c/bdd_c.cpp)
    target_include_directories(fuzz_${target} PRIVATE ${PROJECT_SOURCE_DIR}/examples/c)
  endif()
  if(target STREQUAL "c_families")  # and the deviation families'
    target_sources(fuzz_${target} PRIVATE ${PROJECT_SOURCE_DIR}/examples/c/bdd_c_deviation.cpp)
  endif()
  # New inputs go to a scratch folder; the committed corpus is only read.
  set(scratch ${CMAKE_CURRENT_BINARY_DIR}/new-${target})
  add_test(NAME "fuzz: ${target} for ${BDD_FUZZ_SECONDS} s from its seed corpus"
           COMMAND ${CMAKE_COMMAND} -E env UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
                   $<TARGET_FILE:fuzz_${target}> -max_total_time=${BDD_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
                   -print_final_stats=1 ${scratch} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  set_tests_properties("fuzz: ${target} for ${BDD_FUZZ_SECONDS} s from its seed corpus" PROPERTIES LABELS fuzz
                       TIMEOUT 600)
  file(MAKE_DIRECTORY ${scratch})
endforeach()
