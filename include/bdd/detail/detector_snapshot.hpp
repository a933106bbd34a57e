// SPDX-License-Identifier: MIT
// bdd/detail/detector_snapshot.hpp -- a detector's state to snapshot bytes and back (the format:
// bdd/snapshot_format.hpp): its configuration's fingerprint, the frame's identity, a bank and the
// refusal counts, each read twice on restore (check everything, then write).
#ifndef BDD_DETAIL_DETECTOR_SNAPSHOT_HPP
#define BDD_DETAIL_DETECTOR_SNAPSHOT_HPP

#include <cstddef>
#include <cstdint>

#include "bdd/config.hpp"
#include "bdd/detail/float_bits.hpp"
#include "bdd/detail/snapshot_codec.hpp"
#include "bdd/detector.hpp"
#include "bdd/numeric.hpp"
#include "bdd/snapshot_format.hpp"
#include "bdd/status.hpp"
#include "bdd/threshold.hpp"

BDD_NAMESPACE_BEGIN
namespace detail {

struct detector_snapshot {
  // The configuration, as the fingerprint sees it.
  template <std::size_t S, std::size_t A, typename V, typename T>
  static void put_configuration(snapshot_writer& w, const deviation_core<S, A, V, T>& d) noexcept {
    using codec = snapshot_codec<V>;
    for (std::size_t i = 0; i < d.cell_count(); ++i) codec::put(w, d.q_entry(i));
    for (std::size_t k = 0; k < d.state_count(); ++k) codec::put(w, d.discounted_entry(k));
    codec::put(w, d.bound_);
    w.u64(d.min_samples_);
    if constexpr (!T::prunes) {
      const sequential_options& o = d.bank_.threshold.configured_options();
      w.u64(bits_of(o.alpha));
      w.u64(bits_of(o.sigma));
      w.u64(bits_of(o.rho_samples));
    }
  }
  template <std::size_t S, std::size_t A, typename V, typename T>
  static std::uint32_t fingerprint(const deviation_core<S, A, V, T>& d) noexcept {
    if (!d.configured()) return 0;
    snapshot_writer w;
    put_configuration(w, d);
    return w.crc ^ 0xFFFFFFFFu;
  }

  template <typename Monitor>
  static void put_header(snapshot_writer& w, const Monitor& m, std::uint32_t fingerprint) noexcept {
    using value = typename Monitor::value_type;
    using codec = snapshot_codec<value>;
    w.byte('B');
    w.byte('D');
    w.byte('D');
    w.byte('S');
    w.uint(snapshot_version, 2);
    w.u8(snapshot_traits<Monitor>::kind);
    w.u8(mode_of<Monitor>());
    w.u8(codec::value_type);
    w.u8(codec::value_bytes);
    w.u8(codec::frac_bits);
    w.u8(0);
    w.u32(static_cast<std::uint32_t>(m.state_count()));
    w.u32(static_cast<std::uint32_t>(m.action_count()));
    w.u32(static_cast<std::uint32_t>(snapshot_size(m)));
    w.u32(fingerprint);
    w.u8(refusal_counters);
    w.uint(0, 3);
  }
  template <typename Monitor>
  static constexpr std::uint8_t mode_of() noexcept {
    if constexpr (snapshot_traits<Monitor>::kind == 2) {
      return 1;
    } else {
      return snapshot_mode<typename Monitor::threshold_type>;
    }
  }

  template <std::size_t S, std::size_t A, typename V, typename T, typename Bank>
  static void put_bank(snapshot_writer& w, const deviation_core<S, A, V, T>& d, const Bank& b) noexcept {
    using codec = snapshot_codec<V>;
    w.u64(b.samples());
    const alarm_record<V> alarm = d.recorded_alarm(b);  // complete, even while the detector completes it
    w.u8(alarm.raised ? 1 : 0);
    w.u64(alarm.sample);
    w.u32(static_cast<std::uint32_t>(alarm.x));
    w.u32(static_cast<std::uint32_t>(alarm.u));
    w.u8(static_cast<std::uint8_t>(alarm.sign));
    codec::put(w, alarm.statistic);
    codec::put(w, alarm.threshold);
    for (std::size_t i = 0; i < d.cell_count(); ++i) {
      w.u32(b.visits[i]);
      codec::put_sum(w, d.deviation(b, i));
    }
  }
  template <std::size_t S, std::size_t A, typename V, typename T>
  static void put_counters(snapshot_writer& w, const deviation_core<S, A, V, T>& d) noexcept {
    for (std::size_t s = 0; s < refusal_counters; ++s) w.u32(d.rejections_[s]);
  }

