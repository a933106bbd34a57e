// SPDX-License-Identifier: MIT
// bdd/c_deviation_api.hpp -- the C++ side of bdd.h's deviation families (q16, f32, f64 x paper,
// sequential, epoch) on bdd::dynamic_deviation_detector and bdd::dynamic_deviation_epoch_detector: each function bdd.h
// writes out. Compile exactly one C++ file that includes it (examples/c/bdd_c_deviation.cpp), beside the one that
// includes bdd/c_api.hpp for the tabular families: kept apart so that each is compiled as if alone (see there). The
// buffer is laid out as a tabular family's (detail/c_handle.hpp), the object a deviation detector.
#ifndef BDD_C_DEVIATION_API_HPP
#define BDD_C_DEVIATION_API_HPP

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "bdd/bdd.h"
#include "bdd/calibration.hpp"
#include "bdd/config.hpp"
#include "bdd/detail/c_handle.hpp"
#include "bdd/deviation_detector.hpp"
#include "bdd/deviation_epoch_detector.hpp"
#include "bdd/status.hpp"
#include "bdd/threshold.hpp"

BDD_NAMESPACE_BEGIN
namespace detail {

// One deviation family (bdd_dev_<arith>_<mode>): bdd::dynamic_deviation_detector.
template <typename Detector, std::uint32_t Family, std::size_t ObjectBound>
struct c_deviation_family : c_handle<Detector, Family, ObjectBound, bdd_deviation_detector> {
  using handle = c_handle<Detector, Family, ObjectBound, bdd_deviation_detector>;
  using handle::object;
  using typename handle::value_type;
  using options_type = typename Detector::threshold_options;

  static std::size_t storage_bytes(std::size_t cells) noexcept {
    const std::size_t need = Detector::storage_bytes(cells);
    return need == 0 ? 0 : handle::tables_at + need;
  }
  static bdd_status init(bdd_deviation_detector* d, std::size_t cells, std::size_t bytes) noexcept {
    return handle::init_handle(d, bytes, storage_bytes(cells),
                               [&](Detector& o, void* at, std::size_t left) { return o.init(cells, at, left); });
  }
  static bdd_status configure_from_double(bdd_deviation_detector* d, double bound, std::uint64_t min_samples,
                                          const bdd_sequential_options* o) noexcept {
    Detector* m = object(d);
    if (m == nullptr) return BDD_NOT_INITIALISED;
    return static_cast<bdd_status>(m->configure_from_double(bound, min_samples, c_options<options_type>(o)));
  }
  static bdd_status configure_with_reference_from_double(bdd_deviation_detector* d, const double* reference,
                                                         double bound, std::uint64_t min_samples,
                                                         const bdd_sequential_options* o) noexcept {
    Detector* m = object(d);
    if (m == nullptr) return BDD_NOT_INITIALISED;
    return static_cast<bdd_status>(
        m->configure_with_reference_from_double(reference, bound, min_samples, c_options<options_type>(o)));
  }
  static bdd_status configure_from_raw(bdd_deviation_detector* d, std::int32_t bound, std::uint64_t min_samples,
                                       const bdd_sequential_options* o) noexcept {
    Detector* m = object(d);
    if (m == nullptr) return BDD_NOT_INITIALISED;
    return static_cast<bdd_status>(m->configure(value_type::from_raw(bound), min_samples, c_options<options_type>(o)));
  }
  static bdd_status configure_with_reference_from_raw(bdd_deviation_detector* d, const std::int32_t* reference,
                                                      std::int32_t bound, std::uint64_t min_samples,
                                                      const bdd_sequential_options* o) noexcept {
    Detector* m = object(d);
    if (m == nullptr) return BDD_NOT_INITIALISED;
    return static_cast<bdd_status>(
        m->configure_with_reference_from_raw(reference, bound, min_samples, c_options<options_type>(o)));
  }
  static bdd_status update(bdd_deviation_detector* d, std::size_t cell,
                           typename c_reward<value_type>::type deviation) noexcept {
    Detector* m = object(d);
    if (BDD_UNLIKELY(m == nullptr)) return BDD_NOT_INITIALISED;
    return static_cast<bdd_status>(m->update(cell, c_reward<value_type>::to_value(deviation)));
  }
  template <typename Out, typename Convert>
  static bdd_status alarm(const bdd_deviation_detector* d, Out* out, Convert convert) noexcept {
    const Detector* m = object(d);
    if (m == nullptr) return BDD_NOT_INITIALISED;
    if (!m->configured()) return BDD_NOT_CONFIGURED;  // no record to report (breached() reads true)
    if (out == nullptr) return BDD_NO_STORAGE;
    const auto a = m->alarm();
    Out r{};
    r.raised = a.raised;
    r.sample = a.sample;
    r.cell = a.cell;
    r.sign = a.sign;
    r.statistic = convert(a.statistic);
    r.threshold = convert(a.threshold);
    r.reference = convert(a.reference);
    if constexpr (std::is_same_v<Detector, dynamic_deviation_epoch_detector<value_type>>) {
      r.window = a.window;
      r.bank = a.bank;
    }
    *out = r;
    return BDD_OK;
  }
  template <typename Out, typename Convert>
  static bdd_status check(const bdd_deviation_detector* d, Out* out, Convert convert) noexcept {
    const Detector* m = object(d);
    if (m == nullptr) return BDD_NOT_INITIALISED;
    if (!m->configured()) return BDD_NOT_CONFIGURED;  // no verdict to report (breached() reads true)
    if (out == nullptr) return BDD_NO_STORAGE;
    const auto v = m->check();
    Out r{};
    r.breach = v.breach;
    r.statistic = convert(v.statistic);
    r.cell = v.cell;
    r.sign = v.sign;
    r.reference = convert(v.reference);
    r.cells_kept = v.cells_kept;
    r.samples = v.samples;
    r.bound = convert(v.bound);
    r.threshold = convert(v.threshold);
    *out = r;
    return BDD_OK;
  }
  // A clean run's references and bound (bdd/calibration.hpp), each converted as it comes.
  template <typename Out, typename Convert>
  static bdd_status calibrate(const bdd_deviation_detector* d, const bdd_calibration_options* o, Out* reference,
                              Out* bound, Convert convert) noexcept {
    const Detector* m = object(d);
    if (m == nullptr) return BDD_NOT_INITIALISED;
    calibration_options options{};
    if (o != nullptr) options = calibration_options{o->alpha, o->sigma, o->min_samples};
    value_type xi{};
    const status s = detail::calibrate_into(
        *m, options, reference != nullptr && bound != nullptr,
        [&](std::size_t i, value_type mu) { reference[i] = convert(mu); }, xi);
    if (s == status::ok) *bound = convert(xi);
    return static_cast<bdd_status>(s);
  }
};

}  // namespace detail
BDD_NAMESPACE_END

