// SPDX-License-Identifier: MIT
// tests/c_api/c_api.cpp -- the C interface: the C example (example.c, built as C99 with warnings as
// errors) reaches the verdicts the C++ API reaches on the same input; every family gives the C++
// detector's statuses, alarms and snapshot bytes; the storage macros cover the exact need; a buffer
// that init has not accepted is refused by every function.
#include <doctest/doctest.h>

#include <bdd/detector.hpp>
#include <bdd/epoch_detector.hpp>
#include <bdd/fixed.hpp>
#include <bdd/snapshot.hpp>
#include <cstring>
#include <string_view>
#if defined(__linux__)
#include <sys/mman.h>
#endif
#include <type_traits>
#include <utility>
#include <vector>

#include "../support.hpp"

extern "C" {
#include "example.h"
}

// bdd.h and config.hpp in one translation unit: the version macros are one definition (bdd/version.h),
// and the string spells the numbers.
#define BDD_TEST_SPELL_(x) #x
#define BDD_TEST_SPELL(x) BDD_TEST_SPELL_(x)
static_assert(std::string_view(BDD_VERSION_STRING) == BDD_TEST_SPELL(BDD_VERSION_MAJOR) "." BDD_TEST_SPELL(
                                                          BDD_VERSION_MINOR) "." BDD_TEST_SPELL(BDD_VERSION_PATCH));
#undef BDD_TEST_SPELL
#undef BDD_TEST_SPELL_

namespace {

using bytes = std::vector<std::uint8_t>;
const double q3x2[3][2] = {{4.0, 5.0}, {6.0, 7.5}, {5.0, 4.5}};

// Caller storage for a C detector: words, so that it is aligned to 8.
struct buffer {
  std::vector<std::uint64_t> words;
  explicit buffer(std::size_t n) : words((n + 7) / 8, 0x5A5A5A5A5A5A5A5Aull) {}
  bdd_detector* get() { return reinterpret_cast<bdd_detector*>(words.data()); }
  std::size_t size() const { return words.size() * 8; }
};

// A type given to a macro in parentheses (its template arguments hold commas).
template <typename T>
struct unparen;
template <typename T>
struct unparen<void(T)> {
  using type = T;
};

// One C family's functions, and the C++ detector of the same arithmetic and mode.
#define BDD_TEST_FAMILY(F, Cpp, Reward)                           \
  struct F##_api {                                                \
    using cpp = unparen<void Cpp>::type;                          \
    using reward = Reward;                                        \
    static constexpr auto storage_bytes = &F##_storage_bytes;     \
    static constexpr auto init = &F##_init;                       \
    static constexpr auto configure = &F##_configure_from_double; \
    static constexpr auto configuration = &F##_configuration;     \
    static constexpr auto update = &F##_update;                   \
    static constexpr auto breached = &F##_breached;               \
    static constexpr auto alarm = &F##_alarm;                     \
    static constexpr auto check = &F##_check;                     \
    static constexpr auto samples = &F##_samples;                 \
    static constexpr auto rejections = &F##_rejections;           \
    static constexpr auto snapshot_size = &F##_snapshot_size;     \
    static constexpr auto save = &F##_save;                       \
    static constexpr auto restore = &F##_restore;                 \
  };
BDD_TEST_FAMILY(bdd_q16_paper, (bdd::detector<3, 2, bdd::q16_16>), std::int32_t)
BDD_TEST_FAMILY(bdd_q16_sequential, (bdd::detector<3, 2, bdd::q16_16, bdd::sequential_threshold<bdd::q16_16>>),
                std::int32_t)
BDD_TEST_FAMILY(bdd_q16_epoch, (bdd::epoch_detector<3, 2, bdd::q16_16>), std::int32_t)
BDD_TEST_FAMILY(bdd_f32_paper, (bdd::detector<3, 2, float>), float)
BDD_TEST_FAMILY(bdd_f32_sequential, (bdd::detector<3, 2, float, bdd::sequential_threshold<float>>), float)
BDD_TEST_FAMILY(bdd_f32_epoch, (bdd::epoch_detector<3, 2, float>), float)
BDD_TEST_FAMILY(bdd_f64_paper, (bdd::detector<3, 2, double>), double)
BDD_TEST_FAMILY(bdd_f64_sequential, (bdd::detector<3, 2, double, bdd::sequential_threshold<double>>), double)
BDD_TEST_FAMILY(bdd_f64_epoch, (bdd::epoch_detector<3, 2, double>), double)
#undef BDD_TEST_FAMILY

}  // namespace

TEST_CASE("C API: the README example in C reaches the C++ API's verdicts") {
  auto d = bdd::detector<3, 2, bdd::q16_16>::from_double(q3x2, 0.4, 0.2, 30);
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
}

