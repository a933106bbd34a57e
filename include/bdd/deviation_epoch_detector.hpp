// SPDX-License-Identifier: MIT
// bdd/deviation_epoch_detector.hpp -- the epoch detector's test for any controller: two sequential
// banks restarted in turn every W samples (epoch_detector.hpp), fed (cell, d).
//
// As bdd::deviation_detector is the deviation core over one row, this is bdd::epoch_detector (whose
// banks are the core's, on a tabular front end) over one state and Cells actions, Q-hat(0, i) = mu_i
// and gamma * V-hat = 0, fed r = d: its banks accumulate
// mu_i - d, the exact negation of d - mu_i, so every decision, window, latch and record is the
// epoch detector's on the stream d - mu_i, the reports giving the sign back. P(any false alarm,
// ever) <= alpha when each cell's d is sigma-sub-Gaussian about mu_i (docs/sequential.md); with
// references from bdd::calibrate, alpha + alpha_c. Numerics and refusals as deviation_detector.hpp.
#ifndef BDD_DEVIATION_EPOCH_DETECTOR_HPP
#define BDD_DEVIATION_EPOCH_DETECTOR_HPP

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "bdd/config.hpp"
#include "bdd/deviation_detector.hpp"
#include "bdd/epoch_detector.hpp"
#include "bdd/extents.hpp"
#include "bdd/fixed.hpp"
#include "bdd/numeric.hpp"
#include "bdd/status.hpp"
#include "bdd/threshold.hpp"
#include "bdd/verdict.hpp"

BDD_NAMESPACE_BEGIN

namespace detail {
struct deviation_snapshot;  // detail/deviation_snapshot.hpp
}  // namespace detail

/// What the latched alarm recorded, with the window and bank that crossed (as epoch_alarm_record).
template <typename Value>
struct deviation_epoch_alarm : deviation_alarm<Value> {
  std::uint64_t window = 0;  ///< which window crossed its threshold
  unsigned bank = 0;
};

/// Cells: the number of cells, or dynamic_extent (dynamic_deviation_epoch_detector below).
template <std::size_t Cells, typename Value>
class deviation_epoch_detector {
  static constexpr bool is_dynamic = Cells == dynamic_extent;
  using engine_type = epoch_detector<is_dynamic ? dynamic_extent : 1, Cells, Value>;
  using traits = numeric_traits<Value>;

 public:
  using value_type = Value;
  using threshold_options = sequential_options;
  static constexpr bool dynamic = is_dynamic;
  static constexpr std::size_t cells = Cells;
  /// The longest window W configure takes (no bank's 2W samples can fill a visit counter).
  static constexpr std::uint64_t max_epoch_length = engine_type::max_epoch_length;
  template <typename T>
  using reference_table = detail::vector_arg<Cells, T>;

  constexpr deviation_epoch_detector() noexcept = default;

  /// The bytes of caller storage init(n_cells, ...) needs (0 for a count it does not take).
  template <bool D = dynamic, typename = std::enable_if_t<D>>
  static constexpr std::size_t storage_bytes(std::size_t n_cells) noexcept {
    return engine_type::storage_bytes(1, n_cells);
  }
  template <bool D = dynamic, typename = std::enable_if_t<D>>
  storage_status init(std::size_t n_cells, void* storage, std::size_t bytes) noexcept {
    return engine_.init(1, n_cells, storage, bytes);
  }

  /// Configures with the bound xi, every reference 0, the window W (1 <= W <= max_epoch_length, else
  /// bad_epoch_length, tested first) and the sequential options; validated as the epoch detector's
  /// configure (bad_bound, bad_threshold_options: a cell must be able to alarm in the last window).
  status configure(Value bound, std::uint64_t epoch_length, const sequential_options& options = {}) noexcept {
    return configure_engine([](std::size_t) { return traits::zero(); }, bound, epoch_length, options);
  }
  /// The bound in double, rounded once (NaN, infinite, negative or too large: bad_bound).
  status configure_from_double(double bound, std::uint64_t epoch_length,
                               const sequential_options& options = {}) noexcept {
    return configure(traits::from_double(bound), epoch_length, options);
  }
  /// With a reference mean per cell (bad_reference for one Value does not accept, or a null pointer).
  status configure_with_reference(reference_table<Value> reference, Value bound, std::uint64_t epoch_length,
                                  const sequential_options& options = {}) noexcept {
    return configure_engine([&](std::size_t i) { return reference[i]; }, bound, epoch_length, options,
                            detail::readable(reference));
  }

