#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Runs every libFuzzer target for longer than CTest does, from its committed seed corpus, and prints
# each one's executions. New interesting inputs collect in build/fuzz-corpus/NAME (not committed);
# a crash is written to build/fuzz-crashes/ and fails the script.
#   bash tests/fuzz/run.sh [SECONDS_PER_TARGET] [TARGET...]     default 600 s, every target
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
seconds="${1:-600}"
shift || true
targets=("$@")
((${#targets[@]})) || targets=(detector fixed epoch readers snapshot args c_api output c_families restore)
bash toolchain/install-deps.sh cross
cmake --preset asan-clang >/dev/null
cmake --build --preset asan-clang -j "$(nproc 2>/dev/null || echo 2)" --target "${targets[@]/#/fuzz_}"
mkdir -p build/fuzz-crashes
status=0
for t in "${targets[@]}"; do
  mkdir -p "build/fuzz-corpus/$t"
  echo "== fuzz_$t for $seconds s" >&2
  if ! UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 "build/asan-clang/tests/fuzz/fuzz_$t" \
      -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="build/fuzz-crashes/$t-" "build/fuzz-corpus/$t" "tests/fuzz/corpus/$t" 2>"build/fuzz-$t.log"; then
    status=1
    echo "fuzz_$t: FINDING (see build/fuzz-$t.log and build/fuzz-crashes/)" >&2
  fi
  printf 'fuzz_%-9s %s\n' "$t" "$(grep -E '^stat::number_of_executed_units' "build/fuzz-$t.log" | awk '{print $2}') executions"
done
exit $status
