// SPDX-License-Identifier: MIT
// tests/snapshot.cpp -- snapshot and restore: an interrupted stream continues bit-identically, every
// damaged or foreign snapshot is refused with its own status and changes nothing, and the bytes do
// not depend on the build's layout switches.
#include <doctest/doctest.h>

#include <bdd/snapshot.hpp>
#include <cstring>
#include <limits>
#include <memory>
#include <vector>

#include "support.hpp"

using bdd::snapshot_status;
using bdd::status;

namespace {

using bytes = std::vector<std::uint8_t>;

template <typename Monitor>
bytes snapshot_of(const Monitor& m) {
  bytes b(bdd::snapshot_size<Monitor>());
  REQUIRE(bdd::save_snapshot(m, b.data(), b.size()) == snapshot_status::ok);
  return b;
}

// Rewrites the trailing CRC-32 after an edit, so that a test reaches the checks behind it.
void reseal(bytes& b) {
  const std::uint32_t crc = bdd::detail::crc32(b.data(), b.size() - 4);
  for (unsigned k = 0; k < 4; ++k) b[b.size() - 4 + k] = static_cast<std::uint8_t>(crc >> (8 * k));
}
std::uint32_t get_u32(const bytes& b, std::size_t at) {
  std::uint32_t v = 0;
  for (unsigned k = 0; k < 4; ++k) v |= static_cast<std::uint32_t>(b[at + k]) << (8 * k);
  return v;
}
// Restores b, resealed, into m; a refusal must leave m as it was.
template <typename Monitor>
snapshot_status restore_resealed(Monitor& m, bytes b) {
  reseal(b);
  const bytes before = snapshot_of(m);
  const snapshot_status s = bdd::restore_snapshot(m, b.data(), b.size());
  if (s != snapshot_status::ok) CHECK(snapshot_of(m) == before);
  return s;
}
void put_u32(bytes& b, std::size_t at, std::uint32_t v) {
  REQUIRE(at + 4 <= b.size());
  for (unsigned k = 0; k < 4; ++k) b[at + k] = static_cast<std::uint8_t>(v >> (8 * k));
}
void put_u64(bytes& b, std::size_t at, std::uint64_t v) {
  REQUIRE(at + 8 <= b.size());
  for (unsigned k = 0; k < 8; ++k) b[at + k] = static_cast<std::uint8_t>(v >> (8 * k));
}

// A snapshot's own CRC-32 (its last four bytes), which stands for all its bytes.
std::uint32_t stored_crc(const bytes& b) {
  std::uint32_t crc = 0;
  for (unsigned k = 0; k < 4; ++k) crc |= static_cast<std::uint32_t>(b[b.size() - 4 + k]) << (8 * k);
  return crc;
}

const double q3x2[3][2] = {{1.0, 2.0}, {0.5, 1.5}, {2.5, 0.25}};

// The monitors under test, configured one way: paper mode with a warm-up (so that an interruption
// can fall before, at and after the latch's first full scan), sequential mode, the epoch detector.
template <typename Value>
struct paper {
  using monitor = bdd::detector<3, 2, Value>;
  static void configure(monitor& m) { REQUIRE(m.configure_from_double(q3x2, 0.5, 0.3, 40) == status::ok); }
};
template <typename Value>
struct sequential {
  using monitor = bdd::detector<3, 2, Value, bdd::sequential_threshold<Value>>;
  static void configure(monitor& m) {
    bdd::sequential_options o;
    o.sigma = 2.0;
    o.alpha = 0.01;
    REQUIRE(m.configure_from_double(q3x2, 0.5, 0.3, 0, o) == status::ok);
  }
};
template <typename Value>
struct epoch {
  using monitor = bdd::epoch_detector<3, 2, Value>;
  static void configure(monitor& m) {
    bdd::sequential_options o;
    o.sigma = 2.0;
    o.alpha = 0.01;
    REQUIRE(m.configure_from_double(q3x2, 0.5, 0.3, 256, o) == status::ok);
  }
};

// One sample of a stream that is clean for `attack_at` samples, then drifts in cell (1, 0); about one
// sample in 50 is invalid (a bad state), so the refusal counts move too.
struct stream {
  test::rng g;
  std::uint64_t attack_at;
  struct sample {
    std::size_t x, u, x_next;
    double r;
  };
  sample next(std::uint64_t t) {
    sample s{g.below(3), g.below(2), g.below(3), 0.0};
    const double v_next = s.x_next == 0 ? 2.0 : (s.x_next == 1 ? 1.5 : 2.5);
    s.r = q3x2[s.x][s.u] - 0.5 * v_next + g.uniform(-1.0, 1.0);  // mean deviation 0
    if (t >= attack_at && s.x == 1 && s.u == 0) s.r -= 4.0;
    if (g.below(50) == 0) s.x = 7;
    return s;
  }
};

template <typename Monitor, typename Value>
status feed(Monitor& m, const stream::sample& s) {
  return m.update(s.x, s.u, test::from_double<Value>(s.r), s.x_next);
}

// Runs the same stream through one monitor without interruption and through another that is saved
// and restored into a fresh object at random points; compares verdicts, alarms and the whole state.
template <typename Mode, typename Value>
void run_interrupted(std::uint64_t seed) {
  using monitor = typename Mode::monitor;
  monitor steady;
  Mode::configure(steady);
  auto running = std::make_unique<monitor>();
  Mode::configure(*running);
  stream source{test::rng(seed), 300};
  test::rng cut(seed * 7 + 1);
  int restores = 0;
  for (std::uint64_t t = 0; t < 900; ++t) {
    if (cut.below(40) == 0 || t == 39 || t == 40) {  // t_c near min_samples too
      const bytes saved = snapshot_of(*running);
      auto fresh = std::make_unique<monitor>();
      Mode::configure(*fresh);
      REQUIRE(bdd::restore_snapshot(*fresh, saved.data(), saved.size()) == snapshot_status::ok);
      running = std::move(fresh);
      ++restores;
    }
    const stream::sample s = source.next(t);
    REQUIRE(feed<monitor, Value>(steady, s) == feed<monitor, Value>(*running, s));
    test::require_same_verdict(steady.check(), running->check());
    REQUIRE(steady.breached() == running->breached());
    test::require_same_alarm(steady.alarm(), running->alarm());
    REQUIRE(steady.rejections(status::bad_state) == running->rejections(status::bad_state));
    REQUIRE(snapshot_of(steady) == snapshot_of(*running));  // the whole state, byte for byte
  }
  CHECK(restores > 10);
  CHECK(steady.breached());  // the stream's attack is caught: the alarm's record was carried over too
}

}  // namespace

TEST_CASE_TEMPLATE("snapshot: a stream interrupted at random points continues bit-identically", Value, float, double,
                   bdd::q16_16) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    run_interrupted<paper<Value>, Value>(seed);
    run_interrupted<sequential<Value>, Value>(seed);
    run_interrupted<epoch<Value>, Value>(seed);
  }
}

TEST_CASE("snapshot: the CRC-32 is the standard one") {
  const std::uint8_t digits[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  CHECK(bdd::detail::crc32(digits, 9) == 0xCBF43926u);
  const std::uint8_t zero[4] = {};
  CHECK(bdd::detail::crc32(zero, 4) == 0x2144DF1Cu);
}

TEST_CASE("snapshot: a declared length with no room for a checksum after the header is refused") {
  // Lengths 32 to 35 would put the CRC-32 inside the header (bytes length - 4 ...): a frame sealed
  // that way over its own header bytes is still no snapshot.
  bdd::detector<3, 2, double> m;
  REQUIRE(m.configure_from_double(q3x2, 0.5, 0.3) == status::ok);
  const bytes good = snapshot_of(m);
  bdd::snapshot_header h;
  REQUIRE(bdd::read_snapshot_header(good.data(), good.size(), h) == snapshot_status::ok);
  for (std::uint32_t length = 32; length < 36; ++length) {
    CAPTURE(length);
    bytes b = good;
    put_u32(b, 20, length);
    put_u32(b, length - 4, bdd::detail::crc32(b.data(), length - 4));
    CHECK(bdd::read_snapshot_header(b.data(), b.size(), h) == snapshot_status::bad_checksum);
    CHECK(bdd::restore_snapshot(m, b.data(), b.size()) == snapshot_status::bad_checksum);
  }
}

TEST_CASE("snapshot: a float cell's compensation must be a stream's too - finite and bounded as its sum") {
  // 3x2 float: the bank from 32 (t_c 8, the alarm 26), cells from 66: T (4), sum (4), compensation (4).
  using monitor = bdd::detector<3, 2, float>;
  static_assert(bdd::detail::snapshot_bank_bytes<float>(6) == 8 + 26 + 6 * 12);
  monitor m;
  REQUIRE(m.configure_from_double(q3x2, 0.5, 0.3) == status::ok);
  for (unsigned t = 0; t < 30; ++t)
    REQUIRE(m.update(t % 3, t % 2, static_cast<float>(q3x2[t % 3][t % 2]) - 2.0f, 0) == status::ok);
  const bytes good = snapshot_of(m);
  const std::size_t compensation = 66 + 8;
  REQUIRE(get_u32(good, 66) == m.visits(0, 0));
  const auto restore = [&](bytes b) {
    monitor t;
    REQUIRE(t.configure_from_double(q3x2, 0.5, 0.3) == status::ok);
    return restore_resealed(t, std::move(b));
  };
  REQUIRE(restore(good) == snapshot_status::ok);
  for (const float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                          -std::numeric_limits<float>::infinity(), 0x1p100f}) {
    CAPTURE(bad);
    bytes b = good;
    put_u32(b, compensation, bdd::detail::bits_of(bad));
    CHECK(restore(b) == snapshot_status::bad_contents);
  }
  bytes b = good;
  put_u32(b, compensation, bdd::detail::bits_of(0x1p-30f));  // a compensation a sum can carry
  CHECK(restore(b) == snapshot_status::ok);
}

