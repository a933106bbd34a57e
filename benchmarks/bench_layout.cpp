// SPDX-License-Identifier: MIT
// benchmarks/bench_layout.cpp -- the update()/floor ratio over code placements. CMake builds this
// file 8 times with BDD_LAYOUT_SHIFT = 0, 16, ..., 112 bytes of padding ahead of everything it
// compiles: the timed loops (update_loops.hpp) are the same instructions in every build, only their
// addresses differ. On the development VM the same Q16.16 update() loop ran 1.13 to 1.36 times the
// floor by placement alone (one interleaved run), so the ratio from one build is one draw;
// benchmarks/run.sh runs all 8 and reports the spread.
#ifndef BDD_LAYOUT_SHIFT
#error "build with -DBDD_LAYOUT_SHIFT=<bytes> (benchmarks/CMakeLists.txt does)"
#endif
#define BDD_LAYOUT_STR2(x) #x
#define BDD_LAYOUT_STR(x) BDD_LAYOUT_STR2(x)
// With -fno-toplevel-reorder the functions below are emitted after this, in order.
__asm__(".text\n.p2align 6\n.skip " BDD_LAYOUT_STR(BDD_LAYOUT_SHIFT) ", 0x90");

#include "update_loops.hpp"

BENCHMARK(loops::BM_floor<11, 3>)->Name("floor/int64/11x3/random");
BENCHMARK(loops::BM_floor<11, 3, baseline::validated_floor_loop<11, 3>>)->Name("validated_floor/int64/11x3/random");
BENCHMARK(loops::BM_update<bdd::q16_16, 11, 3, false, false>)->Name("update/q16_16/11x3/random");
BENCHMARK(loops::BM_update<float, 11, 3, false, false>)->Name("update/float/11x3/random");
BENCHMARK(loops::BM_update<double, 11, 3, false, false>)->Name("update/double/11x3/random");
// The armed path, the steady state of a deployed monitor, measured against the floor.
BENCHMARK(loops::BM_update<bdd::q16_16, 11, 3, false, true>)->Name("latched_update/q16_16/11x3/random");
BENCHMARK_MAIN();
