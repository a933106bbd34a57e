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
// sqrt(log n)) over a long deployment.
//
// Cost: every update() is O(1), the restarts included. It validates once and accumulates into both
// banks; a third bank is prepared meanwhile for the next window -- ceil(S*A / W) of its cells
// cleared and at most ceil(max_steps / W) steps of its threshold table per sample
// (detail/window_table_steps.hpp: at most two double operations a step, never a division), so
// that a restart only swaps it in. The terms all windows share are computed once, at
// configuration: a window's table is then one log and a square root per bucket its bank can reach.
// Memory: one detector (its tables, a bank, the refusal counts) plus two banks on the same tables,
// the table's job and those shared terms.
#ifndef BDD_EPOCH_DETECTOR_HPP
#define BDD_EPOCH_DETECTOR_HPP

#include <cstddef>
#include <cstdint>

#include "bdd/config.hpp"
#include "bdd/detail/window_table_steps.hpp"
#include "bdd/detector.hpp"
#include "bdd/extents.hpp"
#include "bdd/status.hpp"
#include "bdd/threshold.hpp"

BDD_NAMESPACE_BEGIN

template <std::size_t Cells, typename Value>
class deviation_epoch_detector;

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

/// States and Actions: the shape, or both dynamic_extent for a shape given at run time with
/// caller-owned storage (init(); extents.hpp; the alias dynamic_epoch_detector below).
template <std::size_t States, std::size_t Actions, typename Value>
class epoch_detector {
 public:
  using detector_type = detector<States, Actions, Value, sequential_threshold<Value>>;
  using value_type = Value;
  static constexpr bool dynamic = detector_type::dynamic;
  static constexpr std::size_t states = States, actions = Actions;
  static constexpr std::size_t cells = detector_type::cells;  ///< dynamic_extent for a run-time shape
  template <typename T>
  using matrix = typename detector_type::template matrix<T>;
  template <typename T>
  using vector = typename detector_type::template vector<T>;

  std::size_t state_count() const noexcept { return primary_.state_count(); }
  std::size_t action_count() const noexcept { return primary_.action_count(); }
  std::size_t cell_count() const noexcept { return primary_.cell_count(); }
  /// The longest window W configure takes: no bank's 2W samples can fill a visit counter.
  static constexpr std::uint64_t max_epoch_length = detector_type::max_visits / 2;

  /// The bytes of caller storage a run-time epoch detector of this shape needs (0 for a shape it
  /// does not take): a detector's and two more banks of cells.
  template <bool D = dynamic, typename = std::enable_if_t<D>>
  static constexpr std::size_t storage_bytes(std::size_t n_states, std::size_t n_actions,
                                             table_storage tables = table_storage::in_buffer) noexcept {
    if (!detail::extents<dynamic_extent, dynamic_extent>::valid(n_states, n_actions)) return 0;
    detail::storage_layout layout;
    lay_out(layout, n_states, n_actions, tables, nullptr);
    return layout.used();
  }
  /// Gives a run-time epoch detector its shape and storage, as detector::init() does; borrowed
  /// tables (table_storage::borrowed) are then lent by configure_from_tables (floating point) or
  /// configure_from_raw (fixed point), as for a detector.
  template <bool D = dynamic, typename = std::enable_if_t<D>>
  storage_status init(std::size_t n_states, std::size_t n_actions, void* storage, std::size_t bytes,
                      table_storage tables = table_storage::in_buffer) noexcept {
    const storage_status s =
        detail::check_storage(detail::extents<dynamic_extent, dynamic_extent>::valid(n_states, n_actions), storage,
                              bytes, storage_bytes(n_states, n_actions, tables));
    if (s != storage_status::ok) return s;
    detail::storage_layout layout{static_cast<unsigned char*>(storage)};
    lay_out(layout, n_states, n_actions, tables, this);
    primary_.set(n_states, n_actions);
    primary_.unconfigure();
    for (bank_type& b : spare_) {
      b.threshold = sequential_threshold<Value>{};
      b.alarm = {};
      b.clock.set(0, bank_type::never, bank_type::never, 0);
    }
    for (auto& w : window_of_) w = 0;
    epoch_length_ = windows_started_ = 0;
    until_restart_ = 0;
    clear_per_sample_ = steps_per_sample_ = cleared_ = 0;
    preparing_ = false;
    for (auto& at : bank_at_) at = 0;
    next_bank_ = 0;
    alarm_ = {};
    job_ = {};
    return storage_status::ok;
  }

