// SPDX-License-Identifier: MIT
// tests/dynamic_extents.cpp -- a detector whose shape is given at run time, on caller storage: the
// same verdicts, alarms, refusals and snapshot bytes as the compile-time detector of that shape, in
// every mode and arithmetic (at 1x1, 3x2 and 7x5), with the tables in the buffer or borrowed where the
// caller keeps them; init()'s refusals; storage used exactly as storage_bytes() says.
#include <doctest/doctest.h>

#include <bdd/detector.hpp>
#include <bdd/epoch_detector.hpp>
#include <bdd/fixed.hpp>
#include <bdd/snapshot.hpp>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include "support.hpp"

using bdd::dynamic_extent;
using bdd::snapshot_status;
using bdd::status;
using bdd::storage_status;

namespace {

using bytes = std::vector<std::uint8_t>;

// Caller storage with guard words after the bytes a detector asked for: whatever it writes must lie
// inside them.
struct guarded_storage {
  static constexpr std::uint64_t guard = 0xC0FFEE0DDBA11ull;
  std::vector<std::uint64_t> words;
  std::size_t bytes;
  explicit guarded_storage(std::size_t n, unsigned char fill = 0xA5) : words(n / 8 + 1 + 4), bytes(n) {
    std::memset(words.data(), fill, words.size() * 8);  // init() must not depend on the old contents
    for (std::size_t k = words.size() - 4; k < words.size(); ++k) words[k] = guard;
  }
  void* data() { return words.data(); }
  bool guards_intact() const {
    for (std::size_t k = words.size() - 4; k < words.size(); ++k) {
      if (words[k] != guard) return false;
    }
    // The bytes between the request and the first guard word (padding to 8) are not the detector's
    // either.
    const auto* b = reinterpret_cast<const unsigned char*>(words.data());
    const std::size_t first_guard = (words.size() - 4) * 8;
    for (std::size_t k = bytes; k < first_guard; ++k) {
      if (b[k] != 0xA5 && b[k] != 0x00) return false;
    }
    return true;
  }
};

template <typename Monitor>
bytes snapshot_of(const Monitor& m) {
  bytes b(bdd::snapshot_size(m));
  REQUIRE(bdd::save_snapshot(m, b.data(), b.size()) == snapshot_status::ok);
  return b;
}

// A random Q-hat, and a stream that is clean (mean deviation 0) until `attack_at`, then drifts in one
// cell; about one sample in 40 is invalid in one of the ways update() tests.
struct world {
  std::size_t states, actions;
  std::vector<double> q;
  double gamma = 0.8;
  world(std::size_t s, std::size_t a, test::rng& g) : states(s), actions(a), q(s * a) {
    for (double& e : q) e = g.uniform(-2.0, 2.0);
  }
  double v(std::size_t k) const {
    double m = q[k * actions];
    for (std::size_t j = 1; j < actions; ++j) m = q[k * actions + j] > m ? q[k * actions + j] : m;
    return m;
  }
};
struct sample {
  std::size_t x, u, x_next;
  double r;
};
sample draw(const world& w, test::rng& g, std::uint64_t t, std::uint64_t attack_at, double shift = 3.0) {
  sample s{g.below(w.states), g.below(w.actions), g.below(w.states), 0.0};
  s.r = w.q[s.x * w.actions + s.u] - w.gamma * w.v(s.x_next) + g.uniform(-1.0, 1.0);
  if (t >= attack_at && s.x == 0 && s.u == w.actions - 1) s.r -= shift;
  switch (g.below(160)) {
    case 0:
      s.x = w.states;
      break;
    case 1:
      s.u = w.actions + 3;
      break;
    case 2:
      s.x_next = w.states + 1;
      break;
    case 3:
      s.r = 1e300;  // not finite for float, out of range for Q16.16
      break;
    default:
      break;
  }
  return s;
}

// A configured detector's own tables, as a caller keeps them for one that borrows its tables: raw
// integers for fixed point (as `bdd-sim train` exports them), Value otherwise.
template <typename Value>
struct lent_tables {
  using entry = typename bdd::detail::raw_entry<Value>::type;
  std::vector<entry> q_hat, discounted_value;
  entry bound{};
  template <typename Detector>
  explicit lent_tables(const Detector& d) : bound(bdd::detail::raw_entry<Value>::entry(d.bound())) {
    for (std::size_t x = 0; x < d.state_count(); ++x) {
      for (std::size_t u = 0; u < d.action_count(); ++u) {
        q_hat.push_back(bdd::detail::raw_entry<Value>::entry(d.q_hat(x, u)));
      }
      discounted_value.push_back(bdd::detail::raw_entry<Value>::entry(d.discounted_value(x)));
    }
  }
};

// Lends the tables to a detector that borrows them: configure_from_raw for fixed point, else
// configure_from_tables; `last` is min_samples for a detector, W for the epoch detector.
template <typename Value, typename Borrower, typename Options>
status lend(Borrower& b, const lent_tables<Value>& t, std::uint64_t last, const Options& options) {
  if constexpr (bdd::is_fixed_v<Value>) {
    return b.configure_from_raw(t.q_hat.data(), t.discounted_value.data(), t.bound, last, options);
  } else {
    return b.configure_from_tables(t.q_hat.data(), t.discounted_value.data(), t.bound, last, options);
  }
}

template <typename Value>
Value value_of(double r) {
  if constexpr (bdd::is_fixed_v<Value>) {
    return r > 30000.0 ? Value::from_raw(Value::raw_nan) : test::from_double<Value>(r);
  } else {
    return static_cast<Value>(r);
  }
}

// The compile-time and the run-time detector of one shape and mode, fed one stream side by side:
// every status, latch, verdict, alarm and refusal count agrees, and the snapshots are the same bytes
// (each restores into the other, too).
// Returns whether the stream raised the alarm (a test of agreement that never alarms proves little).
template <std::size_t S, std::size_t A, typename Value, typename Threshold>
bool agree_on_random_streams(std::uint64_t seed) {
  using fixed_shape = bdd::detector<S, A, Value, Threshold>;
  using run_time = bdd::dynamic_detector<Value, Threshold>;
  test::rng g(seed);
  const world w(S, A, g);
  const std::uint64_t min_samples = g.below(3) == 0 ? 0 : g.below(6 * S * A);
  typename Threshold::options options{};
  if constexpr (!Threshold::prunes) {
    options.sigma = 2.0;
    options.alpha = 0.05;
  }
  const double epsilon_bar = 0.4;
  const auto table = reinterpret_cast<const double(*)[A]>(w.q.data());

  auto c = std::make_unique<fixed_shape>();
  auto d = std::make_unique<run_time>();
  guarded_storage storage(run_time::storage_bytes(S, A));
  REQUIRE(d->init(S, A, storage.data(), storage.bytes) == storage_status::ok);
  REQUIRE(d->state_count() == S);
  REQUIRE(d->action_count() == A);
  REQUIRE(d->cell_count() == S * A);
  REQUIRE(d->prune_factor() == fixed_shape::prune_factor());
  REQUIRE(d->max_samples() == fixed_shape::max_samples());
  REQUIRE(c->configure_from_double(*reinterpret_cast<const double(*)[S][A]>(table), w.gamma, epsilon_bar, min_samples,
                                   options) == status::ok);
  REQUIRE(d->configure_from_double(w.q.data(), w.gamma, epsilon_bar, min_samples, options) == status::ok);
  REQUIRE(bdd::snapshot_fingerprint(*c) == bdd::snapshot_fingerprint(*d));
  REQUIRE(bdd::snapshot_size(*d) == bdd::snapshot_size<fixed_shape>());
  // A third, on the compile-time detector's tables where the caller keeps them.
  const lent_tables<Value> tables(*c);
  auto b = std::make_unique<run_time>();
  guarded_storage cells_only(run_time::storage_bytes(S, A, bdd::table_storage::borrowed));
  REQUIRE(b->init(S, A, cells_only.data(), cells_only.bytes, bdd::table_storage::borrowed) == storage_status::ok);
  REQUIRE(b->borrows_tables());
  REQUIRE(b->configure_from_double(w.q.data(), w.gamma, epsilon_bar, min_samples, options) == status::bad_q_table);
  REQUIRE(lend(*b, tables, min_samples, options) == status::ok);
  REQUIRE(bdd::snapshot_fingerprint(*b) == bdd::snapshot_fingerprint(*c));

  const std::uint64_t length = 40 * S * A + 200;
  const std::uint64_t attack_at = g.below(length);
  const double shift = Threshold::prunes ? 3.0 : 6.0;  // sequential mode adds a radius r(T) to xi
  for (std::uint64_t t = 0; t < length; ++t) {
    const sample s = draw(w, g, t, attack_at, shift);
    const Value r = value_of<Value>(s.r);
    const status expected = c->update(s.x, s.u, r, s.x_next);
    REQUIRE(d->update(s.x, s.u, r, s.x_next) == expected);
    REQUIRE(b->update(s.x, s.u, r, s.x_next) == expected);
    REQUIRE(c->breached() == d->breached());
    REQUIRE(c->breached() == b->breached());
    if (t % 7 == 0 || c->breached()) {
      test::require_same_verdict(c->check(), d->check());
      test::require_same_alarm(c->alarm(), d->alarm());
      test::require_same_verdict(c->check(), b->check());
      test::require_same_alarm(c->alarm(), b->alarm());
    }
    if (t % 97 == 0) {
      const bytes a = snapshot_of(*c);
      REQUIRE(snapshot_of(*d) == a);
      REQUIRE(snapshot_of(*b) == a);
      // Across the two: the run-time detector restores the compile-time one's bytes and goes on.
      REQUIRE(bdd::restore_snapshot(*d, a.data(), a.size()) == snapshot_status::ok);
      REQUIRE(snapshot_of(*d) == a);
      REQUIRE(bdd::restore_snapshot(*b, a.data(), a.size()) == snapshot_status::ok);
    }
  }
  for (std::size_t x = 0; x < S + 1; ++x) {
    for (std::size_t u = 0; u < A + 1; ++u) {
      REQUIRE(c->visits(x, u) == d->visits(x, u));
      REQUIRE(test::same_bits(c->mean(x, u), d->mean(x, u)));
      REQUIRE(c->pruned(x, u) == d->pruned(x, u));
      REQUIRE(test::same_bits(c->q_hat(x, u), d->q_hat(x, u)));
      REQUIRE(test::same_bits(c->q_hat(x, u), b->q_hat(x, u)));
      REQUIRE(test::same_bits(c->mean(x, u), b->mean(x, u)));
      REQUIRE(test::same_bits(c->sum_as_double(x, u), b->sum_as_double(x, u)));
    }
    REQUIRE(test::same_bits(c->discounted_value(x), b->discounted_value(x)));
  }
  for (std::uint8_t k = 0; k < bdd::status_count; ++k) {
    REQUIRE(c->rejections(static_cast<status>(k)) == d->rejections(static_cast<status>(k)));
  }
  REQUIRE(snapshot_of(*c) == snapshot_of(*d));
  REQUIRE(snapshot_of(*c) == snapshot_of(*b));
  REQUIRE(cells_only.guards_intact());
  const bool alarmed = c->breached();
  d->reset();
  c->reset();
  REQUIRE(snapshot_of(*c) == snapshot_of(*d));
  REQUIRE(storage.guards_intact());
  return alarmed;
}

template <std::size_t S, std::size_t A, typename Value>
void epochs_agree_on_random_streams(std::uint64_t seed) {
  using fixed_shape = bdd::epoch_detector<S, A, Value>;
  using run_time = bdd::dynamic_epoch_detector<Value>;
  test::rng g(seed);
  const world w(S, A, g);
  bdd::sequential_options options;
  options.sigma = 2.0;
  options.alpha = 0.05;
  const std::uint64_t epoch_length = 20 * S * A + g.below(50);
  auto c = std::make_unique<fixed_shape>();
  auto d = std::make_unique<run_time>();
  guarded_storage storage(run_time::storage_bytes(S, A));
  REQUIRE(d->init(S, A, storage.data(), storage.bytes) == storage_status::ok);
  REQUIRE(c->configure_from_double(*reinterpret_cast<const double(*)[S][A]>(w.q.data()), w.gamma, 0.4, epoch_length,
                                   options) == status::ok);
  REQUIRE(d->configure_from_double(w.q.data(), w.gamma, 0.4, epoch_length, options) == status::ok);
  REQUIRE(bdd::snapshot_size(*d) == bdd::snapshot_size<fixed_shape>());
  // A third on borrowed tables: those a detector of the same configuration holds.
  bdd::detector<S, A, Value, bdd::sequential_threshold<Value>> same_tables;
  REQUIRE(same_tables.configure_from_double(*reinterpret_cast<const double(*)[S][A]>(w.q.data()), w.gamma, 0.4, 0,
                                            options) == status::ok);
  const lent_tables<Value> tables(same_tables);
  auto b = std::make_unique<run_time>();
  guarded_storage cells_only(run_time::storage_bytes(S, A, bdd::table_storage::borrowed));
  REQUIRE(b->init(S, A, cells_only.data(), cells_only.bytes, bdd::table_storage::borrowed) == storage_status::ok);
  REQUIRE(b->configure_from_double(w.q.data(), w.gamma, 0.4, epoch_length, options) == status::bad_q_table);
  REQUIRE(lend(*b, tables, epoch_length, options) == status::ok);
  REQUIRE(snapshot_of(*b) == snapshot_of(*c));
  const std::uint64_t length = 7 * epoch_length;
  const std::uint64_t attack_at = 3 * epoch_length + g.below(epoch_length);
  for (std::uint64_t t = 0; t < length; ++t) {
    const sample s = draw(w, g, t, attack_at, 8.0);  // a window's threshold is xi + r(T) at T <= 2W
    const Value r = value_of<Value>(s.r);
    const status expected = c->update(s.x, s.u, r, s.x_next);
    REQUIRE(d->update(s.x, s.u, r, s.x_next) == expected);
    REQUIRE(b->update(s.x, s.u, r, s.x_next) == expected);
    REQUIRE(c->breached() == d->breached());
    REQUIRE(c->breached() == b->breached());
    if (t % 11 == 0 || c->breached()) {
      test::require_same_verdict(c->check(), b->check());
      test::require_same_alarm(c->alarm(), b->alarm());
      test::require_same_verdict(c->check(), d->check());
      REQUIRE(c->alarm().window == d->alarm().window);
      REQUIRE(c->alarm().bank == d->alarm().bank);
      test::require_same_alarm(c->alarm(), d->alarm());
      REQUIRE(c->windows_started() == d->windows_started());
    }
    if (t % 131 == 0) {
      const bytes a = snapshot_of(*c);
      REQUIRE(a == snapshot_of(*d));
      REQUIRE(a == snapshot_of(*b));
      REQUIRE(bdd::restore_snapshot(*d, a.data(), a.size()) == snapshot_status::ok);
      REQUIRE(bdd::restore_snapshot(*b, a.data(), a.size()) == snapshot_status::ok);
    }
  }
  CHECK(c->breached());
  REQUIRE(snapshot_of(*c) == snapshot_of(*d));
  REQUIRE(snapshot_of(*c) == snapshot_of(*b));
  REQUIRE(storage.guards_intact());
  REQUIRE(cells_only.guards_intact());
}

template <typename Value, typename Threshold>
void all_shapes(std::uint64_t seed) {
  // Three shapes (each instantiates both detectors and their snapshots: the suite compiles in four
  // layouts and under two sanitizers), one of several words of warm-up bits.
  int alarms = 0;
  for (std::uint64_t k = 0; k < 6; ++k) {
    alarms += agree_on_random_streams<1, 1, Value, Threshold>(seed + k);
    alarms += agree_on_random_streams<3, 2, Value, Threshold>(seed + 10 + k);
    alarms += agree_on_random_streams<7, 5, Value, Threshold>(seed + 30 + k);  // 35 cells: two words of bits
  }
  MESSAGE(alarms << " of 18 streams alarmed");
  CHECK(alarms >= 8);
}

}  // namespace

