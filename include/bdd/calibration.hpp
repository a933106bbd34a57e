// SPDX-License-Identifier: MIT
// bdd/calibration.hpp -- the reference means and the bound for a controller without epsilon_bar,
// from a clean run of the deviation detector itself.
//
// A controller other than a Q-table has no epsilon_bar: its TD error need not have mean 0 in a cell
// (function approximation leaves a bias), and nothing says how large the bound must be. Calibration
// answers both from a clean run -- a deviation detector fed (cell, d) while the plant is known to be
// unattacked, its sums then read once:
//   mu_i = D_i / n_i          each cell's clean mean, the reference the monitor tests against
//   c_i  = sigma * sqrt(2 ln(2 N / alpha_c) / n_i)
//   xi   = max_i c_i          the bound, rounded up (with the references' rounding added)
// Guarantee (docs/sequential.md, "Calibration"): if each cell's clean d are independent, sigma-sub-
// Gaussian about a fixed mean mu_i, and which cells are visited does not depend on their values, then
// P(some |mu_i - mu_hat_i| > xi) <= alpha_c (Hoeffding's bound, a union over the N cells). A sequential
// monitor configured with these references, this xi and (alpha, sigma) then raises a false alarm,
// ever, with probability at most alpha + alpha_c: a clean cell's |D/T - mu_hat_i| <= |D/T - mu_i| +
// xi, and the first term stays within r(T) at every T with probability 1 - alpha. In paper mode,
// paper_bound() gives the xi with which P(false alarm at one t_c) <= alpha + alpha_c.
//
// Cost: the clean run is update() (O(1) a sample, nothing else); calibrate() is one pass over the
// cells in double (a log and a square root), once. Numerics: D/n in double is exact for Q16.16 and
// double to 2^-52 relative; a float run's Kahan sums add their own error (numeric.hpp: 2u of the
// mean |d|), which xi does not cover: calibrate float monitors from a double run.
#ifndef BDD_CALIBRATION_HPP
#define BDD_CALIBRATION_HPP

#include <cstddef>
#include <cstdint>
#include <limits>

#include "bdd/config.hpp"
#include "bdd/detail/float_bits.hpp"
#include "bdd/detail/math.hpp"
#include "bdd/deviation_detector.hpp"
#include "bdd/fixed.hpp"
#include "bdd/numeric.hpp"
#include "bdd/status.hpp"

BDD_NAMESPACE_BEGIN

struct calibration_options {
  double alpha = 0.05;            ///< alpha_c: P(some reference mean is off by more than the bound)
  double sigma = 1.0;             ///< the sub-Gaussian scale of a cell's clean d about its mean
  std::uint32_t min_samples = 2;  ///< a cell with fewer clean samples cannot be calibrated
};

namespace detail {
// A double rounded up to Value (finite v >= 0): the bound must not shrink in the rounding.
template <typename Value>
Value round_up(double v) noexcept {
  using traits = numeric_traits<Value>;
  if constexpr (is_fixed_v<Value>) {
    Value r = traits::from_double(v);
    if (traits::to_double(r) < v && r.raw() < Value::raw_max)
      r = Value::from_raw(static_cast<typename Value::storage_type>(r.raw() + 1));
    return r;
  } else {
    Value r = static_cast<Value>(v);
    if (static_cast<double>(r) < v) r = next_up(r);
    return r;
  }
}
// Half an ulp of v in Value (fixed: 2^-(F+1); floating: |v| * 2^-mantissa bits), the reference's rounding.
template <typename Value>
double rounding_of(double v) noexcept {
  if constexpr (is_fixed_v<Value>) {
    (void)v;
    return 1.0 / static_cast<double>(std::uint64_t{2} << Value::frac_bits);
  } else {
    constexpr double half_ulp = sizeof(Value) == 4 ? 0x1p-24 : 0x1p-53;
    return abs(v) * half_ulp;
  }
}
}  // namespace detail

/// Reads a clean run: writes each cell's reference mean (cell_count() Values at `reference`) and
/// the bound xi (calibration.hpp's header). Refuses, writing nothing:
///   not_configured         the clean run is not configured (a run-time count before init(), too)
///   bad_threshold_options  alpha not in (0, 1), sigma not finite and positive, or a null output
///   too_few_samples        a cell has fewer than min_samples (at least 1) clean samples
///   bad_bound              xi (or a reference) does not fit Value, or exceeds largest_threshold()
/// The clean run may have been configured with references of its own: the means are D/T plus them.
template <std::size_t Cells, typename Value, typename Threshold>
status calibrate(const deviation_detector<Cells, Value, Threshold>& clean, const calibration_options& options,
                 Value* reference, Value& bound) noexcept;

