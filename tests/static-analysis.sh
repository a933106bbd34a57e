#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Static analysis with zero findings: clang-tidy (the checks of .clang-tidy) over the library, through
# tests/instantiate_all.cpp, which instantiates every header; cppcheck over the library's headers and
# the harness's sources. Each suppression in the code carries its one-line reason.
#   bash tests/static-analysis.sh          what CI runs (about 15 s of clang-tidy and cppcheck)
#   bash tests/static-analysis.sh --all    clang-tidy over src/ too (minutes; not yet free of findings)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
status=0
echo "== clang-tidy: include/bdd (tests/instantiate_all.cpp)" >&2
clang-tidy --quiet tests/instantiate_all.cpp -- -std=c++17 -Iinclude || status=1
if [[ "${1:-}" == "--all" ]]; then
  echo "== clang-tidy: src/bdd/sim" >&2
  for f in src/bdd/sim/*.cpp; do
    clang-tidy --quiet --header-filter='(include/bdd|src/bdd/sim)/' "$f" -- -std=c++17 -Iinclude -Isrc || status=1
  done
fi
echo "== cppcheck: include/bdd and src/bdd/sim" >&2
cppcheck --enable=warning,performance,portability --std=c++17 --inline-suppr --quiet --error-exitcode=1 \
  -I include -I src include/bdd/*.hpp src/bdd/sim/*.cpp || status=1
((status == 0)) && echo "static-analysis: no findings" >&2
exit $status
