// SPDX-License-Identifier: MIT
// bdd/c_api.hpp -- the C++ side of the C interface (bdd.h): every function of the nine families
// (q16, f32, f64 x paper, sequential, epoch), on the library's run-time-shaped detectors. Compile
// exactly one C++ file that includes it (examples/c/bdd_c.cpp); with -ffunction-sections and
// --gc-sections a firmware image keeps only the functions it calls.
//
// A detector's buffer (bdd.h): a 16-byte header (a tag that names the family and the buffer's own
// address, so that a buffer never initialised, another family's or a copy is refused), the C++
// object (bdd::dynamic_detector or bdd::dynamic_epoch_detector, constructed there by init), then its
// tables. There is no per-shape declaration to get wrong: the shape is init's argument, and the
// buffer's size is checked against the shape's exact need.
#ifndef BDD_C_API_HPP
#define BDD_C_API_HPP

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "bdd/bdd.h"
#include "bdd/config.hpp"
#include "bdd/detector.hpp"
#include "bdd/epoch_detector.hpp"
#include "bdd/extents.hpp"
#include "bdd/fixed.hpp"
#include "bdd/snapshot.hpp"

BDD_NAMESPACE_BEGIN
namespace detail {

// The C reward of a Value: the raw integer for fixed point, the number itself for floating types.
template <typename Value>
struct c_reward {
  using type = Value;
  static constexpr Value to_value(Value r) noexcept { return r; }
};
template <int F, typename Storage>
struct c_reward<fixed<F, Storage>> {
  using type = Storage;
  static constexpr fixed<F, Storage> to_value(Storage r) noexcept { return fixed<F, Storage>::from_raw(r); }
};

template <typename Options>
Options c_options(const bdd_sequential_options* o) noexcept {
  Options options{};
  if constexpr (std::is_same_v<Options, sequential_options>) {
    if (o != nullptr) options = sequential_options{o->alpha, o->sigma, o->rho_samples};
  }
  (void)o;
  return options;
}

template <typename Value>
double c_double(Value v) noexcept {
  return numeric_traits<Value>::to_double(v);
}
template <typename Value>
std::int32_t c_raw(Value v) noexcept {
  return v.raw();
}

template <typename Detector>
struct c_epoch : std::false_type {};
template <std::size_t S, std::size_t A, typename V>
struct c_epoch<epoch_detector<S, A, V>> : std::true_type {};
template <typename Detector>
constexpr bool c_is_epoch = c_epoch<Detector>::value;

// One family: its detector type, its number (in the tag) and the bound bdd.h gives its object.
template <typename Detector, std::uint32_t Family, std::size_t ObjectBound>
struct c_family {
  using value_type = typename Detector::value_type;
  static constexpr std::uint32_t tag_seed = 0xBDDC0DE0u ^ (Family << 24);
  static constexpr std::size_t object_at = BDD_HANDLE_BYTES;  // after the header
  static constexpr std::size_t tables_at = object_at + (sizeof(Detector) + 7) / 8 * 8;
  static_assert(sizeof(Detector) <= ObjectBound, "bdd.h's BDD_OBJECT_BYTES_ is too small for this target");
  static_assert(alignof(Detector) <= 8 && storage_alignment <= 8, "the buffer is aligned to 8");

  // The header a buffer at this address holds: the family with the address's low half, the family,
  // the address's high half (0 on a 32-bit target), 0. The whole address is compared, so that a copy
  // elsewhere is refused wherever it lies (a tag of folded halves admits copies whose halves XOR alike).
  static std::uint64_t address_of(const void* d) noexcept {
    return static_cast<std::uint64_t>(reinterpret_cast<std::uintptr_t>(d));
  }
  static std::uint32_t tag_for(const void* d) noexcept { return tag_seed ^ static_cast<std::uint32_t>(address_of(d)); }
  static std::uint32_t high_half(const void* d) noexcept { return static_cast<std::uint32_t>(address_of(d) >> 32); }
  // Whether d is a buffer init accepted for this family. Its alignment is checked before anything is
  // read (a misaligned load faults on ARMv6-M); then the header's first 12 bytes are read, so a
  // handle must point to at least BDD_HANDLE_BYTES (bdd.h) readable bytes, which nothing can check.
  static bool ours(const bdd_detector* d) noexcept {
    if (d == nullptr || reinterpret_cast<std::uintptr_t>(d) % 8 != 0) return false;
    const auto* h = reinterpret_cast<const std::uint32_t*>(d);
    return h[0] == tag_for(d) && h[1] == Family && h[2] == high_half(d);
  }
  static Detector* object(bdd_detector* d) noexcept {
    if (!ours(d)) return nullptr;
    return reinterpret_cast<Detector*>(reinterpret_cast<unsigned char*>(d) + object_at);
  }
  static const Detector* object(const bdd_detector* d) noexcept {
    if (!ours(d)) return nullptr;
    return reinterpret_cast<const Detector*>(reinterpret_cast<const unsigned char*>(d) + object_at);
  }

