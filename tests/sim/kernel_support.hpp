// SPDX-License-Identifier: MIT
// tests/sim/kernel_support.hpp -- what the harness suites compare an estimator's P-hat with: two
// transition kernels the same, shape, rows and probabilities bit for bit.
#ifndef BDD_TESTS_SIM_KERNEL_SUPPORT_HPP
#define BDD_TESTS_SIM_KERNEL_SUPPORT_HPP

#include <bdd/sim/mdp.hpp>
#include <cstring>
#include <vector>

namespace test_sim {

/// Two vectors of doubles the same bit for bit (0.0 and -0.0 differ; a NaN equals its own pattern).
inline bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}
/// Two kernels the same: shape, row starts, next states, probabilities (bit for bit) and the
/// pairs left uniform.
inline bool same_kernel(const bdd::sim::transition_kernel& a, const bdd::sim::transition_kernel& b) {
  return a.states == b.states && a.actions == b.actions && a.row_start == b.row_start && a.next == b.next &&
         same_bits(a.probability, b.probability) && a.uniform == b.uniform;
}

}  // namespace test_sim

#endif  // BDD_TESTS_SIM_KERNEL_SUPPORT_HPP
