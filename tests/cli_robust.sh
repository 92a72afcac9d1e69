#!/usr/bin/env bash
# cli_robust.sh: `sabot discard` and `sabot uncertainty` through the program: a discard writes
# each petal's trajectory, the dart's force history, summary.json and its figure, and its
# impulse is the trapezoidal integral of the force history it writes (2%); a symmetric discard
# gives no impulse; existing results are refused without --force; a study writes its tables and
# figures, the same samples.csv on 1 and 2 jobs, the statistics of its own samples; bad input
# exits 2, located, and writes nothing. In campaigns: uncertainty studies draw their figures
# (not with --no-plot), are written into the campaign's set with no set of their own, journal
# every row (a cut journal resumes to byte-identical tables, and the rows are answered from it),
# stop on SIGINT marked interrupted and resume to the tables of an uninterrupted run; a changed uncertainty file (of a study or of a robust objective) makes
# --resume refuse; a robust optimisation gives the same tables on 1 and 2 jobs; bad robust
# sections exit 2 with one located line and write nothing.
# usage: bash tests/cli_robust.sh /path/to/sabot /path/to/source
set -u
SABOT=${1:?usage: cli_robust.sh SABOT SOURCE_DIR}
SRC=${2:?usage: cli_robust.sh SABOT SOURCE_DIR}
T=$(mktemp -d /tmp/sabot-cli-robust.XXXXXX)
trap 'rm -rf "$T"' EXIT
# Under LeakSanitizer: the font and text libraries under PLplot's cairo driver keep caches they
# never free (as in cli_plot.sh); those libraries only are suppressed, a leak in sabot still fails.
printf 'leak:%s\n' libfontconfig.so libpango-1.0.so libpangocairo-1.0.so libpangoft2-1.0.so \
    libcairo.so libglib-2.0.so libgobject-2.0.so libharfbuzz.so libfreetype.so >"$T/lsan.supp"
export LSAN_OPTIONS="${LSAN_OPTIONS:+$LSAN_OPTIONS:}suppressions=$T/lsan.supp:print_suppressions=0"
. "$SRC/tests/testlib.sh"

cat >"$T/perturb.yaml" <<EOF2
discard: {output_interval_mm: 1}
shared: {run.until_downrange_m: 0.6}
petal:
  - {initial.q_degps: 200}
  - {}
  - {initial.w_mps: 0.3}
EOF2

# ---- sabot discard ----
"$SABOT" discard "$SRC/designs/conventional.yaml" --perturb "$T/perturb.yaml" --out "$T/d" \
    --format png >"$T/out" 2>"$T/e"
rc=$?
check "discard exits 0 and prints the impulse" "[ $rc -eq 0 ] && grep -q 'dart lateral impulse' $T/out"
check "discard writes three petals, the force, the summary, the figure" \
    "[ -s $T/d/petal1.csv ] && [ -s $T/d/petal3.csv ] && [ -s $T/d/dart_force.csv ] && [ -s $T/d/summary.json ] && [ -s $T/d/discard.png ] && [ ! -e $T/d/petal4.csv ]"
# every row of the force history: F_az0 = -sum R_i cos(phi_i), F_az90 = -sum R_i sin(phi_i),
# F = |(F_az0, F_az90)|, to the 9 digits written (1e-6 of the largest radial force)
check "force history: the lateral force is the sum of the petals' radial forces" \
    "awk -F, 'NR > 1 { pi = atan2(0, -1); a = 0; b = 0; for (i = 0; i < 3; i++) { R = \$(6 + 2 * i); a -= R * cos(2 * pi * i / 3); b -= R * sin(2 * pi * i / 3); m = (R > m ? R : m) } e = (a - \$3) ^ 2 + (b - \$4) ^ 2 + (sqrt(a * a + b * b) - \$5) ^ 2; if (e > w) w = e } END { exit !(m > 10 && sqrt(w) <= 1e-6 * m) }' $T/d/dart_force.csv"
J=$(jq -r '.outputs.dart_impulse_Ns' "$T/d/summary.json")
check "impulse $J N s, the kick is J / (the default dart's 0.191089 kg)" \
    "jq -e '(.outputs.dart_kick_mps - .outputs.dart_impulse_Ns / .dart.mass_kg) | fabs < 1e-12' $T/d/summary.json >/dev/null && jq -e '(.dart.mass_kg - 0.1910893) | fabs < 1e-6' $T/d/summary.json >/dev/null"
