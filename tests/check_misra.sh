#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# MISRA C:2012 over the C interface and its example, with cppcheck's MISRA addon: every rule the addon
# reports must be a deviation listed in docs/coding-rules.md ("MISRA C:2012: the C interface"), and
# every listed deviation must still be reported (so that the list cannot go stale).
#   bash tests/check_misra.sh [cppcheck]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cppcheck=${1:-cppcheck}
# The addon is a Python script: Debian's interpreter, whatever python3 is first on PATH.
python=/usr/bin/python3
[ -x "$python" ] || python=python3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
files=("$root/include/bdd/bdd.h" "$root/include/bdd/version.h" "$root/include/bdd/layout.h" "$root/examples/c/example.c"
       "$root/examples/c/deviation_example.c" "$root/examples/c/c_main.c")
(cd "$work" && "$cppcheck" --addon=misra --addon-python="$python" --std=c99 --language=c --quiet \
  -I"$root/include" -I"$root/examples/c" --template='{file}:{line}: {id}' "${files[@]}") 2>"$work/report" || {
  cat "$work/report" >&2
  echo "check_misra: cppcheck failed" >&2
  exit 1
}
if grep -v "misra-c2012-" "$work/report" | grep -q .; then
  cat "$work/report" >&2
  echo "check_misra: cppcheck reported something other than a MISRA rule (see above)" >&2
  exit 1
fi
reported=$(grep -o "misra-c2012-[0-9.]*" "$work/report" | sed 's/misra-c2012-//' | sort -u)
# The deviations: the rows of the section's table, "| 15.5 | where | why |".
listed=$(awk '/^## MISRA C:2012: the C interface/ {on = 1; next} /^## / {on = 0} on && /^\| [0-9]+\.[0-9]+ \|/ {print $2}' \
  "$root/docs/coding-rules.md" | sort -u)
[ -n "$listed" ] || { echo "check_misra: docs/coding-rules.md lists no MISRA C:2012 deviation" >&2; exit 1; }
status=0
for rule in $reported; do
  if ! grep -qx "$rule" <<<"$listed"; then
    echo "check_misra: rule $rule is reported but not a documented deviation:" >&2
    grep "misra-c2012-$rule\$" "$work/report" | sed "s|$root/||" >&2
    status=1
  fi
done
for rule in $listed; do
  if ! grep -qx "$rule" <<<"$reported"; then
    echo "check_misra: rule $rule is listed as a deviation but no longer reported: remove it from docs/coding-rules.md" >&2
    status=1
  fi
done
[ $status -eq 0 ] && echo "check_misra: $(grep -c . "$work/report") findings, all under the $(wc -w <<<"$listed") documented deviations ($(echo $listed))"
exit $status
