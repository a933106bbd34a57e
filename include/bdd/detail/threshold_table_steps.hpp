// SPDX-License-Identifier: MIT
// bdd/detail/threshold_table_steps.hpp -- sequential_threshold's table (threshold.hpp), built a
// bounded step at a time: the epoch detector prepares the next window's table over the samples
// before it opens, and begin_epoch() runs the same steps to the end, so both give the same bits.
#ifndef BDD_DETAIL_THRESHOLD_TABLE_STEPS_HPP
#define BDD_DETAIL_THRESHOLD_TABLE_STEPS_HPP

#include <cstdint>

#include "bdd/config.hpp"
#include "bdd/detail/float_bits.hpp"
#include "bdd/detail/math.hpp"
#include "bdd/numeric.hpp"

BDD_NAMESPACE_BEGIN

template <typename Value>
class sequential_threshold;  // threshold.hpp

namespace detail {

/// begin_epoch() one step at a time, for a table not in use meanwhile (the epoch detector builds
/// its next window's over the samples of the current one): start(), then step() until done().
/// A step is half a term of a log series, half an iteration of a square root, or the few
/// operations that join them -- at most one double division, or a handful of other double
/// operations -- so its cost is bounded and small; begin_epoch() runs the same steps, so the table is the same bit
/// for bit. Per bucket k, from 31 down:
///     r(2^k) = sigma * (sqrt(2^k + rho) * sqrt(L) / 2^k),  L = log(1 + 2^k / rho) - 2 log a
/// (mixture_radius), with log a = log alpha + log share - log cells once per table.
template <typename Value>
class threshold_table_steps {
  using threshold = sequential_threshold<Value>;
  using invariants = typename threshold::invariants;
  using traits = numeric_traits<Value>;
  static constexpr unsigned buckets = threshold::buckets;
  // A log takes a step to start (its argument's reduction holds a division), its terms, and one to
  // take its result; a square root its iterations and one more.
  static constexpr unsigned log_calls = detail::log_steps::steps + 2;
  static constexpr unsigned sqrt_calls = detail::sqrt_steps::steps + 1;

 public:
  /// step() calls from start() or start_window() to done(), at most: the window's share (two),
  /// three logs, then per bucket one step to begin it, at most two logs, two square roots (the
  /// second's last step forms the radius), the limit xi + r padded, its rounding (two) and its
  /// store.
  static constexpr unsigned max_steps = 2 + 3 * log_calls + buckets * (5 + 2 * log_calls + 2 * sqrt_calls);
  /// The same for a job reading ready invariants: the window's share (two), its log and log a,
  /// then per bucket two steps to begin it, one square root (its last step the radius), the limit,
  /// its rounding (two), the store. (Such a
  /// job never needs a bucket the invariants lack: a later window's thresholds are larger, so its
  /// table ends no lower than the first window's, which filled them.)
  static constexpr unsigned max_read_steps = 2 + log_calls + 1 + buckets * (2 + sqrt_calls + 4);