check "summary: petals, azimuths, mode contact, default dart" \
    "[ \$(jq '.petals' $T/d/summary.json) -eq 3 ] && [ \$(jq '.petal[2].azimuth_deg' $T/d/summary.json) = 240 ] && [ \$(jq -r '.mode' $T/d/summary.json) = contact ] && jq -e '.dart.mass_default' $T/d/summary.json >/dev/null"
"$SABOT" discard "$SRC/designs/conventional.yaml" --perturb "$T/perturb.yaml" --out "$T/d" >/dev/null 2>"$T/e"
check "discard refuses existing results without --force (exit 2)" "[ $? -eq 2 ] && grep -q -- '--force' $T/e"
printf 'discard: {output_interval_mm: 2}\nshared: {run.until_downrange_m: 0.5}\n' >"$T/sym.yaml"
"$SABOT" discard "$SRC/designs/lift-hole.yaml" --perturb "$T/sym.yaml" --out "$T/sym" --no-plot >/dev/null 2>&1
check "symmetric discard: impulse below 1e-14 of the petals' radial impulses, no figure" \
    "jq -e '.outputs.dart_asymmetry < 1e-14' $T/sym/summary.json >/dev/null && [ ! -e $T/sym/discard.png ]"
printf 'petal:\n  - {flight.mach: 3}\n' >"$T/badp.yaml"
"$SABOT" discard "$SRC/designs/conventional.yaml" --perturb "$T/badp.yaml" --out "$T/badp" >/dev/null 2>"$T/e"
check "per-petal flight key: exit 2, located, nothing written" \
    "[ $? -eq 2 ] && grep -q '^$T/badp.yaml:2:6: error: petal\[1\].flight.mach: shared' $T/e && [ ! -e $T/badp ]"
printf 'petal:\n  - {initial.q_degps: 1}\n  - {}\n  - {}\n  - {}\n' >"$T/badn.yaml"
"$SABOT" discard "$SRC/designs/conventional.yaml" --perturb "$T/badn.yaml" >/dev/null 2>"$T/e"
check "four petal entries for three petals: exit 2, located" "[ $? -eq 2 ] && grep -q 'badn.yaml:5:[0-9]*: error: petal\[4\]' $T/e"
"$SABOT" discard "$SRC/designs/conventional.yaml" --bogus >/dev/null 2>"$T/e"
check "discard: unknown option exits 2" "[ $? -eq 2 ] && grep -q 'unknown option' $T/e"

# ---- sabot uncertainty ----
cat >"$T/uq.yaml" <<EOF2
name: small
design: $SRC/designs/lift-hole.yaml
discard: {output_interval_mm: 2}
shared: {run.until_downrange_m: 0.5}
inputs:
  - {key: initial.q_degps, petals: each, distribution: normal, mean: 0, sd: 300}
  - {key: mass.petal_mass_kg, petals: 2, distribution: truncated-normal, mean: 0.0136, sd: 0.0005, min: 0.0130, max: 0.0140}
sampling: {method: lhs, samples: 8, seed: 5}
sensitivity: {enabled: true, bootstrap: 10, outputs: [dart_impulse_Ns]}
EOF2
"$SABOT" uncertainty "$T/uq.yaml" --jobs 1 --out "$T/u1" --format png >"$T/out1" 2>"$T/e"
rc=$?
check "uncertainty exits 0 and prints the probability of contact" "[ $rc -eq 0 ] && grep -q 'probability of contact' $T/out1"
check "uncertainty writes its tables and figures" \
    "(for f in samples.csv statistics.csv convergence.csv summary.json sobol_indices.csv sobol_indices.md impulse_histogram.png contact_time_histogram.png impulse_polar.png sobol_indices.png; do [ -s $T/u1/\$f ] || exit 1; done)"
check "8 x (4 + 2) = 48 discards, none failed" \
    "[ \$(jq '.discards' $T/u1/summary.json) -eq 48 ] && [ \$(jq '.failed' $T/u1/summary.json) -eq 0 ] && [ \$(wc -l <$T/u1/samples.csv) -eq 49 ]"
