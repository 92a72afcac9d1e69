#!/usr/bin/env bash
# cli_metrics.sh: discard outputs and robust statistics as metrics of ordinary optimisations
# (docs/optimizer.md, "Metrics"). On the conventional petal (scoop radius 11 mm, runs of 1.5 m;
# ~6 s in all):
# - the dart's lateral impulse of a perturbed discard (discard: {perturb: FILE}) minimised over
#   the scoop angle, its peak force bounded by a response constraint: the best design is
#   feasible and meets the bound, which the unconstrained best breaks; the best design's
#   outputs in summary.json equal what `sabot discard best.yaml --perturb FILE` reports (to its
#   12 digits; test_objective_metrics checks the bits); history.csv records the named outputs
#   after the kernel's metrics, and only those;
# - a robust statistic (petal1.mass_kg.mean over 8 draws) bounding the petal mass while the
#   objective pushes it up: the feasible best sits on the bound (0.5 %), the dart's p95 impulse
#   recorded beside it;
# - bad names: one located line each on stderr, exit 2, nothing written;
# - a campaign optimising the discard metric, killed part-way (SIGKILL), resumes to the tables
#   of a run never interrupted, each evaluation journalled once.
# usage: bash tests/cli_metrics.sh /path/to/sabot /path/to/source
set -u
SABOT=${1:?usage: cli_metrics.sh SABOT SOURCE_DIR}
SRC=${2:?usage: cli_metrics.sh SABOT SOURCE_DIR}
T=$(mktemp -d /tmp/sabot-cli-metrics.XXXXXX)
trap 'rm -rf "$T"' EXIT
# shellcheck source=tests/testlib.sh
. "$SRC/tests/testlib.sh"
if ! command -v jq >/dev/null; then
    echo "jq not found: cannot read the summaries"
    echo "0 passed, 1 failed"
    exit 1
fi

cat >"$T/pert.yaml" <<'EOF'
discard: {output_interval_mm: 1}
shared: {run.until_downrange_m: 1.5}
petal:
  - {initial.q_degps: 200}
  - {}
  - {initial.w_mps: 0.3}
EOF
# objective FILE [RESPONSE]: the impulse minimised from a scoop angle of 55 deg
objective() {
    cat >"$1" <<EOF
name: impulse
base_design: $SRC/designs/conventional.yaml
fixed: {run.until_downrange_m: 1.5, geometry.scoop.radius_mm: 11}
variables:
  geometry.scoop.angle_deg: {lower: 20, upper: 60, initial: 55}
discard: {perturb: pert.yaml}
objective:
  dart_impulse_Ns: {weight: 1, scale: 0.001}
  petal2.contact_time_s: {weight: 0, scale: 1.0e-3}
${2:-}
penalties: {infeasible: 100, kernel_failure: 100}
method: {strategy: starts, algorithm: LN_COBYLA, maxeval: ${3:-20}, initial_step: 0.1}
EOF
}
objective "$T/con.yaml" "response_constraints: {dart_peak_force_N: {max: 330, scale: 10}}"
objective "$T/free.yaml" "response_constraints: {sabot_contact_time_s: {max: 1}}"
"$SABOT" optimize "$T/con.yaml" --out "$T/con" >/dev/null 2>"$T/con.err"
check "constrained impulse optimisation exits 0" "[ $? -eq 0 ]"
"$SABOT" optimize "$T/free.yaml" --out "$T/free" >/dev/null 2>"$T/free.err"
check "unconstrained impulse optimisation exits 0" "[ $? -eq 0 ]"
num() { jq -r "$2" "$1"; }
check "the feasible best meets dart_peak_force_N <= 330 N ($(num "$T/con/summary.json" .metrics.dart_peak_force_N))" \
    "jq -e '.feasible and .metrics.dart_peak_force_N <= 330' $T/con/summary.json >/dev/null"
"$SABOT" discard "$T/free/best.yaml" --perturb "$T/pert.yaml" --out "$T/freed" >/dev/null 2>&1
check "the unconstrained best breaks the bound ($(num "$T/freed/summary.json" .outputs.dart_peak_force_N) N), with a smaller impulse" \
    "jq -e '.outputs.dart_peak_force_N > 330' $T/freed/summary.json >/dev/null && [ \$(jq -n --slurpfile a $T/free/summary.json --slurpfile b $T/con/summary.json '\$a[0].metrics.dart_impulse_Ns < \$b[0].metrics.dart_impulse_Ns') = true ]"
