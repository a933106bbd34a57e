#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The heatmap as a Slurm job array: one task per shard, then a dependent job merges them.
#   sbatch --array=0-15 examples/cluster/slurm-heatmap.sbatch [heatmap options]     (16 shards)
#   sbatch --dependency=afterok:<array job id> --wrap \
#     "build/default/examples/bdd-sim merge --out-dir results/heatmap results/shards/*.csv"
# Every shard runs the same options; the seed gives each trial its own stream whatever the shard or
# thread count, so the merged files equal an unsharded run's byte for byte.
#   heatmap options  the arguments after the script (the grid, --trials, --seed, ...); none:
#                    --trials 1000 on the default grid
#   CPUs a shard     --cpus-per-task on sbatch's command line (it overrides the 4 below); the shard
#                    runs that many threads
#   BDD_SIM          the bdd-sim binary (default build/default/examples/bdd-sim, from the submission
#                    directory, which is the job's working directory)
#   BDD_SHARD_DIR    where the shard files go (default results/shards; created if missing): a folder
#                    every node sees, the one the merge job reads
# The log goes to the submission directory (Slurm opens it before the script runs, so it cannot be
# in a folder the script creates).
#SBATCH --job-name=bdd-heatmap
#SBATCH --cpus-per-task=4
#SBATCH --time=01:00:00
#SBATCH --output=bdd-heatmap-%A_%a.log
set -euo pipefail
sim=${BDD_SIM:-build/default/examples/bdd-sim}
shard_dir=${BDD_SHARD_DIR:-results/shards}
shards=${SLURM_ARRAY_TASK_COUNT:?run as a job array (sbatch --array=0-N)}
index=${SLURM_ARRAY_TASK_ID:?run as a job array}
if [ $# -eq 0 ]; then set -- --trials 1000; fi
mkdir -p "$shard_dir"
"$sim" heatmap "$@" --threads "${SLURM_CPUS_PER_TASK:-1}" --shard "$index/$shards" \
  --shard-out "$shard_dir/$index.csv" --out-dir "$shard_dir"
