// SPDX-License-Identifier: MIT
// bdd/threshold.hpp -- when a cell's Bellman deviation mean counts as a breach: the detector's
// threshold policies.
//
// paper_threshold (the default): Algorithm 1 exactly. A cell is tested once T > t_c / (2*S*A) and
// breaches when |D/T| > xi = (1 + gamma) * epsilon_bar. The guarantee is asymptotic in t_c.
//
// sequential_threshold: a finite-sample, anytime-valid test. A cell is tested from its first visit
// and breaches when |D/T| > xi + r(T), with r a time-uniform confidence radius (a confidence
// sequence) for the mean of its TD errors. Under no attack, if every cell's true mean is within xi
// of zero (epsilon_bar >= epsilon) and each cell's TD error deviates from its mean by a sigma-sub-
// Gaussian amount (bounded by sigma in magnitude is enough: rewards and values are bounded), then
//     P(any cell ever alarms, at any sample size, checked after every sample) <= alpha.
// Why: for one cell, S_T = D_T - T mu is a sum of sigma-sub-Gaussian martingale increments along the
// cell's own visits (the strong Markov property makes successive visits' next states independent
// draws from P(.|x,u)). Robbins' normal mixture M_T = sqrt(rho/(V+rho)) exp(S_T^2 / (2(V+rho))),
// V = sigma^2 T, is a nonnegative supermartingale with M_0 = 1, so by Ville's inequality
//     P(exists T: |S_T| >= sqrt((V + rho) log((V + rho) / (rho a^2)))) <= a
// (Howard, Ramdas, McAuliffe & Sekhon, "Time-uniform, nonparametric, nonasymptotic confidence
// sequences", 2021, the normal mixture boundary). The boundary is two-sided, so a = alpha/(S*A) per
// cell and a union bound over the cells give alpha. A false alarm needs |D_T| > (xi + r(T)) T, and
// |D_T| <= |S_T| + T|mu| <= |S_T| + T xi, so it needs |S_T| > r(T) T: probability <= alpha.
// Under the paper's infinite-variance reward noise the sub-Gaussian premise fails and the guarantee
// holds only asymptotically (the radius still shrinks like sqrt(log T / T)).
//
// Cost in the loop: no sqrt or log. r(T) decreases in T, so the radius of the bucket
// T in [2^k, 2^(k+1)) is taken at its lower end, 2^k (conservative), and xi + r(2^k) is precomputed
// for the 32 buckets, rounded up to Value. The bucket is the position of T's highest set bit; the
// test is the detector's usual division-free |D| > threshold * T. Pruning is unnecessary: a rarely
// visited cell has a large radius. Buckets whose threshold Value cannot represent, or which exceeds
// numeric_traits<Value>::largest_threshold() (half the reward range), never alarm; a
// configuration in which no bucket that a cell can reach has a threshold is refused
// (status::bad_threshold_options), so that an accepted one can always alarm.
#ifndef BDD_THRESHOLD_HPP
#define BDD_THRESHOLD_HPP

#include <cstddef>
#include <cstdint>

#include "bdd/config.hpp"
#include "bdd/detail/float_bits.hpp"
#include "bdd/detail/math.hpp"
#include "bdd/numeric.hpp"
#include "bdd/status.hpp"

BDD_NAMESPACE_BEGIN

namespace detail {
// An epoch window's threshold table, built step by step (detail/window_table_steps.hpp, which
// epoch_detector.hpp includes): a friend here, declared only, so that paper and sequential builds
// do not parse the epoch machinery.
template <typename Value>
class window_table_steps;
}  // namespace detail
namespace detail {
/// Whether two Values are the same bits (a NaN equals itself, +0 differs from -0): what a restored
/// snapshot's field is compared with.
template <typename Value>
constexpr bool same_bits(Value a, Value b) noexcept {
  if constexpr (is_fixed_v<Value>) {
    return a.raw() == b.raw();
  } else {
    return bits_of(a) == bits_of(b);
  }
}
// What configuring checks of a threshold policy beyond its own configure(): nothing, for a
// detector; the epoch detector checks its last window's table (epoch_detector.hpp).
struct any_threshold {
  template <typename Threshold>
  constexpr status operator()(const Threshold&) const noexcept {
    return status::ok;
  }
};
}  // namespace detail

/// Algorithm 1 takes no options.
struct paper_options {};

/// Algorithm 1: prune T <= t_c / (2*S*A), threshold xi.
template <typename Value>
class paper_threshold {
  using traits = numeric_traits<Value>;

 public:
  using options = paper_options;
  static constexpr bool prunes = true;