  // What reading a bank found: whether it passed every check, its t_c and its alarm record.
  template <typename V>
  struct bank_reading {
    bool fine;
    std::uint64_t samples;
    alarm_record<V> alarm;
  };
  // Whether a record's statistic (|D/T| rounded to V) can come from a cell whose D crossed
  // `threshold`: fixed point decides |D| > threshold * T exactly and rounds D/T monotonically, so
  // the statistic is at least the threshold; floating point decides |D| > fl(threshold * T), which
  // may lie an ulp below the exact product, so the statistic may too (a margin of 2^-20 of it).
  template <typename V>
  static bool reaches(V statistic, V threshold) noexcept {
    using traits = numeric_traits<V>;
    if constexpr (is_fixed_v<V>) {
      return !traits::is_nan(statistic) && !(statistic < threshold);
    } else {
      return is_finite(statistic) && !(statistic < threshold - threshold * V(0x1p-20));
    }
  }
  // Reads a bank and checks it against d's configuration, with `policy` the threshold table its
  // cells are tested with (the detector's own, or an epoch bank's for its window); stores it into
  // *into when given (the second pass, after every check of the first has passed). Refused, beyond
  // the counts and sums: a bank whose latch should have fired (t_c at or past the latch's first
  // test, max(min_samples, 1), some kept cell over its threshold, and no alarm raised -- check()
  // would say breach while breached() does not), and an alarm record no update can write (raised
  // before the latch's first test or after t_c, its cell pruned at the time it names even with
  // today's count, its threshold not one the policy gives, its statistic below its threshold).
  // The latch starts at max(min_samples, 1) unless the record says it fired.
  template <std::size_t S, std::size_t A, typename V, typename T, typename Bank>
  static bank_reading<V> get_bank(snapshot_reader& r, deviation_core<S, A, V, T>& d, const T& policy,
                                  Bank* into) noexcept {
    using codec = snapshot_codec<V>;
    using traits = numeric_traits<V>;
    // The shape (constants for a compile-time shape).
    const std::size_t states = d.state_count(), actions = d.action_count(), cells = states * actions;
    const std::uint64_t prune = d.prune_factor();
    const std::uint64_t t_c = r.u64();
    alarm_record<V> a;
    const std::uint8_t raised = r.u8();
    a.raised = raised == 1;
    a.sample = r.u64();
    const std::uint32_t x = r.u32(), u = r.u32();
    a.x = x;
    a.u = u;
    a.sign = snapshot_reader::signed_byte(r.u8());
    a.statistic = codec::get(r);
    a.threshold = codec::get(r);
    const std::uint64_t from = d.first_test_at();
    bool fine = raised <= 1;
    if (a.raised) {
      fine = fine && a.sample >= from && a.sample <= t_c && x < states && u < actions &&
             (a.sign == 1 || a.sign == -1) && d.usable_threshold(a.threshold) && reaches(a.statistic, a.threshold);
    } else {
      fine = fine && a.sample == 0 && x == 0 && u == 0 && a.sign == 0 && same_bits(a.statistic, traits::zero()) &&
             same_bits(a.threshold, traits::zero());
    }
    const std::size_t alarm_cell = a.raised && fine ? std::size_t{x} * actions + u : no_cell;
    std::uint32_t alarm_cell_visits = 0;
    typename traits::accumulator alarm_cell_sum{};
    bool breaching = false;  // some kept cell over its threshold at t_c
    std::uint64_t total = 0;
    for (std::size_t i = 0; i < cells; ++i) {
      const std::uint32_t visits = r.u32();
      typename traits::accumulator sum{};
      // T first, so that D is checked against what T samples can sum to (and T against the cap
      // first: the fixed-point bound's product fits 64 bits only for T <= max_visits).
      // Then D against the cell's Q-hat: a sum of T samples of this cell (fixed point: T*Q-hat - D
      // then cannot overflow).
      fine = visits <= d.visit_limit_ && codec::get_sum(r, visits, sum) &&
             traits::reachable(sum, visits, d.q_entry(i)) && fine;
      total += visits;  // cells * max_visits < 2^63: no overflow
      if (!fine) continue;
      if (i == alarm_cell) {
        alarm_cell_visits = visits;
        alarm_cell_sum = sum;
      }
      breaching = breaching || (T::kept(visits, t_c, prune) && policy.exceeds(sum, visits, d.bound_));
      if (into != nullptr) {
        into->sums[i] = traits::deviation(sum, visits, d.q_entry(i));  // D -> what the build stores
        into->visits[i] = visits;
      }
    }
    fine = fine && total == t_c;
    if (a.raised) {
      // The cell was kept when it crossed: prune_factor * T > sample then, and T only grew since.
      fine = fine && T::kept(alarm_cell_visits, a.sample, prune) &&
             policy.recordable(a.threshold, alarm_cell_visits, d.bound_);
      // Raised by the last sample: the cell stands as that sample left it -- kept at t_c, over its
      // threshold, of the record's sign (no later sample can have moved it).
      if (a.sample == t_c) {
        fine = fine && T::kept(alarm_cell_visits, t_c, prune) &&
               policy.exceeds(alarm_cell_sum, alarm_cell_visits, d.bound_) && traits::sign(alarm_cell_sum) == a.sign;
      }
    } else {
      fine = fine && !(t_c >= from && breaching);
    }
    if (fine && into != nullptr) {
      store_alarm(*into, a);
      d.resume(*into, t_c);
    }
    return {fine, t_c, a};
  }
  // A restored bank's record, complete: no crossing left to name. (Out of line: inlined into
  // restore_snapshot, GCC 12 loses track of which object `b` is and reports an overflow.)
  template <typename Bank, typename V>
  BDD_COLD static void store_alarm(Bank& b, const alarm_record<V>& a) noexcept {
    b.alarm = {};
    static_cast<alarm_record<V>&>(b.alarm) = a;
  }
  template <std::size_t S, std::size_t A, typename V, typename T>
  static bool get_counters(snapshot_reader& r, deviation_core<S, A, V, T>* into) noexcept {
    bool fine = true;
    for (std::size_t s = 0; s < refusal_counters; ++s) {
      const std::uint32_t n = r.u32();
      fine = fine && (n == 0 || counted_by_update(s));
      if (into != nullptr) into->rejections_[s] = n;
    }
    return fine;
  }

