// SPDX-License-Identifier: MIT
// bdd/c_api.hpp -- the C++ side of the C interface (bdd.h): BDD_C_DEFINE instantiates one detector
// type behind the C functions that BDD_C_DECLARE declared. Use it in one C++ file per type.
//
//   BDD_C_DEFINE(NAME, States, Actions, Value, ThresholdTemplate)
//     Value:             bdd::q16_16 (C reward type int32_t, the raw Q16.16 value), float or double
//     ThresholdTemplate: bdd::paper_threshold or bdd::sequential_threshold
//
// The C storage is a union of bytes (bdd.h); the detector lives in it. An all-zero union is an
// unconfigured detector (the C++ detector's unconfigured state is all zero bytes, tested), so a
// static or zero-initialised NAME needs no constructor call; configure() constructs it afresh.
#ifndef BDD_C_API_HPP
#define BDD_C_API_HPP

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "bdd/bdd.h"
#include "bdd/detector.hpp"
#include "bdd/snapshot.hpp"

// (Placement new: bdd::detail::placement_tag, extents.hpp.)

namespace bdd::detail {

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

// Whether the C raw tables (int32_t) are Value's raw values.
template <typename Value>
struct takes_int32_raw : std::false_type {};
template <int F>
struct takes_int32_raw<fixed<F, std::int32_t>> : std::true_type {};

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

template <typename Detector>
bdd_verdict c_verdict(const Detector& d) noexcept {
  const auto v = d.check();
  bdd_verdict out{};
  out.breach = v.breach;
  out.max_abs_mean = c_double(v.max_abs_mean);
  out.x = v.x;
  out.u = v.u;
  out.sign = v.sign;
  out.cells_kept = v.cells_kept;
  out.samples = v.samples;
  out.bound = c_double(v.bound);
  out.threshold = c_double(v.threshold);
  return out;
}

template <typename Detector>
bdd_alarm c_alarm(const Detector& d) noexcept {
  const auto& a = d.alarm();
  bdd_alarm out{};
  out.raised = a.raised;
  out.sample = a.sample;
  out.x = a.x;
  out.u = a.u;
  out.sign = a.sign;
  out.statistic = c_double(a.statistic);
  out.threshold = c_double(a.threshold);
  return out;
}

template <typename Detector, typename Storage>
Detector& c_object(Storage* s) noexcept {
  static_assert(sizeof(Detector) <= sizeof(Storage), "BDD_C_BYTES is too small for this detector");
  static_assert(alignof(Detector) <= alignof(Storage), "the C storage is not aligned for this detector");
  static_assert(std::is_trivially_copyable_v<Detector>, "the C storage holds a plain object");
  return *reinterpret_cast<Detector*>(s->bytes);
}
template <typename Detector, typename Storage>
const Detector& c_object(const Storage* s) noexcept {
  return *reinterpret_cast<const Detector*>(s->bytes);
}

// Configures in place: the detector validates everything before it writes, so a refusal changes
// nothing (and no second object, which could be large, is built on the stack).
template <typename Detector, typename Storage>
bdd_status c_configure(Storage* s, const double* q, double gamma, double epsilon_bar, std::uint64_t min_samples,
                       const bdd_sequential_options* o) noexcept {
  // the C array is row-major States x Actions: the C++ table type views the same doubles
  using table = const double[Detector::states][Detector::actions];
  return static_cast<bdd_status>(
      c_object<Detector>(s).configure_from_double(*reinterpret_cast<table*>(q), gamma, epsilon_bar, min_samples,
                                                  c_options<typename Detector::threshold_options>(o)));
}

template <typename Detector, typename Storage>
bdd_status c_configure_raw(Storage* s, const std::int32_t* q_raw, const std::int32_t* discounted_raw,
                           std::int32_t bound_raw, std::uint64_t min_samples,
                           const bdd_sequential_options* o) noexcept {
  if constexpr (takes_int32_raw<typename Detector::value_type>::value) {
    using table = const std::int32_t[Detector::states][Detector::actions];
    using values = const std::int32_t[Detector::states];
    return static_cast<bdd_status>(c_object<Detector>(s).configure_from_raw(
        *reinterpret_cast<table*>(q_raw), *reinterpret_cast<values*>(discounted_raw), bound_raw, min_samples,
        c_options<typename Detector::threshold_options>(o)));
  } else {
    (void)s, (void)q_raw, (void)discounted_raw, (void)bound_raw, (void)min_samples, (void)o;
    return BDD_NOT_CONFIGURED;
  }
}

// A reason from C is any int: one that names no bdd::status counts nothing (cast straight to the
// uint8_t-based bdd::status, 257 would wrap to bad_state).
template <typename Detector>
std::uint32_t c_rejections(const Detector& d, bdd_status reason) noexcept {
  const int r = static_cast<int>(reason);
  return r >= 0 && r < static_cast<int>(status_count) ? d.rejections(static_cast<status>(r)) : 0;
}

template <typename Detector, typename Storage>
void c_init(Storage* s) noexcept {
  new (placement_tag{}, s->bytes) Detector();
}

}  // namespace bdd::detail

