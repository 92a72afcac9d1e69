#!/usr/bin/env bash
# cli_kill.sh: a campaign killed at any moment resumes to the tables of a run never interrupted.
# A small campaign over the shipped objectives/min-contact.yaml (~0.7 s on 2 threads) is run
# once for the reference tables (its length sets the kill delays); then it is started again and killed with SIGKILL after delays spread from
# 0.05 s to the reference run's length (20 kill points; 5 under SABOT_SANITIZED=1), resumed with
# --resume, and its campaign.csv and history tables must equal the reference byte for byte, every
# complete journal line must be valid JSON (jq), and the journal must hold each reference
# evaluation key (study, task, eval) exactly once. SIGINT, SIGTERM and SIGHUP must end the run
# cleanly (exit 130, outputs written and marked interrupted, journal intact) and it must resume
# the same. A signal also stops an evaluation in progress: on a design that takes minutes (RK4
# steps of 1e-10 s), `sabot run`, `optimize` and `campaign` end within seconds of it with exit
# 130 and say so; the wall-time budget run.max_wall_s fails such a point with its reason and the
# optimiser goes on.
# usage: bash tests/cli_kill.sh /path/to/sabot /path/to/source
set -u
SABOT=${1:?usage: cli_kill.sh SABOT SOURCE_DIR}
SRC=${2:?usage: cli_kill.sh SABOT SOURCE_DIR}
T=$(mktemp -d /tmp/sabot-cli-kill.XXXXXX)
trap 'rm -rf "$T"' EXIT
# shellcheck source=tests/testlib.sh
. "$SRC/tests/testlib.sh"
NKILL=20
[ "${SABOT_SANITIZED:-0}" = 1 ] && NKILL=5
if ! command -v jq >/dev/null; then
    echo "jq not found: cannot check the journal"
    echo "0 passed, 1 failed"
    exit 1
fi

cat >"$T/camp.yaml" <<EOF
name: kill-test
studies:
  - {name: opt, kind: optimize, objective: $SRC/objectives/min-contact.yaml, starts: 2, maxeval: 10}
  - name: sweep
    kind: parameter
    objective: $SRC/objectives/min-contact.yaml
    sampling: grid
    variables:
      geometry.cavity.amplitude_mm: {lower: 2, upper: 5, points: 10}
      mass.petal_mass_kg: {lower: 0.012, upper: 0.016, points: 10}
EOF
# 100 sweep points: at well under 1 ms a trajectory a smaller campaign could end before a signal
# landed (with 36 it sometimes did)
STUDIES="opt sweep"
now() { date +%s.%N; }
same_tables() { # same campaign.csv and study history tables in $1 and $2
    cmp -s "$1/campaign.csv" "$2/campaign.csv" || return 1
    for s in $STUDIES; do cmp -s "$1/$s/history.csv" "$2/$s/history.csv" || return 1; done
}
# the evaluation keys of a journal, one "study task eval" a line (header skipped)
keys() { jq -r 'select(.study != null) | "\(.study) \(.task) \(.eval)"' "$1"; }
# every newline-terminated line of a journal is valid JSON
complete_lines_valid() {
    local n
    n=$(wc -l <"$1")
    [ "$n" -eq 0 ] && return 0
    head -n "$n" "$1" | jq -c . >/dev/null 2>&1
}
journal_ok() { # valid, and the reference keys each exactly once
    complete_lines_valid "$1/journal.jsonl" || return 1
    [ -z "$(keys "$1/journal.jsonl" | sort | uniq -d)" ] || return 1
    [ "$(keys "$1/journal.jsonl" | sort)" = "$(keys "$T/ref/journal.jsonl" | sort)" ]
}

t0=$(now)
"$SABOT" campaign "$T/camp.yaml" --out "$T/ref" --jobs 2 --quiet >/dev/null 2>"$T/ref.err"
rc=$?
t1=$(now)
LEN=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }')
check "reference campaign exits 0 ($LEN s)" "[ $rc -eq 0 ]"
nkeys=$(keys "$T/ref/journal.jsonl" | wc -l)
check "reference journal: valid JSON, $nkeys evaluations, no key twice" \
    "jq -c . $T/ref/journal.jsonl >/dev/null && [ $nkeys -gt 20 ] && [ -z \"\$(keys $T/ref/journal.jsonl | sort | uniq -d)\" ]"

