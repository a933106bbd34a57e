// SPDX-License-Identifier: MIT
// tests/c_api/deviation_c_api.cpp -- the deviation families of the C interface: the C example
// (deviation_example.c, C99) reaches the C++ API's alarm; every family gives the C++ deviation
// detector's statuses, alarms, verdicts and snapshot bytes; the storage macro covers the exact need;
// a buffer init has not accepted for the family (never initialised, a tabular family's, another
// deviation family's, a copy, misaligned) is refused by every function with nothing written.
#include <doctest/doctest.h>

#include <bdd/calibration.hpp>
#include <bdd/deviation_detector.hpp>
#include <bdd/snapshot.hpp>
#include <cstring>
#include <type_traits>
#include <vector>

#include "../support.hpp"

extern "C" {
#include "example.h"
}

namespace {

struct buffer {
  std::vector<std::uint64_t> words;
  explicit buffer(std::size_t n) : words((n + 7) / 8, 0x5A5A5A5A5A5A5A5Aull) {}
  bdd_deviation_detector* get() { return reinterpret_cast<bdd_deviation_detector*>(words.data()); }
  std::size_t size() const { return words.size() * 8; }
};

template <typename T>
struct unparen;
template <typename T>
struct unparen<void(T)> {
  using type = T;
};

#define BDD_TEST_DEVIATION_FAMILY(F, Cpp, Deviation)                                       \
  struct F##_api {                                                                         \
    using cpp = unparen<void Cpp>::type;                                                   \
    using deviation = Deviation;                                                           \
    static constexpr auto storage_bytes = &F##_storage_bytes;                              \
    static constexpr auto init = &F##_init;                                                \
    static constexpr auto configure = &F##_configure_from_double;                          \
    static constexpr auto configure_reference = &F##_configure_with_reference_from_double; \
    static constexpr auto configuration = &F##_configuration;                              \
    static constexpr auto update = &F##_update;                                            \
    static constexpr auto breached = &F##_breached;                                        \
    static constexpr auto alarm = &F##_alarm;                                              \
    static constexpr auto check = &F##_check;                                              \
    static constexpr auto reset = &F##_reset;                                              \
    static constexpr auto samples = &F##_samples;                                          \
    static constexpr auto rejections = &F##_rejections;                                    \
    static constexpr auto snapshot_size = &F##_snapshot_size;                              \
    static constexpr auto save = &F##_save;                                                \
    static constexpr auto restore = &F##_restore;                                          \
    static constexpr auto calibrate = &F##_calibrate;                                      \
  };
BDD_TEST_DEVIATION_FAMILY(bdd_dev_q16_paper, (bdd::dynamic_deviation_detector<bdd::q16_16>), std::int32_t)
BDD_TEST_DEVIATION_FAMILY(bdd_dev_q16_sequential,
                          (bdd::dynamic_deviation_detector<bdd::q16_16, bdd::sequential_threshold<bdd::q16_16>>),
                          std::int32_t)
BDD_TEST_DEVIATION_FAMILY(bdd_dev_f32_paper, (bdd::dynamic_deviation_detector<float>), float)
BDD_TEST_DEVIATION_FAMILY(bdd_dev_f32_sequential,
                          (bdd::dynamic_deviation_detector<float, bdd::sequential_threshold<float>>), float)
BDD_TEST_DEVIATION_FAMILY(bdd_dev_f64_paper, (bdd::dynamic_deviation_detector<double>), double)
BDD_TEST_DEVIATION_FAMILY(bdd_dev_f64_sequential,
                          (bdd::dynamic_deviation_detector<double, bdd::sequential_threshold<double>>), double)
#undef BDD_TEST_DEVIATION_FAMILY

template <typename Value>
double as_double(Value v) {
  return bdd::numeric_traits<Value>::to_double(v);
}

}  // namespace

