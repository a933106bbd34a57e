// SPDX-License-Identifier: MIT
// bdd/snapshot.hpp -- a monitor's accumulated evidence, saved to bytes and restored after a reset.
//
//   std::uint8_t buffer[bdd::snapshot_size<decltype(d)>];
//   bdd::save_snapshot(d, buffer, sizeof buffer);       // e.g. to a RAM region that survives a reset
//   ... reset: configure d exactly as before, then
//   bdd::restore_snapshot(d, buffer, sizeof buffer);    // ok: d continues as if never interrupted
//
// A snapshot holds the state that changes with the samples (every cell's D and T, t_c, the alarm,
// the refusal counts; the epoch detector's second bank and window position), not the configuration:
// firmware keeps Q-hat in flash and configures at boot as always, and restore checks that the
// configuration it restores into is the one the snapshot was taken under (a CRC-32 fingerprint of
// Q-hat, gamma * V-hat, xi, min_samples, the sequential options and the epoch length).
//
// Format (version 1), every integer little-endian, floating values as their IEEE-754 bit patterns,
// fixed-point values as their raw integers (two's complement, sizeof(storage) bytes):
//   offset  bytes  field
//        0      4  magic "BDDS"
//        4      2  format version (snapshot_version)
//        6      1  kind: 1 detector, 2 epoch_detector
//        7      1  mode: 0 paper (Algorithm 1), 1 sequential
//        8      1  value type: 1 float, 2 double, 3 fixed point
//        9      1  bytes per value (4, 8, or sizeof the fixed type's storage)
//       10      1  fraction bits (fixed point; 0 otherwise)
//       11      1  zero
//       12      4  States
//       16      4  Actions
//       20      4  total length in bytes, this header and the checksum included
//       24      4  configuration fingerprint
//       28      1  number of refusal counters (status_count)
//       29      3  zero
//       32         body
//   length-4    4  CRC-32 (IEEE 802.3: reflected polynomial 0xEDB88320, initial value and final
//                  xor 0xFFFFFFFF) of every byte before it
// Body of a detector: its bank, then the refusal counters (uint32 each, indexed by bdd::status).
// Body of an epoch detector: bank 0, bank 1, the refusal counters, the samples since configuration
// (uint64), then its alarm record: raised (1), sample (8), window (8), bank (1), x (4), u (4),
// sign (1, two's complement), statistic (value), threshold (value).
// A bank: t_c (8); its alarm record: raised (1), sample (8), x (4), u (4), sign (1), statistic
// (value), threshold (value); then per cell, in the order x * Actions + u: T (4), then D. D is the
// cell's deviation sum itself, whatever the build stores: fixed point int64 raw (8), double (8),
// float its compensated sum and compensation (4 + 4). Everything else (where the latch tests from,
// the window numbers and countdown of an epoch detector, a bank's threshold table) follows from
// these and the configuration, and restore derives it. So a snapshot is the same bytes whatever
// BDD_FOLD_CAP_INTO_T_C and BDD_FIXED_SUMS_RETURNS are, and whichever target wrote it: one taken on
// a Cortex-M0+ restores on a Cortex-M4F or the host (the test suite checks the bytes in every
// layout, and the emulated firmware checks its own against the host's).
//
// Restore validates everything before it writes anything: a refused snapshot leaves the monitor as
// it was. Beyond the checksum it refuses a state no stream can produce (snapshot_status::
// bad_contents). Checked, for every bank:
//   - every count at most max_visits, the counts summing to t_c, every sum within what its count
//     allows (so that continuing can never overflow; an unvisited cell holds D = 0);
//   - the latch: at t_c >= max(min_samples, 1) with no alarm raised, no kept cell is over its
//     threshold (else check() would say breach while breached() does not: a monitor that fails
//     open). Restore refuses such a snapshot rather than raise an alarm no update raised;
//   - a raised alarm's record: its sample in [max(min_samples, 1), t_c], its cell in range and kept
//     at that sample with the count it has now (T only grows), a sign of +1 or -1, its threshold
//     the policy's (xi bit for bit; in sequential mode a testable bucket's at or below the cell's),
//     its statistic at least that threshold (floating point: within 2^-20 of it, see reaches());
//     an alarm not raised is all zero.
// For the detector: the refusal counts only for reasons update() gives. For the epoch detector:
// each bank checked as above with its window's table; the banks' t_c where the windows put them;
// the two banks of one stream (the older holds at least the younger's visits of every cell, and
// the same D where it holds no more); the epoch's record in a window that has opened, of that
// window's bank, at a sample within it, with a usable threshold of at least xi that its statistic
// reaches, and equal to that bank's record while the window runs; no bank raised without it.
// What is not checked (no stream's history is in a snapshot): that the means were the same at
// earlier t_c, so a record's statistic is checked against its threshold, not against the cell.
//
// Cost: both are one pass over the cells plus a CRC-32 of the bytes (a 16-entry table, two lookups
// a byte); restoring an epoch detector rebuilds its banks' threshold tables (64 log/sqrt in double).
// Neither is meant for an interrupt: call them where configure() would be called.
#ifndef BDD_SNAPSHOT_HPP
#define BDD_SNAPSHOT_HPP

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "bdd/config.hpp"
#include "bdd/detail/float_bits.hpp"
#include "bdd/detector.hpp"
#include "bdd/epoch_detector.hpp"
#include "bdd/fixed.hpp"
#include "bdd/numeric.hpp"
#include "bdd/status.hpp"
#include "bdd/threshold.hpp"

