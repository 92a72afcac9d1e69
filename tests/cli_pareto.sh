#!/usr/bin/env bash
# cli_pareto.sh: `sabot pareto` and a campaign's pareto study over named metrics, through the
# program on small problems (the conventional petal and the petal with holes, 3 variables, a
# few hundred kernel runs each):
# the front of separation distance against the pitch at separation is non-dominated, its
# pareto.csv names its metrics, summary.json's "pareto" object and stdout give the verdict;
# METRIC@CASE of a two-case objective makes a front; the front's tables are byte-identical on
# --jobs 1 and 2, under mpirun -n 2 (when built with MPI) and after SIGKILL + --resume; bad
# pareto sections (one metric, a metric twice, an unknown metric, a case that does not exist,
# a reference of the wrong length or not finite, scales without metrics, too many points for
# 3 metrics) exit 2 with one located line each. The shipped robust front
# (objectives/lift-robust-front.yaml) is run on a tiny budget once its metric
# dart_impulse_Ns.mean exists (skipped with a message before).
# usage: bash tests/cli_pareto.sh /path/to/sabot /path/to/source
set -u
SABOT=${1:?usage: cli_pareto.sh SABOT SOURCE_DIR}
SRC=${2:?usage: cli_pareto.sh SABOT SOURCE_DIR}
SRC=$(cd "$SRC" && pwd)
T=$(mktemp -d /tmp/sabot-cli-pareto.XXXXXX)
trap 'rm -rf "$T"' EXIT
# shellcheck source=tests/testlib.sh
. "$SRC/tests/testlib.sh"

small() { # small NAME PARETO [EXTRA]: an objective file NAME.yaml with that pareto section
    cat >"$T/$1.yaml" <<EOF
name: $1
base_design: $SRC/designs/lift-hole.yaml
fixed: {run.until_downrange_m: 4, run.max_steps: 20000}
variables:
  geometry.scoop.position_mm: {lower: 4, upper: 12.2, initial: 11}
  geometry.cavity.amplitude_mm: {lower: 2.5, upper: 6, initial: 3}
  mass.petal_mass_kg: {lower: 0.010, upper: 0.018, initial: 0.0136}
objective:
  contact_time_s: {weight: 1, scale: 1.0e-3}
  separation_distance_m: {weight: 1, scale: 1, if_not_reached: 6}
penalties: {infeasible: 100, kernel_failure: 100}
constraints: {petal_mass_min_kg: 0.011, petal_mass_max_kg: 0.017, sabot_mass_max_kg: 0.048}
method: {algorithm: LN_COBYLA, sample_points: 12, polish: 2, maxeval: 10, initial_step: 0.2, seed: 1}
${3:-}
pareto: $2
EOF
}
# the front: the conventional petal's separation distance against its pitch at separation
cat >"$T/front.yaml" <<EOF
name: front
base_design: $SRC/designs/conventional.yaml
fixed: {run.until_downrange_m: 2.5, run.max_steps: 20000}
variables:
  geometry.scoop.radius_mm: {lower: 6, upper: 11, initial: 9}
  geometry.scoop.angle_deg: {lower: 20, upper: 60, initial: 35}
  mass.petal_mass_kg: {lower: 0.012, upper: 0.020, initial: 0.0179}
objective:
  contact_time_s: {weight: 1, scale: 1.0e-3}
  separation_distance_m: {weight: 1, scale: 1, if_not_reached: 6}
penalties: {infeasible: 100, kernel_failure: 100}
constraints: {petal_mass_min_kg: 0.013, petal_mass_max_kg: 0.019}
method: {algorithm: LN_COBYLA, sample_points: 24, polish: 2, maxeval: 30, initial_step: 0.2, seed: 1}
pareto: {metrics: [separation_distance_m, max_theta_to_separation_deg], scales: [1, 1], points: 3}
EOF

# ---- one front ----
"$SABOT" pareto "$T/front.yaml" --out "$T/p" >"$T/p.out" 2>"$T/p.err"
rc=$?
check "pareto over named metrics exits 0 ($(head -c 200 "$T/p.err"))" "[ $rc -eq 0 ]"
check "pareto.csv: the variables, the front's metrics, their reached flags" \
    "head -1 $T/p/pareto.csv | grep -qx 'point,phase,geometry.scoop.radius_mm,geometry.scoop.angle_deg,mass.petal_mass_kg,separation_distance_m,max_theta_to_separation_deg,separation_distance_m_reached,objective,design'"
check "baselines.csv: the front's metrics" \
    "head -1 $T/p/baselines.csv | grep -qx 'design,separation_distance_m,max_theta_to_separation_deg,separation_distance_m_reached'"