  static std::size_t storage_bytes(std::size_t states, std::size_t actions,
                                   table_storage tables = table_storage::in_buffer) noexcept {
    const std::size_t cells = Detector::storage_bytes(states, actions, tables);
    return cells == 0 ? 0 : tables_at + cells;
  }
  // Every check before anything is written: a refusal changes nothing.
  static bdd_status init(bdd_detector* d, std::size_t bytes, std::size_t states, std::size_t actions,
                         table_storage tables = table_storage::in_buffer) noexcept {
    const std::size_t need = storage_bytes(states, actions, tables);
    if (need == 0) return BDD_BAD_SHAPE;
    if (d == nullptr) return BDD_NO_STORAGE;
    if (reinterpret_cast<std::uintptr_t>(d) % 8 != 0) return BDD_MISALIGNED_STORAGE;
    if (bytes < need) return BDD_STORAGE_TOO_SMALL;
    auto* base = reinterpret_cast<unsigned char*>(d);
    auto* o = new (placement_tag{}, base + object_at) Detector();
    if (o->init(states, actions, base + tables_at, bytes - tables_at, tables) != storage_status::ok)
      return BDD_BAD_SHAPE;
    const std::uint32_t words[4] = {tag_for(d), Family, high_half(d), 0};
    for (std::size_t k = 0; k < 4; ++k) new (placement_tag{}, base + 4 * k) std::uint32_t{words[k]};
    return BDD_OK;
  }

