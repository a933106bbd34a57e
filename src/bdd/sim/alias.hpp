// SPDX-License-Identifier: MIT
// bdd/sim/alias.hpp -- Walker's alias method: O(1) sampling from a finite distribution.
//
// One 32-bit random number picks both the column and the coin: c = u32 * n, column = c >> 32 and
// the low 32 bits of c, uniform over [0, 2^32) given the column, are compared with the column's
// threshold. The thresholds are 32-bit, so each probability is represented to within 2^-32.
#ifndef BDD_SIM_ALIAS_HPP
#define BDD_SIM_ALIAS_HPP

#include <cstddef>
#include <cstdint>
#include <vector>

namespace bdd::sim {

/// Alias tables for many rows of one width, stored contiguously.
class alias_tables {
 public:
  alias_tables() = default;
  /// rows x width probabilities, row-major; each row must sum to 1 (within rounding).
  alias_tables(const double* probabilities, std::size_t rows, std::size_t width);

  struct entry {
    std::uint32_t threshold;  // keep the column iff the coin is below this (2^32 scale)
    std::uint32_t alias;
  };

  std::size_t width() const noexcept { return width_; }
  const entry* data() const noexcept { return entries_.data(); }
  std::uint32_t sample(std::size_t row, std::uint32_t random32) const noexcept {
    return sample(entries_.data(), width_, row, random32);
  }
  /// The same on a raw table, for loops that keep the pointer and a compile-time width in registers.
  /// Branch-free: the coin is a fair 50/50 guess for the branch predictor on most rows.
  static std::uint32_t sample(const entry* table, std::size_t width, std::size_t row, std::uint32_t random32) noexcept {
    const std::uint64_t c = static_cast<std::uint64_t>(random32) * width;
    const auto column = static_cast<std::uint32_t>(c >> 32);
    const entry e = table[row * width + column];
    const std::uint32_t keep = 0u - static_cast<std::uint32_t>(static_cast<std::uint32_t>(c) < e.threshold);
    return e.alias ^ ((column ^ e.alias) & keep);
  }

 private:
  std::size_t width_ = 0;
  std::vector<entry> entries_;
};

}  // namespace bdd::sim

#endif  // BDD_SIM_ALIAS_HPP
