// SPDX-License-Identifier: MIT
// tests/sim/snapshot_file.cpp -- the host's decoder of snapshots against the library that writes them.
#include <doctest/doctest.h>

#include <bdd/sim/snapshot_file.hpp>
#include <bdd/snapshot.hpp>
#include <string>
#include <vector>

namespace {
const double q[2][2] = {{1.0, 0.5}, {0.25, 2.0}};

void reseal(std::vector<std::uint8_t>& b) {
  const std::uint32_t crc = bdd::detail::crc32(b.data(), b.size() - 4);
  for (unsigned k = 0; k < 4; ++k) b[b.size() - 4 + k] = static_cast<std::uint8_t>(crc >> (8 * k));
}
}  // namespace

TEST_CASE("snapshot file: an epoch detector's snapshot decodes to its observers") {
  bdd::epoch_detector<2, 2, float> e;
  bdd::sequential_options o;
  o.sigma = 0.5;
  REQUIRE(e.configure_from_double(q, 0.5, 0.1, 10, o) == bdd::status::ok);
  for (std::size_t k = 0; k < 25; ++k) REQUIRE(e.update(1, 1, -3.0f, 0) == bdd::status::ok);
  REQUIRE(e.update(5, 0, 0.0f, 0) == bdd::status::bad_state);
  REQUIRE(e.breached());
  std::vector<std::uint8_t> b(bdd::snapshot_size<decltype(e)>());
  REQUIRE(bdd::save_snapshot(e, b.data(), b.size()) == bdd::snapshot_status::ok);
  std::string text, error;
  REQUIRE(bdd::sim::describe_snapshot(b, "e.snap", text, error));
  CHECK(text.find("kind=epoch_detector\nmode=sequential\nvalue=float\n") != std::string::npos);
  CHECK(text.find("bank0_samples=" + std::to_string(e.bank_samples(0)) + "\n") != std::string::npos);
  CHECK(text.find("bank1_samples=" + std::to_string(e.bank_samples(1)) + "\n") != std::string::npos);
  CHECK(text.find("samples=25\n") != std::string::npos);
  CHECK(text.find("rejected_bad_state=1\n") != std::string::npos);
  CHECK(text.find("alarm_window=" + std::to_string(e.alarm().window) + "\n") != std::string::npos);
  // d = Q(1,1) - r - gamma * V(0) = 2 + 3 - 0.5 = 4.5 per visit
  CHECK(text.find("cell=1,1 visits=" + std::to_string(e.bank_samples(0)) + " sum=") != std::string::npos);
  CHECK(text.find(" mean=4.5\n") != std::string::npos);
}

TEST_CASE("snapshot file: a header whose shape the bytes cannot hold is refused") {
  bdd::detector<2, 2, double> d;
  REQUIRE(d.configure_from_double(q, 0.5, 0.1) == bdd::status::ok);
  std::vector<std::uint8_t> b(bdd::snapshot_size<decltype(d)>());
  REQUIRE(bdd::save_snapshot(d, b.data(), b.size()) == bdd::snapshot_status::ok);
  std::string text, error;
  // 2^32 - 1 states of 2^32 - 1 actions: the cell count times 12 would wrap 64 bits
  for (unsigned k = 12; k < 20; ++k) b[k] = 0xFF;
  reseal(b);
  CHECK_FALSE(bdd::sim::describe_snapshot(b, "big.snap", text, error));
  CHECK(error.find("big.snap: ") == 0);
  b.resize(10);
  CHECK_FALSE(bdd::sim::describe_snapshot(b, "short.snap", text, error));
  CHECK(error == "short.snap: not a snapshot this version can read (truncated)");
}