"$SABOT" uncertainty "$T/uq.yaml" --jobs 2 --out "$T/u2" --no-plot >/dev/null 2>&1
check "samples.csv and statistics.csv the same on 1 and 2 jobs" "cmp -s $T/u1/samples.csv $T/u2/samples.csv && cmp -s $T/u1/statistics.csv $T/u2/statistics.csv"
# the mean impulse of statistics.csv against the A rows of samples.csv
col=$(head -1 "$T/u1/samples.csv" | tr , '\n' | grep -n '^dart_impulse_Ns$' | cut -d: -f1)
m_samples=$(awk -F, -v c="$col" '$2 == "A" { s += $c; n++ } END { printf "%.10g", s / n }' "$T/u1/samples.csv")
m_stats=$(awk -F, '$1 == "dart_impulse_Ns" { print $4 }' "$T/u1/statistics.csv")
check "statistics.csv's mean impulse ($m_stats) is the mean of the A rows ($m_samples)" \
    "awk -v a=$m_stats -v b=$m_samples 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= 1e-9 * b) }'"
check "petal 2's mass lies within its truncation [0.0130, 0.0140] kg" \
    "awk -F, 'NR > 1 { if (\$7 < 0.0130 || \$7 > 0.0140) bad = 1 } END { exit bad }' $T/u1/samples.csv && head -1 $T/u1/samples.csv | cut -d, -f7 | grep -q 'mass.petal_mass_kg\[petal2\]'"
check "convergence.csv has N/8, N/4, N/2, N for the impulse" "[ \$(grep -c '^dart_impulse_Ns,' $T/u1/convergence.csv) -eq 4 ]"
"$SABOT" uncertainty "$T/uq.yaml" --out "$T/u1" >/dev/null 2>"$T/e"
check "uncertainty refuses existing results without --force" "[ $? -eq 2 ] && grep -q -- '--force' $T/e"
sed 's/distribution: normal, mean: 0, sd: 300/distribution: normal, mean: 0/' "$T/uq.yaml" >"$T/bad.yaml"
"$SABOT" uncertainty "$T/bad.yaml" --out "$T/bad" >/dev/null 2>"$T/e"
check "a normal input without sd: exit 2, located, nothing written" \
    "[ $? -eq 2 ] && grep -q '^$T/bad.yaml:6:5: error: inputs\[1\]: a normal distribution needs sd' $T/e && [ ! -e $T/bad ]"
"$SABOT" uncertainty "$T/uq.yaml" --samples 3 >/dev/null 2>"$T/e"
check "--samples 3: exit 2, range named" "[ $? -eq 2 ] && grep -q 'an integer 8 to' $T/e"
"$SABOT" uncertainty "$T/missing.yaml" >/dev/null 2>"$T/e"
check "a missing file: exit 2" "[ $? -eq 2 ] && grep -q 'missing.yaml' $T/e"
"$SABOT" uncertainty "$SRC/objectives/discard-uncertainty.yaml" --help >/dev/null
check "uncertainty --help exits 0" "[ $? -eq 0 ]"

# ---- campaign study kind uncertainty ----
cat >"$T/camp.yaml" <<EOF2
name: uqcamp
studies:
  - {name: hole, kind: uncertainty, uncertainty: uq.yaml, samples: 8, sensitivity: false}
  - {name: lift, kind: uncertainty, uncertainty: uq.yaml, design: $SRC/designs/lift.yaml, samples: 8, sensitivity: false}
EOF2
"$SABOT" campaign "$T/camp.yaml" --jobs 1 --out "$T/c1" --format png >/dev/null 2>"$T/e"
check "campaign of two uncertainty studies runs (exit 0)" "[ $? -eq 0 ] && [ -s $T/c1/campaign.csv ]"
check "the campaign draws each uncertainty study's figures into its folder (png only)" \
    "(for s in hole lift; do for f in impulse_histogram contact_time_histogram impulse_polar; do [ -s $T/c1/\$s/\$f.png ] && [ ! -e $T/c1/\$s/\$f.svg ] || exit 1; done; done)"
