# SPDX-License-Identifier: MIT
# Upper bounds on the largest single update() call (worst_case.cmake), instructions, Q16.16: what was
# measured (docs/cost.md) plus about 10%, so that a regression fails CI. No call is O(cells)
# or transcendental: the largest are a bounded piece of work each (every one within 4x its mode's
# mean without an alarm, worst_case.cmake).
#                                              measured  the largest call
set(mps2-an386_worst_0_11x3_max 170)                # 154: paper: a call of the warm-up's end (two cell evaluations)
set(mps2-an386_worst_0_32x4_max 171)                # 155: paper: a call of the warm-up's end (two cell evaluations)
set(mps2-an386_worst_0_256x16_max 185)              # 168: paper: a call of the warm-up's end (two cell evaluations)
set(mps2-an386_worst_1_11x3_max 101)                # 91: sequential: its longest path (the test of a cell)
set(mps2-an386_worst_1_32x4_max 100)                # 90: sequential: its longest path (the test of a cell)
set(mps2-an386_worst_1_256x16_max 109)              # 99: sequential: its longest path (the test of a cell)
set(mps2-an386_worst_2_11x3_max 490)                # 445: epoch: a step of the next table (at most two double operations, no division)
set(mps2-an386_worst_2_32x4_max 497)                # 451: epoch: a step of the next table (at most two double operations, no division)
set(mps2-an386_worst_2_256x16_max 513)              # 466: epoch: a step of the next table (at most two double operations, no division)
set(microbit_worst_0_11x3_max 386)                  # 350: paper: a call of the warm-up's end (two cell evaluations)
set(microbit_worst_0_32x4_max 389)                  # 353: paper: a call of the warm-up's end (two cell evaluations)
set(microbit_worst_1_11x3_max 279)                  # 253: sequential: its longest path (the test of a cell)
set(microbit_worst_1_32x4_max 285)                  # 259: sequential: its longest path (the test of a cell)
set(microbit_worst_2_11x3_max 1215)                 # 1104: epoch: a step of the next table (at most two double operations, no division)
set(microbit_worst_2_32x4_max 1198)                 # 1089: epoch: a step of the next table (at most two double operations, no division)
set(virt_worst_0_11x3_max 194)                      # 176: paper: a call of the warm-up's end (two cell evaluations)
set(virt_worst_0_32x4_max 203)                      # 184: paper: a call of the warm-up's end (two cell evaluations)
set(virt_worst_0_256x16_max 222)                    # 201: paper: a call of the warm-up's end (two cell evaluations)
set(virt_worst_1_11x3_max 180)                      # 163: sequential: its longest path (the test of a cell)
set(virt_worst_1_32x4_max 184)                      # 167: sequential: its longest path (the test of a cell)
set(virt_worst_1_256x16_max 194)                    # 176: sequential: its longest path (the test of a cell)
set(virt_worst_2_11x3_max 834)                      # 758: epoch: a step of the next table (at most two double operations, no division)
set(virt_worst_2_32x4_max 843)                      # 766: epoch: a step of the next table (at most two double operations, no division)
set(virt_worst_2_256x16_max 867)                    # 788: epoch: a step of the next table (at most two double operations, no division)
# The scenarios that raise the alarm (worst_case.cpp WORST_ALARM 1 and 2).
set(mps2-an386_worst_3_11x3_max 190)                # 172: paper: the raising call at the warm-up's end, or one completing its record (one comparison)
set(mps2-an386_worst_3_32x4_max 191)                # 173: paper: the raising call at the warm-up's end, or one completing its record (one comparison)
set(mps2-an386_worst_3_256x16_max 215)              # 195: paper: the raising call at the warm-up's end, or one completing its record (one comparison)
set(mps2-an386_worst_4_11x3_max 170)                # 154: paper: a call of the warm-up's end (the raising call is cheaper)
set(mps2-an386_worst_4_32x4_max 171)                # 155: paper: a call of the warm-up's end (the raising call is cheaper)
set(mps2-an386_worst_4_256x16_max 185)              # 168: paper: a call of the warm-up's end (the raising call is cheaper)
set(mps2-an386_worst_5_11x3_max 116)                # 105: sequential: the call that raises the alarm
set(mps2-an386_worst_5_32x4_max 115)                # 104: sequential: the call that raises the alarm
set(mps2-an386_worst_5_256x16_max 124)              # 112: sequential: the call that raises the alarm
set(mps2-an386_worst_6_11x3_max 496)                # 450: epoch: a step of the next table (at most two double operations, no division)
set(mps2-an386_worst_6_32x4_max 503)                # 457: epoch: a step of the next table (at most two double operations, no division)
set(mps2-an386_worst_6_256x16_max 521)              # 473: epoch: a step of the next table (at most two double operations, no division)
set(microbit_worst_3_11x3_max 533)                  # 484: paper: the raising call at the warm-up's end, or one completing its record (one comparison)
set(microbit_worst_3_32x4_max 532)                  # 483: paper: the raising call at the warm-up's end, or one completing its record (one comparison)
set(microbit_worst_4_11x3_max 392)                  # 356: paper: a call of the warm-up's end (the raising call is cheaper)
set(microbit_worst_4_32x4_max 395)                  # 359: paper: a call of the warm-up's end (the raising call is cheaper)
set(microbit_worst_5_11x3_max 279)                  # 253: sequential: the call that raises the alarm
set(microbit_worst_5_32x4_max 285)                  # 259: sequential: the call that raises the alarm
set(microbit_worst_6_11x3_max 1214)                 # 1103: epoch: a step of the next table (at most two double operations, no division)
set(microbit_worst_6_32x4_max 1198)                 # 1089: epoch: a step of the next table (at most two double operations, no division)
set(virt_worst_3_11x3_max 215)                      # 195: paper: the raising call at the warm-up's end, or one completing its record (one comparison)
set(virt_worst_3_32x4_max 226)                      # 205: paper: the raising call at the warm-up's end, or one completing its record (one comparison)
set(virt_worst_3_256x16_max 240)                    # 218: paper: the raising call at the warm-up's end, or one completing its record (one comparison)
set(virt_worst_4_11x3_max 196)                      # 178: paper: a call of the warm-up's end (the raising call is cheaper)
set(virt_worst_4_32x4_max 205)                      # 186: paper: a call of the warm-up's end (the raising call is cheaper)
set(virt_worst_4_256x16_max 222)                    # 201: paper: a call of the warm-up's end (the raising call is cheaper)
set(virt_worst_5_11x3_max 204)                      # 185: sequential: the call that raises the alarm
set(virt_worst_5_32x4_max 206)                      # 187: sequential: the call that raises the alarm
set(virt_worst_5_256x16_max 216)                    # 196: sequential: the call that raises the alarm
set(virt_worst_6_11x3_max 848)                      # 770: epoch: a step of the next table (at most two double operations, no division)
set(virt_worst_6_32x4_max 857)                      # 779: epoch: a step of the next table (at most two double operations, no division)
set(virt_worst_6_256x16_max 897)                    # 815: epoch: a step of the next table (at most two double operations, no division)
# Paper mode through the C interface (worst_case.cpp WORST_MODE 3): bdd_q16_paper_update on a run-time shape.
set(mps2-an386_worst_7_11x3_max 232)                # 210: paper through the C interface: a call of the warm-up's end (two cell evaluations)
set(mps2-an386_worst_7_32x4_max 232)                # 210: paper through the C interface: a call of the warm-up's end (two cell evaluations)
set(mps2-an386_worst_7_256x16_max 232)              # 210: paper through the C interface: a call of the warm-up's end (two cell evaluations)
set(mps2-an386_worst_8_11x3_max 254)                # 230: paper through the C interface: the raising call at the warm-up's end, or one completing its record
set(mps2-an386_worst_8_32x4_max 254)                # 230: paper through the C interface: the raising call at the warm-up's end, or one completing its record
set(mps2-an386_worst_8_256x16_max 254)              # 230: paper through the C interface: the raising call at the warm-up's end, or one completing its record
set(microbit_worst_7_11x3_max 421)                  # 382: paper through the C interface: a call of the warm-up's end (two cell evaluations)
set(microbit_worst_7_32x4_max 421)                  # 382: paper through the C interface: a call of the warm-up's end (two cell evaluations)
set(microbit_worst_8_11x3_max 543)                  # 493: paper through the C interface: the raising call at the warm-up's end, or one completing its record
set(microbit_worst_8_32x4_max 545)                  # 495: paper through the C interface: the raising call at the warm-up's end, or one completing its record
set(virt_worst_7_11x3_max 268)                      # 243: paper through the C interface: a call of the warm-up's end (two cell evaluations)
set(virt_worst_7_32x4_max 268)                      # 243: paper through the C interface: a call of the warm-up's end (two cell evaluations)
set(virt_worst_7_256x16_max 270)                    # 245: paper through the C interface: a call of the warm-up's end (two cell evaluations)
set(virt_worst_8_11x3_max 288)                      # 261: paper through the C interface: the raising call at the warm-up's end, or one completing its record
set(virt_worst_8_32x4_max 288)                      # 261: paper through the C interface: the raising call at the warm-up's end, or one completing its record
set(virt_worst_8_256x16_max 288)                    # 261: paper through the C interface: the raising call at the warm-up's end, or one completing its record
