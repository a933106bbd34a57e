// SPDX-License-Identifier: MIT
// bdd/detail/snapshot_codec.hpp -- how a snapshot's fields are written and read: little-endian
// integers through a running CRC-32, each arithmetic type's values and cell sums (with what a read
// sum may be), and the byte counts of a body's parts (bdd/snapshot_format.hpp has the layout).
#ifndef BDD_DETAIL_SNAPSHOT_CODEC_HPP
#define BDD_DETAIL_SNAPSHOT_CODEC_HPP

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "bdd/config.hpp"
#include "bdd/detail/crc32.hpp"
#include "bdd/detail/float_bits.hpp"
#include "bdd/fixed.hpp"
#include "bdd/numeric.hpp"
#include "bdd/status.hpp"

BDD_NAMESPACE_BEGIN
namespace detail {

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
  // A compensated sum as a stream leaves it: a cell never visited holds +0 twice (what a reset
  // writes); else the sum and the compensation are finite, the total sum - compensation within what T
  // samples reach, and the compensation -- the rounding error of the addition that produced the sum
  // -- no larger than the sum. A restored state must be one the detector can go on from and save.
  static bool get_sum(snapshot_reader& r, std::uint32_t visits, accumulator& d) noexcept {
    d.sum = get(r);
    d.compensation = get(r);
    if (visits == 0) return bits_of(d.sum) == 0 && bits_of(d.compensation) == 0;
    return plausible_sum(d.sum, visits) && is_finite(d.compensation) && !(abs(d.sum) < abs(d.compensation)) &&
           plausible_total(static_cast<double>(d.sum) - static_cast<double>(d.compensation), visits);
  }
  static bool plausible_total(double total, std::uint32_t visits) noexcept {
    return abs(total) <= 0x1.8p65 * static_cast<double>(visits);
  }
};

template <>
struct snapshot_codec<double> : floating_snapshot_codec<double> {
  using accumulator = typename numeric_traits<double>::accumulator;
  static constexpr std::size_t sum_bytes = 8;
  static void put_sum(snapshot_writer& w, const accumulator& d) noexcept { put(w, d); }
  static bool get_sum(snapshot_reader& r, std::uint32_t visits, accumulator& d) noexcept {
    d = get(r);
    if (visits == 0) return bits_of(d) == 0;  // +0, what a reset writes (not -0)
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
inline constexpr std::size_t snapshot_counter_bytes = std::size_t{4} * refusal_counters;
template <typename Value>
inline constexpr std::size_t snapshot_epoch_tail_bytes = 8 + (1 + 8 + 8 + 1 + 4 + 4 + 1 + 2 * sizeof(Value));

// The refusal counters update() can raise on a configured detector: bad_state .. count_saturated.
constexpr bool counted_by_update(std::size_t s) noexcept {
  return s >= static_cast<std::size_t>(status::bad_state) && s <= static_cast<std::size_t>(status::count_saturated);
}

}  // namespace detail
BDD_NAMESPACE_END

#endif  // BDD_DETAIL_SNAPSHOT_CODEC_HPP