  /// Configures both banks; epoch_length is W, 1 <= W <= max_visits / 2 (so that no bank's window of
  /// 2W samples can fill a visit counter; else bad_epoch_length, tested first). Validates everything
  /// first. Fails closed: thresholds grow with the window number n, so the options are refused
  /// (bad_threshold_options) unless a cell can alarm within 2W visits even in the last window a
  /// deployment can reach (n = 2^64). A run-time shape before init() refuses with not_configured, a
  /// null table with bad_q_table.
  status configure_from_double(matrix<double> q_hat, double gamma, double epsilon_bar, std::uint64_t epoch_length,
                               const sequential_options& options) noexcept {
    return configure_epoch(epoch_length, [&](auto last_window_alarms) {
      if (const status s = primary_.unreadable(q_hat); s != status::ok) return s;
      return primary_.configure_in_double(primary_.entries(q_hat), gamma, epsilon_bar, 0, options, last_window_alarms);
    });
  }
  /// The same from tables already rounded to Value (Q-hat, gamma * V-hat, the bound xi), as
  /// detector::configure_from_tables.
  status configure_from_tables(matrix<Value> q_hat, vector<Value> discounted_value, Value bound,
                               std::uint64_t epoch_length, const sequential_options& options) noexcept {
    return configure_epoch(epoch_length, [&](auto last_window_alarms) {
      if (const status s = primary_.unreadable(q_hat, discounted_value); s != status::ok) return s;
      return primary_.configure_in_tables(
          primary_.entries(q_hat), [&](std::size_t k) { return discounted_value[k]; }, bound, 0, options,
          last_window_alarms, primary_.borrowable(q_hat, discounted_value));
    });
  }
  /// The same from the raw tables of a fixed-point Value (bdd-sim train's q_hat_q16_16,
  /// discounted_value_q16_16 and bound_q16_16 for bdd::q16_16), as detector::configure_from_raw.
  template <typename Raw, typename V = Value, typename = std::enable_if_t<is_fixed_v<V>>>
  status configure_from_raw(matrix<Raw> q_hat, vector<Raw> discounted_value, Raw bound, std::uint64_t epoch_length,
                            const sequential_options& options) noexcept {
    static_assert(std::is_same_v<Raw, typename V::storage_type>, "raw values of the detector's own fixed type");
    return configure_epoch(epoch_length, [&](auto last_window_alarms) {
      if (const status s = primary_.unreadable(q_hat, discounted_value); s != status::ok) return s;
      const auto raw = primary_.entries(q_hat);
      return primary_.configure_in_tables([&](std::size_t k, std::size_t j) { return V::from_raw(raw(k, j)); },
                                          [&](std::size_t k) { return V::from_raw(discounted_value[k]); },
                                          V::from_raw(bound), 0, options, last_window_alarms,
                                          primary_.borrowable(q_hat, discounted_value));
    });
  }

  /// Validates once (the primary detector's tests, in its order, and its refusal counts), feeds both
  /// banks and prepares the next window's bank a step further.
  status update(std::size_t x, std::size_t u, Value r, std::size_t x_next) noexcept {
    if (BDD_UNLIKELY(x >= state_count())) return primary_.reject(status::bad_state);
    if (BDD_UNLIKELY(u >= action_count())) return primary_.reject(status::bad_action);
    if (BDD_UNLIKELY(x_next >= state_count())) return primary_.reject(status::bad_next_state);
    if (BDD_UNLIKELY(!traits::accepts(r))) return primary_.reject(traits::classify_rejected(r));
    // The countdown to the next restart is 1..W once configured and 0 before: one 32-bit test.
    const std::uint32_t left = until_restart_;
    if (BDD_UNLIKELY(left == 0)) return primary_.reject(status::not_configured);
    // Counted first, so that an alarm raised by this sample records it (samples() reads the countdown).
    until_restart_ = left - 1;
    // A bank holds at most 2W <= max_visits samples (W <= max_visits / 2): no counter can be full.
    const std::size_t i = x * action_count() + u;
    // Bank 1 first: where both banks cross on one sample the epoch records bank 1's crossing (the
    // later window's), and bank 0's raising then finds the epoch's alarm raised. No test of the
    // banks' flags on the way: a bank raises the epoch's alarm itself, in its cold path.
    const auto term = primary_.term(i, r, x_next);  // formed once for both
    feed(1, i, term);
    feed(0, i, term);
    if (BDD_UNLIKELY(preparing_)) prepare_spare();
    // bank 1 restarts first at W, then every 2W; bank 0 at 2W, 4W, ... (a countdown: no division)
    if (BDD_UNLIKELY(left == 1)) {
      start_window(next_bank_);
      next_bank_ ^= 1u;
      until_restart_ = static_cast<std::uint32_t>(epoch_length_);
    }
    return status::ok;
  }

