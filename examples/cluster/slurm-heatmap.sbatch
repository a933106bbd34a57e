#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The heatmap as a Slurm job array: one task per shard, then a dependent job merges them.
#   sbatch --array=0-15 examples/cluster/slurm-heatmap.sbatch        (16 shards)
#   sbatch --dependency=afterok:<array job id> --wrap \
#     "build/default/examples/bdd-sim merge --out-dir results/heatmap results/shards/*.csv"
# Every shard runs the same options; the seed gives each trial its own stream whatever the shard or
# thread count, so the merged files equal an unsharded run's byte for byte.
#SBATCH --job-name=bdd-heatmap
#SBATCH --cpus-per-task=4
#SBATCH --time=01:00:00
#SBATCH --output=results/shards/slurm-%A_%a.log
set -euo pipefail
sim=${BDD_SIM:-build/default/examples/bdd-sim}
shards=${SLURM_ARRAY_TASK_COUNT:?run as a job array (sbatch --array=0-N)}
index=${SLURM_ARRAY_TASK_ID:?run as a job array}
mkdir -p results/shards
"$sim" heatmap --trials 1000 --threads "${SLURM_CPUS_PER_TASK:-1}" --shard "$index/$shards" \
  --shard-out "results/shards/$index.csv" --out-dir results/shards