namespace bdd {

/// What save_snapshot, restore_snapshot and read_snapshot_header report. A refusal changes nothing.
/// [[nodiscard]]: dropped only with (void), as status.
// (clang-format 14 reads "[[nodiscard]] name : type {" as a bit-field and breaks the body apart)
// clang-format off
enum class [[nodiscard]] snapshot_status : std::uint8_t {
  ok = 0,
  buffer_too_small,     ///< save: the buffer holds fewer than snapshot_size bytes
  not_configured,       ///< the monitor saved or restored into is not configured
  not_a_snapshot,       ///< the bytes do not start with the magic "BDDS"
  other_version,        ///< another format version
  truncated,            ///< the buffer ends before the length the snapshot declares
  bad_checksum,         ///< the CRC-32 does not match: the bytes were damaged
  other_kind,           ///< a detector's snapshot for an epoch detector, or the other way round
  other_shape,          ///< other States or Actions
  other_value_type,     ///< another Value type (float, double, which fixed format)
  other_mode,           ///< paper mode's snapshot for a sequential detector, or the other way round
  other_configuration,  ///< the fingerprint differs: another Q-hat, gamma, epsilon_bar or options
  bad_contents,         ///< checksum right, but a state no stream of samples can produce
};
// clang-format on

constexpr const char* to_string(snapshot_status s) noexcept {
  switch (s) {
    case snapshot_status::ok:
      return "ok";
    case snapshot_status::buffer_too_small:
      return "buffer_too_small";
    case snapshot_status::not_configured:
      return "not_configured";
    case snapshot_status::not_a_snapshot:
      return "not_a_snapshot";
    case snapshot_status::other_version:
      return "other_version";
    case snapshot_status::truncated:
      return "truncated";
    case snapshot_status::bad_checksum:
      return "bad_checksum";
    case snapshot_status::other_kind:
      return "other_kind";
    case snapshot_status::other_shape:
      return "other_shape";
    case snapshot_status::other_value_type:
      return "other_value_type";
    case snapshot_status::other_mode:
      return "other_mode";
    case snapshot_status::other_configuration:
      return "other_configuration";
    case snapshot_status::bad_contents:
      return "bad_contents";
  }
  return "unknown";
}

/// The format version this library writes and reads. It changes whenever the bytes do (a change
/// of the format is a breaking change, CHANGELOG.md).
inline constexpr std::uint16_t snapshot_version = 1;
inline constexpr std::size_t snapshot_header_size = 32;

/// The header of a snapshot, as read_snapshot_header() decodes it.
struct snapshot_header {
  std::uint16_t version = 0;
  std::uint8_t kind = 0;         ///< 1 detector, 2 epoch_detector
  std::uint8_t mode = 0;         ///< 0 paper, 1 sequential
  std::uint8_t value_type = 0;   ///< 1 float, 2 double, 3 fixed point
  std::uint8_t value_bytes = 0;  ///< bytes per value
  std::uint8_t frac_bits = 0;    ///< fixed point's fraction bits
  std::uint32_t states = 0, actions = 0, length = 0, fingerprint = 0;
  std::uint8_t counters = 0;  ///< refusal counters in the body
};

namespace detail {

struct crc32_table {
  std::uint32_t entry[16];
};
// The nibble table of the reflected CRC-32 polynomial: 64 bytes of flash instead of 1 KB, two
// lookups a byte.
constexpr crc32_table make_crc32_table() noexcept {
  crc32_table t{};
  for (std::uint32_t n = 0; n < 16; ++n) {
    std::uint32_t c = n;
    for (int k = 0; k < 4; ++k) c = (c & 1u) != 0 ? (c >> 1) ^ 0xEDB88320u : c >> 1;
    t.entry[n] = c;
  }
  return t;
}
inline constexpr crc32_table crc32_nibbles = make_crc32_table();

/// One byte into a running CRC-32 (start from 0xFFFFFFFF, xor the end with 0xFFFFFFFF).
constexpr std::uint32_t crc32_update(std::uint32_t crc, std::uint8_t byte) noexcept {
  crc = (crc >> 4) ^ crc32_nibbles.entry[(crc ^ byte) & 0xFu];
  return (crc >> 4) ^ crc32_nibbles.entry[(crc ^ (static_cast<std::uint32_t>(byte) >> 4)) & 0xFu];
}
constexpr std::uint32_t crc32(const std::uint8_t* data, std::size_t size) noexcept {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) crc = crc32_update(crc, data[i]);
  return crc ^ 0xFFFFFFFFu;
}
// The check value of the CRC-32 (the CRC of the ASCII digits "123456789"), at compile time.
inline constexpr std::uint8_t crc32_check_input[9] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
static_assert(crc32(crc32_check_input, 9) == 0xCBF43926u, "CRC-32/ISO-HDLC check value");

// Writes little-endian integers to a buffer (none: only the CRC, for the fingerprint). Out of line
// (BDD_COLD): snapshots are rare, and inlined at every field the CRC costs kilobytes of flash.
struct snapshot_writer {
  std::uint8_t* out = nullptr;
  std::uint32_t crc = 0xFFFFFFFFu;
  BDD_COLD void byte(std::uint8_t b) noexcept {
    crc = crc32_update(crc, b);
    if (out != nullptr) *out++ = b;
  }
  BDD_COLD void uint(std::uint64_t v, unsigned bytes) noexcept {
    for (unsigned k = 0; k < bytes; ++k) byte(static_cast<std::uint8_t>(v >> (8 * k)));
  }
  void u8(std::uint8_t v) noexcept { byte(v); }
  void u32(std::uint32_t v) noexcept { uint(v, 4); }
  void u64(std::uint64_t v) noexcept { uint(v, 8); }
};

// Reads little-endian integers; the caller has checked the length.
struct snapshot_reader {
  const std::uint8_t* in = nullptr;
  BDD_COLD std::uint64_t uint(unsigned bytes) noexcept {
    std::uint64_t v = 0;
    for (unsigned k = 0; k < bytes; ++k) v |= static_cast<std::uint64_t>(in[k]) << (8 * k);
    in += bytes;
    return v;
  }
  std::uint8_t u8() noexcept { return *in++; }
  // A byte written as a two's complement int8 (a sign: 1, 0 or -1 = 0xFF), read back as that int.
  static int signed_byte(std::uint8_t b) noexcept { return b < 0x80 ? b : static_cast<int>(b) - 0x100; }
  std::uint32_t u32() noexcept { return static_cast<std::uint32_t>(uint(4)); }
  std::uint64_t u64() noexcept { return uint(8); }
  void skip(std::size_t n) noexcept { in += n; }
};

// How a Value and a cell's D are written, and what a read D may be.
template <typename Value, typename = void>
struct snapshot_codec;

template <typename Real>
struct floating_snapshot_codec {
  using bits = typename float_layout<Real>::bits_type;
  static constexpr std::uint8_t value_type = sizeof(Real) == 4 ? 1 : 2;
  static constexpr std::uint8_t value_bytes = sizeof(Real);
  static constexpr std::uint8_t frac_bits = 0;
  static void put(snapshot_writer& w, Real v) noexcept { w.uint(bits_of(v), value_bytes); }
  static Real get(snapshot_reader& r) noexcept { return from_bits<Real>(static_cast<bits>(r.uint(value_bytes))); }
  // A sum of T accepted deviations: finite, and at most 3 * 2^64 per term (numeric.hpp's input
  // bound), so that continuing from it cannot overflow; a cell never visited holds zero.
  static bool plausible_sum(Real sum, std::uint32_t visits) noexcept {
    return is_finite(sum) && abs(sum) <= Real(0x1.8p65) * static_cast<Real>(visits);
  }
};

template <>
struct snapshot_codec<float> : floating_snapshot_codec<float> {
  using accumulator = typename numeric_traits<float>::accumulator;
  static constexpr std::size_t sum_bytes = 8;
  static void put_sum(snapshot_writer& w, const accumulator& d) noexcept {
    put(w, d.sum);
    put(w, d.compensation);
  }
  static bool get_sum(snapshot_reader& r, std::uint32_t visits, accumulator& d) noexcept {
    d.sum = get(r);
    d.compensation = get(r);
    return plausible_sum(d.sum, visits) && plausible_sum(d.compensation, visits);
  }
};

template <>
struct snapshot_codec<double> : floating_snapshot_codec<double> {
  using accumulator = typename numeric_traits<double>::accumulator;
  static constexpr std::size_t sum_bytes = 8;
  static void put_sum(snapshot_writer& w, const accumulator& d) noexcept { put(w, d); }
  static bool get_sum(snapshot_reader& r, std::uint32_t visits, accumulator& d) noexcept {
    d = get(r);
    return plausible_sum(d, visits);
  }
};

template <int F, typename Storage>
struct snapshot_codec<fixed<F, Storage>> {
  using value = fixed<F, Storage>;
  using accumulator = typename numeric_traits<value>::accumulator;
  using ustorage = std::make_unsigned_t<Storage>;
  static constexpr std::uint8_t value_type = 3;
  static constexpr std::uint8_t value_bytes = sizeof(Storage);
  static constexpr std::uint8_t frac_bits = F;
  static constexpr std::size_t sum_bytes = 8;
  static void put(snapshot_writer& w, value v) noexcept { w.uint(static_cast<ustorage>(v.raw()), value_bytes); }
  static value get(snapshot_reader& r) noexcept {
    return value::from_raw(static_cast<Storage>(static_cast<ustorage>(r.uint(value_bytes))));
  }
  static void put_sum(snapshot_writer& w, const accumulator& d) noexcept { w.u64(static_cast<std::uint64_t>(d.raw())); }
  // |D| <= T * max_deviation_raw: what T accepted samples can sum to, and the detector's bit budget
  // (T <= max_visits, checked before) then keeps every later sum exact.
  static bool get_sum(snapshot_reader& r, std::uint32_t visits, accumulator& d) noexcept {
    d = accumulator::from_raw(static_cast<std::int64_t>(r.u64()));
    return magnitude(d.raw()) <= static_cast<std::uint64_t>(visits) * numeric_traits<value>::max_deviation_raw;
  }
};

template <typename Threshold>
constexpr std::uint8_t snapshot_mode = Threshold::prunes ? 0 : 1;

// Bytes of the parts of a body.
template <typename Value>
constexpr std::size_t snapshot_bank_bytes(std::size_t cells) noexcept {
  return 8 + (1 + 8 + 4 + 4 + 1 + 2 * sizeof(Value)) + cells * (snapshot_codec<Value>::sum_bytes + 4);
}
inline constexpr std::size_t snapshot_counter_bytes = std::size_t{4} * status_count;
template <typename Value>
inline constexpr std::size_t snapshot_epoch_tail_bytes = 8 + (1 + 8 + 8 + 1 + 4 + 4 + 1 + 2 * sizeof(Value));

// The refusal counters update() can raise on a configured detector: bad_state .. count_saturated.
constexpr bool counted_by_update(std::size_t s) noexcept {
  return s >= static_cast<std::size_t>(status::bad_state) && s <= static_cast<std::size_t>(status::count_saturated);
}

template <typename Monitor>
struct snapshot_traits;

template <std::size_t S, std::size_t A, typename V, typename T>
struct snapshot_traits<detector<S, A, V, T>> {
  static_assert(S != dynamic_extent || A == dynamic_extent, "");
  static constexpr std::uint8_t kind = 1;
  static constexpr std::size_t size(std::size_t cells) noexcept {
    return snapshot_header_size + snapshot_bank_bytes<V>(cells) + snapshot_counter_bytes + 4;
  }
};
template <std::size_t S, std::size_t A, typename V>
struct snapshot_traits<epoch_detector<S, A, V>> {
  static constexpr std::uint8_t kind = 2;
  static constexpr std::size_t size(std::size_t cells) noexcept {
    return snapshot_header_size + 2 * snapshot_bank_bytes<V>(cells) + snapshot_counter_bytes +
           snapshot_epoch_tail_bytes<V> + 4;
  }
};

}  // namespace detail

