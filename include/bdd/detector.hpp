// SPDX-License-Identifier: MIT
// bdd/detector.hpp -- Algorithm 1 of the paper: the streaming Bellman Deviation Detector.
//
// For every observed transition (x, u, r, x') the detector adds the Bellman deviation
//     d = Q-hat(x,u) - r - gamma * V-hat(x'),   V-hat(k) = max_u Q-hat(k,u)
// to its cell: D[x][u] += d, T[x][u] += 1. check() is Algorithm 1 at the current t_c: cells with
// T <= t_c / (2*States*Actions) are pruned, and a breach is declared iff the largest |D/T| of the
// kept cells exceeds the security bound xi = (1 + gamma) * epsilon_bar.
//
// Cost: update() is O(1) -- no loop over cells, no division, no heap; check() is one pass over the
// cells with no division on the decision path (one division reports the winning cell's mean).
// State is a plain object the caller owns and places (static storage, stack, a linker section):
// sizeof(detector) is fixed at compile time and nothing is allocated.
#ifndef BDD_DETECTOR_HPP
#define BDD_DETECTOR_HPP

#include "bdd/detail/detector_class.hpp"

// Definitions declared in the class (detail/detector_class.hpp), none on the armed per-sample path: the configuration,
// Algorithm 1's pass over the cells, the observers, the alarm's record, and the warm-up's end (the
// samples leading up to the latch's first test).
#include "bdd/detail/detector_alarm_record.hpp"
#include "bdd/detail/detector_check.hpp"
#include "bdd/detail/detector_configuration.hpp"
#include "bdd/detail/detector_observers.hpp"
#include "bdd/detail/detector_warm_up_end.hpp"

#endif  // BDD_DETECTOR_HPP
