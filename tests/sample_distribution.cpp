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

TEST_CASE("dynamic_sample_distribution: the compile-time estimator's counts and estimates at any shape") {
  // Random transitions (bad indices among them) into both: every status, count, probability, row
  // and refusal count agrees.
  bdd::sample_distribution<5, 3> fixed;
  bdd::dynamic_sample_distribution<> dynamic;
  alignas(bdd::storage_alignment) unsigned char storage[4 * (15 + 75)];
  REQUIRE(bdd::dynamic_sample_distribution<>::storage_bytes(5, 3) == sizeof storage);
  REQUIRE(dynamic.init(5, 3, storage, sizeof storage) == bdd::storage_status::ok);
  CHECK(dynamic.state_count() == 5);
  CHECK(dynamic.action_count() == 3);
  test::rng g(17);
  for (int k = 0; k < 5000; ++k) {
    const std::size_t x = g.below(6), u = g.below(4), xn = g.below(6);
    REQUIRE(dynamic.observe(x, u, xn) == fixed.observe(x, u, xn));
  }
  CHECK(dynamic.observed() == fixed.observed());
  for (std::size_t x = 0; x < 6; ++x) {
    for (std::size_t u = 0; u < 4; ++u) {
      CHECK(dynamic.visits(x, u) == fixed.visits(x, u));
      double a[5] = {}, b[5] = {};
      CHECK(dynamic.row<double>(x, u, a) == fixed.row(x, u, b));
      for (std::size_t xn = 0; xn < 6; ++xn) {
        CHECK(dynamic.count(x, u, xn) == fixed.count(x, u, xn));
        const double p = dynamic.probability(x, u, xn), q = fixed.probability(x, u, xn);
        CHECK((p == q || (std::isnan(p) && std::isnan(q))));
        if (xn < 5) CHECK(a[xn] == b[xn]);
      }
    }
  }
  for (const status s : {status::bad_state, status::bad_action, status::bad_next_state}) {
    CHECK(dynamic.rejections(s) == fixed.rejections(s));
    CHECK(dynamic.rejections(s) > 0);
  }
  dynamic.reset();
  CHECK(dynamic.observed() == 0);
  CHECK(dynamic.probability(1, 1, 1) == 0.2);
}

TEST_CASE("dynamic_sample_distribution: before init nothing is counted - a refused init changes nothing") {
  bdd::dynamic_sample_distribution<> d;
  CHECK(d.observe(0, 0, 0) == status::bad_state);  // shape 0 x 0: no table is read
  CHECK(d.visits(0, 0) == 0);
  double row[1] = {7};
  CHECK(d.row<double>(0, 0, row) == status::bad_state);
  CHECK(row[0] == 7);
  using dyn = bdd::dynamic_sample_distribution<>;
  CHECK(dyn::storage_bytes(0, 3) == 0);
  CHECK(dyn::storage_bytes(3, 0) == 0);
  CHECK(dyn::storage_bytes(1 << 15, 1 << 4) == 0);            // 2^34 counts: beyond max_dynamic_transition_counts
  CHECK(dyn::storage_bytes(500, 6) == 4 * (3000 + 1500000));  // Taxi
  // Exactly max_dynamic_transition_counts counts is a shape it takes; one state more is not.
  static_assert(std::size_t{8192} * 8192 * 4 == bdd::max_dynamic_transition_counts);
  CHECK(dyn::shape_valid(8192, 4));
  CHECK(dyn::storage_bytes(8192, 4) == 4 * (8192 * 4 + bdd::max_dynamic_transition_counts));
  CHECK_FALSE(dyn::shape_valid(8193, 4));
  CHECK(dyn::storage_bytes(8193, 4) == 0);
  alignas(bdd::storage_alignment) unsigned char storage[4 * (6 + 18) + 8];
  REQUIRE(d.init(3, 2, storage, sizeof storage) == bdd::storage_status::ok);
  REQUIRE(d.observe(2, 1, 0) == status::ok);
  CHECK(d.init(0, 2, storage, sizeof storage) == bdd::storage_status::bad_shape);
  CHECK(d.init(3, 2, nullptr, sizeof storage) == bdd::storage_status::no_storage);
  CHECK(d.init(3, 2, storage + 1, sizeof storage - 1) == bdd::storage_status::misaligned);
  CHECK(d.init(3, 2, storage, dyn::storage_bytes(3, 2) - 1) == bdd::storage_status::too_small);
  CHECK(d.state_count() == 3);  // every refusal left it as it was
  CHECK(d.visits(2, 1) == 1);
  CHECK(d.observed() == 1);
  // A second init starts afresh: the buffer's contents do not matter.
  for (unsigned char& b : storage) b = 0xA5;
  REQUIRE(d.init(2, 2, storage, sizeof storage) == bdd::storage_status::ok);
  CHECK(d.observed() == 0);
  CHECK(d.visits(1, 1) == 0);
  CHECK(d.probability(1, 1, 0) == 0.5);
}
