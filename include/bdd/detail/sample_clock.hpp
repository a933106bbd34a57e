// SPDX-License-Identifier: MIT
// bdd/detail/sample_clock.hpp -- a bank's t_c, and the t_c at which a sample first needs more than
// its sum: the clock that takes samples off the accumulation path.
#ifndef BDD_DETAIL_SAMPLE_CLOCK_HPP
#define BDD_DETAIL_SAMPLE_CLOCK_HPP

#include <cstdint>
#include <type_traits>

#include "bdd/config.hpp"

BDD_NAMESPACE_BEGIN
namespace detail {

// How far past the trigger the latch starts: stored where the trigger can come from the cells' cap;
// otherwise always 0, the trigger moving to each sample that needs the slow path.
template <bool CapFolded>
struct latch_offset {
  std::int64_t latch_after = 0;
};
template <>
struct latch_offset<false> {
  static constexpr std::int64_t latch_after = 0;
};

/// t_c, stored as past_trigger = t_c - trigger, signed. Invariant: t_c = past_trigger + trigger,
/// exactly (both below 2^63), and a sample needs more than its sum -- D, T and t_c -- only if it is
/// counted at or past the trigger (count_sample() true). The trigger is the earliest of three
/// events, each a t_c:
///   - the cells' cap (CapFolded: paper mode, BDD_FOLD_CAP_INTO_T_C): a cell holds at most t_c
///     visits, so below the cap no cell is full and a sample skips its cell's cap test;
///   - scan_from, the first sample of the warm-up's end (the last cells + 1 samples up to the
///     latch's first test, detail/deviation_core_warm_up_end.hpp);
///   - latch_from, the latch's first test; from there on before_armed() is false and every sample
///     takes the armed test.
/// Past the trigger, before_armed() tells the warm-up's end (t_c <= latch_from, or an alarm's record
/// still being completed) from the armed test. Folded, the trigger is min(scan_from, cap) and
/// latch_after = latch_from - trigger; unfolded (sequential mode, which tests the latch from its
/// first sample, or ARMv6-M, where BDD_FOLD_CAP_INTO_T_C is 0) every sample tests its cell's cap,
/// latch_after is 0, and the trigger is the next t_c that needs more than the armed test. Unconfigured, every member is
/// zero (a static detector lands in .bss): t_c = 0 and the trigger 0, so that folded, the first sample is past the
/// trigger and its cap test refuses it (the visit limit is 0); unfolded, the cap test refuses it first.
template <bool CapFolded>
struct sample_clock : latch_offset<CapFolded> {
  /// A t_c the latch can never reach: t_c <= cells * max_visits < 2^63 (the detector asserts it, or
  /// for a run-time shape max_dynamic_cells keeps it).
  static constexpr std::uint64_t never = std::uint64_t{1} << 63;
  using latch_offset<CapFolded>::latch_after;

  /// t_c, the accepted transitions so far.
  constexpr std::uint64_t samples() const noexcept { return static_cast<std::uint64_t>(past_trigger) + trigger; }
  /// Counts one more sample; true once t_c >= trigger. One 64-bit increment and its sign (x86-64:
  /// add $1, mem; jns) do t_c, the cap and the latch's "time to test?" together.
  constexpr bool count_sample() noexcept { return ++past_trigger >= 0; }
  /// Takes back the count of a sample refused after it was counted.
  constexpr void uncount_sample() noexcept { --past_trigger; }
  /// Whether a sample counted past the trigger goes to the warm-up's end (t_c <= latch_from, or an
  /// alarm's record still being completed) rather than to the armed latch's test.
  constexpr bool before_armed() const noexcept { return past_trigger <= latch_after; }
  /// Sets t_c, the t_c from which samples leave the accumulation path for the warm-up's end
  /// (1 <= scan_from <= latch_from), the t_c at which the latch first tests (latch_from <= never:
  /// never, it does not) and the cells' cap (0: not configured).
  constexpr void set(std::uint64_t t_c, std::uint64_t scan_from, std::uint64_t latch_from, std::uint32_t cap) noexcept {
    if constexpr (CapFolded) {
      // A cell holds at most t_c visits: while t_c (this sample counted) is below the cap, none is
      // full. Unconfigured (cap 0), the first sample already takes the full path, which refuses it.
      const std::uint32_t first_full = cap > 0 ? cap : 1;
      trigger = scan_from < first_full ? static_cast<std::uint32_t>(scan_from) : first_full;
      this->latch_after = static_cast<std::int64_t>(latch_from - trigger);  // < 2^63: trigger >= 1
    } else {
      // The trigger is the next t_c that needs more than the armed test (before_armed: t_c ==
      // trigger): the next sample while the warm-up's end lasts, else latch_from itself.
      (void)cap;
      const std::uint64_t next = t_c + 1 > scan_from ? t_c + 1 : scan_from;
      trigger = t_c < latch_from ? next : latch_from;
    }
    // t_c - trigger as a signed number: both are at most 2^63, so it lies in [-2^63, 2^63).
    past_trigger =
        t_c >= trigger ? static_cast<std::int64_t>(t_c - trigger) : -static_cast<std::int64_t>(trigger - t_c - 1) - 1;
  }
  /// set(t_c, scan_from, latch_from, cap) again, for a sample of the warm-up's end or of its
  /// alarm's completion (scan_from <= t_c < latch_from) after set() gave those three: the next
  /// sample comes to the warm-up's end too. Folded, nothing changes (the trigger is
  /// min(scan_from, cap) <= t_c throughout); unfolded, the trigger moves to the next sample.
  constexpr void keep_scanning(std::uint64_t t_c) noexcept {
    if constexpr (!CapFolded) {
      trigger = t_c + 1;
      past_trigger = -1;
    }
  }

  std::int64_t past_trigger = 0;
  // 32 bits where it is at most the cap; unfolded it can be any t_c.
  std::conditional_t<CapFolded, std::uint32_t, std::uint64_t> trigger = 0;
};

}  // namespace detail
BDD_NAMESPACE_END

#endif  // BDD_DETAIL_SAMPLE_CLOCK_HPP
