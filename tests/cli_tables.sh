#!/usr/bin/env bash
# cli_tables.sh: the tables and figures a design review reads, through the program. One unit per
# quantity: campaign.md and `sabot compare` show contact time in ms, clearances in mm, masses in
# g (their headers say so, their cells are campaign.csv's SI values times the factor), the CSV
# headers stay SI; campaign.md shows an uncertainty study's mean and p95 impulse and probability
# of contact, equal to campaign.csv's; `compare --compact` fits 100 characters; a sensitivity at
# an optimum on an active geometric constraint (the petal with holes, its scoop run back to the
# cavity: x + h is infeasible) is a number, the one-sided difference computed here by hand from
# history.csv; `sabot campaign` draws every study's figures into its folder's set, `--no-plot`
# none, and a --resume keeps them (and clears what a kill while they were drawn left) while a
# --force replaces them with the rest of the set.
# usage: bash tests/cli_tables.sh /path/to/sabot /path/to/source
set -u
SABOT=${1:?usage: cli_tables.sh SABOT SOURCE_DIR}
SRC=${2:?usage: cli_tables.sh SABOT SOURCE_DIR}
T=$(mktemp -d /tmp/sabot-cli-tables.XXXXXX)
trap 'rm -rf "$T"' EXIT
# shellcheck source=tests/testlib.sh
. "$SRC/tests/testlib.sh"
lsan_font_caches "$T" # the campaign draws figures

# the petal with holes, its scoop free to move aft of the cavity start (22.2 mm): the optimum
# runs back to it, the geometric margin cavity_front_mm active (12 evaluations, 0.1 s)
cat >"$T/act.yaml" <<EOF
name: act
base_design: $SRC/designs/lift-hole.yaml
fixed: {run.until_downrange_m: 1, run.max_steps: 20000}
variables:
  geometry.scoop.position_mm: {lower: 4, upper: 16, initial: 11}
objective:
  separation_distance_m: {weight: 1, scale: 1, if_not_reached: 6}
penalties: {infeasible: 100, kernel_failure: 100}
method: {strategy: starts, algorithm: LN_COBYLA, maxeval: 20, initial_step: 0.1, seed: 1}
EOF
cat >"$T/small.yaml" <<EOF
name: small
base_design: $SRC/designs/lift-hole.yaml
fixed: {run.until_downrange_m: 1, run.max_steps: 20000}
variables:
  geometry.scoop.angle_deg: {lower: 30, upper: 50, initial: 35}
  mass.petal_mass_kg: {lower: 0.011, upper: 0.016, initial: 0.0136}
objective:
  contact_time_s: {weight: 1, scale: 1.0e-3}
  separation_distance_m: {weight: 1, scale: 1, if_not_reached: 6}
penalties: {infeasible: 100, kernel_failure: 100}
method: {strategy: starts, algorithm: LN_COBYLA, maxeval: 4, seed: 1}
EOF
cat >"$T/camp.yaml" <<EOF
name: tables
studies:
  - {name: act, kind: optimize, objective: act.yaml}
  - {name: sweep, kind: parameter, objective: small.yaml, variables: {mass.petal_mass_kg: {lower: 0.012, upper: 0.016, points: 2}}}
  - {name: front, kind: pareto, objective: small.yaml, points: 1, maxeval: 4}
  - {name: uq, kind: uncertainty, uncertainty: $SRC/tests/objectives/small-uq.yaml, samples: 8, sensitivity: false}
EOF
camp() { "$SABOT" campaign "$T/camp.yaml" --jobs 2 --quiet "$@" >"$T/out" 2>"$T/err"; }

# the cell of campaign.md's first table in the row of study $1, column headed $2
md_cell() {
    awk -F' *[|] *' -v s="$1" -v h="$2" 'NR == 1 { for (i = 2; i < NF; i++) if ($i == h) c = i }
        NR > 2 && /^\| / && $2 == s && c { print $c; exit } /^$/ { exit }' "$T/C/campaign.md"
}
# the cell of campaign.csv in the row of study $1, column $2
csv_cell() {
    awk -F, -v s="$1" -v h="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == h) c = i }
        NR > 1 && $1 == s { print $c; exit }' "$T/C/campaign.csv"
}
# printf %.4g of $1 times $2, as campaign.md writes its cells
g4() { awk -v v="$1" -v f="$2" 'BEGIN { printf "%.4g", v * f }'; }