TEST_CASE("snapshot: a Q16.16 cell's D must be one its own samples reach - T * Q-hat - D cannot overflow") {
  using bdd::q16_16;
  // 2x1 Q16.16, Q-hat(0) = -(max - 1), the latch far off (min_samples = max_samples: no hidden-breach
  // test). The bank from 32: t_c (8), the alarm (26), then per cell T (4) and D (8) from 66.
  using monitor = bdd::detector<2, 1, q16_16>;
  constexpr std::int64_t max = q16_16::raw_max;
  const q16_16 q[2][1] = {{q16_16::from_raw(static_cast<std::int32_t>(-(max - 1)))}, {q16_16(1.0)}};
  const auto configure = [&](monitor& m) {
    REQUIRE(m.configure(q, q16_16(0.5), q16_16(0.25), monitor::max_samples()) == status::ok);
  };
  monitor m;
  configure(m);
  REQUIRE(m.update(1, 0, q16_16(1.0), 1) == status::ok);
  const bytes good = snapshot_of(m);
  const auto restore = [&](bytes b) {
    monitor t;
    configure(t);
    return restore_resealed(t, std::move(b));
  };
  REQUIRE(restore(good) == snapshot_status::ok);
  const auto with_cell0 = [&](std::uint32_t visits, std::int64_t d) {
    bytes b = good;
    put_u64(b, 32, visits + 1u);  // t_c: cell 0's visits and cell 1's one
    put_u32(b, 66, visits);
    put_u64(b, 70, static_cast<std::uint64_t>(d));
    return b;
  };
  // R = T * Q-hat - D must lie within +-2 (max - 1) T
  const std::uint32_t t = 1000;
  const std::int64_t t_q = -(max - 1) * t, spread = 2 * (max - 1) * t;
  CHECK(restore(with_cell0(t, t_q + spread)) == snapshot_status::ok);
  CHECK(restore(with_cell0(t, t_q + spread + 1)) == snapshot_status::bad_contents);
  CHECK(restore(with_cell0(t, t_q - spread)) == snapshot_status::ok);
  // |D| = 3 max T passes the bound on |D| alone; at T = max_visits T * Q-hat - D would pass -2^63
  const std::uint32_t full = monitor::max_visits;
  const std::int64_t extreme = static_cast<std::int64_t>(bdd::numeric_traits<q16_16>::max_deviation_raw) * full;
  CHECK(restore(with_cell0(full, extreme)) == snapshot_status::bad_contents);
  CHECK(restore(with_cell0(full, -(max - 1) * static_cast<std::int64_t>(full) + 2 * (max - 1) * full)) ==
        snapshot_status::ok);
}

TEST_CASE("snapshot: an unvisited cell holds +0 - not -0 - in float and double") {
  const auto check = [](auto monitor_tag, std::size_t sum_at, unsigned sum_bytes) {
    using monitor = decltype(monitor_tag);
    monitor m;
    REQUIRE(m.configure_from_double(q3x2, 0.5, 0.3) == status::ok);
    REQUIRE(m.update(0, 0, 1.0f, 0) == status::ok);  // cell (0,0) visited, the rest not
    const bytes good = snapshot_of(m);
    const auto restore = [&](bytes b) {
      monitor t;
      REQUIRE(t.configure_from_double(q3x2, 0.5, 0.3) == status::ok);
      return restore_resealed(t, std::move(b));
    };
    REQUIRE(restore(good) == snapshot_status::ok);
    bytes b = good;
    b[sum_at + sum_bytes - 1] = 0x80;  // the sign bit of cell (2,1)'s sum: -0.0
    CHECK(restore(b) == snapshot_status::bad_contents);
  };
  // float: cells from 66, 12 bytes (T, sum, compensation); double: from 74, 12 bytes (T, D)
  check(bdd::detector<3, 2, float>{}, 66 + 5 * 12 + 4, 4);
  check(bdd::detector<3, 2, double>{}, 74 + 5 * 12 + 4, 8);
}

TEST_CASE("snapshot: a float sum and its compensation together within what T samples reach") {
  using monitor = bdd::detector<3, 2, float>;
  monitor m;
  REQUIRE(m.configure_from_double(q3x2, 0.5, 0.3) == status::ok);
  for (unsigned t = 0; t < 12; ++t) REQUIRE(m.update(t % 3, t % 2, 1.0f, 0) == status::ok);
  const bytes good = snapshot_of(m);
  const std::uint32_t visits = get_u32(good, 66);
  const auto restore = [&](bytes b) {
    monitor t;
    REQUIRE(t.configure_from_double(q3x2, 0.5, 0.3) == status::ok);
    return restore_resealed(t, std::move(b));
  };
  const float limit = 0x1.8p65f * static_cast<float>(visits);
  bytes b = good;
  put_u32(b, 70, bdd::detail::bits_of(limit));   // the sum at the limit ...
  put_u32(b, 74, bdd::detail::bits_of(-limit));  // ... and the compensation too: the total is twice it
  CHECK(restore(b) == snapshot_status::bad_contents);
  put_u32(b, 74, bdd::detail::bits_of(0.0f));  // the sum alone at the limit: a stream's
  CHECK(restore(b) == snapshot_status::ok);
  put_u32(b, 70, bdd::detail::bits_of(1.0f));
  put_u32(b, 74, bdd::detail::bits_of(2.0f));  // a compensation larger than its sum
  CHECK(restore(b) == snapshot_status::bad_contents);
}

TEST_CASE("snapshot: the header says what was saved") {
  paper<bdd::q16_16>::monitor d;
  paper<bdd::q16_16>::configure(d);
  const bytes b = snapshot_of(d);
  bdd::snapshot_header h;
  REQUIRE(bdd::read_snapshot_header(b.data(), b.size(), h) == snapshot_status::ok);
  CHECK(h.version == bdd::snapshot_version);
  CHECK(h.kind == 1);
  CHECK(h.mode == 0);
  CHECK(h.value_type == 3);
  CHECK(h.value_bytes == 4);
  CHECK(h.frac_bits == 16);
  CHECK(h.states == 3);
  CHECK(h.actions == 2);
  CHECK(h.length == b.size());
  CHECK(h.fingerprint == bdd::snapshot_fingerprint(d));
  CHECK(h.counters == bdd::refusal_counters);
  // 32 header + bank (8 + 26 + 6 cells * 12) + 13 counters * 4 + 4 checksum
  CHECK(bdd::snapshot_size<paper<bdd::q16_16>::monitor>() == 32 + 8 + 26 + 6 * 12 + 52 + 4);
  CHECK(bdd::snapshot_size<bdd::detector<11, 3, bdd::q16_16>>() == 518);  // docs/firmware.md quotes it
  CHECK(bdd::snapshot_size<epoch<float>::monitor>() == 32 + 2 * (8 + 26 + 6 * 12) + 52 + 8 + 35 + 4);
}

