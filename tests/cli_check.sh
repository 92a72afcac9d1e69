#!/usr/bin/env bash
# cli_check.sh: the default optimisation strategy (sample-polish) on a check problem that is not
# one of the shipped objectives (tests/objectives/check-cavity.yaml: three cavity variables of
# the petal with holes, several basins, a geometric constraint) must come within 2 % of the best
# point of a dense grid over the same three variables. The grid: 15 x 15 x 15 points over the
# bounds, then 11 x 11 x 11 over the cell around its best (+-1 coarse step, clipped to the
# bounds), 4,706 kernel runs in all (~8 s on 2 cores; under the sanitizers 6^3 + 5^3); its best
# is the truth. Also: the strategy's answer is feasible, better than the initial point's, and
# no worse than a local search from the initial point alone; the grid is a campaign, so it
# also checks parameter studies at scale.
# usage: bash tests/cli_check.sh /path/to/sabot /path/to/source
set -u
SABOT=${1:?usage: cli_check.sh SABOT SOURCE_DIR}
SRC=${2:?usage: cli_check.sh SABOT SOURCE_DIR}
# shellcheck source=tests/testlib.sh
. "$SRC/tests/testlib.sh"
T=$(mktemp -d /tmp/sabot-cli-check.XXXXXX)
trap 'rm -rf "$T"' EXIT
OBJ="$SRC/tests/objectives/check-cavity.yaml"
KEYS="geometry.cavity.start_mm geometry.cavity.length_mm geometry.cavity.amplitude_mm"
LO=(22.2 4.0 0.5)
HI=(34.0 18.0 7.5)
COARSE=15
FINE=11
[ "${SABOT_SANITIZED:-0}" = 1 ] && COARSE=6 && FINE=5 # ~10x slower kernel: a coarser truth

# the best feasible row of a parameter study's history.csv: "objective x1 x2 x3"
best_row() {
    awk -F, -v keys="$KEYS" 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; n = split(keys, k, " "); next }
        $c["stage"] == "point" && $c["feasible"] == 1 && (best == "" || $c["objective"] < best) {
            best = $c["objective"]; line = best; for (j = 1; j <= n; j++) line = line " " $c[k[j]] }
        END { print line }' "$1"
}
# a grid campaign over the box lo[] .. hi[] with n points per variable
grid() { # name n lo1 hi1 lo2 hi2 lo3 hi3
    local name=$1 n=$2
    shift 2
    {
        echo "name: $name"
        echo "studies:"
        echo "  - name: g"
        echo "    kind: parameter"
        echo "    objective: $OBJ"
        echo "    variables:"
        for k in $KEYS; do
            echo "      $k: {lower: $1, upper: $2, points: $n}"
            shift 2
        done
    } >"$T/$name.yaml"
    "$SABOT" campaign "$T/$name.yaml" --out "$T/$name" --jobs 2 --quiet >/dev/null 2>"$T/$name.err"
}

t0=$(date +%s.%N)
grid coarse $COARSE "${LO[0]}" "${HI[0]}" "${LO[1]}" "${HI[1]}" "${LO[2]}" "${HI[2]}"
check "coarse grid ($COARSE^3) runs" "[ $? -eq 0 ]"
read -r f1 x1 x2 x3 <<<"$(best_row "$T/coarse/g/history.csv")"
box=()
i=0
for x in $x1 $x2 $x3; do
    box+=($(awk -v x="$x" -v lo="${LO[$i]}" -v hi="${HI[$i]}" -v n=$COARSE 'BEGIN {
        h = (hi - lo) / (n - 1); a = x - h; b = x + h; if (a < lo) a = lo; if (b > hi) b = hi;
        printf "%.10g %.10g", a, b }'))
    i=$((i + 1))
done
grid fine $FINE "${box[@]}"
check "fine grid ($FINE^3 around the coarse best) runs" "[ $? -eq 0 ]"
read -r f2 y1 y2 y3 <<<"$(best_row "$T/fine/g/history.csv")"
truth=$(awk -v a="$f1" -v b="$f2" 'BEGIN { print (b < a ? b : a) }')
t1=$(date +%s.%N)
echo "# grid truth: objective $truth (coarse $f1 at $x1 $x2 $x3; fine $f2 at $y1 $y2 $y3), $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }') s"

"$SABOT" optimize "$OBJ" --out "$T/sp" --quiet >"$T/sp.out" 2>"$T/sp.err"
rc=$?
t2=$(date +%s.%N)
jnum() { sed -n "s/^ *\"$2\": \([-0-9.eE+]*\),\{0,1\}$/\1/p" "$1" | head -1; }
f=$(jnum "$T/sp/summary.json" objective)
f0=$(jnum "$T/sp/summary.json" baseline_objective)
nev=$(sed -n 's/^  "evaluations": \([0-9]*\),*$/\1/p' "$T/sp/summary.json" | tail -1)
echo "# default strategy: objective $f in $nev evaluations, $(awk -v a="$t1" -v b="$t2" 'BEGIN { printf "%.1f", b - a }') s; $(grep -A3 '"best": {' "$T/sp/summary.json" | tr -d '\n ')"
check "the default strategy is sample-polish, exits 0, feasible" \
    "[ $rc -eq 0 ] && grep -q '\"strategy\": \"sample-polish\"' $T/sp/summary.json && grep -q '\"feasible\": true' $T/sp/summary.json"
check "default strategy $f within 2 % of the grid's best $truth" \
    "awk -v f='$f' -v t='$truth' 'BEGIN { exit !(f != \"\" && f <= t + 0.02 * (t < 0 ? -t : t)) }'"
check "default strategy $f below the initial point's $f0" \
    "awk -v f='$f' -v b='$f0' 'BEGIN { exit !(f < b) }'"
# a single local search from the initial point, for the record (no assertion on its value
# beyond: the default strategy is not worse)
sed 's/^method: .*/method: {strategy: starts, algorithm: LN_COBYLA, maxeval: 100, seed: 1}/' "$OBJ" |
    sed "s|base_design: ../../designs|base_design: $SRC/designs|" >"$T/local.yaml"
"$SABOT" optimize "$T/local.yaml" --out "$T/local" --quiet >/dev/null 2>&1
fl=$(jnum "$T/local/summary.json" objective)
echo "# a local search (LN_COBYLA, 100 evaluations) from the initial point: $fl"
check "default strategy $f not worse than one local search from the initial point ($fl)" \
    "awk -v f='$f' -v l='$fl' 'BEGIN { exit !(f <= l) }'"
finish
