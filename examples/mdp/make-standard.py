#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# Writes the standard tabular benchmarks as '# bdd MDP v1' files, from each environment's documented
# rules (written here from the rules, not from any implementation):
#   frozenlake-4x4.mdp, frozenlake-8x8.mdp, cliffwalking-4x12.mdp, taxi.mdp
# Only needed to regenerate the files (which are committed); the build does not run it.
#   python3 examples/mdp/make-standard.py [OUT_DIR]      default: the folder of this script
#
# What differs from the usual episodic setting, for every file: the harness starts an episode at a
# uniformly random non-absorbing state (not at a fixed start), and its terminal states are absorbing
# states of value 0. The discount is the file's own (the environments define none): 0.9.
import os
import sys

GAMMA = 0.9


def write(path, comment, states, actions, absorbing, rows):
    """rows: (x, u, x_next, probability, reward); a (x, u) may list a next state more than once."""
    merged = {}
    for x, u, t, p, r in rows:
        key = (x, u, t)
        if key in merged:
            old_p, old_r = merged[key]
            if old_r != r:
                raise SystemExit(f"{path}: ({x},{u})->{t} with rewards {old_r} and {r}")
            merged[key] = (old_p + p, r)
        else:
            merged[key] = (p, r)
    lines = ["# bdd MDP v1"] + ["# " + c for c in comment]
    lines += [f"states {states}", f"actions {actions}", f"gamma {GAMMA:g}"]
    if absorbing:
        lines.append("absorbing " + " ".join(str(s) for s in sorted(absorbing)))
    lines.append("# x,u,x_next,probability,reward")
    for (x, u, t), (p, r) in sorted(merged.items()):
        lines.append(f"{x},{u},{t},{p:.17g},{r:g}")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


# ---- FrozenLake: slippery; the intended move and the two perpendicular ones with 1/3 each ----------
FROZEN_4 = ["SFFF", "FHFH", "FFFH", "HFFG"]
FROZEN_8 = ["SFFFFFFF", "FFFFFFFF", "FFFHFFFF", "FFFFFHFF", "FFFHFFFF", "FHHFFFHF", "FHFFHFHF", "FFFHFFFG"]
# actions 0 left, 1 down, 2 right, 3 up; a move off the grid stays
FROZEN_MOVES = [(0, -1), (1, 0), (0, 1), (-1, 0)]


def frozenlake(path, grid):
    n = len(grid)
    absorbing = [r * n + c for r in range(n) for c in range(n) if grid[r][c] in "HG"]
    rows = []
    for r in range(n):
        for c in range(n):
            if grid[r][c] in "HG":
                continue
            for a in range(4):
                for b in ((a - 1) % 4, a, (a + 1) % 4):  # the two perpendicular moves and the intended one
                    rr, cc = r + FROZEN_MOVES[b][0], c + FROZEN_MOVES[b][1]
                    if not (0 <= rr < n and 0 <= cc < n):
                        rr, cc = r, c
                    rows.append((r * n + c, a, rr * n + cc, 1.0 / 3.0, 1 if grid[rr][cc] == "G" else 0))
    write(path, [f"FrozenLake {n}x{n}, slippery (examples/mdp/make-standard.py): state row*{n}+col, actions",
                 "left/down/right/up, each move as intended or to either perpendicular side with 1/3;",
                 "holes and the goal absorbing; reward 1 on reaching the goal, 0 otherwise; map " + "/".join(grid)],
          n * n, 4, absorbing, rows)