TEST_CASE(
    "C API: the storage macro is every family's exact need where bdd.h knows the target - and covers it elsewhere") {
  const std::size_t shapes[][2] = {{1, 1}, {3, 2}, {11, 3}, {7, 5}, {33, 2}, {256, 16}, {500, 6}, {1, 1000}};
  for (const auto& s : shapes) {
    CAPTURE(s[0]);
    CAPTURE(s[1]);
    const std::size_t a = s[0], b = s[1];
    const auto covers = [&](std::size_t macro, std::size_t exact, std::size_t bound) {
      CHECK(exact > 0);
      CHECK(macro >= exact);
      CHECK(macro - exact <= bound);  // only the object bound's slack on this target
      if (BDD_OBJECT_BYTES_EXACT_) CHECK(macro == exact);
    };
    covers(BDD_STORAGE_BYTES(BDD_Q16_16, BDD_PAPER, a, b), bdd_q16_paper_storage_bytes(a, b), 88);
    covers(BDD_STORAGE_BYTES(BDD_Q16_16, BDD_SEQUENTIAL, a, b), bdd_q16_sequential_storage_bytes(a, b), 88);
    covers(BDD_STORAGE_BYTES(BDD_Q16_16, BDD_EPOCH, a, b), bdd_q16_epoch_storage_bytes(a, b), 88);
    covers(BDD_STORAGE_BYTES(BDD_F32, BDD_PAPER, a, b), bdd_f32_paper_storage_bytes(a, b), 88);
    covers(BDD_STORAGE_BYTES(BDD_F32, BDD_SEQUENTIAL, a, b), bdd_f32_sequential_storage_bytes(a, b), 88);
    covers(BDD_STORAGE_BYTES(BDD_F32, BDD_EPOCH, a, b), bdd_f32_epoch_storage_bytes(a, b), 88);
    covers(BDD_STORAGE_BYTES(BDD_F64, BDD_PAPER, a, b), bdd_f64_paper_storage_bytes(a, b), 88);
    covers(BDD_STORAGE_BYTES(BDD_F64, BDD_SEQUENTIAL, a, b), bdd_f64_sequential_storage_bytes(a, b), 88);
    covers(BDD_STORAGE_BYTES(BDD_F64, BDD_EPOCH, a, b), bdd_f64_epoch_storage_bytes(a, b), 88);
    CHECK(BDD_SNAPSHOT_SIZE(a, b) >= bdd::snapshot_size<bdd::epoch_detector<1, 1, double>>() - 24 + 24 * a * b);
  }
  // bdd.h knows the host's layout (x86-64): its macros are exact here, borrowed tables and deviation
  // detectors included.
#if defined(__x86_64__)
  CHECK(BDD_OBJECT_BYTES_EXACT_ == 1);
#endif
  if (BDD_OBJECT_BYTES_EXACT_) {
    CHECK(BDD_Q16_BORROWED_STORAGE_BYTES(BDD_PAPER, 64, 4) == bdd_q16_paper_storage_bytes_borrowed(64, 4));
    CHECK(BDD_Q16_BORROWED_STORAGE_BYTES(BDD_SEQUENTIAL, 64, 4) == bdd_q16_sequential_storage_bytes_borrowed(64, 4));
    CHECK(BDD_Q16_BORROWED_STORAGE_BYTES(BDD_EPOCH, 64, 4) == bdd_q16_epoch_storage_bytes_borrowed(64, 4));
    CHECK(BDD_DEVIATION_STORAGE_BYTES(BDD_F32, BDD_EPOCH, 256) == bdd_dev_f32_epoch_storage_bytes(256));
    CHECK(BDD_DEVIATION_STORAGE_BYTES(BDD_Q16_16, BDD_PAPER, 7) == bdd_dev_q16_paper_storage_bytes(7));
  }
  CHECK(bdd_q16_paper_storage_bytes(0, 3) == 0);
  CHECK(bdd_q16_paper_storage_bytes(bdd::max_dynamic_cells, 2) == 0);
  // one byte short is refused; exactly the need is enough, and init writes nothing past it
  for (const int extra : {0, 1}) {
    const std::size_t need = bdd_f64_epoch_storage_bytes(11, 3);
    std::vector<unsigned char> raw(need + 64 + 8, 0xEE);
    auto* base = raw.data() + (8 - reinterpret_cast<std::uintptr_t>(raw.data()) % 8) % 8;
    auto* d = reinterpret_cast<bdd_detector*>(base);
    if (extra == 0) {
      CHECK(bdd_f64_epoch_init(d, 11, 3, need - 1) == BDD_STORAGE_TOO_SMALL);
      CHECK(bdd_f64_epoch_update(d, 0, 0, 0.0, 0) == BDD_NOT_INITIALISED);  // and the refusal wrote nothing
    }
    REQUIRE(bdd_f64_epoch_init(d, 11, 3, need) == BDD_OK);
    std::vector<double> q(33, 1.0);
    REQUIRE(bdd_f64_epoch_configure_from_double(d, q.data(), 0.5, 0.2, 100, nullptr) == BDD_OK);
    for (std::size_t t = 0; t < 3000; ++t) REQUIRE(bdd_f64_epoch_update(d, t % 11, t % 3, 1.0, (t + 1) % 11) == BDD_OK);
    for (std::size_t k = need; k < need + 64; ++k) REQUIRE(base[k] == 0xEE);
  }
}

