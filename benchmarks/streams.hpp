// SPDX-License-Identifier: MIT
// benchmarks/streams.hpp -- the sample streams and the Q-hat table the host benchmarks feed the
// detector and the floor with, shared so that every program measures the same data.
#ifndef BDD_BENCHMARKS_STREAMS_HPP
#define BDD_BENCHMARKS_STREAMS_HPP

#include <bdd/numeric.hpp>
#include <bdd/sim/rng.hpp>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace streams {

// 2^16 transitions of 24 bytes: 1.5 MB, read in order (the prefetcher streams it); the cells they
// index stay in cache. Streams of 2^10 and 2^12 (in L1 and L2) gave the same update()/floor ratios
// over the 8 code placements on the development VM (Q16.16: 1.30 / 1.30 / 1.28 at the median, one
// interleaved run).
inline constexpr std::size_t stream_length = 1 << 16;

struct transition {
  std::uint32_t x, u, xn;
  double r;
};

template <std::size_t S, std::size_t A>
inline const std::vector<transition>& random_stream() {
  static const std::vector<transition> s = [] {
    std::vector<transition> out(stream_length);
    std::uint64_t z = 12345;
    for (auto& t : out) {
      z = bdd::sim::splitmix64(z);
      t = {static_cast<std::uint32_t>((z >> 8) % S), static_cast<std::uint32_t>((z >> 24) % A),
           static_cast<std::uint32_t>((z >> 40) % S), static_cast<double>((z >> 56) % 6)};
    }
    return out;
  }();
  return s;
}
// The read-modify-write dependency case: every sample hits the same cell.
inline const std::vector<transition>& repeated_stream() {
  static const std::vector<transition> s(stream_length, transition{5, 1, 5, 5.0});
  return s;
}

template <std::size_t S, std::size_t A>
void q_table(double (&q)[S][A]) {
  for (std::size_t x = 0; x < S; ++x) {
    for (std::size_t u = 0; u < A; ++u) q[x][u] = 4.0 + 0.01 * static_cast<double>((x * 7 + u * 3) % 17);
  }
}

template <typename Value>
std::vector<Value> rewards_of(const std::vector<transition>& s) {
  std::vector<Value> r;
  for (const auto& t : s) r.push_back(bdd::numeric_traits<Value>::from_double(t.r));
  return r;
}

}  // namespace streams

#endif  // BDD_BENCHMARKS_STREAMS_HPP
