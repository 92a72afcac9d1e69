#!/usr/bin/env bash
# cli_fuzz.sh: the CI smoke run of the libFuzzer harnesses (tests/fuzz/): builds them with
# tests/fuzz/run.sh into a folder beside the sabot binary (SABOT_DIR/fuzz, kept between runs so
# only changed sources are recompiled) and runs each one for a bounded time on its seed corpus
# (3 s and at most 200000 inputs; 2 s under SABOT_SANITIZED=1). Fails on any crash, leak,
# sanitizer report or failed check. Without clang or the libFuzzer runtime it says so and passes
# with "0 passed, 0 failed".
# usage: bash tests/cli_fuzz.sh /path/to/sabot /path/to/source
set -u
SABOT=${1:?usage: cli_fuzz.sh SABOT SOURCE_DIR}
SRC=${2:?usage: cli_fuzz.sh SABOT SOURCE_DIR}
CC=${CC_FUZZ:-clang}
export CC
pass=0
fail=0
probe=$(mktemp -d /tmp/sabot-cli-fuzz.XXXXXX)
trap 'rm -rf "$probe"' EXIT
printf '#include <stdint.h>\n#include <stddef.h>\nint LLVMFuzzerTestOneInput(const uint8_t *d, size_t n) { (void)d; (void)n; return 0; }\n' >"$probe/p.c"
if ! command -v "$CC" >/dev/null || ! "$CC" -fsanitize=fuzzer,address,undefined "$probe/p.c" -o "$probe/p" 2>/dev/null; then
    echo "skip: $CC with -fsanitize=fuzzer (libclang_rt.fuzzer) is not available"
    echo "0 passed, 0 failed"
    exit 0
fi
SECS=3
[ "${SABOT_SANITIZED:-0}" = 1 ] && SECS=2
BUILD=$(cd "$(dirname "$SABOT")" && pwd)/fuzz
for h in design objective campaign kernel; do
    FUZZ_BUILD=$BUILD FUZZ_RUNS=200000 FUZZ_HARNESSES=$h bash "$SRC/tests/fuzz/run.sh" "$SECS" >"$probe/$h.out" 2>&1
    rc=$?
    if [ $rc -eq 0 ] && grep -q "^fuzz_$h: .* no crash" "$probe/$h.out"; then
        pass=$((pass + 1))
        echo "ok   - $(grep "^fuzz_$h:" "$probe/$h.out")"
    else
        fail=$((fail + 1))
        echo "FAIL - fuzz_$h (run.sh exit $rc)"
        sed 's/^/    /' "$probe/$h.out" | tail -15
    fi
done
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
