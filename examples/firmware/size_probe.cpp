// SPDX-License-Identifier: MIT
// Out-of-line instantiations for the size report: nm -S gives the code bytes of update() and check(),
// -fstack-usage their stack, and the size of the two probe objects is sizeof(detector).
#include <bdd/detector.hpp>
#include <bdd/epoch_detector.hpp>

template class bdd::detector<11, 3, bdd::q16_16>;
template class bdd::detector<11, 3, float>;

bdd::detector<11, 3, bdd::q16_16> bdd_probe_detector_q16;
bdd::detector<11, 3, float> bdd_probe_detector_f32;

// RAM of the sequential and epoch modes, next to the paper mode's.
bdd::detector<11, 3, bdd::q16_16, bdd::sequential_threshold<bdd::q16_16>> bdd_probe_sequential_q16;
bdd::epoch_detector<11, 3, bdd::q16_16> bdd_probe_epoch_q16;