/// The bytes a snapshot of a Monitor (a bdd::detector or bdd::epoch_detector type) takes.
template <typename Monitor>
inline constexpr std::size_t snapshot_size = detail::snapshot_traits<Monitor>::size(Monitor::cells);
// (A run-time shape's Monitor::cells is dynamic_extent: snapshot_bytes(monitor) gives its size.)

/// The bytes a snapshot of this monitor takes: snapshot_size for a compile-time shape; for a
/// run-time shape, from the shape init() gave it.
template <typename Monitor>
constexpr std::size_t snapshot_bytes(const Monitor& monitor) noexcept {
  return detail::snapshot_traits<Monitor>::size(monitor.cell_count());
}

/// Decodes and checks a snapshot's frame: the magic, the version, the declared length against
/// `size`, the checksum. ok: `header` holds the fields (then the body can be trusted to be the
/// bytes that were written; whether they fit a monitor is restore_snapshot's question).
inline snapshot_status read_snapshot_header(const std::uint8_t* data, std::size_t size,
                                            snapshot_header& header) noexcept {
  if (data == nullptr) return snapshot_status::not_a_snapshot;
  const char magic[4] = {'B', 'D', 'D', 'S'};
  for (std::size_t k = 0; k < 4; ++k) {
    if (k >= size) return snapshot_status::truncated;
    if (data[k] != static_cast<std::uint8_t>(magic[k])) return snapshot_status::not_a_snapshot;
  }
  if (size < 6) return snapshot_status::truncated;
  detail::snapshot_reader r{data + 4};
  snapshot_header h;
  h.version = static_cast<std::uint16_t>(r.uint(2));
  if (h.version != snapshot_version) return snapshot_status::other_version;
  if (size < snapshot_header_size) return snapshot_status::truncated;
  h.kind = r.u8();
  h.mode = r.u8();
  h.value_type = r.u8();
  h.value_bytes = r.u8();
  h.frac_bits = r.u8();
  r.skip(1);
  h.states = r.u32();
  h.actions = r.u32();
  h.length = r.u32();
  h.fingerprint = r.u32();
  h.counters = r.u8();
  if (h.length < snapshot_header_size + 4) return snapshot_status::bad_checksum;  // no room for a body
  if (h.length > size) return snapshot_status::truncated;
  detail::snapshot_reader stored{data + h.length - 4};
  if (detail::crc32(data, h.length - 4) != stored.u32()) return snapshot_status::bad_checksum;
  header = h;
  return snapshot_status::ok;
}

