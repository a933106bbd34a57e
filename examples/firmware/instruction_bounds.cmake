# Bounds for the QEMU instruction counts (hundredths of an instruction): measured with Debian 12's
# arm-none-eabi-gcc 12.2 -O2 (docs/performance.md) plus about 6%, so a hot-path regression fails CI.
set(mps2-an386_q16_update_max_x100 5300)    # measured 50.00 (Cortex-M4F)
set(mps2-an386_f32_update_max_x100 5100)    # 48.00
set(mps2-an386_q16s_update_max_x100 7650)   # 71.82: sequential, latch tested every sample
set(mps2-an386_q16_cell_max_x100 3550)      # 33.24 per check() cell
set(mps2-an386_f32_cell_max_x100 2950)      # 27.24
set(mps2-an386_q16s_cell_max_x100 6500)     # 61.27
set(microbit_q16_update_max_x100 8300)      # 78.00 (Cortex-M0: ARMv6-M code, as for an M0+)
set(microbit_f32_update_max_x100 60700)     # 572.50: soft float, every float operation is a libgcc call
set(microbit_q16s_update_max_x100 23400)    # 220.46: the latch's 32x32->64 multiplies are libgcc calls
set(microbit_q16_cell_max_x100 24400)       # 229.48
set(microbit_f32_cell_max_x100 42000)       # 395.45
set(microbit_q16s_cell_max_x100 48700)      # 459.39
