// SPDX-License-Identifier: MIT
// tests/fuzz/fuzz_c_api.cpp -- libFuzzer target: the C interface (bdd/bdd.h) as a C caller drives it,
// every argument from the input: configure (from doubles, from raw Q16.16 tables, with options or
// NULL), update with any indices and any reward bits, rejections with any int as the reason, check,
// alarm, save and restore of any bytes, reset -- on the C example's two types (Q16.16 paper mode,
// float sequential mode). Asserted: no crash and no undefined behaviour (the sanitizers); every
// status is one bdd.h names; a refused update or restore changes nothing (the snapshot before and
// after is the same bytes); an accepted snapshot saves back as itself; the latch is true whenever
// check() declares a breach at a t_c it tests.
#include <bdd/snapshot.hpp>
#include <cstdint>
#include <cstring>
#include <vector>

#include "fuzz_input.hpp"

extern "C" {
#include "monitors.h"
}

namespace {

using bytes = std::vector<std::uint8_t>;
// A 3x2 snapshot's header and bank (t_c, the alarm, the cells), before the refusal counters: the
// same size for Q16.16 and float (4-byte values, 8-byte sums).
constexpr std::size_t state_bytes = bdd::snapshot_header_size + bdd::detail::snapshot_bank_bytes<float>(6);
static_assert(bdd::detail::snapshot_bank_bytes<float>(6) == bdd::detail::snapshot_bank_bytes<bdd::q16_16>(6), "");

template <typename Monitor, typename Reward, typename Api>
void drive(fuzz::input& in, const Api& api) {
  Monitor m;
  std::memset(&m, 0, sizeof m);
  if (in.byte() % 2) api.init(&m);
  std::uint64_t min_samples = 0;
  const auto saved = [&] {
    bytes b(api.snapshot_size());
    const bdd_snapshot_status s = api.save(&m, b.data(), b.size());
    FUZZ_CHECK(s == BDD_SNAPSHOT_OK || s == BDD_SNAPSHOT_NOT_CONFIGURED);
    return s == BDD_SNAPSHOT_OK ? b : bytes();
  };
  while (!in.empty()) {
    switch (in.byte() % 8) {
      case 0: {
        double q[6];
        for (double& v : q) v = in.real();
        bdd_sequential_options o = {in.real(), in.real(), in.real()};
        const std::uint64_t asked = in.bits(1);
        const bdd_status s = api.configure(&m, q, in.real(), in.real(), asked, in.byte() % 2 ? &o : nullptr);
        FUZZ_CHECK(s >= BDD_OK && s <= BDD_BAD_MIN_SAMPLES);
        if (s == BDD_OK) min_samples = asked;  // a refusal keeps the configuration before it
        break;
      }
      case 1: {
        std::int32_t q[6], v[3];
        for (auto& e : q) e = static_cast<std::int32_t>(in.bits(4));
        for (auto& e : v) e = static_cast<std::int32_t>(in.bits(4));
        const std::uint64_t asked = in.bits(1);
        const bdd_status s = api.configure_raw(&m, q, v, static_cast<std::int32_t>(in.bits(4)), asked, nullptr);
        FUZZ_CHECK(s >= BDD_OK && s <= BDD_BAD_MIN_SAMPLES);
        if (s == BDD_OK) min_samples = asked;
        break;
      }
      case 2:
      case 3:
      case 4: {
        const std::size_t x = in.index(3), u = in.index(2), next = in.index(3);
        Reward r;
        const std::uint64_t raw = in.bits(sizeof r);
        std::memcpy(&r, &raw, sizeof r);
        const bytes before = saved();
        const std::uint32_t refusals = api.rejections(&m, BDD_REWARD_OUT_OF_RANGE) + api.rejections(&m, BDD_BAD_STATE);
        const bdd_status s = api.update(&m, x, u, r, next);
        FUZZ_CHECK(s >= BDD_OK && s <= BDD_BAD_MIN_SAMPLES);
        if (s != BDD_OK && !before.empty()) {
          // only the refusal count for the reason moves: the header and the bank are the same bytes
          const bytes after = saved();
          FUZZ_CHECK(after.size() == before.size() && std::memcmp(after.data(), before.data(), state_bytes) == 0);
          if (s == BDD_REWARD_OUT_OF_RANGE || s == BDD_BAD_STATE) {
            FUZZ_CHECK(api.rejections(&m, BDD_REWARD_OUT_OF_RANGE) + api.rejections(&m, BDD_BAD_STATE) == refusals + 1);
          }
        }
        break;
      }
      case 5: {
        const int reason = static_cast<int>(in.bits(4));
        const std::uint32_t n = api.rejections(&m, static_cast<bdd_status>(reason));
        if (reason < 0 || reason > BDD_BAD_MIN_SAMPLES) FUZZ_CHECK(n == 0);
        break;
      }
      case 6: {
        bytes b = saved();
        if (b.empty()) b.resize(api.snapshot_size());
        const std::size_t at = static_cast<std::size_t>(in.bits(2)) % b.size();
        b[at] = in.byte();
        const bytes before = saved();
        const bdd_snapshot_status s = api.restore(&m, b.data(), b.size());
        FUZZ_CHECK(s >= BDD_SNAPSHOT_OK && s <= BDD_SNAPSHOT_BAD_CONTENTS);
        if (s != BDD_SNAPSHOT_OK) {
          FUZZ_CHECK(saved() == before);
        } else {
          FUZZ_CHECK(saved() == bytes(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(api.snapshot_size())));
        }
        break;
      }
      default: {
        const bdd_verdict v = api.check(&m);
        const bdd_alarm a = api.alarm(&m);
        FUZZ_CHECK(a.raised == api.breached(&m));
        const std::uint64_t from = min_samples > 1 ? min_samples : 1;
        if (v.breach && api.samples(&m) >= from && !saved().empty()) FUZZ_CHECK(api.breached(&m));
        if (in.byte() == 0xA5) api.reset(&m);
      }
    }
  }
}

template <typename Monitor, typename Reward>
struct c_functions {
  void (*init)(Monitor*);
  bdd_status (*configure)(Monitor*, const double*, double, double, std::uint64_t, const bdd_sequential_options*);
  bdd_status (*configure_raw)(Monitor*, const std::int32_t*, const std::int32_t*, std::int32_t, std::uint64_t,
                              const bdd_sequential_options*);
  bdd_status (*update)(Monitor*, std::size_t, std::size_t, Reward, std::size_t);
  bool (*breached)(const Monitor*);
  bdd_alarm (*alarm)(const Monitor*);
  bdd_verdict (*check)(const Monitor*);
  void (*reset)(Monitor*);
  std::uint64_t (*samples)(const Monitor*);
  std::uint32_t (*rejections)(const Monitor*, bdd_status);
  std::size_t (*snapshot_size)();
  bdd_snapshot_status (*save)(const Monitor*, std::uint8_t*, std::size_t);
  bdd_snapshot_status (*restore)(Monitor*, const std::uint8_t*, std::size_t);
};

#define BDD_FUZZ_C_FUNCTIONS(NAME)                                                                                   \
  {                                                                                                                  \
    NAME##_init, NAME##_configure, NAME##_configure_raw, NAME##_update, NAME##_breached, NAME##_alarm, NAME##_check, \
        NAME##_reset, NAME##_samples, NAME##_rejections, NAME##_snapshot_size, NAME##_save, NAME##_restore           \
  }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  fuzz::input in(data + 1, size - 1);
  if (data[0] % 2 == 0) {
    const c_functions<readme_monitor, std::int32_t> api = BDD_FUZZ_C_FUNCTIONS(readme_monitor);
    drive<readme_monitor, std::int32_t>(in, api);
  } else {
    const c_functions<sequential_monitor, float> api = BDD_FUZZ_C_FUNCTIONS(sequential_monitor);
    drive<sequential_monitor, float>(in, api);
  }
  return 0;
}
