#!/usr/bin/env bash
# cli_gas.sh: `sabot gas`, the compressible-flow calculator, end to end: every subcommand with
# --json checked with jq against published table values (sources as in tests/test_gasdyn.c:
# NACA Report 1135 Tables I-II, Bar-Meir's theta_max table, the issue's hand-worked M = 3 case),
# the table output, the usage errors (exit 2, exactly one line on stderr, nothing on stdout),
# --help and --version.
# usage: bash tests/cli_gas.sh /path/to/sabot /path/to/source
set -u
SABOT=${1:?usage: cli_gas.sh /path/to/sabot /path/to/source}
command -v jq >/dev/null || { echo "cli_gas.sh: jq is required" >&2; exit 1; }
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
pass=0
fail=0

ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*" >&2; }

# run ARGS...: runs sabot, leaving stdout, stderr and the exit status in $TMP/out, $TMP/err, $rc
run() {
    "$SABOT" "$@" >"$TMP/out" 2>"$TMP/err"
    rc=$?
}

# json_ok 'jq filter that must be true' ARGS...: exit 0, empty stderr, one JSON object, filter true
json_ok() {
    local filter=$1
    shift
    run "$@" --json
    if [ "$rc" -ne 0 ]; then
        bad "sabot $* --json: exit $rc ($(head -c 300 "$TMP/err"))"
        return
    fi
    if [ -s "$TMP/err" ]; then
        bad "sabot $* --json: unexpected stderr: $(head -c 300 "$TMP/err")"
        return
    fi
    # one JSON value (slurped), an object, and the filter holds
    if jq -e -s "length == 1 and (.[0] | type == \"object\" and ($filter))" "$TMP/out" \
        >/dev/null 2>&1; then
        ok
    else
        bad "sabot $* --json: check failed: $filter; got $(head -c 600 "$TMP/out")"
    fi
}

# usage_error 'text stderr must contain' ARGS...: exit 2, nothing on stdout, one line on stderr
usage_error() {
    local want=$1
    shift
    run "$@"
    local lines
    lines=$(wc -l <"$TMP/err")
    if [ "$rc" -ne 2 ]; then
        bad "sabot $*: exit $rc, expected 2"
    elif [ -s "$TMP/out" ]; then
        bad "sabot $*: unexpected stdout: $(head -c 200 "$TMP/out")"
    elif [ "$lines" -ne 1 ]; then
        bad "sabot $*: $lines lines on stderr, expected 1: $(cat "$TMP/err")"
    elif ! grep -qF -- "$want" "$TMP/err"; then
        bad "sabot $*: stderr lacks '$want': $(cat "$TMP/err")"
    else
        ok
    fi
}

# |x - want| <= tol as a jq expression
near() { echo "((.$1 - ($2)) | fabs) <= $3"; }

# ---- isentropic: NACA 1135 Table I, M = 2 and 3 ----
json_ok "$(near p_p0 0.12780 5e-6) and $(near T_T0 0.55556 5e-6) and $(near rho_rho0 0.23005 5e-6) \
    and $(near A_Astar 1.6875 5e-5) and .M == 2 and .gamma == 1.4 \
    and (keys | sort) == ([\"M\",\"gamma\",\"p_p0\",\"T_T0\",\"rho_rho0\",\"A_Astar\"] | sort)" \
    gas isentropic 2
json_ok "$(near p_p0 0.027224 5e-7) and $(near A_Astar 4.2346 5e-5)" gas isentropic 3
json_ok '.A_Astar == null and .p_p0 == 1' gas isentropic 0
# options anywhere after the subcommand; --gamma changes the answer: T/T0 = 1/(1 + (g-1)/2) = 3/4
json_ok "$(near T_T0 0.75 1e-12) and $(near gamma 5/3 1e-11)" gas isentropic --gamma 1.6666666666666667 1
json_ok "$(near T_T0 0.75 1e-12)" gas isentropic --gamma=1.6666666666666667 1

# ---- normal shock: NACA 1135 Table II ----
json_ok "$(near M2 0.57735 5e-6) and $(near p2_p1 4.5 5e-5) and $(near rho2_rho1 2.6667 5e-5) \
    and $(near T2_T1 1.6875 5e-5) and $(near p02_p01 0.72087 5e-6) and $(near p02_p1 5.6404 5e-5) \
    and ([\"M2\",\"p2_p1\",\"rho2_rho1\",\"T2_T1\",\"p02_p01\",\"p02_p1\"] - keys) == []" \
    gas normal 2
json_ok "$(near M2 0.47519 5e-6) and $(near p2_p1 10.333 5e-4) and $(near p02_p01 0.32834 5e-6) \
    and $(near p02_p1 12.061 5e-4)" gas normal 3
json_ok "$(near M2 1 1e-12) and $(near p2_p1 1 1e-12) and $(near p02_p01 1 1e-12)" gas normal 1

# ---- oblique shock: hand-worked M = 3, 10 deg; strong branch; Bar-Meir theta_max ----
json_ok "$(near beta_deg 27.38 0.005) and $(near p2_p1 2.0545 5e-5) and $(near M2 2.505 5e-4) \
    and $(near p02_p01 0.9631 5e-5) and $(near theta_max_deg 34.0734 5e-5) \
    and ([\"beta_deg\",\"p2_p1\",\"M2\",\"p02_p01\",\"theta_max_deg\"] - keys) == []" \
    gas oblique 3 10
