// SPDX-License-Identifier: MIT
// tests/support.hpp -- what several suites share: a seeded generator, a plain reference of
// Algorithm 1 in double precision written as directly from the paper as possible, and the checks
// that two monitors' verdicts and alarms agree bit for bit.
#ifndef BDD_TESTS_SUPPORT_HPP
#define BDD_TESTS_SUPPORT_HPP

#include <doctest/doctest.h>

#include <bdd/detector.hpp>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

BDD_NAMESPACE_BEGIN
namespace detail {
// Test-only door into the detector: start counters and sums near their limits.
struct detector_test_access {
  // Starts cell (x, u) at deviation sum D (what sum_as_double reports) after `visits` visits.
  template <typename Detector>
  static void set_cell(Detector& d, std::size_t x, std::size_t u, typename Detector::accumulator_type sum,
                       std::uint32_t visits) {
    const std::size_t i = x * d.action_count() + u;
    const std::uint64_t t_c = d.bank_.samples() - d.bank_.visits[i] + visits;
    // deviation() is its own inverse: applied to D it gives what the cell stores (numeric.hpp)
    d.bank_.sums[i] = numeric_traits<typename Detector::value_type>::deviation(sum, visits, d.q_entry(i));
    d.bank_.visits[i] = visits;
    d.resume(d.bank_, t_c);  // as a restored snapshot would continue
  }
  // Starts the count of refusals for one reason at n.
  template <typename Detector>
  static void set_rejections(Detector& d, status reason, std::uint32_t n) {
    d.rejections_[static_cast<std::size_t>(reason)] = n;
  }
};
}  // namespace detail
BDD_NAMESPACE_END

namespace test {

__extension__ typedef unsigned __int128 u128;  // exact references for 64x32-bit products

/// Whether two values are the same bit for bit (fixed point: the raw integer; floating: the pattern).
template <typename Value>
bool same_bits(Value a, Value b) {
  if constexpr (bdd::is_fixed_v<Value>) {
    return a.raw() == b.raw();
  } else {
    return std::memcmp(&a, &b, sizeof a) == 0;
  }
}

/// Two verdicts (of any two monitors, any shapes) that agree field for field, values bit for bit.
template <typename A, typename B>
void require_same_verdict(const A& a, const B& b) {
  REQUIRE(a.breach == b.breach);
  REQUIRE(a.x == b.x);
  REQUIRE(a.u == b.u);
  REQUIRE(a.sign == b.sign);
  REQUIRE(a.cells_kept == b.cells_kept);
  REQUIRE(a.samples == b.samples);
  REQUIRE(test::same_bits(a.statistic, b.statistic));
  REQUIRE(test::same_bits(a.bound, b.bound));
  REQUIRE(test::same_bits(a.threshold, b.threshold));
}
/// Two latched alarm records that agree field for field, values bit for bit.
template <typename A, typename B>
void require_same_alarm(const A& a, const B& b) {
  REQUIRE(a.raised == b.raised);
  REQUIRE(a.sample == b.sample);
  REQUIRE(a.x == b.x);
  REQUIRE(a.u == b.u);
  REQUIRE(a.sign == b.sign);
  REQUIRE(test::same_bits(a.statistic, b.statistic));
  REQUIRE(test::same_bits(a.threshold, b.threshold));
}

/// splitmix64: tiny, seedable, good enough for test streams.
struct rng {
  std::uint64_t state;
  explicit rng(std::uint64_t seed) : state(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(uniform() * static_cast<double>(n)); }
};

/// Algorithm 1 in double, from the paper: D += Q(x,u) - r - gamma*max_u Q(x',u); prune
/// T <= t_c / (2NM); breach iff max |D/T| > (1+gamma)*eps.
struct reference_detector {
  std::size_t states, actions;
  std::vector<double> q, d;
  std::vector<std::uint64_t> t;
  double gamma, epsilon_bar;
  std::uint64_t samples = 0;

  reference_detector(std::size_t n, std::size_t m, const double* q_hat, double g, double eps)
      : states(n), actions(m), q(q_hat, q_hat + n * m), d(n * m, 0.0), t(n * m, 0), gamma(g), epsilon_bar(eps) {}

  double v_hat(std::size_t k) const {
    double best = q[k * actions];
    for (std::size_t j = 1; j < actions; ++j) best = std::max(best, q[k * actions + j]);
    return best;
  }
  void update(std::size_t x, std::size_t u, double r, std::size_t xn) {
    d[x * actions + u] += q[x * actions + u] - r - gamma * v_hat(xn);
    t[x * actions + u] += 1;
    samples += 1;
  }
  bool kept(std::size_t i) const {
    return static_cast<double>(t[i]) > static_cast<double>(samples) / (2.0 * double(states * actions));
  }
  double mean(std::size_t i) const { return d[i] / static_cast<double>(t[i]); }
  double bound() const { return (1.0 + gamma) * epsilon_bar; }
  struct result {
    bool breach = false;
    double max_abs_mean = 0;
    std::size_t cell = bdd::no_cell;
    double second = 0;  // second largest |mean| among kept cells
    std::size_t kept = 0;
  };
  result check() const {
    result r;
    for (std::size_t i = 0; i < d.size(); ++i) {
      if (!kept(i)) continue;
      ++r.kept;
      const double m = std::fabs(mean(i));
      if (r.cell == bdd::no_cell || m > r.max_abs_mean) {
        r.second = r.max_abs_mean;
        r.max_abs_mean = m;
        r.cell = i;
      } else if (m > r.second) {
        r.second = m;
      }
    }
    r.breach = r.cell != bdd::no_cell && r.max_abs_mean > bound();
    return r;
  }
};

template <typename Value>
double to_double(Value v) {
  return bdd::numeric_traits<Value>::to_double(v);
}
template <typename Value>
Value from_double(double v) {
  return bdd::numeric_traits<Value>::from_double(v);
}

// Window n's table of an epoch detector, built at once from a configured table, buckets `top`
// down (as the epoch detector builds it), and the steps it took.
template <typename Value>
unsigned window_table(bdd::sequential_threshold<Value>& t, double n, unsigned top) {
  using job_type = bdd::detail::window_table_steps<Value>;
  typename job_type::terms shared;
  job_type::fill(shared, t);
  job_type job;
  job.start(t, n, top, 0, shared.base);
  unsigned steps = 0;  // one past the bound at most: a job that never ends fails the bound's check
  for (; !job.done() && steps <= job_type::max_steps(top); ++steps) job.step(t, shared.growth, shared.scale);
  return steps;
}

}  // namespace test

#endif  // BDD_TESTS_SUPPORT_HPP
