// SPDX-License-Identifier: MIT
// tests/sim/mdp.cpp -- the random-walk model and value iteration.
#include <doctest/doctest.h>

#include <bdd/sim/mdp.hpp>
#include <cmath>

using namespace bdd::sim;

TEST_CASE("random walk: the kernel matches the paper's table - rows sum to one - edges absorb") {
  const finite_mdp m = make_random_walk({});
  REQUIRE(m.states == 11);
  REQUIRE(m.actions == 3);
  for (std::size_t x = 0; x < 11; ++x) {
    for (std::size_t u = 0; u < 3; ++u) {
      double total = 0;
      for (std::size_t k = 0; k < 11; ++k) total += m.p(x, u, k);
      CHECK(total == doctest::Approx(1.0).epsilon(1e-15));
    }
  }
  // interior, far from the edges: s = 0 (index 5), a = +1 (index 2): mass around s' = 1
  CHECK(m.p(5, 2, 4) == 0.05);
  CHECK(m.p(5, 2, 5) == 0.15);
  CHECK(m.p(5, 2, 6) == 0.60);
  CHECK(m.p(5, 2, 7) == 0.15);
  CHECK(m.p(5, 2, 8) == 0.05);
  // near an edge the mass beyond it goes to the edge: s = 4, a = +1 -> s+a = 5: 0.6+0.15+0.05 at 5
  CHECK(m.p(9, 2, 10) == doctest::Approx(0.80));
  CHECK(m.p(9, 2, 9) == doctest::Approx(0.15));
  CHECK(m.p(9, 2, 8) == doctest::Approx(0.05));
  // edges are absorbing under every action
  for (std::size_t u = 0; u < 3; ++u) {
    CHECK(m.p(0, u, 0) == 1.0);
    CHECK(m.p(10, u, 10) == 1.0);
  }
  CHECK(m.absorbing[0]);
  CHECK(m.absorbing[10]);
  CHECK_FALSE(m.absorbing[5]);
  // reward R(x') = 5 - |s'| by default, R(x) as the option
  CHECK(m.r(3, 1, 5) == 5.0);
  CHECK(m.r(3, 1, 0) == 0.0);
  random_walk_options o;
  o.reward = random_walk_options::reward_of::current_state;
  CHECK(make_random_walk(o).r(3, 1, 5) == 3.0);
}

TEST_CASE("value iteration: Q* satisfies the Bellman equation to 1e-12 and the policy points to the centre") {
  const finite_mdp m = make_random_walk({});
  const optimal_values opt = value_iteration(m);
  CHECK(opt.iterations < 200);
  for (std::size_t x = 0; x < 11; ++x) {
    for (std::size_t u = 0; u < 3; ++u) {
      double backup = 0;  // written independently of value_iteration's loop
      for (std::size_t k = 0; k < 11; ++k) {
        double v = opt.q[k * 3];
        for (std::size_t j = 1; j < 3; ++j) v = std::max(v, opt.q[k * 3 + j]);
        backup += m.p(x, u, k) * (m.r(x, u, k) + m.gamma * v);
      }
      CHECK(std::fabs(opt.q[x * 3 + u] - backup) <= 1e-12);
    }
  }
  for (std::size_t x = 1; x < 10; ++x) {
    std::size_t best = 0;
    for (std::size_t u = 1; u < 3; ++u) best = opt.q[x * 3 + u] > opt.q[x * 3 + best] ? u : best;
    if (x < 5) CHECK(best == 2);   // left of the centre: step right
    if (x > 5) CHECK(best == 0);   // right of it: step left
    if (x == 5) CHECK(best == 1);  // at the centre: stay
  }
  CHECK(opt.v[0] == doctest::Approx(0.0));  // R(edge) = 0 forever
  // symmetry of the walk
  for (std::size_t x = 0; x < 11; ++x) CHECK(opt.v[x] == doctest::Approx(opt.v[10 - x]).epsilon(1e-12));
}