  // The frame and the identity of the snapshot against the monitor restored into.
  template <typename Monitor>
  static snapshot_status check_identity(const Monitor& m, const std::uint8_t* data, std::size_t size,
                                        std::uint32_t fingerprint, bool configured) noexcept {
    using codec = snapshot_codec<typename Monitor::value_type>;
    // The shape and length this monitor's snapshots have (constants for a compile-time shape).
    const std::size_t states = m.state_count(), actions = m.action_count(), length = snapshot_size(m);
    if (!configured) return snapshot_status::not_configured;
    snapshot_header h;
    if (const snapshot_status s = read_snapshot_header(data, size, h); s != snapshot_status::ok) return s;
    if (h.kind != snapshot_traits<Monitor>::kind) return snapshot_status::other_kind;
    if (h.states != states || h.actions != actions) return snapshot_status::other_shape;
    if (h.value_type != codec::value_type || h.value_bytes != codec::value_bytes || h.frac_bits != codec::frac_bits) {
      return snapshot_status::other_value_type;
    }
    if (h.mode != mode_of<Monitor>()) return snapshot_status::other_mode;
    if (h.fingerprint != fingerprint) return snapshot_status::other_configuration;
    // A frame of this version, kind, shape and type has exactly this size and this many counters.
    if (h.length != length || h.counters != refusal_counters || data[11] != 0 || data[29] != 0 || data[30] != 0 ||
        data[31] != 0) {
      return snapshot_status::bad_contents;
    }
    return snapshot_status::ok;
  }

  // The tabular detector's snapshot is its core's (a friend of the detector reaches its private base).
  template <std::size_t S, std::size_t A, typename V, typename T>
  static std::uint32_t fingerprint(const detector<S, A, V, T>& d) noexcept {
    return fingerprint(static_cast<const deviation_core<S, A, V, T>&>(d));
  }
  template <std::size_t S, std::size_t A, typename V, typename T>
  static snapshot_status save(const detector<S, A, V, T>& d, std::uint8_t* buffer, std::size_t capacity) noexcept {
    return save(static_cast<const deviation_core<S, A, V, T>&>(d), buffer, capacity);
  }
  template <std::size_t S, std::size_t A, typename V, typename T>
  static snapshot_status restore(detector<S, A, V, T>& d, const std::uint8_t* data, std::size_t size) noexcept {
    return restore(static_cast<deviation_core<S, A, V, T>&>(d), data, size);
  }

  template <std::size_t S, std::size_t A, typename V, typename T>
  static snapshot_status save(const deviation_core<S, A, V, T>& d, std::uint8_t* buffer,
                              std::size_t capacity) noexcept {
    if (!d.configured()) return snapshot_status::not_configured;
    if (buffer == nullptr || capacity < snapshot_size(d)) return snapshot_status::buffer_too_small;
    snapshot_writer w{buffer};
    put_header(w, d, fingerprint(d));
    put_bank(w, d, d.bank_);
    put_counters(w, d);
    w.u32(w.crc ^ 0xFFFFFFFFu);
    return snapshot_status::ok;
  }

  template <std::size_t S, std::size_t A, typename V, typename T>
  static snapshot_status restore(deviation_core<S, A, V, T>& d, const std::uint8_t* data, std::size_t size) noexcept {
    if (const snapshot_status s = check_identity(d, data, size, d.configured() ? fingerprint(d) : 0, d.configured());
        s != snapshot_status::ok) {
      return s;
    }
    for (int pass = 0; pass < 2; ++pass) {  // check everything, then write
      auto* into = pass == 0 ? nullptr : &d;
      snapshot_reader r{data + snapshot_header_size};
      const bool fine =
          get_bank(r, d, d.bank_.threshold, into != nullptr ? &d.bank_ : nullptr).fine && get_counters(r, into);
      if (!fine) return snapshot_status::bad_contents;
    }
    return snapshot_status::ok;
  }
};

}  // namespace detail
BDD_NAMESPACE_END

#endif  // BDD_DETAIL_DETECTOR_SNAPSHOT_HPP
