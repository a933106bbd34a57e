# SPDX-License-Identifier: MIT
# Bounds for the x86-64 instruction counts per call (hundredths, GCC 12 -O3): measured values
# (docs/cost.md) plus about 8%, so that a regression of the hot path fails CI.
set(q16_16_update_max_x100 2200)             # measured 20.00 per update() call (the floor is 8)
set(float_update_max_x100 3600)              # 32.00
set(double_update_max_x100 2600)             # 24.00
set(q16_16_sequential_update_max_x100 4500)  # 41.99 (latch tested every sample)
set(q16_16_cell_max_x100 6100)               # 56.39 per check() cell
set(float_cell_max_x100 4800)                # 44.42
set(double_cell_max_x100 4750)               # 43.75
set(q16_16_sequential_cell_max_x100 6450)    # 59.84
set(q16_16_armed_update_max_x100 5400)      # 49.99 (paper mode after its warm-up: latch tested every sample)
# deviation_detector::update(cell, d) on the same samples (d formed before the loop).
set(deviation_q16_16_update_max_x100 1520)             # 14.00
set(deviation_float_update_max_x100 2810)              # 26.00
set(deviation_double_update_max_x100 1950)             # 18.00
set(deviation_q16_16_sequential_update_max_x100 3890)  # 35.99
set(deviation_q16_16_armed_update_max_x100 4650)       # 42.99
# The harness (sim_instruction_counts.cmake), per simulated step.
set(training_step_max_x100 7900)          # 73.25 (Q-learning, uniform exploration)
set(eavesdropping_step_max_x100 7650)     # 70.61 (Algorithm 2)
set(detection_double_step_max_x100 8050)  # 74.46 (walk + detector::update, double)
set(detection_q16_16_step_max_x100 7650)  # 70.69