namespace {
// Every single-bit flip and every truncation of `saved` is refused by a configured target holding
// other evidence, and leaves it as it was.
template <typename Monitor>
void refuses_every_damage(const bytes& saved, Monitor& target) {
  const bytes before = snapshot_of(target);
  bytes damaged = saved;
  for (std::size_t bit = 0; bit < saved.size() * 8; ++bit) {
    damaged[bit / 8] = static_cast<std::uint8_t>(damaged[bit / 8] ^ (1u << (bit % 8)));
    const snapshot_status s = bdd::restore_snapshot(target, damaged.data(), damaged.size());
    damaged[bit / 8] = saved[bit / 8];
    if (s == snapshot_status::ok) FAIL("bit " << bit << " flipped was accepted");
  }
  for (std::size_t size = 0; size < saved.size(); ++size) {
    const bytes cut(saved.begin(), saved.begin() + static_cast<std::ptrdiff_t>(size));
    const snapshot_status s = bdd::restore_snapshot(target, size == 0 ? nullptr : cut.data(), size);
    if (s == snapshot_status::ok) FAIL("a snapshot cut to " << size << " bytes was accepted");
    if (size >= 4 && s != snapshot_status::truncated) FAIL("cut to " << size << ": " << bdd::to_string(s));
  }
  CHECK(snapshot_of(target) == before);
  // and the undamaged one is accepted (so the refusals above are about the damage)
  CHECK(bdd::restore_snapshot(target, saved.data(), saved.size()) == snapshot_status::ok);
  CHECK(snapshot_of(target) == saved);
}
}  // namespace

TEST_CASE("snapshot: every single-bit flip and every truncation is refused and changes nothing") {
  const double q[1][2] = {{1.0, 0.5}};
  {
    bdd::detector<1, 2, bdd::q16_16> d, target;
    REQUIRE(d.configure_from_double(q, 0.5, 0.1) == status::ok);
    REQUIRE(target.configure_from_double(q, 0.5, 0.1) == status::ok);
    for (int k = 0; k < 30; ++k)
      REQUIRE(d.update(0, static_cast<std::size_t>(k % 2), bdd::q16_16(0.25), 0) == status::ok);
    REQUIRE(d.update(0, 0, bdd::q16_16(0.25), 3) == status::bad_next_state);
    REQUIRE(target.update(0, 1, bdd::q16_16(-2.0), 0) == status::ok);
    REQUIRE(d.breached());
    refuses_every_damage(snapshot_of(d), target);
  }
  {
    bdd::epoch_detector<1, 2, float> e, target;
    bdd::sequential_options o;
    REQUIRE(e.configure_from_double(q, 0.5, 0.1, 8, o) == status::ok);
    REQUIRE(target.configure_from_double(q, 0.5, 0.1, 8, o) == status::ok);
    for (int k = 0; k < 21; ++k) REQUIRE(e.update(0, static_cast<std::size_t>(k % 2), 0.25f, 0) == status::ok);
    REQUIRE(target.update(0, 1, 1.0f, 0) == status::ok);
    refuses_every_damage(snapshot_of(e), target);
  }
}

TEST_CASE("snapshot: a foreign snapshot is refused with its own status") {
  paper<double>::monitor d;
  paper<double>::configure(d);
  for (std::size_t k = 0; k < 50; ++k) REQUIRE(d.update(k % 3, k % 2, 0.5, (k + 1) % 3) == status::ok);
  const bytes b = snapshot_of(d);
  const auto refused_by = [&](auto& target) {
    const bytes before =
        bdd::save_snapshot(target, nullptr, 0) == snapshot_status::not_configured ? bytes{} : snapshot_of(target);
    const snapshot_status s = bdd::restore_snapshot(target, b.data(), b.size());
    if (!before.empty() && s != snapshot_status::ok) CHECK(snapshot_of(target) == before);
    return s;
  };

  SUBCASE("not configured") {
    paper<double>::monitor unconfigured;
    CHECK(refused_by(unconfigured) == snapshot_status::not_configured);
    bytes out(4096);
    CHECK(bdd::save_snapshot(unconfigured, out.data(), out.size()) == snapshot_status::not_configured);
  }
  SUBCASE("buffer too small, nothing written") {
    bytes out(b.size() - 1, 0xAA);
    CHECK(bdd::save_snapshot(d, out.data(), out.size()) == snapshot_status::buffer_too_small);
    CHECK(out == bytes(b.size() - 1, 0xAA));
    CHECK(bdd::save_snapshot(d, nullptr, 4096) == snapshot_status::buffer_too_small);
  }
  SUBCASE("a longer buffer is fine: the snapshot says its length") {
    bytes longer = b;
    longer.resize(b.size() + 100, 0x55);
    paper<double>::monitor t;
    paper<double>::configure(t);
    CHECK(bdd::restore_snapshot(t, longer.data(), longer.size()) == snapshot_status::ok);
    CHECK(snapshot_of(t) == b);
  }
  SUBCASE("not a snapshot, another version") {
    paper<double>::monitor t;
    paper<double>::configure(t);
    bytes other = b;
    other[0] = 'X';
    CHECK(bdd::restore_snapshot(t, other.data(), other.size()) == snapshot_status::not_a_snapshot);
    CHECK(bdd::restore_snapshot(t, nullptr, 100) == snapshot_status::not_a_snapshot);
    other = b;
    other[4] = 2;
    reseal(other);
    CHECK(bdd::restore_snapshot(t, other.data(), other.size()) == snapshot_status::other_version);
  }
  SUBCASE("another kind, shape, Value type, mode") {
    bdd::epoch_detector<3, 2, double> e;
    bdd::sequential_options o;
    REQUIRE(e.configure_from_double(q3x2, 0.5, 0.3, 64, o) == status::ok);
    CHECK(refused_by(e) == snapshot_status::other_kind);
    bdd::detector<3, 3, double> wider;
    const double q3x3[3][3] = {};
    REQUIRE(wider.configure_from_double(q3x3, 0.5, 0.3) == status::ok);
    CHECK(refused_by(wider) == snapshot_status::other_shape);
    bdd::detector<2, 3, double> transposed;
    const double q2x3[2][3] = {};
    REQUIRE(transposed.configure_from_double(q2x3, 0.5, 0.3) == status::ok);
    CHECK(refused_by(transposed) == snapshot_status::other_shape);
    paper<float>::monitor single;
    paper<float>::configure(single);
    CHECK(refused_by(single) == snapshot_status::other_value_type);
    paper<bdd::q16_16>::monitor q16;
    paper<bdd::q16_16>::configure(q16);
    CHECK(refused_by(q16) == snapshot_status::other_value_type);
    sequential<double>::monitor seq;
    sequential<double>::configure(seq);
    CHECK(refused_by(seq) == snapshot_status::other_mode);
    // fixed formats differ by their fraction bits or their storage
    bdd::detector<3, 2, bdd::fixed<20>> q12_20;
    REQUIRE(q12_20.configure_from_double(q3x2, 0.5, 0.3, 40) == status::ok);
    const bytes q16_bytes = snapshot_of(q16);
    CHECK(bdd::restore_snapshot(q12_20, q16_bytes.data(), q16_bytes.size()) == snapshot_status::other_value_type);
  }
  SUBCASE("another configuration") {
    const double other_q[3][2] = {{1.0, 2.0}, {0.5, 1.5}, {2.5, 0.2500001}};
    paper<double>::monitor t;
    REQUIRE(t.configure_from_double(other_q, 0.5, 0.3, 40) == status::ok);
    CHECK(refused_by(t) == snapshot_status::other_configuration);
    REQUIRE(t.configure_from_double(q3x2, 0.25, 0.3, 40) == status::ok);  // gamma
    CHECK(refused_by(t) == snapshot_status::other_configuration);
    REQUIRE(t.configure_from_double(q3x2, 0.5, 0.31, 40) == status::ok);  // epsilon_bar
    CHECK(refused_by(t) == snapshot_status::other_configuration);
    REQUIRE(t.configure_from_double(q3x2, 0.5, 0.3, 41) == status::ok);  // min_samples
    CHECK(refused_by(t) == snapshot_status::other_configuration);
    REQUIRE(t.configure_from_double(q3x2, 0.5, 0.3, 40) == status::ok);
    CHECK(refused_by(t) == snapshot_status::ok);
  }
  SUBCASE("another sequential option or epoch length") {
    bdd::epoch_detector<3, 2, double> e, t;
    bdd::sequential_options o;
    REQUIRE(e.configure_from_double(q3x2, 0.5, 0.3, 64, o) == status::ok);
    const bytes eb = snapshot_of(e);
    REQUIRE(t.configure_from_double(q3x2, 0.5, 0.3, 65, o) == status::ok);
    CHECK(bdd::restore_snapshot(t, eb.data(), eb.size()) == snapshot_status::other_configuration);
    bdd::sequential_options other = o;
    other.alpha = 0.049;
    REQUIRE(t.configure_from_double(q3x2, 0.5, 0.3, 64, other) == status::ok);
    CHECK(bdd::restore_snapshot(t, eb.data(), eb.size()) == snapshot_status::other_configuration);
    other = o;
    other.rho_samples = 65.0;
    REQUIRE(t.configure_from_double(q3x2, 0.5, 0.3, 64, other) == status::ok);
    CHECK(bdd::restore_snapshot(t, eb.data(), eb.size()) == snapshot_status::other_configuration);
    REQUIRE(t.configure_from_double(q3x2, 0.5, 0.3, 64, o) == status::ok);
    CHECK(bdd::restore_snapshot(t, eb.data(), eb.size()) == snapshot_status::ok);
  }
}