// One deviation family's functions (declared in bdd.h, each written out).
#define BDD_C_DEFINE_DEVIATION_FAMILY_(F, Impl)                                                                      \
  extern "C" size_t F##_storage_bytes(size_t cells) { return Impl::storage_bytes(cells); }                           \
  extern "C" bdd_status F##_init(bdd_deviation_detector* d, size_t cells, size_t bytes) {                            \
    return Impl::init(d, cells, bytes);                                                                              \
  }                                                                                                                  \
  extern "C" bdd_status F##_configure_from_double(bdd_deviation_detector* d, double bound, uint64_t min_samples,     \
                                                  const bdd_sequential_options* options) {                           \
    return Impl::configure_from_double(d, bound, min_samples, options);                                              \
  }                                                                                                                  \
  extern "C" bdd_status F##_configure_with_reference_from_double(bdd_deviation_detector* d, const double* reference, \
                                                                 double bound, uint64_t min_samples,                 \
                                                                 const bdd_sequential_options* options) {            \
    return Impl::configure_with_reference_from_double(d, reference, bound, min_samples, options);                    \
  }                                                                                                                  \
  extern "C" bdd_status F##_update(bdd_deviation_detector* d, size_t cell,                                           \
                                   ::bdd::detail::c_reward<Impl::value_type>::type deviation) {                      \
    return Impl::update(d, cell, deviation);                                                                         \
  }                                                                                                                  \
  extern "C" bdd_status F##_configuration(const bdd_deviation_detector* d) { return Impl::configuration(d); }        \
  extern "C" bool F##_breached(const bdd_deviation_detector* d) { return Impl::breached(d); }                        \
  extern "C" bdd_status F##_alarm(const bdd_deviation_detector* d, bdd_deviation_alarm* out) {                       \
    return Impl::alarm(d, out, [](Impl::value_type v) { return ::bdd::detail::c_double(v); });                       \
  }                                                                                                                  \
  extern "C" bdd_status F##_check(const bdd_deviation_detector* d, bdd_deviation_verdict* out) {                     \
    return Impl::check(d, out, [](Impl::value_type v) { return ::bdd::detail::c_double(v); });                       \
  }                                                                                                                  \
  extern "C" bdd_status F##_reset(bdd_deviation_detector* d) { return Impl::reset(d); }                              \
  extern "C" uint64_t F##_samples(const bdd_deviation_detector* d) { return Impl::samples(d); }                      \
  extern "C" uint32_t F##_rejections(const bdd_deviation_detector* d, int reason) {                                  \
    return Impl::rejections(d, reason);                                                                              \
  }                                                                                                                  \
  extern "C" size_t F##_snapshot_size(const bdd_deviation_detector* d) { return Impl::snapshot_size(d); }            \
  extern "C" bdd_snapshot_status F##_save(const bdd_deviation_detector* d, uint8_t* buffer, size_t capacity) {       \
    return Impl::save(d, buffer, capacity);                                                                          \
  }                                                                                                                  \
  extern "C" bdd_snapshot_status F##_restore(bdd_deviation_detector* d, const uint8_t* data, size_t size) {          \
    return Impl::restore(d, data, size);                                                                             \
  }
