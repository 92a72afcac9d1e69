# testlib.sh: what the tests/cli_*.sh scripts share (sourced, not a test itself): the pass and
# fail counters, ok / bad / check, and the closing line with the exit status.
# usage (after SABOT and SRC are set): . "$SRC/tests/testlib.sh"; ...; finish [NOTE]
# check WHAT CONDITION: CONDITION is eval'd; WHAT is printed with ok or FAIL.
# (ok / bad / check / check_run; the scripts define no counters of their own)
pass=0
fail=0
ok() { pass=$((pass + 1)); echo "ok   - $1"; }
bad() { fail=$((fail + 1)); echo "FAIL - $1"; }
check() { if eval "$2"; then ok "$1"; else bad "$1"; fi; }
# check_run WHAT COMMAND...: passes when COMMAND (run as given, not eval'd) succeeds
check_run() {
    local what=$1
    shift
    if "$@"; then ok "$what"; else bad "$what"; fi
}
# finish [NOTE]: "N passed, M failed (NOTE)" and the script's exit status
finish() {
    echo "$pass passed, $fail failed${1:+ ($1)}"
    [ "$fail" -eq 0 ]
}
# lsan_font_caches DIR: under LeakSanitizer, fontconfig, pango, cairo and glib keep process-wide
# caches that they never free (reported as leaks at exit by any command that draws a figure);
# suppress those libraries only (the file DIR/lsan.supp), so that a leak in sabot (whose
# allocations never pass through them) still fails the test.
lsan_font_caches() {
    printf 'leak:%s\n' libfontconfig.so libpango-1.0.so libpangocairo-1.0.so libpangoft2-1.0.so \
        libcairo.so libglib-2.0.so libgobject-2.0.so libharfbuzz.so libfreetype.so >"$1/lsan.supp"
    export LSAN_OPTIONS="${LSAN_OPTIONS:+$LSAN_OPTIONS:}suppressions=$1/lsan.supp:print_suppressions=0"
}
