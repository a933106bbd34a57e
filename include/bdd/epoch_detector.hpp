// SPDX-License-Identifier: MIT
// bdd/epoch_detector.hpp -- bounded detection delay for late and intermittent attacks.
//
// With cumulative means, an attack that starts after a long clean period is diluted by everything
// before it (the asynchronous and intermittent cases of the paper's Theorems 8 and 9): its drift
// p~ (r + gamma v) enters the mean with weight (t_c - t_L) / t_c. The epoch detector keeps two banks
// of accumulators -- two sequential-mode detectors -- restarted in turn so that each covers a window
// of 2W samples and the windows overlap by W: bank 0 restarts at t = 0, 2W, 4W, ..., bank 1 at
// W, 3W, 5W, ... Whatever the attack's start t_s, a bank restarts within W samples after it and then
// sees nothing but attacked samples, so the delay is bounded by W plus the time a fresh sequential
// detector needs for that drift -- independent of t_s.
//
// False alarms: the n-th window (counting the restarts of both banks in order, n = 1, 2, ...) is
// tested at level alpha / (n (n + 1)); these sum to alpha, so P(any false alarm, ever) <= alpha under
// the sequential mode's assumptions (threshold.hpp). Thresholds therefore grow slowly (like
// sqrt(log n)) over a long deployment; rebuilding a bank's table costs 32 log/sqrt evaluations in
// double once per W samples.
//
// Cost: update() validates once and accumulates into both banks (O(1)); every W samples one bank
// is reset (O(S*A)). Memory: one detector (its tables, bank 0, the refusal counts) plus a second
// bank on the same tables -- less than two detectors.
#ifndef BDD_EPOCH_DETECTOR_HPP
#define BDD_EPOCH_DETECTOR_HPP

#include <cstddef>
#include <cstdint>

#include "bdd/config.hpp"
#include "bdd/detector.hpp"
#include "bdd/status.hpp"
#include "bdd/threshold.hpp"

namespace bdd {

template <typename Value>
struct epoch_alarm_record {
  bool raised = false;
  std::uint64_t sample = 0;  ///< samples since configuration when it fired
  std::uint64_t window = 0;  ///< which window (n above) crossed its threshold
  unsigned bank = 0;
  std::size_t x = 0, u = 0;  ///< read only when raised (all fields are zero until then)
  int sign = 0;
  Value statistic{}, threshold{};
};

template <std::size_t States, std::size_t Actions, typename Value>
class epoch_detector {
 public:
  using detector_type = detector<States, Actions, Value, sequential_threshold<Value>>;
  using value_type = Value;
  static constexpr std::size_t states = States, actions = Actions;

  /// Configures both banks; epoch_length is W, 1 <= W <= max_visits / 2 (so that no bank's window of
  /// 2W samples can fill a visit counter). Validates everything first. Fails closed: thresholds grow
  /// with the window number n, so the options are refused (bad_threshold_options) unless a cell can
  /// alarm within 2W visits even in the last window a deployment can reach (n = 2^64).
  status configure_from_double(const double (&q_hat)[States][Actions], double gamma, double epsilon_bar,
                               std::uint64_t epoch_length, const sequential_options& options) noexcept {
    if (epoch_length == 0 || epoch_length > detector_type::max_visits / 2) return status::bad_threshold_options;
    detector_type fresh;
    if (const status s = fresh.configure_from_double(q_hat, gamma, epsilon_bar, 0, options); s != status::ok) return s;
    sequential_threshold<Value> last_window = fresh.threshold_policy();
    last_window.begin_epoch(window_share(0x1p64));
    if (!last_window.alarms_within(2 * epoch_length)) return status::bad_threshold_options;
    primary_ = fresh;
    secondary_ = primary_.bank_;
    epoch_length_ = epoch_length;
    samples_ = 0;
    windows_started_ = 0;
    alarm_ = {};
    start_window(0);
    start_window(1);
    next_bank_ = 1;
    until_restart_ = epoch_length;
    return status::ok;
  }