TEST_CASE("snapshot: a checksummed state that no stream can produce is refused") {
  // 1x2 double, paper mode: the body starts at 32 with t_c (8), the alarm (8+1+8+4+4+1+8+8 = 34 from
  // 32: raised at 40, sample 41, x 49, u 53, sign 57, statistic 58, threshold 66), then per cell T
  // (4) and D (8) from 74.
  const double q[1][2] = {{1.0, 0.5}};
  bdd::detector<1, 2, double> d, target;
  REQUIRE(d.configure_from_double(q, 0.5, 0.1) == status::ok);
  REQUIRE(target.configure_from_double(q, 0.5, 0.1) == status::ok);
  for (int k = 0; k < 10; ++k) REQUIRE(d.update(0, 1, 0.25, 0) == status::ok);  // cell (0,1): d = -0.25
  REQUIRE(d.update(0, 5, 0.25, 0) == status::bad_action);
  REQUIRE(d.breached());
  const bytes good = snapshot_of(d);
  REQUIRE(bdd::restore_snapshot(target, good.data(), good.size()) == snapshot_status::ok);
  bdd::detector<1, 2, double> fresh;
  REQUIRE(fresh.configure_from_double(q, 0.5, 0.1) == status::ok);
  const bytes before = snapshot_of(fresh);
  const auto refused = [&](bytes b) {
    reseal(b);
    const snapshot_status s = bdd::restore_snapshot(fresh, b.data(), b.size());
    if (s != snapshot_status::ok) {
      CHECK(snapshot_of(fresh) == before);
    } else {
      REQUIRE(bdd::restore_snapshot(fresh, before.data(), before.size()) == snapshot_status::ok);  // back
    }
    return s;
  };
  const std::size_t cell0 = 74, cell1 = 74 + 12;
  bytes b = good;
  put_u64(b, 32, 11);  // t_c != the sum of the counts
  CHECK(refused(b) == snapshot_status::bad_contents);
  b = good;
  put_u32(b, cell0, 1);  // ... the other way round
  CHECK(refused(b) == snapshot_status::bad_contents);
  b = good;
  put_u32(b, cell1, 0xFFFFFFFFu);  // a count of 2^32 - 1 is reachable for double (its cap) ...
  put_u64(b, 32, 0xFFFFFFFFull);   // ... with t_c its sum
  CHECK(refused(b) == snapshot_status::ok);
  b = good;
  put_u64(b, cell1 + 4, bdd::detail::bits_of(1e30));  // |D| larger than 10 samples can sum to
  CHECK(refused(b) == snapshot_status::bad_contents);
  b = good;
  put_u64(b, cell1 + 4, bdd::detail::bits_of(std::numeric_limits<double>::quiet_NaN()));
  CHECK(refused(b) == snapshot_status::bad_contents);
  b = good;
  put_u64(b, cell0 + 4, bdd::detail::bits_of(0.5));  // a never-visited cell holds D = 0
  CHECK(refused(b) == snapshot_status::bad_contents);
  b = good;
  b[40] = 2;  // raised is 0 or 1
  CHECK(refused(b) == snapshot_status::bad_contents);
  b = good;
  put_u32(b, 53, 2);  // the alarm's u
  CHECK(refused(b) == snapshot_status::bad_contents);
  b = good;
  put_u64(b, 41, 11);  // the alarm after t_c
  CHECK(refused(b) == snapshot_status::bad_contents);
  b = good;
  b[57] = 0;  // an alarm has a sign
  CHECK(refused(b) == snapshot_status::bad_contents);
  b = good;
  put_u64(b, 66, bdd::detail::bits_of(-1.0));  // a negative threshold
  CHECK(refused(b) == snapshot_status::bad_contents);
  b = good;
  const std::size_t counters = 74 + 2 * 12;
  put_u32(b, counters + 4 * static_cast<std::size_t>(status::not_configured), 1);  // never counted when configured
  CHECK(refused(b) == snapshot_status::bad_contents);
  b = good;
  put_u32(b, counters + 4 * static_cast<std::size_t>(status::bad_state), 7);  // a count update() gives
  CHECK(refused(b) == snapshot_status::ok);
  b = good;
  b[30] = 1;  // reserved
  CHECK(refused(b) == snapshot_status::bad_contents);
  b = good;
  b[11] = 1;  // reserved
  CHECK(refused(b) == snapshot_status::bad_contents);
  b = good;
  b[28] = 12;  // another number of counters
  CHECK(refused(b) == snapshot_status::bad_contents);
}

TEST_CASE("snapshot: a count above the cap is refused") {
  const double q[1][1] = {{0.0}};
  using q16_detector = bdd::detector<1, 1, bdd::q16_16>;
  q16_detector d, fresh;
  // min_samples = 2: the one-sample states below are taken before the latch's first test, so that a
  // sum far over xi is not also a latch that should have fired.
  REQUIRE(d.configure_from_double(q, 0.0, 0.1, 2) == status::ok);
  REQUIRE(fresh.configure_from_double(q, 0.0, 0.1, 2) == status::ok);
  const bytes good = snapshot_of(d);
  const std::size_t cell = 32 + 8 + 26;
  for (const std::uint32_t visits : {q16_detector::max_visits, q16_detector::max_visits + 1}) {
    bytes b = good;
    put_u64(b, 32, visits);
    put_u32(b, cell, visits);
    reseal(b);
    CHECK(bdd::restore_snapshot(fresh, b.data(), b.size()) ==
          (visits == q16_detector::max_visits ? snapshot_status::ok : snapshot_status::bad_contents));
  }
  CHECK(fresh.visits(0, 0) == q16_detector::max_visits);
  CHECK(fresh.update(0, 0, bdd::q16_16(0.5), 0) == status::count_saturated);  // restored at the cap
  // |D| at most what T samples of this cell can sum to: with Q-hat = 0, D = -R and |R| <= 2 (max - 1) T
  // (r and gamma V-hat each at most max - 1); beyond T * max_deviation_raw any Q-hat is refused
  constexpr std::uint64_t reach = 2 * (static_cast<std::uint64_t>(bdd::q16_16::raw_max) - 1);
  constexpr std::uint64_t most = bdd::numeric_traits<bdd::q16_16>::max_deviation_raw;
  for (const std::uint64_t sum : {reach, reach + 1, most, most + 1}) {
    for (const bool negative : {false, true}) {
      bytes b = good;
      put_u64(b, 32, 1);
      put_u32(b, cell, 1);
      put_u64(b, cell + 4, negative ? 0 - sum : sum);
      reseal(b);
      CHECK(bdd::restore_snapshot(fresh, b.data(), b.size()) ==
            (sum == reach ? snapshot_status::ok : snapshot_status::bad_contents));
    }
  }
}

