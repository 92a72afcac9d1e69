#!/usr/bin/env bash
# cli_mpi.sh: `mpirun -n 2 sabot campaign` against the threaded run of the same campaign: a
# small campaign (a two-start optimisation, a grid and a Latin-hypercube parameter study, a
# Pareto front of one bound) run with --jobs 2 and under MPI on 2 ranks gives byte-identical
# campaign.csv, history.csv of every study and pareto.csv; rank 0 alone writes (one output
# table on stdout); each evaluation is computed once (the journal holds as many evaluations
# as the threaded one); an output folder with results is refused without --force under MPI
# too (exit 2); a journal cut part-way resumes under MPI to the same tables, and a journal of
# other files is refused there too, as are ranks started with different files (rank 1's
# message reaching rank 0); a campaign of uncertainty studies gives the tables of
# --jobs 1 under MPI and resumes there from a cut journal. Skipped ("0 passed, 0 failed") only
# when the binary was built without MPI.
# usage: bash tests/cli_mpi.sh /path/to/sabot /path/to/source
set -u
SABOT=${1:?usage: cli_mpi.sh /path/to/sabot /path/to/source}
SRC=${2:?usage: cli_mpi.sh /path/to/sabot /path/to/source}
if ! ldd "$SABOT" 2>/dev/null | grep -q 'libmpi'; then
    echo "cli_mpi.sh: $SABOT was built without MPI: skipped"
    echo "0 passed, 0 failed"
    exit 0
fi
SRC=$(cd "$SRC" && pwd)
command -v mpirun >/dev/null || { echo "cli_mpi.sh: MPI build but no mpirun" >&2; exit 1; }
T=$(mktemp -d /tmp/sabot-cli-mpi.XXXXXX)
trap 'rm -rf "$T"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $1" >&2; }
check() { if eval "$2"; then ok; else bad "$1"; fi; }
# Open MPI's own allocations are not ours to leak-check (sanitizer builds)
# Open MPI itself leaks at exit (not our code): leak checking is off for the MPI runs
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
MPIRUN=(mpirun --allow-run-as-root --oversubscribe -n 2)

cat >"$T/small.yaml" <<EOF2
name: small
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
method: {algorithm: LN_COBYLA, maxeval: 8, initial_step: 0.2, seed: 1}
pareto: {points: 1}
EOF2
cat >"$T/camp.yaml" <<EOF2
name: mpi-campaign
studies:
  - {name: opt, kind: optimize, objective: small.yaml, starts: 2, maxeval: 6}
  - name: sweep
    kind: parameter
    objective: small.yaml
    sampling: grid
    variables:
      geometry.cavity.amplitude_mm: {lower: 3, upper: 5, points: 3}
  - {name: lhs, kind: parameter, objective: small.yaml, sampling: lhs, points: 3, seed: 3,
     variables: {geometry.scoop.position_mm: {lower: 5, upper: 12}}}
  - {name: front, kind: pareto, objective: small.yaml, points: 1, maxeval: 5}
EOF2

"$SABOT" campaign "$T/camp.yaml" --out "$T/thr" --jobs 2 --quiet >"$T/thr.out" 2>"$T/thr.err"
check "threaded campaign (--jobs 2) exits 0" "[ $? -eq 0 ]"
"${MPIRUN[@]}" "$SABOT" campaign "$T/camp.yaml" --out "$T/mpi" --quiet >"$T/mpi.out" \
    2>"$T/mpi.err"
rc=$?
check "mpirun -n 2 campaign exits 0 ($(head -c 300 "$T/mpi.err"))" "[ $rc -eq 0 ]"
check "campaign.csv identical to the threaded run" "cmp -s $T/thr/campaign.csv $T/mpi/campaign.csv"
for s in opt sweep lhs front; do
    check "$s/history.csv identical to the threaded run" \
        "cmp -s $T/thr/$s/history.csv $T/mpi/$s/history.csv"
    check "$s/best.yaml identical to the threaded run" \
        "cmp -s $T/thr/$s/best.yaml $T/mpi/$s/best.yaml"
