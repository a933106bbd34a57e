// SPDX-License-Identifier: MIT
// bdd/detail/window_table_steps.hpp -- the epoch detector's window tables (epoch_detector.hpp),
// built a bounded step at a time over the samples before the window opens, without a division.
//
// Window n tests at level a = alpha / (n (n + 1) cells). Bucket k's radius (threshold.hpp) is
//     r(2^k) = scale_k * sqrt(growth_k + c_n),   scale_k = sigma sqrt(2^k + rho) 2^-k,
//     growth_k = log(1 + 2^k / rho),   c_n = -2 log a = 2 (log(n (n + 1)) + log cells - log alpha),
// so a window's own work is one log, log(n (n + 1)), and per bucket one square root: the terms
// that do not depend on n are computed once, at configuration (`terms`, with the exact functions
// of math.hpp). Both are computed here by multiplications and additions only, because a soft-double
// division costs several times a whole update() on the cores the library targets (docs/cost.md),
// and the job runs a step per sample:
//   - log x, x = n (n + 1) >= 2: x = m 2^e, m in [1, 2); with c_i the centre of m's sixteenth,
//     log m = -log(r_i) + log1p(u), r_i = 1/c_i rounded, u = m r_i - 1, |u| <= 1/33 + 2^-52, and
//     log1p(u) by its Taylor series to u^11 (remainder below 2^-64): within 2 ulp of log x.
//   - sqrt v = v / sqrt v, 1/sqrt v by Newton's iteration y <- y (3/2 - (v/2) y^2) from the
//     exponent-halving first guess (within 3.5% of it); the iteration maps a relative error e to
//     about 3/2 e^2, so four take 3.5% to 2^-68, and the root is within the rounding of the last
//     iteration: 3 ulp. The inputs are finite and at least 2 log 2 > 1.38 (x >= 2, cells >= 1,
//     alpha < 1, growth >= 0): no zero, infinity or subnormal occurs.
// (tests/window_table.cpp measures both functions against long double, and the guess.) The radius
// is thus within about 8 ulp (2^-50) of the exact one, with the configuration-time terms' errors
// (log and sqrt of math.hpp, 4 and 1 ulp) and every rounding counted: far inside the padding every
// threshold gets (sequential_threshold::conservative, 2^-40), so a window's threshold is never
// below xi plus the exact radius. The same test checks it for windows 1 to 2^64 against the
// radius in long double. The thresholds therefore differ in their last bits from
// sequential_threshold::begin_epoch at the same share (which divides), never in the guarantee.
//
// Only buckets 0 .. top are computed, top = the bucket of 2W: a window's bank holds at most 2W
// samples, so no cell reaches a higher one. The buckets above get top's threshold, which the
// radius's decrease in T makes an upper bound for them too.
#ifndef BDD_DETAIL_WINDOW_TABLE_STEPS_HPP
#define BDD_DETAIL_WINDOW_TABLE_STEPS_HPP

#include <cstdint>

#include "bdd/config.hpp"
#include "bdd/detail/float_bits.hpp"
#include "bdd/detail/math.hpp"
#include "bdd/numeric.hpp"

BDD_NAMESPACE_BEGIN

template <typename Value>
class sequential_threshold;  // threshold.hpp

