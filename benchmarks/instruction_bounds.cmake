# Bounds for the x86-64 instruction counts per call (hundredths, GCC 12 -O3): measured values
# (docs/performance.md) plus about 8%, so that a regression of the hot path fails CI.
set(q16_16_update_max_x100 4000)             # measured 37.00 per update() call
set(float_update_max_x100 4850)              # 45.00
set(double_update_max_x100 4200)             # 39.00
set(q16_16_sequential_update_max_x100 5300)  # 48.99 (latch tested every sample)
set(q16_16_cell_max_x100 6100)               # 56.33 per check() cell
set(float_cell_max_x100 5250)                # 48.45
set(double_cell_max_x100 4850)               # 44.54
set(q16_16_sequential_cell_max_x100 6650)    # 61.69
