# SPDX-License-Identifier: MIT
# Google Benchmark programs (Debian's libbenchmark-dev); built only when the library is found.
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "bdd: Google Benchmark not found; benchmarks are not built")
  return()
endif()
add_executable(bdd_benchmarks bench_detector.cpp)
target_link_libraries(bdd_benchmarks PRIVATE bdd::sim benchmark::benchmark)
target_compile_features(bdd_benchmarks PRIVATE cxx_std_17)

# The update()/floor ratio over 8 code placements of the same loops (bench_layout.cpp).
set(BDD_LAYOUT_SHIFTS 0 16 32 48 64 80 96 112)
foreach(shift IN LISTS BDD_LAYOUT_SHIFTS)
  add_executable(bdd_layout_${shift} bench_layout.cpp)
  target_compile_definitions(bdd_layout_${shift} PRIVATE BDD_LAYOUT_SHIFT=${shift})
  target_compile_options(bdd_layout_${shift} PRIVATE -fno-toplevel-reorder)
  target_link_libraries(bdd_layout_${shift} PRIVATE bdd::sim bdd_warnings benchmark::benchmark)
  target_compile_features(bdd_layout_${shift} PRIVATE cxx_std_17)
endforeach()

# Deterministic instruction counts (callgrind): a driver that runs update() N times on a known stream.
add_executable(bdd_count_driver count_driver.cpp)
target_link_libraries(bdd_count_driver PRIVATE bdd::bdd bdd_warnings)

# The harness's walks, for the same kind of count per simulated step.
add_executable(bdd_sim_count_driver sim_count_driver.cpp)
target_link_libraries(bdd_sim_count_driver PRIVATE bdd::sim bdd_warnings)
target_compile_features(bdd_sim_count_driver PRIVATE cxx_std_17)