#define BDD_C_DEFINE_DEVIATION_RAW_(F, Impl)                                                                           \
  extern "C" bdd_status F##_configure_from_raw(bdd_deviation_detector* d, int32_t bound_raw, uint64_t min_samples,     \
                                               const bdd_sequential_options* options) {                                \
    return Impl::configure_from_raw(d, bound_raw, min_samples, options);                                               \
  }                                                                                                                    \
  extern "C" bdd_status F##_configure_with_reference_from_raw(bdd_deviation_detector* d, const int32_t* reference_raw, \
                                                              int32_t bound_raw, uint64_t min_samples,                 \
                                                              const bdd_sequential_options* options) {                 \
    return Impl::configure_with_reference_from_raw(d, reference_raw, bound_raw, min_samples, options);                 \
  }                                                                                                                    \
  extern "C" bdd_status F##_alarm_raw(const bdd_deviation_detector* d, bdd_deviation_alarm_q16* out) {                 \
    return Impl::alarm(d, out, [](Impl::value_type v) { return ::bdd::detail::c_raw(v); });                            \
  }                                                                                                                    \
  extern "C" bdd_status F##_check_raw(const bdd_deviation_detector* d, bdd_deviation_verdict_q16* out) {               \
    return Impl::check(d, out, [](Impl::value_type v) { return ::bdd::detail::c_raw(v); });                            \
  }

// Calibration, for the families whose detector keeps a clean run's sums (paper and sequential).
#define BDD_C_DEFINE_DEVIATION_CALIBRATE_(F, Impl)                                                             \
  extern "C" bdd_status F##_calibrate(const bdd_deviation_detector* d, const bdd_calibration_options* options, \
                                      double* reference, double* bound) {                                      \
    return Impl::calibrate(d, options, reference, bound,                                                       \
                           [](Impl::value_type v) { return ::bdd::detail::c_double(v); });                     \
  }
#define BDD_C_DEFINE_DEVIATION_CALIBRATE_RAW_(F, Impl)                                                             \
  extern "C" bdd_status F##_calibrate_raw(const bdd_deviation_detector* d, const bdd_calibration_options* options, \
                                          int32_t* reference_raw, int32_t* bound_raw) {                            \
    return Impl::calibrate(d, options, reference_raw, bound_raw,                                                   \
                           [](Impl::value_type v) { return ::bdd::detail::c_raw(v); });                            \
  }

BDD_NAMESPACE_BEGIN
namespace detail {
template <typename Value>
using c_deviation_paper = dynamic_deviation_detector<Value, paper_threshold<Value>>;
template <typename Value>
using c_deviation_sequential = dynamic_deviation_detector<Value, sequential_threshold<Value>>;
// The deviation families' objects are the tabular ones' (the same detector underneath): the same bound.
using c_dev_q16_paper = c_deviation_family<c_deviation_paper<q16_16>, 10, BDD_OBJECT_BYTES_(BDD_Q16_16, BDD_PAPER)>;
using c_dev_q16_sequential =
    c_deviation_family<c_deviation_sequential<q16_16>, 11, BDD_OBJECT_BYTES_(BDD_Q16_16, BDD_SEQUENTIAL)>;
using c_dev_f32_paper = c_deviation_family<c_deviation_paper<float>, 12, BDD_OBJECT_BYTES_(BDD_F32, BDD_PAPER)>;
using c_dev_f32_sequential =
    c_deviation_family<c_deviation_sequential<float>, 13, BDD_OBJECT_BYTES_(BDD_F32, BDD_SEQUENTIAL)>;
using c_dev_f64_paper = c_deviation_family<c_deviation_paper<double>, 14, BDD_OBJECT_BYTES_(BDD_F64, BDD_PAPER)>;
using c_dev_f64_sequential =
    c_deviation_family<c_deviation_sequential<double>, 15, BDD_OBJECT_BYTES_(BDD_F64, BDD_SEQUENTIAL)>;
using c_dev_q16_epoch =
    c_deviation_family<dynamic_deviation_epoch_detector<q16_16>, 16, BDD_OBJECT_BYTES_(BDD_Q16_16, BDD_EPOCH)>;
using c_dev_f32_epoch =
    c_deviation_family<dynamic_deviation_epoch_detector<float>, 17, BDD_OBJECT_BYTES_(BDD_F32, BDD_EPOCH)>;
using c_dev_f64_epoch =
    c_deviation_family<dynamic_deviation_epoch_detector<double>, 18, BDD_OBJECT_BYTES_(BDD_F64, BDD_EPOCH)>;
}  // namespace detail
BDD_NAMESPACE_END