TEST_CASE("snapshot: an epoch bank must stand where its window puts it") {
  const double q[1][1] = {{0.0}};
  bdd::epoch_detector<1, 1, bdd::q16_16> e, t;
  bdd::sequential_options o;
  REQUIRE(e.configure_from_double(q, 0.0, 0.1, 4, o) == status::ok);
  REQUIRE(t.configure_from_double(q, 0.0, 0.1, 4, o) == status::ok);
  for (int k = 0; k < 10; ++k) REQUIRE(e.update(0, 0, bdd::q16_16(0.5), 0) == status::ok);
  // 10 samples, W = 4: restarts at 4 (bank 1) and 8 (bank 0): banks at 2 and 6 samples
  CHECK(e.bank_samples(0) == 2);
  CHECK(e.bank_samples(1) == 6);
  const bytes good = snapshot_of(e);
  REQUIRE(bdd::restore_snapshot(t, good.data(), good.size()) == snapshot_status::ok);
  CHECK(t.windows_started() == e.windows_started());
  CHECK(t.bank_samples(0) == 2);
  CHECK(t.bank_samples(1) == 6);
  CHECK(t.bank_threshold(0).radius_at_bucket(3) == e.bank_threshold(0).radius_at_bucket(3));
  CHECK(t.bank_threshold(1).radius_at_bucket(3) == e.bank_threshold(1).radius_at_bucket(3));
  // a bank: 8 + 26 + 1 cell * 12 = 46 bytes; samples since configuration at 32 + 2 * 46 + 52 = 176
  bdd::epoch_detector<1, 1, bdd::q16_16> fresh;
  REQUIRE(fresh.configure_from_double(q, 0.0, 0.1, 4, o) == status::ok);
  REQUIRE(fresh.update(0, 0, bdd::q16_16(0.25), 0) == status::ok);  // some state of its own
  const bytes before = snapshot_of(fresh);
  bytes b = good;
  put_u64(b, 176, 11);
  reseal(b);
  // refused only after both banks were read: nothing of them may have been written
  CHECK(bdd::restore_snapshot(fresh, b.data(), b.size()) == snapshot_status::bad_contents);
  CHECK(snapshot_of(fresh) == before);
  // both banks one sample further, the epoch's count too: the banks no longer fit the windows
  b = good;
  put_u64(b, 32, 3);
  put_u32(b, 32 + 34, 3);
  put_u64(b, 32 + 34 + 4, static_cast<std::uint64_t>(-3 * (std::int64_t{1} << 15)));
  reseal(b);
  CHECK(bdd::restore_snapshot(fresh, b.data(), b.size()) == snapshot_status::bad_contents);
}

TEST_CASE("snapshot: a bank's alarm needs the epoch detector's own record") {
  // An epoch detector copies a bank's alarm into its own record in the update that raises it: a
  // snapshot with a raised bank and a clear epoch record is no stream's.
  const double q[1][1] = {{0.0}};
  bdd::epoch_detector<1, 1, double> e, fresh;
  bdd::sequential_options o;
  o.sigma = 0.01;
  REQUIRE(e.configure_from_double(q, 0.0, 0.1, 50, o) == status::ok);
  REQUIRE(fresh.configure_from_double(q, 0.0, 0.1, 50, o) == status::ok);
  for (int k = 0; k < 5; ++k) REQUIRE(e.update(0, 0, -3.0, 0) == status::ok);
  REQUIRE(e.breached());
  const bytes good = snapshot_of(e);
  REQUIRE(bdd::restore_snapshot(fresh, good.data(), good.size()) == snapshot_status::ok);
  // the epoch's record follows 32 + 2 banks (8 + 34 + 12) + 52 counters + 8 samples
  const std::size_t record = 32 + 2 * (8 + 34 + 12) + 52 + 8;
  bytes b = good;
  for (std::size_t k = record; k < b.size() - 4; ++k) b[k] = 0;
  reseal(b);
  bdd::epoch_detector<1, 1, double> other;
  REQUIRE(other.configure_from_double(q, 0.0, 0.1, 50, o) == status::ok);
  CHECK(bdd::restore_snapshot(other, b.data(), b.size()) == snapshot_status::bad_contents);
  CHECK_FALSE(other.breached());
}

TEST_CASE("snapshot: the bytes do not depend on the layout switches") {
  // The same stream gives the same bytes in every build configuration: the suite runs in all four,
  // and the emulated firmware checks its own snapshots against the host's the same way.
  stream source{test::rng(2024), 100};
  paper<bdd::q16_16>::monitor fixed_paper;
  paper<bdd::q16_16>::configure(fixed_paper);
  sequential<float>::monitor float_sequential;
  sequential<float>::configure(float_sequential);
  epoch<double>::monitor double_epoch;
  epoch<double>::configure(double_epoch);
  for (std::uint64_t t = 0; t < 500; ++t) {
    const stream::sample s = source.next(t);
    (void)feed<decltype(fixed_paper), bdd::q16_16>(fixed_paper, s);
    (void)feed<decltype(float_sequential), float>(float_sequential, s);
    (void)feed<decltype(double_epoch), double>(double_epoch, s);
  }
  CHECK(fixed_paper.breached());
  CHECK(stored_crc(snapshot_of(fixed_paper)) == 1060942097u);
  CHECK(stored_crc(snapshot_of(float_sequential)) == 3689330652u);
  CHECK(stored_crc(snapshot_of(double_epoch)) == 139547430u);
}

TEST_CASE_TEMPLATE("snapshot: restored during the warm-up's end - a cell that breached before still raises the alarm",
                   Value, float, double, bdd::q16_16) {
  // Q-hat = 0, gamma = 0: d = -r; xi = 0.5; 3 cells, min_samples = 12: the warm-up's end is t_c = 10
  // to 12. Cell 2 reaches mean 2 in the first samples and is never updated again; the snapshot is
  // taken at t_c = 10, before the cursor reaches cell 2. At t_c = 12 check() breaches on cell 2, so the
  // restored detector must raise there too, and record cell 2.
  using D = bdd::detector<3, 1, Value>;
  const Value q[3][1] = {};
  const Value bound = bdd::numeric_traits<Value>::from_double(0.5);
  D before(q, Value(0), bound, 12);
  for (int k = 0; k < 3; ++k)
    REQUIRE(before.update(2, 0, bdd::numeric_traits<Value>::from_double(-2.0), 0) == status::ok);
  for (int k = 3; k < 10; ++k) REQUIRE(before.update(0, 0, Value(0), 0) == status::ok);
  const bytes saved = snapshot_of(before);
  D after(q, Value(0), bound, 12);
  REQUIRE(bdd::restore_snapshot(after, saved.data(), saved.size()) == snapshot_status::ok);
  for (int k = 10; k < 12; ++k) {
    CHECK_FALSE(after.breached());
    REQUIRE(after.update(0, 0, Value(0), 0) == status::ok);
    REQUIRE(before.update(0, 0, Value(0), 0) == status::ok);
  }
  REQUIRE(after.check().breach);
  CHECK(after.breached());
  CHECK(before.breached());
  CHECK(after.alarm().sample == 12);
  CHECK(after.alarm().x == 2);
  CHECK(snapshot_of(after) == snapshot_of(before));
}

namespace {
// A clean 3x2 double paper-mode detector (min_samples 40) after `samples` samples of deviation
// +-0.01, every cell visited in turn. Body at 32: t_c (8), the alarm (raised 40, sample 41, x 49, u
// 53, sign 57, statistic 58, threshold 66), then per cell T (4) and D (8) from 74.
struct paper_3x2 {
  using monitor = bdd::detector<3, 2, double>;
  static constexpr std::size_t raised = 40, sample = 41, x = 49, u = 53, sign = 57, statistic = 58, threshold = 66;
  static constexpr std::size_t cell(std::size_t i) { return 74 + 12 * i; }
  static void configure(monitor& m) { REQUIRE(m.configure_from_double(q3x2, 0.5, 0.3, 40) == status::ok); }
  static bytes after(std::uint64_t samples) {
    monitor m;
    configure(m);
    const double v[3] = {2.0, 1.5, 2.5};
    for (std::uint64_t t = 0; t < samples; ++t) {
      const std::size_t i = t % 6, xs = i / 2, us = i % 2, next = (t / 6) % 3;
      const double r = q3x2[xs][us] - 0.5 * v[next] + ((t / 6) % 2 == 0 ? 0.01 : -0.01);
      REQUIRE(m.update(xs, us, r, next) == status::ok);
    }
    REQUIRE_FALSE(m.breached());
    return snapshot_of(m);
  }
  // Restores b (resealed) into a configured detector; a refusal must change nothing.
  static snapshot_status restore(bytes b) {
    monitor m;
    configure(m);
    REQUIRE(m.update(0, 0, 1.0, 1) == status::ok);
    const snapshot_status s = restore_resealed(m, std::move(b));
    if (s == snapshot_status::ok && m.samples() >= m.min_samples() && m.check().breach) CHECK(m.breached());
    return s;
  }
  // Gives cell i the sum mean * T.
  static void set_mean(bytes& b, std::size_t i, double mean) {
    put_u64(b, cell(i) + 4, bdd::detail::bits_of(mean * get_u32(b, cell(i))));
  }
  // Raises the record on cell i at `at`: as an update would, with xi and the cell's mean.
  static void set_alarm(bytes& b, std::size_t i, std::uint64_t at, double stat, double limit) {
    b[raised] = 1;
    put_u64(b, sample, at);
    put_u32(b, x, static_cast<std::uint32_t>(i / 2));
    put_u32(b, u, static_cast<std::uint32_t>(i % 2));
    b[sign] = 1;
    put_u64(b, statistic, bdd::detail::bits_of(stat));
    put_u64(b, threshold, bdd::detail::bits_of(limit));
  }
};
}  // namespace