TEST_CASE_TEMPLATE("dynamic extents: paper mode agrees bit for bit with the compile-time detector", Value, float,
                   double, bdd::q16_16) {
  all_shapes<Value, bdd::paper_threshold<Value>>(100);
}

TEST_CASE_TEMPLATE("dynamic extents: sequential mode agrees bit for bit with the compile-time detector", Value, float,
                   double, bdd::q16_16) {
  all_shapes<Value, bdd::sequential_threshold<Value>>(200);
}

TEST_CASE_TEMPLATE("dynamic extents: the epoch detector agrees bit for bit with the compile-time one", Value, float,
                   double, bdd::q16_16) {
  for (std::uint64_t k = 0; k < 4; ++k) {
    epochs_agree_on_random_streams<3, 2, Value>(310 + k);
    epochs_agree_on_random_streams<7, 5, Value>(320 + k);
  }
}

TEST_CASE("dynamic extents: storage_bytes is what the tables take - and 0 for a shape init refuses") {
  using run_time = bdd::dynamic_detector<bdd::q16_16>;
  // 11x3 Q16.16: sums (8 each) and counts (4) for 33 cells, Q-hat (4 each), 11 discounted values, 2
  // words of warm-up bits, each table at its alignment.
  CHECK(run_time::storage_bytes(11, 3) == 33 * 8 + 33 * 4 + 33 * 4 + 11 * 4 + 2 * 4);
  // The epoch detector's two more banks, each after 4 bytes of padding (its sums are 8-aligned).
  CHECK(bdd::dynamic_epoch_detector<bdd::q16_16>::storage_bytes(11, 3) ==
        run_time::storage_bytes(11, 3) + 2 * (4 + 33 * 8 + 33 * 4));
  CHECK(run_time::storage_bytes(0, 3) == 0);
  CHECK(run_time::storage_bytes(3, 0) == 0);
  CHECK(run_time::storage_bytes(bdd::max_dynamic_cells, 1) > 0);
  CHECK(run_time::storage_bytes(bdd::max_dynamic_cells, 2) == 0);
  CHECK(run_time::storage_bytes(65536, 256) > 0);
  CHECK(run_time::storage_bytes(65536, 257) == 0);
  // usable in a constant expression: a static buffer sized at compile time
  static_assert(bdd::dynamic_detector<float>::storage_bytes(4, 4) > 0);
}