  static bdd_status configure(bdd_detector* d, const double* q, double gamma, double epsilon_bar, std::uint64_t samples,
                              const bdd_sequential_options* o) noexcept {
    Detector* m = object(d);
    if (m == nullptr) return BDD_NOT_INITIALISED;
    if constexpr (c_is_epoch<Detector>) {
      return static_cast<bdd_status>(
          m->configure_from_double(q, gamma, epsilon_bar, samples, c_options<sequential_options>(o)));
    } else {
      return static_cast<bdd_status>(
          m->configure_from_double(q, gamma, epsilon_bar, samples, c_options<typename Detector::threshold_options>(o)));
    }
  }
  static bdd_status configure_raw(bdd_detector* d, const std::int32_t* q, const std::int32_t* discounted,
                                  std::int32_t bound, std::uint64_t samples, const bdd_sequential_options* o) noexcept {
    Detector* m = object(d);
    if (m == nullptr) return BDD_NOT_INITIALISED;
    if constexpr (c_is_epoch<Detector>) {
      return static_cast<bdd_status>(
          m->configure_from_raw(q, discounted, bound, samples, c_options<sequential_options>(o)));
    } else {
      return static_cast<bdd_status>(
          m->configure_from_raw(q, discounted, bound, samples, c_options<typename Detector::threshold_options>(o)));
    }
  }
  static bdd_status update(bdd_detector* d, std::size_t x, std::size_t u, typename c_reward<value_type>::type r,
                           std::size_t x_next) noexcept {
    Detector* m = object(d);
    if (BDD_UNLIKELY(m == nullptr)) return BDD_NOT_INITIALISED;
    return static_cast<bdd_status>(m->update(x, u, c_reward<value_type>::to_value(r), x_next));
  }
  // Fail closed: a buffer that is not a detector of this family, and a detector not configured, read
  // as breached.
  static bool breached(const bdd_detector* d) noexcept {
    const Detector* m = object(d);
    return m == nullptr || m->breached();
  }
  template <typename Out, typename Convert>
  static bdd_status alarm(const bdd_detector* d, Out* out, Convert convert) noexcept {
    const Detector* m = object(d);
    if (m == nullptr) return BDD_NOT_INITIALISED;
    if (!m->configured()) return BDD_NOT_CONFIGURED;  // no record to report (breached() reads true)
    if (out == nullptr) return BDD_NO_STORAGE;
    const auto& a = m->alarm();
    Out r{};
    r.raised = a.raised;
    r.sample = a.sample;
    if constexpr (c_is_epoch<Detector>) {
      r.window = a.window;
      r.bank = a.bank;
    }
    r.x = a.x;
    r.u = a.u;
    r.sign = a.sign;
    r.statistic = convert(a.statistic);
    r.threshold = convert(a.threshold);
    *out = r;
    return BDD_OK;
  }
  template <typename Out, typename Convert>
  static bdd_status check(const bdd_detector* d, Out* out, Convert convert) noexcept {
    const Detector* m = object(d);
    if (m == nullptr) return BDD_NOT_INITIALISED;
    if (!m->configured()) return BDD_NOT_CONFIGURED;  // no verdict to report (breached() reads true)
    if (out == nullptr) return BDD_NO_STORAGE;
    const auto v = m->check();
    Out r{};
    r.breach = v.breach;
    r.statistic = convert(v.statistic);
    r.x = v.x;
    r.u = v.u;
    r.sign = v.sign;
    r.cells_kept = v.cells_kept;
    r.samples = v.samples;
    r.bound = convert(v.bound);
    r.threshold = convert(v.threshold);
    *out = r;
    return BDD_OK;
  }
  static bdd_status reset(bdd_detector* d) noexcept {
    Detector* m = object(d);
    if (m == nullptr) return BDD_NOT_INITIALISED;
    m->reset();
    return BDD_OK;
  }
  static std::uint64_t samples(const bdd_detector* d) noexcept {
    const Detector* m = object(d);
    return m == nullptr ? 0 : m->samples();
  }
  // A reason from C is any int: one that names no bdd::status counts nothing (cast straight to the
  // uint8_t-based bdd::status, 257 would wrap to bad_state).
  static std::uint32_t rejections(const bdd_detector* d, int reason) noexcept {
    const Detector* m = object(d);
    if (m == nullptr || reason < 0 || reason >= static_cast<int>(status_count)) return 0;
    return m->rejections(static_cast<status>(reason));
  }
  static std::size_t snapshot_size(const bdd_detector* d) noexcept {
    const Detector* m = object(d);
    return m == nullptr ? 0 : snapshot_bytes(*m);
  }
  static bdd_snapshot_status save(const bdd_detector* d, std::uint8_t* buffer, std::size_t capacity) noexcept {
    const Detector* m = object(d);
    if (m == nullptr) return BDD_SNAPSHOT_NOT_CONFIGURED;
    return static_cast<bdd_snapshot_status>(save_snapshot(*m, buffer, capacity));
  }
  static bdd_snapshot_status restore(bdd_detector* d, const std::uint8_t* data, std::size_t size) noexcept {
    Detector* m = object(d);
    if (m == nullptr) return BDD_SNAPSHOT_NOT_CONFIGURED;
    return static_cast<bdd_snapshot_status>(restore_snapshot(*m, data, size));
  }
};

template <typename Value>
using c_paper = dynamic_detector<Value, paper_threshold<Value>>;
template <typename Value>
using c_sequential = dynamic_detector<Value, sequential_threshold<Value>>;

}  // namespace detail
BDD_NAMESPACE_END

// The statuses of bdd.h are bdd::status's, value for value.
static_assert(static_cast<int>(BDD_BAD_MIN_SAMPLES) == static_cast<int>(bdd::status::bad_min_samples) &&
                  static_cast<int>(BDD_NOT_CONFIGURED) == static_cast<int>(bdd::status::not_configured) &&
                  static_cast<int>(BDD_BAD_THRESHOLD_OPTIONS) == static_cast<int>(bdd::status::bad_threshold_options) &&
                  static_cast<int>(BDD_BAD_EPOCH_LENGTH) == static_cast<int>(bdd::status::bad_epoch_length) &&
                  BDD_BAD_EPOCH_LENGTH + 1 == bdd::status_count && BDD_BAD_SHAPE > bdd::status_count,
              "bdd.h's bdd_status must match bdd::status");
