// SPDX-License-Identifier: MIT
// bdd/detector.hpp -- Algorithm 1 of the paper: the streaming Bellman Deviation Detector.
//
// For every observed transition (x, u, r, x') the detector adds the Bellman deviation
//     d = Q-hat(x,u) - r - gamma * V-hat(x'),   V-hat(k) = max_u Q-hat(k,u)
// to its cell: D[x][u] += d, T[x][u] += 1. check() is Algorithm 1 at the current t_c: cells with
// T <= t_c / (2*States*Actions) are pruned, and a breach is declared iff the largest |D/T| of the
// kept cells exceeds the security bound xi = (1 + gamma) * epsilon_bar.
//
// The detector is a front end on the deviation core (detail/deviation_core.hpp), the per-cell test
// every bdd monitor runs: it validates (x, u, r, x'), names the cell x * Actions + u and hands the core
// the sample's parts, Q-hat(x,u) being the cell's reference and gamma * V-hat(x') row x''s offset.
//
// Cost: update() is O(1) -- no loop over cells, no division, no heap; check() is one pass over the
// cells with no division on the decision path (one division reports the winning cell's mean).
// State is a plain object the caller owns and places (static storage, stack, a linker section):
// sizeof(detector) is fixed at compile time and nothing is allocated.
#ifndef BDD_DETECTOR_HPP
#define BDD_DETECTOR_HPP

#include "bdd/detail/detector_class.hpp"
#include "bdd/detail/deviation_core.hpp"

#endif  // BDD_DETECTOR_HPP