TEST_CASE("dynamic extents: borrowed tables - the buffer holds the cells only") {
  using run_time = bdd::dynamic_detector<bdd::q16_16>;
  // 11x3 Q16.16 without Q-hat (33 x 4) and gamma * V-hat (11 x 4): sums, counts, warm-up bits.
  CHECK(run_time::storage_bytes(11, 3, bdd::table_storage::borrowed) == 33 * 8 + 33 * 4 + 2 * 4);
  CHECK(run_time::storage_bytes(11, 3) - run_time::storage_bytes(11, 3, bdd::table_storage::borrowed) == 44 * 4);
  CHECK(bdd::dynamic_epoch_detector<bdd::q16_16>::storage_bytes(11, 3, bdd::table_storage::borrowed) ==
        bdd::dynamic_epoch_detector<bdd::q16_16>::storage_bytes(11, 3) - 44 * 4);
  CHECK(run_time::storage_bytes(0, 3, bdd::table_storage::borrowed) == 0);
  static_assert(bdd::dynamic_detector<float>::storage_bytes(4, 4, bdd::table_storage::borrowed) > 0);
}

TEST_CASE("dynamic extents: a detector on borrowed tables reads them in place and refuses what it cannot hold") {
  using run_time = bdd::dynamic_detector<bdd::q16_16>;
  guarded_storage storage(run_time::storage_bytes(2, 2, bdd::table_storage::borrowed));
  run_time d;
  REQUIRE(d.init(2, 2, storage.data(), storage.bytes, bdd::table_storage::borrowed) == storage_status::ok);
  // Before any table is lent: nothing to read, and every sample refused.
  CHECK(d.borrows_tables());
  CHECK(d.q_hat(1, 1).raw() == 0);
  CHECK(d.discounted_value(1).raw() == 0);
  CHECK(d.sum_as_double(1, 1) == 0.0);
  CHECK(d.check().breach);  // fail closed while unconfigured
  CHECK(d.update(0, 0, bdd::q16_16(0.0), 1) == status::not_configured);
  const std::int32_t q[4] = {65536, 2 * 65536, 3 * 65536, 4 * 65536};
  const std::int32_t v[2] = {65536, 2 * 65536};
  const bdd::q16_16 qv[4]{};
  const bdd::q16_16 vv[2]{};
  const double qd[4]{};
  // Paths that compute or convert the tables have nowhere to put them.
  CHECK(d.configure_from_double(qd, 0.5, 0.1) == status::bad_q_table);
  CHECK(d.configure(qv, bdd::q16_16(0.5), bdd::q16_16(0.1)) == status::bad_q_table);
  CHECK(d.configure_from_tables(qv, vv, bdd::q16_16(0.1)) == status::bad_q_table);
  CHECK(d.configure_from_raw(static_cast<const std::int32_t*>(nullptr), v, 6554) == status::bad_q_table);
  CHECK_FALSE(d.configured());
  REQUIRE(d.configure_from_raw(q, v, 6554) == status::ok);
  CHECK(d.q_hat(1, 0).raw() == 3 * 65536);
  CHECK(d.discounted_value(1).raw() == 2 * 65536);
  REQUIRE(d.update(1, 0, bdd::q16_16(1.0), 0) == status::ok);
  CHECK(d.mean(1, 0).raw() == 3 * 65536 - 65536 - 65536);
  // A refused configuration (an entry Q16.16 does not accept) keeps the tables it had.
  const std::int32_t bad[4] = {0, 0, bdd::q16_16::raw_nan, 0};
  CHECK(d.configure_from_raw(bad, v, 6554) == status::bad_q_table);
  CHECK(d.q_hat(1, 0).raw() == 3 * 65536);
  CHECK(d.visits(1, 0) == 1);
  // Another table lent: read from then on.
  const std::int32_t other[4] = {0, 0, 5 * 65536, 0};
  REQUIRE(d.configure_from_raw(other, v, 6554) == status::ok);
  CHECK(d.q_hat(1, 0).raw() == 5 * 65536);
  CHECK(d.visits(1, 0) == 0);
  // A snapshot taken on other tables does not restore here (the fingerprint covers the tables).
  run_time e;
  guarded_storage storage_e(run_time::storage_bytes(2, 2, bdd::table_storage::borrowed));
  REQUIRE(e.init(2, 2, storage_e.data(), storage_e.bytes, bdd::table_storage::borrowed) == storage_status::ok);
  REQUIRE(e.configure_from_raw(q, v, 6554) == status::ok);
  const bytes snap = snapshot_of(e);
  CHECK(bdd::restore_snapshot(d, snap.data(), snap.size()) == snapshot_status::other_configuration);
  CHECK(storage.guards_intact());
  CHECK(storage_e.guards_intact());
}