namespace detail {

/// log x for a finite x >= 2 without a division (the method above): construct (the
/// reduction and u), step() until done() (one step a Horner term, two to join the parts), result().
class division_free_log {
 public:
  static constexpr int terms = 11;                   ///< of the log1p series
  static constexpr int steps = (terms - 1) + 2;      ///< step() calls from construction to done()
  constexpr division_free_log() noexcept = default;  // all zero (an object in .bss); not a computation
  constexpr explicit division_free_log(double x) noexcept {
    const std::uint64_t b = bits_of(x);
    exponent_ = static_cast<int>(b >> 52) - 1023;
    sixteenth_ = static_cast<unsigned>(b >> 48) & 15u;
    const double m = double_of((b & 0x000FFFFFFFFFFFFFull) | 0x3FF0000000000000ull);  // x = m 2^e, m in [1, 2)
    u_ = m * reciprocal[sixteenth_] - 1.0;  // (m r_i is within [1/2, 2] of 1: the subtraction is exact)
    sum_ = coefficient[terms];
    term_ = terms - 1;
  }
  constexpr bool done() const noexcept { return k_ == steps; }
  constexpr void step() noexcept {
    if (term_ > 0) {  // Horner: p <- p u + c_j, j = terms - 1 .. 1
      sum_ = sum_ * u_ + coefficient[term_--];
    } else if (k_ == terms - 1) {  // log m = -log r_i + u p, then the low part of e ln 2 joins it
      sum_ = log_of_centre[sixteenth_] + u_ * sum_;
    } else {
      sum_ = sum_ + static_cast<double>(exponent_) * ln2_lo;
    }
    ++k_;
  }
  constexpr double result() const noexcept { return static_cast<double>(exponent_) * ln2_hi + sum_; }

  // r_i, the double nearest 32 / (33 + 2 i) (1 / the centre of [1 + i/16, 1 + (i+1)/16)), and
  // -log(r_i) correctly rounded (tests/window_table.cpp checks both against long double).
  static constexpr double reciprocal[16] = {32.0 / 33, 32.0 / 35, 32.0 / 37, 32.0 / 39, 32.0 / 41, 32.0 / 43,
                                            32.0 / 45, 32.0 / 47, 32.0 / 49, 32.0 / 51, 32.0 / 53, 32.0 / 55,
                                            32.0 / 57, 32.0 / 59, 32.0 / 61, 32.0 / 63};
  static constexpr double log_of_centre[16] = {
      0x1.f829b0e7832f8p-6, 0x1.6f0d28ae56b4ep-4, 0x1.29552f81ff521p-3, 0x1.9525a9cf456b6p-3,
      0x1.fb9186d5e3e29p-3, 0x1.2e8e2bae11d31p-2, 0x1.5d1bdbf5809cap-2, 0x1.89a3386c1425bp-2,
      0x1.b44f77bcc8f64p-2, 0x1.dd46a04c1c4a1p-2, 0x1.02552a5a5d0ffp-1, 0x1.154c3d2f4d5eap-1,
      0x1.2795e1289b11bp-1, 0x1.393e0d3562a1ap-1, 0x1.4a4f85db03ebbp-1, 0x1.5ad404c359f2dp-1};
  // (-1)^(j+1) / j, the series' coefficients (j = 1 .. terms; [0] unused), each rounded once.
  static constexpr double coefficient[terms + 1] = {0.0,      1.0,     -1.0 / 2, 1.0 / 3, -1.0 / 4,  1.0 / 5,
                                                    -1.0 / 6, 1.0 / 7, -1.0 / 8, 1.0 / 9, -1.0 / 10, 1.0 / 11};
  // ln 2 split so that e * ln2_hi is exact for |e| < 2^20 (fdlibm's constants).
  static constexpr double ln2_hi = 6.93147180369123816490e-01, ln2_lo = 1.90821492927058770002e-10;

 private:
  double u_ = 0.0, sum_ = 0.0;
  int exponent_ = 0, k_ = 0;
  unsigned sixteenth_ = 0, term_ = 0;
};

/// sqrt v for a finite v >= 1 without a division (the method above): construct (the first guess),
/// step() until done() (two a Newton iteration), result() (v times 1/sqrt v: one multiplication).
class division_free_sqrt {
 public:
  static constexpr int newton_iterations = 4;
  static constexpr int steps = 2 * newton_iterations;  ///< step() calls from construction to done()
  constexpr division_free_sqrt() noexcept = default;   // all zero (an object in .bss); not a computation
  constexpr explicit division_free_sqrt(double v) noexcept
      : v_(v), half_(0.5 * v), inverse_root_(double_of(0x5FE6EB50C7B537A9ull - (bits_of(v) >> 1))) {}
  constexpr bool done() const noexcept { return k_ == steps; }
  constexpr void step() noexcept {
    if (k_ % 2 == 0) {
      product_ = inverse_root_ * inverse_root_ * half_;  // (v/2) y^2
    } else {
      inverse_root_ = inverse_root_ * (1.5 - product_);
    }
    ++k_;
  }
  constexpr double result() const noexcept { return v_ * inverse_root_; }