// The statuses of bdd.h are bdd::status's, value for value.
static_assert(static_cast<int>(BDD_BAD_MIN_SAMPLES) == static_cast<int>(bdd::status::bad_min_samples) &&
                  static_cast<int>(BDD_NOT_CONFIGURED) == static_cast<int>(bdd::status::not_configured) &&
                  static_cast<int>(BDD_BAD_THRESHOLD_OPTIONS) == static_cast<int>(bdd::status::bad_threshold_options) &&
                  BDD_BAD_MIN_SAMPLES + 1 == bdd::status_count,
              "bdd.h's bdd_status must match bdd::status");
static_assert(static_cast<int>(BDD_SNAPSHOT_BAD_CONTENTS) == static_cast<int>(bdd::snapshot_status::bad_contents) &&
                  static_cast<int>(BDD_SNAPSHOT_OTHER_CONFIGURATION) ==
                      static_cast<int>(bdd::snapshot_status::other_configuration) &&
                  static_cast<int>(BDD_SNAPSHOT_BUFFER_TOO_SMALL) ==
                      static_cast<int>(bdd::snapshot_status::buffer_too_small),
              "bdd.h's bdd_snapshot_status must match bdd::snapshot_status");

#define BDD_C_DEFINE(NAME, States, Actions, Value, ThresholdTemplate)                                                 \
  namespace {                                                                                                         \
  using NAME##_detector = ::bdd::detector<States, Actions, Value, ThresholdTemplate<Value>>;                          \
  using NAME##_reward = ::bdd::detail::c_reward<Value>;                                                               \
  }                                                                                                                   \
  extern "C" void NAME##_init(NAME* d) { ::bdd::detail::c_init<NAME##_detector>(d); }                                 \
  extern "C" bdd_status NAME##_configure(NAME* d, const double* q_hat, double gamma, double epsilon_bar,              \
                                         uint64_t min_samples, const bdd_sequential_options* options) {               \
    return ::bdd::detail::c_configure<NAME##_detector>(d, q_hat, gamma, epsilon_bar, min_samples, options);           \
  }                                                                                                                   \
  extern "C" bdd_status NAME##_configure_raw(NAME* d, const int32_t* q_hat_raw, const int32_t* discounted_raw,        \
                                             int32_t bound_raw, uint64_t min_samples,                                 \
                                             const bdd_sequential_options* options) {                                 \
    return ::bdd::detail::c_configure_raw<NAME##_detector>(d, q_hat_raw, discounted_raw, bound_raw, min_samples,      \
                                                           options);                                                  \
  }                                                                                                                   \
  extern "C" bdd_status NAME##_update(NAME* d, size_t x, size_t u, NAME##_reward::type r, size_t x_next) {            \
    return static_cast<bdd_status>(                                                                                   \
        ::bdd::detail::c_object<NAME##_detector>(d).update(x, u, NAME##_reward::to_value(r), x_next));                \
  }                                                                                                                   \
  extern "C" bool NAME##_breached(const NAME* d) { return ::bdd::detail::c_object<NAME##_detector>(d).breached(); }   \
  extern "C" bdd_alarm NAME##_alarm(const NAME* d) {                                                                  \
    return ::bdd::detail::c_alarm(::bdd::detail::c_object<NAME##_detector>(d));                                       \
  }                                                                                                                   \
  extern "C" bdd_verdict NAME##_check(const NAME* d) {                                                                \
    return ::bdd::detail::c_verdict(::bdd::detail::c_object<NAME##_detector>(d));                                     \
  }                                                                                                                   \
  extern "C" void NAME##_reset(NAME* d) { ::bdd::detail::c_object<NAME##_detector>(d).reset(); }                      \
  extern "C" uint64_t NAME##_samples(const NAME* d) { return ::bdd::detail::c_object<NAME##_detector>(d).samples(); } \
  extern "C" uint32_t NAME##_rejections(const NAME* d, bdd_status reason) {                                           \
    return ::bdd::detail::c_rejections(::bdd::detail::c_object<NAME##_detector>(d), reason);                          \
  }                                                                                                                   \
  extern "C" size_t NAME##_snapshot_size(void) { return ::bdd::snapshot_size<NAME##_detector>; }                      \
  extern "C" bdd_snapshot_status NAME##_save(const NAME* d, uint8_t* buffer, size_t capacity) {                       \
    return static_cast<bdd_snapshot_status>(                                                                          \
        ::bdd::save_snapshot(::bdd::detail::c_object<NAME##_detector>(d), buffer, capacity));                         \
  }                                                                                                                   \
  extern "C" bdd_snapshot_status NAME##_restore(NAME* d, const uint8_t* data, size_t size) {                          \
    return static_cast<bdd_snapshot_status>(                                                                          \
        ::bdd::restore_snapshot(::bdd::detail::c_object<NAME##_detector>(d), data, size));                            \
  }                                                                                                                   \
  static_assert(::bdd::snapshot_size<NAME##_detector> <= BDD_C_SNAPSHOT_BYTES(States, Actions),                       \
                "BDD_C_SNAPSHOT_BYTES is too small for this detector");                                               \
  static_assert(sizeof(NAME##_detector) <= sizeof(NAME), "BDD_C_BYTES is too small for this detector")

#endif  // BDD_C_API_HPP
