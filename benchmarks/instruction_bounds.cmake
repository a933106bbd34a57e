# Bounds for tests' instruction counts (hundredths of an x86-64 instruction, GCC 12 -O3): measured
# values (docs/performance.md) plus about 7%, so that a regression of the hot path fails CI.
set(q16_16_update_max_x100 4400)  # measured 41.00 per driver iteration
set(float_update_max_x100 5150)   # 48.00
set(double_update_max_x100 4300)  # 40.00
set(q16_16_cell_max_x100 4650)    # 43.51 per check() cell
set(float_cell_max_x100 3800)     # 35.24
set(double_cell_max_x100 3600)    # 33.27
