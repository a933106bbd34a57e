// SPDX-License-Identifier: MIT
// bdd/snapshot_format.hpp -- the bytes of a snapshot (bdd/snapshot.hpp saves and restores them):
// their layout, what reading a frame reports, and the size a monitor's snapshot takes.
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
//       28      1  number of refusal counters (refusal_counters, 13)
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
#ifndef BDD_SNAPSHOT_FORMAT_HPP
#define BDD_SNAPSHOT_FORMAT_HPP

#include <cstddef>
#include <cstdint>

#include "bdd/config.hpp"
#include "bdd/detail/crc32.hpp"
#include "bdd/detail/snapshot_codec.hpp"
#include "bdd/detector.hpp"
#include "bdd/epoch_detector.hpp"

BDD_NAMESPACE_BEGIN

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

struct detector_snapshot;   // bdd/detail/detector_snapshot.hpp
struct epoch_snapshot;      // bdd/detail/epoch_snapshot.hpp
struct deviation_snapshot;  // bdd/detail/deviation_snapshot.hpp

// A monitor type's snapshot: its kind byte, its length for `cells` cells, and what writes and reads it.
template <typename Monitor>
struct snapshot_traits;

// The deviation core's (its rows and columns are the header's states and actions), which the tabular
// detector's and the deviation detector's are.
template <std::size_t S, std::size_t A, typename V, typename T>
struct snapshot_traits<deviation_core<S, A, V, T>> {
  using access = detector_snapshot;
  static_assert(S != dynamic_extent || A == dynamic_extent, "");
  static constexpr std::uint8_t kind = 1;
  static constexpr std::size_t size(std::size_t cells) noexcept {
    return snapshot_header_size + snapshot_bank_bytes<V>(cells) + snapshot_counter_bytes + 4;
  }
};
template <std::size_t S, std::size_t A, typename V, typename T>
struct snapshot_traits<detector<S, A, V, T>> : snapshot_traits<deviation_core<S, A, V, T>> {};
template <std::size_t S, std::size_t A, typename V>
struct snapshot_traits<epoch_detector<S, A, V>> {
  using access = epoch_snapshot;
  static constexpr std::uint8_t kind = 2;
  static constexpr std::size_t size(std::size_t cells) noexcept {
    return snapshot_header_size + 2 * snapshot_bank_bytes<V>(cells) + snapshot_counter_bytes +
           snapshot_epoch_tail_bytes<V> + 4;
  }
};

// A deviation detector's snapshot is its core's (one row of Cells cells).
template <std::size_t C, typename V, typename T>
struct snapshot_traits<deviation_detector<C, V, T>> {
  using access = deviation_snapshot;
  static constexpr std::uint8_t kind = 1;
  static constexpr std::size_t size(std::size_t cells) noexcept {
    return snapshot_traits<deviation_core<C == dynamic_extent ? dynamic_extent : 1, C, V, T>>::size(cells);
  }
};
template <std::size_t C, typename V>
struct snapshot_traits<deviation_epoch_detector<C, V>> {
  using access = deviation_snapshot;
  static constexpr std::uint8_t kind = 2;
  static constexpr std::size_t size(std::size_t cells) noexcept {
    return snapshot_traits<epoch_detector<C == dynamic_extent ? dynamic_extent : 1, C, V>>::size(cells);
  }
};

}  // namespace detail

/// The bytes a snapshot of a Monitor takes (any detector type of this library with a compile-time
/// shape), as a constant expression: `std::uint8_t buffer[bdd::snapshot_size<decltype(d)>()];`.
/// A run-time shape's size is known only once init() has given it: snapshot_size(monitor).
template <typename Monitor>
constexpr std::size_t snapshot_size() noexcept {
  static_assert(Monitor::cells != dynamic_extent,
                "a run-time shape's snapshot size is snapshot_size(monitor), from the shape init() gave it");
  return detail::snapshot_traits<Monitor>::size(Monitor::cells);
}

/// The bytes a snapshot of this monitor takes: snapshot_size<Monitor>() for a compile-time shape;
/// for a run-time shape, from the shape init() gave it (before init(), the size of no cells).
template <typename Monitor>
constexpr std::size_t snapshot_size(const Monitor& monitor) noexcept {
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

BDD_NAMESPACE_END

#endif  // BDD_SNAPSHOT_FORMAT_HPP
