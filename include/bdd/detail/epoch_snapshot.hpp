// SPDX-License-Identifier: MIT
// bdd/detail/epoch_snapshot.hpp -- an epoch detector's state to snapshot bytes and back: its two
// banks as a detector's (detector_snapshot), where the windows stand after the samples, the banks
// against each other and the epoch's alarm record against the windows.
#ifndef BDD_DETAIL_EPOCH_SNAPSHOT_HPP
#define BDD_DETAIL_EPOCH_SNAPSHOT_HPP

#include <cstddef>
#include <cstdint>

#include "bdd/config.hpp"
#include "bdd/detail/detector_snapshot.hpp"
#include "bdd/detail/snapshot_codec.hpp"
#include "bdd/epoch_detector.hpp"
#include "bdd/numeric.hpp"
#include "bdd/snapshot_format.hpp"

BDD_NAMESPACE_BEGIN
namespace detail {

struct epoch_snapshot : detector_snapshot {
  template <std::size_t S, std::size_t A, typename V>
  static std::uint32_t fingerprint(const epoch_detector<S, A, V>& e) noexcept {
    if (!e.configured()) return 0;
    snapshot_writer w;
    put_configuration(w, e.primary_);
    w.u64(e.epoch_length_);
    return w.crc ^ 0xFFFFFFFFu;
  }

  template <std::size_t S, std::size_t A, typename V>
  static snapshot_status save(const epoch_detector<S, A, V>& e, std::uint8_t* buffer, std::size_t capacity) noexcept {
    if (!e.configured()) return snapshot_status::not_configured;
    if (buffer == nullptr || capacity < snapshot_size(e)) return snapshot_status::buffer_too_small;
    using codec = snapshot_codec<V>;
    snapshot_writer w{buffer};
    put_header(w, e, fingerprint(e));
    put_bank(w, e.primary_, e.bank(0));
    put_bank(w, e.primary_, e.bank(1));
    put_counters(w, e.primary_);
    w.u64(e.samples());
    const epoch_alarm_record<V> a = e.alarm();
    w.u8(a.raised ? 1 : 0);
    w.u64(a.sample);
    w.u64(a.window);
    w.u8(static_cast<std::uint8_t>(a.bank));
    w.u32(static_cast<std::uint32_t>(a.x));
    w.u32(static_cast<std::uint32_t>(a.u));
    w.u8(static_cast<std::uint8_t>(a.sign));
    codec::put(w, a.statistic);
    codec::put(w, a.threshold);
    w.u32(w.crc ^ 0xFFFFFFFFu);
    return snapshot_status::ok;
  }

  // Where the epoch detector's windows stand after `samples` accepted samples with window W: k
  // restarts have happened (at W, 2W, ...: the j-th restarts bank j mod 2 and opens window j + 2).
  struct epoch_position {
    std::uint64_t restarts, window_of[2], bank_start[2];
  };
  static epoch_position position_after(std::uint64_t samples, std::uint64_t w) noexcept {
    epoch_position p{};
    p.restarts = samples / w;
    const std::uint64_t k = p.restarts;
    const std::uint64_t last_odd = k % 2 == 1 ? k : k - 1;   // bank 1's last restart, if k >= 1
    const std::uint64_t last_even = k % 2 == 0 ? k : k - 1;  // bank 0's, if k >= 2
    p.window_of[1] = k >= 1 ? 2 + last_odd : 2;
    p.bank_start[1] = k >= 1 ? last_odd * w : 0;
    p.window_of[0] = k >= 2 ? 2 + last_even : 1;
    p.bank_start[0] = k >= 2 ? last_even * w : 0;
    return p;
  }

  // Window n's bank, and the samples it covers: (start, start + length] in samples since
  // configuration. Window 1 is bank 0's over the first 2W, window 2 bank 1's over the first W; the
  // restart at (n - 2) W opens window n >= 3, over 2W, in bank n mod 2.
  static unsigned bank_of_window(std::uint64_t n) noexcept { return n <= 2 ? static_cast<unsigned>(n - 1) : n % 2; }
  static std::uint64_t window_start(std::uint64_t n, std::uint64_t w) noexcept { return n <= 2 ? 0 : (n - 2) * w; }
  static std::uint64_t window_length(std::uint64_t n, std::uint64_t w) noexcept { return n == 2 ? w : 2 * w; }

  // Whether two banks can be the windows of one stream: the one that has run longer (`older`) saw
  // every sample the other saw, so it holds at least as many visits of every cell, and a cell it
  // holds no more visits of than the other was visited only since the other started: both summed
  // the same deviations from zero, and hold the same D, bit for bit.
  template <typename V>
  static bool banks_agree(const std::uint8_t* data, std::size_t cells, unsigned older) noexcept {
    constexpr std::size_t cells_at = 8 + (1 + 8 + 4 + 4 + 1 + 2 * sizeof(V));
    constexpr std::size_t sum_bytes = snapshot_codec<V>::sum_bytes;
    const std::uint8_t* bank[2] = {data + snapshot_header_size + cells_at,
                                   data + snapshot_header_size + snapshot_bank_bytes<V>(cells) + cells_at};
    snapshot_reader o{bank[older]}, y{bank[1 - older]};
    for (std::size_t i = 0; i < cells; ++i) {
      const std::uint32_t older_visits = o.u32(), younger_visits = y.u32();
      if (older_visits < younger_visits) return false;
      if (older_visits == younger_visits) {
        for (std::size_t k = 0; k < sum_bytes; ++k) {
          if (o.in[k] != y.in[k]) return false;
        }
      }
      o.skip(sum_bytes);
      y.skip(sum_bytes);
    }
    return true;
  }

