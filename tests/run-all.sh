#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The whole test suite: installs what is missing, builds, and runs every test in the release build;
# the library's suites again under GCC's address and undefined-behaviour sanitizers; the library's,
# the harness's and the libFuzzer targets (each for a short fixed time) under clang's; then the Slurm
# job array for real on a one-node Slurm of this machine's own (examples/cluster/test-slurm.sh).
#   bash tests/run-all.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bash toolchain/install-deps.sh cross

jobs=$(nproc 2>/dev/null || echo 2)
for preset in default asan asan-clang; do
  echo "== $preset: configure, build, test" >&2
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j "$jobs"
  ctest --preset "$preset"
done
echo "== the Slurm job array and its merge, on a one-node Slurm" >&2
bash examples/cluster/test-slurm.sh build/default/examples/bdd-sim
