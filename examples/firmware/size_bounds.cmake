# SPDX-License-Identifier: MIT
# Upper bounds for the firmware size report (size_report.cmake): what was measured with Debian 12's
# arm-none-eabi-gcc 12.2 at -O2 (docs/firmware-size.md), plus about 10%, so that a regression of the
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
set(mps2-an386_q16_sizeof_max 720)                  # 720: the state is exact, no margin
set(mps2-an386_f32_sizeof_max 720)                  # 720
set(mps2-an386_q16_sequential_sizeof_max 896)       # 896
set(mps2-an386_q16_epoch_sizeof_max 1640)           # 1640: 1.83x the sequential detector
set(mps2-an386_flash_max 30400)                     # 27644: with the snapshot across a reset
set(mps2-an386_ram_max 1765)                        # 1604

set(microbit_q16_update_max 502)                    # 456: the latch's 16x16-bit products inline (no libgcc)
set(microbit_q16_check_max 717)                     # 652
set(microbit_f32_update_max 490)                    # 444: the pruning product from 16x16 ones (no libgcc)
set(microbit_f32_check_max 629)                     # 572
set(microbit_q16_update_stack_max 56)               # 48: the 16x16 partial products in registers
set(microbit_q16_check_stack_max 141)               # 128
set(microbit_f32_update_stack_max 56)               # 48
set(microbit_f32_check_stack_max 106)               # 96
set(microbit_q16_sizeof_max 720)                    # 720
set(microbit_f32_sizeof_max 720)                    # 720
set(microbit_q16_sequential_sizeof_max 896)         # 896
set(microbit_q16_epoch_sizeof_max 1640)             # 1640
set(microbit_flash_max 38800)                       # 34480: with the snapshot across a reset
set(microbit_ram_max 1765)                          # 1604
# A minimal q16_16 monitor configured from raw tables (config_probe.cpp; from double: 5288 / 9896)
set(mps2-an386_config_raw_flash_max 3250)           # 2952
set(microbit_config_raw_flash_max 3610)             # 3280
# RV32IMAC on QEMU virt
set(virt_q16_update_max 506)                        # 460
set(virt_q16_check_max 753)                         # 684
set(virt_f32_update_max 753)                        # 684
set(virt_f32_check_max 759)                         # 690
set(virt_q16_update_stack_max 8)                    # 0
set(virt_q16_check_stack_max 88)                    # 80
set(virt_f32_update_stack_max 53)                   # 48
set(virt_f32_check_stack_max 106)                   # 96
set(virt_q16_sizeof_max 720)                        # 720
set(virt_f32_sizeof_max 720)                        # 720
set(virt_q16_sequential_sizeof_max 896)             # 896
set(virt_q16_epoch_sizeof_max 1640)                 # 1640
set(virt_flash_max 36400)                           # 33136: with the snapshot across a reset
set(virt_ram_max 1765)                              # 1608
set(virt_config_raw_flash_max 3980)                 # 3616 (from double: 7968)
# save_snapshot + restore_snapshot for detector<11, 3, q16_16>: flash they add to the minimal monitor
set(mps2-an386_snapshot_flash_max 2300)             # 2088
set(microbit_snapshot_flash_max 2480)               # 2256
set(virt_snapshot_flash_max 2540)                   # 2312