# ---- a campaign of every kind: figures, units, an uncertainty study's statistics ----
camp --out "$T/C"
rc=$?
[ $rc -eq 0 ] || sed 's/^/    /' "$T/err"
check "a campaign of an optimisation, a parameter study, a front and an uncertainty study: exit 0" \
    "[ $rc -eq 0 ] && [ -s $T/C/campaign.md ]"
figs_ok() { # figs_ok DIR NAME...: each NAME.svg and .png written and listed in DIR's manifest
    local d=$1 f
    shift
    for f in "$@"; do
        for x in svg png; do
            [ -s "$d/$f.$x" ] && grep -qx "$f.$x" "$d/.sabot-outputs" || return 1
        done
    done
}
check "the optimisation's folder gets convergence and variables, in its set" \
    "figs_ok $T/C/act convergence variables"
check "the parameter study's folder gets convergence and variables, in its set" \
    "figs_ok $T/C/sweep convergence variables"
check "the front's folder gets pareto, in its set" "figs_ok $T/C/front pareto"
check "the uncertainty study's folder gets its histograms and polar plot, in its set" \
    "figs_ok $T/C/uq impulse_histogram contact_time_histogram impulse_polar"
check "no staging folder is left" "[ -z \"\$(find $T/C -name '*sabot-new*')\" ]"

H=$(head -1 "$T/C/campaign.md")
for h in 'contact_time [ms]' 'min_clearance_after_separation [mm]' 'min_contact_clearance [mm]' \
    'penetration_integral [mm ms]' 'mass [g]' 'mass.petal_mass [g]' 'scoop.position [mm]' \
    'separation_distance [m]' 'max_theta [deg]' 'axial_velocity_lost [m/s]' \
    'contact_impulse [N s]' 'dart_impulse_mean [N s]' 'dart_impulse_p95 [N s]' \
    'contact_probability'; do
    check "campaign.md header: '$h'" "printf '%s' \"\$H\" | grep -qF '| $h |'"
done
check "campaign.md: no column in s, kg or m s" "! printf '%s' \"\$H\" | grep -qE '\\[(s|kg|m s)\\]'"
check "campaign.csv stays SI, the unit in the names" \
    "head -1 $T/C/campaign.csv | tr , '\\n' | grep -qx contact_time_s && head -1 $T/C/campaign.csv | tr , '\\n' | grep -qx mass.petal_mass_kg && head -1 $T/C/campaign.csv | tr , '\\n' | grep -qx dart_impulse_mean_Ns"
a=$(md_cell sweep 'contact_time [ms]') b=$(g4 "$(csv_cell sweep contact_time_s)" 1000)
check "campaign.md's contact time $a ms = campaign.csv's x 1000 ($b)" "[ -n '$a' ] && [ '$a' = '$b' ]"
a=$(md_cell sweep 'mass.petal_mass [g]') b=$(g4 "$(csv_cell sweep mass.petal_mass_kg)" 1000)
check "campaign.md's petal mass $a g = campaign.csv's x 1000 ($b)" "[ -n '$a' ] && [ '$a' = '$b' ]"
a=$(md_cell act 'min_clearance_after_separation [mm]')
b=$(g4 "$(csv_cell act min_clearance_after_separation_m)" 1000)
check "campaign.md's clearance $a mm = campaign.csv's x 1000 ($b)" "[ -n '$a' ] && [ '$a' = '$b' ]"
for m in dart_impulse_mean:dart_impulse_mean_Ns:'[N s]' dart_impulse_p95:dart_impulse_p95_Ns:'[N s]' \
    contact_probability:contact_probability:; do
    IFS=: read -r stem col unit <<<"$m"
    a=$(md_cell uq "$stem${unit:+ $unit}") b=$(g4 "$(csv_cell uq "$col")" 1)
    check "campaign.md's uncertainty $stem $a = campaign.csv's $col ($b)" \
        "[ -n '$a' ] && [ '$a' = '$b' ]"
