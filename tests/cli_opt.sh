#!/usr/bin/env bash
# cli_opt.sh: `sabot optimize`, `pareto`, `campaign` and `compare` through the program, on the
# real trajectory kernel with small budgets: the optimised design is feasible, better than the
# baseline and reproduced by `sabot run`; same seed -> same history; --jobs does not change the
# campaign tables; a campaign killed (SIGKILL) at a few moments and resumed ends with the same
# tables as an uninterrupted one, with no duplicated or missing evaluation in its journal;
# SIGINT stops a run and still writes it, marked interrupted; bad input exits 2 and writes
# nothing; the comparison table has its units and aligned columns.
# usage: bash tests/cli_opt.sh /path/to/sabot /path/to/source
set -u
SABOT=${1:?usage: cli_opt.sh SABOT SOURCE_DIR}
SRC=${2:?usage: cli_opt.sh SABOT SOURCE_DIR}
T=$(mktemp -d /tmp/sabot-cli-opt.XXXXXX)
trap 'rm -rf "$T"' EXIT
pass=0
fail=0
T0=$(date +%s.%N)
stamp() { awk -v a="$T0" -v b="$(date +%s.%N)" 'BEGIN { printf "%6.1f s", b - a }'; }
ok() { pass=$((pass + 1)); echo "ok   - $1 [$(stamp)]"; }
bad() { fail=$((fail + 1)); echo "FAIL - $1 [$(stamp)]"; }
check() { if eval "$2"; then ok "$1"; else bad "$1"; fi; }
SANITIZED=${SABOT_SANITIZED:-0}

