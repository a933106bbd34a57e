// SPDX-License-Identifier: MIT
// tests/sample_distribution.cpp -- Algorithm 2: counts, normalisation, the uniform prior, bad input
// and saturating counts.
#include <doctest/doctest.h>

#include <bdd/sample_distribution.hpp>
#include <cmath>
#include <cstdint>
#include <string>

#include "support.hpp"

using bdd::status;

TEST_CASE("sample_distribution: counts and empirical frequencies") {
  bdd::sample_distribution<3, 2> f;
  CHECK(f.observe(0, 1, 2) == status::ok);
  CHECK(f.observe(0, 1, 2) == status::ok);
  CHECK(f.observe(0, 1, 0) == status::ok);
  CHECK(f.observe(2, 0, 1) == status::ok);
  CHECK(f.visits(0, 1) == 3);
  CHECK(f.count(0, 1, 2) == 2);
  CHECK(f.count(0, 1, 0) == 1);
  CHECK(f.count(0, 1, 1) == 0);
  CHECK(f.observed() == 4);
  CHECK(f.probability(0, 1, 2) == doctest::Approx(2.0 / 3.0).epsilon(1e-15));
  CHECK(f.probability(0, 1, 1) == 0.0);
  CHECK(f.probability<float>(2, 0, 1) == 1.0f);
}

TEST_CASE("sample_distribution: an unvisited pair gets the uniform prior 1/States") {
  bdd::sample_distribution<4, 3> f;
  for (std::size_t k = 0; k < 4; ++k) CHECK(f.probability(1, 2, k) == 0.25);
  double row[4] = {9, 9, 9, 9};
  CHECK(f.row(1, 2, row) == status::ok);
  for (double p : row) CHECK(p == 0.25);
}

TEST_CASE("sample_distribution: rows are normalised and converge to the sampled kernel") {
  constexpr std::size_t n = 5;
  bdd::sample_distribution<n, 2> f;
  const double kernel[n] = {0.05, 0.15, 0.6, 0.15, 0.05};
  test::rng g(7);
  constexpr int draws = 400000;
  for (int k = 0; k < draws; ++k) {
    double pick = g.uniform();
    std::size_t next = 0;
    while (next + 1 < n && pick >= kernel[next]) pick -= kernel[next++];
    REQUIRE(f.observe(3, 1, next) == status::ok);
  }
  double row[n];
  REQUIRE(f.row(3, 1, row) == status::ok);
  double total = 0;
  for (std::size_t k = 0; k < n; ++k) {
    total += row[k];
    // binomial standard error sqrt(p(1-p)/n) <= 7.9e-4 here; 5 sigma does not flake
    CHECK(std::fabs(row[k] - kernel[k]) <= 5.0 * std::sqrt(kernel[k] * (1 - kernel[k]) / draws));
    CHECK(row[k] == f.probability(3, 1, k));
  }
  CHECK(total == doctest::Approx(1.0).epsilon(1e-12));
}

TEST_CASE("sample_distribution: bad input is refused and changes no count") {
  bdd::sample_distribution<3, 2> f;
  REQUIRE(f.observe(1, 1, 1) == status::ok);
  CHECK(f.observe(3, 0, 0) == status::bad_state);
  CHECK(f.observe(0, 2, 0) == status::bad_action);
  CHECK(f.observe(0, 0, 3) == status::bad_next_state);
  CHECK(f.observe(9, 9, 9) == status::bad_state);
  CHECK(f.rejections(status::bad_state) == 2);
  CHECK(f.rejections(status::bad_action) == 1);
  CHECK(f.rejections(status::bad_next_state) == 1);
  CHECK(f.observed() == 1);
  CHECK(f.visits(1, 1) == 1);
  for (std::size_t x = 0; x < 3; ++x) {
    for (std::size_t u = 0; u < 2; ++u) {
      for (std::size_t k = 0; k < 3; ++k) CHECK(f.count(x, u, k) == (x == 1 && u == 1 && k == 1 ? 1u : 0u));
    }
  }
  CHECK(std::isnan(f.probability(3, 0, 0)));
  CHECK(std::isnan(f.probability(0, 0, 3)));
  double row[3] = {7, 7, 7};
  CHECK(f.row(3, 0, row) == status::bad_state);
  CHECK(f.row(0, 2, row) == status::bad_action);
  CHECK(row[0] == 7);
  CHECK(f.visits(5, 0) == 0);
  CHECK(f.count(0, 0, 5) == 0);
}

TEST_CASE("sample_distribution: counts saturate at the Count type's maximum") {
  bdd::sample_distribution<2, 1, std::uint8_t> f;
  for (int k = 0; k < 255; ++k) REQUIRE(f.observe(0, 0, static_cast<std::size_t>(k % 2)) == status::ok);
  CHECK(f.visits(0, 0) == 255);
  CHECK(f.observe(0, 0, 1) == status::count_saturated);
  CHECK(f.visits(0, 0) == 255);
  CHECK(f.count(0, 0, 0) == 128);
  CHECK(f.count(0, 0, 1) == 127);
  CHECK(f.observed() == 255);
  CHECK(f.probability(0, 0, 0) + f.probability(0, 0, 1) == doctest::Approx(1.0));
  f.reset();
  CHECK(f.visits(0, 0) == 0);
  CHECK(f.observed() == 0);
  CHECK(f.rejections(status::count_saturated) == 0);
}

TEST_CASE("status: every status has a distinct name") {
  for (std::uint8_t a = 0; a < bdd::status_count; ++a) {
    CHECK(std::string(bdd::to_string(static_cast<status>(a))) != "unknown");
    for (std::uint8_t b = 0; b < a; ++b) {
      CHECK(std::string(bdd::to_string(static_cast<status>(a))) != bdd::to_string(static_cast<status>(b)));
    }
  }
}

TEST_CASE("sample distribution: reset forgets every count - the prior again and then only what follows") {
  bdd::sample_distribution<3, 2> f;
  for (int k = 0; k < 3; ++k) REQUIRE(f.observe(0, 0, 1) == bdd::status::ok);
  f.reset();
  CHECK(f.visits(0, 0) == 0);
  CHECK(f.probability(0, 0, 1) == doctest::Approx(1.0 / 3.0));  // the uniform prior
  REQUIRE(f.observe(0, 0, 2) == bdd::status::ok);
  CHECK(f.probability(0, 0, 1) == 0.0);
  CHECK(f.probability(0, 0, 2) == 1.0);
  CHECK(f.count(0, 0, 1) == 0);
}
