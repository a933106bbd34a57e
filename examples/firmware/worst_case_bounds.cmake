# SPDX-License-Identifier: MIT
# Upper bounds on the largest single update() call (worst_case.cmake), instructions, Q16.16: what was
# measured (docs/performance.md) plus about 10%, so that a regression fails CI. The largest calls are
# O(cells) or transcendental (issue #12 tracks bringing them within 4x the mean).
#                                              measured  the largest call
set(mps2-an386_worst_0_11x3_max 2965)          # 2695: paper: the warm-up's one full scan at t_c = min_samples
set(mps2-an386_worst_0_32x4_max 10518)         # 9561: paper: the warm-up's one full scan at t_c = min_samples
set(mps2-an386_worst_0_256x16_max 268739)      # 244308: paper: the warm-up's one full scan at t_c = min_samples
set(mps2-an386_worst_1_11x3_max 98)            # 89: sequential: the first call
set(mps2-an386_worst_1_32x4_max 98)            # 89: sequential: the first call
set(mps2-an386_worst_1_256x16_max 106)         # 96: sequential: the first call
set(mps2-an386_worst_2_11x3_max 1077988)       # 979989: epoch: a window restart (32 log/sqrt in double)
set(mps2-an386_worst_2_32x4_max 1065030)       # 968209: epoch: a window restart (32 log/sqrt in double)
set(mps2-an386_worst_2_256x16_max 1081524)     # 983203: epoch: a window restart (32 log/sqrt in double)
set(microbit_worst_0_11x3_max 13226)           # 12023: paper: the warm-up's one full scan at t_c = min_samples
set(microbit_worst_0_32x4_max 47974)           # 43612: paper: the warm-up's one full scan at t_c = min_samples
set(microbit_worst_1_11x3_max 263)             # 239: sequential: the first call
set(microbit_worst_1_32x4_max 266)             # 241: sequential: the first call
set(microbit_worst_2_11x3_max 1876511)         # 1705919: epoch: a window restart (32 log/sqrt in double)
set(microbit_worst_2_32x4_max 1858470)         # 1689518: epoch: a window restart (32 log/sqrt in double)
set(virt_worst_0_11x3_max 3055)                # 2777: paper: the warm-up's one full scan at t_c = min_samples
set(virt_worst_0_32x4_max 10047)               # 9133: paper: the warm-up's one full scan at t_c = min_samples
set(virt_worst_0_256x16_max 260167)            # 236515: paper: the warm-up's one full scan at t_c = min_samples
set(virt_worst_1_11x3_max 175)                 # 159: sequential: the first call
set(virt_worst_1_32x4_max 177)                 # 160: sequential: the first call
set(virt_worst_1_256x16_max 186)               # 169: sequential: the first call
set(virt_worst_2_11x3_max 959234)              # 872030: epoch: a window restart (32 log/sqrt in double)
set(virt_worst_2_32x4_max 953635)              # 866940: epoch: a window restart (32 log/sqrt in double)
set(virt_worst_2_256x16_max 988577)            # 898706: epoch: a window restart (32 log/sqrt in double)
