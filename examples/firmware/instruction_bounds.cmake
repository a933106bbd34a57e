# Bounds for the QEMU instruction counts (hundredths of an instruction): measured with Debian 12's
# arm-none-eabi-gcc 12.2 -O2 (docs/performance.md) plus about 6%, so a hot-path regression fails CI.
set(mps2-an386_q16_update_max_x100 5100)  # measured 48.00 (Cortex-M4F)
set(mps2-an386_f32_update_max_x100 5100)  # 47.99
set(mps2-an386_q16_cell_max_x100 2950)    # 27.60 per check() cell
set(mps2-an386_f32_cell_max_x100 2970)    # 27.90
set(microbit_q16_update_max_x100 8000)    # 75.00 (Cortex-M0: ARMv6-M code, as for an M0+)
set(microbit_f32_update_max_x100 60500)   # 569.51: soft float, every float operation is a libgcc call
set(microbit_q16_cell_max_x100 23700)     # 223.63: 32x32->64 multiplies are libgcc calls on ARMv6-M
set(microbit_f32_cell_max_x100 36000)     # 339.00
