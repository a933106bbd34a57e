# Upper bounds for the firmware size report (size_report.cmake): what was measured with Debian 12's
# arm-none-eabi-gcc 12.2 at -O2 (docs/firmware-size.md), plus about 10%, so that a regression of the
# hot path or the state fails CI. Raise a bound only with a reason in the commit.
#                                             measured
set(mps2-an386_q16_update_max 280)                  # 254
set(mps2-an386_q16_check_max 524)                   # 476
set(mps2-an386_f32_update_max 304)                  # 276
set(mps2-an386_f32_check_max 480)                   # 436
set(mps2-an386_q16_update_stack_max 32)             # 24
set(mps2-an386_q16_check_stack_max 64)              # 56
set(mps2-an386_f32_update_stack_max 24)             # 16
set(mps2-an386_f32_check_stack_max 64)              # 56
set(mps2-an386_q16_sizeof_max 840)                  # 840: the state is exact, no margin
set(mps2-an386_f32_sizeof_max 704)                  # 704
set(mps2-an386_q16_sequential_sizeof_max 1024)      # 1024
set(mps2-an386_q16_epoch_sizeof_max 2200)           # 2200
set(mps2-an386_flash_max 29000)                     # 26408
set(mps2-an386_ram_max 1880)                        # 1708

set(microbit_q16_update_max 366)                    # 332
set(microbit_q16_check_max 704)                     # 640
set(microbit_f32_update_max 418)                    # 380
set(microbit_f32_check_max 581)                     # 528
set(microbit_q16_update_stack_max 40)               # 32
set(microbit_q16_check_stack_max 124)               # 112
set(microbit_f32_update_stack_max 48)               # 40
set(microbit_f32_check_stack_max 97)                # 88
set(microbit_q16_sizeof_max 840)                    # 840
set(microbit_f32_sizeof_max 704)                    # 704
set(microbit_q16_sequential_sizeof_max 1024)        # 1024
set(microbit_q16_epoch_sizeof_max 2200)             # 2200
set(microbit_flash_max 38700)                       # 35188
set(microbit_ram_max 1880)                          # 1708