done
check "front/pareto.csv identical to the threaded run" \
    "cmp -s $T/thr/front/pareto.csv $T/mpi/front/pareto.csv"
check "rank 0 alone prints the table (one header line)" \
    "[ \$(grep -c '^study ' $T/mpi.out) -eq 1 ]"
check "stdout identical to the threaded run's (but the folder)" \
    "diff <(sed 's#/thr (#/DIR (#' $T/thr.out) <(sed 's#/mpi (#/DIR (#' $T/mpi.out) >/dev/null"
check "the journal holds each evaluation once (as many lines as the threaded one)" \
    "[ \$(wc -l <$T/thr/journal.jsonl) -eq \$(wc -l <$T/mpi/journal.jsonl) ]"
check "journal: no duplicate keys" \
    "[ \$(sort $T/mpi/journal.jsonl | uniq -d | wc -l) -eq 0 ]"

# the folder now holds results: refused without --force, on every rank (exit 2)
"${MPIRUN[@]}" "$SABOT" campaign "$T/camp.yaml" --out "$T/mpi" --quiet >/dev/null 2>"$T/e"
rc=$?
check "existing results without --force under MPI: exit 2 (got $rc)" "[ $rc -eq 2 ]"
"${MPIRUN[@]}" "$SABOT" campaign "$T/camp.yaml" --out "$T/mpi" --force --quiet >/dev/null \
    2>"$T/e"
check "--force under MPI exits 0 and gives the same campaign.csv" \
    "[ $? -eq 0 ] && cmp -s $T/thr/campaign.csv $T/mpi/campaign.csv"

# a journal cut part-way (a killed run) resumes under MPI to the threaded run's tables, each
# evaluation once; a journal of other files is refused (exit 2), naming DIR/journal.jsonl
cp -r "$T/thr" "$T/cut"
rm -f "$T/cut/campaign.csv"
head -n $(($(wc -l <"$T/thr/journal.jsonl") / 2)) "$T/thr/journal.jsonl" >"$T/cut/journal.jsonl"
printf '{"study":"opt","ta' >>"$T/cut/journal.jsonl" # a torn last line
"${MPIRUN[@]}" "$SABOT" campaign "$T/camp.yaml" --out "$T/cut" --resume --quiet >/dev/null \
    2>"$T/e"
rc=$?
check "a cut journal resumed under MPI exits 0 ($(head -c 300 "$T/e"))" "[ $rc -eq 0 ]"
check "the resumed campaign.csv and history tables are the threaded run's" \
    "cmp -s $T/thr/campaign.csv $T/cut/campaign.csv && cmp -s $T/thr/opt/history.csv $T/cut/opt/history.csv && cmp -s $T/thr/front/pareto.csv $T/cut/front/pareto.csv"
check "the resumed journal holds each evaluation once (as many lines as the threaded one)" \
    "[ \$(wc -l <$T/thr/journal.jsonl) -eq \$(wc -l <$T/cut/journal.jsonl) ] && [ \$(sort $T/cut/journal.jsonl | uniq -d | wc -l) -eq 0 ]"
sed -i '1s/"fingerprint":"[0-9a-f]*"/"fingerprint":"0000000000000000"/' "$T/cut/journal.jsonl"
"${MPIRUN[@]}" "$SABOT" campaign "$T/camp.yaml" --out "$T/cut" --resume --quiet >/dev/null \
    2>"$T/e"
rc=$?
check "a journal of other files under MPI: exit 2, located at DIR/journal.jsonl:1 (got $rc)" \
    "[ $rc -eq 2 ] && grep -q '$T/cut/journal.jsonl:1: error: the journal was written for other files' $T/e"