"$SABOT" discard "$T/con/best.yaml" --perturb "$T/pert.yaml" --out "$T/cond" >/dev/null 2>"$T/cond.err"
check "sabot discard of the best design exits 0" "[ $? -eq 0 ]"
# a number of a file at the 12 digits sabot discard writes (jq prints the double's 17)
at12() { jq -r "$2" "$1" | awk '{ printf "%.12g\n", $1 }'; }
for m in dart_impulse_Ns dart_peak_force_N; do
    a=$(at12 "$T/con/summary.json" ".metrics.$m")
    b=$(at12 "$T/cond/summary.json" ".outputs.$m")
    check "best design's $m $a = sabot discard's $b" "[ -n '$a' ] && [ '$a' = '$b' ]"
done
a=$(at12 "$T/con/summary.json" '.metrics["petal2.contact_time_s"]')
b=$(at12 "$T/cond/summary.json" '.petal[1].run.contact_time_s')
check "best design's petal2.contact_time_s $a = sabot discard's petal 2 $b" "[ -n '$a' ] && [ '$a' = '$b' ]"
H=$(head -1 "$T/con/history.csv")
check "history.csv: the named outputs follow the kernel's metrics, once each" \
    "echo '$H' | grep -q ',setback_g,dart_impulse_Ns,petal2.contact_time_s,dart_peak_force_N,' && [ \$(echo '$H' | grep -o 'dart_' | wc -l) -eq 3 ] && echo '$H' | grep -q ',margin_dart_peak_force_N_max,'"
H=$(head -1 "$T/free/history.csv")
check "history.csv of the other file: only its own named outputs" \
    "echo '$H' | grep -q ',setback_g,dart_impulse_Ns,petal2.contact_time_s,sabot_contact_time_s,' && ! echo '$H' | grep -q dart_peak_force_N"

# a robust statistic in response_constraints: petal 1's mean mass over the draws <= 16 g while
# the objective asks for the heaviest petal
cat >"$T/uq.yaml" <<EOF
design: $SRC/designs/conventional.yaml
discard: {output_interval_mm: 2}
shared: {run.until_downrange_m: 0.5}
inputs:
  - {key: initial.q_degps, petals: each, distribution: normal, mean: 0, sd: 100}
sampling: {method: sobol, samples: 8, seed: 1}
EOF
cat >"$T/rob.yaml" <<EOF
name: robust-mass
base_design: $SRC/designs/conventional.yaml
fixed: {run.until_downrange_m: 0.5}
variables:
  mass.petal_mass_kg: {lower: 0.012, upper: 0.020, initial: 0.014}
objective:
  mass_kg: {weight: -1, scale: 0.001}
  dart_impulse_Ns.p95: {weight: 0, scale: 0.001}
response_constraints:
  petal1.mass_kg.mean: {max: 0.016, scale: 0.001}
robust: {uncertainty: uq.yaml, samples: 8, metric: dart_impulse_Ns, statistic: mean, weight: 0, scale: 0.001}
penalties: {infeasible: 100, kernel_failure: 100}
method: {strategy: starts, algorithm: LN_COBYLA, maxeval: 20, initial_step: 0.1}
EOF
"$SABOT" optimize "$T/rob.yaml" --out "$T/rob" >/dev/null 2>"$T/rob.err"
check "robust-statistic constraint optimisation exits 0" "[ $? -eq 0 ]"
check "the feasible best's petal1.mass_kg.mean $(num "$T/rob/summary.json" '.metrics["petal1.mass_kg.mean"]') kg sits on the bound 0.016 (0.5 %)" \
    "jq -e '.feasible and (.metrics[\"petal1.mass_kg.mean\"] <= 0.016 * (1 + 1e-6)) and (.metrics[\"petal1.mass_kg.mean\"] > 0.016 * 0.995) and (.metrics.mass_kg == .metrics[\"petal1.mass_kg.mean\"])' $T/rob/summary.json >/dev/null"
check "the dart's p95 impulse over the draws recorded beside it ($(num "$T/rob/summary.json" '.metrics["dart_impulse_Ns.p95"]') N s)" \
    "jq -e '.metrics[\"dart_impulse_Ns.p95\"] > 0' $T/rob/summary.json >/dev/null && head -1 $T/rob/history.csv | grep -q ',setback_g,dart_impulse_Ns.p95,petal1.mass_kg.mean,'"