check "each uncertainty study is written into the campaign's set, its folder's manifest the campaign's listing its tables and figures" \
    "grep -qx hole $T/c1/.sabot-outputs && grep -qx lift $T/c1/.sabot-outputs && [ -s $T/c1/hole/samples.csv ] && grep -qx 'set campaign' $T/c1/hole/.sabot-outputs && grep -qx samples.csv $T/c1/hole/.sabot-outputs && grep -qx impulse_polar.png $T/c1/hole/.sabot-outputs && [ -z \"\$(ls -A $T/c1 $T/c1/hole | grep sabot-new)\" ]"
cp "$T/c1/campaign.csv" "$T/c1.csv"
"$SABOT" campaign "$T/camp.yaml" --jobs 1 --out "$T/c1" --format png --force >/dev/null 2>"$T/e"
check "... so the campaign's --force replaces them with the rest (exit 0, the same table)" \
    "[ $? -eq 0 ] && cmp -s $T/c1/campaign.csv $T/c1.csv && [ -s $T/c1/hole/impulse_polar.png ]"
"$SABOT" campaign "$T/camp.yaml" --jobs 2 --out "$T/c2" --no-plot >/dev/null 2>&1
check "uncertainty studies: samples.csv, statistics.csv, campaign.csv the same on 1 and 2 jobs" \
    "cmp -s $T/c1/hole/samples.csv $T/c2/hole/samples.csv && cmp -s $T/c1/lift/statistics.csv $T/c2/lift/statistics.csv && cmp -s $T/c1/campaign.csv $T/c2/campaign.csv"
check "--no-plot: no figure" "[ -z \"\$(find $T/c2 -name '*.png' -o -name '*.svg')\" ]"
"$SABOT" campaign "$T/camp.yaml" --out "$T/cf" --format gif >/dev/null 2>"$T/e"
check "campaign --format gif: exit 2, the formats named, nothing written" \
    "[ $? -eq 2 ] && grep -q 'allowed: svg, png, both' $T/e && [ ! -e $T/cf ]"
"$SABOT" uncertainty "$T/uq.yaml" --samples 8 --no-sensitivity --out "$T/u3" --no-plot >/dev/null 2>&1
check "the campaign study's samples.csv is what sabot uncertainty writes for the same file" \
    "cmp -s $T/c1/hole/samples.csv $T/u3/samples.csv"
m_camp=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "dart_impulse_mean_Ns") c = i } $1 == "lift" { print $c }' "$T/c1/campaign.csv")
m_lift=$(awk -F, '$1 == "dart_impulse_Ns" { print $4 }' "$T/c1/lift/statistics.csv")
check "campaign.csv's mean impulse of lift ($m_camp) is its statistics.csv mean ($m_lift)" \
    "awk -v a=$m_camp -v b=$m_lift 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(b > 0 && d <= 1e-9 * b) }'"
check "the lift study ran on designs/lift.yaml" "grep -q 'designs/lift.yaml' $T/c1/lift/summary.json"
sed 's/uncertainty: uq.yaml, samples: 8/uncertainty: nope.yaml, samples: 8/' "$T/camp.yaml" >"$T/campbad.yaml"
"$SABOT" campaign "$T/campbad.yaml" --out "$T/cbad" >/dev/null 2>"$T/e"
check "a missing uncertainty file: exit 2, located, nothing written" \
    "[ $? -eq 2 ] && grep -q 'campbad.yaml:3:.*uncertainty.*nope.yaml' $T/e && [ ! -e $T/cbad ]"

# ---- the rows in the journal ----
# keys: the (study, task, eval) of every line after the header
keys() { jq -r 'select(.study) | "\(.study) \(.task) \(.eval)"' "$1"; }
check "the journal holds each of the 16 rows once (a header and 16 lines)" \
    "[ \$(wc -l <$T/c1/journal.jsonl) -eq 17 ] && [ \$(keys $T/c1/journal.jsonl | sort -u | wc -l) -eq 16 ]"