 private:
  double v_ = 0.0, half_ = 0.0, inverse_root_ = 0.0, product_ = 0.0;
  int k_ = 0;
};

/// Window n's threshold table, a bounded step at a time (start(), then step() until done()): at
/// most two double operations a step besides comparisons, never a division, when given `terms`.
template <typename Value>
class window_table_steps {
  using threshold = sequential_threshold<Value>;
  static constexpr unsigned buckets = 32;
  // the product, the log's start, its steps, its result, the level
  static constexpr unsigned log_steps = 2 + division_free_log::steps + 2;
  // begin, the root's steps, the radius, its padding, the limit, its rounding (two), the store
  static constexpr unsigned bucket_steps = 1 + division_free_sqrt::steps + 6;

 public:
  /// What every window's table shares, for buckets 0 .. 31: computed at configuration.
  struct terms {
    double base = 0.0;  ///< log cells - log alpha (> 0)
    double growth[buckets]{}, scale[buckets]{};
  };
  /// What one table reads: the base and the terms of the buckets it computes, from its lowest (all
  /// of a `terms`, or the one bucket configure's check computes in place).
  struct terms_view {
    double base;
    const double* growth;  ///< growth[k - lowest] is bucket k's
    const double* scale;
  };
  /// Fills `s` from a configured table's options and cells (exact functions, with divisions: not per sample).
  static void fill(terms& s, const threshold& t) noexcept {
    s.base = base(t);
    for (unsigned k = 0; k < buckets; ++k) bucket_terms(t, k, s.growth[k], s.scale[k]);
  }
  static constexpr terms_view view(const terms& s) noexcept { return {s.base, s.growth, s.scale}; }
  /// step() calls from start() to done(), at most, for a table up to bucket `top`.
  static constexpr unsigned max_steps(unsigned top) noexcept { return log_steps + (top + 1) * bucket_steps; }

  /// Window n's table at once, by the same steps (max_steps(top) at most): buckets `top` down to
  /// `lowest` (or to the first without a threshold). (Out of line: inlined, its job would widen configure's frame, the
  /// library's deepest stack, by a job's size below the check.)
  [[gnu::noinline]] static void build(threshold& t, double n, unsigned top, unsigned lowest,
                                      const terms_view& shared) noexcept {
    window_table_steps job;
    job.start(t, n, top, lowest, shared.base);
    for (unsigned s = 0; s < max_steps(top) && !job.done(); ++s) job.step(t, shared.growth, shared.scale);
  }
  /// Bucket k of window n's table alone, its terms computed in place: configure's check of the
  /// last window, which runs before anything (a `terms` included) is written.
  static void build_bucket(threshold& t, double n, unsigned k) noexcept {
    double growth = 0.0, scale = 0.0;
    bucket_terms(t, k, growth, scale);
    build(t, n, k, k, terms_view{base(t), &growth, &scale});
  }

