# bdd-sim: the experiment harness's command line.
add_executable(bdd-sim bdd-sim/main.cpp bdd-sim/args.cpp)
target_link_libraries(bdd-sim PRIVATE bdd::sim bdd_warnings)
target_compile_features(bdd-sim PRIVATE cxx_std_17)