static_assert(static_cast<int>(BDD_SNAPSHOT_BAD_CONTENTS) == static_cast<int>(bdd::snapshot_status::bad_contents) &&
                  static_cast<int>(BDD_SNAPSHOT_OTHER_CONFIGURATION) ==
                      static_cast<int>(bdd::snapshot_status::other_configuration) &&
                  static_cast<int>(BDD_SNAPSHOT_BUFFER_TOO_SMALL) ==
                      static_cast<int>(bdd::snapshot_status::buffer_too_small),
              "bdd.h's bdd_snapshot_status must match bdd::snapshot_status");

// One family's functions (declared in bdd.h by BDD_C_FAMILY_).
#define BDD_C_DEFINE_FAMILY_(F, Impl)                                                                                 \
  extern "C" size_t F##_storage_bytes(size_t states, size_t actions) { return Impl::storage_bytes(states, actions); } \
  extern "C" bdd_status F##_init(bdd_detector* d, size_t bytes, size_t states, size_t actions) {                      \
    return Impl::init(d, bytes, states, actions);                                                                     \
  }                                                                                                                   \
  extern "C" bdd_status F##_configure(bdd_detector* d, const double* q_hat, double gamma, double epsilon_bar,         \
                                      uint64_t samples, const bdd_sequential_options* options) {                      \
    return Impl::configure(d, q_hat, gamma, epsilon_bar, samples, options);                                           \
  }                                                                                                                   \
  extern "C" bdd_status F##_update(bdd_detector* d, size_t x, size_t u,                                               \
                                   ::bdd::detail::c_reward<Impl::value_type>::type r, size_t x_next) {                \
    return Impl::update(d, x, u, r, x_next);                                                                          \
  }                                                                                                                   \
  extern "C" bool F##_breached(const bdd_detector* d) { return Impl::breached(d); }                                   \
  extern "C" bdd_status F##_alarm(const bdd_detector* d, bdd_alarm* out) {                                            \
    return Impl::alarm(d, out, [](Impl::value_type v) { return ::bdd::detail::c_double(v); });                        \
  }                                                                                                                   \
  extern "C" bdd_status F##_check(const bdd_detector* d, bdd_verdict* out) {                                          \
    return Impl::check(d, out, [](Impl::value_type v) { return ::bdd::detail::c_double(v); });                        \
  }                                                                                                                   \
  extern "C" uint64_t F##_samples(const bdd_detector* d) { return Impl::samples(d); }                                 \
  extern "C" uint32_t F##_rejections(const bdd_detector* d, int reason) { return Impl::rejections(d, reason); }       \
  extern "C" size_t F##_snapshot_size(const bdd_detector* d) { return Impl::snapshot_size(d); }                       \
  extern "C" bdd_snapshot_status F##_save(const bdd_detector* d, uint8_t* buffer, size_t capacity) {                  \
    return Impl::save(d, buffer, capacity);                                                                           \
  }                                                                                                                   \
  extern "C" bdd_snapshot_status F##_restore(bdd_detector* d, const uint8_t* data, size_t size) {                     \
    return Impl::restore(d, data, size);                                                                              \
  }
#define BDD_C_DEFINE_RESET_(F, Impl) \
  extern "C" bdd_status F##_reset(bdd_detector* d) { return Impl::reset(d); }
#define BDD_C_DEFINE_RAW_(F, Impl)                                                                                  \
  extern "C" size_t F##_storage_bytes_borrowed(size_t states, size_t actions) {                                     \
    return Impl::storage_bytes(states, actions, ::bdd::table_storage::borrowed);                                    \
  }                                                                                                                 \
  extern "C" bdd_status F##_init_borrowed(bdd_detector* d, size_t bytes, size_t states, size_t actions) {           \
    return Impl::init(d, bytes, states, actions, ::bdd::table_storage::borrowed);                                   \
  }                                                                                                                 \
  extern "C" bdd_status F##_configure_raw(bdd_detector* d, const int32_t* q_hat_raw, const int32_t* discounted_raw, \
                                          int32_t bound_raw, uint64_t samples,                                      \
                                          const bdd_sequential_options* options) {                                  \
    return Impl::configure_raw(d, q_hat_raw, discounted_raw, bound_raw, samples, options);                          \
  }                                                                                                                 \
  extern "C" bdd_status F##_alarm_raw(const bdd_detector* d, bdd_alarm_q16* out) {                                  \
    return Impl::alarm(d, out, [](Impl::value_type v) { return ::bdd::detail::c_raw(v); });                         \
  }                                                                                                                 \
  extern "C" bdd_status F##_check_raw(const bdd_detector* d, bdd_verdict_q16* out) {                                \
    return Impl::check(d, out, [](Impl::value_type v) { return ::bdd::detail::c_raw(v); });                         \
  }

