#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# Two heatmap.csv files of the same grid (two builds, or two implementations) compared point by point:
# a two-proportion z-test of P(detect) at every point and of P(false alarm) once per agent row (a
# clean run is shared by every adversary point of its row). Prints per quantity the points, how many
# exceed |z| = 1.96, the largest |z| and the Bonferroni 5% critical value over the points.
#   /usr/bin/python3 two_proportions.py A/heatmap.csv B/heatmap.csv
import csv
import math
import sys
from statistics import NormalDist


def load(path):
    return {(r["agent_episodes"], r["adversary_episodes"]): (int(r["trials"]), float(r["p_detect"]),
                                                             float(r["p_false_alarm"]))
            for r in csv.DictReader(open(path))}


def main(a_path, b_path):
    a, b = load(a_path), load(b_path)
    if a.keys() != b.keys():
        sys.exit("two_proportions.py: the files hold different grids")
    for column, label in ((1, "p_detect"), (2, "p_false_alarm")):
        keys = list(a) if column == 1 else list({k[0]: k for k in a}.values())
        zs = []
        for k in keys:
            (n1, *p1), (n2, *p2) = a[k], b[k]
            x1, x2 = p1[column - 1], p2[column - 1]
            pooled = (x1 * n1 + x2 * n2) / (n1 + n2)
            se = math.sqrt(pooled * (1 - pooled) * (1 / n1 + 1 / n2))
            zs.append(0.0 if se == 0 else (x1 - x2) / se)
        critical = NormalDist().inv_cdf(1 - 0.025 / len(zs))
        print("%-14s points=%d |z|>1.96: %d max|z|=%.2f Bonferroni 5%%: %.2f"
              % (label, len(zs), sum(abs(z) > 1.96 for z in zs), max(abs(z) for z in zs), critical))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: two_proportions.py A/heatmap.csv B/heatmap.csv")
    main(sys.argv[1], sys.argv[2])
