// SPDX-License-Identifier: MIT
// tests/fuzz/fuzz_c_api.cpp -- libFuzzer target: the C interface (bdd/bdd.h) as a C caller drives it,
// every argument from the input, in any of the nine families: init (any shape up to 4x3, any byte
// count, an offset buffer), configure (from doubles, from raw Q16.16 tables, with options or NULL),
// update with any indices and any reward bits, rejections with any int as the reason, check, alarm,
// save and restore of any bytes, reset, and the detector's bytes copied elsewhere. Asserted: no crash
// and no undefined behaviour (the sanitizers); every status is one bdd.h names; a refused init,
// update or restore changes nothing (the buffer's or the snapshot's bytes); an accepted snapshot
// saves back as itself; the latch is true whenever check() declares a breach at a t_c it tests; a
// buffer init has not accepted is refused.
#include <bdd/bdd.h>

#include <algorithm>
#include <bdd/snapshot.hpp>
#include <cstdint>
#include <cstring>
#include <vector>

#include "fuzz_input.hpp"

namespace {

using bytes = std::vector<std::uint8_t>;

template <typename Reward>
struct family {
  std::size_t (*storage_bytes)(std::size_t, std::size_t);
  bdd_status (*init)(bdd_detector*, std::size_t, std::size_t, std::size_t);
  bdd_status (*configure)(bdd_detector*, const double*, double, double, std::uint64_t, const bdd_sequential_options*);
  bdd_status (*configure_raw)(bdd_detector*, const std::int32_t*, const std::int32_t*, std::int32_t, std::uint64_t,
                              const bdd_sequential_options*);  // q16 only
  bdd_status (*update)(bdd_detector*, std::size_t, std::size_t, Reward, std::size_t);
  bool (*breached)(const bdd_detector*);
  bdd_status (*alarm)(const bdd_detector*, bdd_alarm*);
  bdd_status (*check)(const bdd_detector*, bdd_verdict*);
  bdd_status (*reset)(bdd_detector*);
  std::uint64_t (*samples)(const bdd_detector*);
  std::uint32_t (*rejections)(const bdd_detector*, int);
  std::size_t (*snapshot_size)(const bdd_detector*);
  bdd_snapshot_status (*save)(const bdd_detector*, std::uint8_t*, std::size_t);
  bdd_snapshot_status (*restore)(bdd_detector*, const std::uint8_t*, std::size_t);
  bool detector;  // not the epoch detector: one bank, check() is the latch's own verdict
};

#define BDD_FUZZ_FAMILY(F, RAW, RESET, DETECTOR)                                                                 \
  {                                                                                                              \
    F##_storage_bytes, F##_init, F##_configure_from_double, RAW, F##_update, F##_breached, F##_alarm, F##_check, \
        RESET, F##_samples, F##_rejections, F##_snapshot_size, F##_save, F##_restore, DETECTOR                   \
  }

bool is_status(bdd_status s) {
  return (s >= BDD_OK && s <= BDD_BAD_EPOCH_LENGTH) || (s >= BDD_BAD_SHAPE && s <= BDD_NOT_INITIALISED);
}

template <typename Reward>
void drive(fuzz::input& in, const family<Reward>& api) {
  std::vector<std::uint64_t> words(512, 0);  // more than any 4x3 detector takes (init may accept more)
  std::vector<std::uint64_t> other(512, 0);
  auto* d = reinterpret_cast<bdd_detector*>(words.data());
  const auto buffer = [&] {
    return bytes(reinterpret_cast<const std::uint8_t*>(words.data()),
                 reinterpret_cast<const std::uint8_t*>(words.data() + words.size()));
  };
  std::size_t states = 0, actions = 0;
  std::uint64_t min_samples = 0;
  bool initialised = false;
  const auto saved = [&] {
    bytes b(api.snapshot_size(d));
    if (b.empty()) return b;
    const bdd_snapshot_status s = api.save(d, b.data(), b.size());
    FUZZ_CHECK(s == BDD_SNAPSHOT_OK || s == BDD_SNAPSHOT_NOT_CONFIGURED);
    return s == BDD_SNAPSHOT_OK ? b : bytes();
  };
  while (!in.empty()) {
    switch (in.byte() % 10) {
      case 0: {  // init: any shape, any size, sometimes an offset buffer
        const std::size_t s = in.index(4), a = in.index(3);
        const std::size_t size = static_cast<std::size_t>(in.bits(2)) % (words.size() * 8 - 8);
        const bool offset = in.byte() % 8 == 0;
        auto* at = offset ? reinterpret_cast<bdd_detector*>(reinterpret_cast<std::uint8_t*>(words.data()) + 4) : d;
        const bytes before = buffer();
        const bdd_status st = api.init(at, s, a, size);
        FUZZ_CHECK(is_status(st));
        if (st != BDD_OK) {
          FUZZ_CHECK(buffer() == before);
        } else {
          FUZZ_CHECK(!offset && size >= api.storage_bytes(s, a));
          states = s;
          actions = a;
          min_samples = 0;
          initialised = true;
        }
        break;
      }
      case 1: {
        // Q-hat as large as the shape init accepted: C passes a pointer, and the size is the caller's
        // to get right (an index() of 255 gives a shape beyond 4x3 that a large enough buffer holds).
        std::vector<double> q(std::max<std::size_t>(1, states * actions));
        for (double& v : q) v = in.real();
        bdd_sequential_options o = {in.real(), in.real(), in.real()};
        const std::uint64_t asked = in.bits(1);
        const bdd_status s = api.configure(d, q.data(), in.real(), in.real(), asked, in.byte() % 2 ? &o : nullptr);
        FUZZ_CHECK(is_status(s));
        FUZZ_CHECK(initialised || s == BDD_NOT_INITIALISED);
        if (s == BDD_OK) min_samples = asked;  // a refusal keeps the configuration before it
        break;
      }
      case 2: {
        if (api.configure_raw == nullptr) break;
        std::vector<std::int32_t> q(std::max<std::size_t>(1, states * actions)), v(std::max<std::size_t>(1, states));
        for (auto& e : q) e = static_cast<std::int32_t>(in.bits(4));
        for (auto& e : v) e = static_cast<std::int32_t>(in.bits(4));
        const std::uint64_t asked = in.bits(1);
        const bdd_status s =
            api.configure_raw(d, q.data(), v.data(), static_cast<std::int32_t>(in.bits(4)), asked, nullptr);
        FUZZ_CHECK(is_status(s));
        if (s == BDD_OK) min_samples = asked;
        break;
      }
      case 3:
      case 4:
      case 5: {
        const std::size_t x = in.index(states), u = in.index(actions), next = in.index(states);
        Reward r;
        const std::uint64_t raw = in.bits(sizeof r);
        std::memcpy(&r, &raw, sizeof r);
        const bytes before = saved();
        const std::size_t cells_end = before.empty() ? 0 : before.size() - 4 - 4 * BDD_BAD_MIN_SAMPLES - 4;
        const bdd_status s = api.update(d, x, u, r, next);
        FUZZ_CHECK(is_status(s));
        FUZZ_CHECK(initialised || s == BDD_NOT_INITIALISED);
        if (s != BDD_OK && !before.empty() && api.detector) {
          // only the refusal count for the reason moves: the header and the bank are the same bytes
          const bytes after = saved();
          FUZZ_CHECK(after.size() == before.size() && std::memcmp(after.data(), before.data(), cells_end) == 0);
        }
        break;
      }
      case 6: {
        const int reason = static_cast<int>(in.bits(4));
        const std::uint32_t n = api.rejections(d, reason);
        if (reason < 0 || reason > BDD_BAD_MIN_SAMPLES) FUZZ_CHECK(n == 0);
        break;
      }
      case 7: {
        bytes b = saved();
        if (b.empty()) b.resize(64);
        const std::size_t at = static_cast<std::size_t>(in.bits(2)) % b.size();
        b[at] = in.byte();
        const bytes before = saved();
        const bdd_snapshot_status s = api.restore(d, b.data(), b.size());
        FUZZ_CHECK(s >= BDD_SNAPSHOT_OK && s <= BDD_SNAPSHOT_BAD_CONTENTS);
        if (s != BDD_SNAPSHOT_OK) {
          FUZZ_CHECK(saved() == before);
        } else {
          FUZZ_CHECK(saved() == bytes(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(api.snapshot_size(d))));
        }
        break;
      }
      case 8: {  // the bytes copied elsewhere are not a detector there
        other = words;
        Reward r{};
        FUZZ_CHECK(api.update(reinterpret_cast<bdd_detector*>(other.data()), 0, 0, r, 0) == BDD_NOT_INITIALISED);
        FUZZ_CHECK(api.breached(reinterpret_cast<bdd_detector*>(other.data())));
        break;
      }
      default: {
        bdd_verdict v;
        bdd_alarm a;
        const bdd_status sv = api.check(d, &v), sa = api.alarm(d, &a);
        FUZZ_CHECK(sv == sa && (sv == BDD_OK || sv == BDD_NOT_INITIALISED || sv == BDD_NOT_CONFIGURED));
        if (sv == BDD_OK) {
          FUZZ_CHECK(a.raised == api.breached(d));
          const std::uint64_t from = min_samples > 1 ? min_samples : 1;
          if (api.detector && v.breach && api.samples(d) >= from && !saved().empty()) FUZZ_CHECK(api.breached(d));
        } else {
          FUZZ_CHECK(api.breached(d));  // fail closed
        }
        if (in.byte() == 0xA5 && api.reset != nullptr) {
          const bdd_status s = api.reset(d);
          FUZZ_CHECK(s == BDD_OK || s == BDD_NOT_INITIALISED);
        }
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  fuzz::input in(data + 1, size - 1);
  switch (data[0] % 9) {
    case 0: {
      const family<std::int32_t> f =
          BDD_FUZZ_FAMILY(bdd_q16_paper, bdd_q16_paper_configure_from_raw, bdd_q16_paper_reset, true);
      drive(in, f);
      break;
    }
    case 1: {
      const family<std::int32_t> f =
          BDD_FUZZ_FAMILY(bdd_q16_sequential, bdd_q16_sequential_configure_from_raw, bdd_q16_sequential_reset, true);
      drive(in, f);
      break;
    }
    case 2: {
      const family<std::int32_t> f =
          BDD_FUZZ_FAMILY(bdd_q16_epoch, bdd_q16_epoch_configure_from_raw, bdd_q16_epoch_reset, false);
      drive(in, f);
      break;
    }
    case 3: {
      const family<float> f = BDD_FUZZ_FAMILY(bdd_f32_paper, nullptr, bdd_f32_paper_reset, true);
      drive(in, f);
      break;
    }
    case 4: {
      const family<float> f = BDD_FUZZ_FAMILY(bdd_f32_sequential, nullptr, bdd_f32_sequential_reset, true);
      drive(in, f);
      break;
    }
    case 5: {
      const family<float> f = BDD_FUZZ_FAMILY(bdd_f32_epoch, nullptr, bdd_f32_epoch_reset, false);
      drive(in, f);
      break;
    }
    case 6: {
      const family<double> f = BDD_FUZZ_FAMILY(bdd_f64_paper, nullptr, bdd_f64_paper_reset, true);
      drive(in, f);
      break;
    }
    case 7: {
      const family<double> f = BDD_FUZZ_FAMILY(bdd_f64_sequential, nullptr, bdd_f64_sequential_reset, true);
      drive(in, f);
      break;
    }
    default: {
      const family<double> f = BDD_FUZZ_FAMILY(bdd_f64_epoch, nullptr, bdd_f64_epoch_reset, false);
      drive(in, f);
    }
  }
  return 0;
}