TEST_CASE_TEMPLATE("C API: every family gives the C++ detector's statuses - alarms and snapshot bytes", Api,
                   bdd_q16_paper_api, bdd_q16_sequential_api, bdd_q16_epoch_api, bdd_f32_paper_api,
                   bdd_f32_sequential_api, bdd_f32_epoch_api, bdd_f64_paper_api, bdd_f64_sequential_api,
                   bdd_f64_epoch_api) {
  using cpp = typename Api::cpp;
  using value = typename cpp::value_type;
  constexpr bool epoch = std::is_same_v<cpp, bdd::epoch_detector<3, 2, value>>;
  buffer storage(Api::storage_bytes(3, 2));
  bdd_detector* d = storage.get();
  REQUIRE(Api::init(d, 3, 2, storage.size()) == BDD_OK);
  bdd_sequential_options o = {0.05, 1.0, 64.0};
  bdd::sequential_options so;
  cpp c;
  const std::uint64_t samples = epoch ? 200 : 40;
  CHECK(Api::configuration(d) == BDD_NOT_CONFIGURED);
  CHECK(static_cast<int>(Api::configuration(d)) == static_cast<int>(c.configuration()));
  REQUIRE(Api::configure(d, &q3x2[0][0], 0.4, 0.2, samples, &o) == BDD_OK);
  CHECK(Api::configuration(d) == BDD_OK);
  if constexpr (epoch) {
    REQUIRE(c.configure_from_double(q3x2, 0.4, 0.2, samples, so) == bdd::status::ok);
  } else if constexpr (cpp::threshold_type::prunes) {
    REQUIRE(c.configure_from_double(q3x2, 0.4, 0.2, samples) == bdd::status::ok);
  } else {
    REQUIRE(c.configure_from_double(q3x2, 0.4, 0.2, samples, so) == bdd::status::ok);
  }
  test::rng g(17);
  for (int t = 0; t < 2000; ++t) {
    const std::size_t x = g.below(4), u = g.below(2), xn = g.below(3);  // x = 3: a refused sample
    const double r = g.uniform(0.0, 4.0) + (t > 1000 && x == 1 && u == 1 ? -3.0 : 0.0);
    const value v = test::from_double<value>(r);
    typename Api::reward cr;
    if constexpr (bdd::is_fixed_v<value>) {
      cr = v.raw();
    } else {
      cr = v;
    }
    REQUIRE(static_cast<int>(Api::update(d, x, u, cr, xn)) == static_cast<int>(c.update(x, u, v, xn)));
    REQUIRE(Api::breached(d) == c.breached());
  }
  CHECK(c.breached());
  bdd_alarm a;
  REQUIRE(Api::alarm(d, &a) == BDD_OK);
  CHECK(a.raised == c.alarm().raised);
  CHECK(a.sample == c.alarm().sample);
  CHECK(a.x == c.alarm().x);
  CHECK(a.u == c.alarm().u);
  CHECK(a.statistic == bdd::numeric_traits<value>::to_double(c.alarm().statistic));
  if constexpr (epoch) {
    CHECK(a.window == c.alarm().window);
    CHECK(a.bank == c.alarm().bank);
  }
  bdd_verdict v;
  REQUIRE(Api::check(d, &v) == BDD_OK);
  CHECK(v.breach == c.check().breach);
  CHECK(v.threshold == bdd::numeric_traits<value>::to_double(c.check().threshold));
  CHECK(Api::samples(d) == c.samples());
  CHECK(Api::rejections(d, BDD_BAD_STATE) == c.rejections(bdd::status::bad_state));
  CHECK(Api::rejections(d, BDD_BAD_STATE) > 0);
  // A reason that names no status counts nothing, whatever it wraps to as a byte (-255 to bad_state).
  for (const int reason : {BDD_BAD_STATE - 256, -1, -255, static_cast<int>(bdd::status_count), 256 + BDD_BAD_STATE}) {
    CAPTURE(reason);
    CHECK(Api::rejections(d, reason) == 0);
  }
  REQUIRE(Api::snapshot_size(d) == bdd::snapshot_size<cpp>());
  bytes from_c(Api::snapshot_size(d)), from_cpp(bdd::snapshot_size<cpp>());
  REQUIRE(Api::save(d, from_c.data(), from_c.size()) == BDD_SNAPSHOT_OK);
  REQUIRE(bdd::save_snapshot(c, from_cpp.data(), from_cpp.size()) == bdd::snapshot_status::ok);
  CHECK(from_c == from_cpp);
  CHECK(Api::save(d, from_c.data(), from_c.size() - 1) == BDD_SNAPSHOT_BUFFER_TOO_SMALL);
  CHECK(Api::restore(d, from_cpp.data(), from_cpp.size()) == BDD_SNAPSHOT_OK);
}