  constexpr status configure(double /*xi*/, std::size_t /*cells*/, const options& /*o*/) noexcept { return status::ok; }
  constexpr status build(double /*xi*/, std::size_t /*cells*/, const options& /*o*/) noexcept { return status::ok; }
  constexpr void begin_epoch(double /*alpha_share*/) noexcept {}
  /// Kept iff prune_factor * T > t_c (an exact integer comparison).
  static constexpr bool kept(std::uint32_t visits, std::uint64_t samples, std::uint64_t prune_factor) noexcept {
    if (prune_factor <= 0xFFFFFFFFu) {
      return detail::wide_product(static_cast<std::uint32_t>(prune_factor), visits) > samples;
    }
    return prune_factor * visits > samples;
  }
  /// The same test at a t_c fixed in advance, as one comparison: kept(T, samples, p) iff T > this,
  /// since for integers p >= 1, p * T > s iff T > floor(s / p). For samples <= max_samples() =
  /// cells * max_visits and p = 2 * cells the quotient is at most max_visits / 2: it fits.
  static constexpr std::uint32_t kept_above(std::uint64_t samples, std::uint64_t prune_factor) noexcept {
    return static_cast<std::uint32_t>(samples / prune_factor);
  }
  constexpr bool exceeds(const typename traits::accumulator& sum, std::uint32_t visits, Value bound) const noexcept {
    return traits::exceeds(sum, visits, bound);
  }
  constexpr Value threshold(std::uint32_t /*visits*/, Value bound) const noexcept { return bound; }
  /// Whether an alarm record's threshold is one this policy gives (a restored snapshot's check):
  /// xi itself, bit for bit.
  constexpr bool recordable(Value threshold, std::uint32_t /*visits*/, Value bound) const noexcept {
    return detail::same_bits(threshold, bound);
  }
};

struct sequential_options {
  double alpha = 0.05;        ///< bound on P(any false alarm, ever), over all cells
  double sigma = 1.0;         ///< sub-Gaussian scale of a cell's TD error about its mean (see above)
  double rho_samples = 64.0;  ///< the mixture's tuning: the boundary is tightest near T = rho_samples
};

namespace detail {
// The position of each 2^k - 1 under the De Bruijn multiply of highest_bit_without_clz.
inline constexpr unsigned char de_bruijn_positions[32] = {0, 9,  1,  10, 13, 21, 2,  29, 11, 14, 16, 18, 22, 25, 3, 30,
                                                          8, 12, 20, 28, 15, 17, 24, 7,  19, 27, 23, 6,  26, 5,  4, 31};

/// Position of the highest set bit of v > 0 (floor(log2 v)) without a CLZ instruction: smear the
/// highest bit into every lower one (2^(k+1) - 1), then a De Bruijn multiply and a table lookup.
constexpr unsigned highest_bit_without_clz(std::uint32_t v) noexcept {
  v |= v >> 1;
  v |= v >> 2;
  v |= v >> 4;
  v |= v >> 8;
  v |= v >> 16;
  return de_bruijn_positions[static_cast<std::uint32_t>(v * 0x07C4ACDDu) >> 27];
}

/// Position of the highest set bit of v > 0 (floor(log2 v)).
constexpr unsigned highest_bit(std::uint32_t v) noexcept {
#if defined(__ARM_ARCH_6M__)
  return highest_bit_without_clz(v);  // no CLZ instruction: GCC would call libgcc's __clzsi2
#elif defined(__GNUC__) || defined(__clang__)
  return 31u - static_cast<unsigned>(__builtin_clz(v));
#else
  return highest_bit_without_clz(v);
#endif
}

/// The normal-mixture radius for the mean after T samples,
///     r(T) = sqrt((s^2 T + rho) log((s^2 T + rho) / (rho a^2))) / T,   rho = s^2 * rho_samples,
/// in double, no <cmath>, in a form in which no intermediate can overflow or underflow for any
/// s, rho_samples > 0 and log_a = log a < 0 (a in (0, 1)). s^2 cancels inside the log:
///     r(T) = s * sqrt(T + rho_samples) * sqrt(L) / T,   L = log(1 + T / rho_samples) - 2 log a,
/// and both terms of L are >= 0, so they add without cancellation. The result is infinite only when
/// the radius itself exceeds the double range (s near 1e300), and rounds to a tiny number or 0 only
/// when it is below 2^-1000; the caller treats both (sequential_threshold::begin_epoch).
constexpr double mixture_radius(double t, double sigma, double rho_samples, double log_a) noexcept {
  const double ratio = t / rho_samples;
  // log(1 + T/rho) directly while T/rho is finite (then 1 + T/rho rounds by at most half an ulp of a
  // number >= 1: an absolute error below 2^-53 in the log); past that rho < 2^-990 and
  // log T - log rho is a sum of two non-negative terms.
  const double growth = detail::is_finite(ratio) ? detail::log(1.0 + ratio) : detail::log(t) - detail::log(rho_samples);
  const double level = growth - 2.0 * log_a;
  return sigma * (detail::sqrt(t + rho_samples) * detail::sqrt(level) / t);
}

}  // namespace detail