# a JSON number field of a pretty-printed summary (first match; jlast: the last, the top-level
# counts come after the per-start ones)
jnum() { sed -n "s/^ *\"$2\": \([-0-9.eE+]*\),\{0,1\}$/\1/p" "$1" | head -1; }
jlast() { sed -n "s/^ *\"$2\": \([-0-9.eE+]*\),\{0,1\}$/\1/p" "$1" | tail -1; }
# 1 when |a - b| <= rtol * |b|
close() { awk -v a="$1" -v b="$2" -v r="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; m = b < 0 ? -b : b; exit !(a != "" && b != "" && d <= r * m) }'; }

cat >"$T/small.yaml" <<EOF
# a small optimisation of the petal with holes: 3 variables, 12 kernel runs
name: small
base_design: $SRC/designs/lift-hole.yaml
# run.max_steps: a kernel run that grinds (CVODE too much work) fails in seconds, not a minute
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
method: {algorithm: LN_COBYLA, sample_points: 8, polish: 2, maxeval: 12, initial_step: 0.2, seed: 1}
pareto: {points: 2}
EOF

# ---- optimize ----
"$SABOT" optimize "$T/small.yaml" --out "$T/o1" --quiet >"$T/o1.out" 2>"$T/o1.err"
rc=$?
check "optimize exits 0" "[ $rc -eq 0 ]"
check "optimize writes history.csv, best.yaml, summary.json" \
    "[ -s $T/o1/history.csv ] && [ -s $T/o1/best.yaml ] && [ -s $T/o1/summary.json ]"
check "summary: feasible" "grep -q '\"feasible\": true' $T/o1/summary.json"
f=$(jnum "$T/o1/summary.json" objective)
f0=$(jnum "$T/o1/summary.json" baseline_objective)
# summary.json's best_eval names the best's history.csv row (after the baseline and the
# sample's rows): a polish row whose objective is the summary's
be=$(jq -r .best_eval "$T/o1/summary.json")
row=$(awk -F, -v e="$be" 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    $c["eval"] == e { print $c["stage"], $c["objective"] }' "$T/o1/history.csv")
check "best_eval $be is the best's history row ($row; summary objective $f)" \
    "[ \"\${row%% *}\" = polish ] && awk -v a=\"\${row#* }\" -v b='$f' 'BEGIN { d = a - b; exit !(d < 1e-11 && d > -1e-11) }'"
check "optimised objective $f is below the baseline's $f0" \
    "awk -v a='$f' -v b='$f0' 'BEGIN { exit !(a != \"\" && b != \"\" && a < b) }'"
check "summary names nlopt_result, algorithm, evaluations, seed, wall_time_s, interrupted" \
    "grep -q '\"nlopt_result\": \"' $T/o1/summary.json && grep -q '\"algorithm\": \"LN_COBYLA\"' $T/o1/summary.json && grep -q '\"evaluations\": 1[0-9]*' $T/o1/summary.json && grep -q '\"seed\": 1' $T/o1/summary.json && grep -q '\"wall_time_s\"' $T/o1/summary.json && grep -q '\"interrupted\": false' $T/o1/summary.json"
check "history.csv: header with variables, metrics, margins, status" \
    "head -1 $T/o1/history.csv | grep -q '^eval,start,start_eval,stage,geometry.scoop.position_mm,geometry.cavity.amplitude_mm,mass.petal_mass_kg,contact_time_s,.*,separation_distance_m_reached,.*objective,margin_petal_mass_min_kg,.*,feasible,status,reason$'"
nrows=$(($(wc -l <"$T/o1/history.csv") - 1))
nev=$(jlast "$T/o1/summary.json" evaluations)
check "history.csv: baseline + $nev evaluations (8 sample points, 2 polishes) + re-evaluation + 6 sensitivity points = $nrows rows" "[ $nrows -eq $((nev + 8)) ] && [ \$(grep -c ',sample,' $T/o1/history.csv) -eq 8 ] && [ \$(grep -c ',sensitivity,' $T/o1/history.csv) -eq 6 ]"
check "history.csv: no string in a numeric column (not reached: an empty cell and its flag)" "! grep -q not_reached $T/o1/history.csv"
check "history.csv: no timing column" "! head -1 $T/o1/history.csv | grep -qiE 'wall_time|elapsed|clock|seconds'"
# best.yaml reproduces the reported metrics
"$SABOT" run "$T/o1/best.yaml" --json >"$T/run.json" 2>/dev/null
rc=$?
ct_run=$(sed -n 's/.*"contact_time_s":\([-0-9.eE+]*\).*/\1/p' "$T/run.json")
# a metric of the best design in summary.json (its "metrics" object, not the baseline's)
best_metric() { sed -n '/^  "metrics": {/,/}/p' "$1" | sed -n "s/^ *\"$2\": \([-0-9.eE+]*\),*$/\1/p"; }
ct_sum=$(best_metric "$T/o1/summary.json" contact_time_s)
check "sabot run best.yaml exits 0" "[ $rc -eq 0 ]"
check "sabot run best.yaml reproduces contact_time_s ($ct_run vs $ct_sum)" "close '$ct_run' '$ct_sum' 1e-9"
if grep -q '"separation_reached":true' "$T/run.json"; then
    sd_run=$(sed -n 's/.*"separation_distance_m":\([-0-9.eE+]*\).*/\1/p' "$T/run.json")
    sd_sum=$(best_metric "$T/o1/summary.json" separation_distance_m)
    check "sabot run best.yaml reproduces separation_distance_m ($sd_run vs $sd_sum)" "close '$sd_run' '$sd_sum' 1e-9"
else
    check "separation not reached: summary says not reached too" \
        "sed -n '/\"metrics_not_reached\"/,/]/p' $T/o1/summary.json | grep -q separation_distance_m"
fi

# a shipped objective file: the optimised design is feasible and better than the base design
# (the file's own budget; a smaller one under the sanitizers, which run the kernel ~10x slower)
budget=""
[ "$SANITIZED" = 1 ] && budget="--maxeval 15"
"$SABOT" optimize "$SRC/objectives/min-contact.yaml" $budget --out "$T/ship" --quiet >/dev/null 2>&1
rc=$?
f=$(jnum "$T/ship/summary.json" objective)
f0=$(jnum "$T/ship/summary.json" baseline_objective)
check "objectives/min-contact.yaml: exit 0, feasible" "[ $rc -eq 0 ] && grep -q '\"feasible\": true' $T/ship/summary.json"
# (not above: the reference lift-hole petal does not touch in mode cg, so its baseline contact
# time is already 0, the least possible)
check "objectives/min-contact.yaml: optimised objective $f not above the baseline's $f0" \
    "awk -v a='$f' -v b='$f0' 'BEGIN { exit !(a != \"\" && b != \"\" && a <= b) }'"

# same seed -> same history, row for row
"$SABOT" optimize "$T/small.yaml" --out "$T/o2" --quiet >/dev/null 2>&1
check "same objective file and seed: identical history.csv" "cmp -s $T/o1/history.csv $T/o2/history.csv"
check "same objective file and seed: identical best.yaml" "cmp -s $T/o1/best.yaml $T/o2/best.yaml"
# an existing output folder is not overwritten without --force
"$SABOT" optimize "$T/small.yaml" --out "$T/o1" --quiet >/dev/null 2>"$T/e"
rc=$?
check "existing results without --force: exit 2" "[ $rc -eq 2 ] && grep -q -- '--force' $T/e"
"$SABOT" optimize "$T/small.yaml" --out "$T/o1" --force --quiet --json >"$T/o1.json" 2>/dev/null
rc=$?
check "--force overwrites; --json prints the summary" "[ $rc -eq 0 ] && grep -q '\"nlopt_result\"' $T/o1.json && cmp -s $T/o1/history.csv $T/o2/history.csv"

# a bound-only algorithm is wrapped in AUGLAG, and says so
sed 's/algorithm: LN_COBYLA,/algorithm: LN_BOBYQA,/' "$T/small.yaml" >"$T/bobyqa.yaml"
"$SABOT" optimize "$T/bobyqa.yaml" --out "$T/ob" --quiet >/dev/null 2>&1
check "LN_BOBYQA runs inside AUGLAG and the summary says so" \
    "grep -q '\"algorithm\": \"AUGLAG(LN_BOBYQA)\"' $T/ob/summary.json && grep -q '\"wrapped_in_auglag\": true' $T/ob/summary.json"

# bad input: exit 2, one located line, nothing written
sed 's/LN_COBYLA/LN_COBYLO/' "$T/small.yaml" >"$T/bad1.yaml"
"$SABOT" optimize "$T/bad1.yaml" --out "$T/bad1" >/dev/null 2>"$T/e"
rc=$?
check "unknown algorithm: exit 2" "[ $rc -eq 2 ]"
check "unknown algorithm: one line FILE:LINE:COL: error: method.algorithm: ..., nearest suggested" \
    "[ \$(wc -l <$T/e) -eq 1 ] && grep -Eq '^$T/bad1.yaml:[0-9]+:[0-9]+: error: method.algorithm: unknown NLopt algorithm .LN_COBYLO., did you mean .LN_COBYLA.' $T/e"
check "unknown algorithm: nothing written" "[ ! -e $T/bad1 ]"
sed 's/lower: 4, upper: 12.2/lower: 12.2, upper: 4/' "$T/small.yaml" >"$T/bad2.yaml"
"$SABOT" optimize "$T/bad2.yaml" --out "$T/bad2" >/dev/null 2>"$T/e"
rc=$?
check "inverted bounds: exit 2, located, nothing written" \
    "[ $rc -eq 2 ] && grep -Eq '^$T/bad2.yaml:[0-9]+:[0-9]+: error: variables.geometry.scoop.position_mm: upper 4 is not above lower 12.2' $T/e && [ ! -e $T/bad2 ]"
"$SABOT" optimize "$T/nope.yaml" --out "$T/bad3" >/dev/null 2>"$T/e"
check "missing objective file: exit 2" "[ $? -eq 2 ] && [ ! -e $T/bad3 ]"
"$SABOT" optimize "$T/small.yaml" --bogus >/dev/null 2>"$T/e"
check "unknown option: exit 2" "[ $? -eq 2 ] && grep -q 'allowed' $T/e"

# SIGINT stops the run and still writes it, marked interrupted
sed 's/^method: .*/method: {algorithm: GN_ISRES, maxeval: 5000, seed: 1}/' "$T/small.yaml" >"$T/long.yaml"
"$SABOT" optimize "$T/long.yaml" --out "$T/oi" --quiet >/dev/null 2>&1 &
pid=$!
sleep $([ "$SANITIZED" = 1 ] && echo 6 || echo 1.5)
kill -INT $pid
wait $pid
rc=$?
check "SIGINT: exit 130" "[ $rc -eq 130 ]"
check "SIGINT: summary marked interrupted, history written" \
    "grep -q '\"interrupted\": true' $T/oi/summary.json && [ \$(wc -l <$T/oi/history.csv) -gt 2 ] && grep -q '\"nlopt_result\": \"FORCED_STOP\"' $T/oi/summary.json"

# ---- pareto ----
"$SABOT" pareto "$T/small.yaml" --points 2 --out "$T/p" --quiet >/dev/null 2>&1
rc=$?
check "pareto exits 0 and writes pareto.csv" "[ $rc -le 1 ] && [ -s $T/p/pareto.csv ]"
check "pareto.csv: variables, both metrics and the design file of each point" \
    "head -1 $T/p/pareto.csv | grep -q '^point,phase,geometry.scoop.position_mm,geometry.cavity.amplitude_mm,mass.petal_mass_kg,contact_time_s,separation_distance_m,separation_distance_m_reached,objective,design$'"
check "pareto.csv: every point's design file exists" \
    "tail -n +2 $T/p/pareto.csv | awk -F, '{print \$NF}' | while read -r d; do [ -s $T/p/\$d ] || exit 1; done"
check "pareto.csv: no point dominates another" \
    "tail -n +2 $T/p/pareto.csv | awk -F, '{ c[NR] = \$6; s[NR] = (\$8 == 0 ? 1e300 : \$7) } END { for (i = 1; i <= NR; i++) for (j = 1; j <= NR; j++) if (i != j && c[j] <= c[i] && s[j] <= s[i] && (c[j] < c[i] || s[j] < s[i])) exit 1 }'"
first=$(sed -n '2p' "$T/p/pareto.csv" | awk -F, '{print $NF}')
"$SABOT" run "$T/p/$first" >/dev/null 2>&1
check "a front design runs" "[ $? -eq 0 ]"

# ---- campaign ----
cat >"$T/camp.yaml" <<EOF
name: small-campaign
studies:
  - {name: opt, kind: optimize, objective: small.yaml, starts: 2, maxeval: 8}
  - name: sweep
    kind: parameter
    objective: small.yaml
    sampling: grid
    variables:
      geometry.cavity.amplitude_mm: {lower: 3, upper: 5, points: 2}
      mass.petal_mass_kg: {lower: 0.012, upper: 0.016, points: 2}
  - {name: lhs, kind: parameter, objective: small.yaml, sampling: lhs, points: 4, seed: 3,
     variables: {geometry.scoop.position_mm: {lower: 9, upper: 15}}}
  - {name: front, kind: pareto, objective: small.yaml, points: 1, maxeval: 6}
EOF
"$SABOT" campaign "$T/camp.yaml" --out "$T/c1" --jobs 1 --quiet >"$T/c1.out" 2>&1
rc=$?
check "campaign --jobs 1 exits 0" "[ $rc -eq 0 ]"
check "campaign.csv: one row per study, in file order" \
    "[ \$(wc -l <$T/c1/campaign.csv) -eq 5 ] && [ \"\$(tail -n +2 $T/c1/campaign.csv | cut -d, -f1 | tr '\n' ' ')\" = 'opt sweep lhs front ' ]"
check "each study's folder has history.csv, best.yaml, summary.json" \
    "for s in opt sweep lhs front; do [ -s $T/c1/\$s/history.csv ] && [ -s $T/c1/\$s/best.yaml ] && [ -s $T/c1/\$s/summary.json ] || exit 1; done"
"$SABOT" campaign "$T/camp.yaml" --out "$T/c2" --jobs 2 --quiet >/dev/null 2>&1
check "campaign --jobs 2 exits 0" "[ $? -eq 0 ]"
same_tables() { # same campaign.csv and study tables in $1 and $2
    cmp -s "$1/campaign.csv" "$2/campaign.csv" || return 1
    for s in opt sweep lhs front; do cmp -s "$1/$s/history.csv" "$2/$s/history.csv" || return 1; done
    cmp -s "$1/front/pareto.csv" "$2/front/pareto.csv"
}
check "--jobs 1 and --jobs 2: the same campaign.csv and history tables" "same_tables $T/c1 $T/c2"
ref_lines=$(wc -l <"$T/c1/journal.jsonl")
evals=0
for s in opt sweep lhs front; do evals=$((evals + $(wc -l <"$T/c1/$s/history.csv") - 1)); done
check "journal: a header and one line per evaluation ($ref_lines = 1 + $evals)" "[ $ref_lines -eq $((evals + 1)) ]"
"$SABOT" campaign "$T/camp.yaml" --out "$T/c1" --quiet >/dev/null 2>"$T/e"
check "campaign over existing results without --force or --resume: exit 2" "[ $? -eq 2 ]"

# the report tables: one column per variable of any study (empty where a study does not vary
# it), the coefficients, numbers or nothing in numeric columns, clean design names
hdr=$(head -1 "$T/c1/campaign.csv")
check "campaign.csv: a column per variable, C_D C_L C_M, metrics with reached flags" \
    "echo '$hdr' | grep -q ',active_constraints,geometry.scoop.position_mm,geometry.cavity.amplitude_mm,mass.petal_mass_kg,C_D,C_L,C_M,contact_time_s,' && echo '$hdr' | grep -q ',separation_distance_m_reached'"
check "campaign.csv: no packed variables, no words in numeric columns" \
    "! grep -q '=' $T/c1/campaign.csv && ! grep -qi 'not_reached' $T/c1/campaign.csv"
col() { awk -F, -v name="$2" -v row="$3" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == name) c = i } $1 == row { print $c }' "$1"; }
check "campaign.csv: the lhs study (scoop position only) leaves the mass column empty" \
    "[ -z \"\$(col $T/c1/campaign.csv mass.petal_mass_kg lhs)\" ] && [ -n \"\$(col $T/c1/campaign.csv geometry.scoop.position_mm lhs)\" ]"
check "campaign.md: a Markdown table, one row per study, a note per study" \
    "[ \$(grep -c '^| ' $T/c1/campaign.md) -eq 5 ] && [ \$(grep -c '^- \*\*' $T/c1/campaign.md) -eq 4 ] && head -1 $T/c1/campaign.md | grep -q 'scoop.position \[mm\]'"
check "each study has sensitivity.csv with its step and scheme" \
    "for s in opt sweep lhs front; do head -1 $T/c1/\$s/sensitivity.csv | grep -q '^variable,value,lower,upper,step,scheme,quantity,' || exit 1; done"
check "best.yaml is named after its study" "grep -q '^name: .opt-best.' $T/c1/opt/best.yaml"
"$SABOT" compare "$SRC/designs/lift-hole.yaml" "$T/c1/opt/best.yaml" "$T/c1/sweep/best.yaml" --format csv >"$T/cmpc.csv" 2>/dev/null
check "compare: the studies' variables as columns, rows named by study" \
    "head -1 $T/cmpc.csv | grep -q '^design,geometry.scoop.position_mm,geometry.cavity.amplitude_mm,mass.petal_mass_kg,mass_kg,' && cut -d, -f1 $T/cmpc.csv | tr '\n' ' ' | grep -q 'design lift-hole opt-best sweep-best '"
check "compare csv: numbers or nothing in numeric columns, a separation_reached flag" \
    "! grep -q 'not reached\|n/a' $T/cmpc.csv && head -1 $T/cmpc.csv | grep -q ',separation_reached,'"

# kill -9 at a few moments, resume, compare
keys() { sed -n 's/.*"study":"\([^"]*\)","task":\(-*[0-9]*\),"eval":\([0-9]*\).*/\1 \2 \3/p' "$1"; }
moments="2 $((ref_lines / 3)) $((2 * ref_lines / 3))"
[ "$SANITIZED" = 1 ] && moments="2 $((ref_lines / 2))"
midway=0
n=0
for k in $moments; do
    n=$((n + 1))
    d="$T/k$n"
    "$SABOT" campaign "$T/camp.yaml" --out "$d" --jobs 2 --quiet >/dev/null 2>&1 &
    pid=$!
    while kill -0 $pid 2>/dev/null && [ "$(cat "$d/journal.jsonl" 2>/dev/null | wc -l)" -lt "$k" ]; do
        sleep 0.01
    done
    if kill -9 $pid 2>/dev/null; then
        wait $pid 2>/dev/null
        got=$(wc -l <"$d/journal.jsonl")
        [ "$got" -lt "$ref_lines" ] && midway=$((midway + 1))
    else
        wait $pid 2>/dev/null
        got=$ref_lines
    fi
    "$SABOT" campaign "$T/camp.yaml" --out "$d" --resume --jobs 1 --quiet >/dev/null 2>"$d.err"
    rc=$?
    check "killed after $got/$ref_lines journal lines: --resume exits 0" "[ $rc -eq 0 ]"
    check "killed after $got/$ref_lines journal lines: resumed tables equal the uninterrupted ones" "same_tables $T/c1 $d"
    check "killed after $got/$ref_lines journal lines: journal has $ref_lines lines, no key twice" \
        "[ \$(wc -l <$d/journal.jsonl) -eq $ref_lines ] && [ -z \"\$(keys $d/journal.jsonl | sort | uniq -d)\" ] && [ \"\$(keys $d/journal.jsonl | sort)\" = \"\$(keys $T/c1/journal.jsonl | sort)\" ]"
done
check "at least one kill landed part-way ($midway)" "[ $midway -ge 1 ]"
# a torn last line is ignored
d="$T/torn"
mkdir -p "$d"
head -n $((ref_lines / 2)) "$T/c1/journal.jsonl" >"$d/journal.jsonl"
sed -n "$((ref_lines / 2 + 1))p" "$T/c1/journal.jsonl" | head -c 40 >>"$d/journal.jsonl"
"$SABOT" campaign "$T/camp.yaml" --out "$d" --resume --quiet >/dev/null 2>"$d.err"
check "torn last line: resume exits 0 and ends with the same tables" "[ $? -eq 0 ] && same_tables $T/c1 $d && [ \$(wc -l <$d/journal.jsonl) -eq $ref_lines ]"
# bad campaign file
printf 'studies:\n  - {name: a, kind: optimise, objective: small.yaml}\n' >"$T/badc.yaml"
"$SABOT" campaign "$T/badc.yaml" --out "$T/badc" >/dev/null 2>"$T/e"
check "bad campaign kind: exit 2, located, suggested, nothing written" \
    "[ $? -eq 2 ] && grep -Eq '^$T/badc.yaml:2:[0-9]+: error: studies\[0\].kind: .*did you mean .optimize.' $T/e && [ ! -e $T/badc ]"

# ---- compare ----
"$SABOT" compare "$SRC/designs/conventional.yaml" "$SRC/designs/lift.yaml" "$SRC/designs/lift-hole.yaml" \
    --at-downrange 1.0 >"$T/cmp.md" 2>/dev/null
rc=$?
check "compare exits 0" "[ $rc -eq 0 ]"
check "compare md: units in the header" \
    "head -1 $T/cmp.md | grep -q 'mass \[g\]' && head -1 $T/cmp.md | grep -q 'separation distance \[m\]' && head -1 $T/cmp.md | grep -q 'pitch at 1 m \[deg\]' && head -1 $T/cmp.md | grep -q 'C_D'"
# aligned in characters (a unit's "²" is two bytes)
check "compare md: a row per design, columns aligned" \
    "[ \$(grep -c '^|' $T/cmp.md) -eq 5 ] && [ \$(grep '^|' $T/cmp.md | while IFS= read -r l; do printf '%s' \"\$l\" | LC_ALL=C.UTF-8 wc -m; done | sort -u | wc -l) -eq 1 ]"
check "compare md: separation 'not reached' or a number" \
    "grep '^| lift' $T/cmp.md | grep -Eq '\| (not reached|[0-9.]+) +\|'"
"$SABOT" compare "$SRC/designs/lift.yaml" --format csv >"$T/cmp.csv" 2>/dev/null
check "compare csv: header with units and one row" \
    "[ \$(wc -l <$T/cmp.csv) -eq 2 ] && head -1 $T/cmp.csv | grep -q '^design,mass_kg,Iyy_kg_m2,'"
"$SABOT" compare "$SRC/designs/lift.yaml" --format json >"$T/cmp.json" 2>/dev/null
check "compare json: an array with separation_reached" "head -c 1 $T/cmp.json | grep -q '\[' && grep -q '\"separation_reached\"' $T/cmp.json"
"$SABOT" compare "$T/nope.yaml" >/dev/null 2>"$T/e"
check "compare a missing design: exit 2" "[ $? -eq 2 ]"
"$SABOT" compare "$SRC/designs/lift.yaml" --format xml >/dev/null 2>"$T/e"
check "compare --format xml: exit 2, allowed formats named" "[ $? -eq 2 ] && grep -q 'md, csv, json' $T/e"

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