TEST_CASE("C API: the deviation example in C reaches the C++ API's alarm") {
  // deviation_example.c's stream: cell k mod 4 at its reference +- 1/8, cell 2 at 0.5 from k = 64.
  const double mu[4] = {0.5, -0.25, 0.0, 1.0};
  bdd::deviation_detector<4, bdd::q16_16> d;
  REQUIRE(d.configure_with_reference_from_double(mu, 13107.0 / 65536.0, 16) == bdd::status::ok);
  for (unsigned k = 0; k < 200 && !d.breached(); ++k) {
    const unsigned cell = k % 4;
    const double x = cell == 2 && k >= 64 ? 0.5 : mu[cell] + ((k / 4) % 2 != 0 ? 0.125 : -0.125);
    REQUIRE(d.update(cell, bdd::q16_16(x)) == bdd::status::ok);
  }
  REQUIRE(d.breached());
  CHECK(d.alarm().sample == DEVIATION_ALARM_SAMPLE);
  CHECK(d.alarm().cell == 2);
  CHECK(run_deviation_example() == 0);
}

TEST_CASE("C API: the deviation storage macro covers every family's exact need") {
  for (const std::size_t cells : {std::size_t{1}, std::size_t{4}, std::size_t{33}, std::size_t{1000}}) {
    CAPTURE(cells);
    const auto covers = [&](std::size_t macro, std::size_t exact) {
      CHECK(exact > 0);
      CHECK(macro >= exact);
      CHECK(macro - exact <= 88);
    };
    covers(BDD_DEVIATION_STORAGE_BYTES(BDD_Q16_16, BDD_PAPER, cells), bdd_dev_q16_paper_storage_bytes(cells));
    covers(BDD_DEVIATION_STORAGE_BYTES(BDD_Q16_16, BDD_SEQUENTIAL, cells), bdd_dev_q16_sequential_storage_bytes(cells));
    covers(BDD_DEVIATION_STORAGE_BYTES(BDD_F32, BDD_PAPER, cells), bdd_dev_f32_paper_storage_bytes(cells));
    covers(BDD_DEVIATION_STORAGE_BYTES(BDD_F32, BDD_SEQUENTIAL, cells), bdd_dev_f32_sequential_storage_bytes(cells));
    covers(BDD_DEVIATION_STORAGE_BYTES(BDD_F64, BDD_PAPER, cells), bdd_dev_f64_paper_storage_bytes(cells));
    covers(BDD_DEVIATION_STORAGE_BYTES(BDD_F64, BDD_SEQUENTIAL, cells), bdd_dev_f64_sequential_storage_bytes(cells));
    buffer b(bdd_dev_f64_sequential_storage_bytes(cells));
    REQUIRE(bdd_dev_f64_sequential_init(b.get(), cells, b.size()) == BDD_OK);
    CHECK(bdd_dev_f64_sequential_snapshot_size(b.get()) > 0);
    CHECK(BDD_DEVIATION_SNAPSHOT_SIZE(cells) >= bdd_dev_f64_sequential_snapshot_size(b.get()));
  }
  CHECK(bdd_dev_q16_paper_storage_bytes(0) == 0);
  CHECK(bdd_dev_f64_sequential_storage_bytes(bdd::max_dynamic_cells + 1) == 0);
}