  /// Clears every bank, the windows, the alarm and the refusal counts; keeps the configuration (the
  /// tables and W): the detector continues as one configured afresh would. Not per-sample work: the
  /// three banks' cells and the first windows' tables (in double), as configure does.
  void reset() noexcept {
    primary_.reset();
    if (configured()) begin_stream(epoch_length_);
  }

  bool configured() const noexcept { return until_restart_ != 0; }
  /// ok once configured; before, not_configured, or why the last configure was refused (as
  /// detector::configuration(); a refusal keeps an earlier configuration, and ok with it).
  status configuration() const noexcept {
    if (configured()) return status::ok;
    return primary_.refusal_ == status::ok ? status::not_configured : primary_.refusal_;
  }
  /// The latched alarm; true too while not configured (fail closed, as detector::breached()).
  bool breached() const noexcept { return alarm_.raised || epoch_length_ == 0; }
  /// What the latch recorded (O(1): the update that raised it left the mean, one division, to here).
  epoch_alarm_record<Value> alarm() const noexcept { return primary_.completed(alarm_); }
  /// The verdict of the bank that has run longer (it covers between W and 2W samples once t >= W).
  verdict<Value> check() const noexcept {
    verdict<Value> v = primary_.check_bank(bank(older()));
    v.breach = v.breach || !configured();  // fail closed, as breached()
    return v;
  }
  /// D/T and T of a cell in that bank.
  Value mean(std::size_t x, std::size_t u) const noexcept {
    return primary_.in_range(x, u) ? primary_.mean_in(bank(older()), x * action_count() + u) : traits::nan();
  }
  std::uint32_t visits(std::size_t x, std::size_t u) const noexcept {
    return primary_.in_range(x, u) ? bank(older()).visits[x * action_count() + u] : 0;
  }
  std::uint64_t bank_samples(unsigned b) const noexcept { return bank(b).samples(); }
  const sequential_threshold<Value>& bank_threshold(unsigned b) const noexcept { return bank(b).threshold; }
  /// The samples accepted since configuration (or reset): the windows opened so far and the
  /// countdown to the next give it (W samples between restarts), so update() counts it once. Exact
  /// inside update() too, where an alarm records it: in a window's last sample the countdown reads 0
  /// (not configured() then, but windows_started_ >= 2 still says it is) and this gives (n - 1) W.
  std::uint64_t samples() const noexcept {
    return windows_started_ < 2 ? 0 : (windows_started_ - 2) * epoch_length_ + (epoch_length_ - until_restart_);
  }
  std::uint64_t epoch_length() const noexcept { return epoch_length_; }
  std::uint64_t windows_started() const noexcept { return windows_started_; }
  std::uint32_t rejections(status reason) const noexcept { return primary_.rejections(reason); }

 private:
  template <std::size_t, typename>
  friend class deviation_epoch_detector;  // deviation_epoch_detector.hpp: this detector over one state, fed r = d
  friend struct detail::epoch_snapshot;
  using traits = numeric_traits<Value>;
  using bank_type = typename detector_type::bank_type;
  using table_job = detail::window_table_steps<Value>;
  // The storage of a run-time shape: the primary detector's, then the two spare banks' cells.
  static constexpr void lay_out(detail::storage_layout& layout, std::size_t n_states, std::size_t n_actions,
                                table_storage tables, epoch_detector* e) noexcept {
    detector_type::lay_out(layout, n_states, n_actions, tables, e != nullptr ? &e->primary_ : nullptr,
                           e != nullptr ? &e->primary_.bank_ : nullptr);
    for (unsigned b = 0; b < 2; ++b) {
      detector_type::lay_out_bank(layout, n_states * n_actions, e != nullptr ? &e->spare_[b] : nullptr);
    }
  }

