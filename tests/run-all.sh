#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds, and runs every test in the release build
# and again under the address and undefined-behaviour sanitizers.
#   bash tests/run-all.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bash toolchain/install-deps.sh cross

jobs=$(nproc 2>/dev/null || echo 2)
for preset in default asan; do
  echo "== $preset: configure, build, test" >&2
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j "$jobs"
  ctest --preset "$preset"
done