TEST_CASE_TEMPLATE("C API: a buffer init has not accepted is refused by every function", Api, bdd_q16_paper_api,
                   bdd_q16_epoch_api, bdd_f32_sequential_api, bdd_f64_paper_api) {
  for (const std::uint64_t fill : {0ull, 0x5A5A5A5A5A5A5A5Aull, ~0ull}) {
    buffer storage(Api::storage_bytes(3, 2));
    for (auto& w : storage.words) w = fill;
    bdd_detector* d = storage.get();
    const std::vector<std::uint64_t> before = storage.words;
    CHECK(Api::configure(d, &q3x2[0][0], 0.4, 0.2, 100, nullptr) == BDD_NOT_INITIALISED);
    CHECK(Api::configuration(d) == BDD_NOT_INITIALISED);
    CHECK(Api::update(d, 0, 0, typename Api::reward{}, 0) == BDD_NOT_INITIALISED);
    CHECK(Api::breached(d));  // fail closed
    bdd_alarm a;
    bdd_verdict v;
    CHECK(Api::alarm(d, &a) == BDD_NOT_INITIALISED);
    CHECK(Api::check(d, &v) == BDD_NOT_INITIALISED);
    CHECK(Api::samples(d) == 0);
    CHECK(Api::rejections(d, BDD_BAD_STATE) == 0);
    CHECK(Api::snapshot_size(d) == 0);
    std::uint8_t b[64] = {};
    CHECK(Api::save(d, b, sizeof b) == BDD_SNAPSHOT_NOT_CONFIGURED);
    CHECK(Api::restore(d, b, sizeof b) == BDD_SNAPSHOT_NOT_CONFIGURED);
    CHECK(storage.words == before);  // nothing written
  }
  // A detector's bytes copied to another buffer are not a detector there; another family's functions
  // do not take it either.
  buffer one(Api::storage_bytes(3, 2)), two(Api::storage_bytes(3, 2));
  REQUIRE(Api::init(one.get(), 3, 2, one.size()) == BDD_OK);
  REQUIRE(Api::configure(one.get(), &q3x2[0][0], 0.4, 0.2, 100, nullptr) == BDD_OK);
  two.words = one.words;
  CHECK(Api::update(two.get(), 0, 0, typename Api::reward{}, 0) == BDD_NOT_INITIALISED);
  CHECK(Api::update(one.get(), 0, 0, typename Api::reward{}, 0) == BDD_OK);
  if constexpr (!std::is_same_v<Api, bdd_f64_paper_api>) {
    CHECK(bdd_f64_paper_update(one.get(), 0, 0, 0.0, 0) == BDD_NOT_INITIALISED);
  }
  CHECK(Api::init(one.get(), 0, 2, one.size()) == BDD_BAD_SHAPE);
  // Initialised, not configured (or its configuration refused): it reads as breached, and has no
  // alarm record or verdict to report.
  buffer fresh(Api::storage_bytes(3, 2));
  REQUIRE(Api::init(fresh.get(), 3, 2, fresh.size()) == BDD_OK);
  CHECK(Api::configuration(fresh.get()) == BDD_NOT_CONFIGURED);
  for (int attempt = 0; attempt < 2; ++attempt) {
    CHECK(Api::breached(fresh.get()));
    bdd_alarm fa;
    bdd_verdict fv;
    CHECK(Api::alarm(fresh.get(), &fa) == BDD_NOT_CONFIGURED);
    CHECK(Api::check(fresh.get(), &fv) == BDD_NOT_CONFIGURED);
    CHECK(Api::configure(fresh.get(), &q3x2[0][0], 1.5, 0.2, 100, nullptr) == BDD_BAD_GAMMA);
    CHECK(Api::configuration(fresh.get()) == BDD_BAD_GAMMA);  // why the last configure was refused
  }
  REQUIRE(Api::configure(fresh.get(), &q3x2[0][0], 0.4, 0.2, 100, nullptr) == BDD_OK);
  CHECK(Api::configuration(fresh.get()) == BDD_OK);
  CHECK_FALSE(Api::breached(fresh.get()));
  // A refused reconfiguration changes nothing: the detector stays configured (C++ configuration()).
  CHECK(Api::configure(fresh.get(), &q3x2[0][0], 0.4, -1.0, 100, nullptr) == BDD_BAD_EPSILON_BAR);
  CHECK(Api::configuration(fresh.get()) == BDD_OK);
  CHECK_FALSE(Api::breached(fresh.get()));
  CHECK(Api::update(one.get(), 0, 0, typename Api::reward{}, 0) == BDD_OK);  // a refused init changed nothing
}

