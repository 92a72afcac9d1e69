#!/usr/bin/env bash
# Runs clang-tidy with the checked-in .clang-tidy (a small set of bug-finding checks) over the
# library and the command line, using BUILD/compile_commands.json (default: build). Exit 1 on
# any finding. usage: bash scripts/check-tidy.sh [BUILD]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
[ -f "$build/compile_commands.json" ] || { echo "check-tidy: $build/compile_commands.json missing (configure first)" >&2; exit 2; }
mapfile -t files < <(ls src/*/*.c app/*.c)
out=$(printf '%s\n' "${files[@]}" | xargs -P"$(nproc)" -n4 clang-tidy -p "$build" --quiet 2>/dev/null | grep -E ': (warning|error):' || true)
if [ -n "$out" ]; then
  printf '%s\n' "$out"
  echo "check-tidy: $(printf '%s\n' "$out" | wc -l) finding(s)"
  exit 1
fi
echo "tidy: ${#files[@]} files clean"