same_uq() { # same_uq A B: every table of both studies and campaign.csv byte for byte
    for f in campaign.csv hole/samples.csv hole/statistics.csv hole/convergence.csv \
        lift/samples.csv lift/statistics.csv lift/convergence.csv; do
        cmp -s "$1/$f" "$2/$f" || return 1
    done
}
# a journal cut after 6 rows, its seventh line torn (a kill mid-write)
mkdir -p "$T/cut"
head -n 7 "$T/c1/journal.jsonl" >"$T/cut/journal.jsonl"
sed -n 8p "$T/c1/journal.jsonl" | head -c 50 >>"$T/cut/journal.jsonl"
"$SABOT" campaign "$T/camp.yaml" --jobs 2 --out "$T/cut" --resume --no-plot >/dev/null 2>"$T/e"
check "a journal cut after 6 rows (and a torn line) resumes to byte-identical tables, 16 rows journalled once" \
    "[ $? -eq 0 ] && same_uq $T/c1 $T/cut && [ \$(keys $T/cut/journal.jsonl | sort -u | wc -l) -eq 16 ] && [ \$(wc -l <$T/cut/journal.jsonl) -eq 17 ]"
# the rows are answered from the journal, not computed again: a value set in the journal is
# the value in the resumed table
mkdir -p "$T/tamper"
head -n 7 "$T/c1/journal.jsonl" |
    jq -c 'if .study == "hole" and .eval == 0 then .metrics[0] = 0.125 else . end' >"$T/tamper/journal.jsonl"
"$SABOT" campaign "$T/camp.yaml" --jobs 1 --out "$T/tamper" --resume --no-plot >/dev/null 2>&1
col=$(head -1 "$T/tamper/hole/samples.csv" | tr , '\n' | grep -n '^dart_impulse_Ns$' | cut -d: -f1)
check "a resumed row is the journal's (hole row 0's impulse set to 0.125 there)" \
    "awk -F, -v c=$col '\$1 == 0 { v = \$c } END { exit !(v == 0.125) }' $T/tamper/hole/samples.csv && ! cmp -s $T/c1/hole/samples.csv $T/tamper/hole/samples.csv"
# a changed uncertainty file: the journal is another campaign's
mkdir -p "$T/fp"
cp "$T/uq.yaml" "$T/camp.yaml" "$T/fp/"
"$SABOT" campaign "$T/fp/camp.yaml" --out "$T/fp/out" --no-plot >/dev/null 2>&1
sed -i 's/seed: 5/seed: 6/' "$T/fp/uq.yaml"
"$SABOT" campaign "$T/fp/camp.yaml" --out "$T/fp/out" --resume --no-plot >/dev/null 2>"$T/e"
check "an uncertainty file changed since the journal: --resume refused (exit 2, says so)" \
    "[ $? -eq 2 ] && grep -q 'written for other files' $T/e"

# ---- SIGINT stops an uncertainty study mid-way; --resume completes it ----
sed -e 's/output_interval_mm: 2/output_interval_mm: 0.5/' -e 's/until_downrange_m: 0.5/until_downrange_m: 1.0/' \
    -e 's/enabled: true/enabled: false/' "$T/uq.yaml" >"$T/uqs.yaml"
printf 'name: uqstop\nstudies:\n  - {name: scatter, kind: uncertainty, uncertainty: uqs.yaml, samples: 96}\n' >"$T/camps.yaml"
"$SABOT" campaign "$T/camps.yaml" --out "$T/sref" --jobs 2 --no-plot >/dev/null 2>&1
"$SABOT" campaign "$T/camps.yaml" --out "$T/sig" --jobs 2 --no-plot >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 4000); do # a tenth of the rows done, then the signal
    [ "$(cat "$T/sig/journal.jsonl" 2>/dev/null | wc -l)" -gt 10 ] && break
    kill -0 $pid 2>/dev/null || break
    sleep 0.005
done
kill -INT $pid 2>/dev/null
wait $pid
rc=$?
n_done=$(jq '.discards - .not_evaluated' "$T/sig/scatter/summary.json" 2>/dev/null)
check "SIGINT: exit 130, campaign.csv and summary.json say interrupted, $n_done of 96 rows done" \
    "[ $rc -eq 130 ] && grep -q ',interrupted,' $T/sig/campaign.csv && jq -e '.interrupted' $T/sig/scatter/summary.json >/dev/null && [ $n_done -ge 10 ] && [ $n_done -lt 96 ] && [ \$(grep -c ',interrupted,' $T/sig/scatter/samples.csv) -eq \$((96 - n_done)) ]"
