# testlib.sh: what a tests/cli_*.sh script sources for its checks: a temporary folder $T
# removed at exit, the pass / fail counters, ok / bad / check and the closing summary.
# usage (after SABOT and SRC are set): . "$SRC/tests/testlib.sh" NAME; ...; testlib_done
T=$(mktemp -d "/tmp/sabot-${1:-cli}.XXXXXX")
trap 'rm -rf "$T"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); echo "ok   - $1"; }
bad() { fail=$((fail + 1)); echo "FAIL - $1"; }
check() { if eval "$2"; then ok "$1"; else bad "$1"; fi; }
testlib_done() {
    echo "$pass passed, $fail failed"
    [ "$fail" -eq 0 ]
}
