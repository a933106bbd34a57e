// SPDX-License-Identifier: MIT
// bdd/c_api.hpp -- the C++ side of the C interface (bdd.h): every function of the nine tabular families
// (q16, f32, f64 x paper, sequential, epoch), on the library's run-time-shaped detectors. Compile
// exactly one C++ file that includes it (examples/c/bdd_c.cpp); with -ffunction-sections and
// --gc-sections a firmware image keeps only the functions it calls. The deviation families are
// bdd/c_deviation_api.hpp's, in a translation unit of their own (examples/c/bdd_c_deviation.cpp), so
// that a firmware of tabular families is compiled exactly as without them (the two share update()
// instantiations, and GCC inlines one with a single caller differently).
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
#include "bdd/detail/c_handle.hpp"
#include "bdd/detector.hpp"
#include "bdd/epoch_detector.hpp"
#include "bdd/extents.hpp"
#include "bdd/fixed.hpp"
#include "bdd/snapshot.hpp"

BDD_NAMESPACE_BEGIN
namespace detail {

// One tabular family (bdd_<arith>_<mode>).
template <typename Detector, std::uint32_t Family, std::size_t ObjectBound>
struct c_family : c_handle<Detector, Family, ObjectBound, bdd_detector> {
  using handle = c_handle<Detector, Family, ObjectBound, bdd_detector>;
  using handle::object;
  using typename handle::value_type;

  static std::size_t storage_bytes(std::size_t states, std::size_t actions,
                                   table_storage tables = table_storage::in_buffer) noexcept {
    const std::size_t cells = Detector::storage_bytes(states, actions, tables);
    return cells == 0 ? 0 : handle::tables_at + cells;
  }
  static bdd_status init(bdd_detector* d, std::size_t states, std::size_t actions, std::size_t bytes,
                         table_storage tables = table_storage::in_buffer) noexcept {
    return handle::init_handle(
        d, bytes, storage_bytes(states, actions, tables),
        [&](Detector& o, void* at, std::size_t left) { return o.init(states, actions, at, left, tables); });
  }

  static bdd_status configure_from_double(bdd_detector* d, const double* q, double gamma, double epsilon_bar,
                                          std::uint64_t samples, const bdd_sequential_options* o) noexcept {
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
  static bdd_status configure_from_raw(bdd_detector* d, const std::int32_t* q, const std::int32_t* discounted,
                                       std::int32_t bound, std::uint64_t samples,
                                       const bdd_sequential_options* o) noexcept {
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
};

template <typename Value>
using c_paper = dynamic_detector<Value, paper_threshold<Value>>;
template <typename Value>
using c_sequential = dynamic_detector<Value, sequential_threshold<Value>>;

}  // namespace detail
BDD_NAMESPACE_END

// One family's functions (each prototype written out in bdd.h).
#define BDD_C_DEFINE_FAMILY_(F, Impl)                                                                                 \
  extern "C" size_t F##_storage_bytes(size_t states, size_t actions) { return Impl::storage_bytes(states, actions); } \
  extern "C" bdd_status F##_init(bdd_detector* d, size_t states, size_t actions, size_t bytes) {                      \
    return Impl::init(d, states, actions, bytes);                                                                     \
  }                                                                                                                   \
  extern "C" bdd_status F##_configure_from_double(bdd_detector* d, const double* q_hat, double gamma,                 \
                                                  double epsilon_bar, uint64_t samples,                               \
                                                  const bdd_sequential_options* options) {                            \
    return Impl::configure_from_double(d, q_hat, gamma, epsilon_bar, samples, options);                               \
  }                                                                                                                   \
  extern "C" bdd_status F##_update(bdd_detector* d, size_t x, size_t u,                                               \
                                   ::bdd::detail::c_reward<Impl::value_type>::type r, size_t x_next) {                \
    return Impl::update(d, x, u, r, x_next);                                                                          \
  }                                                                                                                   \
  extern "C" bdd_status F##_configuration(const bdd_detector* d) { return Impl::configuration(d); }                   \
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
#define BDD_C_DEFINE_RAW_(F, Impl)                                                                                 \
  extern "C" size_t F##_storage_bytes_borrowed(size_t states, size_t actions) {                                    \
    return Impl::storage_bytes(states, actions, ::bdd::table_storage::borrowed);                                   \
  }                                                                                                                \
  extern "C" bdd_status F##_init_borrowed(bdd_detector* d, size_t states, size_t actions, size_t bytes) {          \
    return Impl::init(d, states, actions, bytes, ::bdd::table_storage::borrowed);                                  \
  }                                                                                                                \
  extern "C" bdd_status F##_configure_from_raw(bdd_detector* d, const int32_t* q_hat_raw,                          \
                                               const int32_t* discounted_raw, int32_t bound_raw, uint64_t samples, \
                                               const bdd_sequential_options* options) {                            \
    return Impl::configure_from_raw(d, q_hat_raw, discounted_raw, bound_raw, samples, options);                    \
  }                                                                                                                \
  extern "C" bdd_status F##_alarm_raw(const bdd_detector* d, bdd_alarm_q16* out) {                                 \
    return Impl::alarm(d, out, [](Impl::value_type v) { return ::bdd::detail::c_raw(v); });                        \
  }                                                                                                                \
  extern "C" bdd_status F##_check_raw(const bdd_detector* d, bdd_verdict_q16* out) {                               \
    return Impl::check(d, out, [](Impl::value_type v) { return ::bdd::detail::c_raw(v); });                        \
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