BDD_C_DEFINE_DEVIATION_FAMILY_(bdd_dev_q16_paper, ::bdd::detail::c_dev_q16_paper)
BDD_C_DEFINE_DEVIATION_FAMILY_(bdd_dev_q16_sequential, ::bdd::detail::c_dev_q16_sequential)
BDD_C_DEFINE_DEVIATION_FAMILY_(bdd_dev_q16_epoch, ::bdd::detail::c_dev_q16_epoch)
BDD_C_DEFINE_DEVIATION_FAMILY_(bdd_dev_f32_paper, ::bdd::detail::c_dev_f32_paper)
BDD_C_DEFINE_DEVIATION_FAMILY_(bdd_dev_f32_sequential, ::bdd::detail::c_dev_f32_sequential)
BDD_C_DEFINE_DEVIATION_FAMILY_(bdd_dev_f32_epoch, ::bdd::detail::c_dev_f32_epoch)
BDD_C_DEFINE_DEVIATION_FAMILY_(bdd_dev_f64_paper, ::bdd::detail::c_dev_f64_paper)
BDD_C_DEFINE_DEVIATION_FAMILY_(bdd_dev_f64_sequential, ::bdd::detail::c_dev_f64_sequential)
BDD_C_DEFINE_DEVIATION_FAMILY_(bdd_dev_f64_epoch, ::bdd::detail::c_dev_f64_epoch)
BDD_C_DEFINE_DEVIATION_RAW_(bdd_dev_q16_paper, ::bdd::detail::c_dev_q16_paper)
BDD_C_DEFINE_DEVIATION_RAW_(bdd_dev_q16_sequential, ::bdd::detail::c_dev_q16_sequential)
BDD_C_DEFINE_DEVIATION_RAW_(bdd_dev_q16_epoch, ::bdd::detail::c_dev_q16_epoch)
BDD_C_DEFINE_DEVIATION_CALIBRATE_(bdd_dev_q16_paper, ::bdd::detail::c_dev_q16_paper)
BDD_C_DEFINE_DEVIATION_CALIBRATE_(bdd_dev_q16_sequential, ::bdd::detail::c_dev_q16_sequential)
BDD_C_DEFINE_DEVIATION_CALIBRATE_(bdd_dev_f32_paper, ::bdd::detail::c_dev_f32_paper)
BDD_C_DEFINE_DEVIATION_CALIBRATE_(bdd_dev_f32_sequential, ::bdd::detail::c_dev_f32_sequential)
BDD_C_DEFINE_DEVIATION_CALIBRATE_(bdd_dev_f64_paper, ::bdd::detail::c_dev_f64_paper)
BDD_C_DEFINE_DEVIATION_CALIBRATE_(bdd_dev_f64_sequential, ::bdd::detail::c_dev_f64_sequential)
BDD_C_DEFINE_DEVIATION_CALIBRATE_RAW_(bdd_dev_q16_paper, ::bdd::detail::c_dev_q16_paper)
BDD_C_DEFINE_DEVIATION_CALIBRATE_RAW_(bdd_dev_q16_sequential, ::bdd::detail::c_dev_q16_sequential)

extern "C" double bdd_paper_bound(double calibrated_bound, size_t cells, double sigma, uint64_t samples, double alpha) {
  return ::bdd::paper_bound(calibrated_bound, cells, sigma, samples, alpha);
}

#endif  // BDD_C_DEVIATION_API_HPP