  /// `shared`: nullptr, or the invariants this job fills (not ready) or reads (ready); every
  /// step() of the job must be given the same.
  void start(threshold& t, double alpha_share, const invariants* shared = nullptr) noexcept {
    t.alpha_share_ = alpha_share;
    t.first_testable_ = buckets;
    reading_ = shared != nullptr && shared->ready;
    begin_table(t, shared);
  }
  /// start() for the epoch detector's window n: the share epoch_window_share(n), formed by the first
  /// two steps (n (n + 1), then its reciprocal), not by the caller (whose call restarts a window).
  void start_window(threshold& t, double n, const invariants* shared) noexcept {
    t.first_testable_ = buckets;
    reading_ = shared != nullptr && shared->ready;
    argument_ = n;  // (no log runs before the share is formed: the window number waits here)
    phase_ = phase::window_product;
  }
  bool done() const noexcept { return phase_ == phase::done; }
  void step(threshold& t, invariants* shared = nullptr) noexcept {
    if (running_log() && !log_.done()) return log_.step();
    if (running_sqrt() && !sqrt_.done()) return sqrt_.step();
    invariants* const filling = reading_ ? nullptr : shared;
    switch (phase_) {
      case phase::window_product:  // epoch_window_share(n) in two steps, the same operations
        argument_ = argument_ * (argument_ + 1.0);
        phase_ = phase::window_share;
        return;
      case phase::window_share:
        t.alpha_share_ = 1.0 / argument_;
        return begin_table(t, shared);
      case phase::log_start:
        log_ = detail::log_steps(argument_);
        phase_ = then_;
        return;
      case phase::log_alpha:
        log_sum_ = log_.result();
        if (filling != nullptr) filling->log_alpha = log_sum_;
        return begin_log(t.alpha_share_, phase::log_share);
      case phase::log_share:
        log_sum_ += log_.result();
        if (reading_) {
          phase_ = phase::level;  // log a in a step of its own: the log's result is this one's work
          return;
        }
        return begin_log(static_cast<double>(t.cells_), phase::log_cells);
      case phase::level:
        log_a_ = log_sum_ - shared->log_cells;
        bucket_ = buckets;
        phase_ = phase::bucket;
        return;
      case phase::log_cells:
        if (filling != nullptr) filling->log_cells = log_.result();
        log_a_ = log_sum_ - log_.result();
        bucket_ = buckets;
        phase_ = phase::bucket;
        return;
      case phase::bucket: {
        --bucket_;                                              // >= 1 here: the store of bucket 0 ends the table
        if (reading_ && bucket_ + shared->filled >= buckets) {  // the window's own term only
          growth_ = shared->growth[bucket_];
          root_of_count_ = shared->root_of_count[bucket_];
          phase_ = phase::level_root;  // its root begun in a step of its own
          return;
        }
        count_ = static_cast<double>(std::uint64_t{1} << bucket_);
        const double ratio = count_ / t.options_.rho_samples;
        // as mixture_radius: log(1 + T/rho) while T/rho is finite, else log T - log rho
        if (detail::is_finite(ratio)) return begin_log(1.0 + ratio, phase::growth);
        return begin_log(count_, phase::log_count);
      }
      case phase::growth:
        growth_ = log_.result();
        return roots(t);
      case phase::log_count:
        growth_ = log_.result();
        return begin_log(t.options_.rho_samples, phase::log_rho);
      case phase::log_rho:
        growth_ -= log_.result();
        return roots(t);
      case phase::root_of_count:
        root_of_count_ = sqrt_.result();
        if (filling != nullptr) {
          filling->growth[bucket_] = growth_;
          filling->root_of_count[bucket_] = root_of_count_;
          filling->filled = buckets - bucket_;
        }
        return root_of_level();
      case phase::level_root:
        return root_of_level();
      case phase::root_of_level:  // r = sigma * (root_of_count * root_of_level / 2^k)
        // (/ 2^k as * 2^-k: both are the exact quotient rounded once, the same double; no division)
        radius_ = t.options_.sigma *
                  (root_of_count_ * sqrt_.result() * detail::double_of(std::uint64_t{1023u - bucket_} << 52));
        phase_ = phase::limit;
        return;
      // r padded and xi + r, its rounding up to Value (two), the store: four steps
      case phase::limit:
        radius_ = t.limit_of(threshold::conservative(radius_));
        phase_ = phase::round;
        return;
      case phase::round:
        rounded_ = traits::from_double(radius_);
        phase_ = phase::round_check;
        return;
      case phase::round_check:
        rounded_ = threshold::round_up_from(rounded_, radius_);
        phase_ = phase::store;
        return;
      case phase::store:
        // r grows toward small T: once a bucket has no threshold, no lower one has
        phase_ = t.store(bucket_, rounded_) && bucket_ > 0 ? phase::bucket : phase::done;
        if (phase_ == phase::done && filling != nullptr) filling->ready = true;
        return;
      case phase::done:
        return;
    }
  }

 private:
  enum class phase : unsigned char {
    done,  // 0: a job in static storage is idle
    window_product,
    window_share,
    log_start,
    log_alpha,
    log_share,
    level,
    log_cells,
    bucket,
    growth,
    log_count,
    log_rho,
    root_of_count,
    level_root,
    root_of_level,
    limit,
    round,
    round_check,
    store
  };
  bool running_log() const noexcept {
    return phase_ == phase::log_alpha || phase_ == phase::log_share || phase_ == phase::log_cells ||
           phase_ == phase::growth || phase_ == phase::log_count || phase_ == phase::log_rho;
  }
  bool running_sqrt() const noexcept { return phase_ == phase::root_of_count || phase_ == phase::root_of_level; }
  // The next step starts log(x); once it is done, phase `then` takes its result.
  void begin_log(double x, phase then) noexcept {
    argument_ = x;
    then_ = then;
    phase_ = phase::log_start;
  }
  // The share is set: the table's first log (the share's own, with ready invariants).
  void begin_table(const threshold& t, const invariants* shared) noexcept {
    if (reading_) {
      log_sum_ = shared->log_alpha;
      return begin_log(t.alpha_share_, phase::log_share);
    }
    begin_log(t.options_.alpha, phase::log_alpha);
  }
  void roots(const threshold& t) noexcept {
    sqrt_ = detail::sqrt_steps(count_ + t.options_.rho_samples);
    phase_ = phase::root_of_count;
  }
  void root_of_level() noexcept {
    sqrt_ = detail::sqrt_steps(growth_ - 2.0 * log_a_);
    phase_ = phase::root_of_level;
  }

  detail::log_steps log_{};
  detail::sqrt_steps sqrt_{};
  double argument_ = 0.0, log_sum_ = 0.0, log_a_ = 0.0, count_ = 0.0, growth_ = 0.0, root_of_count_ = 0.0;
  double radius_ = 0.0;
  Value rounded_{};
  unsigned bucket_ = 0;
  phase phase_ = phase::done, then_ = phase::done;
  bool reading_ = false;  // reads ready invariants (else computes every term, filling any given)
};

}  // namespace detail
BDD_NAMESPACE_END

#endif  // BDD_DETAIL_THRESHOLD_TABLE_STEPS_HPP
