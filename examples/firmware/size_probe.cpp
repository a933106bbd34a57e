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

// RAM at 11x3 and 256x16 (Q16.16, paper mode): the compile-time detector, whose tables are in the
// object, and a run-time detector with its buffer -- the tables copied into it, or borrowed where
// the caller keeps them (in flash), the buffer then holding only the cells.
using bdd_probe_run_time = bdd::dynamic_detector<bdd::q16_16>;
bdd::detector<256, 16, bdd::q16_16> bdd_probe_detector_256x16;
bdd_probe_run_time bdd_probe_run_time_q16;
alignas(bdd::storage_alignment) unsigned char bdd_probe_buffer_11x3[bdd_probe_run_time::storage_bytes(11, 3)];
alignas(bdd::storage_alignment) unsigned char bdd_probe_buffer_256x16[bdd_probe_run_time::storage_bytes(256, 16)];
alignas(bdd::storage_alignment) unsigned char bdd_probe_cells_11x3[bdd_probe_run_time::storage_bytes(
    11, 3, bdd::table_storage::borrowed)];
alignas(bdd::storage_alignment) unsigned char bdd_probe_cells_256x16[bdd_probe_run_time::storage_bytes(
    256, 16, bdd::table_storage::borrowed)];
