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
  bytes b(bdd::snapshot_size<Monitor>);
  REQUIRE(bdd::save_snapshot(m, b.data(), b.size()) == snapshot_status::ok);
  return b;
}

// Rewrites the trailing CRC-32 after an edit, so that a test reaches the checks behind it.
void reseal(bytes& b) {
  const std::uint32_t crc = bdd::detail::crc32(b.data(), b.size() - 4);
  for (unsigned k = 0; k < 4; ++k) b[b.size() - 4 + k] = static_cast<std::uint8_t>(crc >> (8 * k));
}
void put_u32(bytes& b, std::size_t at, std::uint32_t v) {
  for (unsigned k = 0; k < 4; ++k) b[at + k] = static_cast<std::uint8_t>(v >> (8 * k));
}
void put_u64(bytes& b, std::size_t at, std::uint64_t v) {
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
    const auto a = steady.check(), b = running->check();
    REQUIRE(a.breach == b.breach);
    REQUIRE(a.x == b.x);
    REQUIRE(a.u == b.u);
    REQUIRE(a.sign == b.sign);
    REQUIRE(a.cells_kept == b.cells_kept);
    REQUIRE(a.samples == b.samples);
    REQUIRE(test::same_bits(a.max_abs_mean, b.max_abs_mean));
    REQUIRE(test::same_bits(a.threshold, b.threshold));
    REQUIRE(steady.breached() == running->breached());
    REQUIRE(steady.alarm().sample == running->alarm().sample);
    REQUIRE(test::same_bits(steady.alarm().statistic, running->alarm().statistic));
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
  CHECK(h.counters == bdd::status_count);
  // 32 header + bank (8 + 26 + 6 cells * 12) + 13 counters * 4 + 4 checksum
  CHECK(bdd::snapshot_size<paper<bdd::q16_16>::monitor> == 32 + 8 + 26 + 6 * 12 + 52 + 4);
  CHECK(bdd::snapshot_size<epoch<float>::monitor> == 32 + 2 * (8 + 26 + 6 * 12) + 52 + 8 + 35 + 4);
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
  // |D| at most what T samples can sum to: T * max_deviation_raw (then every later sum stays exact)
  constexpr std::uint64_t most = bdd::numeric_traits<bdd::q16_16>::max_deviation_raw;
  for (const std::uint64_t sum : {most, most + 1}) {
    for (const bool negative : {false, true}) {
      bytes b = good;
      put_u64(b, 32, 1);
      put_u32(b, cell, 1);
      put_u64(b, cell + 4, negative ? 0 - sum : sum);
      reseal(b);
      CHECK(bdd::restore_snapshot(fresh, b.data(), b.size()) ==
            (sum == most ? snapshot_status::ok : snapshot_status::bad_contents));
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
