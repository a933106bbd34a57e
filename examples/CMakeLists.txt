# SPDX-License-Identifier: MIT
# bdd-sim: the experiment harness's command line.
add_executable(bdd-sim bdd-sim/main.cpp bdd-sim/args.cpp bdd-sim/common.cpp bdd-sim/single.cpp bdd-sim/heatmap.cpp
                       bdd-sim/theory.cpp bdd-sim/delay.cpp bdd-sim/roc.cpp bdd-sim/min_samples.cpp bdd-sim/epsilon.cpp bdd-sim/replay.cpp bdd-sim/train.cpp
                       bdd-sim/snapshot.cpp bdd-sim/mdp.cpp)
target_link_libraries(bdd-sim PRIVATE bdd::sim bdd_warnings)
target_compile_features(bdd-sim PRIVATE cxx_std_17)

# Host generator of the firmware example's data (examples/firmware/*.hpp); a test checks that the
# committed headers are what it writes today.
add_executable(make_firmware_data firmware/make_data.cpp)
target_link_libraries(make_firmware_data PRIVATE bdd::sim bdd_warnings)