TEST_CASE("snapshot: a hidden breach - a kept cell over xi with no alarm at t_c >= min_samples - is refused") {
  const double xi = 1.5 * 0.3;
  bytes armed = paper_3x2::after(60);  // t_c 60 >= min_samples 40: the latch tests
  REQUIRE(paper_3x2::restore(armed) == snapshot_status::ok);
  bytes b = armed;
  paper_3x2::set_mean(b, 5, 50.0);  // cell (2,1): D = 50 T, kept (T = 10 > 60 / 12)
  CHECK(paper_3x2::restore(b) == snapshot_status::bad_contents);
  b = armed;
  paper_3x2::set_mean(b, 5, -xi * 1.001);  // just over xi, either sign
  CHECK(paper_3x2::restore(b) == snapshot_status::bad_contents);
  b = armed;
  paper_3x2::set_mean(b, 5, xi);  // at xi exactly: not over it
  CHECK(paper_3x2::restore(b) == snapshot_status::ok);
  b = armed;
  paper_3x2::set_mean(b, 5, 50.0);  // ... and with its alarm raised, the state is a stream's
  paper_3x2::set_alarm(b, 5, 59, 50.0, xi);
  CHECK(paper_3x2::restore(b) == snapshot_status::ok);
  // At t_c = min_samples the latch has tested (the warm-up's end); one sample before it has not.
  for (const std::uint64_t t_c : {39u, 40u}) {
    b = paper_3x2::after(t_c);
    paper_3x2::set_mean(b, 5, 50.0);
    CHECK(paper_3x2::restore(b) == (t_c < 40 ? snapshot_status::ok : snapshot_status::bad_contents));
  }
}

TEST_CASE("snapshot: an alarm record no update can write is refused") {
  const double xi = 1.5 * 0.3;
  bytes armed = paper_3x2::after(60);
  paper_3x2::set_mean(armed, 5, 2.0);
  bytes b = armed;
  paper_3x2::set_alarm(b, 5, 55, 2.0, xi);  // the control: a record an update writes
  REQUIRE(paper_3x2::restore(b) == snapshot_status::ok);
  SUBCASE("a phantom: a cell with no visits, statistic 0") {
    bytes p = paper_3x2::after(60);
    put_u32(p, paper_3x2::cell(0), 0);  // cell (0,0) unvisited: its 10 visits moved to (0,1)
    put_u32(p, paper_3x2::cell(1), 20);
    put_u64(p, paper_3x2::cell(0) + 4, 0);
    REQUIRE(paper_3x2::restore(p) == snapshot_status::ok);
    paper_3x2::set_alarm(p, 0, 60, 0.0, xi);
    p[paper_3x2::sign] = 1;
    CHECK(paper_3x2::restore(p) == snapshot_status::bad_contents);
  }
  SUBCASE("its cell pruned at the sample it names") {
    // T = 10 now; kept at sample s iff 12 * 10 > s
    for (const std::uint64_t at : {60u}) {
      bytes q = armed;
      paper_3x2::set_alarm(q, 5, at, 2.0, xi);
      CHECK(paper_3x2::restore(q) == snapshot_status::ok);
    }
    bytes q = paper_3x2::after(130);  // T = 21 or 22 a cell; move cell 5 down to 10 visits
    const std::uint32_t visits4 = get_u32(q, paper_3x2::cell(4)), visits5 = get_u32(q, paper_3x2::cell(5));
    put_u32(q, paper_3x2::cell(4), visits4 + visits5 - 11);
    put_u32(q, paper_3x2::cell(5), 11);
    put_u64(q, paper_3x2::cell(4) + 4, 0);
    paper_3x2::set_mean(q, 5, 2.0);  // 12 * 11 = 132 > 130: kept now, so the latch had to fire
    paper_3x2::set_alarm(q, 5, 131, 2.0, xi);
    CHECK(paper_3x2::restore(q) == snapshot_status::bad_contents);  // raised after t_c
    paper_3x2::set_alarm(q, 5, 130, 2.0, xi);
    CHECK(paper_3x2::restore(q) == snapshot_status::ok);
    put_u32(q, paper_3x2::cell(4), visits4 + visits5 - 10);  // 10 visits: pruned at 120 and later
    put_u32(q, paper_3x2::cell(5), 10);
    paper_3x2::set_mean(q, 5, 2.0);
    paper_3x2::set_alarm(q, 5, 120, 2.0, xi);
    CHECK(paper_3x2::restore(q) == snapshot_status::bad_contents);
    paper_3x2::set_alarm(q, 5, 119, 2.0, xi);
    CHECK(paper_3x2::restore(q) == snapshot_status::ok);
  }
  SUBCASE("a threshold other than xi, or a statistic below it") {
    bytes q = armed;
    paper_3x2::set_alarm(q, 5, 55, 2.0, 0.5);
    CHECK(paper_3x2::restore(q) == snapshot_status::bad_contents);
    paper_3x2::set_alarm(q, 5, 55, 0.4, xi);
    CHECK(paper_3x2::restore(q) == snapshot_status::bad_contents);
    paper_3x2::set_alarm(q, 5, 55, xi, xi);  // at the threshold: the rounded mean of a crossing
    CHECK(paper_3x2::restore(q) == snapshot_status::ok);
    paper_3x2::set_alarm(q, 5, 55, std::numeric_limits<double>::infinity(), xi);
    CHECK(paper_3x2::restore(q) == snapshot_status::bad_contents);
  }
  SUBCASE("raised by the last sample on a cell that does not stand over its threshold now") {
    bytes q = paper_3x2::after(60);          // cell (2,1): mean +-0.01, T = 10, kept at 60
    paper_3x2::set_alarm(q, 5, 60, xi, xi);  // the forgery: a statistic of xi, the cell's mean near 0
    CHECK(paper_3x2::restore(q) == snapshot_status::bad_contents);
    paper_3x2::set_mean(q, 5, 0.1);  // of the record's sign, but below xi
    CHECK(paper_3x2::restore(q) == snapshot_status::bad_contents);
    paper_3x2::set_mean(q, 5, -2.0);  // over it, of the other sign
    paper_3x2::set_alarm(q, 5, 60, 2.0, xi);
    CHECK(paper_3x2::restore(q) == snapshot_status::bad_contents);
    paper_3x2::set_mean(q, 5, 2.0);  // the control: as the last sample left it
    CHECK(paper_3x2::restore(q) == snapshot_status::ok);
    // an earlier record says nothing of the cell now (later samples may have moved it)
    paper_3x2::set_mean(q, 5, 0.0);
    paper_3x2::set_alarm(q, 5, 59, xi, xi);
    CHECK(paper_3x2::restore(q) == snapshot_status::ok);
  }
  SUBCASE("a sign other than +1 or -1") {
    for (const std::uint8_t sign : {std::uint8_t{2}, std::uint8_t{0xFB}, std::uint8_t{0}}) {
      CAPTURE(int(sign));
      bytes q = armed;
      paper_3x2::set_alarm(q, 5, 55, 2.0, xi);
      q[paper_3x2::sign] = sign;
      CHECK(paper_3x2::restore(q) == snapshot_status::bad_contents);
    }
    bytes q = armed;
    paper_3x2::set_mean(q, 5, -2.0);
    paper_3x2::set_alarm(q, 5, 55, 2.0, xi);
    q[paper_3x2::sign] = 0xFF;  // -1, the control
    CHECK(paper_3x2::restore(q) == snapshot_status::ok);
  }
  SUBCASE("a cell named by u == Actions (an alias of the next state's first cell)") {
    bytes q = armed;
    paper_3x2::set_mean(q, 4, 2.0);
    paper_3x2::set_alarm(q, 4, 55, 2.0, xi);  // cell (2,0): the control
    REQUIRE(paper_3x2::restore(q) == snapshot_status::ok);
    put_u32(q, paper_3x2::x, 1);
    put_u32(q, paper_3x2::u, 2);  // 1 * 2 + 2 = 4 as well
    CHECK(paper_3x2::restore(q) == snapshot_status::bad_contents);
  }
  SUBCASE("raised before the latch's first test") {
    bytes q = armed;
    paper_3x2::set_alarm(q, 5, 39, 2.0, xi);
    CHECK(paper_3x2::restore(q) == snapshot_status::bad_contents);
    paper_3x2::set_alarm(q, 5, 40, 2.0, xi);
    CHECK(paper_3x2::restore(q) == snapshot_status::ok);
  }
}

