// SPDX-License-Identifier: MIT
// Every public template, at several shapes (1x1, 11x3, 32x4, and a run-time shape) and in every Value type,
// instantiated in one translation unit: tests/check_warnings.sh compiles it with the project's warning set as errors,
// with g++ and clang++, for the host and for the Cortex-M4F and Cortex-M0+ targets. (The header-alone syntax checks
// instantiate nothing, so a warning inside a template body would pass them.)
#include <bdd/bdd.hpp>
#define BDD_COMMA_JOIN(...) __VA_ARGS__
#define BDD_SNAPSHOT_OF(M)                                                                               \
  template bdd::snapshot_status bdd::save_snapshot<M>(const M&, std::uint8_t*, std::size_t) noexcept;    \
  template bdd::snapshot_status bdd::restore_snapshot<M>(M&, const std::uint8_t*, std::size_t) noexcept; \
  template std::uint32_t bdd::snapshot_fingerprint<M>(const M&) noexcept;
#define BDD_SHAPES(V, T)                                                                         \
  template class bdd::detector<1, 1, V, T>;                                                      \
  template class bdd::detector<11, 3, V, T>;                                                     \
  template class bdd::detector<32, 4, V, T>;                                                     \
  BDD_SNAPSHOT_OF(BDD_COMMA_JOIN(bdd::detector<1, 1, V, T>))                                     \
  BDD_SNAPSHOT_OF(BDD_COMMA_JOIN(bdd::detector<11, 3, V, T>))                                    \
  template class bdd::detector<bdd::dynamic_extent, bdd::dynamic_extent, V, T>;                  \
  BDD_SNAPSHOT_OF(BDD_COMMA_JOIN(bdd::detector<bdd::dynamic_extent, bdd::dynamic_extent, V, T>)) \
  template class bdd::deviation_detector<33, V, T>;                                              \
  template class bdd::deviation_detector<bdd::dynamic_extent, V, T>;                             \
  BDD_SNAPSHOT_OF(BDD_COMMA_JOIN(bdd::deviation_detector<33, V, T>))                             \
  BDD_SNAPSHOT_OF(BDD_COMMA_JOIN(bdd::deviation_detector<bdd::dynamic_extent, V, T>))
BDD_SHAPES(float, bdd::paper_threshold<float>)
BDD_SHAPES(double, bdd::paper_threshold<double>)
BDD_SHAPES(bdd::q16_16, bdd::paper_threshold<bdd::q16_16>)
BDD_SHAPES(float, bdd::sequential_threshold<float>)
BDD_SHAPES(double, bdd::sequential_threshold<double>)
BDD_SHAPES(bdd::q16_16, bdd::sequential_threshold<bdd::q16_16>)
template class bdd::epoch_detector<11, 3, float>;
template class bdd::epoch_detector<11, 3, double>;
template class bdd::epoch_detector<11, 3, bdd::q16_16>;
BDD_SNAPSHOT_OF(BDD_COMMA_JOIN(bdd::epoch_detector<11, 3, float>))
BDD_SNAPSHOT_OF(BDD_COMMA_JOIN(bdd::epoch_detector<11, 3, bdd::q16_16>))
template class bdd::epoch_detector<bdd::dynamic_extent, bdd::dynamic_extent, float>;
template class bdd::epoch_detector<bdd::dynamic_extent, bdd::dynamic_extent, bdd::q16_16>;
BDD_SNAPSHOT_OF(BDD_COMMA_JOIN(bdd::dynamic_epoch_detector<double>))
template bdd::status bdd::calibrate(const bdd::deviation_detector<33, float>&, const bdd::calibration_options&, float*,
                                    float&) noexcept;
template bdd::status bdd::calibrate(const bdd::deviation_detector<33, double>&, const bdd::calibration_options&,
                                    double*, double&) noexcept;
template bdd::status bdd::calibrate(const bdd::deviation_detector<bdd::dynamic_extent, bdd::q16_16>&,
                                    const bdd::calibration_options&, bdd::q16_16*, bdd::q16_16&) noexcept;
template class bdd::deviation_epoch_detector<33, float>;
template class bdd::deviation_epoch_detector<33, bdd::q16_16>;
template class bdd::deviation_epoch_detector<bdd::dynamic_extent, double>;
BDD_SNAPSHOT_OF(BDD_COMMA_JOIN(bdd::deviation_epoch_detector<33, bdd::q16_16>))
BDD_SNAPSHOT_OF(BDD_COMMA_JOIN(bdd::dynamic_deviation_epoch_detector<double>))
template class bdd::sample_distribution<11, 3>;
template class bdd::fixed<16, std::int32_t>;
template class bdd::fixed<15, std::int16_t>;
// the C interface: every function of every family (bdd/c_api.hpp defines them)
#include <bdd/c_api.hpp>
#include <bdd/c_deviation_api.hpp>
