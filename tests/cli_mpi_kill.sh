#!/usr/bin/env bash
# cli_mpi_kill.sh: an MPI campaign keeps what it finished. A small campaign (a two-start
# optimisation and a 200-point grid over the shipped objectives/min-contact.yaml) runs under
# `mpirun -n 2`; once its journal holds at least MIN_LINES lines, one rank is SIGKILLed (rank 1,
# then rank 0), or every rank is sent SIGINT (as srun forwards Ctrl-C), or mpirun is (Ctrl-C:
# Open MPI sends every rank SIGTERM and SIGKILL, each after odls_base_sigkill_timeout, set to 0
# here so that the stop lands mid-run on any machine, and exits 1 itself). Each signal goes at
# once when the journal has the lines, and the campaign has hundreds more to do. The journal
# must keep the evaluations finished before the signal (at least MIN_LINES lines, every complete
# line valid JSON, no key twice, fewer than the whole campaign's), and --resume (under MPI and
# threaded after the kill of rank 1, threaded after rank 0's, under MPI after a SIGINT) must
# give campaign.csv and history tables byte-identical to an uninterrupted --jobs 1 run, with
# the journal then holding each of its evaluation keys exactly once. A SIGINT
# that reaches the ranks ends the job with exit 130, the outputs written and marked interrupted,
# their history tables holding every journalled evaluation (as a threaded run's do).
# scripts/sabot-mpirun, sent Ctrl-C, passes SIGINT on to the ranks: the same exit 130.
# Skipped ("skipped: no mpirun") only when the binary was built without MPI.
# usage: bash tests/cli_mpi_kill.sh /path/to/sabot /path/to/source
set -u
SABOT=${1:?usage: cli_mpi_kill.sh /path/to/sabot /path/to/source}
SRC=${2:?usage: cli_mpi_kill.sh /path/to/sabot /path/to/source}
if ! ldd "$SABOT" 2>/dev/null | grep -q 'libmpi'; then
    echo "cli_mpi_kill.sh: skipped: no mpirun ($SABOT was built without MPI)"
    echo "0 passed, 0 failed"
    exit 0
fi
SRC=$(cd "$SRC" && pwd)
command -v mpirun >/dev/null || { echo "cli_mpi_kill.sh: MPI build but no mpirun" >&2; exit 1; }
command -v jq >/dev/null || { echo "cli_mpi_kill.sh: jq not found: cannot check the journal" >&2; exit 1; }
T=$(mktemp -d /tmp/sabot-cli-mpi-kill.XXXXXX)
trap 'rm -rf "$T"' EXIT
# shellcheck source=tests/testlib.sh
. "$SRC/tests/testlib.sh"
# Open MPI itself leaks at exit (not our code): leak checking is off for the MPI runs
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
MPIRUN=(mpirun --allow-run-as-root --oversubscribe -n 2)
LAUNCH=("${MPIRUN[@]}") # what start() runs the campaign under
MIN_LINES=40

cat >"$T/camp.yaml" <<EOF
name: mpi-kill
studies:
  - {name: opt, kind: optimize, objective: $SRC/objectives/min-contact.yaml, starts: 2, maxeval: 10}
  - name: sweep
    kind: parameter
    objective: $SRC/objectives/min-contact.yaml
    sampling: grid
    variables:
      geometry.cavity.amplitude_mm: {lower: 2, upper: 5, points: 20}
      mass.petal_mass_kg: {lower: 0.012, upper: 0.016, points: 10}
