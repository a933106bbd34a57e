#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Docs and comments describe the code as it is; its history goes to CHANGELOG.md and the commit
# messages. Fails on:
#   - an issue or session number, or a numbered development round, in any of the project's files;
#   - a measured change written "N -> M" (or with an arrow) in include/, docs/ and README.md, the
#     text a reader takes for the current state (a product's widths, 32x32->64, are not a change).
#   bash tests/check_history.sh
set -euo pipefail
cd "$(dirname "$0")/.."
export LC_ALL=C.UTF-8
mapfile -t files < <(git ls-files 2>/dev/null || find . -type f -not -path './build/*' -not -path './.git/*')
status=0
history='[Ii]ssues? #[0-9]|[Ss]essions? [0-9]|([Dd]evelopment|numbered) rounds?'
change='[0-9][0-9.,]*[ )]*(->|→) *[0-9]'
widths='[0-9][x×][0-9]+ *(->|→) *[0-9]'
for f in "${files[@]}"; do
  f=${f#./}
  case "$f" in
    CHANGELOG.md | tests/check_history.sh | tests/fuzz/corpus/* | results/*) continue ;;
  esac
  [ -f "$f" ] || continue
  grep -Iq . "$f" 2>/dev/null || continue  # binary or empty
  if grep -nE "$history" "$f" | sed "s|^|$f:|" | grep .; then status=1; fi
  case "$f" in
    include/* | docs/* | README.md)
      if grep -nE "$change" "$f" | grep -vE "$widths" | sed "s|^|$f:|" | grep .; then status=1; fi
      ;;
  esac
done
if ((status)); then
  echo "check_history: history in the project's files (it belongs in CHANGELOG.md and the commit messages)" >&2
else
  echo "check_history: ${#files[@]} files describe the code as it is" >&2
fi
exit $status
