// SPDX-License-Identifier: MIT
// Out-of-line instantiations for the size report: nm -S gives the code bytes of update() and check(),
// -fstack-usage their stack, and the size of the two probe objects is sizeof(detector).
#include <bdd/bdd.h>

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

// RAM of the run-time detectors in every mode at 11x3, 64x4 and 256x16 (Q16.16): the object and its
// buffer, the tables in the buffer or borrowed; and the C interface's whole buffer (tag, object and
// tables) as bdd.h's macros size it, which are exact on these cores (c_handle.hpp asserts it).
bdd::detector<64, 4, bdd::q16_16> bdd_probe_detector_64x4;
alignas(bdd::storage_alignment) unsigned char bdd_probe_buffer_64x4[bdd_probe_run_time::storage_bytes(64, 4)];
alignas(bdd::storage_alignment) unsigned char bdd_probe_cells_64x4[bdd_probe_run_time::storage_bytes(
    64, 4, bdd::table_storage::borrowed)];
using bdd_probe_run_time_sequential = bdd::dynamic_detector<bdd::q16_16, bdd::sequential_threshold<bdd::q16_16>>;
using bdd_probe_run_time_epoch = bdd::dynamic_epoch_detector<bdd::q16_16>;
bdd_probe_run_time_sequential bdd_probe_run_time_sequential_q16;
bdd_probe_run_time_epoch bdd_probe_run_time_epoch_q16;
#define BDD_PROBE_BUFFERS(mode, type, c_mode, S, A)                                                             \
  alignas(bdd::storage_alignment) unsigned char bdd_probe_buffer_##mode##_##S##x##A[type::storage_bytes(S, A)]; \
  alignas(bdd::storage_alignment) unsigned char                                                                 \
      bdd_probe_cells_##mode##_##S##x##A[type::storage_bytes(S, A, bdd::table_storage::borrowed)];              \
  unsigned char bdd_probe_c_##mode##_##S##x##A[BDD_STORAGE_BYTES(BDD_Q16_16, c_mode, S, A)];                    \
  unsigned char bdd_probe_c_borrowed_##mode##_##S##x##A[BDD_Q16_BORROWED_STORAGE_BYTES(c_mode, S, A)];
BDD_PROBE_BUFFERS(paper, bdd_probe_run_time, BDD_PAPER, 11, 3)
BDD_PROBE_BUFFERS(paper, bdd_probe_run_time, BDD_PAPER, 64, 4)
BDD_PROBE_BUFFERS(paper, bdd_probe_run_time, BDD_PAPER, 256, 16)
BDD_PROBE_BUFFERS(sequential, bdd_probe_run_time_sequential, BDD_SEQUENTIAL, 11, 3)
BDD_PROBE_BUFFERS(sequential, bdd_probe_run_time_sequential, BDD_SEQUENTIAL, 64, 4)
BDD_PROBE_BUFFERS(sequential, bdd_probe_run_time_sequential, BDD_SEQUENTIAL, 256, 16)
BDD_PROBE_BUFFERS(epoch, bdd_probe_run_time_epoch, BDD_EPOCH, 11, 3)
BDD_PROBE_BUFFERS(epoch, bdd_probe_run_time_epoch, BDD_EPOCH, 64, 4)
BDD_PROBE_BUFFERS(epoch, bdd_probe_run_time_epoch, BDD_EPOCH, 256, 16)
