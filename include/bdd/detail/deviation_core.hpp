// SPDX-License-Identifier: MIT
// bdd/detail/deviation_core.hpp -- the deviation core, whole: its class (deviation_core_class.hpp,
// where the per-sample path is defined in place) and the parts that define the rest, none on the
// armed per-sample path. The front ends include this: bdd/detector.hpp (Q-hat, gamma * V-hat) and
// bdd/deviation_detector.hpp (any controller's own deviation).
#ifndef BDD_DETAIL_DEVIATION_CORE_HPP
#define BDD_DETAIL_DEVIATION_CORE_HPP

#include "bdd/detail/deviation_core_class.hpp"

// The configuration, check()'s pass over the cells, the observers, the alarm's record, and the
// warm-up's end (the samples leading up to the latch's first test).
#include "bdd/detail/deviation_core_alarm_record.hpp"
#include "bdd/detail/deviation_core_check.hpp"
#include "bdd/detail/deviation_core_configuration.hpp"
#include "bdd/detail/deviation_core_observers.hpp"
#include "bdd/detail/deviation_core_warm_up_end.hpp"

#endif  // BDD_DETAIL_DEVIATION_CORE_HPP
