# SPDX-License-Identifier: MIT
# Upper bounds on the largest single update() call (worst_case.cmake), instructions, Q16.16: what was
# measured (docs/performance.md) plus about 10%, so that a regression fails CI. No call is O(cells)
# or transcendental: the largest are a bounded piece of work each (every one within 4x its mode's
# mean without an alarm; 5x for the alarm raised at the warm-up's end, worst_case.cmake).
#                                              measured  the largest call
set(mps2-an386_worst_0_11x3_max 220)                # 200: paper: a call of the warm-up's end (two cell evaluations)
set(mps2-an386_worst_0_32x4_max 223)                # 202: paper: a call of the warm-up's end (two cell evaluations)
set(mps2-an386_worst_0_256x16_max 251)              # 228: paper: a call of the warm-up's end (two cell evaluations)
set(mps2-an386_worst_1_11x3_max 109)                # 99: sequential: its longest path (the test of a cell)
set(mps2-an386_worst_1_32x4_max 109)                # 99: sequential: its longest path (the test of a cell)
set(mps2-an386_worst_1_256x16_max 121)              # 110: sequential: its longest path (the test of a cell)
set(mps2-an386_worst_2_11x3_max 1644)               # 1494: epoch: a step of the next table (one double division)
set(mps2-an386_worst_2_32x4_max 1653)               # 1502: epoch: a step of the next table (one double division)
set(mps2-an386_worst_2_256x16_max 1671)             # 1519: epoch: a step of the next table (one double division)
set(microbit_worst_0_11x3_max 520)                  # 472: paper: a call of the warm-up's end (two cell evaluations)
set(microbit_worst_0_32x4_max 506)                  # 460: paper: a call of the warm-up's end (two cell evaluations)
set(microbit_worst_1_11x3_max 300)                  # 272: sequential: its longest path (the test of a cell)
set(microbit_worst_1_32x4_max 303)                  # 275: sequential: its longest path (the test of a cell)
set(microbit_worst_2_11x3_max 3792)                 # 3447: epoch: a step of the next table (one double division)
set(microbit_worst_2_32x4_max 3813)                 # 3466: epoch: a step of the next table (one double division)
set(virt_worst_0_11x3_max 280)                      # 254: paper: a call of the warm-up's end (two cell evaluations)
set(virt_worst_0_32x4_max 280)                      # 254: paper: a call of the warm-up's end (two cell evaluations)
set(virt_worst_0_256x16_max 308)                    # 280: paper: a call of the warm-up's end (two cell evaluations)
set(virt_worst_1_11x3_max 180)                      # 163: sequential: its longest path (the test of a cell)
set(virt_worst_1_32x4_max 184)                      # 167: sequential: its longest path (the test of a cell)
set(virt_worst_1_256x16_max 193)                    # 175: sequential: its longest path (the test of a cell)
set(virt_worst_2_11x3_max 1846)                     # 1678: epoch: a step of the next table (one double division)
set(virt_worst_2_32x4_max 1877)                     # 1706: epoch: a step of the next table (one double division)
set(virt_worst_2_256x16_max 1898)                   # 1725: epoch: a step of the next table (one double division)
# The scenarios that raise the alarm (worst_case.cpp WORST_ALARM 1 and 2).
set(mps2-an386_worst_3_11x3_max 247)                # 224: paper: the raising call at the warm-up's end, or one completing its record (one comparison)
set(mps2-an386_worst_3_32x4_max 249)                # 226: paper: the raising call at the warm-up's end, or one completing its record (one comparison)
set(mps2-an386_worst_3_256x16_max 283)              # 257: paper: the raising call at the warm-up's end, or one completing its record (one comparison)
set(mps2-an386_worst_4_11x3_max 222)                # 201: paper: a call of the warm-up's end (the raising call is cheaper)
set(mps2-an386_worst_4_32x4_max 224)                # 203: paper: a call of the warm-up's end (the raising call is cheaper)
set(mps2-an386_worst_4_256x16_max 252)              # 229: paper: a call of the warm-up's end (the raising call is cheaper)
set(mps2-an386_worst_5_11x3_max 142)                # 129: sequential: the call that raises the alarm
set(mps2-an386_worst_5_32x4_max 142)                # 129: sequential: the call that raises the alarm
set(mps2-an386_worst_5_256x16_max 147)              # 133: sequential: the call that raises the alarm
set(mps2-an386_worst_6_11x3_max 1643)               # 1493: epoch: a step of the next table (one double division)
set(mps2-an386_worst_6_32x4_max 1661)               # 1510: epoch: a step of the next table (one double division)
set(mps2-an386_worst_6_256x16_max 1671)             # 1519: epoch: a step of the next table (one double division)
set(microbit_worst_3_11x3_max 666)                  # 605: paper: the raising call at the warm-up's end, or one completing its record (one comparison)
set(microbit_worst_3_32x4_max 662)                  # 601: paper: the raising call at the warm-up's end, or one completing its record (one comparison)
set(microbit_worst_4_11x3_max 523)                  # 475: paper: a call of the warm-up's end (the raising call is cheaper)
set(microbit_worst_4_32x4_max 510)                  # 463: paper: a call of the warm-up's end (the raising call is cheaper)
set(microbit_worst_5_11x3_max 428)                  # 389: sequential: the call that raises the alarm
set(microbit_worst_5_32x4_max 438)                  # 398: sequential: the call that raises the alarm
set(microbit_worst_6_11x3_max 3811)                 # 3464: epoch: a step of the next table (one double division)
set(microbit_worst_6_32x4_max 3797)                 # 3451: epoch: a step of the next table (one double division)
set(virt_worst_3_11x3_max 338)                      # 307: paper: the raising call at the warm-up's end, or one completing its record (one comparison)
set(virt_worst_3_32x4_max 350)                      # 318: paper: the raising call at the warm-up's end, or one completing its record (one comparison)
set(virt_worst_3_256x16_max 366)                    # 332: paper: the raising call at the warm-up's end, or one completing its record (one comparison)
set(virt_worst_4_11x3_max 280)                      # 254: paper: a call of the warm-up's end (the raising call is cheaper)
set(virt_worst_4_32x4_max 280)                      # 254: paper: a call of the warm-up's end (the raising call is cheaper)
set(virt_worst_4_256x16_max 306)                    # 278: paper: a call of the warm-up's end (the raising call is cheaper)
set(virt_worst_5_11x3_max 351)                      # 319: sequential: the call that raises the alarm
set(virt_worst_5_32x4_max 354)                      # 321: sequential: the call that raises the alarm
set(virt_worst_5_256x16_max 264)                    # 240: sequential: the call that raises the alarm
set(virt_worst_6_11x3_max 1858)                     # 1689: epoch: a step of the next table (one double division)
set(virt_worst_6_32x4_max 1879)                     # 1708: epoch: a step of the next table (one double division)
set(virt_worst_6_256x16_max 1918)                   # 1743: epoch: a step of the next table (one double division)
