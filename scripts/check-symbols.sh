#!/usr/bin/env bash
# check-symbols.sh: what leaves the libraries. Every symbol a shared library of BUILD exports
# (nm -D --defined-only) must be a function or variable declared in include/sabot/ (the public
# headers, SB_API); anything else is listed and the script exits 1. Every global symbol of the
# static archives that no public header declares (the internals, which a static link shares
# with the caller's program) must carry the library's prefix, sbi_ (or sb_ for the few older
# internals of the kernel): anything else is listed and the script exits 1. And the sabot
# program (app/) calls public functions only, as a front end built against the installed tree
# must: every sb_ / sbi_ name its objects use and do not define is declared in include/sabot/.
# usage: scripts/check-symbols.sh [BUILD]     (default: build)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
public=$(mktemp)
trap 'rm -f "$public" "$public.x"' EXIT
# the names declared in the public headers (SB_API declarations, the generated version.h too)
cat "$root"/include/sabot/*.h "$build"/include/sabot/version.h |
    grep -o 'SB_API[^(]*(' | grep -o 'sb_[A-Za-z0-9_]*($' | tr -d '(' | sort -u >"$public"
[ -s "$public" ] || { echo "check-symbols: no SB_API declarations found" >&2; exit 2; }
status=0
found=0
for so in "$build"/libsabot_kernel.so "$build"/libsabot.so "$build"/libsabot_plot.so; do
    [ -e "$so" ] || continue
    found=$((found + 1))
    nm -D --defined-only "$so" | awk '$2 ~ /^[TDBRVW]$/ { print $3 }' | sort -u >"$public.x"
    extra=$(comm -23 "$public.x" "$public")
    n=$(wc -l <"$public.x")
    if [ -n "$extra" ]; then
        echo "check-symbols: $(basename "$so") exports $(echo "$extra" | wc -l) symbol(s) no public header declares:"
        echo "$extra" | sed 's/^/  /'
        status=1
    else
        echo "check-symbols: $(basename "$so"): $n exported symbols, every one declared in include/sabot/"
    fi
done
[ "$found" -gt 0 ] || { echo "check-symbols: no shared library in $build (SABOT_SHARED=OFF?)" >&2; exit 2; }
for a in "$build"/libsabot_kernel.a "$build"/libsabot.a "$build"/libsabot_plot.a; do
    [ -e "$a" ] || continue
    nm --defined-only "$a" 2>/dev/null | awk '$2 ~ /^[TDBRVW]$/ { print $3 }' | sort -u >"$public.x"
    internal=$(comm -23 "$public.x" "$public")
    bare=$(echo "$internal" | grep -v '^sbi_\|^sb_' || true)
    if [ -n "$bare" ]; then
        echo "check-symbols: $(basename "$a") holds $(echo "$bare" | wc -l) global symbol(s) without the sbi_ prefix:"
        echo "$bare" | sed 's/^/  /'
        status=1
    else
        echo "check-symbols: $(basename "$a"): $(echo "$internal" | grep -c .) internal global symbols, every one prefixed (sbi_ $(echo "$internal" | grep -c '^sbi_'), sb_ $(echo "$internal" | grep -c '^sb_'))"
    fi
done
app_objs=("$build"/CMakeFiles/sabot_cli.dir/app/*.o)
if [ -e "${app_objs[0]}" ]; then
    nm --defined-only "${app_objs[@]}" | awk '$2 ~ /^[TDBRVW]$/ { print $3 }' | sort -u >"$public.x"
    used=$(nm --undefined-only "${app_objs[@]}" | awk '{ print $2 }' | grep '^sbi\?_' | sort -u |
        comm -23 - "$public.x" | comm -23 - "$public" || true)
    if [ -n "$used" ]; then
        echo "check-symbols: the sabot program uses $(echo "$used" | wc -l) function(s) no public header declares:"
        echo "$used" | sed 's/^/  /'
        status=1
    else
        echo "check-symbols: the sabot program (app/) uses public functions only"
    fi
fi
exit $status
