# SPDX-License-Identifier: MIT
# bdd::sim -- the host-only simulation library of the experiment harness.
add_library(bdd_sim STATIC
  bdd/sim/adversary.cpp bdd/sim/agent.cpp bdd/sim/alias.cpp bdd/sim/attack.cpp bdd/sim/detection.cpp
  bdd/sim/epsilon_bar.cpp bdd/sim/experiment.cpp bdd/sim/io.cpp bdd/sim/mdp.cpp bdd/sim/mdp_file.cpp
  bdd/sim/montecarlo.cpp bdd/sim/options.cpp bdd/sim/plot.cpp bdd/sim/replay.cpp bdd/sim/shaped_monitor.cpp
  bdd/sim/shaped_monitor_paper.cpp bdd/sim/shaped_monitor_sequential.cpp bdd/sim/shaped_monitor_epoch.cpp
  bdd/sim/snapshot_file.cpp)
add_library(bdd::sim ALIAS bdd_sim)
target_include_directories(bdd_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bdd_sim PUBLIC bdd::bdd PRIVATE bdd_warnings)
target_compile_features(bdd_sim PUBLIC cxx_std_17)
# The shaped monitors instantiate the detectors for ~80 shapes x 3 arithmetics x 3 kinds. They run
# replay and the simulation of MDPs other than the random walk (whose 11x3 detector is inlined into
# its loop): -O1 keeps the build short.
# Under the sanitizers (instrumentation and -g make these ~240 s of one core each at -O1) they build
# at -O0 with line tables only, about half of that; what runs through them there is small. GCC's
# instrumentation still makes that 123 s each, against 45 s without it: the GCC sanitizer tree builds
# them uninstrumented, and the clang sanitizer tree instruments them (so that .ci/run stays near 30 min).
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  set(bdd_shaped_monitor_options "-O0;-g1")
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    list(APPEND bdd_shaped_monitor_options "-fno-sanitize=all")
  endif()
else()
  set(bdd_shaped_monitor_options "-O1")
endif()
set_source_files_properties(bdd/sim/shaped_monitor_paper.cpp bdd/sim/shaped_monitor_sequential.cpp
  bdd/sim/shaped_monitor_epoch.cpp PROPERTIES COMPILE_OPTIONS "${bdd_shaped_monitor_options}")
find_package(Threads REQUIRED)
target_link_libraries(bdd_sim PUBLIC Threads::Threads)
