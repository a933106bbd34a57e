// SPDX-License-Identifier: MIT
// benchmarks/floor_model.hpp -- the physical floor of a per-cell accumulator, freestanding so that the
// host benchmarks and the Cortex-M benchmark measure the same code.
//
// floor_loop::update does what no detector can avoid per sample: form the cell index, load the
// next state's discounted value, read-modify-write one 64-bit sum and one 32-bit counter. It sums
// r + gamma*V-hat(x'), as the fixed-point detector does (D = T*Q-hat - that sum, formed on reading),
// so the difference to detector::update is exactly what the detector adds: validating the four
// inputs, and t_c with its one sign test for the counters' cap and the latch.
#ifndef BDD_BENCHMARKS_FLOOR_MODEL_HPP
#define BDD_BENCHMARKS_FLOOR_MODEL_HPP

#include <cstddef>
#include <cstdint>

#include "bdd/config.hpp"

namespace baseline {

template <std::size_t S, std::size_t A>
struct floor_loop {
  std::int64_t sum[S * A] = {};
  std::uint32_t count[S * A] = {};
  std::int32_t gv[S] = {};
  // The detector's signature (r as a Q16.16 raw value), so calling conventions match too.
  void update(std::size_t x, std::size_t u, std::int32_t r, std::size_t xn) noexcept {
    const std::size_t i = x * A + u;
    sum[i] += r;  // two sign-extending adds, as the detector does: the cheapest form on Cortex-M
    sum[i] += gv[xn];
    count[i] += 1;
  }
};

/// The least a validated Q16.16 update() must add to floor_loop (docs/instruction-budget.md): the
/// three index tests and the reward's range test, and t_c as one signed counter whose sign test is
/// the latch's "time to test?" and the cells' cap at once (a cell holds at most t_c visits, so
/// below the cap none can be full: detector_bank). No alarm, no refusal counts: a refusal or the
/// counter's turn only returns a code. It is not a detector; it measures how close to the floor any
/// validated update can come.
template <std::size_t S, std::size_t A>
struct validated_floor_loop {
  std::int64_t sum[S * A] = {};
  std::uint32_t count[S * A] = {};
  std::int32_t gv[S] = {};
  std::int64_t past_trigger = -(std::int64_t{1} << 30);
  int update(std::size_t x, std::size_t u, std::int32_t r, std::size_t xn) noexcept {
    // The codes come from out-of-line functions, as detector::update's do: no path pays for them.
    if (BDD_UNLIKELY(x >= S)) return refused(1);
    if (BDD_UNLIKELY(u >= A)) return refused(2);
    if (BDD_UNLIKELY(xn >= S)) return refused(3);
    if (BDD_UNLIKELY(static_cast<std::uint32_t>(r) + 0x7FFFFFFEu > 0xFFFFFFFCu)) return refused(4);  // |r| < max
    if (BDD_UNLIKELY(++past_trigger >= 0)) return refused(5);  // the cap's or the latch's turn
    const std::size_t i = x * A + u;
    sum[i] += r;
    sum[i] += gv[xn];
    count[i] += 1;
    return 0;
  }
  BDD_COLD static int refused(int code) noexcept { return code; }
};

/// The float detector's floor: d = Q-hat - r - gamma*V-hat added to a plain float sum (the detector
/// adds it with Kahan's compensation), one counter.
template <std::size_t S, std::size_t A>
struct float_floor_loop {
  float sum[S * A] = {};
  std::uint32_t count[S * A] = {};
  float q[S * A] = {}, gv[S] = {};
  void update(std::size_t x, std::size_t u, float r, std::size_t xn) noexcept {
    const std::size_t i = x * A + u;
    sum[i] += q[i] - r - gv[xn];
    count[i] += 1;
  }
};

}  // namespace baseline

#endif
