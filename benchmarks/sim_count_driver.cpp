// SPDX-License-Identifier: MIT
// benchmarks/sim_count_driver.cpp -- runs N units of one of the harness's walks (sim_workloads.hpp,
// 10,000 simulated steps each), for instruction counting under callgrind: the difference between
// two runs with different N is the exact cost of the extra steps, setup cancelled out.
//   bdd_sim_count_driver training|eavesdropping|detection_double|detection_q16_16 N
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "sim_workloads.hpp"

int main(int argc, char** argv) {
  const char* usage = "usage: bdd_sim_count_driver training|eavesdropping|detection_double|detection_q16_16 N\n";
  char* end = nullptr;
  const unsigned long n = argc == 3 ? std::strtoul(argv[2], &end, 10) : 0;
  if (argc != 3 || end == argv[2] || *end != '\0' || n == 0) {
    std::fputs(usage, stderr);
    return 2;
  }
  const workload::random_walk_harness h;
  const char* what = argv[1];
  double acc = 0;
  if (std::strcmp(what, "training") == 0) {
    for (unsigned long i = 0; i < n; ++i) acc += h.training(1 + i);
  } else if (std::strcmp(what, "eavesdropping") == 0) {
    for (unsigned long i = 0; i < n; ++i) acc += static_cast<double>(h.eavesdropping(1 + i));
  } else if (std::strcmp(what, "detection_double") == 0 || std::strcmp(what, "detection_q16_16") == 0) {
    const auto rq = h.detection_request(std::strcmp(what, "detection_double") == 0 ? bdd::sim::arithmetic::f64
                                                                                   : bdd::sim::arithmetic::q16_16);
    bdd::sim::rng g(3);
    for (unsigned long i = 0; i < n; ++i) acc += h.detection(rq, g) ? 1 : 0;
  } else {
    std::fprintf(stderr, "bdd_sim_count_driver: unknown walk '%s'\n%s", what, usage);
    return 2;
  }
  std::printf("%g\n", acc);
  return 0;
}