check "pareto.csv: no point dominates another, sorted by the first metric" \
    "tail -n +2 $T/p/pareto.csv | awk -F, '{ a[NR] = \$6; b[NR] = \$7 } END { for (i = 1; i <= NR; i++) { if (i > 1 && a[i] < a[i-1]) exit 1; for (j = 1; j <= NR; j++) if (i != j && a[j] <= a[i] && b[j] <= b[i] && (a[j] < a[i] || b[j] < b[i])) exit 1 } }'"
n=$(($(wc -l <"$T/p/pareto.csv") - 1))
check "a trade-off: 5 non-dominated designs (measured)" "[ $n -eq 5 ]"
check "summary.json: the pareto object names the metrics and units" \
    "jq -e '.pareto.metrics == [\"separation_distance_m\", \"max_theta_to_separation_deg\"] and .pareto.units == [\"m\", \"deg\"]' $T/p/summary.json >/dev/null"
check "summary.json: points, reference (nadir+10%), hypervolume, spread, knee as the contract says" \
    "jq -e '.pareto.points == $n and .pareto.reference_source == \"nadir+10%\" and (.pareto.reference | length) == 2 and (.pareto.hypervolume | type) == \"number\" and (.pareto.hypervolume_normalised >= 0 and .pareto.hypervolume_normalised <= 1) and (.pareto.knee == null or (.pareto.knee >= 1 and .pareto.knee <= $n))' $T/p/summary.json >/dev/null"
check "summary.json: tradeoff and verdict agree with the front's size ($n)" \
    "jq -e '(.pareto.tradeoff == ($n > 1)) and (.pareto.verdict | startswith(if $n > 1 then \"trade-off: $n non-dominated designs\" else \"no trade-off: \" end))' $T/p/summary.json >/dev/null"
check "stdout: the verdict" "grep -q '^verdict  *\(trade-off\|no trade-off\): ' $T/p.out"
check "front-01.yaml: the verdict on its first line, and a design sabot run takes" \
    "head -1 $T/p/front-01.yaml | grep -q '^# point 1 of $n of the front of study front: ' && '$SABOT' run $T/p/front-01.yaml --out $T/run1 --force >/dev/null 2>&1"

# ---- METRIC@CASE of a two-case objective ----
small cases '{metrics: [contact_time_s@contact, separation_distance_m@cg], points: 1}' \
    'evaluate: {modes: [cg, contact], combine: worst}'
"$SABOT" pareto "$T/cases.yaml" --out "$T/c" --maxeval 4 >"$T/c.out" 2>"$T/c.err"
rc=$?
check "a front of METRIC@CASE exits 0 ($(head -c 200 "$T/c.err"))" "[ $rc -eq 0 ]"
check "its pareto.csv names the per-case metrics" \
    "head -1 $T/c/pareto.csv | grep -q ',contact_time_s@contact,separation_distance_m@cg,separation_distance_m@cg_reached,objective,design$'"

# ---- the same tables on 1 and 2 jobs, under MPI, after a kill and a resume ----
cat >"$T/camp.yaml" <<EOF
name: fronts
studies:
  - {name: front, kind: pareto, objective: front.yaml}
EOF
same() { # same A B: the front's tables byte for byte
    for f in campaign.csv front/pareto.csv front/history.csv front/baselines.csv front/front-01.yaml; do
        cmp -s "$1/$f" "$2/$f" || return 1
    done
}
"$SABOT" campaign "$T/camp.yaml" --out "$T/j1" --jobs 1 --quiet >/dev/null 2>&1
"$SABOT" campaign "$T/camp.yaml" --out "$T/j2" --jobs 2 --quiet >/dev/null 2>&1
check "the front's tables are byte-identical on --jobs 1 and 2" "same $T/j1 $T/j2"
if ldd "$SABOT" 2>/dev/null | grep -q libmpi && command -v mpirun >/dev/null; then
    ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" \
        mpirun --allow-run-as-root --oversubscribe -n 2 "$SABOT" campaign "$T/camp.yaml" \
        --out "$T/mpi" --quiet >/dev/null 2>"$T/mpi.err"
    check "under mpirun -n 2: the same tables ($(head -c 200 "$T/mpi.err"))" "same $T/j1 $T/mpi"
else
    echo "(no MPI build: the MPI check is skipped)"