TEST_CASE_TEMPLATE("C API: every deviation family gives the C++ deviation detector's statuses - alarms and snapshots",
                   Api, bdd_dev_q16_paper_api, bdd_dev_q16_sequential_api, bdd_dev_f32_paper_api,
                   bdd_dev_f32_sequential_api, bdd_dev_f64_paper_api, bdd_dev_f64_sequential_api) {
  using cpp = typename Api::cpp;
  using value = typename cpp::value_type;
  constexpr std::size_t cells = 6;
  buffer storage(Api::storage_bytes(cells));
  bdd_deviation_detector* d = storage.get();
  REQUIRE(Api::init(d, cells, storage.size()) == BDD_OK);
  std::vector<std::uint64_t> cpp_storage(cpp::storage_bytes(cells) / 8 + 1);
  cpp c;
  REQUIRE(c.init(cells, cpp_storage.data(), cpp_storage.size() * 8) == bdd::storage_status::ok);
  const bdd_sequential_options o = {0.05, 0.5, 64.0};
  const bdd::sequential_options so{0.05, 0.5, 64.0};
  const double mu[cells] = {0.25, 0.0, -0.5, 0.0, 1.0, 0.0};
  typename cpp::threshold_options options{};
  if constexpr (!cpp::threshold_type::prunes) options = so;
  // refusals agree too, and configuration() reports them as C++ does
  CHECK(static_cast<int>(Api::configuration(d)) == static_cast<int>(c.configuration()));
  CHECK(static_cast<int>(Api::configure_reference(d, nullptr, 0.3, 20, &o)) ==
        static_cast<int>(c.configure_with_reference_from_double(nullptr, 0.3, 20, options)));
  CHECK(static_cast<int>(Api::configuration(d)) == static_cast<int>(c.configuration()));
  CHECK(Api::configuration(d) == BDD_BAD_Q_TABLE);  // C++ bad_reference, one value
  CHECK(static_cast<int>(Api::configure(d, -0.3, 20, &o)) ==
        static_cast<int>(c.configure_from_double(-0.3, 20, options)));
  CHECK(static_cast<int>(Api::configuration(d)) == static_cast<int>(c.configuration()));
  REQUIRE(Api::configure_reference(d, mu, 0.3, 20, &o) == BDD_OK);
  REQUIRE(c.configure_with_reference_from_double(mu, 0.3, 20, options) == bdd::status::ok);
  CHECK(Api::configuration(d) == BDD_OK);
  test::rng g(23);
  std::vector<std::uint8_t> c_bytes, cpp_bytes;
  std::uint64_t samples_saved = 0;
  for (int t = 0; t < 3000; ++t) {
    const std::size_t cell = g.below(cells + 1);  // cells: a refused sample
    double x = (cell < cells ? mu[cell] : 0.0) + g.uniform(-0.5, 0.5) + (t > 1500 && cell == 3 ? 1.5 : 0.0);
    if (t % 97 == 0) x = 1e300;  // out of range (fixed point saturates to max, refused; floats refuse inf / 2^64)
    const value v = test::from_double<value>(x);
    typename Api::deviation cd;
    if constexpr (bdd::is_fixed_v<value>) {
      cd = v.raw();
    } else {
      cd = v;
    }
    REQUIRE(static_cast<int>(Api::update(d, cell, cd)) == static_cast<int>(c.update(cell, v)));
    REQUIRE(Api::breached(d) == c.breached());
    if (t == 1000) {  // snapshots: the same bytes
      c_bytes.assign(Api::snapshot_size(d), 0);
      cpp_bytes.assign(bdd::snapshot_size(c), 0);
      REQUIRE(Api::save(d, c_bytes.data(), c_bytes.size()) == BDD_SNAPSHOT_OK);
      REQUIRE(bdd::save_snapshot(c, cpp_bytes.data(), cpp_bytes.size()) == bdd::snapshot_status::ok);
      CHECK(c_bytes == cpp_bytes);
      samples_saved = c.samples();
    }
  }
  CHECK(c.breached());
  CHECK(Api::samples(d) == c.samples());
  for (int reason = -1; reason <= 20; ++reason) {
    const std::uint32_t expected =
        reason >= 0 && reason < bdd::status_count ? c.rejections(static_cast<bdd::status>(reason)) : 0;
    CHECK(Api::rejections(d, reason) == expected);
  }
  bdd_deviation_alarm a;
  REQUIRE(Api::alarm(d, &a) == BDD_OK);
  const auto ca = c.alarm();
  CHECK(a.raised == ca.raised);
  CHECK(a.sample == ca.sample);
  CHECK(a.cell == ca.cell);
  CHECK(a.sign == ca.sign);
  CHECK(a.statistic == as_double(ca.statistic));
  CHECK(a.threshold == as_double(ca.threshold));
  CHECK(a.reference == as_double(ca.reference));
  bdd_deviation_verdict v;
  REQUIRE(Api::check(d, &v) == BDD_OK);
  const auto cv = c.check();
  CHECK(v.breach == cv.breach);
  CHECK(v.cell == cv.cell);
  CHECK(v.sign == cv.sign);
  CHECK(v.statistic == as_double(cv.statistic));
  CHECK(v.reference == as_double(cv.reference));
  CHECK(v.cells_kept == cv.cells_kept);
  CHECK(v.samples == cv.samples);
  CHECK(v.bound == as_double(cv.bound));
  CHECK(v.threshold == as_double(cv.threshold));
  CHECK(Api::alarm(d, nullptr) == BDD_NO_STORAGE);
  CHECK(Api::check(d, nullptr) == BDD_NO_STORAGE);
  // calibration from the same run: the C++ result, converted to double; refusals write nothing
  {
    double c_mu[cells], c_xi = -1.0;
    value cpp_mu[cells], cpp_xi{};
    const bdd_calibration_options co = {0.05, 0.5, 2};
    REQUIRE(bdd::calibrate(c, bdd::calibration_options{0.05, 0.5, 2}, cpp_mu, cpp_xi) == bdd::status::ok);
    REQUIRE(Api::calibrate(d, &co, c_mu, &c_xi) == BDD_OK);
    for (std::size_t i = 0; i < cells; ++i) CHECK(c_mu[i] == as_double(cpp_mu[i]));
    CHECK(c_xi == as_double(cpp_xi));
    double defaults_mu[cells], defaults_xi = 0;
    value dm[cells], dx{};
    REQUIRE(Api::calibrate(d, nullptr, defaults_mu, &defaults_xi) == BDD_OK);  // alpha 0.05, sigma 1
    REQUIRE(bdd::calibrate(c, bdd::calibration_options{}, dm, dx) == bdd::status::ok);
    CHECK(defaults_xi == as_double(dx));
    double untouched[cells] = {7, 7, 7, 7, 7, 7}, untouched_xi = 7;
    const bdd_calibration_options too_many = {0.05, 0.5, 1u << 30};
    CHECK(Api::calibrate(d, &too_many, untouched, &untouched_xi) == BDD_TOO_FEW_SAMPLES);
    const bdd_calibration_options bad_alpha = {1.5, 0.5, 2};
    CHECK(Api::calibrate(d, &bad_alpha, untouched, &untouched_xi) == BDD_BAD_THRESHOLD_OPTIONS);
    CHECK(Api::calibrate(d, &co, untouched, nullptr) == BDD_BAD_THRESHOLD_OPTIONS);
    CHECK(Api::calibrate(d, &co, nullptr, &untouched_xi) == BDD_BAD_THRESHOLD_OPTIONS);
    for (const double u : untouched) CHECK(u == 7.0);
    CHECK(untouched_xi == 7.0);
  }
  // the saved state restores into the C detector, and it continues where the C++ one did from there
  REQUIRE(Api::restore(d, cpp_bytes.data(), cpp_bytes.size()) == BDD_SNAPSHOT_OK);
  CHECK(samples_saved > 800);
  CHECK(Api::samples(d) == samples_saved);
  REQUIRE(Api::reset(d) == BDD_OK);
  CHECK(Api::samples(d) == 0);
  CHECK_FALSE(Api::breached(d));
}

