// SPDX-License-Identifier: MIT
// bdd/sim/rng.hpp -- the harness's random numbers: xoshiro256** streams keyed by (seed, indices).
//
// Every trial gets its own stream, derived from the run's seed and the trial's coordinates (grid
// point, trial index, phase) by a splitmix64 hash. No stream depends on which thread runs it or in
// which order, so a seed gives bit-identical results whatever the thread count.
#ifndef BDD_SIM_RNG_HPP
#define BDD_SIM_RNG_HPP

#include <cstdint>

namespace bdd::sim {

constexpr std::uint64_t splitmix64(std::uint64_t z) noexcept {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// A key for a stream: the seed folded with any number of coordinates.
constexpr std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t a, std::uint64_t b = 0,
                                    std::uint64_t c = 0) noexcept {
  return splitmix64(splitmix64(splitmix64(splitmix64(seed) ^ a) ^ b) ^ c);
}

/// xoshiro256** (Blackman & Vigna): 4 words of state, about a nanosecond a draw.
class rng {
 public:
  explicit constexpr rng(std::uint64_t seed) noexcept : s_{} {
    std::uint64_t z = seed;
    for (auto& w : s_) w = splitmix64(z += 0x9E3779B97F4A7C15ull);
  }
  constexpr std::uint64_t next() noexcept {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  /// Uniform in [0, 1) with 53 random bits.
  double uniform() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// Uniform integer in [0, n) by the multiply-shift method (bias below n / 2^32, negligible here).
  std::uint32_t below(std::uint32_t n) noexcept { return static_cast<std::uint32_t>(((next() >> 32) * n) >> 32); }

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) noexcept { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
};

}  // namespace bdd::sim

#endif  // BDD_SIM_RNG_HPP
