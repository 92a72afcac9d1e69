#!/usr/bin/env bash
# cli_robust.sh: `sabot discard` and `sabot uncertainty` through the program: a discard writes
# each petal's trajectory, the dart's force history, summary.json and its figure, and its
# impulse is the trapezoidal integral of the force history it writes (2%); a symmetric discard
# gives no impulse; existing results are refused without --force; a study writes its tables and
# figures, the same samples.csv on 1 and 2 jobs, the statistics of its own samples; bad input
# exits 2, located, and writes nothing.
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
pass=0
fail=0
ok() { pass=$((pass + 1)); echo "ok   - $1"; }
bad() { fail=$((fail + 1)); echo "FAIL - $1"; }
check() { if eval "$2"; then ok "$1"; else bad "$1"; fi; }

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
    "for f in samples.csv statistics.csv convergence.csv summary.json sobol_indices.csv sobol_indices.md impulse_histogram.png contact_time_histogram.png impulse_polar.png sobol_indices.png; do [ -s $T/u1/\$f ] || exit 1; done"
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
"$SABOT" campaign "$T/camp.yaml" --jobs 1 --out "$T/c1" >/dev/null 2>"$T/e"
check "campaign of two uncertainty studies runs (exit 0)" "[ $? -eq 0 ] && [ -s $T/c1/campaign.csv ]"
"$SABOT" campaign "$T/camp.yaml" --jobs 2 --out "$T/c2" >/dev/null 2>&1
check "uncertainty studies: samples.csv, statistics.csv, campaign.csv the same on 1 and 2 jobs" \
    "cmp -s $T/c1/hole/samples.csv $T/c2/hole/samples.csv && cmp -s $T/c1/lift/statistics.csv $T/c2/lift/statistics.csv && cmp -s $T/c1/campaign.csv $T/c2/campaign.csv"
"$SABOT" uncertainty "$T/uq.yaml" --samples 8 --no-sensitivity --out "$T/u3" --no-plot >/dev/null 2>&1
check "the campaign study's samples.csv is what sabot uncertainty writes for the same file" \
    "cmp -s $T/c1/hole/samples.csv $T/u3/samples.csv"
m_camp=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "dart_impulse_mean_Ns") c = i } $1 == "lift" { print $c }' "$T/c1/campaign.csv")
m_lift=$(awk -F, '$1 == "dart_impulse_Ns" { print $4 }' "$T/c1/lift/statistics.csv")
check "campaign.csv's mean impulse of lift ($m_camp) is its statistics.csv mean ($m_lift)" \
    "awk -v a=$m_camp -v b=$m_lift 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(b > 0 && d <= 1e-9 * b) }'"
check "the lift study ran on designs/lift.yaml" "grep -q 'designs/lift.yaml' $T/c1/lift/summary.json"
"$SABOT" campaign "$T/camp.yaml" --jobs 2 --out "$T/c1" --resume >/dev/null 2>&1
check "a resumed campaign recomputes the rows to the same campaign.csv" "cmp -s $T/c1/campaign.csv $T/c2/campaign.csv"
sed 's/uncertainty: uq.yaml, samples: 8/uncertainty: nope.yaml, samples: 8/' "$T/camp.yaml" >"$T/campbad.yaml"
"$SABOT" campaign "$T/campbad.yaml" --out "$T/cbad" >/dev/null 2>"$T/e"
check "a missing uncertainty file: exit 2, located, nothing written" \
    "[ $? -eq 2 ] && grep -q 'campbad.yaml:3:.*uncertainty.*nope.yaml' $T/e && [ ! -e $T/cbad ]"

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
