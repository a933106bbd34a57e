#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Static analysis with zero findings: clang-tidy (the checks of .clang-tidy) over the library, through
# tests/instantiate_all.cpp, which instantiates every header, and over the harness's sources; cppcheck
# over the library's headers and the harness's sources. Each suppression in the code carries its
# one-line reason.
#   bash tests/static-analysis.sh      (about 80 s of CPU, spread over the cores)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
status=0
echo "== clang-tidy: include/bdd (tests/instantiate_all.cpp)" >&2
clang-tidy --quiet tests/instantiate_all.cpp -- -std=c++17 -Iinclude || status=1
echo "== clang-tidy: src/bdd/sim" >&2
# One process per source file, as many at once as there are cores; any finding fails the run.
printf '%s\0' src/bdd/sim/*.cpp |
  xargs -0 -I '{}' -P "$(nproc 2>/dev/null || echo 2)" \
    clang-tidy --quiet --header-filter='(include/bdd|src/bdd/sim)/' '{}' -- -std=c++17 -Iinclude -Isrc || status=1
echo "== cppcheck: include/bdd and src/bdd/sim" >&2
cppcheck --enable=warning,performance,portability --std=c++17 --inline-suppr --quiet --error-exitcode=1 \
  -I include -I src include/bdd/*.hpp src/bdd/sim/*.cpp || status=1
((status == 0)) && echo "static-analysis: no findings" >&2
exit $status
