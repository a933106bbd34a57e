// SPDX-License-Identifier: MIT
// benchmarks/count_driver.cpp -- runs detector::update (or check) a given number of times on a fixed
// stream, for instruction counting under callgrind: the difference between two runs with different
// counts is the exact cost of the extra calls, setup cancelled out.
//   bdd_count_driver q16_16|float|double|q16_16_armed|q16_16_sequential|floor update|check N
//   bdd_count_driver deviation_q16_16|deviation_float|deviation_double|deviation_q16_16_armed|
//                    deviation_q16_16_sequential update N
//   (floor and the deviation detector: update only)
#include <bdd/detector.hpp>
#include <bdd/deviation_detector.hpp>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "floor_model.hpp"

namespace {

struct sample {
  unsigned char x, u, xn, r;
};
sample stream[4096];

template <typename Value, typename Threshold>
int run(bool check, unsigned long n, bool armed = false) {
  double q[11][3];
  for (int x = 0; x < 11; ++x) {
    for (int u = 0; u < 3; ++u) q[x][u] = 4.0 + 0.01 * ((x * 7 + u * 3) % 17);
  }
  using detector_type = bdd::detector<11, 3, Value, Threshold>;
  static detector_type d;
  // Sequential, or paper mode "armed": the latch is tested after every sample (min_samples 0) -- the
  // path an always-on monitor runs, and Algorithm 1's after its warm-up; paper: min_samples = max_samples,
  // the plain accumulation path. epsilon_bar = 1000: no alarm ends the test path part way.
  const bool latch_every_sample = !Threshold::prunes || armed;
  if (d.configure_from_double(q, 0.4, 1e3, latch_every_sample ? 0 : detector_type::max_samples()) != bdd::status::ok) {
    std::fprintf(stderr, "configure_from_double refused the driver's configuration\n");
    return 1;
  }
  // Through volatile member pointers: update() and check() stay out of line, so callgrind can
  // attribute instructions to them alone (instruction_counts.cmake reads those per-function totals).
  static bdd::status (detector_type::*volatile update_fn)(std::size_t, std::size_t, Value, std::size_t) =
      &detector_type::update;
  static bdd::verdict<Value> (detector_type::*volatile check_fn)() const = &detector_type::check;
  using traits = bdd::numeric_traits<Value>;
  Value rewards[6];
  for (int k = 0; k < 6; ++k) rewards[k] = traits::from_double(k);
  unsigned long long acc = 0;
  if (!check) {
    for (unsigned long i = 0; i < n; ++i) {
      const sample& s = stream[i & 4095];
      acc += static_cast<unsigned>((d.*update_fn)(s.x, s.u, rewards[s.r], s.xn));
    }
  } else {
    for (const sample& s : stream) {
      if (d.update(s.x, s.u, rewards[s.r], s.xn) != bdd::status::ok) {
        std::fprintf(stderr, "update() refused a sample of the stream check() is counted on\n");
        return 1;
      }
    }
    for (unsigned long i = 0; i < n; ++i) acc += (d.*check_fn)().cells_kept;
  }
  std::printf("%llu\n", acc);
  // Every status must be ok (0): a refused sample would count the refusal path, not update()'s.
  if (!check && acc != 0) {
    std::fprintf(stderr, "update() refused samples\n");
    return 1;
  }
  return 0;
}

// deviation_detector::update(cell, d) on the same stream: the tabular detector's own deviations
// d = Q-hat(x,u) - r - gamma * V-hat(x') at cell x * 3 + u, formed once before the loop, so that the
// count is the deviation detector's alone (what a controller that forms d itself pays on top).
template <typename Value, typename Threshold>
int run_deviation(unsigned long n, bool armed = false) {
  double q[11][3];
  for (int x = 0; x < 11; ++x) {
    for (int u = 0; u < 3; ++u) q[x][u] = 4.0 + 0.01 * ((x * 7 + u * 3) % 17);
  }
  using tabular_type = bdd::detector<11, 3, Value, Threshold>;
  using detector_type = bdd::deviation_detector<33, Value, Threshold>;
  static tabular_type tabular;
  static detector_type d;
  const bool latch_every_sample = !Threshold::prunes || armed;
  if (tabular.configure_from_double(q, 0.4, 1e3) != bdd::status::ok ||
      d.configure(tabular.bound(), latch_every_sample ? 0 : d.max_samples()) != bdd::status::ok) {
    std::fprintf(stderr, "the deviation detector refused the driver's configuration\n");
    return 1;
  }
  static bdd::status (detector_type::*volatile update_fn)(std::size_t, Value) = &detector_type::update;
  using traits = bdd::numeric_traits<Value>;
  static Value deviations[4096];
  for (std::size_t i = 0; i < 4096; ++i) {
    const sample& s = stream[i];
    const Value r = traits::from_double(s.r);
    deviations[i] = tabular.q_hat(s.x, s.u) - r - tabular.discounted_value(s.xn);
  }
  unsigned long long acc = 0;
  for (unsigned long i = 0; i < n; ++i) {
    const sample& s = stream[i & 4095];
    acc += static_cast<unsigned>((d.*update_fn)(static_cast<std::size_t>(s.x) * 3 + s.u, deviations[i & 4095]));
  }
  std::printf("%llu\n", acc);
  if (acc != 0) {
    std::fprintf(stderr, "update() refused samples\n");
    return 1;
  }
  return 0;
}

// The same loop around the floor (floor_model.hpp), called the same way: the difference between
// update() and floor_loop::update() is what the detector adds to the unavoidable work.
int run_floor(unsigned long n) {
  using floor_type = baseline::floor_loop<11, 3>;
  static floor_type f;
  static void (floor_type::*volatile update_fn)(std::size_t, std::size_t, std::int32_t, std::size_t) =
      &floor_type::update;
  const std::int32_t rewards[6] = {0, 65536, 131072, 196608, 262144, 327680};
  for (unsigned long i = 0; i < n; ++i) {
    const sample& s = stream[i & 4095];
    (f.*update_fn)(s.x, s.u, rewards[s.r], s.xn);
  }
  std::printf("%lld %u\n", static_cast<long long>(f.sum[0]), f.count[0]);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: bdd_count_driver q16_16|float|double update|check N\n");
    return 2;
  }
  unsigned long long z = 99;
  for (sample& s : stream) {
    z = z * 6364136223846793005ull + 1442695040888963407ull;
    s = {static_cast<unsigned char>((z >> 33) % 11), static_cast<unsigned char>((z >> 40) % 3),
         static_cast<unsigned char>((z >> 48) % 11), static_cast<unsigned char>((z >> 56) % 6)};
  }
  const bool check = std::strcmp(argv[2], "check") == 0;
  if (std::strcmp(argv[1], "floor") == 0) return run_floor(std::strtoul(argv[3], nullptr, 10));
  const unsigned long n = std::strtoul(argv[3], nullptr, 10);
  if (std::strcmp(argv[1], "q16_16") == 0) return run<bdd::q16_16, bdd::paper_threshold<bdd::q16_16>>(check, n);
  if (std::strcmp(argv[1], "float") == 0) return run<float, bdd::paper_threshold<float>>(check, n);
  if (std::strcmp(argv[1], "double") == 0) return run<double, bdd::paper_threshold<double>>(check, n);
  if (std::strcmp(argv[1], "q16_16_armed") == 0)
    return run<bdd::q16_16, bdd::paper_threshold<bdd::q16_16>>(check, n, true);
  if (std::strcmp(argv[1], "q16_16_sequential") == 0) {
    return run<bdd::q16_16, bdd::sequential_threshold<bdd::q16_16>>(check, n);
  }
  if (std::strcmp(argv[1], "deviation_q16_16") == 0)
    return run_deviation<bdd::q16_16, bdd::paper_threshold<bdd::q16_16>>(n);
  if (std::strcmp(argv[1], "deviation_float") == 0) return run_deviation<float, bdd::paper_threshold<float>>(n);
  if (std::strcmp(argv[1], "deviation_double") == 0) return run_deviation<double, bdd::paper_threshold<double>>(n);
  if (std::strcmp(argv[1], "deviation_q16_16_armed") == 0) {
    return run_deviation<bdd::q16_16, bdd::paper_threshold<bdd::q16_16>>(n, true);
  }
  if (std::strcmp(argv[1], "deviation_q16_16_sequential") == 0) {
    return run_deviation<bdd::q16_16, bdd::sequential_threshold<bdd::q16_16>>(n);
  }
  std::fprintf(stderr, "unknown arithmetic %s\n", argv[1]);
  return 2;
}
