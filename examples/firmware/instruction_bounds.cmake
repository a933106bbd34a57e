# SPDX-License-Identifier: MIT
# Bounds for the QEMU instruction counts (hundredths of an instruction): measured with Debian 12's
# arm-none-eabi-gcc 12.2 -O2 (docs/cost.md) plus about 6%, so a hot-path regression fails CI.
set(mps2-an386_q16_update_max_x100 4100)            # measured 39.00 (Cortex-M4F)
set(mps2-an386_f32_update_max_x100 4400)    # 41.00
set(mps2-an386_q16s_update_max_x100 6800)   # 63.82: sequential, latch tested every sample
set(mps2-an386_q16_cell_max_x100 4450)      # 41.72 per check() cell (D = T*Q-hat - R formed per cell)
set(mps2-an386_f32_cell_max_x100 2960)      # 27.09
set(mps2-an386_q16s_cell_max_x100 7300)     # 68.48
set(microbit_q16_update_max_x100 8950)              # 85.00 (Cortex-M0: ARMv6-M code, as for an M0+)
set(microbit_f32_update_max_x100 61000)             # 573.50: soft float, every float operation is a libgcc call
set(microbit_q16s_update_max_x100 16600)            # 157.64: no libgcc call (16x16 products, De Bruijn bucket)
set(microbit_q16_cell_max_x100 23400)       # 220.39
set(microbit_f32_cell_max_x100 42800)       # 398.03
set(microbit_q16s_cell_max_x100 44500)      # 419.18
set(mps2-an386_q16a_update_max_x100 7050)           # 66.84: paper mode after its warm-up, latch tested every sample
set(microbit_q16a_update_max_x100 18650)            # 177.32: no libgcc call (16x16 products)
set(mps2-an386_q16d_update_max_x100 4350)           # 41.00: the run-time shape (dynamic_detector)
set(mps2-an386_q16d_cell_max_x100 4250)             # 40.03
set(microbit_q16d_update_max_x100 9950)             # 94.00
set(microbit_q16d_cell_max_x100 17100)              # 161.27
# RV32IMAC on QEMU virt (riscv64-unknown-elf-gcc 12.2 -O2, no FPU: float is soft float)
set(virt_q16_update_max_x100 5200)          # 49.00
set(virt_f32_update_max_x100 59400)         # 560.36
set(virt_q16s_update_max_x100 11750)        # 110.67
set(virt_q16_cell_max_x100 4850)            # 45.54
set(virt_f32_cell_max_x100 34900)           # 328.96
set(virt_q16s_cell_max_x100 8250)           # 77.78
set(virt_q16a_update_max_x100 9400)         # 88.56
set(virt_q16d_update_max_x100 5400)         # 51.00
set(virt_q16d_cell_max_x100 4400)           # 41.06
