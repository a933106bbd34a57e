#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The rules docs/coding-rules.md says the library follows, checked on include/bdd/ with comments and
# string literals removed: each forbidden construct is refused, except in the headers where the
# document names it as a deviation.   bash tests/check_coding_rules.sh [ROOT]
set -euo pipefail
root=${1:-$(cd "$(dirname "$0")/.." && pwd)}
# construct (an extended regex on code) @ what it is @ the headers allowed to use it (space-separated, or nothing)
rules=(
  '(^|[^_[:alnum:]])goto([^_[:alnum:]]|$)@goto@'
  '(^|[^_[:alnum:]:])new([[:space:]]+[_[:alpha:]:(]|\()@dynamic memory or placement new@extents.hpp c_handle.hpp'
  '(^|[{};])[[:space:]]*delete([[:space:]]|\[|\()@dynamic memory@'
  '(^|[^_[:alnum:]])(malloc|calloc|realloc|free)[[:space:]]*\(@the C heap@'
  '(^|[^_[:alnum:]])(throw|try|catch)([^_[:alnum:]]|$)@exceptions@'
  '(^|[^_[:alnum:]])(dynamic_cast|typeid)([^_[:alnum:]]|$)@RTTI@'
  '(^|[^_[:alnum:]])virtual([^_[:alnum:]]|$)@virtual functions@'
  '(^|[^_[:alnum:]])reinterpret_cast([^_[:alnum:]]|$)@reinterpret_cast@extents.hpp c_handle.hpp epoch_detector.hpp'
  '(^|[^_[:alnum:]])const_cast([^_[:alnum:]]|$)@const_cast@'
  '(^|[^_[:alnum:]])union([^_[:alnum:]]|$)@a union@'
  '(^|[^_[:alnum:]])(__asm__|asm)([^_[:alnum:]]|$)@inline assembly@config.hpp'
  '(^|[^_[:alnum:]])(setjmp|longjmp)([^_[:alnum:]]|$)@setjmp/longjmp@'
  '(^|[^_[:alnum:]])while[[:space:]]*\(([^0]|0[^)])@a loop without a stated bound (a while loop; every loop is a for with its bound)@'
  '(^|[^_[:alnum:]])for[[:space:]]*\([^;]*;[[:space:]]*;@a loop without a stated bound (a for without a condition)@'
  '#[[:space:]]*include[[:space:]]*<(cstdio|cstdlib|cmath|cstring|iostream|string|vector|array|algorithm|memory|new|functional|thread|mutex|atomic)>@a hosted header@'
)
status=0
n=0
for h in "$root"/include/bdd/*.hpp "$root"/include/bdd/*.h "$root"/include/bdd/detail/*.hpp; do
  n=$((n + 1))
  name=$(basename "$h")
  # code only: block comments, line comments and string literals removed (a '//' inside a string
  # goes with the string's removal first)
  code=$(sed -E 's/"([^"\\]|\\.)*"/""/g' "$h" | sed -E ':a; s@/\*([^*]|\*+[^*/])*\*+/@@g; /\/\*/ { N; ba }' |
         sed -E 's@//.*$@@')
  for rule in "${rules[@]}"; do
    IFS=@ read -r pattern what allowed <<<"$rule"
    if [[ " $allowed " != *" $name "* ]] && hits=$(grep -nE -- "$pattern" <<<"$code"); then
      echo "check_coding_rules: $name: $what (docs/coding-rules.md):" >&2
      echo "$hits" | head -3 | sed 's/^/    /' >&2
      status=1
    fi
  done
done
((status == 0)) && echo "check_coding_rules: $n headers follow docs/coding-rules.md"
exit $status