TEST_CASE("C API: a deviation handle init has not accepted for its family is refused by every function") {
  const std::size_t cells = 4;
  buffer never(bdd_dev_f32_paper_storage_bytes(cells) + 64);
  buffer tabular(bdd_f32_paper_storage_bytes(1, cells) + 64);
  buffer other(bdd_dev_f32_sequential_storage_bytes(cells) + 64);
  buffer good(bdd_dev_f32_paper_storage_bytes(cells) + 64);
  REQUIRE(bdd_f32_paper_init(reinterpret_cast<bdd_detector*>(tabular.get()), 1, cells, tabular.size()) == BDD_OK);
  REQUIRE(bdd_dev_f32_sequential_init(other.get(), cells, other.size()) == BDD_OK);
  REQUIRE(bdd_dev_f32_paper_init(good.get(), cells, good.size()) == BDD_OK);
  REQUIRE(bdd_dev_f32_paper_configure_from_double(good.get(), 0.5, 0, nullptr) == BDD_OK);
  REQUIRE(bdd_dev_f32_paper_update(good.get(), 1, 0.25f) == BDD_OK);
  buffer copy(good.size());
  std::memcpy(copy.words.data(), good.words.data(), good.size());
  auto* misaligned = reinterpret_cast<bdd_deviation_detector*>(reinterpret_cast<unsigned char*>(good.get()) + 4);
  const double mu[4] = {};
  // The buffers a refused call could have written: each must stay as it was.
  const auto words_of = [&](const bdd_deviation_detector* h) -> const std::vector<std::uint64_t>* {
    for (const buffer* b : {&never, &tabular, &other, &copy}) {
      if (h == reinterpret_cast<const bdd_deviation_detector*>(b->words.data())) return &b->words;
    }
    return nullptr;
  };
  for (bdd_deviation_detector* h : {never.get(), tabular.get(), other.get(), copy.get(), misaligned,
                                    static_cast<bdd_deviation_detector*>(nullptr)}) {
    const std::vector<std::uint64_t> before = words_of(h) != nullptr ? *words_of(h) : std::vector<std::uint64_t>{};
    CHECK(bdd_dev_f32_paper_update(h, 0, 0.0f) == BDD_NOT_INITIALISED);
    CHECK(bdd_dev_f32_paper_configure_from_double(h, 0.5, 0, nullptr) == BDD_NOT_INITIALISED);
    CHECK(bdd_dev_f32_paper_configure_with_reference_from_double(h, mu, 0.5, 0, nullptr) == BDD_NOT_INITIALISED);
    CHECK(bdd_dev_f32_paper_configuration(h) == BDD_NOT_INITIALISED);
    CHECK(bdd_dev_f32_paper_breached(h));
    bdd_deviation_alarm a;
    bdd_deviation_verdict v;
    CHECK(bdd_dev_f32_paper_alarm(h, &a) == BDD_NOT_INITIALISED);
    CHECK(bdd_dev_f32_paper_check(h, &v) == BDD_NOT_INITIALISED);
    CHECK(bdd_dev_f32_paper_reset(h) == BDD_NOT_INITIALISED);
    CHECK(bdd_dev_f32_paper_samples(h) == 0);
    CHECK(bdd_dev_f32_paper_rejections(h, BDD_BAD_ACTION) == 0);
    CHECK(bdd_dev_f32_paper_snapshot_size(h) == 0);
    std::uint8_t bytes[512] = {};
    CHECK(bdd_dev_f32_paper_save(h, bytes, sizeof bytes) == BDD_SNAPSHOT_NOT_CONFIGURED);
    CHECK(bdd_dev_f32_paper_restore(h, bytes, sizeof bytes) == BDD_SNAPSHOT_NOT_CONFIGURED);
    double mu_out[4], xi_out = 0;
    CHECK(bdd_dev_f32_paper_calibrate(h, nullptr, mu_out, &xi_out) == BDD_NOT_INITIALISED);
    if (words_of(h) != nullptr) CHECK(*words_of(h) == before);  // nothing written
  }
  // the good one still works, and the q16 raw functions refuse alike
  CHECK(bdd_dev_f32_paper_samples(good.get()) == 1);
  const std::int32_t mu_raw[4] = {};
  CHECK(bdd_dev_q16_paper_configure_from_raw(never.get(), 1, 0, nullptr) == BDD_NOT_INITIALISED);
  CHECK(bdd_dev_q16_paper_configure_with_reference_from_raw(never.get(), mu_raw, 1, 0, nullptr) == BDD_NOT_INITIALISED);
  bdd_deviation_alarm_q16 aq;
  bdd_deviation_verdict_q16 vq;
  CHECK(bdd_dev_q16_paper_alarm_raw(never.get(), &aq) == BDD_NOT_INITIALISED);
  CHECK(bdd_dev_q16_paper_check_raw(never.get(), &vq) == BDD_NOT_INITIALISED);
  std::int32_t mu_q[4], xi_q = 0;
  CHECK(bdd_dev_q16_paper_calibrate_raw(never.get(), nullptr, mu_q, &xi_q) == BDD_NOT_INITIALISED);
}