  /// Validates once (the primary detector's tests and refusal counts) and feeds both banks.
  status update(std::size_t x, std::size_t u, Value r, std::size_t x_next) noexcept {
    const status s = primary_.update(x, u, r, x_next);
    if (BDD_UNLIKELY(s != status::ok)) return s;
    BDD_ASSUME(x < States && u < Actions && x_next < States);  // what update() just checked
    // The same sample, already validated; the secondary's counters stay below the cap (W <= max / 2).
    primary_.add_and_count(secondary_, x * Actions + u, r, x_next);
    ++samples_;
    // Until the first alarm this runs every sample: one test of both banks' flags, and the loop only
    // when one has just been raised.
    if (!alarm_.raised && BDD_UNLIKELY(primary_.bank_.alarm.raised || secondary_.alarm.raised)) {
      for (unsigned b = 0; b < 2; ++b) {
        if (bank(b).alarm.raised) raise(b);
      }
    }
    // bank 1 restarts first at W, then every 2W; bank 0 at 2W, 4W, ... (a countdown: no division)
    if (BDD_UNLIKELY(--until_restart_ == 0)) {
      start_window(next_bank_);
      next_bank_ ^= 1u;
      until_restart_ = epoch_length_;
    }
    return status::ok;
  }

  bool breached() const noexcept { return alarm_.raised; }
  const epoch_alarm_record<Value>& alarm() const noexcept { return alarm_; }
  /// The verdict of the bank that has run longer (it covers between W and 2W samples once t >= W).
  verdict<Value> check() const noexcept { return primary_.check_bank(bank(older())); }
  /// D/T and T of a cell in that bank.
  Value mean(std::size_t x, std::size_t u) const noexcept { return primary_.mean_in(bank(older()), x, u); }
  std::uint32_t visits(std::size_t x, std::size_t u) const noexcept {
    return x < States && u < Actions ? bank(older()).visits[x * Actions + u] : 0;
  }
  std::uint64_t bank_samples(unsigned b) const noexcept { return bank(b).samples(); }
  const sequential_threshold<Value>& bank_threshold(unsigned b) const noexcept { return bank(b).threshold; }
  std::uint64_t samples() const noexcept { return samples_; }
  std::uint64_t epoch_length() const noexcept { return epoch_length_; }
  std::uint64_t windows_started() const noexcept { return windows_started_; }
  std::uint32_t rejections(status reason) const noexcept { return primary_.rejections(reason); }

 private:
  friend struct detail::snapshot_access;
  using bank_type = typename detector_type::bank_type;
  const bank_type& bank(unsigned b) const noexcept { return (b & 1u) == 0 ? primary_.bank_ : secondary_; }
  bank_type& bank(unsigned b) noexcept { return (b & 1u) == 0 ? primary_.bank_ : secondary_; }
  unsigned older() const noexcept { return primary_.bank_.samples() >= secondary_.samples() ? 0u : 1u; }

  void start_window(unsigned b) noexcept {
    ++windows_started_;
    window_of_[b] = windows_started_;
    primary_.restart(bank(b));
    bank(b).threshold.begin_epoch(window_share(static_cast<double>(windows_started_)));
  }
  /// Window n's share of alpha, 1 / (n (n + 1)): the shares sum to 1 over n = 1, 2, ...
  static constexpr double window_share(double n) noexcept { return 1.0 / (n * (n + 1.0)); }
  BDD_COLD void raise(unsigned b) noexcept {
    const auto& a = bank(b).alarm;
    alarm_.raised = true;
    alarm_.sample = samples_;
    alarm_.window = window_of_[b];
    alarm_.bank = b;
    alarm_.x = a.x;
    alarm_.u = a.u;
    alarm_.sign = a.sign;
    alarm_.statistic = a.statistic;
    alarm_.threshold = a.threshold;
  }

  detector_type primary_{};  // the tables (Q-hat, gamma * V-hat, xi), bank 0 and the refusal counts
  bank_type secondary_{};    // bank 1, on the primary's tables
  std::uint64_t window_of_[2]{};
  // All zero until configured (a static epoch detector lands in .bss); update() refuses every
  // sample before that, so the countdown is never taken.
  std::uint64_t epoch_length_ = 0, samples_ = 0, windows_started_ = 0, until_restart_ = 0;
  unsigned next_bank_ = 0;
  epoch_alarm_record<Value> alarm_{};
};

}  // namespace bdd

#endif  // BDD_EPOCH_DETECTOR_HPP
