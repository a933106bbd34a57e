// SPDX-License-Identifier: MIT
// bdd/detail/deviation_core_observers.hpp -- what the core's state reads as (deviation_core_class.hpp declares
// these): a cell's tables, count and sum, the refusal counts and why a configuration is missing.
// Reads only; none is on the per-sample path.
#ifndef BDD_DETAIL_DEVIATION_CORE_OBSERVERS_HPP
#define BDD_DETAIL_DEVIATION_CORE_OBSERVERS_HPP

#include <cstddef>
#include <cstdint>
#include <limits>

#include "bdd/config.hpp"
#include "bdd/detail/deviation_core_class.hpp"

BDD_NAMESPACE_BEGIN

template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
inline status detail::deviation_core<Rows, Cols, Value, Threshold>::configuration() const noexcept {
  return configured() ? status::ok : (refusal_ == status::ok ? status::not_configured : refusal_);
}

template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
inline Value detail::deviation_core<Rows, Cols, Value, Threshold>::reference(std::size_t i) const noexcept {
  return i < cell_count() && has_tables() ? q_entry(i) : traits::zero();
}

template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
inline Value detail::deviation_core<Rows, Cols, Value, Threshold>::offset(std::size_t k) const noexcept {
  return k < state_count() && has_tables() ? discounted_entry(k) : traits::zero();
}

template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
inline Value detail::deviation_core<Rows, Cols, Value, Threshold>::mean_in(const bank_type& b,
                                                                           std::size_t i) const noexcept {
  if (i >= cell_count() || b.visits[i] == 0) return traits::nan();
  return traits::mean(deviation(b, i), b.visits[i]);
}

template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
inline double detail::deviation_core<Rows, Cols, Value, Threshold>::sum_as_double(std::size_t i) const noexcept {
  if (i >= cell_count()) return std::numeric_limits<double>::quiet_NaN();
  if (!has_tables()) return 0.0;  // (no sample yet: an unconfigured core refuses every one)
  return traits::sum_as_double(deviation(bank_, i));
}

template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
inline std::uint32_t detail::deviation_core<Rows, Cols, Value, Threshold>::rejections(status reason) const noexcept {
  const auto s = static_cast<std::size_t>(reason);
  return s < refusal_counters ? rejections_[s] : 0;
}

template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
inline std::uint64_t detail::deviation_core<Rows, Cols, Value, Threshold>::rejected() const noexcept {
  std::uint64_t n = 0;
  for (std::size_t s = 0; s < refusal_counters; ++s) n += rejections_[s];
  return n;
}

BDD_NAMESPACE_END

#endif  // BDD_DETAIL_DEVIATION_CORE_OBSERVERS_HPP
