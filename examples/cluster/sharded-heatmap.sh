#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# A heatmap as N independent shards on one machine's cores with GNU parallel, merged at the end; the
# merged files are byte-identical to an unsharded run of the same grid (CTest checks it).
#   bash examples/cluster/sharded-heatmap.sh SIM OUT_DIR N [heatmap options...]
# On a cluster, run the shards as a job array instead: examples/cluster/slurm-heatmap.sbatch.
set -euo pipefail
sim="$1"
out="$2"
shards="$3"
shift 3
mkdir -p "$out/shards"
# --halt now,fail=1: one failed shard stops the others and fails the run (no merge of a partial grid)
seq 0 $((shards - 1)) | parallel --halt now,fail=1 \
  "$sim" heatmap "$@" --threads 1 --shard "{}/$shards" --shard-out "$out/shards/{}.csv" --out-dir "$out/shards"
"$sim" merge --out-dir "$out" "$out"/shards/*.csv