TEST_CASE("dynamic extents: a float epoch detector borrows its tables too") {
  using run_time = bdd::dynamic_epoch_detector<float>;
  guarded_storage storage(run_time::storage_bytes(2, 2, bdd::table_storage::borrowed));
  run_time e;
  REQUIRE(e.init(2, 2, storage.data(), storage.bytes, bdd::table_storage::borrowed) == storage_status::ok);
  const float q[4] = {1, 2, 3, 4};
  const float v[2] = {1, 2};
  const double qd[4]{};
  bdd::sequential_options o;
  o.sigma = 1.0;
  CHECK(e.configure_from_double(qd, 0.5, 0.1, 100, o) == status::bad_q_table);
  REQUIRE(e.configure_from_tables(q, v, 0.2f, 100, o) == status::ok);
  REQUIRE(e.update(1, 0, 1.0f, 0) == status::ok);
  CHECK(e.mean(1, 0) == 3.0f - 1.0f - 1.0f);
  CHECK(storage.guards_intact());
}

TEST_CASE_TEMPLATE("dynamic extents: init refuses a bad shape or buffer and changes nothing", Value, float, double,
                   bdd::q16_16) {
  using run_time = bdd::dynamic_detector<Value>;
  const std::size_t need = run_time::storage_bytes(3, 2);
  guarded_storage storage(need);
  run_time d;
  // Before init: nothing to configure or feed.
  const double q[6] = {1, 2, 0.5, 1.5, 2.5, 0.25};
  CHECK(d.configure_from_double(q, 0.5, 0.3) == status::not_configured);
  CHECK(d.update(0, 0, Value(0), 0) == status::bad_state);
  CHECK(d.state_count() == 0);
  REQUIRE(d.init(3, 2, storage.data(), storage.bytes) == storage_status::ok);
  CHECK(d.configure_from_double(nullptr, 0.5, 0.3) == status::bad_q_table);
  CHECK_FALSE(d.configured());
  REQUIRE(d.configure_from_double(q, 0.5, 0.3, 4) == status::ok);
  for (int t = 0; t < 20; ++t) REQUIRE(d.update(1, 0, Value(-4), 2) == status::ok);
  REQUIRE(d.breached());
  const bytes before = snapshot_of(d);

  std::vector<std::uint64_t> other(need / 8 + 2);
  auto* raw = reinterpret_cast<unsigned char*>(other.data());
  CHECK(d.init(0, 2, other.data(), need) == storage_status::bad_shape);
  CHECK(d.init(3, 0, other.data(), need) == storage_status::bad_shape);
  CHECK(d.init(bdd::max_dynamic_cells + 1, 1, other.data(), need) == storage_status::bad_shape);
  CHECK(d.init(3, 2, nullptr, need) == storage_status::no_storage);
  CHECK(d.init(3, 2, raw + 1, need) == storage_status::misaligned);
  CHECK(d.init(3, 2, raw + 4, need) == storage_status::misaligned);
  CHECK(d.init(3, 2, other.data(), need - 1) == storage_status::too_small);
  CHECK(d.init(3, 2, other.data(), 0) == storage_status::too_small);
  CHECK(snapshot_of(d) == before);  // still configured, breached, with every count
  CHECK(d.configured());

  // A good init starts over: unconfigured, every count zero, the old contents of the buffer ignored.
  REQUIRE(d.init(3, 2, other.data(), need) == storage_status::ok);
  CHECK_FALSE(d.configured());
  CHECK(d.configuration() == status::not_configured);
  CHECK(d.update(0, 0, Value(0), 0) == status::not_configured);
  CHECK(d.rejections(status::not_configured) == 1);
  CHECK(d.breached());  // fail closed while unconfigured
  CHECK(storage.guards_intact());
}

