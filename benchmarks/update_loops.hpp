// SPDX-License-Identifier: MIT
// benchmarks/update_loops.hpp -- the two timed loops the update()/floor ratio comes from: detector::
// update and the floor (floor_model.hpp) over the same stream, each inlined into its benchmark loop
// as a control loop would inline them. Shared by bench_detector.cpp and the code-placement sweep
// (bench_layout.cpp), so both time exactly these loops.
#ifndef BDD_BENCHMARKS_UPDATE_LOOPS_HPP
#define BDD_BENCHMARKS_UPDATE_LOOPS_HPP

#include <benchmark/benchmark.h>

#include <bdd/detector.hpp>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <type_traits>
#include <vector>

#include "floor_model.hpp"
#include "streams.hpp"

namespace loops {

using namespace streams;

// Once per pass over the stream, in every timed loop alike (the same not-taken branch; a taken
// one per sample measured as part of update()'s cost before): keeps t_c below 2^29, under every
// type's cap (>= 2^30), so that paper mode's update() stays on its accumulation path (from t_c =
// max_visits on, a sample tests its cell's cap: detector_bank) and the validated floor on its own.
template <std::size_t S, std::size_t A, typename Value, typename Threshold>
void stay_far_from_caps(bdd::detector<S, A, Value, Threshold>& d) {
  if (d.samples() > (std::uint64_t{1} << 29)) d.reset();
}
template <typename Floor>  // the floors of floor_model.hpp: one cell's count stands for t_c / cells
void stay_far_from_caps(Floor& f) {
  if (f.count[0] > (std::uint32_t{1} << 23)) f = {};
}

// min_samples = max_samples: the latch is not tested in the run, so this is update() alone.
template <typename Value, std::size_t S, std::size_t A, bool Repeated, bool Latched>
void BM_update(benchmark::State& state) {
  static double q[S][A];
  q_table(q);
  auto d = std::make_unique<bdd::detector<S, A, Value>>();
  // epsilon_bar = 1000: no alarm stops the latch's path part way, and the bound (1 + gamma) * 1000
  // fits Q16.16. A bound Q16.16 cannot hold would leave the fixed-point detector unconfigured and the
  // loop timing the refusal path: hence both checks here.
  if (d->configure_from_double(q, 0.4, 1e3, Latched ? 0 : bdd::detector<S, A, Value>::max_samples()) !=
      bdd::status::ok) {
    state.SkipWithError("configure_from_double refused the benchmark's configuration");
    return;
  }
  const auto& s = Repeated ? repeated_stream() : random_stream<S, A>();
  const auto r = rewards_of<Value>(s);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(d->update(s[i].x, s[i].u, r[i], s[i].xn));
    i = (i + 1) & (stream_length - 1);
    if (BDD_UNLIKELY(i == 0)) stay_far_from_caps(*d);
  }
  if (d->rejected() != 0) state.SkipWithError("update() refused samples: this would time the refusal path");
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

// The floor, or the validated floor (floor_model.hpp), inlined like update().
template <std::size_t S, std::size_t A, typename Floor = baseline::floor_loop<S, A>>
void BM_floor(benchmark::State& state) {
  auto d = std::make_unique<Floor>();
  const auto& s = random_stream<S, A>();
  std::vector<std::int32_t> r;
  for (const auto& t : s) r.push_back(static_cast<std::int32_t>(t.r * 65536));
  std::size_t i = 0;
  for (auto _ : state) {
    if constexpr (std::is_void_v<decltype(d->update(0, 0, 0, 0))>) {
      d->update(s[i].x, s[i].u, r[i], s[i].xn);
      benchmark::ClobberMemory();
    } else {
      benchmark::DoNotOptimize(d->update(s[i].x, s[i].u, r[i], s[i].xn));  // as update()'s status
    }
    i = (i + 1) & (stream_length - 1);
    if (BDD_UNLIKELY(i == 0)) stay_far_from_caps(*d);
  }
  benchmark::DoNotOptimize(d->sum[0]);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

}  // namespace loops

#endif  // BDD_BENCHMARKS_UPDATE_LOOPS_HPP
