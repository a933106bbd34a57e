#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# Writes examples/mdp/gridworld-5x5.mdp: a slippery 5x5 gridworld, the harness's second environment.
# Only needed to regenerate the file (which is committed); the build does not run it.
#   python3 make-gridworld.py [SIDE]   # SIDE x SIDE (default 5, the committed file), to stdout
# Larger sides are the scale benchmark's (benchmarks/numpy): goal (SIDE-1, SIDE-1), hole (2,2).
#
# States r*SIDE + c (row r from the top, column c). Actions 0 north, 1 east, 2 south, 3 west. A move goes
# where intended with probability 0.8 and to either side with 0.1 each; a move into the outer wall
# stays. The goal (4,4) and a hole (2,2) are absorbing (value 0, as terminal states). The reward of a
# step is R(x') = 8 - (Manhattan distance from x' to the goal), 0 for falling into the hole: a shaped
# reward like the random walk's R(x) = 5 - |x|, so that r + gamma V-hat differs between next states.
import sys

N = int(sys.argv[1]) if len(sys.argv) > 1 else 5
if N < 3:
    sys.exit("make-gridworld.py: SIDE must be at least 3")
GOAL, HOLE, GAMMA = (N - 1, N - 1), (2, 2), 0.6
MOVES = [(-1, 0), (0, 1), (1, 0), (0, -1)]  # north, east, south, west
SIDES = {0: (3, 1), 1: (0, 2), 2: (1, 3), 3: (2, 0)}


def index(rc):
    return rc[0] * N + rc[1]


def reward(rc):
    if rc == HOLE:
        return 0
    return 8 - (abs(rc[0] - GOAL[0]) + abs(rc[1] - GOAL[1]))


def step(rc, a):
    r, c = rc[0] + MOVES[a][0], rc[1] + MOVES[a][1]
    return (r, c) if 0 <= r < N and 0 <= c < N else rc


lines = ["# bdd MDP v1",
         "# a slippery %dx%d gridworld (examples/mdp/make-gridworld.py): state r*%d+c, actions north/east/south/west,"
         % (N, N, N),
         "# 0.8 as intended and 0.1 to either side, walls stay; goal (%d,%d) = %d and hole (2,2) = %d absorbing;"
         % (GOAL[0], GOAL[1], index(GOAL), index(HOLE)),
         "# reward R(x') = 8 - |x' - goal|_1, 0 in the hole",
         "states %d" % (N * N), "actions 4", "gamma %g" % GAMMA,
         "absorbing %d %d" % (index(GOAL), index(HOLE)),
         "# x,u,x_next,probability,reward"]
for r in range(N):
    for c in range(N):
        if (r, c) in (GOAL, HOLE):
            continue
        for a in range(4):
            mass = {}
            for b, p in ((a, 0.8), (SIDES[a][0], 0.1), (SIDES[a][1], 0.1)):
                t = step((r, c), b)
                mass[t] = mass.get(t, 0) + p
            for t in sorted(mass, key=index):
                lines.append("%d,%d,%d,%.17g,%d" % (index((r, c)), a, index(t), round(mass[t], 12), reward(t)))
sys.stdout.write("\n".join(lines) + "\n")
