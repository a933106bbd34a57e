# Upper bounds for the firmware size report (size_report.cmake): what was measured with Debian 12's
# arm-none-eabi-gcc 12.2 at -O2 (docs/firmware-size.md), plus about 10%, so that a regression of the
# hot path or the state fails CI. Raise a bound only with a reason in the commit.
#                                   measured
set(mps2-an386_q16_update_max 304)        # 276
set(mps2-an386_q16_check_max 472)         # 428
set(mps2-an386_f32_update_max 308)        # 280
set(mps2-an386_f32_check_max 424)         # 384
set(mps2-an386_q16_update_stack_max 32)   # 24
set(mps2-an386_q16_check_stack_max 56)    # 48
set(mps2-an386_f32_update_stack_max 24)   # 16
set(mps2-an386_f32_check_stack_max 56)    # 48
set(mps2-an386_q16_sizeof_max 824)        # 824: the state is exact, no margin
set(mps2-an386_f32_sizeof_max 688)        # 688
set(mps2-an386_flash_max 28900)           # 26240
set(mps2-an386_ram_max 1850)              # 1676

set(microbit_q16_update_max 424)          # 384
set(microbit_q16_check_max 636)           # 576
set(microbit_f32_update_max 424)          # 384
set(microbit_f32_check_max 528)           # 480
set(microbit_q16_update_stack_max 48)     # 40
set(microbit_q16_check_stack_max 124)     # 112
set(microbit_f32_update_stack_max 48)     # 40
set(microbit_f32_check_stack_max 88)      # 80
set(microbit_q16_sizeof_max 824)          # 824
set(microbit_f32_sizeof_max 688)          # 688
set(microbit_flash_max 38500)             # 34996
set(microbit_ram_max 1850)                # 1676