BDD_NAMESPACE_BEGIN
namespace detail {
using c_q16_paper = c_family<c_paper<q16_16>, 1, BDD_OBJECT_BYTES_(BDD_Q16_16, BDD_PAPER)>;
using c_q16_sequential = c_family<c_sequential<q16_16>, 2, BDD_OBJECT_BYTES_(BDD_Q16_16, BDD_SEQUENTIAL)>;
using c_q16_epoch = c_family<dynamic_epoch_detector<q16_16>, 3, BDD_OBJECT_BYTES_(BDD_Q16_16, BDD_EPOCH)>;
using c_f32_paper = c_family<c_paper<float>, 4, BDD_OBJECT_BYTES_(BDD_F32, BDD_PAPER)>;
using c_f32_sequential = c_family<c_sequential<float>, 5, BDD_OBJECT_BYTES_(BDD_F32, BDD_SEQUENTIAL)>;
using c_f32_epoch = c_family<dynamic_epoch_detector<float>, 6, BDD_OBJECT_BYTES_(BDD_F32, BDD_EPOCH)>;
using c_f64_paper = c_family<c_paper<double>, 7, BDD_OBJECT_BYTES_(BDD_F64, BDD_PAPER)>;
using c_f64_sequential = c_family<c_sequential<double>, 8, BDD_OBJECT_BYTES_(BDD_F64, BDD_SEQUENTIAL)>;
using c_f64_epoch = c_family<dynamic_epoch_detector<double>, 9, BDD_OBJECT_BYTES_(BDD_F64, BDD_EPOCH)>;
}  // namespace detail
BDD_NAMESPACE_END

BDD_C_DEFINE_FAMILY_(bdd_q16_paper, ::bdd::detail::c_q16_paper)
BDD_C_DEFINE_FAMILY_(bdd_q16_sequential, ::bdd::detail::c_q16_sequential)
BDD_C_DEFINE_FAMILY_(bdd_q16_epoch, ::bdd::detail::c_q16_epoch)
BDD_C_DEFINE_FAMILY_(bdd_f32_paper, ::bdd::detail::c_f32_paper)
BDD_C_DEFINE_FAMILY_(bdd_f32_sequential, ::bdd::detail::c_f32_sequential)
BDD_C_DEFINE_FAMILY_(bdd_f32_epoch, ::bdd::detail::c_f32_epoch)
BDD_C_DEFINE_FAMILY_(bdd_f64_paper, ::bdd::detail::c_f64_paper)
BDD_C_DEFINE_FAMILY_(bdd_f64_sequential, ::bdd::detail::c_f64_sequential)
BDD_C_DEFINE_FAMILY_(bdd_f64_epoch, ::bdd::detail::c_f64_epoch)
BDD_C_DEFINE_RAW_(bdd_q16_paper, ::bdd::detail::c_q16_paper)
BDD_C_DEFINE_RAW_(bdd_q16_sequential, ::bdd::detail::c_q16_sequential)
BDD_C_DEFINE_RAW_(bdd_q16_epoch, ::bdd::detail::c_q16_epoch)
BDD_C_DEFINE_RESET_(bdd_q16_paper, ::bdd::detail::c_q16_paper)
BDD_C_DEFINE_RESET_(bdd_q16_sequential, ::bdd::detail::c_q16_sequential)
BDD_C_DEFINE_RESET_(bdd_f32_paper, ::bdd::detail::c_f32_paper)
BDD_C_DEFINE_RESET_(bdd_f32_sequential, ::bdd::detail::c_f32_sequential)
BDD_C_DEFINE_RESET_(bdd_f64_paper, ::bdd::detail::c_f64_paper)
BDD_C_DEFINE_RESET_(bdd_f64_sequential, ::bdd::detail::c_f64_sequential)
BDD_C_DEFINE_RESET_(bdd_q16_epoch, ::bdd::detail::c_q16_epoch)
BDD_C_DEFINE_RESET_(bdd_f32_epoch, ::bdd::detail::c_f32_epoch)
BDD_C_DEFINE_RESET_(bdd_f64_epoch, ::bdd::detail::c_f64_epoch)

#endif  // BDD_C_API_HPP
