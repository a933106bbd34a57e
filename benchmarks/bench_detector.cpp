// SPDX-License-Identifier: MIT
// benchmarks/bench_detector.cpp -- per-sample cost of bdd::detector::update and check, the latched
// path, sample_distribution::observe, against the naive baseline and the floor; and the harness's
// cost per simulated step. Run: build/default/benchmarks/bdd_benchmarks
#include <benchmark/benchmark.h>

#include <bdd/detector.hpp>
#include <bdd/sample_distribution.hpp>
#include <bdd/sim/experiment.hpp>
#include <bdd/sim/mdp.hpp>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "baselines.hpp"
#include "sim_workloads.hpp"
#include "streams.hpp"
#include "update_loops.hpp"

namespace {

using namespace streams;
using loops::BM_floor;
using loops::BM_update;

template <typename Value, std::size_t S, std::size_t A>
void BM_check(benchmark::State& state) {
  static double q[S][A];
  q_table(q);
  auto d = std::make_unique<bdd::detector<S, A, Value>>();
  if (d->configure_from_double(q, 0.4, 0.3) != bdd::status::ok) {
    state.SkipWithError("configure_from_double refused the benchmark's configuration");
    return;
  }
  const auto& s = random_stream<S, A>();
  // refusals are counted and tested below, once
  for (const auto& t : s) (void)d->update(t.x, t.u, bdd::numeric_traits<Value>::from_double(t.r), t.xn);
  if (d->rejected() != 0) {
    state.SkipWithError("update() refused samples: check() would see fewer than the stream's");
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(d->check());
  state.counters["ns_per_cell"] = benchmark::Counter(static_cast<double>(state.iterations() * S * A),
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

template <std::size_t S, std::size_t A>
void BM_naive_update(benchmark::State& state) {
  auto d = std::make_unique<baseline::naive_detector<S, A>>();
  q_table(d->q);
  d->gamma = 0.4;
  d->bound = 1e6;
  const auto& s = random_stream<S, A>();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(d->update(s[i].x, s[i].u, s[i].r, s[i].xn));
    i = (i + 1) & (stream_length - 1);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

template <std::size_t S, std::size_t A>
void BM_naive_check(benchmark::State& state) {
  auto d = std::make_unique<baseline::naive_detector<S, A>>();
  q_table(d->q);
  d->gamma = 0.4;
  d->bound = 0.3;
  for (const auto& t : random_stream<S, A>()) d->update(t.x, t.u, t.r, t.xn);
  for (auto _ : state) benchmark::DoNotOptimize(d->check());
  state.counters["ns_per_cell"] = benchmark::Counter(static_cast<double>(state.iterations() * S * A),
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

template <std::size_t S, std::size_t A>
void BM_observe(benchmark::State& state) {
  auto f = std::make_unique<bdd::sample_distribution<S, A>>();
  const auto& s = random_stream<S, A>();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f->observe(s[i].x, s[i].u, s[i].xn));
    i = (i + 1) & (stream_length - 1);
    if (i == 0 && f->observed() > 4000000000ull) f->reset();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

// ---- the harness: ns per simulated step --------------------------------------------------------
const workload::random_walk_harness& harness() {
  static const workload::random_walk_harness h;
  return h;
}
void BM_sim_training(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(harness().training(1));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * workload::steps_per_unit));
}
void BM_sim_eavesdropping(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(harness().eavesdropping(2));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * workload::steps_per_unit));
}
template <bdd::sim::arithmetic Arith>
void BM_sim_detection(benchmark::State& state) {
  const auto rq = harness().detection_request(Arith);
  bdd::sim::rng g(3);
  for (auto _ : state) benchmark::DoNotOptimize(harness().detection(rq, g));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * workload::steps_per_unit));
}

}  // namespace

using bdd::q16_16;
#define BDD_UPDATE_BENCHES(Value)                                                                 \
  BENCHMARK(BM_update<Value, 11, 3, false, false>)->Name("update/" #Value "/11x3/random");        \
  BENCHMARK(BM_update<Value, 11, 3, true, false>)->Name("update/" #Value "/11x3/repeated");       \
  BENCHMARK(BM_update<Value, 64, 8, false, false>)->Name("update/" #Value "/64x8/random");        \
  BENCHMARK(BM_update<Value, 256, 16, false, false>)->Name("update/" #Value "/256x16/random");    \
  BENCHMARK(BM_update<Value, 11, 3, false, true>)->Name("latched_update/" #Value "/11x3/random"); \
  BENCHMARK(BM_check<Value, 11, 3>)->Name("check/" #Value "/11x3");                               \
  BENCHMARK(BM_check<Value, 256, 16>)->Name("check/" #Value "/256x16");
BDD_UPDATE_BENCHES(q16_16)
BDD_UPDATE_BENCHES(float)
BDD_UPDATE_BENCHES(double)
BENCHMARK(BM_naive_update<11, 3>)->Name("naive_update/double/11x3/random");
BENCHMARK(BM_naive_update<256, 16>)->Name("naive_update/double/256x16/random");
BENCHMARK(BM_naive_check<11, 3>)->Name("naive_check/double/11x3");
BENCHMARK(BM_floor<11, 3>)->Name("floor/int64/11x3/random");
BENCHMARK(BM_floor<256, 16>)->Name("floor/int64/256x16/random");
BENCHMARK(BM_observe<11, 3>)->Name("observe/11x3/random");
BENCHMARK(BM_observe<256, 16>)->Name("observe/256x16/random");
BENCHMARK(BM_sim_training)->Name("sim/training_step")->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_sim_eavesdropping)->Name("sim/eavesdropping_step")->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_sim_detection<bdd::sim::arithmetic::f64>)
    ->Name("sim/detection_step/double")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_sim_detection<bdd::sim::arithmetic::q16_16>)
    ->Name("sim/detection_step/q16_16")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