namespace detail {
// calibrate() with the references given to `write(cell, mu)` (the C interface converts them as they
// come: no buffer of Values on its stack). `writable` false: the caller has no place for them.
template <std::size_t Cells, typename Value, typename Threshold, typename Write>
status calibrate_into(const deviation_detector<Cells, Value, Threshold>& clean, const calibration_options& options,
                      bool writable, Write write, Value& bound) noexcept {
  using traits = numeric_traits<Value>;
  if (!clean.configured()) return status::not_configured;
  const double alpha = options.alpha, sigma = options.sigma;
  if (!(alpha > 0.0 && alpha < 1.0) || !(sigma > 0.0) || !is_finite(sigma) || !writable) {
    return status::bad_threshold_options;
  }
  const std::size_t n = clean.cell_count();
  const std::uint32_t least = options.min_samples > 0 ? options.min_samples : 1;
  const auto mean_of = [&](std::size_t i) {
    return clean.sum_as_double(i) / static_cast<double>(clean.visits(i)) + traits::to_double(clean.reference(i));
  };
  // One pass to decide, one to write: a refusal writes nothing.
  const double spread = 2.0 * log(2.0 * static_cast<double>(n) / alpha);
  double xi = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t visits = clean.visits(i);
    if (visits < least) return status::too_few_samples;
    const double mu = mean_of(i);
    if (!is_finite(mu) || !traits::accepts(traits::from_double(mu))) return status::bad_bound;
    const double c = sigma * sqrt(spread / static_cast<double>(visits)) + rounding_of<Value>(mu);
    if (c > xi) xi = c;
  }
  // log and sqrt are within a few ulp (detail/math.hpp): a relative 2^-40 covers them and the sum.
  xi *= 1.0 + 0x1p-40;
  if (!(xi <= traits::to_double(traits::largest_threshold()))) return status::bad_bound;
  const Value rounded = round_up<Value>(xi);
  if (traits::largest_threshold() < rounded) return status::bad_bound;
  for (std::size_t i = 0; i < n; ++i) write(i, traits::from_double(mean_of(i)));
  bound = rounded;
  return status::ok;
}
}  // namespace detail

template <std::size_t Cells, typename Value, typename Threshold>
status calibrate(const deviation_detector<Cells, Value, Threshold>& clean, const calibration_options& options,
                 Value* reference, Value& bound) noexcept {
  return detail::calibrate_into(
      clean, options, reference != nullptr, [&](std::size_t i, Value mu) { reference[i] = mu; }, bound);
}

/// The bound for a paper-mode monitor of `cells` cells that tests at t_c = `samples` (its
/// min_samples) with calibrated references whose error is at most `calibrated_bound` (calibrate()'s
/// xi): P(false alarm at that t_c) <= alpha + alpha_c. A cell kept at t_c has T >= m = floor(t_c /
/// (2 cells)) + 1 samples, and by Ville's inequality P(some T >= m has |D/T - mu| > delta) <=
/// 2 exp(-m delta^2 / (2 sigma^2)) a cell; the union over the cells gives delta = sigma * sqrt(2 ln(2
/// cells / alpha) / m). Returns calibrated_bound + delta in double (NaN for arguments out of range).
inline double paper_bound(double calibrated_bound, std::size_t cells, double sigma, std::uint64_t samples,
                          double alpha) noexcept {
  if (!(calibrated_bound >= 0.0) || cells == 0 || !(sigma > 0.0) || !(alpha > 0.0 && alpha < 1.0)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  // m = floor(t_c / (2 cells)) + 1, in integers: the least count of a kept cell
  const std::uint64_t least = samples / (2u * static_cast<std::uint64_t>(cells)) + 1u;
  const double m = static_cast<double>(least);
  const double delta = sigma * detail::sqrt(2.0 * detail::log(2.0 * static_cast<double>(cells) / alpha) / m);
  return (calibrated_bound + delta) * (1.0 + 0x1p-40);
}

BDD_NAMESPACE_END

#endif  // BDD_CALIBRATION_HPP