// init's arguments follow C++'s init(states, actions, storage, bytes), the handle being the storage.
// A call written for the order before 0.3.0, (d, bytes, states, actions), reads as a shape of `bytes`
// x `states` with `actions` bytes of buffer: always too few (12 bytes a cell at least), so it is
// refused and writes nothing.
TEST_CASE_TEMPLATE("C API: an init call in the order before 0.3.0 is refused", Api, bdd_q16_paper_api,
                   bdd_q16_epoch_api, bdd_f32_sequential_api, bdd_f64_paper_api) {
  for (const std::pair<std::size_t, std::size_t>& shape :
       {std::pair<std::size_t, std::size_t>{3, 2}, {11, 3}, {1, 1}, {256, 16}}) {
    // (no structured binding: clang, in C++17, does not let CAPTURE's lambda name one)
    const std::size_t states = shape.first, actions = shape.second;
    CAPTURE(states);
    CAPTURE(actions);
    buffer storage(Api::storage_bytes(states, actions));
    const std::vector<std::uint64_t> before = storage.words;
    const bdd_status s = Api::init(storage.get(), storage.size(), states, actions);
    CHECK((s == BDD_STORAGE_TOO_SMALL || s == BDD_BAD_SHAPE));
    CHECK(storage.words == before);
    CHECK(Api::configuration(storage.get()) == BDD_NOT_INITIALISED);
    REQUIRE(Api::init(storage.get(), states, actions, storage.size()) == BDD_OK);
    CHECK(Api::configuration(storage.get()) == BDD_NOT_CONFIGURED);
  }
}

TEST_CASE_TEMPLATE("C API: a handle off by a byte is refused before anything is read", Api, bdd_q16_paper_api,
                   bdd_q16_epoch_api, bdd_f32_sequential_api, bdd_f64_paper_api) {
  // One word more than the detector needs, so that a handle one to seven bytes in still has its 16
  // header bytes inside the buffer: the refusal must come from the alignment, not from the tag (a
  // 4-byte load at an odd address is a HardFault on ARMv6-M; UBSan's alignment check watches here).
  buffer storage(Api::storage_bytes(3, 2) + 8);
  REQUIRE(Api::init(storage.get(), 3, 2, storage.size()) == BDD_OK);
  REQUIRE(Api::configure(storage.get(), &q3x2[0][0], 0.4, 0.2, 100, nullptr) == BDD_OK);
  const std::vector<std::uint64_t> before = storage.words;
  for (std::size_t offset = 1; offset < 8; ++offset) {
    CAPTURE(offset);
    auto* shifted = reinterpret_cast<bdd_detector*>(reinterpret_cast<unsigned char*>(storage.get()) + offset);
    CHECK(Api::update(shifted, 0, 0, typename Api::reward{}, 0) == BDD_NOT_INITIALISED);
    CHECK(Api::breached(shifted));
    CHECK(Api::samples(shifted) == 0);
    CHECK(Api::snapshot_size(shifted) == 0);
  }
  CHECK(storage.words == before);
  CHECK(Api::update(storage.get(), 0, 0, typename Api::reward{}, 0) == BDD_OK);
}

TEST_CASE("C API: a misaligned handle is refused even where its bytes forge a valid header") {
  // The header bdd::detail::c_family writes (c_api.hpp), forged at an address aligned to 4 but not 8:
  // only the alignment check can refuse it, so this holds on a core that loads misaligned words too.
  std::vector<std::uint64_t> words(bdd_q16_paper_storage_bytes(3, 2) / 8 + 2, 0);
  auto* at = reinterpret_cast<unsigned char*>(words.data()) + 4;
  const auto address = static_cast<std::uint64_t>(reinterpret_cast<std::uintptr_t>(at));
  const std::uint32_t family = 1;  // bdd_q16_paper
  const std::uint32_t forged[4] = {0xBDDC0DE0u ^ (family << 24) ^ static_cast<std::uint32_t>(address), family,
                                   static_cast<std::uint32_t>(address >> 32), 0};
  std::memcpy(at, forged, sizeof forged);
  auto* handle = reinterpret_cast<bdd_detector*>(at);
  CHECK(bdd_q16_paper_update(handle, 0, 0, 0, 0) == BDD_NOT_INITIALISED);
  CHECK(bdd_q16_paper_breached(handle));
  CHECK(bdd_q16_paper_samples(handle) == 0);
  CHECK(bdd_q16_paper_snapshot_size(handle) == 0);
  // The same header at an aligned address is taken for a detector (the forgery is faithful): its
  // zero object is a detector of no shape, which refuses state 0 as out of range.
  auto* aligned = reinterpret_cast<unsigned char*>(words.data());
  const auto aligned_address = static_cast<std::uint64_t>(reinterpret_cast<std::uintptr_t>(aligned));
  std::memset(words.data(), 0, words.size() * 8);
  const std::uint32_t faithful[4] = {0xBDDC0DE0u ^ (family << 24) ^ static_cast<std::uint32_t>(aligned_address), family,
                                     static_cast<std::uint32_t>(aligned_address >> 32), 0};
  std::memcpy(aligned, faithful, sizeof faithful);
  CHECK(bdd_q16_paper_update(reinterpret_cast<bdd_detector*>(aligned), 0, 0, 0, 0) == BDD_BAD_STATE);
}