namespace detail {

struct snapshot_access {
  // The configuration, as the fingerprint sees it.
  template <std::size_t S, std::size_t A, typename V, typename T>
  static void put_configuration(snapshot_writer& w, const detector<S, A, V, T>& d) noexcept {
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
  static std::uint32_t fingerprint(const detector<S, A, V, T>& d) noexcept {
    if (!d.configured()) return 0;
    snapshot_writer w;
    put_configuration(w, d);
    return w.crc ^ 0xFFFFFFFFu;
  }
  template <std::size_t S, std::size_t A, typename V>
  static std::uint32_t fingerprint(const epoch_detector<S, A, V>& e) noexcept {
    if (e.epoch_length_ == 0) return 0;
    snapshot_writer w;
    put_configuration(w, e.primary_);
    w.u64(e.epoch_length_);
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
    w.u32(static_cast<std::uint32_t>(snapshot_bytes(m)));
    w.u32(fingerprint);
    w.u8(status_count);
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
  static void put_bank(snapshot_writer& w, const detector<S, A, V, T>& d, const Bank& b) noexcept {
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
  static void put_counters(snapshot_writer& w, const detector<S, A, V, T>& d) noexcept {
    for (std::size_t s = 0; s < status_count; ++s) w.u32(d.rejections_[s]);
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
  static bank_reading<V> get_bank(snapshot_reader& r, detector<S, A, V, T>& d, const T& policy, Bank* into) noexcept {
    using codec = snapshot_codec<V>;
    using traits = numeric_traits<V>;
    // The shape (constants for a compile-time shape).
    const std::size_t states = d.state_count(), actions = d.action_count(), cells = states * actions;
    const std::uint64_t prune = d.prune_multiplier();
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
    bool breaching = false;  // some kept cell over its threshold at t_c
    std::uint64_t total = 0;
    for (std::size_t i = 0; i < cells; ++i) {
      const std::uint32_t visits = r.u32();
      typename traits::accumulator sum{};
      // T first, so that D is checked against what T samples can sum to (and T against the cap
      // first: the fixed-point bound's product fits 64 bits only for T <= max_visits).
      fine = visits <= d.visit_limit_ && codec::get_sum(r, visits, sum) && fine;
      total += visits;  // cells * max_visits < 2^63: no overflow
      if (!fine) continue;
      if (i == alarm_cell) alarm_cell_visits = visits;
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
    } else {
      fine = fine && !(t_c >= from && breaching);
    }
    if (fine && into != nullptr) {
      into->alarm = {};
      static_cast<alarm_record<V>&>(into->alarm) = a;  // complete: no crossing left to name
      d.resume(*into, t_c);
    }
    return {fine, t_c, a};
  }
  template <std::size_t S, std::size_t A, typename V, typename T>
  static bool get_counters(snapshot_reader& r, detector<S, A, V, T>* into) noexcept {
    bool fine = true;
    for (std::size_t s = 0; s < status_count; ++s) {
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
    const std::size_t states = m.state_count(), actions = m.action_count(), length = snapshot_bytes(m);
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
    if (h.length != length || h.counters != status_count || data[11] != 0 || data[29] != 0 || data[30] != 0 ||
        data[31] != 0) {
      return snapshot_status::bad_contents;
    }
    return snapshot_status::ok;
  }

  template <std::size_t S, std::size_t A, typename V, typename T>
  static snapshot_status save(const detector<S, A, V, T>& d, std::uint8_t* buffer, std::size_t capacity) noexcept {
    if (!d.configured()) return snapshot_status::not_configured;
    if (buffer == nullptr || capacity < snapshot_bytes(d)) return snapshot_status::buffer_too_small;
    snapshot_writer w{buffer};
    put_header(w, d, fingerprint(d));
    put_bank(w, d, d.bank_);
    put_counters(w, d);
    w.u32(w.crc ^ 0xFFFFFFFFu);
    return snapshot_status::ok;
  }

  template <std::size_t S, std::size_t A, typename V, typename T>
  static snapshot_status restore(detector<S, A, V, T>& d, const std::uint8_t* data, std::size_t size) noexcept {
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

  template <std::size_t S, std::size_t A, typename V>
  static snapshot_status save(const epoch_detector<S, A, V>& e, std::uint8_t* buffer, std::size_t capacity) noexcept {
    if (e.epoch_length_ == 0) return snapshot_status::not_configured;
    if (buffer == nullptr || capacity < snapshot_bytes(e)) return snapshot_status::buffer_too_small;
    using codec = snapshot_codec<V>;
    snapshot_writer w{buffer};
    put_header(w, e, fingerprint(e));
    put_bank(w, e.primary_, e.bank(0));
    put_bank(w, e.primary_, e.bank(1));
    put_counters(w, e.primary_);
    w.u64(e.samples_);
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
    const bool configured = e.epoch_length_ != 0;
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
        policy.begin_epoch(e.window_share(static_cast<double>(p.window_of[b])));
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
        e.samples_ = samples;
        e.alarm_ = {};
        static_cast<epoch_alarm_record<V>&>(e.alarm_) = a;  // complete: no crossing left to name
        e.windows_started_ = 2 + p.restarts;
        e.next_bank_ = static_cast<unsigned>((1 + p.restarts) % 2);
        e.until_restart_ = w - samples % w;
        for (unsigned b = 0; b < 2; ++b) e.window_of_[b] = p.window_of[b];
        e.prepare_spare_from_scratch();
      }
    }
    return snapshot_status::ok;
  }
};

}  // namespace detail

/// Writes the whole state of a configured monitor (bdd::detector or bdd::epoch_detector) to
/// `buffer`, snapshot_size<Monitor> bytes. Refuses an unconfigured monitor (not_configured) and a
/// buffer of fewer bytes (buffer_too_small), writing nothing.
template <typename Monitor>
snapshot_status save_snapshot(const Monitor& monitor, std::uint8_t* buffer, std::size_t capacity) noexcept {
  return detail::snapshot_access::save(monitor, buffer, capacity);
}

/// Restores a snapshot into a monitor configured exactly as the one that was saved. Checks, in this
/// order: the monitor is configured, the magic, the version, the length against `size`, the CRC-32,
/// the kind, shape, Value type and mode, the configuration's fingerprint, then the contents; any
/// refusal leaves the monitor unchanged. ok: the monitor continues as the saved one would have.
template <typename Monitor>
snapshot_status restore_snapshot(Monitor& monitor, const std::uint8_t* data, std::size_t size) noexcept {
  return detail::snapshot_access::restore(monitor, data, size);
}

/// The configuration fingerprint a snapshot of this monitor carries (0 if it is not configured).
template <typename Monitor>
std::uint32_t snapshot_fingerprint(const Monitor& monitor) noexcept {
  return detail::snapshot_access::fingerprint(monitor);
}

}  // namespace bdd

#endif  // BDD_SNAPSHOT_HPP