  // Both configure paths: W checked first, then `configure(accept)` -- the primary detector's
  // validation and writing, with `accept` its last check, the last window's table, which runs before
  // anything is written (no second detector on the stack) -- then the banks and windows.
  template <typename Configure>
  status configure_epoch(std::uint64_t epoch_length, Configure configure) noexcept {
    if (epoch_length == 0 || epoch_length > max_epoch_length) return primary_.record(status::bad_epoch_length);
    const auto last_window_alarms = [epoch_length](const sequential_threshold<Value>& first) {
      // the top bucket of window 2^64, computed as every window's is
      sequential_threshold<Value> last_window = first;
      table_job::build_bucket(last_window, 0x1p64, top_bucket(epoch_length));
      return last_window.alarms_within(2 * epoch_length) ? status::ok : status::bad_threshold_options;
    };
    if (const status s = configure(last_window_alarms); s != status::ok) return primary_.record(s);
    begin_stream(epoch_length);
    return status::ok;  // configuration() reads the refusal only while unconfigured
  }
  // The state of a stream's first sample: three empty banks, windows 1 and 2 open, window 3's bank
  // prepared, no alarm (after a configuration, or a reset). Inlined into both: out of line, its
  // frame would stack on configure's validation frame (the stack table of docs/cost.md).
  [[gnu::always_inline]] void begin_stream(std::uint64_t epoch_length) noexcept {
    for (bank_type& b : spare_) {
      b.threshold = primary_.bank_.threshold;
      primary_.restart(b);
    }
    for (unsigned b = 0; b < 3; ++b) bank_at_[b] = distance_to(physical(b));
    epoch_length_ = epoch_length;
    windows_started_ = 0;
    alarm_ = {};
    // What a sample does for the next window: all of it within the W samples before it opens.
    clear_per_sample_ = static_cast<std::size_t>((cell_count() + epoch_length - 1) / epoch_length);  // <= cells
    const unsigned top = top_bucket(epoch_length);
    steps_per_sample_ = static_cast<std::size_t>((table_job::max_steps(top) + epoch_length - 1) / epoch_length);
    table_job::fill(terms_, primary_.bank_.threshold);
    for (unsigned b = 0; b < 2; ++b) {
      ++windows_started_;
      window_of_[b] = windows_started_;
      build_window(bank(b).threshold, windows_started_);
    }
    prepare_spare_from_scratch();
    next_bank_ = 1;
    until_restart_ = static_cast<std::uint32_t>(epoch_length);  // W <= max_visits / 2 < 2^32
  }

  // Whether an object of `bytes` bytes keeps every distance within it in 32 bits (bank_at_).
  static constexpr bool fits_32_bits(std::size_t bytes) noexcept {
    return (static_cast<std::uint64_t>(bytes) >> 32) == 0;  // (a comparison with 2^32 - 1 warns on 32-bit cores)
  }
  // Bank b: 0 and 1 are the two windows' banks, 2 the next window's, being prepared. Three banks in
  // fixed places (the primary detector's and two more), which rotate through the roles: a role's
  // bank is held as its distance in bytes from the primary's, so that finding it is one load and an
  // add on the sample path, and the object stays copyable (no pointer into itself). Zero, the
  // primary's bank, until configured. (Both operands of ?: are lvalues of bank_type: the result is
  // one of them, not a temporary, as cppcheck's returnTempReference supposes.)
  // cppcheck-suppress returnTempReference
  bank_type& physical(unsigned p) noexcept { return p == 0 ? primary_.bank_ : spare_[p - 1]; }
  std::uint32_t distance_to(const bank_type& b) const noexcept {
    // (In a member function the class is complete. A run-time shape's object holds pointers only.)
    static_assert(fits_32_bits(sizeof(epoch_detector)), "a bank's distance from the primary's is 32 bits");
    return static_cast<std::uint32_t>(reinterpret_cast<const unsigned char*>(&b) -
                                      reinterpret_cast<const unsigned char*>(&primary_.bank_));
  }
  const bank_type& bank(unsigned b) const noexcept {
    return *reinterpret_cast<const bank_type*>(reinterpret_cast<const unsigned char*>(&primary_.bank_) + bank_at_[b]);
  }
  bank_type& bank(unsigned b) noexcept {
    return *reinterpret_cast<bank_type*>(reinterpret_cast<unsigned char*>(&primary_.bank_) + bank_at_[b]);
  }
  unsigned older() const noexcept { return bank(0).samples() >= bank(1).samples() ? 0u : 1u; }