namespace {
#define BDD_TEST_DEVIATION_EPOCH_FAMILY(F, Value, Deviation)      \
  struct F##_api {                                                \
    using cpp = bdd::dynamic_deviation_epoch_detector<Value>;     \
    using deviation = Deviation;                                  \
    static constexpr auto storage_bytes = &F##_storage_bytes;     \
    static constexpr auto init = &F##_init;                       \
    static constexpr auto configure = &F##_configure_from_double; \
    static constexpr auto update = &F##_update;                   \
    static constexpr auto breached = &F##_breached;               \
    static constexpr auto alarm = &F##_alarm;                     \
    static constexpr auto check = &F##_check;                     \
    static constexpr auto samples = &F##_samples;                 \
    static constexpr auto snapshot_size = &F##_snapshot_size;     \
    static constexpr auto save = &F##_save;                       \
  };
BDD_TEST_DEVIATION_EPOCH_FAMILY(bdd_dev_q16_epoch, bdd::q16_16, std::int32_t)
BDD_TEST_DEVIATION_EPOCH_FAMILY(bdd_dev_f32_epoch, float, float)
BDD_TEST_DEVIATION_EPOCH_FAMILY(bdd_dev_f64_epoch, double, double)
#undef BDD_TEST_DEVIATION_EPOCH_FAMILY
}  // namespace

