#!/usr/bin/env bash
# The main job: installs what is missing, builds, runs the paper's random-walk experiment and writes
# the figures (SVG + CSV) into results/ (or the folder given as the first argument).
#   bash examples/run-experiment.sh [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-results}"
bash toolchain/install-deps.sh
cmake --preset default >/dev/null
cmake --build --preset default -j "$(nproc 2>/dev/null || echo 2)" --target bdd-sim
sim=build/default/examples/bdd-sim

echo "== single instance (the paper's Fig. 2): agent 5 episodes, adversary 1 episode"
"$sim" single --out-dir "$out/single"
echo "== Monte Carlo heatmap (the paper's Fig. 3), 200 trials per point"
"$sim" heatmap --trials 200 --out-dir "$out/heatmap"
echo "== theory checks: BDPM against the theorems' limits, the adversary's drift against t_b"
"$sim" theory --trials 4 --detect-list 1000,10000,100000,1000000 --out-dir "$out/theory"
echo "figures in $out/: single/single.svg, heatmap/heatmap_detect.svg, heatmap/heatmap_false_alarm.svg,"
echo "theory/theory_tc.svg, theory/theory_tb.svg (and a CSV beside each)"