TEST_CASE("snapshot: a sequential record's threshold is a bucket's the cell has reached") {
  // 1x1 float sequential: the record's threshold must be thresholds_[k] for a testable k at or
  // below the cell's bucket now.
  using monitor = bdd::detector<1, 1, float, bdd::sequential_threshold<float>>;
  const double q[1][1] = {{0.0}};
  bdd::sequential_options o;
  o.sigma = 0.01;
  monitor m;
  REQUIRE(m.configure_from_double(q, 0.0, 0.1, 0, o) == status::ok);
  for (int k = 0; k < 20; ++k) REQUIRE(m.update(0, 0, -1.0f, 0) == status::ok);
  REQUIRE(m.breached());
  const float crossed = m.alarm().threshold;
  const bytes good = snapshot_of(m);
  // float: the alarm record from 32 + 8: raised 40, sample 41, x 49, u 53, sign 57, statistic 58,
  // threshold 62; the cell's T at 66
  const auto restore = [&](bytes b) {
    reseal(b);
    monitor t;
    REQUIRE(t.configure_from_double(q, 0.0, 0.1, 0, o) == status::ok);
    return bdd::restore_snapshot(t, b.data(), b.size());
  };
  REQUIRE(restore(good) == snapshot_status::ok);
  const float t16 = m.threshold_policy().threshold(16, m.bound());  // bucket 4: reached (T = 20)
  const float t32 = m.threshold_policy().threshold(32, m.bound());  // bucket 5: not reached
  REQUIRE(t16 != crossed);
  bytes b = good;
  put_u32(b, 62, bdd::detail::bits_of(t16));
  put_u32(b, 58, bdd::detail::bits_of(1.0f));
  CHECK(restore(b) == snapshot_status::ok);
  put_u32(b, 62, bdd::detail::bits_of(t32));
  CHECK(restore(b) == snapshot_status::bad_contents);
  put_u32(b, 62, bdd::detail::bits_of(std::nextafter(crossed, 1.0f)));
  CHECK(restore(b) == snapshot_status::bad_contents);
}

TEST_CASE("snapshot: epoch banks that are not one stream's and forged epoch records are refused") {
  // 2x1 double, W = 10, 15 samples: bank 0 (window 1) holds 15, bank 1 (window 3, restarted at 10) 5.
  // A bank: 8 + 34 + 2 cells * 12 = 66 bytes, cells at +42; counters at 164, samples 216, the
  // epoch record at 224: raised, sample 225, window 233, bank 241, x 242, u 246, sign 250,
  // statistic 251, threshold 259.
  using monitor = bdd::epoch_detector<2, 1, double>;
  const double q[2][1] = {{0.0}, {0.0}};
  bdd::sequential_options o;
  o.sigma = 0.05;
  const auto configure = [&](monitor& m) { REQUIRE(m.configure_from_double(q, 0.0, 0.1, 10, o) == status::ok); };
  monitor e;
  configure(e);
  for (unsigned k = 0; k < 15; ++k) REQUIRE(e.update(k % 2, 0, k % 4 < 2 ? 0.01 : -0.01, 0) == status::ok);
  REQUIRE_FALSE(e.breached());
  REQUIRE(e.bank_samples(0) == 15);
  REQUIRE(e.bank_samples(1) == 5);
  const bytes good = snapshot_of(e);
  const auto restore = [&](bytes b) {
    monitor t;
    configure(t);
    REQUIRE(t.update(0, 0, 0.5, 1) == status::ok);
    return restore_resealed(t, std::move(b));
  };
  REQUIRE(restore(good) == snapshot_status::ok);
  const std::size_t bank0 = 32 + 42, bank1 = 32 + 66 + 42;
  SUBCASE("the older bank with fewer visits of a cell than the younger") {
    bytes b = good;  // bank 0: 8 and 7 visits; bank 1: 3 and 2
    put_u32(b, bank0, 2);
    put_u32(b, bank0 + 12, 13);
    put_u64(b, bank0 + 4, 0);
    put_u64(b, bank0 + 12 + 4, 0);
    CHECK(restore(b) == snapshot_status::bad_contents);
  }
  SUBCASE("as many visits in both, but another sum") {
    bytes b = good;
    put_u32(b, bank0, 3);
    put_u32(b, bank0 + 12, 12);
    std::memcpy(&b[bank0 + 4], &good[bank1 + 4], 8);  // bank 1's D of cell 0: a stream's
    put_u64(b, bank0 + 12 + 4, 0);
    CHECK(restore(b) == snapshot_status::ok);
    put_u64(b, bank0 + 4, bdd::detail::bits_of(0.015));
    CHECK(restore(b) == snapshot_status::bad_contents);
  }
  SUBCASE("a cell of mean 1000 with nothing latched") {
    bytes b = good;
    put_u64(b, bank1 + 4, bdd::detail::bits_of(1000.0 * 3));
    CHECK(restore(b) == snapshot_status::bad_contents);
    b = good;
    put_u64(b, bank0 + 4, bdd::detail::bits_of(1000.0 * 8));
    CHECK(restore(b) == snapshot_status::bad_contents);
  }
  SUBCASE("an epoch record naming the bank that did not raise it") {
    // An attack from the first sample that needs more than W = 10 samples to cross: bank 1
    // restarts at 10 and loses it, so bank 0 (window 1) raises first. The deviation is the largest
    // of a descending list for which that is so (found once, the same on every build).
    monitor a;
    for (const double d : {0.3, 0.25, 0.2, 0.18, 0.16, 0.15, 0.14, 0.13, 0.12, 0.115, 0.11}) {
      a = monitor{};
      configure(a);
      while (!a.breached() && a.samples() < 20) REQUIRE(a.update(1, 0, -d, 0) == status::ok);
      if (a.breached() && a.alarm().bank == 0) break;
    }
    REQUIRE(a.breached());
    REQUIRE(a.alarm().bank == 0);
    REQUIRE(a.alarm().window == 1);
    bytes b = snapshot_of(a);
    REQUIRE(restore(b) == snapshot_status::ok);
    b[241] = 1;  // bank 1, whose own record (if any) is not earlier: only the window says no
    CHECK(restore(b) == snapshot_status::bad_contents);
  }
  SUBCASE("epoch records") {
    monitor a;
    configure(a);
    for (unsigned k = 0; k < 15; ++k) REQUIRE(a.update(k % 2, 0, k % 4 < 2 ? 0.01 : -0.01, 0) == status::ok);
    for (int k = 0; k < 6; ++k) REQUIRE(a.update(1, 0, -3.0, 0) == status::ok);
    REQUIRE(a.breached());
    const auto& r = a.alarm();
    const bytes raised = snapshot_of(a);
    REQUIRE(restore(raised) == snapshot_status::ok);
    bytes b = raised;
    put_u64(b, 251, bdd::detail::bits_of(std::numeric_limits<double>::infinity()));
    put_u64(b, 259, bdd::detail::bits_of(std::numeric_limits<double>::infinity()));
    CHECK(restore(b) == snapshot_status::bad_contents);
    b = raised;
    put_u64(b, 251, bdd::detail::bits_of(r.statistic * 2));  // unlike its bank's record
    CHECK(restore(b) == snapshot_status::bad_contents);
    b = raised;
    put_u64(b, 233, r.window + 2);  // a window not yet opened
    CHECK(restore(b) == snapshot_status::bad_contents);
    b = raised;
    b[241] = static_cast<std::uint8_t>(1 - r.bank);  // the other bank than the window's
    CHECK(restore(b) == snapshot_status::bad_contents);
    b = raised;
    put_u64(b, 225, 3);  // before its window (3: from sample 11)
    CHECK(restore(b) == snapshot_status::bad_contents);
  }
}

TEST_CASE("snapshot: each field check refuses on its own") {
  bytes clean = paper_3x2::after(60);  // no alarm raised
  REQUIRE(paper_3x2::restore(clean) == snapshot_status::ok);
  bytes b = clean;
  b[paper_3x2::raised] = 2;  // an all-zero record whose raised byte is neither 0 nor 1
  CHECK(paper_3x2::restore(b) == snapshot_status::bad_contents);
  b = clean;
  put_u64(b, paper_3x2::sample, 5);  // not raised, but with a sample
  CHECK(paper_3x2::restore(b) == snapshot_status::bad_contents);
  b = clean;
  b[29] = 1;  // reserved
  CHECK(paper_3x2::restore(b) == snapshot_status::bad_contents);
  b = clean;
  b[31] = 1;  // reserved
  CHECK(paper_3x2::restore(b) == snapshot_status::bad_contents);
  // every reason update() counts may have a count, count_saturated the last of them
  const std::size_t counters = paper_3x2::cell(6);
  for (const status s : {status::bad_state, status::reward_out_of_range, status::count_saturated}) {
    b = clean;
    put_u32(b, counters + 4 * static_cast<std::size_t>(s), 3);
    CHECK(paper_3x2::restore(b) == snapshot_status::ok);
  }
  b = clean;
  put_u32(b, counters + 4 * static_cast<std::size_t>(status::bad_gamma), 3);
  CHECK(paper_3x2::restore(b) == snapshot_status::bad_contents);
}