TEST_CASE_TEMPLATE("C API: every deviation epoch family gives the C++ deviation epoch detector's statuses and alarms",
                   Api, bdd_dev_q16_epoch_api, bdd_dev_f32_epoch_api, bdd_dev_f64_epoch_api) {
  using cpp = typename Api::cpp;
  using value = typename cpp::value_type;
  constexpr std::size_t cells = 5;
  buffer storage(Api::storage_bytes(cells));
  bdd_deviation_detector* d = storage.get();
  CHECK(BDD_DEVIATION_STORAGE_BYTES(BDD_F64, BDD_EPOCH, cells) >= Api::storage_bytes(cells));
  REQUIRE(Api::init(d, cells, storage.size()) == BDD_OK);
  std::vector<std::uint64_t> cpp_storage(cpp::storage_bytes(cells) / 8 + 1);
  cpp c;
  REQUIRE(c.init(cells, cpp_storage.data(), cpp_storage.size() * 8) == bdd::storage_status::ok);
  const bdd_sequential_options o = {0.05, 0.5, 64.0};
  const bdd::sequential_options so{0.05, 0.5, 64.0};
  CHECK(static_cast<int>(Api::configure(d, 0.3, 0, &o)) == static_cast<int>(c.configure_from_double(0.3, 0, so)));
  REQUIRE(Api::configure(d, 0.3, 150, &o) == BDD_OK);
  REQUIRE(c.configure_from_double(0.3, 150, so) == bdd::status::ok);
  test::rng g(31);
  for (int t = 0; t < 3000; ++t) {
    const std::size_t cell = g.below(cells + 1);
    const double x = g.uniform(-0.5, 0.5) + (t > 1800 && cell == 2 ? 1.5 : 0.0);
    const value v = test::from_double<value>(x);
    typename Api::deviation cd;
    if constexpr (bdd::is_fixed_v<value>) {
      cd = v.raw();
    } else {
      cd = v;
    }
    REQUIRE(static_cast<int>(Api::update(d, cell, cd)) == static_cast<int>(c.update(cell, v)));
    REQUIRE(Api::breached(d) == c.breached());
  }
  CHECK(c.breached());
  CHECK(Api::samples(d) == c.samples());
  bdd_deviation_alarm a;
  REQUIRE(Api::alarm(d, &a) == BDD_OK);
  const auto ca = c.alarm();
  CHECK(a.raised);
  CHECK(a.sample == ca.sample);
  CHECK(a.window == ca.window);
  CHECK(a.bank == ca.bank);
  CHECK(a.window > 1);
  CHECK(a.cell == 2);
  CHECK(a.statistic == as_double(ca.statistic));
  bdd_deviation_verdict v;
  REQUIRE(Api::check(d, &v) == BDD_OK);
  CHECK(v.breach == c.check().breach);
  CHECK(v.cell == c.check().cell);
  std::vector<std::uint8_t> c_bytes(Api::snapshot_size(d)), cpp_bytes(bdd::snapshot_size(c));
  REQUIRE(Api::save(d, c_bytes.data(), c_bytes.size()) == BDD_SNAPSHOT_OK);
  REQUIRE(bdd::save_snapshot(c, cpp_bytes.data(), cpp_bytes.size()) == bdd::snapshot_status::ok);
  CHECK(c_bytes == cpp_bytes);
}
