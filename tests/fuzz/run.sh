#!/usr/bin/env bash
# run.sh: builds the libFuzzer harnesses (tests/fuzz/fuzz_*.c) with clang, ASan and UBSan, over
# the library's sources (src/*/*.c but the MPI ones), and runs each one for SECONDS (default 10) on
# its seed corpus tests/fuzz/corpus/<harness>/ (copied, so that the checked-in corpus does not
# grow). Exit status 0 when no harness crashed; each crash's input is kept in BUILD/crashes/.
# usage: bash tests/fuzz/run.sh [SECONDS]
# environment: FUZZ_BUILD (build folder, default SRC/build-fuzz), FUZZ_RUNS (a -runs limit per
#   harness, default none), FUZZ_HARNESSES (default "design objective campaign kernel"),
#   CC (default clang).
set -u
SECS=${1:-10}
HERE=$(cd "$(dirname "$0")" && pwd)
SRC=$(cd "$HERE/../.." && pwd)
B=${FUZZ_BUILD:-$SRC/build-fuzz}
CC=${CC:-clang}
HARNESSES=${FUZZ_HARNESSES:-design objective campaign kernel}
mkdir -p "$B/obj" "$B/crashes" || exit 2

# sabot/version.h, as CMake generates it from cmake/version.h.in with the project's version
ver=$(sed -n 's/^project(sabot VERSION \([0-9.]*\).*/\1/p' "$SRC/CMakeLists.txt")
IFS=. read -r vmaj vmin vpat <<<"$ver"
mkdir -p "$B/include/sabot"
sed -e "s/@PROJECT_VERSION_MAJOR@/$vmaj/; s/@PROJECT_VERSION_MINOR@/$vmin/" \
    -e "s/@PROJECT_VERSION_PATCH@/$vpat/; s/@PROJECT_VERSION@/$ver/" \
    "$SRC/cmake/version.h.in" >"$B/include/sabot/version.h.new"
cmp -s "$B/include/sabot/version.h.new" "$B/include/sabot/version.h" ||
    mv "$B/include/sabot/version.h.new" "$B/include/sabot/version.h"
rm -f "$B/include/sabot/version.h.new"
# shellcheck disable=SC2054
SAN=(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
PKGS="yaml-0.1 jansson nlopt plplot gsl"
# shellcheck disable=SC2207
CFLAGS=(-std=c11 -gline-tables-only -O1 "${SAN[@]}" -D_POSIX_C_SOURCE=200809L -D_XOPEN_SOURCE=700 -D_DEFAULT_SOURCE
    '-DSABOT_VERSION="fuzz"' "-DSABOT_SOURCE_DIR=\"$SRC\"" "-I$SRC/include" "-I$B/include" "-I$SRC/src"
    $(pkg-config --cflags $PKGS 2>/dev/null))
# shellcheck disable=SC2207
LIBS=($(pkg-config --libs $PKGS) -lsundials_cvode -lsundials_nvecserial
    -lsundials_sunlinsoldense -lsundials_sunmatrixdense -lm -lpthread)

# library objects, rebuilt when their source or a header is newer (two compilers at a time)
newest_h=$(ls -t "$SRC"/src/*/*.h "$SRC"/include/sabot/*.h | head -1)
# the library's sources as CMakeLists.txt takes them: src/<layer>/*.c except src/campaign/mpi_*.c
OBJS=()
nbuilt=0
failed=0
for c in "$SRC"/src/*/*.c; do
    n=$(basename "$c" .c)
    case $n in mpi_*) continue ;; esac
    o="$B/obj/$(basename "$(dirname "$c")")_$n.o"
    OBJS+=("$o")
    if [ ! -e "$o" ] || [ "$c" -nt "$o" ] || [ "$newest_h" -nt "$o" ]; then
        [ $nbuilt -ge 2 ] && { wait -n || failed=1; }
        ("$CC" "${CFLAGS[@]}" -fsanitize=fuzzer-no-link -c "$c" -o "$o.part" && mv "$o.part" "$o") &
        nbuilt=$((nbuilt + 1))
    fi
done
wait
for o in "${OBJS[@]}"; do [ -e "$o" ] || failed=1; done
[ $failed -eq 0 ] || { echo "run.sh: compiling the library failed"; exit 2; }
for h in $HARNESSES; do
    exe="$B/fuzz_$h"
    if [ ! -e "$exe" ] || [ "$HERE/fuzz_$h.c" -nt "$exe" ] || [ "$HERE/fuzz_common.h" -nt "$exe" ] ||
        [ -n "$(find "${OBJS[@]}" -newer "$exe" | head -1)" ]; then
        echo "linking $exe"
        "$CC" "${CFLAGS[@]}" -fsanitize=fuzzer "$HERE/fuzz_$h.c" "${OBJS[@]}" "${LIBS[@]}" -o "$exe" || exit 2
    fi
done

status=0
for h in $HARNESSES; do
    work="$B/corpus-$h"
    rm -rf "$work"
    mkdir -p "$work"
    cp "$HERE/corpus/$h"/* "$work/" 2>/dev/null
    runs=()
    [ -n "${FUZZ_RUNS:-}" ] && runs=(-runs="$FUZZ_RUNS")
    extra=()
    [ "$h" = kernel ] && extra=(-timeout=60)
    log="$B/fuzz_$h.log"
    (cd "$B/crashes" && ASAN_OPTIONS=detect_leaks=1 "$B/fuzz_$h" -max_total_time="$SECS" \
        -max_len=4096 -print_final_stats=1 "${runs[@]}" "${extra[@]}" "$work" >"$log" 2>&1)
    rc=$?
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    if [ $rc -eq 0 ]; then
        echo "fuzz_$h: ${execs:-?} executions in ${SECS} s, no crash"
    else
        echo "fuzz_$h: FAILED (exit $rc) after ${execs:-?} executions; log $log"
        grep -E 'ERROR|SUMMARY|runtime error|abort|Test unit written' "$log" | head -8
        status=1
    fi
done
exit $status
