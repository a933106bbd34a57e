# SPDX-License-Identifier: MIT
# Upper bounds for the firmware size report (size_report.cmake): what was measured with Debian 12's
# arm-none-eabi-gcc 12.2 at -O2 (docs/cost.md), plus about 10%, so that a regression of the
# hot path or the state fails CI. Raise a bound only with a reason in the commit.
#                                             measured
set(mps2-an386_q16_update_max 367)                  # 334: the accumulation path and the full path
set(mps2-an386_q16_check_max 634)                   # 576 (check_bank)
set(mps2-an386_f32_update_max 411)                  # 374
set(mps2-an386_f32_check_max 497)                   # 452
set(mps2-an386_q16_update_stack_max 36)             # 32
set(mps2-an386_q16_check_stack_max 106)             # 96
set(mps2-an386_f32_update_stack_max 24)             # 24
set(mps2-an386_f32_check_stack_max 72)              # 64
set(mps2-an386_q16_sizeof_max 776)                  # 776: the state is exact, no margin (32 B of it the warm-up's end, 16 the alarm's crossing, 8 padding: the clock's after its 32-bit trigger, the visit counts' after an odd number of cells)
set(mps2-an386_f32_sizeof_max 776)                  # 776
set(mps2-an386_q16_sequential_sizeof_max 944)       # 944
set(mps2-an386_q16_epoch_sizeof_max 3104)           # 3080: three banks (the next window's prepared meanwhile), the table's job and the terms every window shares
set(mps2-an386_flash_max 39300)                     # 35756: with the snapshot across a reset and the run-time detector on tables in flash
set(mps2-an386_ram_max 2530)                        # 2296: 620 of it the run-time detector and its cells

set(microbit_q16_update_max 572)                    # 520: the latch's 16x16-bit products inline (no libgcc)
set(microbit_q16_check_max 1065)                    # 968: the cross products from 16x16-bit ones inline (no libgcc call; 155 instructions a cell)
set(microbit_f32_update_max 561)                    # 510: the pruning product from 16x16 ones (no libgcc)
set(microbit_f32_check_max 629)                     # 572
set(microbit_q16_update_stack_max 56)               # 48: the 16x16 partial products in registers
set(microbit_q16_check_stack_max 159)               # 144
set(microbit_f32_update_stack_max 56)               # 48
set(microbit_f32_check_stack_max 106)               # 96
set(microbit_q16_sizeof_max 768)                    # 768
set(microbit_f32_sizeof_max 768)                    # 768
set(microbit_q16_sequential_sizeof_max 944)         # 944
set(microbit_q16_epoch_sizeof_max 3104)             # 3080
set(microbit_flash_max 50500)                       # 45880: with the snapshot across a reset and the run-time detector
set(microbit_ram_max 2520)                          # 2288
# A minimal q16_16 monitor configured from raw tables (config_probe.cpp; from double: 5288 / 9896)
set(mps2-an386_config_raw_flash_max 4640)           # 4216: the warm-up's end (per-cell bits, record completion) is linked in
set(microbit_config_raw_flash_max 5900)             # 5360
# RV32IMAC on QEMU virt
set(virt_q16_update_max 506)                        # 460
set(virt_q16_check_max 753)                         # 684
set(virt_f32_update_max 753)                        # 684
set(virt_f32_check_max 759)                         # 690
set(virt_q16_update_stack_max 8)                    # 0
set(virt_q16_check_stack_max 88)                    # 80
set(virt_f32_update_stack_max 53)                   # 48
set(virt_f32_check_stack_max 106)                   # 96
set(virt_q16_sizeof_max 776)                        # 776
set(virt_f32_sizeof_max 776)                        # 776
set(virt_q16_sequential_sizeof_max 944)             # 944
set(virt_q16_epoch_sizeof_max 3104)                 # 3080
set(virt_flash_max 47900)                           # 43544: with the snapshot across a reset and the run-time detector
set(virt_ram_max 2530)                              # 2296
set(virt_config_raw_flash_max 5900)                 # 5360 (from double: 9960)
# save_snapshot + restore_snapshot for detector<11, 3, q16_16>: flash they add to the minimal monitor
set(mps2-an386_snapshot_flash_max 3370)             # 3080: restore rebuilds the warm-up's end and checks the latch and the record, save completes the record
set(microbit_snapshot_flash_max 4400)               # 4000: restore's record checks with the cross products inline
set(virt_snapshot_flash_max 4530)                   # 4120: GCC inlines restore_snapshot into its one caller no longer (its size limit); the restore checks of states no stream writes (a D its cell reaches, the last sample's record, the epoch order, +0 and the compensation) add 208
# RAM of a run-time Q16.16 detector whose tables are borrowed (in flash): the object and its buffer of
# cells, exact (no margin), at 11x3 and 256x16 (docs/cost.md has them with the tables in the
# buffer, and the compile-time detector's).
set(mps2-an386_ram_tables_in_flash_11x3_max 636)
set(mps2-an386_ram_tables_in_flash_256x16_max 49896)
set(microbit_ram_tables_in_flash_11x3_max 628)
set(microbit_ram_tables_in_flash_256x16_max 49888)
set(virt_ram_tables_in_flash_11x3_max 636)
set(virt_ram_tables_in_flash_256x16_max 49896)