# ---- SIGKILL at NKILL moments spread over the run ----
midway=0
for i in $(seq 0 $((NKILL - 1))); do
    delay=$(awk -v i="$i" -v n="$NKILL" -v L="$LEN" 'BEGIN { printf "%.3f", 0.05 + (n > 1 ? i * (L - 0.05) / (n - 1) : 0) }')
    d="$T/k$i"
    "$SABOT" campaign "$T/camp.yaml" --out "$d" --jobs 2 --quiet >/dev/null 2>&1 &
    pid=$!
    sleep "$delay"
    if kill -9 $pid 2>/dev/null; then
        wait $pid 2>/dev/null
        got=$(cat "$d/journal.jsonl" 2>/dev/null | wc -l)
        [ "$got" -gt 1 ] && [ "$got" -le "$nkeys" ] && midway=$((midway + 1))
    else
        wait $pid 2>/dev/null
        got="done"
    fi
    what="kill -9 at $delay s ($got journal lines)"
    if [ -e "$d/journal.jsonl" ] && ! complete_lines_valid "$d/journal.jsonl"; then
        bad "$what: a complete journal line is not valid JSON"
    fi
    # resume on 1 or 2 threads, alternately: the tables must not depend on it
    "$SABOT" campaign "$T/camp.yaml" --out "$d" --resume --jobs $((1 + i % 2)) --quiet >/dev/null 2>"$d.err"
    rc=$?
    if [ $rc -eq 0 ] && same_tables "$T/ref" "$d" && journal_ok "$d"; then
        ok "$what: resumed, tables equal the reference, journal complete"
    else
        bad "$what: resume exit $rc, tables $(same_tables "$T/ref" "$d" && echo same || echo differ), journal $(journal_ok "$d" && echo ok || echo bad)"
        head -3 "$d.err" | sed 's/^/    /'
    fi
    tmps=$(find "$d" -name '*.tmp.*' | head -1)
    [ -n "$tmps" ] && bad "$what: temporary file left: $tmps"
    beside=$(ls -A "$T" | grep "^\.k$i\.sabot-")
    [ -n "$beside" ] && bad "$what: left beside the folder after the resume: $beside"
done
# a quarter of the kills must land part-way (at least one under the sanitizers, whose timing
# differs from the reference run's)
need=$(((NKILL + 3) / 4))
[ "${SABOT_SANITIZED:-0}" = 1 ] && need=1
check "kills landed part-way through the run ($midway of $NKILL)" "[ $midway -ge $need ]"

# ---- SIGINT and SIGTERM: a clean stop, marked interrupted, then resumed ----
for sig in INT TERM HUP; do
    d="$T/sig$sig"
    "$SABOT" campaign "$T/camp.yaml" --out "$d" --jobs 2 --quiet >/dev/null 2>"$d.err1" &
    pid=$!
    # wait for a third of the evaluations so that the signal lands mid-run
    for _ in $(seq 1 2000); do
        [ "$(cat "$d/journal.jsonl" 2>/dev/null | wc -l)" -gt $((nkeys / 3)) ] && break
        kill -0 $pid 2>/dev/null || break
        sleep 0.005
    done
    kill -$sig $pid 2>/dev/null
    wait $pid
    rc=$?
    check "SIG$sig: exit 130 (interrupted, not a crash: $rc)" "[ $rc -eq 130 ]"
    check "SIG$sig: campaign.csv written and a study marked interrupted" \
        "[ -s $d/campaign.csv ] && grep -q ',interrupted,' $d/campaign.csv"
    check "SIG$sig: a study summary says interrupted: true" \
        "grep -lq '\"interrupted\": true' $d/*/summary.json"
    check "SIG$sig: journal intact (every line valid JSON, no key twice)" \
        "jq -c . $d/journal.jsonl >/dev/null 2>&1 && [ -z \"\$(keys $d/journal.jsonl | sort | uniq -d)\" ]"
    check "SIG$sig: no temporary file left" "[ -z \"\$(find $d -name '*.tmp.*')\" ]"
    "$SABOT" campaign "$T/camp.yaml" --out "$d" --resume --jobs 1 --quiet >/dev/null 2>"$d.err2"
    rc=$?
    check "SIG$sig: --resume exits 0, tables equal the reference, journal complete" \
        "[ $rc -eq 0 ] && same_tables $T/ref $d && journal_ok $d"
done

# ---- a signal stops an evaluation in progress ----
# the conventional petal with RK4 steps of 1e-10 s: about 6e7 steps, minutes of work
sed 's/^  integrator: cvode .*/  integrator: rk4\n  rk4_step_s: 1.0e-10\n  max_steps: 10000000/' \
    "$SRC/designs/conventional.yaml" >"$T/slow.yaml"