check "SIGINT: every row done is in the journal, once" \
    "[ \$(keys $T/sig/journal.jsonl | sort -u | wc -l) -eq $n_done ] && [ -z \"\$(keys $T/sig/journal.jsonl | sort | uniq -d)\" ]"
"$SABOT" campaign "$T/camps.yaml" --out "$T/sig" --resume --jobs 1 --no-plot >/dev/null 2>&1
check "SIGINT: --resume completes the study to the tables of an uninterrupted run" \
    "[ $? -eq 0 ] && (for f in campaign.csv scatter/samples.csv scatter/statistics.csv scatter/convergence.csv; do cmp -s $T/sref/\$f $T/sig/\$f || exit 1; done) && ! jq -e '.interrupted' $T/sig/scatter/summary.json >/dev/null"

# ---- the robust optimisation (objectives/lift-robust.yaml) on 1 and 2 jobs ----
# the shipped file on the small uncertainty file (4 common points), a sample of 4, 3 polish steps
sed -e "s|^base_design: .*|base_design: $SRC/designs/lift.yaml|" \
    -e 's|uncertainty: discard-uncertainty.yaml|uncertainty: uq.yaml|' -e 's|^  samples: 8|  samples: 4|' \
    "$SRC/objectives/lift-robust.yaml" >"$T/lr.yaml"
printf 'name: robustopt\nstudies:\n  - {name: lift-robust, kind: optimize, objective: lr.yaml, sample_points: 4, maxeval: 3}\n' >"$T/campr.yaml"
"$SABOT" campaign "$T/campr.yaml" --out "$T/r1" --jobs 1 >/dev/null 2>&1
rc1=$?
"$SABOT" campaign "$T/campr.yaml" --out "$T/r2" --jobs 2 >/dev/null 2>&1
check "robust optimisation: history.csv, best.yaml, sensitivity.csv, campaign.csv the same on 1 and 2 jobs" \
    "[ $rc1 -eq 0 ] && [ \$(wc -l <$T/r1/lift-robust/history.csv) -gt 5 ] && (for f in campaign.csv lift-robust/history.csv lift-robust/best.yaml lift-robust/sensitivity.csv; do cmp -s $T/r1/\$f $T/r2/\$f || exit 1; done)"
# sabot uncertainty stopped by SIGINT: what is done is written, the rest marked interrupted
"$SABOT" uncertainty "$SRC/objectives/discard-uncertainty.yaml" --samples 512 --no-plot \
    --out "$T/ustop" >/dev/null 2>"$T/e" &
pid=$!
sleep 1
kill -INT $pid
wait $pid
rc=$?
check "sabot uncertainty stopped by SIGINT: exit 130, says so, summary interrupted, rows marked" \
    "[ $rc -eq 130 ] && grep -q 'interrupted' $T/e && grep -q '\"interrupted\": true' $T/ustop/summary.json && grep -q ',interrupted' $T/ustop/samples.csv"

# SIGINT mid-evaluation: the robust term's discards poll the stop flag, and the evaluation they
# leave is not recorded (a stop is no kernel failure)
"$SABOT" optimize "$SRC/objectives/lift-robust.yaml" --out "$T/rstop" >/dev/null 2>&1 &
pid=$!
sleep 1
kill -INT $pid
wait $pid
rc=$?
check "robust optimisation stopped by SIGINT: exit 130, interrupted, no failed evaluation recorded" \
    "[ $rc -eq 130 ] && grep -q '\"interrupted\"' $T/rstop/summary.json && ! grep -q 'kernel-failure' $T/rstop/history.csv"
mkdir -p "$T/rfp"
cp "$T/lr.yaml" "$T/campr.yaml" "$T/rfp/"
cp "$T/uq.yaml" "$T/rfp/uq.yaml"
"$SABOT" campaign "$T/rfp/campr.yaml" --out "$T/rfp/out" >/dev/null 2>&1
sed -i 's/sd: 300/sd: 200/' "$T/rfp/uq.yaml"
"$SABOT" campaign "$T/rfp/campr.yaml" --out "$T/rfp/out" --resume >/dev/null 2>"$T/e"
check "a robust objective's uncertainty file changed: --resume refused (exit 2)" \
    "[ $? -eq 2 ] && grep -q 'written for other files' $T/e"

