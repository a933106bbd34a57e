// SPDX-License-Identifier: MIT
// bdd/detail/crc32.hpp -- the CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320, initial value and
// final xor 0xFFFFFFFF) that frames a snapshot and fingerprints a configuration.
#ifndef BDD_DETAIL_CRC32_HPP
#define BDD_DETAIL_CRC32_HPP

#include <cstddef>
#include <cstdint>

#include "bdd/config.hpp"

BDD_NAMESPACE_BEGIN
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

}  // namespace detail
BDD_NAMESPACE_END

#endif  // BDD_DETAIL_CRC32_HPP