done

# ---- the sensitivity at an active geometric constraint ----
S=$T/C/act/sensitivity.csv
check "act: the scoop runs back to the cavity, cavity_front_mm active (campaign.csv)" \
    "[ \"\$(csv_cell act active_constraints)\" = cavity_front_mm ]"
row=$(grep '^geometry.scoop.position_mm,.*,objective,' "$S")
IFS=, read -r _ x _ _ h scheme _ f0 d _ <<<"$row"
# x + h and x - h in history.csv's sensitivity rows: the one infeasible, the other's objective
hist() { awk -F, -v w="$1" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "objective") c = i }
    $4 == "sensitivity" && ($5 - w < 1e-6 && w - $5 < 1e-6) { print $c "," $0; exit }' "$T/C/act/history.csv"; }
up=$(hist "$(awk -v x="$x" -v h="$h" 'BEGIN { printf "%.17g", x + h }')")
down=$(hist "$(awk -v x="$x" -v h="$h" 'BEGIN { printf "%.17g", x - h }')")
check "x + h is infeasible across the constraint (history.csv says why)" \
    "printf '%s' '$up' | grep -q 'infeasible,geometric margin cavity_front_mm'"
fm=${down%%,*}
hand=$(awk -v f0="$f0" -v fm="$fm" -v h="$h" 'BEGIN { printf "%.10g", (f0 - fm) / h }')
check "d objective / d position is $d, the one-sided (f(x) - f(x - h)) / h = $hand, scheme $scheme" \
    "[ '$scheme' = backward-first-order ] && [ -n '$d' ] && awk -v a='$d' -v b='$hand' 'BEGIN { e = a - b; if (e < 0) e = -e; m = b < 0 ? -b : b; exit !(m > 0 && e <= 1e-5 * m) }'"
check "summary.json says the same scheme and derivative" \
    "jq -e '.sensitivity.variables[0] | .scheme == \"backward-first-order\" and (.derivatives.objective | type) == \"number\"' $T/C/act/summary.json >/dev/null"
"$SABOT" optimize "$T/act.yaml" --out "$T/O" --quiet >"$T/o.out" 2>&1
check "optimize prints the derivative per mm, never nan" \
    "grep -q '^  geometry.scoop.position  *-[0-9.e-]* per mm$' $T/o.out && ! grep -qi nan $T/o.out"
check "optimize prints its metrics in ms and mm, by their stems" \
    "grep -q '^  contact_time  *[0-9.e+-]* ms$' $T/o.out && grep -q '^  min_clearance_after_separation  *[0-9.e+-]* mm$' $T/o.out"

# ---- --no-plot, --resume, --force ----
camp --out "$T/N" --no-plot
check "--no-plot: the same tables, no figure" \
    "[ $? -eq 0 ] && cmp -s $T/C/campaign.csv $T/N/campaign.csv && cmp -s $T/C/campaign.md $T/N/campaign.md && [ -z \"\$(find $T/N -name '*.png' -o -name '*.svg')\" ]"
# what a kill -9 while the figures were drawn leaves: the staging folder beside the study's
L=$T/C/.act.sabot-new.4242
mkdir "$L" && printf '# staging folder of sabot plot\nstaging plot\n' >"$L/.sabot-outputs" &&
    echo half >"$L/convergence.png.tmp.4242"
camp --out "$T/C" --resume
check "--resume over the campaign with its figures and a killed drawing's staging folder: exit 0, the same table, the figures still the set's, the staging folder gone" \
    "[ $? -eq 0 ] && cmp -s $T/C/campaign.csv $T/N/campaign.csv && figs_ok $T/C/act convergence variables && figs_ok $T/C/uq impulse_polar && [ ! -e $L ]"