# ranks started with different files (Open MPI's MPMD form: rank 1 gets a campaign whose grid
# has 4 points): refused before anything is written, exit 2, rank 1's message reaching rank 0's
# stderr (the library prints nothing; rank 0's caller does), the old folder untouched
sed 's/points: 3}/points: 4}/' "$T/camp.yaml" >"$T/camp4.yaml"
cp -r "$T/thr" "$T/keep"
before=$(ls -A "$T")
mpirun --allow-run-as-root --oversubscribe -n 1 "$SABOT" campaign "$T/camp.yaml" --out "$T/keep" \
    --force --quiet : -n 1 "$SABOT" campaign "$T/camp4.yaml" --out "$T/keep" --force --quiet \
    >/dev/null 2>"$T/e"
rc=$?
check "ranks with different files: exit 2 ($rc), rank 1's message on rank 0's stderr, once ($(head -c 300 "$T/e"))" \
    "[ $rc -eq 2 ] && [ \$(grep -c \"rank 1: $T/camp4.yaml: error: this rank's campaign is not rank 0's\" $T/e) -eq 1 ]"
check "ranks with different files: the folder is untouched" "diff -r $T/thr $T/keep >/dev/null"
check "ranks with different files: nothing new beside it (no staging folder)" \
    '[ "$(ls -A "$T")" = "$before" ]'

# uncertainty studies (their rows dealt to the ranks in tasks of 4, each row a journal record):
# the tables of --jobs 1, each row journalled once, and a cut journal resumed under MPI
cat >"$T/uq.yaml" <<EOF2
design: $SRC/designs/lift-hole.yaml
discard: {output_interval_mm: 2}
shared: {run.until_downrange_m: 0.5}
inputs:
  - {key: initial.q_degps, petals: each, distribution: normal, mean: 0, sd: 300}
  - {key: mass.petal_mass_kg, petals: 2, distribution: uniform, min: 0.0131, max: 0.0141}
sampling: {method: sobol, samples: 8, seed: 5}
sensitivity: {enabled: true, bootstrap: 10, outputs: [dart_impulse_Ns]}
EOF2
cat >"$T/uqcamp.yaml" <<EOF2
name: mpi-uq
studies:
  - {name: indices, kind: uncertainty, uncertainty: uq.yaml}
  - {name: lift, kind: uncertainty, uncertainty: uq.yaml, design: $SRC/designs/lift.yaml, sensitivity: false}
EOF2
uq_same() { # uq_same A B: every table of the two studies and campaign.csv byte for byte
    for f in campaign.csv indices/samples.csv indices/statistics.csv indices/convergence.csv \
        indices/sobol_indices.csv lift/samples.csv lift/statistics.csv; do
        cmp -s "$1/$f" "$2/$f" || return 1
    done
}
"$SABOT" campaign "$T/uqcamp.yaml" --out "$T/uqthr" --jobs 1 --quiet --no-plot >/dev/null 2>&1
"${MPIRUN[@]}" "$SABOT" campaign "$T/uqcamp.yaml" --out "$T/uqmpi" --quiet --no-plot >/dev/null \
    2>"$T/e"
rc=$?
check "uncertainty studies under mpirun -n 2: exit 0 ($(head -c 300 "$T/e"))" "[ $rc -eq 0 ]"
check "uncertainty studies under MPI: every table byte-identical to --jobs 1" "uq_same $T/uqthr $T/uqmpi"
check "uncertainty studies under MPI: 8 x 6 + 8 rows journalled, each once" \
    "[ \$(wc -l <$T/uqmpi/journal.jsonl) -eq 57 ] && [ \$(sort $T/uqmpi/journal.jsonl | uniq -d | wc -l) -eq 0 ]"
mkdir -p "$T/uqcut"
head -n 20 "$T/uqthr/journal.jsonl" >"$T/uqcut/journal.jsonl"
"${MPIRUN[@]}" "$SABOT" campaign "$T/uqcamp.yaml" --out "$T/uqcut" --resume --quiet --no-plot \
    >/dev/null 2>"$T/e"
check "uncertainty studies: a cut journal resumed under MPI gives the same tables" \
    "[ $? -eq 0 ] && uq_same $T/uqthr $T/uqcut && [ \$(wc -l <$T/uqcut/journal.jsonl) -eq 57 ]"

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