TEST_CASE("dynamic extents: an epoch detector's init refuses as the detector's does") {
  using run_time = bdd::dynamic_epoch_detector<float>;
  const std::size_t need = run_time::storage_bytes(4, 3);
  guarded_storage storage(need);
  run_time e;
  const double q[12] = {};
  CHECK(e.configure_from_double(q, 0.5, 0.3, 100, {}) == status::not_configured);
  CHECK(e.init(4, 3, storage.data(), need - 1) == storage_status::too_small);
  CHECK(e.init(4, 3, static_cast<unsigned char*>(storage.data()) + 2, need) == storage_status::misaligned);
  REQUIRE(e.init(4, 3, storage.data(), need) == storage_status::ok);
  CHECK(e.configure_from_double(nullptr, 0.5, 0.3, 100, {}) == status::bad_q_table);
  CHECK(e.update(0, 0, 0.0f, 0) == status::not_configured);
  REQUIRE(e.configure_from_double(q, 0.5, 0.3, 100, {}) == status::ok);
  for (int t = 0; t < 1000; ++t) REQUIRE(e.update(1, 1, t % 2 == 0 ? 0.1f : -0.1f, 2) == status::ok);
  CHECK_FALSE(e.breached());
  CHECK(storage.guards_intact());
}

TEST_CASE("dynamic extents: a snapshot of another shape is refused") {
  using run_time = bdd::dynamic_detector<double>;
  guarded_storage a(run_time::storage_bytes(3, 2)), b(run_time::storage_bytes(2, 3));
  run_time x, y;
  REQUIRE(x.init(3, 2, a.data(), a.bytes) == storage_status::ok);
  REQUIRE(y.init(2, 3, b.data(), b.bytes) == storage_status::ok);
  const double q[6] = {1, 2, 3, 4, 5, 6};
  REQUIRE(x.configure_from_double(q, 0.5, 0.3) == status::ok);
  REQUIRE(y.configure_from_double(q, 0.5, 0.3) == status::ok);
  const bytes s = snapshot_of(x);
  CHECK(bdd::restore_snapshot(y, s.data(), s.size()) == snapshot_status::other_shape);
}
