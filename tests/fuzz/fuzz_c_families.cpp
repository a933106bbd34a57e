// SPDX-License-Identifier: MIT
// tests/fuzz/fuzz_c_families.cpp -- libFuzzer target: the eighteen C families at once (the nine
// tabular and the nine deviation ones: a family's init tags the buffer), driven by a byte stream, on
// heap buffers of exactly the bytes each was initialised with (malloc'd to that size, so
// that AddressSanitizer sees any read past a detector's own storage). Operations: init a slot with
// any family and shape, configure, update with any indices and reward bits, copy a slot's bytes to
// another slot of the same size, call any family's functions on any slot (the wrong family's
// included), handles offset into a slot by 1 to 7 bytes (still at least BDD_HANDLE_BYTES readable),
// save and restore between slots. Asserted: no crash and no undefined behaviour; a buffer init has
// not accepted for a family -- never initialised, another family's, a copy elsewhere, an offset handle -- is
// refused by that family's every function with nothing written (breached() reads true); every
// status is one bdd.h names.
#include <bdd/bdd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "fuzz_input.hpp"

namespace {

// One family's functions, with the reward as a raw 64-bit pattern its own type is formed from. A
// deviation family is driven through the same shape: states x actions cells, cell x * 5 + u (so
// that some indices are out of range), d the reward, the bound epsilon_bar; Q-hat, gamma and x' unused.
struct family {
  std::size_t (*storage_bytes)(std::size_t, std::size_t);
  bdd_status (*init)(bdd_detector*, std::size_t, std::size_t, std::size_t);
  bdd_status (*configure)(bdd_detector*, const double*, double, double, std::uint64_t, const bdd_sequential_options*);
  bdd_status (*update)(bdd_detector*, std::size_t, std::size_t, std::uint64_t, std::size_t);
  bool (*breached)(const bdd_detector*);
  std::uint64_t (*samples)(const bdd_detector*);
  std::size_t (*snapshot_size)(const bdd_detector*);
  bdd_snapshot_status (*save)(const bdd_detector*, std::uint8_t*, std::size_t);
  bdd_snapshot_status (*restore)(bdd_detector*, const std::uint8_t*, std::size_t);
};

template <typename Reward>
Reward reward_of(std::uint64_t bits) {
  Reward r;
  std::memcpy(&r, &bits, sizeof r);
  return r;
}

#define BDD_FUZZ_FAMILY(F, REWARD)                                                          \
  family {                                                                                  \
    F##_storage_bytes, F##_init, F##_configure_from_double,                                 \
        [](bdd_detector* d, std::size_t x, std::size_t u, std::uint64_t r, std::size_t n) { \
          return F##_update(d, x, u, reward_of<REWARD>(r), n);                              \
        },                                                                                  \
        F##_breached, F##_samples, F##_snapshot_size, F##_save, F##_restore                 \
  }
bdd_deviation_detector* as_deviation(bdd_detector* d) { return reinterpret_cast<bdd_deviation_detector*>(d); }
const bdd_deviation_detector* as_deviation(const bdd_detector* d) {
  return reinterpret_cast<const bdd_deviation_detector*>(d);
}
#define BDD_FUZZ_DEVIATION_FAMILY(F, REWARD)                                                                         \
  family {                                                                                                           \
    [](std::size_t s, std::size_t a) { return F##_storage_bytes(s * a); },                                           \
        [](bdd_detector* d, std::size_t s, std::size_t a, std::size_t n) {                                           \
          return F##_init(as_deviation(d), s * a, n);                                                                \
        },                                                                                                           \
        [](bdd_detector* d, const double*, double, double bound, std::uint64_t m, const bdd_sequential_options* o) { \
          return F##_configure_from_double(as_deviation(d), bound, m, o);                                            \
        },                                                                                                           \
        [](bdd_detector* d, std::size_t x, std::size_t u, std::uint64_t r, std::size_t) {                            \
          return F##_update(as_deviation(d), x * 5 + u, reward_of<REWARD>(r));                                       \
        },                                                                                                           \
        [](const bdd_detector* d) { return F##_breached(as_deviation(d)); },                                         \
        [](const bdd_detector* d) { return F##_samples(as_deviation(d)); },                                          \
        [](const bdd_detector* d) { return F##_snapshot_size(as_deviation(d)); },                                    \
        [](const bdd_detector* d, std::uint8_t* b, std::size_t n) { return F##_save(as_deviation(d), b, n); },       \
        [](bdd_detector* d, const std::uint8_t* b, std::size_t n) { return F##_restore(as_deviation(d), b, n); }     \
  }
// Each arithmetic and mode, in the order the family index assumes: Q16.16, float, double x paper,
// sequential, epoch (so fam % 3 == 2 is an epoch family, fam % 9 < 3 a Q16.16 one), tabular first.
#define BDD_FUZZ_EACH(FAMILY, PREFIX)                                                                             \
  FAMILY(PREFIX##q16_paper, std::int32_t), FAMILY(PREFIX##q16_sequential, std::int32_t),                          \
      FAMILY(PREFIX##q16_epoch, std::int32_t), FAMILY(PREFIX##f32_paper, float),                                  \
      FAMILY(PREFIX##f32_sequential, float), FAMILY(PREFIX##f32_epoch, float), FAMILY(PREFIX##f64_paper, double), \
      FAMILY(PREFIX##f64_sequential, double), FAMILY(PREFIX##f64_epoch, double)
constexpr int family_count = 18;
const family families[family_count] = {BDD_FUZZ_EACH(BDD_FUZZ_FAMILY, bdd_),
                                       BDD_FUZZ_EACH(BDD_FUZZ_DEVIATION_FAMILY, bdd_dev_)};
#undef BDD_FUZZ_EACH
#undef BDD_FUZZ_FAMILY
#undef BDD_FUZZ_DEVIATION_FAMILY
bool is_q16(int fam) { return fam % 9 < 3; }

bool is_status(bdd_status s) {
  return (s >= BDD_OK && s <= BDD_BAD_EPOCH_LENGTH) || (s >= BDD_BAD_SHAPE && s <= BDD_NOT_INITIALISED);
}

// A caller's buffer of exactly `size` bytes (malloc aligns to 16), which family's init wrote its
// bytes, and at which address: a detector of that family where the bytes lie at that address (the
// buffer init was given, or the same address again after a copy back), none elsewhere.
struct slot {
  std::uint8_t* bytes = nullptr;
  std::size_t size = 0;
  int family_of_bytes = -1;  // -1: no init wrote them
  const void* written_at = nullptr;
  ~slot() { std::free(bytes); }
  void make(std::size_t n) {
    std::free(bytes);
    bytes = static_cast<std::uint8_t*>(std::malloc(n));
    FUZZ_CHECK(bytes != nullptr);
    std::memset(bytes, 0xA5, n);
    size = n;
    family_of_bytes = -1;
    written_at = nullptr;
  }
  int owner() const { return written_at == bytes ? family_of_bytes : -1; }
  bdd_detector* handle(std::size_t offset = 0) const { return reinterpret_cast<bdd_detector*>(bytes + offset); }
  std::vector<std::uint8_t> contents() const { return {bytes, bytes + size}; }
};

// Every function of `f` refuses handle h, writing nothing of the slot.
void refused_by(const family& f, const slot& s, bdd_detector* h) {
  const std::vector<std::uint8_t> before = s.contents();
  const double q[16] = {};
  FUZZ_CHECK(f.configure(h, q, 0.5, 0.1, 0, nullptr) == BDD_NOT_INITIALISED);
  FUZZ_CHECK(f.update(h, 0, 0, 0, 0) == BDD_NOT_INITIALISED);
  FUZZ_CHECK(f.breached(h));
  FUZZ_CHECK(f.samples(h) == 0);
  FUZZ_CHECK(f.snapshot_size(h) == 0);
  std::uint8_t b[64] = {};
  FUZZ_CHECK(f.save(h, b, sizeof b) == BDD_SNAPSHOT_NOT_CONFIGURED);
  FUZZ_CHECK(f.restore(h, b, sizeof b) == BDD_SNAPSHOT_NOT_CONFIGURED);
  FUZZ_CHECK(s.contents() == before);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::input in(data, size);
  slot slots[3];
  for (slot& s : slots) s.make(BDD_HANDLE_BYTES);
  for (int steps = 0; steps < 64 && !in.empty(); ++steps) {
    slot& s = slots[in.byte() % 3];
    const int fam = in.byte() % family_count;
    const family& f = families[fam];
    switch (in.byte() % 7) {
      case 0: {  // a new buffer of exactly this family's need for a shape, and its init
        const std::size_t states = 1 + in.byte() % 5, actions = 1 + in.byte() % 4;
        const std::size_t need = f.storage_bytes(states, actions);
        FUZZ_CHECK(need >= BDD_HANDLE_BYTES);
        s.make(need);
        const bdd_status st = f.init(s.handle(), states, actions, need);
        FUZZ_CHECK(st == BDD_OK);
        s.family_of_bytes = fam;
        s.written_at = s.bytes;
        break;
      }
      case 1: {  // configure from small integers (any family: the wrong one must refuse)
        double q[20];
        for (double& v : q) v = static_cast<double>(static_cast<std::int8_t>(in.byte())) / 8.0;
        const bdd_sequential_options o = {0.05, 0.25 + in.byte() % 4, 64.0};
        const bdd_status st = f.configure(s.handle(), q, (in.byte() % 10) / 10.0, 0.1 * (1 + in.byte() % 4),
                                          in.byte() % 50 + (fam % 3 == 2 ? 1 : 0), &o);
        FUZZ_CHECK(is_status(st));
        if (s.owner() != fam) FUZZ_CHECK(st == BDD_NOT_INITIALISED);
        break;
      }
      case 2: {  // updates with any indices and reward bits
        for (int k = 0, n = 1 + in.byte() % 16; k < n; ++k) {
          const std::size_t x = in.byte() % 7, u = in.byte() % 5, next = in.byte() % 7;
          const std::uint64_t bits = (in.byte() % 4 == 0) ? in.bits(8) : in.bits(1) << (is_q16(fam) ? 16 : 0);
          const bdd_status st = f.update(s.handle(), x, u, bits, next);
          FUZZ_CHECK(is_status(st));
          if (s.owner() != fam) FUZZ_CHECK(st == BDD_NOT_INITIALISED);
        }
        break;
      }
      case 3: {  // another slot's bytes copied here: a copy is no detector, for any family
        const slot& from = slots[in.byte() % 3];
        if (&from == &s || from.size != s.size) break;
        std::memcpy(s.bytes, from.bytes, s.size);
        s.family_of_bytes = from.family_of_bytes;
        s.written_at = from.written_at;
        for (int g = 0; g < family_count; ++g) {
          if (s.owner() != g) refused_by(families[g], s, s.handle());
        }
        break;
      }
      case 4: {  // a handle offset into the slot: refused before any of it is read
        const std::size_t offset = 1 + in.byte() % 7;
        if (s.size < offset + BDD_HANDLE_BYTES) break;
        refused_by(f, s, s.handle(offset));
        break;
      }
      case 5:  // the slot through one family: its own, or refused with nothing written
        if (s.owner() != fam) refused_by(f, s, s.handle());
        break;
      default: {  // save here, restore into another slot (of any family): a refusal changes nothing
        slot& to = slots[in.byte() % 3];
        std::vector<std::uint8_t> snap(f.snapshot_size(s.handle()) + in.byte() % 3);
        if (snap.empty()) break;
        const bdd_snapshot_status saved = f.save(s.handle(), snap.data(), snap.size());
        if (saved != BDD_SNAPSHOT_OK) break;
        const std::vector<std::uint8_t> before = to.contents();
        if (f.restore(to.handle(), snap.data(), snap.size()) != BDD_SNAPSHOT_OK) FUZZ_CHECK(to.contents() == before);
        break;
      }
    }
  }
  return 0;
}
