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

namespace {

constexpr std::size_t stream_length = 1 << 16;  // fits in L1/L2 with its cells: data in cache

struct transition {
  std::uint32_t x, u, xn;
  double r;
};

template <std::size_t S, std::size_t A>
const std::vector<transition>& random_stream() {
  static const std::vector<transition> s = [] {
    std::vector<transition> out(stream_length);
    std::uint64_t z = 12345;
    for (auto& t : out) {
      z = bdd::sim::splitmix64(z);
      t = {static_cast<std::uint32_t>((z >> 8) % S), static_cast<std::uint32_t>((z >> 24) % A),
           static_cast<std::uint32_t>((z >> 40) % S), static_cast<double>((z >> 56) % 6)};
    }
    return out;
  }();
  return s;
}
// The read-modify-write dependency case: every sample hits the same cell.
const std::vector<transition>& repeated_stream() {
  static const std::vector<transition> s(stream_length, transition{5, 1, 5, 5.0});
  return s;
}

template <std::size_t S, std::size_t A>
void q_table(double (&q)[S][A]) {
  for (std::size_t x = 0; x < S; ++x) {
    for (std::size_t u = 0; u < A; ++u) q[x][u] = 4.0 + 0.01 * static_cast<double>((x * 7 + u * 3) % 17);
  }
}

template <typename Value>
std::vector<Value> rewards_of(const std::vector<transition>& s) {
  std::vector<Value> r;
  for (const auto& t : s) r.push_back(bdd::numeric_traits<Value>::from_double(t.r));
  return r;
}

// min_samples = max: the latch is never tested, so this is update() alone.
template <typename Value, std::size_t S, std::size_t A, bool Repeated, bool Latched>
void BM_update(benchmark::State& state) {
  static double q[S][A];
  q_table(q);
  auto d = std::make_unique<bdd::detector<S, A, Value>>();
  d->configure_from_double(q, 0.4, 1e6, Latched ? 0 : std::numeric_limits<std::uint64_t>::max());
  const auto& s = Repeated ? repeated_stream() : random_stream<S, A>();
  const auto r = rewards_of<Value>(s);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(d->update(s[i].x, s[i].u, r[i], s[i].xn));
    i = (i + 1) & (stream_length - 1);
    if (i == 0 && d->samples() > 4000000000ull) d->reset();  // stay far from the counter caps
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

template <typename Value, std::size_t S, std::size_t A>
void BM_check(benchmark::State& state) {
  static double q[S][A];
  q_table(q);
  auto d = std::make_unique<bdd::detector<S, A, Value>>();
  d->configure_from_double(q, 0.4, 0.3);
  const auto& s = random_stream<S, A>();
  for (const auto& t : s) d->update(t.x, t.u, bdd::numeric_traits<Value>::from_double(t.r), t.xn);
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
void BM_floor(benchmark::State& state) {
  auto d = std::make_unique<baseline::floor_loop<S, A>>();
  const auto& s = random_stream<S, A>();
  std::vector<std::int32_t> r;
  for (const auto& t : s) r.push_back(static_cast<std::int32_t>(t.r * 65536));
  std::size_t i = 0;
  for (auto _ : state) {
    d->update(s[i].x, s[i].u, r[i], s[i].xn);
    benchmark::ClobberMemory();
    i = (i + 1) & (stream_length - 1);
  }
  benchmark::DoNotOptimize(d->sum[0]);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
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
