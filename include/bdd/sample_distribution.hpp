// SPDX-License-Identifier: MIT
// bdd/sample_distribution.hpp -- Algorithm 2 of the paper: the sample distribution estimator.
//
// The adversary's system identification (and anyone's empirical transition model): it counts
// F[x][u][x'] over observed transitions and estimates P-hat(x'|x,u) = F[x][u][x'] / sum_k F[x][u][k],
// with the uniform prior 1/States for a pair never observed, exactly as Algorithm 2 says.
//
// Counts are integers and exact. A pair whose visit count reaches the Count type's maximum refuses
// further transitions with status::count_saturated (so the row keeps summing to visits(x, u) and
// nothing wraps). probability() divides once, in the caller's floating type.
#ifndef BDD_SAMPLE_DISTRIBUTION_HPP
#define BDD_SAMPLE_DISTRIBUTION_HPP

#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "bdd/config.hpp"
#include "bdd/status.hpp"

namespace bdd {

template <std::size_t States, std::size_t Actions, typename Count = std::uint32_t>
class sample_distribution {
  static_assert(States >= 1 && Actions >= 1, "needs at least one state and one action");
  static_assert(std::is_integral_v<Count> && std::is_unsigned_v<Count>, "Count must be an unsigned integer");
  static_assert(States <= std::numeric_limits<std::size_t>::max() / Actions / States, "table size overflows");

 public:
  using count_type = Count;
  static constexpr std::size_t states = States;
  static constexpr std::size_t actions = Actions;
  static constexpr Count max_visits = std::numeric_limits<Count>::max();

  /// Counts one transition (x, u) -> x_next. O(1). Tests x, u, x_next, then the pair's counter;
  /// a refused transition changes no count (only the refusal count for its reason).
  status observe(std::size_t x, std::size_t u, std::size_t x_next) noexcept {
    if (BDD_UNLIKELY(x >= States)) return reject(status::bad_state);
    if (BDD_UNLIKELY(u >= Actions)) return reject(status::bad_action);
    if (BDD_UNLIKELY(x_next >= States)) return reject(status::bad_next_state);
    const std::size_t pair = x * Actions + u;
    if (BDD_UNLIKELY(visits_[pair] == max_visits)) return reject(status::count_saturated);
    ++visits_[pair];
    ++counts_[pair * States + x_next];
    ++observed_;
    return status::ok;
  }

  /// sum over x' of F[x][u][x']; 0 for a bad index.
  Count visits(std::size_t x, std::size_t u) const noexcept {
    return x < States && u < Actions ? visits_[x * Actions + u] : 0;
  }
  /// F[x][u][x_next]; 0 for a bad index.
  Count count(std::size_t x, std::size_t u, std::size_t x_next) const noexcept {
    return x < States && u < Actions && x_next < States ? counts_[(x * Actions + u) * States + x_next] : 0;
  }
  /// Transitions counted so far.
  std::uint64_t observed() const noexcept { return observed_; }

  /// P-hat(x_next | x, u): the empirical frequency, or 1/States for an unvisited pair. NaN (which is
  /// no probability) for a bad index.
  template <typename Real = double>
  Real probability(std::size_t x, std::size_t u, std::size_t x_next) const noexcept {
    static_assert(std::is_floating_point_v<Real>, "probabilities are returned in a floating type");
    if (!(x < States && u < Actions && x_next < States)) return std::numeric_limits<Real>::quiet_NaN();
    const Count n = visits_[x * Actions + u];
    if (n == 0) return Real(1) / static_cast<Real>(States);
    return static_cast<Real>(counts_[(x * Actions + u) * States + x_next]) / static_cast<Real>(n);
  }

  /// Writes the row P-hat(. | x, u) into out. On a bad index returns the reason and writes nothing.
  template <typename Real>
  status row(std::size_t x, std::size_t u, Real (&out)[States]) const noexcept {
    static_assert(std::is_floating_point_v<Real>, "probabilities are written in a floating type");
    if (x >= States) return status::bad_state;
    if (u >= Actions) return status::bad_action;
    const std::size_t pair = x * Actions + u;
    const Count n = visits_[pair];
    for (std::size_t k = 0; k < States; ++k) {
      out[k] = n == 0 ? Real(1) / static_cast<Real>(States)
                      : static_cast<Real>(counts_[pair * States + k]) / static_cast<Real>(n);
    }
    return status::ok;
  }

  std::uint32_t rejections(status reason) const noexcept {
    const auto s = static_cast<std::size_t>(reason);
    return s < status_count ? rejections_[s] : 0;
  }

  void reset() noexcept {
    for (std::size_t i = 0; i < States * Actions; ++i) visits_[i] = 0;
    for (std::size_t i = 0; i < States * Actions * States; ++i) counts_[i] = 0;
    for (std::size_t s = 0; s < status_count; ++s) rejections_[s] = 0;
    observed_ = 0;
  }

 private:
  BDD_COLD status reject(status reason) noexcept {
    std::uint32_t& n = rejections_[static_cast<std::size_t>(reason)];
    if (n != std::numeric_limits<std::uint32_t>::max()) ++n;
    return reason;
  }

  Count visits_[States * Actions]{};
  Count counts_[States * Actions * States]{};
  std::uint64_t observed_ = 0;
  std::uint32_t rejections_[status_count]{};
};

}  // namespace bdd

#endif  // BDD_SAMPLE_DISTRIBUTION_HPP