template <typename Value>
class sequential_threshold {
  using traits = numeric_traits<Value>;

 public:
  using options = sequential_options;
  static constexpr bool prunes = false;
  static constexpr unsigned buckets = 32;

  /// Validates the options and builds the table for level alpha. Changes nothing when refused.
  /// Fails closed: refused unless some bucket that a cell can reach (T <= max_visits) has a
  /// threshold, so that an accepted configuration can always alarm. (A radius too large for double
  /// is infinite; its bucket, like any whose threshold Value cannot hold, is disabled.)
  status configure(double xi, std::size_t cells, const options& o) noexcept {
    sequential_threshold trial;
    if (const status s = trial.build(xi, cells, o); s != status::ok) return s;
    *this = trial;
    return status::ok;
  }
  /// configure() without the copy that makes a refusal change nothing: for a table nothing reads
  /// unless this succeeds (a detector's configure builds its table in a local of its own, and a
  /// second table on its stack would cost a table's size), which a refusal may leave half built.
  status build(double xi, std::size_t cells, const options& o) noexcept {
    if (!(o.alpha > 0.0 && o.alpha < 1.0) || !(o.sigma > 0.0) || !detail::is_finite(o.sigma) ||
        !(o.rho_samples > 0.0) || !detail::is_finite(o.rho_samples) || cells == 0 || !(xi >= 0.0) ||
        !detail::is_finite(xi)) {
      return status::bad_threshold_options;
    }
    xi_ = xi;
    options_ = o;
    cells_ = cells;
    begin_epoch(1.0);
    return alarms_within(traits::max_visits) ? status::ok : status::bad_threshold_options;
  }

  /// Rebuilds the table for the share alpha_share * alpha of the error budget, 0 < alpha_share <= 1
  /// (configure's is 1): per bucket from 31 down, xi + r(2^k) padded and rounded up to Value, until
  /// a bucket has none (r grows toward small T: no lower one has either). The epoch detector's
  /// windows build theirs step by step instead (detail/window_table_steps.hpp).
  void begin_epoch(double alpha_share) noexcept {
    log_share_ = detail::log(alpha_share);
    first_testable_ = buckets;
    const double log_a = log_level();
    for (unsigned k = buckets; k-- > 0;) {
      if (!store(k, round_up(limit_of(conservative(radius_at(k, log_a)))))) break;
    }
  }

  /// Whether a cell of at most `visits` visits can alarm under this table: the bucket of some
  /// T <= visits has a threshold.
  bool alarms_within(std::uint64_t visits) const noexcept {
    const std::uint32_t reachable =
        visits < traits::max_visits ? static_cast<std::uint32_t>(visits) : traits::max_visits;
    return reachable > 0 && first_testable_ <= detail::highest_bit(reachable);
  }

  static constexpr bool kept(std::uint32_t visits, std::uint64_t /*samples*/, std::uint64_t /*prune*/) noexcept {
    return visits > 0;
  }
  static constexpr std::uint32_t kept_above(std::uint64_t /*samples*/, std::uint64_t /*prune*/) noexcept { return 0; }
  bool exceeds(const typename traits::accumulator& sum, std::uint32_t visits, Value /*bound*/) const noexcept {
    const unsigned k = detail::highest_bit(visits);
    return k >= first_testable_ && traits::exceeds(sum, visits, thresholds_[k]);
  }
  /// xi + r at this visit count as used (the bucket's, rounded up); Value's NaN if it never alarms.
  Value threshold(std::uint32_t visits, Value /*bound*/) const noexcept {
    const unsigned k = visits == 0 ? 0 : detail::highest_bit(visits);
    return configured() && k >= first_testable_ ? thresholds_[k] : traits::nan();
  }
  /// Whether an alarm record's threshold is one this table gives a cell that holds `visits` visits
  /// now at one of its visits (a restored snapshot's check): some testable bucket's threshold, bit
  /// for bit, at or below the cell's bucket now (counts only grow).
  bool recordable(Value threshold, std::uint32_t visits, Value /*bound*/) const noexcept {
    if (!configured() || visits == 0) return false;
    for (unsigned k = first_testable_; k <= detail::highest_bit(visits); ++k) {
      if (detail::same_bits(thresholds_[k], threshold)) return true;
    }
    return false;
  }
  /// r(2^k) in double at the current share of alpha (computed, not stored: it costs RAM per bank).
  /// a = alpha * share / cells enters as its log, a sum of three logs, so that no product of small
  /// numbers can underflow.
  double radius_at_bucket(unsigned k) const noexcept { return k < buckets ? radius_at(k, log_level()) : 0.0; }
  /// The options it was configured with (all zero before).
  const options& configured_options() const noexcept { return options_; }
  /// The smallest bucket with a threshold (buckets: none, as before configuration).
  unsigned first_testable_bucket() const noexcept { return configured() ? first_testable_ : buckets; }