fi
t0=$(date +%s.%N)
"$SABOT" campaign "$T/camp.yaml" --out "$T/ref" --jobs 2 --quiet >/dev/null 2>&1
LEN=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.3f", b - a }')
midway=0
for frac in 0.2 0.5 0.8; do
    d="$T/k$frac"
    "$SABOT" campaign "$T/camp.yaml" --out "$d" --jobs 2 --quiet >/dev/null 2>&1 &
    pid=$!
    sleep "$(awk -v f="$frac" -v L="$LEN" 'BEGIN { printf "%.3f", f * L }')"
    kill -9 "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
    nl=$(cat "$d/journal.jsonl" 2>/dev/null | wc -l)
    [ "$nl" -gt 1 ] && [ "$nl" -lt "$(wc -l <"$T/ref/journal.jsonl")" ] && midway=$((midway + 1))
    "$SABOT" campaign "$T/camp.yaml" --out "$d" --resume --jobs 2 --quiet >/dev/null 2>"$d.err"
    check "killed at $frac of the run ($LEN s) and resumed: the same tables" \
        "[ \$? -eq 0 ] && same $T/ref $d"
done
check "a kill landed part-way ($midway of 3 left a part of the journal)" "[ $midway -ge 1 ]"

# ---- bad pareto sections: exit 2, one located line each ----
bad_section() { # bad_section WHAT PARETO PATTERN [EXTRA]
    small bad "$2" "${4:-}"
    "$SABOT" pareto "$T/bad.yaml" --out "$T/bad" >"$T/bad.out" 2>"$T/bad.err"
    local rc=$?
    check "$1: exit 2, one line '$3' ($(head -c 300 "$T/bad.err"))" \
        "[ $rc -eq 2 ] && [ \$(wc -l <$T/bad.err) -eq 1 ] && grep -qE '^$T/bad.yaml:[0-9]+:[0-9]+: error: pareto(\.[a-z]+(\[[0-9]\])?)?: .*$3' $T/bad.err && [ ! -e $T/bad ]"
}
bad_section "one metric" '{metrics: [separation_distance_m]}' "1 metric \(allowed: 2 or 3"
bad_section "a metric twice" '{metrics: [separation_distance_m, separation_distance_m]}' \
    "is metrics\[0\] too"
bad_section "an unknown metric" '{metrics: [separation_distance_m, max_thetta_deg]}' \
    "unknown metric .max_thetta_deg. \(allowed: contact_time_s, "
bad_section "a case of a one-case objective" '{metrics: [contact_time_s@nope, separation_distance_m]}' \
    "this objective has one case"
bad_section "a case that does not exist" '{metrics: [contact_time_s@nope, separation_distance_m@cg]}' \
    "unknown case .nope. in .contact_time_s@nope. \(allowed: contact_time_s@CASE, CASE one of cg, contact\)" \
    'evaluate: {modes: [cg, contact]}'
bad_section "a metric without its case in a two-case objective" \
    '{metrics: [contact_time_s, separation_distance_m@cg]}' "is recorded per case" \
    'evaluate: {modes: [cg, contact]}'
bad_section "a reference of the wrong length" '{reference: [1, 2, 3]}' "3 values for 2 metrics"
bad_section "a reference not finite" '{reference: [1, .nan]}' "not a finite number"
bad_section "scales without metrics" '{scales: [1, 1]}' "scales without metrics"
bad_section "a metric without a scale" '{metrics: [contact_time_s, max_theta_deg]}' \
    ".max_theta_deg. has no scale"
bad_section "a scale of 0" '{metrics: [contact_time_s, max_theta_deg], scales: [1, 0]}' \
    "scale 0 \(allowed: > 0"
bad_section "11 points with 3 metrics" \
    '{metrics: [contact_time_s, max_theta_deg, mass_kg], scales: [1, 1, 1], points: 11}' \
    "11 points with 3 metrics are 121 bounded runs"

# ---- the shipped robust front (its metric from the robust section's statistics) ----
sed -e "s#\.\./designs/#$SRC/designs/#; s#uncertainty: discard-uncertainty.yaml#uncertainty: $SRC/objectives/discard-uncertainty.yaml#; s/samples: 8/samples: 2/; s/^  points: 3/  points: 1/; s/sample_points: 16/sample_points: 3/" \
    "$SRC/objectives/lift-robust-front.yaml" >"$T/robust.yaml"
"$SABOT" pareto "$T/robust.yaml" --out "$T/r" --maxeval 2 >/dev/null 2>"$T/r.err"
rc=$?
if [ $rc -eq 2 ] && grep -q "unknown metric 'dart_impulse_Ns.mean'" "$T/r.err"; then
    echo "(skipped: the robust front's metric dart_impulse_Ns.mean is not recorded by this build)"
else
    check "the robust front file runs (exit $rc: $(head -c 200 "$T/r.err"))" \
        "[ $rc -le 1 ] && jq -e '.pareto.metrics == [\"dart_impulse_Ns.mean\", \"separation_distance_m\"] and .pareto.units[0] == \"N s\"' $T/r/summary.json >/dev/null"
fi
finish
