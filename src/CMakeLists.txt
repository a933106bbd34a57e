# SPDX-License-Identifier: MIT
# bdd::sim -- the host-only simulation library of the experiment harness.
add_library(bdd_sim STATIC
  bdd/sim/adversary.cpp bdd/sim/agent.cpp bdd/sim/alias.cpp bdd/sim/attack.cpp bdd/sim/cartpole.cpp bdd/sim/detection.cpp
  bdd/sim/epsilon_bar.cpp bdd/sim/experiment.cpp bdd/sim/io.cpp bdd/sim/lqr.cpp bdd/sim/mdp.cpp bdd/sim/mdp_file.cpp
  bdd/sim/montecarlo.cpp bdd/sim/options.cpp bdd/sim/output_files.cpp bdd/sim/plot.cpp bdd/sim/replay.cpp bdd/sim/roc.cpp bdd/sim/shaped_monitor.cpp
  bdd/sim/snapshot_file.cpp)
add_library(bdd::sim ALIAS bdd_sim)
target_include_directories(bdd_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bdd_sim PUBLIC bdd::bdd PRIVATE bdd_warnings)
target_compile_features(bdd_sim PUBLIC cxx_std_17)
find_package(Threads REQUIRED)
target_link_libraries(bdd_sim PUBLIC Threads::Threads)