# bad names: one located line, exit 2, nothing written
bad_file() { # bad_file NAME LINE-9-REPLACEMENT LINE-10 WANT (line 9: the petal2 term)
    objective "$T/$1.yaml" "$3"
    sed -i "s|^  petal2.contact_time_s: .*|$2|" "$T/$1.yaml"
    "$SABOT" optimize "$T/$1.yaml" --out "$T/$1" >"$T/$1.out" 2>"$T/$1.err"
    local rc=$? want="$T/$1.yaml:$4"
    local got
    got=$(head -c ${#want} "$T/$1.err")
    if [ $rc -eq 2 ] && [ "$(wc -l <"$T/$1.err")" -eq 1 ] && [ "$got" = "$want" ] && [ ! -e "$T/$1" ]; then
        ok "$1: exit 2, one line: $(head -c 150 "$T/$1.err")"
    else
        bad "$1: exit $rc, $(cat "$T/$1.err") (want $want...)"
    fi
}
bad_file unknown "  dart_impulse_N: {weight: 0, scale: 1}" "" \
    "9:3: error: objective.dart_impulse_N: unknown metric 'dart_impulse_N': did you mean 'dart_impulse_Ns'? (allowed: "
bad_file unknown-response "  mass_kg: {weight: 0, scale: 1}" "response_constraints: {dart_peak_forse_N: {max: 1}}" \
    "10:24: error: response_constraints.dart_peak_forse_N: unknown metric 'dart_peak_forse_N': did you mean 'dart_peak_force_N'?"
bad_file stat-without-robust "  dart_impulse_Ns.mean: {weight: 0, scale: 1}" "" \
    "9:3: error: objective.dart_impulse_Ns.mean: 'dart_impulse_Ns.mean' is a statistic over the draws of a robust section, and the file has none"

# a campaign optimising the discard metric, killed part-way, resumes to the reference tables
objective "$T/camp-obj.yaml" "response_constraints: {dart_peak_force_N: {max: 330, scale: 10}}" 12
cat >"$T/camp.yaml" <<EOF
name: metrics-kill
studies:
  - {name: opt, kind: optimize, objective: $T/camp-obj.yaml, starts: 6, maxeval: 12}
EOF
t0=$(date +%s.%N)
"$SABOT" campaign "$T/camp.yaml" --out "$T/ref" --jobs 2 --quiet --no-plot >/dev/null 2>"$T/ref.err"
check "reference campaign exits 0" "[ $? -eq 0 ]"
t1=$(date +%s.%N)
NREF=$(wc -l <"$T/ref/journal.jsonl")
keys() { jq -r 'select(.study != null) | "\(.study) \(.task) \(.eval)"' "$1" | sort; }
"$SABOT" campaign "$T/camp.yaml" --out "$T/k" --jobs 2 --quiet --no-plot >/dev/null 2>&1 &
pid=$!
# SIGKILL once a third of the reference's journal lines are written (or half its run time)
half=$(awk -v a="$t0" -v b="$t1" 'BEGIN { print (b - a) / 2 }')
start=$(date +%s.%N)
while kill -0 $pid 2>/dev/null; do
    n=$(wc -l <"$T/k/journal.jsonl" 2>/dev/null || echo 0)
    now=$(date +%s.%N)
    if [ "$n" -ge $((NREF / 3)) ] || awk -v a="$start" -v b="$now" -v h="$half" 'BEGIN { exit !(b - a > h) }'; then
        break
    fi
    sleep 0.01
done
kill -9 $pid 2>/dev/null
killed=$?
wait $pid 2>/dev/null
got=$(wc -l <"$T/k/journal.jsonl" 2>/dev/null || echo 0)
check "the kill landed part-way ($got of $NREF journal lines)" "[ $killed -eq 0 ] && [ $got -lt $NREF ]"
"$SABOT" campaign "$T/camp.yaml" --out "$T/k" --resume --jobs 2 --quiet --no-plot >/dev/null 2>"$T/k.err"
check "the resume exits 0" "[ $? -eq 0 ]"
check "resumed tables equal the reference's (campaign.csv, opt/history.csv)" \
    "cmp -s $T/ref/campaign.csv $T/k/campaign.csv && cmp -s $T/ref/opt/history.csv $T/k/opt/history.csv"
check "each evaluation journalled once, the discard metrics in every record" \
    "[ -z \"\$(keys $T/k/journal.jsonl | uniq -d)\" ] && [ \"\$(keys $T/k/journal.jsonl)\" = \"\$(keys $T/ref/journal.jsonl)\" ]"
finish