#if defined(__linux__) && UINTPTR_MAX > 0xFFFFFFFFu
namespace {
// Page-aligned anonymous memory at exactly `at` (nullptr if that place cannot be had).
void* map_at(std::uintptr_t at, std::size_t length) {
  void* p = mmap(reinterpret_cast<void*>(at), length, PROT_READ | PROT_WRITE,
                 MAP_PRIVATE | MAP_ANONYMOUS | MAP_FIXED_NOREPLACE, -1, 0);
  if (p == MAP_FAILED) return nullptr;
  if (p != reinterpret_cast<void*>(at)) {
    munmap(p, length);
    return nullptr;
  }
  return p;
}
}  // namespace

TEST_CASE("C API: a copy is refused wherever it lies - the whole address is compared and not its folded halves") {
  // From a detector at 0x3X00'0000'0000, copies to two places: one whose address halves XOR to the
  // same 32 bits (0x4X00 ^ 0x7000 == 0x3X00 ^ 0), which a tag of the folded address would take for the
  // original, and one with the same low half and another high half. In the user half, clear of ASan's
  // shadow memory (below 0x10007fff8000) and its heap (from 0x600000000000).
  const std::size_t length = 8192;
  REQUIRE(bdd_q16_paper_storage_bytes(3, 2) <= length);
  void* place[3] = {nullptr, nullptr, nullptr};
  for (std::uintptr_t k = 0; k < 8 && place[2] == nullptr; ++k) {
    const std::uintptr_t high = k << 40;
    const std::uintptr_t at[3] = {0x300000000000u + high, 0x400000007000u + high, 0x400000000000u + high};
    for (int j = 0; j < 3; ++j) place[j] = map_at(at[j], length);
    if (place[0] != nullptr && place[1] != nullptr && place[2] != nullptr) break;
    for (void*& p : place) {
      if (p != nullptr) munmap(p, length);
      p = nullptr;
    }
  }
  REQUIRE(place[2] != nullptr);  // some three places could be mapped
  auto* one = static_cast<bdd_detector*>(place[0]);
  REQUIRE(bdd_q16_paper_init(one, 3, 2, length) == BDD_OK);
  REQUIRE(bdd_q16_paper_configure_from_double(one, &q3x2[0][0], 0.4, 0.2, 100, nullptr) == BDD_OK);
  for (int j = 1; j < 3; ++j) {
    CAPTURE(j);
    std::memcpy(place[j], place[0], length);
    auto* copy = static_cast<bdd_detector*>(place[j]);
    CHECK(bdd_q16_paper_update(copy, 0, 0, 0, 0) == BDD_NOT_INITIALISED);
    CHECK(bdd_q16_paper_breached(copy));
    CHECK(bdd_q16_paper_samples(copy) == 0);
  }
  CHECK(bdd_q16_paper_update(one, 0, 0, 0, 0) == BDD_OK);
  CHECK(bdd_q16_paper_samples(one) == 1);
  for (void* p : place) munmap(p, length);
}
#endif

TEST_CASE("C API: the epoch families report the alarm's bank - both banks raise it in turn") {
  // Q-hat = 0, gamma = 0: d = -r, xi = 0.2. W = 20; clean samples (d = 0), then from `start` on a
  // drift of 1 in cell (0,0): depending on where it starts, the younger or the older bank crosses first.
  const double zeros[3][2] = {};
  bool seen[2] = {false, false};
  for (std::uint64_t start = 0; start < 60; start += 3) {
    CAPTURE(start);
    buffer storage(bdd_f64_epoch_storage_bytes(3, 2));
    bdd_detector* d = storage.get();
    REQUIRE(bdd_f64_epoch_init(d, 3, 2, storage.size()) == BDD_OK);
    const bdd_sequential_options o = {0.05, 0.5, 64.0};
    REQUIRE(bdd_f64_epoch_configure_from_double(d, &zeros[0][0], 0.0, 0.2, 20, &o) == BDD_OK);
    bdd::epoch_detector<3, 2, double> c;
    REQUIRE(c.configure_from_double(zeros, 0.0, 0.2, 20, bdd::sequential_options{0.05, 0.5, 64.0}) == bdd::status::ok);
    for (std::uint64_t t = 0; t < start + 400 && !c.breached(); ++t) {
      const double r = t < start ? 0.0 : -1.0;
      const std::size_t x = t < start ? t % 3 : 0;
      REQUIRE(bdd_f64_epoch_update(d, x, 0, r, 1) == BDD_OK);
      REQUIRE(c.update(x, 0, r, 1) == bdd::status::ok);
    }
    REQUIRE(c.breached());
    bdd_alarm a;
    REQUIRE(bdd_f64_epoch_alarm(d, &a) == BDD_OK);
    CHECK(a.raised);
    CHECK(a.sample == c.alarm().sample);
    CHECK(a.window == c.alarm().window);
    CHECK(a.bank == c.alarm().bank);
    seen[c.alarm().bank & 1] = true;
  }
  CHECK(seen[0]);
  CHECK(seen[1]);
}

