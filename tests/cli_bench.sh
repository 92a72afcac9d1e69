#!/usr/bin/env bash
# cli_bench.sh: `sabot bench --quick --json` end to end: one JSON object holding every figure
# (machine, each shipped design in each mode, each shipped objective's optimisation, the
# campaign on 1 and 2 threads, the gas-dynamics primitives, the targets), each a finite number
# of the right sign. No timing thresholds: speed is what the figures report, not what this
# checks. Also the usage errors (exit 2, one line on stderr) and --help.
# usage: bash tests/cli_bench.sh /path/to/sabot /path/to/source
set -u
SABOT=${1:?usage: cli_bench.sh /path/to/sabot /path/to/source}
SRC=${2:?usage: cli_bench.sh /path/to/sabot /path/to/source}
command -v jq >/dev/null || { echo "cli_bench.sh: jq is required" >&2; exit 1; }
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
pass=0
fail=0

ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*" >&2; }

# check 'description' 'jq filter that must be true' on the bench output
check() {
    if jq -e "$2" "$TMP/out" >/dev/null 2>&1; then ok; else bad "$1 ($2)"; fi
}

TMPDIR="$TMP" "$SABOT" bench --quick --json --source "$SRC" >"$TMP/out" 2>"$TMP/err"
rc=$?
if [ "$rc" -ne 0 ]; then
    bad "sabot bench --quick --json: exit $rc ($(tail -c 300 "$TMP/err"))"
    echo "$pass passed, $fail failed"
    exit 1
fi
ok
check "one JSON object" 'type == "object"'
# a number that is finite and > 0 (jansson writes no NaN or infinity; jq would refuse them)
POS='(type == "number" and . > 0 and . < 1e300)'
NONNEG='(type == "number" and . >= 0 and . < 1e300)'
check "machine named" '.machine.hostname | type == "string" and length > 0'
check "CPU model" '.machine.cpu_model | type == "string" and length > 0'
check "core count" ".machine.cores | $POS"
check "repeats" ".settings.repeats | $POS"
check "quick flagged" '.settings.quick == true'
check "12 trajectory entries" '.trajectories | length == 12'
for d in conventional lift lift-hole hvp016; do
    for m in cg heel contact; do
        sel=".trajectories[] | select(.design == \"$d\" and .mode == \"$m\")"
        check "$d $m present" "[$sel] | length == 1"
        for k in trajectories_per_s wall_time_s rhs_evals steps ns_per_rhs ns_per_aero_loads \
            aero_poses; do
            check "$d $m $k" "$sel | .$k | $POS"
        done
        for k in cvode_wall_s rk4_wall_s rk4_step_s rk4_rhs_evals rk4_over_cvode; do
            check "$d $m cvode_vs_rk4.$k" "$sel | .cvode_vs_rk4.$k | $POS"
        done
        for k in contact_time_rel_err separation_rel_err; do
            check "$d $m cvode_vs_rk4.$k" "$sel | .cvode_vs_rk4.$k | $NONNEG"
        done
        check "$d $m matched is a boolean" "$sel | .cvode_vs_rk4.matched | type == \"boolean\""
        check "$d $m RK4 step halved from 1e-6 s" \
            "$sel | .cvode_vs_rk4.rk4_step_s <= 1e-6 and .cvode_vs_rk4.rk4_step_s > 1e-9"
        check "$d $m traj/s is 1 / wall time" \
            "$sel | ((.trajectories_per_s * .wall_time_s) - 1 | fabs) < 1e-4"
    done
done
check "3 optimisations" '.optimisations | length == 3'
for o in min-contact min-separation balanced; do
    sel=".optimisations[] | select(.objective == \"$o\")"
    check "$o present" "[$sel] | length == 1"
    for k in wall_time_s wall_time_2_threads_s evaluations s_per_evaluation; do
        check "$o $k" "$sel | .$k | $POS"
    done
done
for k in evaluations wall_time_1_s wall_time_2_s evals_per_s_1 evals_per_s_2 \
    parallel_efficiency; do
    check "campaign $k" ".campaign.$k | $POS"
done
check "quick campaign named" '.campaign.campaign == "16-point parameter study"'
check "quick campaign: 16 evaluations" '.campaign.evaluations == 16'
check "efficiency is t1 / (2 t2)" \
    '.campaign | ((.wall_time_1_s / (2 * .wall_time_2_s)) - .parallel_efficiency | fabs) < 1e-4'
for k in normal_shock_ns oblique_shock_ns theta_max_ns prandtl_meyer_inverse_ns \
    area_mach_inverse_ns; do
    check "gasdyn $k" ".gasdyn.$k | $POS"
done
check "trains: five lengths" '.trains | length == 5'
for k in h_in_mm exact_ns table_ns; do
    check "trains $k" "[.trains[].$k | $POS] | all"
done
check "trains: reflections rise as the gap thins" \
    '[.trains[].reflections] | . == sort and .[0] < .[-1]'
for k in conventional_cg_traj_per_s lift_cg_traj_per_s fastest_3var_optimisation_s \
    campaign_speedup_2_threads; do
    check "target $k" ".targets.$k.value | $POS"
    check "target $k verdict" '.targets.'$k'.verdict | IN("met", "missed", "not judged")'
done
# --quick cannot judge the optimisation and campaign targets, and says so
for k in fastest_3var_optimisation_s campaign_speedup_2_threads; do
    check "quick: $k not judged, with the reason" \
        '.targets.'$k' | .verdict == "not judged" and (.why_not_judged | length > 0)'
done
check "trajectory rows have their events" '[.trajectories[] | .events | type == "number"] | all'
check "traj/s target is the conventional cg row" \
    '(.trajectories[] | select(.design == "conventional" and .mode == "cg") | .trajectories_per_s) == .targets.conventional_cg_traj_per_s.value'

if [ -n "$(ls -A "$TMP" | grep -v '^out$\|^err$')" ]; then
    bad "bench left files in TMPDIR: $(ls "$TMP")"
else
    ok
fi

# usage errors: exit 2, one line on stderr, nothing on stdout
for args in "--bogus" "--repeats 0" "--repeats x"; do
    # shellcheck disable=SC2086
    "$SABOT" bench $args >"$TMP/o2" 2>"$TMP/e2"
    rc=$?
    if [ "$rc" -eq 2 ] && [ "$(wc -l <"$TMP/e2")" -eq 1 ] && [ ! -s "$TMP/o2" ]; then ok; else
        bad "sabot bench $args: exit $rc, stderr $(cat "$TMP/e2")"
    fi
done
if "$SABOT" bench --help | grep -q "usage: sabot bench"; then ok; else bad "bench --help"; fi
if "$SABOT" --help | grep -q "bench"; then ok; else bad "bench missing from sabot --help"; fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
