# SPDX-License-Identifier: MIT
# Upper bounds on the largest single update() call (worst_case.cmake), instructions, Q16.16: what was
# measured (docs/cost.md) plus about 10%, so that a regression fails CI. No call is O(cells)
# or transcendental: the largest are a bounded piece of work each (every one within 4x its mode's
# mean without an alarm, worst_case.cmake).
#                                              measured  the largest call
set(mps2-an386_worst_0_11x3_max 204)                # 185: paper: a call of the warm-up's end (two cell evaluations)
set(mps2-an386_worst_0_32x4_max 206)                # 187: paper: a call of the warm-up's end (two cell evaluations)
set(mps2-an386_worst_0_256x16_max 226)              # 205: paper: a call of the warm-up's end (two cell evaluations)
set(mps2-an386_worst_1_11x3_max 110)                # 100: sequential: its longest path (the test of a cell)
set(mps2-an386_worst_1_32x4_max 109)                # 99: sequential: its longest path (the test of a cell)
set(mps2-an386_worst_1_256x16_max 118)              # 107: sequential: its longest path (the test of a cell)
set(mps2-an386_worst_2_11x3_max 488)                # 444: epoch: a step of the next table (at most two double operations, no division)
set(mps2-an386_worst_2_32x4_max 495)                # 450: epoch: a step of the next table (at most two double operations, no division)
set(mps2-an386_worst_2_256x16_max 510)              # 464: epoch: a step of the next table (at most two double operations, no division)
set(microbit_worst_0_11x3_max 502)                  # 456: paper: a call of the warm-up's end (two cell evaluations)
set(microbit_worst_0_32x4_max 490)                  # 445: paper: a call of the warm-up's end (two cell evaluations)
set(microbit_worst_1_11x3_max 292)                  # 265: sequential: its longest path (the test of a cell)
set(microbit_worst_1_32x4_max 299)                  # 272: sequential: its longest path (the test of a cell)
set(microbit_worst_2_11x3_max 1216)                 # 1105: epoch: a step of the next table (at most two double operations, no division)
set(microbit_worst_2_32x4_max 1200)                 # 1091: epoch: a step of the next table (at most two double operations, no division)
set(virt_worst_0_11x3_max 257)                      # 234: paper: a call of the warm-up's end (two cell evaluations)
set(virt_worst_0_32x4_max 257)                      # 234: paper: a call of the warm-up's end (two cell evaluations)
set(virt_worst_0_256x16_max 276)                    # 251: paper: a call of the warm-up's end (two cell evaluations)
set(virt_worst_1_11x3_max 178)                      # 162: sequential: its longest path (the test of a cell)
set(virt_worst_1_32x4_max 183)                      # 166: sequential: its longest path (the test of a cell)
set(virt_worst_1_256x16_max 193)                    # 175: sequential: its longest path (the test of a cell)
set(virt_worst_2_11x3_max 831)                      # 755: epoch: a step of the next table (at most two double operations, no division)
set(virt_worst_2_32x4_max 839)                      # 763: epoch: a step of the next table (at most two double operations, no division)
set(virt_worst_2_256x16_max 864)                    # 785: epoch: a step of the next table (at most two double operations, no division)
# The scenarios that raise the alarm (worst_case.cpp WORST_ALARM 1 and 2).
set(mps2-an386_worst_3_11x3_max 229)                # 208: paper: the raising call at the warm-up's end, or one completing its record (one comparison)
set(mps2-an386_worst_3_32x4_max 231)                # 210: paper: the raising call at the warm-up's end, or one completing its record (one comparison)
set(mps2-an386_worst_3_256x16_max 252)              # 229: paper: the raising call at the warm-up's end, or one completing its record (one comparison)
set(mps2-an386_worst_4_11x3_max 204)                # 185: paper: a call of the warm-up's end (the raising call is cheaper)
set(mps2-an386_worst_4_32x4_max 206)                # 187: paper: a call of the warm-up's end (the raising call is cheaper)
set(mps2-an386_worst_4_256x16_max 226)              # 205: paper: a call of the warm-up's end (the raising call is cheaper)
set(mps2-an386_worst_5_11x3_max 116)                # 105: sequential: the call that raises the alarm
set(mps2-an386_worst_5_32x4_max 114)                # 104: sequential: the call that raises the alarm
set(mps2-an386_worst_5_256x16_max 123)              # 112: sequential: the call that raises the alarm
set(mps2-an386_worst_6_11x3_max 494)                # 449: epoch: a step of the next table (at most two double operations, no division)
set(mps2-an386_worst_6_32x4_max 502)                # 456: epoch: a step of the next table (at most two double operations, no division)
set(mps2-an386_worst_6_256x16_max 518)              # 471: epoch: a step of the next table (at most two double operations, no division)
set(microbit_worst_3_11x3_max 563)                  # 512: paper: the raising call at the warm-up's end, or one completing its record (one comparison)
set(microbit_worst_3_32x4_max 556)                  # 505: paper: the raising call at the warm-up's end, or one completing its record (one comparison)
set(microbit_worst_4_11x3_max 508)                  # 462: paper: a call of the warm-up's end (the raising call is cheaper)
set(microbit_worst_4_32x4_max 496)                  # 451: paper: a call of the warm-up's end (the raising call is cheaper)
set(microbit_worst_5_11x3_max 292)                  # 265: sequential: the call that raises the alarm
set(microbit_worst_5_32x4_max 299)                  # 272: sequential: the call that raises the alarm
set(microbit_worst_6_11x3_max 1214)                 # 1104: epoch: a step of the next table (at most two double operations, no division)
set(microbit_worst_6_32x4_max 1200)                 # 1091: epoch: a step of the next table (at most two double operations, no division)
set(virt_worst_3_11x3_max 279)                      # 254: paper: the raising call at the warm-up's end, or one completing its record (one comparison)
set(virt_worst_3_32x4_max 288)                      # 262: paper: the raising call at the warm-up's end, or one completing its record (one comparison)
set(virt_worst_3_256x16_max 307)                    # 279: paper: the raising call at the warm-up's end, or one completing its record (one comparison)
set(virt_worst_4_11x3_max 260)                      # 236: paper: a call of the warm-up's end (the raising call is cheaper)
set(virt_worst_4_32x4_max 260)                      # 236: paper: a call of the warm-up's end (the raising call is cheaper)
set(virt_worst_4_256x16_max 276)                    # 251: paper: a call of the warm-up's end (the raising call is cheaper)
set(virt_worst_5_11x3_max 205)                      # 186: sequential: the call that raises the alarm
set(virt_worst_5_32x4_max 207)                      # 188: sequential: the call that raises the alarm
set(virt_worst_5_256x16_max 217)                    # 197: sequential: the call that raises the alarm
set(virt_worst_6_11x3_max 844)                      # 767: epoch: a step of the next table (at most two double operations, no division)
set(virt_worst_6_32x4_max 854)                      # 776: epoch: a step of the next table (at most two double operations, no division)
set(virt_worst_6_256x16_max 893)                    # 812: epoch: a step of the next table (at most two double operations, no division)
# Paper mode through the C interface (worst_case.cpp WORST_MODE 3): bdd_q16_paper_update on a run-time shape.
set(mps2-an386_worst_7_11x3_max 222)                # 202: paper through the C interface: a call of the warm-up's end (two cell evaluations)
set(mps2-an386_worst_7_32x4_max 222)                # 202: paper through the C interface: a call of the warm-up's end (two cell evaluations)
set(mps2-an386_worst_7_256x16_max 222)              # 202: paper through the C interface: a call of the warm-up's end (two cell evaluations)
set(mps2-an386_worst_8_11x3_max 249)                # 226: paper through the C interface: the raising call at the warm-up's end, or one completing its record
set(mps2-an386_worst_8_32x4_max 249)                # 226: paper through the C interface: the raising call at the warm-up's end, or one completing its record
set(mps2-an386_worst_8_256x16_max 249)              # 226: paper through the C interface: the raising call at the warm-up's end, or one completing its record
set(microbit_worst_7_11x3_max 615)                  # 559: paper through the C interface: a call of the warm-up's end (two cell evaluations)
set(microbit_worst_7_32x4_max 615)                  # 559: paper through the C interface: a call of the warm-up's end (two cell evaluations)
set(microbit_worst_8_11x3_max 663)                  # 603: paper through the C interface: the raising call at the warm-up's end, or one completing its record
set(microbit_worst_8_32x4_max 663)                  # 603: paper through the C interface: the raising call at the warm-up's end, or one completing its record
set(virt_worst_7_11x3_max 283)                      # 257: paper through the C interface: a call of the warm-up's end (two cell evaluations)
set(virt_worst_7_32x4_max 283)                      # 257: paper through the C interface: a call of the warm-up's end (two cell evaluations)
set(virt_worst_7_256x16_max 285)                    # 259: paper through the C interface: a call of the warm-up's end (two cell evaluations)
set(virt_worst_8_11x3_max 305)                      # 277: paper through the C interface: the raising call at the warm-up's end, or one completing its record
set(virt_worst_8_32x4_max 305)                      # 277: paper through the C interface: the raising call at the warm-up's end, or one completing its record
set(virt_worst_8_256x16_max 305)                    # 277: paper through the C interface: the raising call at the warm-up's end, or one completing its record