camp --out "$T/C" --force --format svg
check "--force: exit 0, the figures drawn again (svg only: the png of the old set went with it)" \
    "[ $? -eq 0 ] && [ -s $T/C/act/convergence.svg ] && [ ! -e $T/C/act/convergence.png ] && [ ! -e $T/C/front/pareto.png ]"
camp --out "$T/C" --force --no-plot
check "--force --no-plot: the whole set replaced, no figure left (they were the set's, not a user's)" \
    "[ $? -eq 0 ] && [ -z \"\$(find $T/C -name '*.png' -o -name '*.svg')\" ] && cmp -s $T/C/campaign.csv $T/N/campaign.csv"

# ---- compare: units, the compact form ----
"$SABOT" compare "$SRC/designs/conventional.yaml" "$T/N/sweep/best.yaml" >"$T/cmp.md" 2>/dev/null
H=$(head -1 "$T/cmp.md")
for h in 'mass [g]' 'mass.petal_mass [g]' 'CG xi [mm]' 'contact time [ms]' \
    'separation distance [m]' 'max pitch [deg]' 'axial velocity lost [m/s]' 'setback [g]'; do
    check "compare header: '$h'" "printf '%s' \"\$H\" | grep -qF '| $h '"
done
"$SABOT" compare "$SRC/designs/conventional.yaml" "$T/N/sweep/best.yaml" --format json >"$T/cmp.json" 2>/dev/null
a=$(awk -F' *[|] *' 'NR == 1 { for (i = 2; i < NF; i++) if ($i == "mass.petal_mass [g]") c = i } NR == 4 { print $c }' "$T/cmp.md")
b=$(jq -r '.[1].variables."mass.petal_mass_kg" * 1000' "$T/cmp.json")
check "compare's petal mass $a g = the design's kg x 1000 ($b)" \
    "[ -n '$a' ] && awk -v a='$a' -v b='$b' 'BEGIN { exit !(a - b < 1e-9 && b - a < 1e-9) }'"
sed 's/^name: .*/name: a-very-long-design-name-for-the-slide/' "$SRC/designs/lift.yaml" >"$T/long.yaml"
"$SABOT" compare "$SRC/designs/conventional.yaml" "$SRC/designs/lift.yaml" "$SRC/designs/lift-hole.yaml" \
    "$T/long.yaml" --compact --at-downrange 2 >"$T/compact.md" 2>/dev/null
check "compare --compact: exit 0, at most 100 characters a line" \
    "[ $? -eq 0 ] && [ \$(LC_ALL=C.UTF-8 wc -L <$T/compact.md) -le 100 ] && [ \$(wc -l <$T/compact.md) -ge 6 ]"
check "compare --compact: the design and six columns, short headers in ms, m, deg, g" \
    "head -1 $T/compact.md | grep -qF '| design ' && [ \$(head -1 $T/compact.md | tr -cd '|' | wc -c) -eq 8 ] && head -1 $T/compact.md | grep -qF 'contact [ms]' && head -1 $T/compact.md | grep -qF 'mass [g]' && head -1 $T/compact.md | grep -qF 'pitch [deg]'"
"$SABOT" compare "$SRC/designs/conventional.yaml" --format json >"$T/c1.json" 2>/dev/null
a=$(awk -F' *[|] *' '$2 == "conventional" { print $4 }' "$T/compact.md")
b=$(jq -r '.[0].contact_time_s * 1000' "$T/c1.json" | xargs printf '%.3f')
check "compact contact time $a ms = compare json's contact_time_s x 1000 ($b)" "[ -n '$a' ] && [ '$a' = '$b' ]"
check "compact: a name too long is cut with '...'" "grep -q '^| a-very-long-design-na\\.\\.\\. |' $T/compact.md"
"$SABOT" compare "$SRC/designs/lift.yaml" --compact --format csv >/dev/null 2>"$T/e"
check "compare --compact --format csv: exit 2, the form named" "[ $? -eq 2 ] && grep -q 'compact' $T/e"

finish