  /// Window n's table into t (its options, cells and xi as configured), buckets `top` down to
  /// `lowest` (or to the first without a threshold), from a terms_view's: its base here, its growth
  /// and scale every step(). (Two pointers a step, not the view: one built per sample takes stack.)
  void start(threshold& t, double n, unsigned top, unsigned lowest, double base) noexcept {
    t.first_testable_ = buckets;
    base_ = base;
    argument_ = n;
    top_ = top;
    lowest_ = lowest;
    phase_ = phase::product;
  }
  bool done() const noexcept { return phase_ == phase::done; }
  void step(threshold& t, const double* growth, const double* scale) noexcept {
    if (phase_ == phase::log && !log_.done()) return log_.step();
    if (phase_ == phase::root && !root_.done()) return root_.step();
    switch (phase_) {
      case phase::product:
        argument_ = argument_ * (argument_ + 1.0);  // x = n (n + 1), rounded: an error of 2^-52 in log x
        phase_ = phase::log_start;
        return;
      case phase::log_start:
        log_ = division_free_log(argument_);
        phase_ = phase::log;
        return;
      case phase::log:
        level_ = log_.result();  // log(n (n + 1)), until the next step
        t.log_share_ = -level_;
        phase_ = phase::level;
        return;
      case phase::level:  // c_n = -2 log a, a sum of non-negative terms: no cancellation
        level_ = 2.0 * (level_ + base_);
        bucket_ = top_ + 1;
        phase_ = phase::bucket;
        return;
      case phase::bucket: {
        --bucket_;
        scale_ = scale[bucket_ - lowest_];
        root_ = division_free_sqrt(growth[bucket_ - lowest_] + level_);  // of at least 2 log 2
        phase_ = phase::root;
        return;
      }
      case phase::root:  // the radius, scale_k sqrt(growth_k + c_n)
        radius_ = scale_ * root_.result();
        phase_ = phase::pad;
        return;
      case phase::pad:
        radius_ = threshold::conservative(radius_);
        phase_ = phase::limit;
        return;
      case phase::limit:
        radius_ = t.limit_of(radius_);
        phase_ = phase::round;
        return;
      case phase::round:  // the smallest Value >= the limit, in two steps
        threshold::round_up_begin(rounding_, radius_);
        phase_ = phase::round_check;
        return;
      case phase::round_check:
        threshold::round_up_end(rounding_);
        phase_ = phase::store;
        return;
      case phase::store: {
        const bool stored = t.store(bucket_, rounding_.v);
        if (stored && bucket_ == top_) {
          for (unsigned k = top_ + 1; k < buckets; ++k) t.thresholds_[k] = rounding_.v;
        }
        // r grows toward small T: once a bucket has no threshold, no lower one has
        phase_ = stored && bucket_ > lowest_ ? phase::bucket : phase::done;
        return;
      }
      case phase::done:
        return;
    }
  }

 private:
  enum class phase : unsigned char {
    done,  // 0: a job in static storage is idle
    product,
    log_start,
    log,
    level,
    bucket,
    root,
    pad,
    limit,
    round,
    round_check,
    store
  };
  // Bucket k's terms (as threshold.hpp's mixture_radius forms growth: log(1 + T/rho) while T/rho is
  // finite, else log T - log rho).
  // (Out of line, as base(): configuration's work, kept out of its callers' frames.)
  [[gnu::noinline]] static void bucket_terms(const threshold& t, unsigned k, double& growth, double& scale) noexcept {
    const double count = static_cast<double>(std::uint64_t{1} << k);
    const double ratio = count / t.options_.rho_samples;
    growth =
        detail::is_finite(ratio) ? detail::log(1.0 + ratio) : detail::log(count) - detail::log(t.options_.rho_samples);
    // (2^-k from its bits: the exact power, no division)
    scale = t.options_.sigma *
            (detail::sqrt(count + t.options_.rho_samples) * detail::double_of(std::uint64_t{1023u - k} << 52));
  }
  [[gnu::noinline]] static double base(const threshold& t) noexcept {
    return detail::log(static_cast<double>(t.cells_)) - detail::log(t.options_.alpha);
  }

  division_free_log log_{};
  division_free_sqrt root_{};
  double base_ = 0.0, argument_ = 0.0, level_ = 0.0, scale_ = 0.0, radius_ = 0.0;
  typename threshold::rounding rounding_{};  // the bucket's threshold, rounded up (its v)
  unsigned bucket_ = 0, top_ = 0, lowest_ = 0;
  phase phase_ = phase::done;
};

}  // namespace detail
BDD_NAMESPACE_END

#endif  // BDD_DETAIL_WINDOW_TABLE_STEPS_HPP