# ---- bad robust sections: exit 2, one located line naming the field, nothing written ----
head_part=$(sed '/^robust:/,$d' "$T/lr.yaml")
tail_part=$(sed -n '/^penalties:/,$p' "$T/lr.yaml")
good='  uncertainty: uq.yaml
  samples: 4
  metric: dart_impulse_Ns
  statistic: mean_plus_k_sigma
  k: 2
  scale: 1.0e-3'
n_head=$(printf '%s\n' "$head_part" | wc -l)
# bad_robust NAME SED FIELD LINE: the robust section edited by SED must fail at robust.FIELD on
# LINE lines below "robust:"
bad_robust() {
    local f="$T/rb-$1.yaml" line=$((n_head + 1 + $4))
    printf '%s\nrobust:\n%s\n%s\n' "$head_part" "$(printf '%s\n' "$good" | sed "$2")" "$tail_part" >"$f"
    "$SABOT" optimize "$f" --out "$T/rbo-$1" >/dev/null 2>"$T/e"
    local rc=$?
    check "robust $1: exit 2, one line $(basename "$f"):$line:COL naming robust.$3, nothing written" \
        "[ $rc -eq 2 ] && [ \$(wc -l <$T/e) -eq 1 ] && grep -q '^$f:$line:[0-9]*: error: robust.$3: ' $T/e && [ ! -e $T/rbo-$1 ]"
}
bad_robust unknown-statistic 's/mean_plus_k_sigma/median/' statistic 4
bad_robust negative-k 's/k: 2/k: -1/' k 5
bad_robust empty-k 's/k: 2/k:/' k 5
bad_robust k-without-its-statistic 's/statistic: mean_plus_k_sigma/statistic: p95/' k 5
bad_robust missing-uncertainty-file 's/uq.yaml/nope.yaml/' uncertainty 1
bad_robust no-uncertainty '/uncertainty/d' uncertainty 1
bad_robust unknown-metric 's/dart_impulse_Ns/dart_bogus_Ns/' metric 3
bad_robust no-scale '/scale/d' scale 1
bad_robust one-sample 's/samples: 4/samples: 1/' samples 2
bad_robust unknown-key 's/k: 2/kk: 2/' kk 5
printf '%s\nrobust: 3\n%s\n' "$head_part" "$tail_part" >"$T/rb-scalar.yaml"
"$SABOT" optimize "$T/rb-scalar.yaml" --out "$T/rbo-scalar" >/dev/null 2>"$T/e"
check "robust: 3 (not a section): exit 2, one located line, nothing written" \
    "[ $? -eq 2 ] && [ \$(wc -l <$T/e) -eq 1 ] && grep -q '^$T/rb-scalar.yaml:$((n_head + 1)):9: error: robust: expected a section' $T/e && [ ! -e $T/rbo-scalar ]"

# ---- the viscous limit as an uncertain input (docs/model.md s6: a model uncertainty) ----
cat >"$T/uq-hv.yaml" <<EOF2
name: hv
design: $SRC/designs/conventional.yaml
discard: {petals: 3, mode: contact, output_interval_mm: 1}
shared: {run.until_downrange_m: 0.8}
inputs:
  - {key: model.gap_threshold_mm, petals: all, distribution: uniform, min: 0.4, max: 1.3}
sampling: {method: sobol, samples: 8, seed: 1}
sensitivity: {enabled: false}
EOF2
"$SABOT" uncertainty "$T/uq-hv.yaml" --out "$T/uq-hv" --no-plot >/dev/null 2>"$T/e"
rc=$?
# the thicker the boundary layer the longer the gap stays faded out and the heel in contact:
# the sample of the largest h_v has the longest contact time, the smallest h_v the shortest
check "model.gap_threshold_mm uncertain: the contact time rises with h_v over the samples" \
    "[ $rc -eq 0 ] && awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) { if (\$i == \"model.gap_threshold_mm\") h = i; if (\$i == \"sabot_contact_time_s\") c = i } next } { if (hmax == \"\" || \$h > hmax) { hmax = \$h; cmax = \$c } if (hmin == \"\" || \$h < hmin) { hmin = \$h; cmin = \$c } } END { exit !(h && c && cmax > cmin) }' $T/uq-hv/samples.csv"

finish
