// SPDX-License-Identifier: MIT
// benchmarks/baselines.hpp -- what bdd::detector is measured against.
//
// naive_detector: Algorithm 1 as most people would first write it -- doubles, V-hat recomputed as the
// max over Q-hat's row on every update, the mean kept by a division on every update, and a check that
// divides every cell. floor_loop (floor_model.hpp): the physical limit of a per-cell accumulator -- the
// loads and the read-modify-write of one sum and one counter per sample, nothing validated.
#ifndef BDD_BENCHMARKS_BASELINES_HPP
#define BDD_BENCHMARKS_BASELINES_HPP

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "floor_model.hpp"

namespace baseline {

template <std::size_t S, std::size_t A>
struct naive_detector {
  double q[S][A];
  double gamma, bound;
  double sum[S][A] = {}, mean[S][A] = {};
  std::uint64_t count[S][A] = {};
  std::uint64_t samples = 0;
  bool update(std::size_t x, std::size_t u, double r, std::size_t xn) {
    if (x >= S || u >= A || xn >= S || !std::isfinite(r)) return false;
    double v = q[xn][0];
    for (std::size_t j = 1; j < A; ++j) v = std::max(v, q[xn][j]);
    sum[x][u] += q[x][u] - r - gamma * v;
    count[x][u] += 1;
    mean[x][u] = sum[x][u] / static_cast<double>(count[x][u]);
    ++samples;
    return true;
  }
  bool check() const {
    double best = 0;
    for (std::size_t x = 0; x < S; ++x) {
      for (std::size_t u = 0; u < A; ++u) {
        if (static_cast<double>(count[x][u]) <= static_cast<double>(samples) / (2.0 * S * A)) continue;
        best = std::max(best, std::fabs(sum[x][u] / static_cast<double>(count[x][u])));
      }
    }
    return best > bound;
  }
};

}  // namespace baseline

#endif
