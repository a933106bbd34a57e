#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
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
echo "== Monte Carlo heatmap (the paper's Fig. 3), 200 trials per point, paper mode (Algorithm 1 at t_c)"
"$sim" heatmap --trials 200 --out-dir "$out/heatmap"
echo "== the same grid and seeds in sequential mode (anytime-valid, alpha = 0.05, sigma from the reward range)"
"$sim" heatmap --trials 200 --mode sequential --out-dir "$out/heatmap-sequential"
echo "== ... and at 5x the detection length, with sigma = 1.5 (an assumption about the kernel's spread)"
"$sim" heatmap --trials 200 --mode sequential --sigma 1.5 --detect-steps 50000 --out-dir "$out/heatmap-sequential-50k"
echo "== a second environment: the slippery 5x5 gridworld (examples/mdp/gridworld-5x5.mdp, 100 cells against 33)"
"$sim" heatmap --trials 200 --mdp examples/mdp/gridworld-5x5.mdp --agent-episodes 10..100:10 \
  --adversary-episodes 1..10 --out-dir "$out/gridworld"
echo "== a standard benchmark: FrozenLake 8x8, slippery (examples/mdp/frozenlake-8x8.mdp, 256 cells)"
"$sim" heatmap --trials 200 --mdp examples/mdp/frozenlake-8x8.mdp --agent-episodes 100..1000:100 \
  --adversary-episodes 1..10 --out-dir "$out/frozenlake-8x8"
echo "== late and intermittent attacks: cumulative sequential vs epoch detector (sigma = 1.5)"
"$sim" delay --trials 100 --sigma 1.5 --adversary-episodes 1 --out-dir "$out/delay"
echo "== ROC: BDD's three modes against a pooled and a per-cell CUSUM of the TD error, on the same streams"
"$sim" roc --trials 500 --out-dir "$out/roc"
echo "== ... and a late attack (after 5000 clean samples, t_c = 20000): the delay at a 5% false-alarm rate"
"$sim" roc --trials 500 --attack async:5000 --detect-steps 20000 --out-dir "$out/roc-late"
echo "== choosing min_samples: the latched alarm by t_c = 50000 against the latch's first test (sigma = 1.5)"
"$sim" min-samples --sigma 1.5 --detect-steps 50000 --min-samples 1,100,1000,3000,10000,30000,50000 \
  --out-dir "$out/min-samples"
echo "== epsilon_bar from the training data alone (bootstrap) against the oracle"
"$sim" epsilon --trials 100 --out-dir "$out/epsilon"
echo "== beyond tables: a model-free LQR agent, a least-squares adversary, the calibrated deviation detector"
"$sim" lqr --plant examples/lqr/double-integrator.lqr --trials 100 --out-dir "$out/lqr-double-integrator"
"$sim" lqr --plant examples/lqr/cartpole.lqr --train-list 1000,2000,5000,10000,20000 --trials 100 \
  --out-dir "$out/lqr-cartpole"
echo "== beyond tables, nonlinear: the cart-pole, a tile-coded Q-learning agent, a nearest-neighbour adversary"
"$sim" cartpole --trials 30 --adversary-list 30,100,300,1000 --out-dir "$out/cartpole-tile-coding"
echo "== the dual problem, no adversary: the plant changes after training (a step in A's last diagonal entry)"
"$sim" plant-drift --plant examples/lqr/double-integrator.lqr --sizes 0.01,0.02,0.03,0.05,0.1,0.2 --trials 100 \
  --out-dir "$out/drift-double-integrator"
"$sim" plant-drift --plant examples/lqr/cartpole.lqr --train 5000 --sizes 0.01,0.02,0.03,0.05,0.1,0.2 --trials 100 \
  --out-dir "$out/drift-cartpole"
echo "== theory checks: BDPM against the theorems' limits, the adversary's drift against t_b"
"$sim" theory --trials 4 --detect-list 1000,10000,100000,1000000 --out-dir "$out/theory"
echo "figures in $out/: single/single.svg, {heatmap{,-sequential,-sequential-50k},gridworld,frozenlake-8x8}/heatmap_{detect,false_alarm}.svg,"
echo "lqr-{double-integrator,cartpole}/lqr_{detect,false_alarm,drift}.svg, cartpole-tile-coding/cartpole_{detect,false_alarm,drift}.svg,"
echo "drift-{double-integrator,cartpole}/drift_{delay,detect}.svg, theory/theory_{tc,tb}.svg, delay/delay_{lag,fraction}.svg, roc{,-late}/roc.svg, min-samples/min_samples.svg (a CSV beside each), epsilon/epsilon.csv"
