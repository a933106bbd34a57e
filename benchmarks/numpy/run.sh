#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# bdd-sim against a numpy implementation of the same trials (bdd_numpy.py, vectorised over trials):
# CPU seconds of each on one thread, the same grid points, trials and seed, on every shipped MDP and
# a generated slippery 100x100 gridworld (10^4 states); then one heatmap point on the 100x100 and a
# 300x300 gridworld (9*10^4 states): wall time and peak memory. Prints the tables and writes them
# into docs/harness.md (between its numpy-benchmark markers).
#   bash benchmarks/numpy/run.sh            # about 2 minutes
#   BDD_BENCH_MILLION=1 bash benchmarks/numpy/run.sh   # also a 1000x1000 gridworld (10^6 states)
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$(pwd)
# numpy from Debian, run with Debian's python (the python3 on PATH may be another one).
if ! /usr/bin/python3 -c "import numpy" 2>/dev/null; then
  if [ "$(id -u)" = 0 ]; then
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq python3-numpy >/dev/null
  else
    sudo apt-get update -qq && sudo DEBIAN_FRONTEND=noninteractive apt-get install -y -qq python3-numpy >/dev/null
  fi
fi
command -v /usr/bin/time >/dev/null || { echo "run.sh: needs /usr/bin/time (Debian package time)" >&2; exit 2; }
cmake --preset default >/dev/null
cmake --build --preset default --target bdd-sim >/dev/null
sim=$root/build/default/examples/bdd-sim
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 MKL_NUM_THREADS=1
/usr/bin/python3 examples/mdp/make-gridworld.py 100 > "$work/grid100.mdp"
/usr/bin/python3 examples/mdp/make-gridworld.py 300 > "$work/grid300.mdp"

cpu_seconds() {  # user + system seconds of a command, its output to $work/out
  /usr/bin/time -f "%U %S" -o "$work/time" "$@" > "$work/out" 2>/dev/null
  awk '{printf "%.2f", $1 + $2}' "$work/time"
}
six="--agent-episodes 2,6,10 --adversary-episodes 1,3 --trials 200"
rows=""
compare() {  # name, mdp argument (or empty), grid options
  local name=$1 mdp=$2 grid=$3 mdp_args=() sim_s np_s
  [ -n "$mdp" ] && mdp_args=(--mdp "$mdp")
  # shellcheck disable=SC2086
  sim_s=$(cpu_seconds "$sim" heatmap "${mdp_args[@]}" $grid --threads 1 --seed 1 --out-dir "$work/sim")
  # shellcheck disable=SC2086
  np_s=$(cpu_seconds /usr/bin/python3 benchmarks/numpy/bdd_numpy.py "${mdp_args[@]}" $grid --seed 1)
  local ratio
  ratio=$(awk -v a="$np_s" -v b="$sim_s" 'BEGIN { printf "%.1f", a / (b > 0.005 ? b : 0.005) }')
  rows+="| $name | ${grid//--/} | $sim_s | $np_s | **${ratio}x** |"$'\n'
  echo "$name: bdd-sim $sim_s s, numpy $np_s s, ${ratio}x" >&2
}
compare "random walk (11x3)" "" "$six"
for f in frozenlake-4x4 frozenlake-8x8 cliffwalking-4x12 gridworld-5x5; do
  compare "$f" "examples/mdp/$f.mdp" "$six"
done
compare "taxi (500x6)" examples/mdp/taxi.mdp "--agent-episodes 2,6,10 --adversary-episodes 1,2,3 --trials 100"
compare "gridworld 100x100 (10^4 x 4)" "$work/grid100.mdp" "--agent-episodes 20 --adversary-episodes 2,4 --trials 20"

scale=""
point() {  # name, file
  /usr/bin/time -f "%e %M" -o "$work/time" "$sim" heatmap --mdp "$2" --agent-episodes 20 --adversary-episodes 2 \
    --trials 4 --threads 1 --out-dir "$work/point" >/dev/null 2>&1
  read -r wall kb < "$work/time"
  scale+="| $1 | $wall | $((kb / 1024)) |"$'\n'
  echo "$1: $wall s, $((kb / 1024)) MiB" >&2
}
point "gridworld 100x100 (10^4 states)" "$work/grid100.mdp"
point "gridworld 300x300 (9*10^4 states)" "$work/grid300.mdp"
if [ "${BDD_BENCH_MILLION:-0}" = 1 ]; then
  /usr/bin/python3 examples/mdp/make-gridworld.py 1000 > "$work/grid1000.mdp"
  point "gridworld 1000x1000 (10^6 states)" "$work/grid1000.mdp"
fi

table="CPU seconds on one thread (\`bash benchmarks/numpy/run.sh\`; bdd-sim \`heatmap --threads 1\`, numpy $(/usr/bin/python3 -c 'import numpy; print(numpy.__version__)') with \`OPENBLAS_NUM_THREADS=1\`; the same points, trials and seed):

| MDP | grid | bdd-sim (s) | numpy (s) | bdd-sim faster by |
|---|---|---|---|---|
${rows}
One heatmap point (\`--agent-episodes 20 --adversary-episodes 2 --trials 4\`, t_c = 10,000, one thread):

| MDP | wall time (s) | peak memory (MiB) |
|---|---|---|
${scale}"
printf '%s\n' "$table"
/usr/bin/python3 - "$root/docs/harness.md" "$table" <<'EOF'
import sys
path, table = sys.argv[1], sys.argv[2]
text = open(path).read()
begin, end = "<!-- numpy-benchmark:begin -->", "<!-- numpy-benchmark:end -->"
if begin not in text or end not in text:
    sys.exit("run.sh: docs/harness.md has no numpy-benchmark markers")
head, rest = text.split(begin, 1)
_, tail = rest.split(end, 1)
open(path, "w").write(head + begin + "\n" + table.rstrip("\n") + "\n" + end + tail)
EOF
echo "wrote docs/harness.md" >&2