TEST_CASE("C API: raw Q16.16 observers report the C++ detector's raw values") {
  buffer storage(bdd_q16_sequential_storage_bytes(3, 2));
  bdd_detector* d = storage.get();
  REQUIRE(bdd_q16_sequential_init(d, 3, 2, storage.size()) == BDD_OK);
  auto c = bdd::detector<3, 2, bdd::q16_16, bdd::sequential_threshold<bdd::q16_16>>();
  REQUIRE(c.configure_from_double(q3x2, 0.4, 0.2, 0, {}) == bdd::status::ok);
  REQUIRE(bdd_q16_sequential_configure_from_double(d, &q3x2[0][0], 0.4, 0.2, 0, nullptr) == BDD_OK);
  for (int k = 0; k < 40; ++k) {
    REQUIRE(bdd_q16_sequential_update(d, 1, 0, bdd::q16_16(3.4).raw(), 2) == BDD_OK);
    REQUIRE(c.update(1, 0, bdd::q16_16(3.4), 2) == bdd::status::ok);
  }
  bdd_verdict_q16 v;
  bdd_alarm_q16 a;
  REQUIRE(bdd_q16_sequential_check_raw(d, &v) == BDD_OK);
  REQUIRE(bdd_q16_sequential_alarm_raw(d, &a) == BDD_OK);
  CHECK(v.threshold == c.check().threshold.raw());
  CHECK(v.bound == c.check().bound.raw());
  CHECK(v.statistic == c.check().statistic.raw());
  CHECK(v.threshold != v.bound);
  CHECK(a.raised == c.breached());
  CHECK(a.statistic == c.alarm().statistic.raw());
  CHECK(bdd_q16_sequential_check_raw(d, nullptr) == BDD_NO_STORAGE);
}