  // Restoring an epoch detector checks each bank as a detector's (get_bank), with its window's
  // threshold table; the banks' t_c against the windows the samples put them in; the two banks
  // against each other (banks_agree); and the epoch's alarm record against the windows: a window
  // that has opened, its bank, a sample within it, a cell and sign, a usable threshold at least xi
  // that its statistic reaches -- and, while that window's bank still runs, the bank's own record,
  // which the update that raised the epoch's copied.
  template <std::size_t S, std::size_t A, typename V>
  static snapshot_status restore(epoch_detector<S, A, V>& e, const std::uint8_t* data, std::size_t size) noexcept {
    using codec = snapshot_codec<V>;
    using traits = numeric_traits<V>;
    const bool configured = e.configured();
    if (const snapshot_status s = check_identity(e, data, size, configured ? fingerprint(e) : 0, configured);
        s != snapshot_status::ok) {
      return s;
    }
    // The windows first (the samples since configuration follow both banks and the counters), so
    // that each bank's cells are tested with its own window's table.
    snapshot_reader tail{data + snapshot_header_size + 2 * snapshot_bank_bytes<V>(e.cell_count()) +
                         snapshot_counter_bytes};
    const std::uint64_t samples = tail.u64();
    const std::uint64_t w = e.epoch_length_;
    const epoch_position p = position_after(samples, w);
    if (p.restarts >= (std::uint64_t{1} << 62)) return snapshot_status::bad_contents;
    for (int pass = 0; pass < 2; ++pass) {  // check everything, then write
      const bool commit = pass == 1;
      snapshot_reader r{data + snapshot_header_size};
      sequential_threshold<V> policy = e.bank(0).threshold;  // the options; the share is set per window
      bank_reading<V> banks[2] = {};
      bool fine = true;
      for (unsigned b = 0; b < 2; ++b) {
        e.build_window(policy, p.window_of[b]);
        banks[b] = get_bank(r, e.primary_, policy, commit ? &e.bank(b) : nullptr);
        fine = fine && banks[b].fine && banks[b].samples == samples - p.bank_start[b];
        if (commit) e.bank(b).threshold = policy;
      }
      fine = get_counters(r, commit ? &e.primary_ : nullptr) && fine;
      fine = fine && banks_agree<V>(data, e.cell_count(), banks[0].samples >= banks[1].samples ? 0u : 1u);
      r.skip(8);  // the samples, read above
      epoch_alarm_record<V> a;
      const std::uint8_t raised = r.u8();
      a.raised = raised == 1;
      a.sample = r.u64();
      a.window = r.u64();
      const std::uint8_t bank = r.u8();
      a.bank = bank;
      a.x = r.u32();
      a.u = r.u32();
      a.sign = snapshot_reader::signed_byte(r.u8());
      a.statistic = codec::get(r);
      a.threshold = codec::get(r);
      fine = fine && raised <= 1;
      if (a.raised) {
        const std::uint64_t n = a.window;
        fine = fine && n >= 1 && n <= 2 + p.restarts && bank == bank_of_window(n) && a.sample > window_start(n, w) &&
               a.sample - window_start(n, w) <= window_length(n, w) && a.sample <= samples &&
               e.primary_.in_range(a.x, a.u) && (a.sign == 1 || a.sign == -1) &&
               e.primary_.usable_threshold(a.threshold) && !(a.threshold < e.primary_.bound_) &&
               reaches(a.statistic, a.threshold);
        // The record update() keeps: the first bank raised, and bank 1's where both rose on one
        // sample. The other bank's own record, if raised, must not be earlier (nor as early, for
        // bank 1). (A bank restarted since has no record left to compare.)
        const unsigned other = 1u - (bank & 1u);
        if (fine && banks[other].alarm.raised) {
          const std::uint64_t other_at = banks[other].alarm.sample + p.bank_start[other];
          fine = other_at > a.sample || (other_at == a.sample && other == 0);
        }
        if (fine && n == p.window_of[bank]) {
          const alarm_record<V>& own = banks[bank].alarm;
          fine = own.raised && own.sample + p.bank_start[bank] == a.sample && own.x == a.x && own.u == a.u &&
                 own.sign == a.sign && same_bits(own.statistic, a.statistic) && same_bits(own.threshold, a.threshold);
        }
      } else {
        fine = fine && a.sample == 0 && a.window == 0 && bank == 0 && a.x == 0 && a.u == 0 && a.sign == 0 &&
               same_bits(a.statistic, traits::zero()) && same_bits(a.threshold, traits::zero());
        // A bank's alarm is copied into the epoch's record by the update that raises it.
        fine = fine && !banks[0].alarm.raised && !banks[1].alarm.raised;
      }
      if (!fine) return snapshot_status::bad_contents;
      if (commit) {
        e.alarm_ = {};
        static_cast<epoch_alarm_record<V>&>(e.alarm_) = a;  // complete: no crossing left to name
        e.windows_started_ = 2 + p.restarts;
        e.next_bank_ = static_cast<unsigned>((1 + p.restarts) % 2);
        e.until_restart_ = static_cast<std::uint32_t>(w - samples % w);  // W <= max_visits / 2
        for (unsigned b = 0; b < 2; ++b) e.window_of_[b] = p.window_of[b];
        e.prepare_spare_from_scratch();
      }
    }
    return snapshot_status::ok;
  }
};

}  // namespace detail
BDD_NAMESPACE_END

#endif  // BDD_DETAIL_EPOCH_SNAPSHOT_HPP
