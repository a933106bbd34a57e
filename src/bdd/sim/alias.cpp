// SPDX-License-Identifier: MIT
#include "bdd/sim/alias.hpp"

#include <cmath>

namespace bdd::sim {

alias_tables::alias_tables(const double* probabilities, std::size_t rows, std::size_t width)
    : width_(width), entries_(rows * width) {
  std::vector<double> scaled(width);
  std::vector<std::size_t> small, large;
  for (std::size_t r = 0; r < rows; ++r) {
    const double* p = probabilities + r * width;
    double total = 0;
    for (std::size_t k = 0; k < width; ++k) total += p[k];
    small.clear();
    large.clear();
    for (std::size_t k = 0; k < width; ++k) {
      scaled[k] = p[k] / total * static_cast<double>(width);
      (scaled[k] < 1.0 ? small : large).push_back(k);
    }
    entry* e = &entries_[r * width];
    while (!small.empty() && !large.empty()) {
      const std::size_t s = small.back(), l = large.back();
      small.pop_back();
      e[s].threshold = static_cast<std::uint32_t>(std::ldexp(scaled[s], 32));
      e[s].alias = static_cast<std::uint32_t>(l);
      scaled[l] -= 1.0 - scaled[s];
      if (scaled[l] < 1.0) {
        large.pop_back();
        small.push_back(l);
      }
    }
    // What remains has probability 1 up to rounding: always keep the column.
    for (std::size_t k : large) e[k] = {0xFFFFFFFFu, static_cast<std::uint32_t>(k)};
    for (std::size_t k : small) e[k] = {0xFFFFFFFFu, static_cast<std::uint32_t>(k)};
  }
}

}  // namespace bdd::sim
