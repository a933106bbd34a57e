# Upper bounds for the firmware size report (size_report.cmake): what was measured with Debian 12's
# arm-none-eabi-gcc 12.2 at -O2 (docs/firmware-size.md), plus about 10%, so that a regression of the
# hot path or the state fails CI. Raise a bound only with a reason in the commit.
#                                             measured
set(mps2-an386_q16_update_max 290)                  # 262
set(mps2-an386_q16_check_max 532)                   # 484 (check_bank)
set(mps2-an386_f32_update_max 312)                  # 284
set(mps2-an386_f32_check_max 476)                   # 432
set(mps2-an386_q16_update_stack_max 32)             # 24
set(mps2-an386_q16_check_stack_max 64)              # 56
set(mps2-an386_f32_update_stack_max 24)             # 16
set(mps2-an386_f32_check_stack_max 64)              # 56
set(mps2-an386_q16_sizeof_max 848)                  # 848: the state is exact, no margin
set(mps2-an386_f32_sizeof_max 720)                  # 720
set(mps2-an386_q16_sequential_sizeof_max 1024)      # 1024
set(mps2-an386_q16_epoch_sizeof_max 1896)           # 1896: 1.85x the sequential detector
set(mps2-an386_flash_max 28800)                     # 26168
set(mps2-an386_ram_max 1905)                        # 1732

set(microbit_q16_update_max 383)                    # 348
set(microbit_q16_check_max 713)                     # 648
set(microbit_f32_update_max 438)                    # 398
set(microbit_f32_check_max 585)                     # 532
set(microbit_q16_update_stack_max 40)               # 32
set(microbit_q16_check_stack_max 124)               # 112
set(microbit_f32_update_stack_max 56)               # 48
set(microbit_f32_check_stack_max 97)                # 88
set(microbit_q16_sizeof_max 848)                    # 848
set(microbit_f32_sizeof_max 720)                    # 720
set(microbit_q16_sequential_sizeof_max 1024)        # 1024
set(microbit_q16_epoch_sizeof_max 1896)             # 1896
set(microbit_flash_max 38550)                       # 35044
set(microbit_ram_max 1905)                          # 1732
