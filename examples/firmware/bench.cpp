// SPDX-License-Identifier: MIT
// Firmware benchmark for exact instruction counts under QEMU (toolchain/qemu/icount_plugin.cpp).
// Built in variants: BENCH_FLOAT (0: q16_16, 1: float), BENCH_DYNAMIC (1: the same detector with its
// shape given at run time, dynamic_detector on a static buffer), BENCH_ROUNDS update rounds over the two
// stored trajectories (4000 updates each), BENCH_CHECKS calls of check(). The counting script runs two
// variants that differ only in one count and divides the difference of the instructions executed
// inside update() or check() and the compiler's helper functions (libgcc: 64-bit multiply and
// divide, soft float) by the difference in calls, so configuration, start-up and main's own loop
// cancel out or are not counted.
#include <bdd/detector.hpp>

#include "floor_model.hpp"
#include "q_hat.hpp"
#include "trajectories.hpp"

extern "C" void bdd_semihost_write(const char* text);

// Both benches (detector and floor) run this same stream: BENCH_ROUNDS passes over the two stored
// trajectories, so their counts compare sample for sample.
template <typename Step>
void replay_trajectories(Step step) {
  for (unsigned k = 0; k < BENCH_ROUNDS; ++k) {
    const bdd_firmware_data::transition* const trajectories[2] = {bdd_firmware_data::clean, bdd_firmware_data::spoofed};
    for (const auto* tr : trajectories) {
      for (unsigned i = 0; i < bdd_firmware_data::steps; ++i) step(tr[i]);
    }
  }
}

#if !BENCH_FLOOR
#if BENCH_FLOAT
using value = float;
value reward_of(unsigned r) { return static_cast<float>(r); }
#else
using value = bdd::q16_16;
value reward_of(unsigned r) { return bdd::q16_16(static_cast<int>(r)); }
#endif
#if BENCH_SEQUENTIAL
// the always-on monitor: sequential threshold, latch tested after every sample
using threshold_type = bdd::sequential_threshold<value>;
constexpr unsigned long long warm_up = 0;
#elif BENCH_ARMED
// Algorithm 1 after its warm-up: the latch tests the updated cell after every sample
using threshold_type = bdd::paper_threshold<value>;
constexpr unsigned long long warm_up = 0;
#else
using threshold_type = bdd::paper_threshold<value>;
#endif
// Where the latch tests every sample, a bound no sample reaches keeps it testing (an alarm would end
// the test path part way through the run).
constexpr double bench_epsilon_bar = BENCH_SEQUENTIAL || BENCH_ARMED ? 1000.0 : bdd_firmware_q::epsilon_bar;

namespace {
using fixed_shape_type = bdd::detector<11, 3, value, threshold_type>;
#if !BENCH_SEQUENTIAL && !BENCH_ARMED
// the latch waits for the largest t_c the table can reach: the accumulation path alone
constexpr unsigned long long warm_up = fixed_shape_type::max_samples();
#endif
#if BENCH_DYNAMIC
// The shape and the tables' addresses are read from the object, not folded into the code.
using detector_type = bdd::dynamic_detector<value, threshold_type>;
alignas(bdd::storage_alignment) unsigned char storage[detector_type::storage_bytes(11, 3)];
#else
using detector_type = fixed_shape_type;
#endif
detector_type d;
// Called through volatile member pointers, update() and check() cannot be inlined into this loop:
// what executes inside them is the library's code alone.
bdd::status (detector_type::*volatile update_fn)(std::size_t, std::size_t, value, std::size_t) = &detector_type::update;
bdd::verdict<value> (detector_type::*volatile check_fn)() const = &detector_type::check;
}  // namespace

int main() {
  typename threshold_type::options options{};
#if BENCH_DYNAMIC
  if (d.init(11, 3, storage, sizeof storage) != bdd::storage_status::ok) return 1;
  const double* const q_hat = &bdd_firmware_q::q_hat[0][0];
#else
  const auto& q_hat = bdd_firmware_q::q_hat;
#endif
  if (d.configure_from_double(q_hat, bdd_firmware_q::gamma, bench_epsilon_bar, warm_up, options) != bdd::status::ok) {
    return 1;
  }
  unsigned bad = 0;
  replay_trajectories([&bad](const bdd_firmware_data::transition& t) {
    bad += (d.*update_fn)(t.x, t.u, reward_of(t.reward), t.x_next) != bdd::status::ok;
  });
  unsigned kept = 0;
  constexpr unsigned checks = BENCH_CHECKS;
  for (unsigned k = 0; k != checks; ++k) kept += static_cast<unsigned>((d.*check_fn)().cells_kept);
  const bool ok = bad == 0 && (checks == 0 || kept > 0);
  bdd_semihost_write(ok ? "bench done\n" : "bench FAILED\n");
  return ok ? 0 : 1;
}
#else
// BENCH_FLOOR: the same loop around the floor (benchmarks/floor_model.hpp), called the same way, so
// that update() minus this is what the detector adds to the work no detector avoids. BENCH_FLOOR 1:
// the fixed-point floor (r as Q16.16 raw), 2: the float floor.
namespace {
#if BENCH_FLOOR == 2
using floor_type = baseline::float_floor_loop<11, 3>;
using floor_reward = float;
floor_reward floor_reward_of(unsigned r) { return static_cast<float>(r); }
#else
using floor_type = baseline::floor_loop<11, 3>;
using floor_reward = std::int32_t;
floor_reward floor_reward_of(unsigned r) { return static_cast<std::int32_t>(r) * 65536; }
#endif
floor_type f;
void (floor_type::*volatile floor_fn)(std::size_t, std::size_t, floor_reward, std::size_t) = &floor_type::update;
}  // namespace

int main() {
  replay_trajectories(
      [](const bdd_firmware_data::transition& t) { (f.*floor_fn)(t.x, t.u, floor_reward_of(t.reward), t.x_next); });
  bdd_semihost_write(f.count[0] != 0u || f.count[1] != 0u ? "bench done\n" : "bench FAILED\n");
  return 0;
}
#endif
