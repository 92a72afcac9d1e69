#!/usr/bin/env bash
# Line coverage of src/: builds build-cov/ (Debug, -DSABOT_COVERAGE=ON: gcc --coverage, so the
# assert()s run too), runs the whole ctest suite (--unit: the unit tests only, ctest -L unit)
# and prints the share of src/'s executable lines that ran, per folder and in all, from gcc's
# own gcov (its JSON form, read with jq). A figure, not a gate: it exits 0 whatever the
# coverage, non-zero only when the build or a test fails. Not part of scripts/test.sh.
# usage: bash scripts/coverage.sh [--unit]
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
build=build-cov
label=()
what="the whole suite"
if [ "${1:-}" = "--unit" ]; then
  label=(-L unit)
  what="the unit tests"
fi
jobs=$(nproc)
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Debug -DSABOT_WERROR=ON -DSABOT_COVERAGE=ON >/dev/null
cmake --build "$build" -j"$jobs" >/dev/null
find "$build" -name '*.gcda' -delete # counts from this run only
status=0
(cd "$build" && ctest --output-on-failure -j"$jobs" "${label[@]}") || status=$?

# Each src/ file is compiled once, into one of the three libraries: its .gcno (and, once it
# ran, its .gcda) is there; a file no test linked has no .gcda and counts as not run. gcov
# --json-format --stdout prints one JSON document per source (headers included); only src/
# lines are counted, each line once per file.
mapfile -t gcno < <(find "$build/CMakeFiles" -path '*/src/*' -name '*.gcno' | sort)
[ ${#gcno[@]} -gt 0 ] || { echo "coverage: no .gcno files under $build" >&2; exit 1; }
ls "$build"/CMakeFiles/*/src/*/*.gcda >/dev/null 2>&1 ||
  { echo "coverage: no .gcda files under $build (did a test run?)" >&2; exit 1; }
table=$(for f in "${gcno[@]}"; do
  (cd "$(dirname "$f")" && gcov --json-format --stdout "$(basename "$f")" 2>/dev/null)
done | jq -r --arg root "$root/" '
  .files[] | select(.file | startswith($root + "src/") or startswith("src/"))
  | (.file | ltrimstr($root)) as $f
  | .lines[] | [$f, .line_number, (if .count > 0 then 1 else 0 end)] | @tsv' |
  sort -u -k1,1 -k2,2n -k3,3nr | awk -F'\t' '!seen[$1 FS $2]++')
printf '%s\n' "$table" | awk -F'\t' '
  { split($1, p, "/"); d = p[1] "/" p[2]; n[d]++; r[d] += $3; N++; R += $3 }
  END {
    for (d in n) printf "  %-14s %6d of %6d lines  %5.1f %%\n", d, r[d], n[d], 100 * r[d] / n[d] | "sort"
    close("sort")
    printf "coverage: %.1f %% of src/ lines (%d of %d) run by '"$what"'\n", 100 * R / N, R, N
  }'
[ "$status" -eq 0 ] || { echo "coverage: a test failed (ctest status $status)" >&2; exit 1; }
