// SPDX-License-Identifier: MIT
// The detector a measuring program (worst_case.cpp, stack_probe.cpp) is built for: its mode as a
// number, so that CMake can pass it as a definition -- 0 paper mode, 1 sequential, 2 the epoch detector.
#ifndef BDD_FIRMWARE_MONITOR_MODE_HPP
#define BDD_FIRMWARE_MONITOR_MODE_HPP

#include <bdd/detector.hpp>
#include <bdd/epoch_detector.hpp>
#include <cstddef>
#include <type_traits>

template <int Mode, std::size_t States, std::size_t Actions, typename Value>
using monitor_for_mode = std::conditional_t<
    Mode == 2, bdd::epoch_detector<States, Actions, Value>,
    std::conditional_t<Mode == 1, bdd::detector<States, Actions, Value, bdd::sequential_threshold<Value>>,
                       bdd::detector<States, Actions, Value>>>;

#endif  // BDD_FIRMWARE_MONITOR_MODE_HPP