# ---- CliffWalking 4x12: -1 a step; into the cliff -100 and back to the start; the goal absorbing ---
def cliffwalking(path):
    h, w = 4, 12
    start, goal = (3, 0), (3, 11)
    cliff = {(3, c) for c in range(1, 11)}
    moves = [(-1, 0), (0, 1), (1, 0), (0, -1)]  # up, right, down, left; off the grid stays
    index = lambda rc: rc[0] * w + rc[1]
    # The cliff's cells are never occupied (a step into one returns to the start): absorbing, so that
    # no episode starts in one; they keep Q-hat 0 and are never visited.
    absorbing = [index(goal)] + [index(rc) for rc in sorted(cliff)]
    rows = []
    for r in range(h):
        for c in range(w):
            if (r, c) == goal or (r, c) in cliff:
                continue
            for a in range(4):
                rr, cc = r + moves[a][0], c + moves[a][1]
                if not (0 <= rr < h and 0 <= cc < w):
                    rr, cc = r, c
                if (rr, cc) in cliff:
                    rows.append((index((r, c)), a, index(start), 1.0, -100))
                else:
                    rows.append((index((r, c)), a, index((rr, cc)), 1.0, -1))
    write(path, ["CliffWalking 4x12 (examples/mdp/make-standard.py): state row*12+col, actions up/right/down/left,",
                 "deterministic; -1 a step; a step into the cliff (row 3, columns 1-10) costs -100 and returns to",
                 "the start (3,0); the goal (3,11) absorbing; the cliff's cells absorbing and never entered"],
          h * w, 4, absorbing, rows)


# ---- Taxi: 5x5 grid, four landmarks; -1 a step, -10 an illegal pick-up or drop-off, +20 the delivery --
TAXI_MAP = ["+---------+",
            "|R: | : :G|",
            "| : | : : |",
            "| : : : : |",
            "| | : | : |",
            "|Y| : |B: |",
            "+---------+"]
LANDMARKS = [(0, 0), (0, 4), (4, 0), (4, 3)]  # R, G, Y, B


def taxi(path):
    def state(row, col, passenger, destination):  # passenger 0-3 at a landmark, 4 in the taxi
        return ((row * 5 + col) * 5 + passenger) * 4 + destination

    def wall_east(row, col):  # a wall between (row, col) and (row, col + 1)
        return TAXI_MAP[row + 1][2 * col + 2] == "|"

    absorbing, rows = [], []
    for row in range(5):
        for col in range(5):
            for passenger in range(5):
                for destination in range(4):
                    x = state(row, col, passenger, destination)
                    if passenger == destination:  # delivered: the episode is over
                        absorbing.append(x)
                        continue
                    for a in range(6):
                        nr, nc, np_, reward = row, col, passenger, -1
                        if a == 0:  # south
                            nr = min(row + 1, 4)
                        elif a == 1:  # north
                            nr = max(row - 1, 0)
                        elif a == 2 and col < 4 and not wall_east(row, col):  # east
                            nc = col + 1
                        elif a == 3 and col > 0 and not wall_east(row, col - 1):  # west
                            nc = col - 1
                        elif a == 4:  # pick up: the passenger waiting where the taxi is
                            if passenger < 4 and LANDMARKS[passenger] == (row, col):
                                np_ = 4
                            else:
                                reward = -10
                        elif a == 5:  # drop off: at the destination it is the delivery
                            if passenger == 4 and (row, col) == LANDMARKS[destination]:
                                np_, reward = destination, 20
                            elif passenger == 4 and (row, col) in LANDMARKS:
                                np_ = LANDMARKS.index((row, col))  # left to wait at another landmark
                            else:
                                reward = -10
                        rows.append((x, a, state(nr, nc, np_, destination), 1.0, reward))
    write(path, ["Taxi (examples/mdp/make-standard.py): state ((row*5+col)*5+passenger)*4+destination, passenger",
                 "0-3 at landmark R/G/Y/B or 4 in the taxi; actions south/north/east/west/pick-up/drop-off;",
                 "deterministic, walls as in the usual map; -1 a step, -10 an illegal pick-up or drop-off,",
                 "+20 the delivery, after which the state (passenger at the destination) is absorbing"],
          500, 6, absorbing, rows)


out = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
frozenlake(os.path.join(out, "frozenlake-4x4.mdp"), FROZEN_4)
frozenlake(os.path.join(out, "frozenlake-8x8.mdp"), FROZEN_8)
cliffwalking(os.path.join(out, "cliffwalking-4x12.mdp"))
taxi(os.path.join(out, "taxi.mdp"))