elapsed() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }
# within E M: E seconds (from the start of the command; its signal comes at 1 s) is below M
within() { awk -v e="$1" -v m="$2" 'BEGIN { exit !(e < m) }'; }
LIMIT=8
[ "${SABOT_SANITIZED:-0}" = 1 ] && LIMIT=20
t0=$(now)
timeout --preserve-status -s INT 1 "$SABOT" run "$T/slow.yaml" --out "$T/slowrun" >/dev/null 2>"$T/slowrun.err"
rc=$?
e=$(elapsed "$t0")
check "run: SIGINT during a minutes-long trajectory: exit $rc (130) after $e s, says interrupted, writes nothing" \
    "[ $rc -eq 130 ] && within $e $LIMIT && grep -q 'interrupted at t = ' $T/slowrun.err && [ ! -e $T/slowrun ]"
cat >"$T/slowobj.yaml" <<EOF
name: slow
base_design: $T/slow.yaml
fixed: {run.max_wall_s: 0.3}
variables:
  mass.petal_mass_kg: {lower: 0.015, upper: 0.020, initial: 0.018}
objective:
  contact_time_s: {weight: 1, scale: 1.0e-3}
penalties: {infeasible: 100, kernel_failure: 100}
method: {strategy: starts, algorithm: LN_COBYLA, maxeval: 3, seed: 1}
EOF
# the budget: every point fails after 0.3 s with its reason, and the optimiser goes on
"$SABOT" optimize "$T/slowobj.yaml" --out "$T/budget" --quiet >/dev/null 2>&1
rc=$?
nfail=$(grep -c 'kernel-failure,solver: wall-time budget (run.max_wall_s = 0.3 s) spent at t = ' "$T/budget/history.csv" 2>/dev/null)
check "optimize: run.max_wall_s fails each point with its reason, the optimiser goes on ($nfail of 5 points, exit $rc)" \
    "[ $rc -eq 1 ] && [ \"$nfail\" = 5 ]"
sed -i 's/run.max_wall_s: 0.3/run.max_wall_s: 600/' "$T/slowobj.yaml"
t0=$(now)
timeout --preserve-status -s TERM 1 "$SABOT" optimize "$T/slowobj.yaml" --out "$T/slowopt" --quiet >/dev/null 2>"$T/slowopt.err"
rc=$?
e=$(elapsed "$t0")
check "optimize: SIGTERM during an evaluation: exit $rc (130) after $e s, summary interrupted, the point not recorded" \
    "[ $rc -eq 130 ] && within $e $LIMIT && grep -q '\"interrupted\": true' $T/slowopt/summary.json && [ \$(wc -l <$T/slowopt/history.csv) -eq 1 ]"
# a campaign whose points each take 0.4 s (the budget): SIGHUP at 1 s lands in the third of
# its five evaluations, which is not recorded; the resume runs it and the rest
sed 's/run.max_wall_s: 600/run.max_wall_s: 0.4/' "$T/slowobj.yaml" >"$T/slowobj4.yaml"
cat >"$T/slowcamp.yaml" <<EOF
name: slow-camp
studies:
  - {name: opt, kind: optimize, objective: $T/slowobj4.yaml}
EOF
t0=$(now)
timeout --preserve-status -s HUP 1 "$SABOT" campaign "$T/slowcamp.yaml" --out "$T/slowcamp" --quiet >/dev/null 2>&1
rc=$?
e=$(elapsed "$t0")
n1=$(keys "$T/slowcamp/journal.jsonl" | wc -l)
check "campaign: SIGHUP during an evaluation: exit $rc (130) after $e s, marked interrupted, journal intact ($n1 of 5 evaluations)" \
    "[ $rc -eq 130 ] && within $e $LIMIT && grep -q ',interrupted,' $T/slowcamp/campaign.csv && jq -c . $T/slowcamp/journal.jsonl >/dev/null && [ $n1 -lt 5 ]"
"$SABOT" campaign "$T/slowcamp.yaml" --out "$T/slowcamp" --resume --quiet >/dev/null 2>&1
rc=$?
n2=$(keys "$T/slowcamp/journal.jsonl" | wc -l)
check "campaign: --resume runs the stopped evaluation and the rest: exit $rc (1: every point spends its budget, no valid result), $n2 evaluations journalled once each, history complete" \
    "[ $rc -eq 1 ] && [ $n2 -eq 5 ] && [ -z \"\$(keys $T/slowcamp/journal.jsonl | sort | uniq -d)\" ] && [ \$(wc -l <$T/slowcamp/opt/history.csv) -eq 6 ] && ! grep -q ',interrupted,' $T/slowcamp/campaign.csv"

finish "$NKILL kill points"