TEST_CASE("snapshot: an epoch detector's younger bank must stand where its window puts it too") {
  // 1x1 q16_16, W = 4, 10 samples: bank 0 holds 2, bank 1 6 (as above). Bank 1 one sample further,
  // consistently (its count and sum with it), is refused: bank 1's t_c is checked, not only bank 0's.
  const double q[1][1] = {{0.0}};
  bdd::sequential_options o;
  bdd::epoch_detector<1, 1, bdd::q16_16> e, t;
  REQUIRE(e.configure_from_double(q, 0.0, 0.1, 4, o) == status::ok);
  REQUIRE(t.configure_from_double(q, 0.0, 0.1, 4, o) == status::ok);
  for (int k = 0; k < 10; ++k) REQUIRE(e.update(0, 0, bdd::q16_16(0.5), 0) == status::ok);
  const bytes good = snapshot_of(e);
  REQUIRE(bdd::restore_snapshot(t, good.data(), good.size()) == snapshot_status::ok);
  const std::size_t bank1 = 32 + 46;
  bytes b = good;
  put_u64(b, bank1, 7);
  put_u32(b, bank1 + 34, 7);
  put_u64(b, bank1 + 34 + 4, static_cast<std::uint64_t>(-7 * (std::int64_t{1} << 15)));
  reseal(b);
  CHECK(bdd::restore_snapshot(t, b.data(), b.size()) == snapshot_status::bad_contents);
}

TEST_CASE_TEMPLATE("snapshot: a warm-up of 2 restored at t_c = 1 keeps its breaching cell", Value, float, double,
                   bdd::q16_16) {
  // 2 cells, min_samples 2: the warm-up's end starts at t_c = 1. Cell 1 breaches at its one visit
  // (sample 1); the snapshot is taken then. Sample 2 updates cell 0, and the cursor (at cell 0) does
  // not reach cell 1 before t_c = 2: only the bits rebuilt on restore know it. At t_c = 2 check()
  // breaches (4 * 1 > 2: kept), so the restored detector must raise the alarm at 2, as the
  // uninterrupted one does.
  using D = bdd::detector<1, 2, Value>;
  using traits = bdd::numeric_traits<Value>;
  const Value q[1][2] = {};
  const Value bound = traits::from_double(0.5);
  D before(q, Value(0), bound, 2);
  REQUIRE(before.update(0, 1, traits::from_double(-2.0), 0) == status::ok);
  const bytes saved = snapshot_of(before);
  D after(q, Value(0), bound, 2);
  REQUIRE(bdd::restore_snapshot(after, saved.data(), saved.size()) == snapshot_status::ok);
  REQUIRE(after.update(0, 0, Value(0), 0) == status::ok);
  REQUIRE(before.update(0, 0, Value(0), 0) == status::ok);
  REQUIRE(before.breached());
  CHECK(after.breached());
  CHECK(after.alarm().sample == 2);
  CHECK(snapshot_of(after) == snapshot_of(before));
}

TEST_CASE("snapshot: the epoch record is the one update() keeps - bank 1's where both banks rose on one sample") {
  // 2x1 double, W = 10, an attack from the first sample far over every threshold: both banks (windows 1
  // and 2, both from sample 0) raise on sample 1, and update() names bank 1. The epoch record made of
  // bank 0's own record instead (its window 1, its threshold) is no stream's. Bank 0's record at 40:
  // raised, sample 41, x 49, u 53, sign 57, statistic 58, threshold 66; bank 1's at 106; the epoch
  // record at 224: raised, sample 225, window 233, bank 241, x 242, u 246, sign 250, statistic 251,
  // threshold 259.
  using monitor = bdd::epoch_detector<2, 1, double>;
  const double q[2][1] = {{0.0}, {0.0}};
  bdd::sequential_options o;
  o.sigma = 0.05;
  monitor e, t;
  REQUIRE(e.configure_from_double(q, 0.0, 0.1, 10, o) == status::ok);
  REQUIRE(t.configure_from_double(q, 0.0, 0.1, 10, o) == status::ok);
  for (unsigned k = 0; k < 5 && !e.breached(); ++k) REQUIRE(e.update(0, 0, -3.0, 0) == status::ok);
  REQUIRE(e.breached());
  REQUIRE(e.alarm().bank == 1);
  REQUIRE(e.alarm().window == 2);
  const bytes good = snapshot_of(e);
  REQUIRE(bdd::restore_snapshot(t, good.data(), good.size()) == snapshot_status::ok);
  REQUIRE(good[40] == 1);  // bank 0's own record is raised ...
  REQUIRE(good[106] == 1);
  REQUIRE(get_u32(good, 41) == get_u32(good, 107));  // ... on the same sample as bank 1's
  bytes b = good;
  b[241] = 0;
  put_u64(b, 233, 1);
  std::memcpy(&b[225], &good[41], 8);                  // sample
  std::memcpy(&b[242], &good[49], 4 + 4 + 1 + 8 + 8);  // x, u, sign, statistic, threshold
  reseal(b);
  CHECK(bdd::restore_snapshot(t, b.data(), b.size()) == snapshot_status::bad_contents);
}

TEST_CASE("snapshot: an epoch record of a window that has closed must lie within that window") {
  // 2x1 double, W = 10: an attack from the first sample raises the alarm in window 1 or 2 (both start
  // at 0); 25 samples later both banks have restarted (windows 3 and 4), so only the record's own
  // fields tell its window. Its sample at the window's start (0) is before the window's first sample.
  using monitor = bdd::epoch_detector<2, 1, double>;
  const double q[2][1] = {{0.0}, {0.0}};
  bdd::sequential_options o;
  o.sigma = 0.05;
  monitor e, t;
  REQUIRE(e.configure_from_double(q, 0.0, 0.1, 10, o) == status::ok);
  REQUIRE(t.configure_from_double(q, 0.0, 0.1, 10, o) == status::ok);
  for (unsigned k = 0; k < 25; ++k) REQUIRE(e.update(0, 0, k < 5 ? -3.0 : 0.0, 0) == status::ok);
  REQUIRE(e.breached());
  REQUIRE(e.alarm().window <= 2);
  REQUIRE(e.windows_started() == 4);
  const bytes good = snapshot_of(e);
  REQUIRE(bdd::restore_snapshot(t, good.data(), good.size()) == snapshot_status::ok);
  // the epoch record (2 cells: banks of 66 bytes, counters 52, samples 8): sample at 32 + 132 + 60 + 1
  bytes b = good;
  put_u64(b, 32 + 2 * 66 + 52 + 8 + 1, 0);
  reseal(b);
  CHECK(bdd::restore_snapshot(t, b.data(), b.size()) == snapshot_status::bad_contents);
  b = good;
  put_u64(b, 32 + 2 * 66 + 52 + 8 + 1, e.alarm().window == 2 ? 10 : 20);  // its window's last sample
  reseal(b);
  CHECK(bdd::restore_snapshot(t, b.data(), b.size()) == snapshot_status::ok);
  put_u64(b, 32 + 2 * 66 + 52 + 8 + 1, e.alarm().window == 2 ? 11 : 21);  // past it
  reseal(b);
  CHECK(bdd::restore_snapshot(t, b.data(), b.size()) == snapshot_status::bad_contents);
  // Its threshold: at least xi (0.1), as every bucket's is; only the closed window's own fields say so.
  const std::size_t threshold_at = 32 + 2 * 66 + 52 + 8 + 35;
  b = good;
  put_u64(b, threshold_at, bdd::detail::bits_of(0.1));
  reseal(b);
  CHECK(bdd::restore_snapshot(t, b.data(), b.size()) == snapshot_status::ok);
  put_u64(b, threshold_at, bdd::detail::bits_of(0.05));  // below xi, the statistic still above it
  reseal(b);
  CHECK(bdd::restore_snapshot(t, b.data(), b.size()) == snapshot_status::bad_contents);
}
