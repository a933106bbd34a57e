// SPDX-License-Identifier: MIT
// bdd/detail/detector_observers.hpp -- what a detector's state reads as (detector.hpp declares
// these): a cell's tables, count and sum, whether Algorithm 1 prunes it, the refusal counts and why
// a configuration is missing. Reads only; none is on the per-sample path.
#ifndef BDD_DETAIL_DETECTOR_OBSERVERS_HPP
#define BDD_DETAIL_DETECTOR_OBSERVERS_HPP

#include <cstddef>
#include <cstdint>
#include <limits>

#include "bdd/config.hpp"
#include "bdd/detail/detector_class.hpp"

BDD_NAMESPACE_BEGIN

template <std::size_t States, std::size_t Actions, typename Value, typename Threshold>
inline status detector<States, Actions, Value, Threshold>::configuration() const noexcept {
  return configured() ? status::ok : (refusal_ == status::ok ? status::not_configured : refusal_);
}

template <std::size_t States, std::size_t Actions, typename Value, typename Threshold>
inline Value detector<States, Actions, Value, Threshold>::q_hat(std::size_t x, std::size_t u) const noexcept {
  return in_range(x, u) && has_tables() ? q_entry(x * action_count() + u) : traits::zero();
}

template <std::size_t States, std::size_t Actions, typename Value, typename Threshold>
inline Value detector<States, Actions, Value, Threshold>::discounted_value(std::size_t x) const noexcept {
  return x < state_count() && has_tables() ? discounted_entry(x) : traits::zero();
}

template <std::size_t States, std::size_t Actions, typename Value, typename Threshold>
inline Value detector<States, Actions, Value, Threshold>::mean_in(const bank_type& b, std::size_t x,
                                                                  std::size_t u) const noexcept {
  if (!in_range(x, u) || b.visits[x * action_count() + u] == 0) return traits::nan();
  return traits::mean(deviation(b, x * action_count() + u), b.visits[x * action_count() + u]);
}

template <std::size_t States, std::size_t Actions, typename Value, typename Threshold>
inline typename detector<States, Actions, Value, Threshold>::count_type
detector<States, Actions, Value, Threshold>::visits(std::size_t x, std::size_t u) const noexcept {
  return in_range(x, u) ? bank_.visits[x * action_count() + u] : 0;
}

template <std::size_t States, std::size_t Actions, typename Value, typename Threshold>
inline double detector<States, Actions, Value, Threshold>::sum_as_double(std::size_t x, std::size_t u) const noexcept {
  if (!in_range(x, u)) return std::numeric_limits<double>::quiet_NaN();
  if (!has_tables()) return 0.0;  // (no sample yet: an unconfigured detector refuses every one)
  return traits::sum_as_double(deviation(bank_, x * action_count() + u));
}

template <std::size_t States, std::size_t Actions, typename Value, typename Threshold>
inline bool detector<States, Actions, Value, Threshold>::pruned(std::size_t x, std::size_t u) const noexcept {
  return !in_range(x, u) || !kept(bank_, x * action_count() + u);
}

template <std::size_t States, std::size_t Actions, typename Value, typename Threshold>
inline std::uint32_t detector<States, Actions, Value, Threshold>::rejections(status reason) const noexcept {
  const auto s = static_cast<std::size_t>(reason);
  return s < refusal_counters ? rejections_[s] : 0;
}

template <std::size_t States, std::size_t Actions, typename Value, typename Threshold>
inline std::uint64_t detector<States, Actions, Value, Threshold>::rejected() const noexcept {
  std::uint64_t n = 0;
  for (std::size_t s = 0; s < refusal_counters; ++s) n += rejections_[s];
  return n;
}

BDD_NAMESPACE_END

#endif  // BDD_DETAIL_DETECTOR_OBSERVERS_HPP
