#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Mutation testing of the library headers: applies each mutant of mutants.txt (one plausible bug a
# line) to a copy of the tree, one at a time, rebuilds the unit suites in all four layout
# configurations and reports which mutants no suite noticed. The habit: run it after changing a
# header; a survivor is a missing test, or an equivalent mutant to explain in mutants.txt.
#   bash tests/mutation/mutate.sh [REGEX]    only the mutants whose line matches REGEX
# Takes about 20 s a mutant on 2 cores (a warning does not stop a mutant from building). Exit status: 0 if every mutant was caught, 1 otherwise.
# The suites build at -O0 (NDEBUG as in Release): a mutant's rebuild is compile time, which -O0
# cuts to a third, and a suite stops at its first failed assertion (doctest's --abort-after=1), so
# a caught mutant costs its build and a few seconds.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
list="$root/tests/mutation/mutants.txt"
filter="${1:-}"
work="${BDD_MUTATE_DIR:-$root/build/mutate}"
bash "$root/toolchain/install-deps.sh"

# A private copy of the tree (tracked and new files), so the working tree is never touched.
rm -rf "$work/src"
mkdir -p "$work/src"
(cd "$root" && git ls-files -co --exclude-standard -z | xargs -0 cp --parents -t "$work/src")
# The headers as they were at the start: mutants apply to these, even if the tree changes meanwhile.
rm -rf "$work/pristine"
cp -r "$work/src/include/bdd" "$work/pristine"
list="$work/src/tests/mutation/mutants.txt"  # the list as it was at the start too
cmake -S "$work/src" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O0 -DNDEBUG" \
  -DBDD_BUILD_TESTS=ON \
  -DBDD_BUILD_EXAMPLES=OFF -DBDD_BUILD_BENCHMARKS=OFF -DBDD_WARNINGS_AS_ERRORS=OFF >/dev/null
suites=(bdd_tests bdd_c_api_tests bdd_tests_sums_returns0_fold_cap0 bdd_tests_sums_returns1_fold_cap0 bdd_tests_sums_returns0_fold_cap1)
jobs=$(nproc 2>/dev/null || echo 2)

build_and_test() {  # 0: every suite passed; 1: some suite (or a compile-time test) failed; 2: no build
  # Suite by suite, stopping at the first that fails: most mutants need only the first build.
  for s in "${suites[@]}"; do
    if ! cmake --build "$work/build" -j "$jobs" --target "$s" >"$work/build.log" 2>&1; then
      # a static_assert of the suites (tests/fixed.cpp, threshold.cpp, ...) is a test that failed
      grep -q "static assertion failed\|static_assert" "$work/build.log" && return 1
      return 2
    fi
    # A mutant that loops forever is caught by a limit of CPU seconds, not of wall time: on a loaded
    # machine (mutate.sh run at low priority beside other work) a wall-clock limit would kill a slow
    # but passing suite and count its mutant as caught.
    (ulimit -t 300 && exec "$work/build/tests/$s" --abort-after=1) >"$work/test.log" 2>&1 || return 1
  done
  return 0
}

echo "mutate: the unmutated tree must pass" >&2
if ! build_and_test; then
  echo "mutate: the unmutated suites fail; see $work/build.log and $work/test.log" >&2
  exit 2
fi

caught=0 survived=0 stillborn=0 n=0
survivors=()
while IFS= read -r line; do
  [[ -z "$line" || "$line" == \#* ]] && continue
  [[ -n "$filter" && ! "$line" =~ $filter ]] && continue
  n=$((n + 1))
  header=${line%% | *}
  file="$work/src/include/bdd/$header"
  cp "$work/pristine/$header" "$file"
  # Replace the one occurrence of the text with the replacement (both literal).
  count=$(MUTANT="$line" perl -e '
    my @f = split / \| /, $ENV{MUTANT}, 4;
    my ($path, $from, $to) = ($ARGV[0], $f[1], $f[2]);
    local $/; open my $in, "<", $path or die; my $text = <$in>; close $in;
    my $n = () = $text =~ /\Q$from\E/g;
    if ($n == 1) { $text =~ s/\Q$from\E/$to/; open my $out, ">", $path or die; print $out $text; close $out; }
    print $n;' "$file")
  if [[ "$count" != 1 ]]; then
    echo "mutate: line '$line': the text occurs $count times in $header (must be once)" >&2
    cp "$work/pristine/$header" "$file"
    exit 2
  fi
  what=${line##* | }
  set +e
  build_and_test
  outcome=$?
  set -e
  case $outcome in
    1) caught=$((caught + 1)); printf 'caught     %-22s %s\n' "$header" "$what" ;;
    0) survived=$((survived + 1)); survivors+=("$header: $what"); printf 'SURVIVED   %-22s %s\n' "$header" "$what" ;;
    2) stillborn=$((stillborn + 1)); printf 'no build   %-22s %s\n' "$header" "$what" ;;
  esac
  cp "$work/pristine/$header" "$file"
done <"$list"

valid=$((caught + survived))
echo "mutation score: $caught of $valid mutants caught ($stillborn did not build, of $n applied)"
for s in "${survivors[@]+"${survivors[@]}"}"; do echo "  survived: $s"; done
((survived == 0))
