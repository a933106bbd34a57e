// SPDX-License-Identifier: MIT
// tests/c_api/c_api.cpp -- the C interface: the C example (example.c, built as C99 with warnings as
// errors) reaches the verdicts the C++ API reaches on the same input.
#include <doctest/doctest.h>

#include <bdd/detector.hpp>
#include <bdd/snapshot.hpp>
#include <vector>

extern "C" {
#include "monitors.h"
}

TEST_CASE("C API: the README example in C reaches the C++ API's verdicts") {
  // the C++ API on the same input, against the values example.c checks
  const double q[3][2] = {{4.0, 5.0}, {6.0, 7.5}, {5.0, 4.5}};
  auto d = bdd::detector<3, 2, bdd::q16_16>::from_double(q, 0.4, 0.2, 30);
  for (int k = 0; k < 300 && !d.breached(); ++k) {
    REQUIRE(d.update(static_cast<std::size_t>(k % 3), 1, bdd::q16_16(3), static_cast<std::size_t>((k + 1) % 3)) ==
            bdd::status::ok);
  }
  REQUIRE(d.breached());
  CHECK(d.alarm().sample == README_ALARM_SAMPLE);
  CHECK(d.alarm().x == README_CELL_X);
  CHECK(d.alarm().u == README_CELL_U);
  // and the C program, which checks itself and returns the number of the first failed check
  CHECK(run_readme_example() == 0);
  // the C detector's verdict equals the C++ one field by field
  readme_monitor m = {};
  REQUIRE(readme_monitor_configure(&m, &q[0][0], 0.4, 0.2, 30, nullptr) == BDD_OK);
  for (int k = 0; k < 300; ++k) {
    REQUIRE(readme_monitor_update(&m, static_cast<std::size_t>(k % 3), 1, 3 * 65536,
                                  static_cast<std::size_t>((k + 1) % 3)) == BDD_OK);
  }
  auto e = bdd::detector<3, 2, bdd::q16_16>::from_double(q, 0.4, 0.2, 30);
  for (int k = 0; k < 300; ++k) {
    REQUIRE(e.update(static_cast<std::size_t>(k % 3), 1, bdd::q16_16(3), static_cast<std::size_t>((k + 1) % 3)) ==
            bdd::status::ok);
  }
  const bdd_verdict c = readme_monitor_check(&m);
  const auto cpp = e.check();
  CHECK(c.breach == cpp.breach);
  CHECK(c.x == cpp.x);
  CHECK(c.u == cpp.u);
  CHECK(c.sign == cpp.sign);
  CHECK(c.cells_kept == cpp.cells_kept);
  CHECK(c.samples == cpp.samples);
  CHECK(c.max_abs_mean == cpp.max_abs_mean.to_double());
  CHECK(c.bound == cpp.bound.to_double());
  CHECK(readme_monitor_samples(&m) == e.samples());
  // and its snapshot is the C++ detector's, byte for byte
  REQUIRE(readme_monitor_snapshot_size() == bdd::snapshot_size<decltype(e)>);
  std::vector<std::uint8_t> from_c(readme_monitor_snapshot_size()), from_cpp(bdd::snapshot_size<decltype(e)>);
  REQUIRE(readme_monitor_save(&m, from_c.data(), from_c.size()) == BDD_SNAPSHOT_OK);
  REQUIRE(bdd::save_snapshot(e, from_cpp.data(), from_cpp.size()) == bdd::snapshot_status::ok);
  CHECK(from_c == from_cpp);
  CHECK(readme_monitor_save(&m, from_c.data(), from_c.size() - 1) == BDD_SNAPSHOT_BUFFER_TOO_SMALL);
}

TEST_CASE("C API: a sequential verdict reports the cell's own threshold xi + r(T) as C++ does") {
  const double q[3][2] = {{4.0, 5.0}, {6.0, 7.5}, {5.0, 4.5}};
  bdd_sequential_options options = {0.05, 1.0, 64.0};
  sequential_monitor m = {};
  REQUIRE(sequential_monitor_configure(&m, &q[0][0], 0.4, 0.2, 0, &options) == BDD_OK);
  bdd::sequential_options o;
  o.alpha = 0.05;
  o.sigma = 1.0;
  o.rho_samples = 64.0;
  bdd::detector<3, 2, float, bdd::sequential_threshold<float>> d;
  REQUIRE(d.configure_from_double(q, 0.4, 0.2, 0, o) == bdd::status::ok);
  for (int k = 0; k < 40; ++k) {
    REQUIRE(sequential_monitor_update(&m, 1, 0, 3.4f, 2) == BDD_OK);
    REQUIRE(d.update(1, 0, 3.4f, 2) == bdd::status::ok);
  }
  const bdd_verdict c = sequential_monitor_check(&m);
  const auto cpp = d.check();
  CHECK(c.threshold == static_cast<double>(cpp.threshold));
  CHECK(c.threshold != c.bound);
  CHECK(c.bound == static_cast<double>(cpp.bound));
}