TEST_CASE("C API: Q16.16 on borrowed tables - the cells alone in the buffer and the in-buffer detector's results") {
  // The exported raw tables, as firmware keeps them in flash; each mode runs in a buffer of the cells
  // alone beside one that holds the tables too, on the same stream: same statuses, alarms and bytes.
  auto source = bdd::detector<3, 2, bdd::q16_16>::from_double(q3x2, 0.4, 0.2);
  REQUIRE(source.configuration() == bdd::status::ok);
  static std::int32_t q_raw[3][2], v_raw[3];
  for (std::size_t x = 0; x < 3; ++x) {
    for (std::size_t u = 0; u < 2; ++u) q_raw[x][u] = source.q_hat(x, u).raw();
    v_raw[x] = source.discounted_value(x).raw();
  }
  const std::int32_t bound = source.bound().raw();
  const std::size_t shapes[][2] = {{1, 1}, {3, 2}, {11, 3}, {33, 2}, {256, 16}, {500, 6}};
  for (const auto& s : shapes) {  // the macro covers the exact need, by the object bound's slack only
    CAPTURE(s[0]);
    CAPTURE(s[1]);
    const std::size_t a = s[0], b = s[1];
    CHECK(BDD_Q16_BORROWED_STORAGE_BYTES(BDD_PAPER, a, b) >= bdd_q16_paper_storage_bytes_borrowed(a, b));
    CHECK(BDD_Q16_BORROWED_STORAGE_BYTES(BDD_PAPER, a, b) - bdd_q16_paper_storage_bytes_borrowed(a, b) <= 88);
    CHECK(BDD_Q16_BORROWED_STORAGE_BYTES(BDD_SEQUENTIAL, a, b) >= bdd_q16_sequential_storage_bytes_borrowed(a, b));
    CHECK(BDD_Q16_BORROWED_STORAGE_BYTES(BDD_SEQUENTIAL, a, b) - bdd_q16_sequential_storage_bytes_borrowed(a, b) <= 88);
    CHECK(BDD_Q16_BORROWED_STORAGE_BYTES(BDD_EPOCH, a, b) >= bdd_q16_epoch_storage_bytes_borrowed(a, b));
    CHECK(BDD_Q16_BORROWED_STORAGE_BYTES(BDD_EPOCH, a, b) - bdd_q16_epoch_storage_bytes_borrowed(a, b) <= 88);
    CHECK(bdd_q16_paper_storage_bytes_borrowed(a, b) < bdd_q16_paper_storage_bytes(a, b));
  }
  if (sizeof(void*) == 8) {
    CHECK(BDD_Q16_BORROWED_STORAGE_BYTES(BDD_PAPER, 11, 3) == bdd_q16_paper_storage_bytes_borrowed(11, 3));
    CHECK(BDD_Q16_BORROWED_STORAGE_BYTES(BDD_EPOCH, 11, 3) == bdd_q16_epoch_storage_bytes_borrowed(11, 3));
  }
  CHECK(bdd_q16_paper_storage_bytes_borrowed(0, 2) == 0);

  struct family {
    const char* name;
    decltype(&bdd_q16_paper_storage_bytes_borrowed) borrowed_bytes;
    decltype(&bdd_q16_paper_init_borrowed) init_borrowed;
    decltype(&bdd_q16_paper_storage_bytes) bytes;
    decltype(&bdd_q16_paper_init) init;
    decltype(&bdd_q16_paper_configure_from_double) configure;
    decltype(&bdd_q16_paper_configure_from_raw) configure_raw;
    decltype(&bdd_q16_paper_update) update;
    decltype(&bdd_q16_paper_alarm_raw) alarm_raw;
    decltype(&bdd_q16_paper_save) save;
    decltype(&bdd_q16_paper_snapshot_size) snapshot_size;
    std::uint64_t samples;
  };
#define BDD_TEST_BORROWED(F, n)                                                                                \
  family {                                                                                                     \
#F, F##_storage_bytes_borrowed, F##_init_borrowed, F##_storage_bytes, F##_init, F##_configure_from_double, \
        F##_configure_from_raw, F##_update, F##_alarm_raw, F##_save, F##_snapshot_size, n                      \
  }
  const family families[] = {BDD_TEST_BORROWED(bdd_q16_paper, 30), BDD_TEST_BORROWED(bdd_q16_sequential, 0),
                             BDD_TEST_BORROWED(bdd_q16_epoch, 20)};
#undef BDD_TEST_BORROWED
  for (const family& f : families) {
    CAPTURE(f.name);
    buffer cells(f.borrowed_bytes(3, 2)), whole(f.bytes(3, 2));
    bdd_detector* lent = cells.get();
    bdd_detector* own = whole.get();
    CHECK(f.init_borrowed(lent, 3, 2, f.borrowed_bytes(3, 2) - 1) == BDD_STORAGE_TOO_SMALL);
    REQUIRE(f.init_borrowed(lent, 3, 2, f.borrowed_bytes(3, 2)) == BDD_OK);
    REQUIRE(f.init(own, 3, 2, whole.size()) == BDD_OK);
    // computing tables needs room for them: refused on borrowed storage, which stays unconfigured
    CHECK(f.configure(lent, &q3x2[0][0], 0.4, 0.2, f.samples, nullptr) == BDD_BAD_Q_TABLE);
    CHECK(f.update(lent, 0, 0, 0, 0) == BDD_NOT_CONFIGURED);
    REQUIRE(f.configure_raw(lent, &q_raw[0][0], v_raw, bound, f.samples, nullptr) == BDD_OK);
    REQUIRE(f.configure_raw(own, &q_raw[0][0], v_raw, bound, f.samples, nullptr) == BDD_OK);
    for (int k = 0; k < 200; ++k) {
      const std::size_t x = static_cast<std::size_t>(k % 3), u = static_cast<std::size_t>(k % 2);
      const std::int32_t r = k > 100 && x == 1 ? -20 * 65536 : (k % 5) * 65536;
      REQUIRE(f.update(lent, x, u, r, (x + 1) % 3) == f.update(own, x, u, r, (x + 1) % 3));
    }
    bdd_alarm_q16 a{}, b{};
    REQUIRE(f.alarm_raw(lent, &a) == BDD_OK);
    REQUIRE(f.alarm_raw(own, &b) == BDD_OK);
    CHECK(a.raised);
    CHECK((a.raised == b.raised && a.sample == b.sample && a.x == b.x && a.u == b.u && a.statistic == b.statistic &&
           a.threshold == b.threshold));
    bytes one(f.snapshot_size(lent)), two(f.snapshot_size(own));
    REQUIRE(f.save(lent, one.data(), one.size()) == BDD_SNAPSHOT_OK);
    REQUIRE(f.save(own, two.data(), two.size()) == BDD_SNAPSHOT_OK);
    CHECK(one == two);
  }
}
