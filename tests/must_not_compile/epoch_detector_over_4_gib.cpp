// SPDX-License-Identifier: MIT
// Must not compile: the epoch detector finds a bank at its 32-bit distance in bytes from the first
// (epoch_detector.hpp), so a compile-time shape whose object exceeds 4 GiB is refused at compile
// time, not run with distances cut short. 2^26 states x 16 actions: three banks of 2^30 cells.
#include "bdd/epoch_detector.hpp"

using over_4_gib = bdd::epoch_detector<(std::size_t{1} << 26), 16, float>;

void restart(over_4_gib& d) { d.reset(); }
