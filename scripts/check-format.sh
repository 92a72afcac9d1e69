#!/usr/bin/env bash
# Checks that every C source and header is formatted with the checked-in .clang-format
# (clang-format 14, Debian 12). Prints the files that are not and exits 1; `bash
# scripts/check-format.sh --fix` formats them in place.
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <( (git ls-files --cached --others --exclude-standard '*.c' '*.h' 2>/dev/null || find include src app tests examples -name '*.[ch]') | while read -r f; do [ -f "$f" ] && echo "$f"; done | sort -u)
if [ "${1:-}" = "--fix" ]; then
  clang-format -i "${files[@]}"
  exit 0
fi
bad=()
for f in "${files[@]}"; do
  clang-format --dry-run -Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done
if [ ${#bad[@]} -ne 0 ]; then
  printf 'not clang-formatted (bash scripts/check-format.sh --fix):\n'
  printf '  %s\n' "${bad[@]}"
  exit 1
fi
echo "format: ${#files[@]} files clang-formatted"