 private:
  friend class detail::window_table_steps<Value>;  // a window's table, step by step
  // log a, the per-cell level's log.
  double log_level() const noexcept {
    return detail::log(options_.alpha) + log_share_ - detail::log(static_cast<double>(cells_));
  }
  double radius_at(unsigned k, double log_a) const noexcept {
    return detail::mixture_radius(static_cast<double>(std::uint64_t{1} << k), options_.sigma, options_.rho_samples,
                                  log_a);
  }
  // An upper bound on the true radius: the factor covers the few ulps by which detail::log and sqrt
  // may fall short of it; a radius that rounded into the subnormal range or to 0 (sigma below about
  // 1e-300) is replaced by 2^-1000, above it.
  static constexpr double conservative(double radius) noexcept {
    const double padded = radius * (1.0 + 0x1p-40);
    return padded > 0x1p-1000 ? padded : 0x1p-1000;
  }
  // The smallest Value >= x, for x >= 0 (conservative: a threshold never rounds below the
  // boundary), or a Value the detector does not accept if it has none; in two halves, which the
  // window tables' job runs as separate steps (detail/window_table_steps.hpp). A fixed Value takes
  // the ceiling of its scaled raw value directly, two double operations a half (from_double's
  // rounding to nearest and a check after it take eight); x >= 0, so the truncation is the floor.
  struct rounding {
    double x = 0.0;  // x (a fixed Value's scaled: x * 2^F)
    Value v{};       // x rounded to nearest (floating), then the result
    bool fits = false;
  };
  static void round_up_begin(rounding& r, double x) noexcept {
    if constexpr (is_fixed_v<Value>) {
      r.x = x * static_cast<double>(std::uint64_t{1} << Value::frac_bits);  // exact: a power of two
      r.fits = r.x < static_cast<double>(Value::raw_max);                   // (false for infinity)
    } else {
      r.x = x;
      r.v = traits::from_double(x);
    }
  }
  static void round_up_end(rounding& r) noexcept {
    if constexpr (is_fixed_v<Value>) {
      if (!r.fits) {
        r.v = traits::nan();
        return;
      }
      const auto floor = static_cast<std::int32_t>(r.x);
      const std::int32_t ceiling = static_cast<double>(floor) < r.x ? floor + 1 : floor;  // <= raw_max
      r.v = Value::from_raw(static_cast<typename Value::storage_type>(ceiling));
    } else if (traits::accepts(r.v) && traits::to_double(r.v) < r.x) {
      r.v = detail::next_up(r.v);  // rounded down (x > 0 here: thresholds are xi + r with r > 0)
    }
  }
  static Value round_up(double x) noexcept {
    rounding r;
    round_up_begin(r, x);
    round_up_end(r);
    return r.v;
  }

  bool configured() const noexcept { return cells_ != 0; }
  // xi + r for a radius already padded (conservative), in double and never below the true sum.
  double limit_of(double r) const noexcept {
    double limit = xi_ + r;
    if (detail::is_finite(limit) && limit - xi_ < r) limit = detail::next_up(limit);  // xi + r rounded down
    return limit;
  }
  // Bucket k's threshold, its limit (limit_of) rounded up to Value; false (and nothing stored) if
  // Value cannot hold it or it exceeds largest_threshold().
  bool store(unsigned k, Value v) noexcept {
    if (!traits::accepts(v) || traits::largest_threshold() < v) return false;
    thresholds_[k] = v;
    first_testable_ = k;
    return true;
  }

  // Every member starts at zero, so that a detector in static storage lands in .bss: unconfigured
  // (cells_ == 0), the table is never consulted (a detector accepts no sample before configure).
  Value thresholds_[buckets]{};
  unsigned first_testable_ = 0;
  double xi_ = 0.0, log_share_ = 0.0;  // log_share_: the log of the share of alpha the table spends
  options options_{0.0, 0.0, 0.0};
  std::size_t cells_ = 0;
};

BDD_NAMESPACE_END

#endif  // BDD_THRESHOLD_HPP