  // Bank b's window ends: the prepared bank, its cells clear and its table built, takes its place.
  void start_window(unsigned b) noexcept {
    const std::uint32_t retired = bank_at_[b];
    bank_at_[b] = bank_at_[2];
    bank_at_[2] = retired;
    ++windows_started_;
    window_of_[b] = windows_started_;
    bank(b).alarm = {};
    primary_.resume(bank(b), 0);
    start_preparing();
  }
  // The retired bank becomes the next window's: clearing from its first cell, its table from the start.
  void start_preparing() noexcept {
    cleared_ = 0;
    preparing_ = true;
    job_.start(bank(2).threshold, static_cast<double>(windows_started_ + 1), top_bucket(epoch_length_), 0, terms_.base);
  }
  // One sample's share of the preparation (O(1): fixed counts of cells and steps), while it lasts.
  void prepare_spare() noexcept {
    bank_type& next = bank(2);
    for (std::size_t k = 0; k < clear_per_sample_ && cleared_ < cell_count(); ++k, ++cleared_) {
      next.sums[cleared_] = typename detector_type::accumulator_type{};
      next.visits[cleared_] = 0;
    }
    for (std::size_t k = 0; k < steps_per_sample_ && !job_.done(); ++k) {
      job_.step(next.threshold, terms_.growth, terms_.scale);
    }
    preparing_ = cleared_ < cell_count() || !job_.done();
  }
  // The whole preparation at once (configuration, a restored snapshot): the W samples' shares a
  // window has for it, and no more. begin_stream's two ceilings make W shares enough (W *
  // clear_per_sample_ >= cells, W * steps_per_sample_ >= max_steps); the bound keeps the loop
  // finite even if they did not, so that an unfinished table shows as a wrong one, not as a hang.
  void prepare_spare_from_scratch() noexcept {
    start_preparing();
    for (std::uint64_t share = 0; share < epoch_length_ && preparing_; ++share) prepare_spare();
  }
  // Window n's table at once (configuration, a reset, a restored snapshot): the steps a window's
  // preparation spreads over W samples, so that the bits are the same.
  void build_window(sequential_threshold<Value>& t, std::uint64_t n) const noexcept {
    table_job::build(t, static_cast<double>(n), top_bucket(epoch_length_), 0, table_job::view(terms_));
  }
  // The highest bucket a window's bank reaches: that of 2W, its most samples (2W <= max_visits).
  static constexpr unsigned top_bucket(std::uint64_t epoch_length) noexcept {
    return detail::highest_bit(static_cast<std::uint32_t>(2 * epoch_length));
  }
  // One bank's share of a sample: the sum, and its latch's test of the updated cell (sequential
  // mode: every sample of a bank whose alarm has not been raised). Inlined into update() on every
  // core (GCC leaves it out of line on ARMv6-M, where the two calls cost 20 instructions more).
  [[gnu::always_inline]] void feed(unsigned b, std::size_t i, const typename detector_type::term_type& term) noexcept {
    bank_type& target = bank(b);
    primary_.add_term_to_cell(target, i, term);
    if (target.clock.count_sample() && primary_.crosses(target, i)) raise_in(b, target, i);
  }
  // A bank's latch raised, and the epoch's with it unless an earlier crossing raised that.
  BDD_COLD void raise_in(unsigned b, bank_type& target, std::size_t i) noexcept {
    (void)primary_.raise_alarm(target, i);
    if (!alarm_.raised) raise(b);
  }
  // The epoch's record from the bank's, its mean and cell left to alarm() as the bank left them.
  BDD_COLD void raise(unsigned b) noexcept {
    const auto& a = bank(b).alarm;
    alarm_.raised = true;
    alarm_.sample = samples();
    alarm_.window = window_of_[b];
    alarm_.bank = b;
    alarm_.sign = a.sign;
    alarm_.threshold = a.threshold;
    alarm_.crossing.copy_from(a.crossing);
  }

  detector_type primary_{};  // the tables (Q-hat, gamma * V-hat, xi), a bank and the refusal counts
  bank_type spare_[2]{};     // two more banks on the primary's tables
  std::uint64_t window_of_[2]{};
  // All zero until configured (a static epoch detector lands in .bss); update() refuses every
  // sample before that, so the countdown is never taken.
  std::uint64_t epoch_length_ = 0, windows_started_ = 0;
  std::size_t clear_per_sample_ = 0, steps_per_sample_ = 0;
  std::size_t cleared_ = 0;  // the next window's bank's cells below this are clear
  // Samples to the next restart: W down to 1, 0 until configured (the configured test itself).
  std::uint32_t until_restart_ = 0;
  std::uint32_t bank_at_[3]{};  // each role's bank: its distance in bytes from the primary's
  bool preparing_ = false;      // the next window's bank is not ready yet (prepare_spare has work)
  unsigned next_bank_ = 0;
  detail::latched_alarm<epoch_alarm_record<Value>, typename detector_type::accumulator_type> alarm_{};
  table_job job_{};
  // The terms every window's table shares: computed once per configuration, so that a window's
  // table costs its own log and a square root per bucket.
  typename table_job::terms terms_{};
};

/// An epoch detector whose shape is given at run time, on caller-owned storage (init()).
template <typename Value>
using dynamic_epoch_detector = epoch_detector<dynamic_extent, dynamic_extent, Value>;

BDD_NAMESPACE_END

#endif  // BDD_EPOCH_DETECTOR_HPP