json_ok "$(near beta_deg 83.7 0.05) and $(near p2_p1 4.444 0.007) and .M2 < 1" \
    gas oblique --strong 2 10
json_ok "$(near beta_deg 19.4712 1e-4) and $(near p2_p1 1 1e-12) and $(near M2 3 1e-12)" \
    gas oblique 3 0

# ---- theta_max, its wave angle, sonic deflection ----
json_ok "$(near theta_max_deg 34.0734 5e-5) and .beta_deg > 65 and .beta_deg < 65.5 \
    and .theta_sonic_deg < .theta_max_deg and .theta_sonic_deg > 33.9" gas thetamax 3
json_ok "$(near theta_max_deg 22.9735 5e-5)" gas thetamax 2

# ---- Prandtl-Meyer: NACA 1135 Table I ----
json_ok "$(near nu_deg 26.380 5e-4) and $(near mu_deg 30 1e-9)" gas pm 2
json_ok "$(near nu_deg 49.757 5e-4) and $(near mu_deg 19.471 5e-4)" gas pm 3
json_ok "$(near M 2 4e-5)" gas pm-inverse 26.380
json_ok "$(near M 3 4e-5)" gas pm-inverse 49.757

# ---- area-Mach inverse, both branches (A/A* = 1.6875 exactly at M = 2) ----
json_ok "$(near M 2 1e-10)" gas area-mach 1.6875 --supersonic
json_ok "$(near M 0.5 3e-5)" gas area-mach --subsonic 1.3398
json_ok "$(near M 1 0)" gas area-mach 1 --subsonic

# ---- the table output ----
run gas oblique 3 10
if [ "$rc" -eq 0 ] && grep -Eq '^beta +27\.38[0-9]* deg$' "$TMP/out" &&
    grep -Eq '^theta_max +34\.07[0-9]* deg$' "$TMP/out" && [ ! -s "$TMP/err" ]; then
    ok
else
    bad "sabot gas oblique 3 10: table not as expected: $(cat "$TMP/out" "$TMP/err")"
fi
run gas normal 2
if [ "$rc" -eq 0 ] && grep -Eq '^p2/p1 +4\.5$' "$TMP/out"; then ok; else
    bad "sabot gas normal 2: table not as expected: $(cat "$TMP/out")"; fi

# ---- requests outside the physics, malformed input: exit 2, one line ----
usage_error "exceeds theta_max = 34.07" gas oblique 3 40
usage_error "detached" gas oblique 3 40 --json
usage_error "subsonic" gas normal 0.5
usage_error "M1 >= 1" gas oblique 0.8 5
usage_error "negative" gas isentropic -1
usage_error "negative" gas oblique 3 -5
usage_error "not a number" gas normal abc
usage_error "not a number" gas oblique 3 ten
usage_error "not a number" gas isentropic 2 --gamma air
usage_error "gamma" gas isentropic 2 --gamma 1
usage_error "--gamma needs a value" gas isentropic 2 --gamma
usage_error "missing THETA_DEG" gas oblique 3
usage_error "missing M" gas normal
usage_error "unexpected argument" gas normal 2 3
usage_error "unknown option '--strong'" gas normal 2 --strong
usage_error "unknown option '--bogus'" gas oblique 3 10 --bogus
usage_error "A/A* >= 1" gas area-mach 0.5 --supersonic
usage_error "no branch given" gas area-mach 2
usage_error "both branches given" gas area-mach 2 --subsonic --supersonic
usage_error "nu_max = 130.454" gas pm-inverse 131
usage_error "not allowed" gas pm-inverse -1
usage_error "subsonic" gas pm 0.5
usage_error "unknown subcommand 'sonic'" gas sonic 2
usage_error "missing subcommand" gas

# ---- help and version ----
run gas --help
if [ "$rc" -eq 0 ] && grep -q "oblique" "$TMP/out" && grep -q "area-mach" "$TMP/out"; then ok; else
    bad "sabot gas --help: exit $rc"; fi
for sub in isentropic normal oblique thetamax pm pm-inverse area-mach; do
    run gas "$sub" --help
    if [ "$rc" -eq 0 ] && grep -q "usage: sabot gas $sub" "$TMP/out" && [ ! -s "$TMP/err" ]; then
        ok
    else
        bad "sabot gas $sub --help: exit $rc"
    fi
done
run gas oblique 3 --help # help wins over a missing argument
if [ "$rc" -eq 0 ] && grep -q -- "--strong" "$TMP/out"; then ok; else
    bad "sabot gas oblique 3 --help: exit $rc"; fi
run --version
if [ "$rc" -eq 0 ] && grep -Eq '^sabot [0-9]+\.[0-9]+' "$TMP/out"; then ok; else
    bad "sabot --version: exit $rc: $(cat "$TMP/out" "$TMP/err")"; fi
run gas --version
if [ "$rc" -eq 0 ] && grep -Eq '^sabot [0-9]+\.[0-9]+' "$TMP/out"; then ok; else
    bad "sabot gas --version: exit $rc"; fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