  /// From doubles each rounded once to Value (a reference or bound Value does not take is refused).
  status configure_with_reference_from_double(reference_table<double> reference, double bound,
                                              std::uint64_t epoch_length,
                                              const sequential_options& options = {}) noexcept {
    return configure_engine([&](std::size_t i) { return traits::from_double(reference[i]); },
                            traits::from_double(bound), epoch_length, options, detail::readable(reference));
  }
  /// From the raw values of a fixed-point Value: no double arithmetic but the thresholds' own.
  template <typename Raw, typename V = Value, typename = std::enable_if_t<is_fixed_v<V>>>
  status configure_with_reference_from_raw(reference_table<Raw> reference, Raw bound, std::uint64_t epoch_length,
                                           const sequential_options& options = {}) noexcept {
    static_assert(std::is_same_v<Raw, typename V::storage_type>, "raw values of the detector's own fixed type");
    return configure_engine([&](std::size_t i) { return V::from_raw(reference[i]); }, V::from_raw(bound), epoch_length,
                            options, detail::readable(reference));
  }

  /// As deviation_detector::update: the cell (bad_cell), d (deviation_not_finite,
  /// deviation_out_of_range), then not_configured; a refusal changes nothing but its count.
  status update(std::size_t cell, Value deviation) noexcept {
    if constexpr (dynamic) {
      if (BDD_UNLIKELY(cell >= engine_.action_count())) {
        return engine_.primary_.reject(engine_.cell_count() == 0 ? status::not_configured : status::bad_cell);
      }
    }
    return engine_.update(0, cell, deviation, 0);
  }

  /// The verdict of the bank that has run longer; fail closed before configuration.
  deviation_verdict<Value> check() const noexcept {
    const verdict<Value> v = engine_.check();
    return detail::deviation_report(v, reference(v.u));  // (0 for no cell)
  }
  bool breached() const noexcept { return engine_.breached(); }
  deviation_epoch_alarm<Value> alarm() const noexcept {
    const epoch_alarm_record<Value> a = engine_.alarm();
    deviation_epoch_alarm<Value> out;
    detail::deviation_record(out, a, reference(a.u));
    out.window = a.window;
    out.bank = a.bank;
    return out;
  }
  void reset() noexcept { engine_.reset(); }

  bool configured() const noexcept { return engine_.configured(); }
  /// ok once configured; before, not_configured, or why the last configure was refused.
  status configuration() const noexcept { return engine_.configuration(); }
  Value bound() const noexcept { return engine_.primary_.bound(); }
  std::size_t cell_count() const noexcept { return engine_.cell_count(); }
  std::uint64_t samples() const noexcept { return engine_.samples(); }
  std::uint64_t epoch_length() const noexcept { return engine_.epoch_length(); }
  std::uint64_t windows_started() const noexcept { return engine_.windows_started(); }
  Value reference(std::size_t cell) const noexcept { return engine_.primary_.q_hat(0, cell); }
  /// T of the cell in the bank that has run longer, and its D/T - mu (NaN unvisited or a bad index).
  std::uint32_t visits(std::size_t cell) const noexcept { return engine_.visits(0, cell); }
  Value mean(std::size_t cell) const noexcept {
    const Value m = engine_.mean(0, cell);
    return traits::is_nan(m) ? m : traits::zero() - m;
  }
  std::uint32_t rejections(status reason) const noexcept { return engine_.rejections(reason); }

 private:
  friend struct detail::deviation_snapshot;

  template <typename Reference>
  status configure_engine(Reference reference, Value bound, std::uint64_t epoch_length,
                          const sequential_options& options, bool readable = true) noexcept {
    return engine_.configure_epoch(epoch_length, [&](auto last_window_alarms) {
      if (const status s = engine_.primary_.unreadable(); s != status::ok) return s;
      if (!readable) return status::bad_reference;
      return engine_.primary_.configure_in_tables([&](std::size_t, std::size_t i) { return reference(i); },
                                                  [](std::size_t) { return traits::zero(); }, bound, 0, options,
                                                  last_window_alarms);
    });
  }

  engine_type engine_{};
};

template <typename Value>
using dynamic_deviation_epoch_detector = deviation_epoch_detector<dynamic_extent, Value>;

BDD_NAMESPACE_END

#endif  // BDD_DEVIATION_EPOCH_DETECTOR_HPP