EOF
same_tables() { # same campaign.csv and study history tables in $1 and $2
    cmp -s "$1/campaign.csv" "$2/campaign.csv" || return 1
    for s in opt sweep; do cmp -s "$1/$s/history.csv" "$2/$s/history.csv" || return 1; done
}
# the evaluation keys of a journal, one "study task eval" a line (header skipped)
keys() { jq -r 'select(.study != null) | "\(.study) \(.task) \(.eval)"' "$1"; }
lines() { cat "$1/journal.jsonl" 2>/dev/null | wc -l; }
# kept DIR [MIN]: after the signal, the finished evaluations are in DIR's journal: at least MIN
# lines (MIN_LINES), every complete one valid JSON, no key twice, not yet the whole campaign
kept() {
    local n
    n=$(lines "$1")
    [ "$n" -ge "${2:-$MIN_LINES}" ] && head -n "$n" "$1/journal.jsonl" | jq -c . >/dev/null 2>&1 &&
        [ -z "$(keys "$1/journal.jsonl" | sort | uniq -d)" ] &&
        [ "$(keys "$1/journal.jsonl" | wc -l)" -lt "$nkeys" ]
}
complete() { # the reference's evaluation keys, each exactly once
    [ "$(keys "$1/journal.jsonl" | sort)" = "$(keys "$T/ref/journal.jsonl" | sort)" ]
}
# start DIR [MIN [OPTION...]]: the campaign under LAUNCH (mpirun; with OPTIONs) into DIR, in the
# background (pid in $pid), returning once DIR's journal holds MIN lines (MIN_LINES; or the job
# has ended)
start() {
    local d=$1 min=${2:-$MIN_LINES}
    shift $(($# < 2 ? $# : 2))
    "${LAUNCH[@]}" "$@" "$SABOT" campaign "$T/camp.yaml" --out "$d" --quiet >"$d.out" 2>"$d.err" &
    pid=$!
    for _ in $(seq 1 4000); do
        [ "$(lines "$d")" -ge "$min" ] && return 0
        kill -0 $pid 2>/dev/null || return 0
        sleep 0.005
    done
}
rank_pid() { # rank_pid MPIRUN_PID RANK: the process of that rank (a child of mpirun)
    local p
    for p in $(pgrep -P "$1"); do
        grep -qz "^OMPI_COMM_WORLD_RANK=$2\$" "/proc/$p/environ" 2>/dev/null && echo "$p"
    done
}
# resumed WHAT DIR MODE: --resume under MPI (mpi) or on 2 threads (threads) gives the reference
resumed() {
    local rc
    if [ "$3" = mpi ]; then
        "${MPIRUN[@]}" "$SABOT" campaign "$T/camp.yaml" --out "$2" --resume --quiet >/dev/null \
            2>"$2.rerr"
    else
        "$SABOT" campaign "$T/camp.yaml" --out "$2" --resume --jobs 2 --quiet >/dev/null 2>"$2.rerr"
    fi
    rc=$?
    check "$1: --resume ($3) exits 0 ($rc; $(head -c 200 "$2.rerr")), tables equal the uninterrupted run's, each evaluation journalled once" \
        "[ $rc -eq 0 ] && same_tables $T/ref $2 && complete $2"
}

"$SABOT" campaign "$T/camp.yaml" --out "$T/ref" --jobs 1 --quiet >/dev/null 2>"$T/ref.err"
rc=$?
nkeys=$(keys "$T/ref/journal.jsonl" | wc -l)
check "reference campaign (--jobs 1) exits 0, $nkeys evaluations" "[ $rc -eq 0 ] && [ $nkeys -gt 300 ]"

# ---- SIGKILL of one rank: the others are ended by mpirun; the journal keeps what was done ----
for r in 1 0; do
    d="$T/kill$r"
    start "$d"
    at=$(lines "$d")
    victim=$(rank_pid $pid $r)
    [ -n "$victim" ] && kill -9 "$victim"
    wait $pid
    rc=$?
    what="SIGKILL of rank $r at $at journal lines"
    check "$what: the job fails ($rc), the journal keeps the finished evaluations ($(lines "$d") lines)" \
        "[ -n '$victim' ] && [ $rc -ne 0 ] && kept $d"
    if [ "$r" = 1 ]; then # the folder of a killed MPI run resumes both ways
        cp -r "$d" "$d.thr"
        resumed "$what" "$d" mpi
        resumed "$what" "$d.thr" threads
    else
        resumed "$what" "$d" threads
    fi
done

# ---- SIGINT to mpirun (Ctrl-C): SIGTERM and SIGKILL to every rank; the journal keeps what was
# done. Open MPI waits a second before each (odls_base_sigkill_timeout); with 0 they go at once,
# so the stop lands mid-run however fast the machine is ----
d="$T/int"
start "$d" "$MIN_LINES" --mca odls_base_sigkill_timeout 0
kill -INT $pid
wait $pid
rc=$?
check "SIGINT to mpirun: the job ends ($rc: Open MPI's mpirun exits 1 on its own signal), the journal keeps the finished evaluations ($(lines "$d") lines)" \
    "[ $rc -ne 0 ] && kept $d"
resumed "SIGINT to mpirun" "$d" mpi

# ---- Ctrl-C to scripts/sabot-mpirun (SIGINT to its process group, as a terminal sends it):
# it passes SIGINT on to the ranks, so the job ends as a threaded run does, exit 130. The
# launcher runs in a process group of its own (set -m), as a terminal's foreground job does:
# a background job of a shell without job control would ignore SIGINT ----
d="$T/launcher"
set -m
LAUNCH=(env MPIRUN="${MPIRUN[0]}" "$SRC/scripts/sabot-mpirun" "${MPIRUN[@]:1}")
start "$d"
LAUNCH=("${MPIRUN[@]}")
set +m
kill -INT -- -$pid
wait $pid
rc=$?
said=0
grep -q 'interrupted: what was done is written; --resume continues' "$d.err" &&
    grep -q ',interrupted,' "$d/campaign.csv" && said=1
check "Ctrl-C to sabot-mpirun: exit 130 ($rc), says interrupted, campaign.csv marked interrupted" \
    "[ $rc -eq 130 ] && [ $said -eq 1 ]"
[ $said -eq 1 ] ||
    { echo "--- $d.err:"; tail -5 "$d.err"; echo "--- campaign.csv:"; cut -c1-80 "$d/campaign.csv"; }
check "Ctrl-C to sabot-mpirun: the journal keeps the finished evaluations ($(lines "$d") lines)" \
    "kept $d"
resumed "Ctrl-C to sabot-mpirun" "$d" mpi
MPIRUN=/nonexistent/mpirun "$SRC/scripts/sabot-mpirun" -n 2 true >"$T/nolauncher.err" 2>&1
rc=$?
check "sabot-mpirun without a launcher: exit 2 ($rc), names it ($(cat "$T/nolauncher.err"))" \
    "[ $rc -eq 2 ] && grep -q \"'/nonexistent/mpirun' not found\" $T/nolauncher.err"

# ---- SIGINT to every rank (as srun forwards Ctrl-C): exit 130, outputs marked interrupted ----
d="$T/intranks"
start "$d"
ranks=$(pgrep -P $pid)
[ -n "$ranks" ] && kill -INT $ranks
wait $pid
rc=$?
check "SIGINT to every rank: exit 130 ($rc), says interrupted, campaign.csv marked interrupted" \
    "[ $rc -eq 130 ] && grep -q 'interrupted: what was done is written; --resume continues' $d.err && grep -q ',interrupted,' $d/campaign.csv"
check "SIGINT to every rank: the journal keeps the finished evaluations ($(lines "$d") lines)" \
    "kept $d"
# as a threaded run's, the outputs hold what was done: a history row for each journalled one
rows=$(($(cat "$d/opt/history.csv" "$d/sweep/history.csv" | wc -l) - 2))
check "SIGINT to every rank: the history tables hold every journalled evaluation ($rows rows)" \
    "[ $rows -eq \$(keys $d/journal.jsonl | wc -l) ]"
resumed "SIGINT to every rank" "$d" mpi

finish
