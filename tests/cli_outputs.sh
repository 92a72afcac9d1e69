#!/usr/bin/env bash
# cli_outputs.sh: output folders nobody can clobber. (1) What sabot did not write is refused
# without --force, and with --force left alone: a user's own best.yaml, notes beside the
# outputs, a folder of theirs. (2) One command at a time per folder: a second campaign or
# optimisation on a folder in use is refused with the holder's pid. (3) A --force rewrite is all
# or nothing: the program is killed (strace fault injection: SIGKILL at the Nth rename, link,
# the folder swap or the removal of the old set) at every step of the rewrite, and the folder
# must then hold the old set or the new one, never a mix, with the notes untouched; the next
# command on the folder leaves nothing beside it and no temporary file.
# usage: bash tests/cli_outputs.sh /path/to/sabot /path/to/source
set -u
SABOT=${1:?usage: cli_outputs.sh SABOT SOURCE_DIR}
SRC=${2:?usage: cli_outputs.sh SABOT SOURCE_DIR}
T=$(mktemp -d /tmp/sabot-cli-out.XXXXXX)
trap 'rm -rf "$T"' EXIT
# shellcheck source=tests/testlib.sh
. "$SRC/tests/testlib.sh"
lsan_font_caches "$T" # discard and uncertainty draw figures
cd "$T" || exit 1

cat >"$T/obj.yaml" <<EOF
name: small
base_design: $SRC/designs/lift-hole.yaml
fixed: {run.until_downrange_m: 1, run.max_steps: 5000}
variables:
  geometry.scoop.position_mm: {lower: 8, upper: 16, initial: 12}
  mass.petal_mass_kg: {lower: 0.010, upper: 0.018, initial: 0.0142}
objective:
  contact_time_s: {weight: 1, scale: 1.0e-3}
  separation_distance_m: {weight: 1, scale: 1, if_not_reached: 6}
penalties: {infeasible: 100, kernel_failure: 100}
method: {strategy: starts, algorithm: LN_COBYLA, maxeval: 4, seed: 1}
EOF
opt() { "$SABOT" optimize "$T/obj.yaml" --quiet "$@" >/dev/null 2>"$T/err"; }
one_line() { [ "$(wc -l <"$T/err")" -eq 1 ] && grep -q -- "$1" "$T/err"; }
# a failed write of a set that had results: the file and its reason, then the last line says
# the folder keeps its earlier set (sb_cli_report_kept)
kept_old() { [ "$(wc -l <"$T/err")" -eq 2 ] && head -1 "$T/err" | grep -q -- "$1" && tail -1 "$T/err" | grep -q 'nothing of this run was written: R keeps its earlier result set'; }
# nothing left beside folder $1 (staging folders) and no temporary file in it
clean() { [ -z "$(ls -A "$(dirname "$1")" | grep -F ".$(basename "$1").sabot-")" ] && [ -z "$(find "$1" -name '*.tmp.*')" ]; }

# ---- (1) what sabot did not write ----
mkdir u && echo "my own design" >u/best.yaml
opt --out u
check "a folder with the user's best.yaml: refused without --force, named, untouched" \
    "[ $? -eq 2 ] && one_line \"holds files that sabot did not write: 'best.yaml'\" && [ \"\$(cat u/best.yaml)\" = 'my own design' ]"
opt --out u --force
check "--force does not replace a file sabot did not write: refused, untouched" \
    "[ $? -eq 2 ] && one_line \"u/best.yaml: not sabot's\" && [ \"\$(cat u/best.yaml)\" = 'my own design' ] && [ ! -e u/history.csv ]"
mkdir n && echo "notes" >n/notes.txt && ino=$(stat -c %i n/notes.txt)
opt --out n
check "a folder with notes: refused without --force" "[ $? -eq 2 ] && one_line \"'notes.txt'\""
opt --out n --force
rc=$?
check "with --force the outputs are written beside the notes, which stay the same file (exit $rc)" \
    "[ -s n/history.csv ] && [ -s n/best.yaml ] && [ \"\$(cat n/notes.txt)\" = notes ] && [ \$(stat -c %i n/notes.txt) = $ino ] && ! grep -q notes.txt n/.sabot-outputs"
opt --out n
check "the folder's outputs are then sabot's: a rerun without --force is refused" \
    "[ $? -eq 2 ] && one_line 'holds the results of an earlier run (allowed: --force'"
"$SABOT" run "$SRC/designs/lift-hole.yaml" --out n --force >/dev/null 2>"$T/err"
check "another command's --force replaces sabot's whole set (no history.csv left), notes stay" \
    "[ $? -eq 0 ] && [ -s n/trajectory.csv ] && [ ! -e n/history.csv ] && [ ! -e n/best.yaml ] && [ \$(stat -c %i n/notes.txt) = $ino ]"
mkdir -p f/mine && echo x >f/mine/a.txt
opt --out f --force
check "a folder of the user's inside: refused even with --force, untouched" \
    "[ $? -eq 2 ] && one_line 'f/mine: a folder that sabot did not write' && [ -s f/mine/a.txt ] && [ ! -e f/history.csv ]"
mkdir old && echo '{}' >old/summary.json
"$SABOT" run "$SRC/designs/lift-hole.yaml" --out old --force >/dev/null 2>"$T/err"
check "results without a manifest (another program's, or an older sabot's) are not sabot's" \
    "[ $? -eq 2 ] && one_line \"old/summary.json: not sabot's\" && [ \"\$(cat old/summary.json)\" = '{}' ]"
mkdir -p here && (cd here && "$SABOT" optimize "$T/obj.yaml" --quiet --out . --force >/dev/null 2>"$T/err")
check "--out . (the current folder) is refused: the folder is replaced as a whole" \
    "[ $? -eq 2 ] && one_line 'is the current folder or holds it'"
mkdir real && ln -s real link
opt --out link && opt --out link --force
check "--out through a symbolic link: the folder it names is written, the link stays" \
    "[ -L link ] && [ -s real/history.csv ] && clean real"
check "no staging folder or temporary file left by any of these" "clean u && clean n && clean f && clean real"

# ---- (2) one command at a time per folder ----
# wait_holder DIR PID N: until DIR's lock names PID (the command holds the folder), at most N
# times 10 ms
wait_holder() {
    for _ in $(seq 1 "$3"); do [ "$(cat "$1/.sabot-lock" 2>/dev/null)" = "$2" ] && return; sleep 0.01; done
}
sed 's/^  integrator: cvode .*/  integrator: rk4\n  rk4_step_s: 1.0e-10\n  max_steps: 10000000/' \
    "$SRC/designs/conventional.yaml" >"$T/slow.yaml" # minutes of work
sed "s|^base_design: .*|base_design: $T/slow.yaml|" "$T/obj.yaml" >"$T/slowobj.yaml"
printf 'name: slow\nstudies:\n  - {name: opt, kind: optimize, objective: %s}\n' "$T/slowobj.yaml" >"$T/camp.yaml"
"$SABOT" campaign "$T/camp.yaml" --out L --quiet >/dev/null 2>&1 &
pid=$!
wait_holder L $pid 500
"$SABOT" campaign "$T/camp.yaml" --out L --quiet >/dev/null 2>"$T/err"
check "a second campaign on a folder in use: refused, with the holder's pid" \
    "[ $? -eq 2 ] && one_line \"L is in use by another sabot process (pid $pid)\""
"$SABOT" campaign "$T/camp.yaml" --out L --resume --quiet >/dev/null 2>"$T/err"
check "... and a --resume of it" "[ $? -eq 2 ] && one_line 'in use by another sabot process'"
"$SABOT" optimize "$T/obj.yaml" --out L --force --quiet >/dev/null 2>"$T/err"
check "... and an optimisation with --force" "[ $? -eq 2 ] && one_line 'in use by another sabot process'"
kill -INT $pid
wait $pid
check "the first campaign was not disturbed: it stops on SIGINT, written as interrupted" \
    "[ $? -eq 130 ] && grep -q ',interrupted,' L/campaign.csv"
"$SABOT" campaign "$T/camp.yaml" --out L --force --quiet >/dev/null 2>"$T/err" &
pid=$!
# SIGINT once it holds the folder (a fixed sleep raced a slow start under the sanitizers)
wait_holder L $pid 1000
kill -INT $pid
wait $pid
check "once it ended the folder is free again (the lock goes with its process)" "[ $? -eq 130 ] && clean L"

# ---- (3) a --force rewrite is all or nothing ----
if ! command -v strace >/dev/null || ! strace -f -o /dev/null true 2>/dev/null; then
    echo "strace missing or not allowed to trace: the kill-injection cases are skipped"
else
    # the old set: a Pareto front (pareto.csv, baselines.csv, ...); the new: an optimisation
    old_set() {
        rm -rf D "$T"/.D.sabot-*
        "$SABOT" pareto "$T/obj.yaml" --points 2 --maxeval 3 --out D --quiet >/dev/null 2>&1
        echo "notes" >D/notes.txt
    }
    names() { ls -A "$1" | grep -v '^\.sabot-lock$' | sort | tr '\n' ' '; }
    # inject SYSCALL N CMD...: CMD under strace, SIGKILL at its Nth SYSCALL; rc its exit status
    # (137: killed). The subshell keeps the shell's "Killed" report off the output.
    inject() {
        local sc=$1 n=$2
        shift 2
        (strace -f -o /dev/null -e inject="$sc":signal=SIGKILL:when="$n" "$@" >/dev/null 2>&1
            echo $? >"$T/rc") 2>/dev/null
        rc=$(cat "$T/rc")
    }
    old_set
    cp D/history.csv "$T/old.history"
    OLDN=$(names D)
    opt --out E
    cp E/history.csv "$T/new.history"
    echo "notes" >E/notes.txt
    NEWN=$(names E)
    state() {
        if [ "$(names D)" = "$OLDN" ] && cmp -s D/history.csv "$T/old.history"; then echo old
        elif [ "$(names D)" = "$NEWN" ] && cmp -s D/history.csv "$T/new.history"; then echo new
        else echo mix; fi
    }
    # each syscall of the rewrite in turn, until a run gets through without being killed: the
    # renames of the staged files, the link of what stays, the swap, the removal of the old set
    nkill=0
    for sc in rename link renameat2 unlink rmdir; do
        for n in $(seq 1 12); do
            old_set
            inject "$sc" "$n" "$SABOT" optimize "$T/obj.yaml" --out D --force --quiet
            [ $rc -ne 137 ] && break # no ${n}th $sc: the rewrite is past
            nkill=$((nkill + 1))
            s=$(state)
            want=old
            case $sc in unlink | rmdir) want=new ;; esac
            [ "$sc" = rename ] && [ -z "$(ls -A "$T" | grep '^\.D\.sabot-new\.')" ] && want=new
            opt --out D # the next command on D: refused (exit 2), and cleans up beside it
            rc2=$?
            if [ "$s" = "$want" ] && [ "$(cat D/notes.txt)" = notes ] && [ $rc2 -eq 2 ] && clean D; then
                ok "killed at $sc no. $n of a --force rewrite: D holds the $s set, notes kept, nothing left after the next command"
            else
                bad "killed at $sc no. $n: D holds '$s' (expected $want), next command exit $rc2, beside: $(ls -A "$T" | grep '^\.D\.' | tr '\n' ' ')"
            fi
        done
    done
    check "kill points injected: $nkill (each rename, the link, the swap, the removal)" "[ $nkill -ge 9 ]"
    old_set
    opt --out D --force
    check "the same rewrite without a kill: the new set" "[ \"\$(state)\" = new ] && clean D"    # a campaign rewritten with --force: its journal is staged too, so a kill before the swap
    # leaves the old campaign whole, and --resume continues that one
    printf 'name: c\nstudies:\n  - {name: s, kind: parameter, objective: %s, variables: {mass.petal_mass_kg: {lower: 0.012, upper: 0.016, points: %s}}}\n' \
        "$T/obj.yaml" 2 >"$T/c2.yaml"
    sed 's/points: 2}/points: 3}/' "$T/c2.yaml" >"$T/c3.yaml"
    "$SABOT" campaign "$T/c2.yaml" --out C --quiet >/dev/null 2>&1
    cp C/campaign.csv "$T/c2.csv"
    njr=$(grep -c '"study"' C/journal.jsonl) # the records of the uninterrupted run
    for inj in rename:2 renameat2:1; do
        inject "${inj%:*}" "${inj#*:}" "$SABOT" campaign "$T/c3.yaml" --out C --force --quiet
        "$SABOT" campaign "$T/c2.yaml" --out C --resume --quiet >/dev/null 2>&1
        rc2=$?
        check "campaign --force killed at ${inj%:*} no. ${inj#*:} (exit $rc): the old campaign whole, --resume ends it the same (exit $rc2)" \
            "[ $rc -eq 137 ] && [ $rc2 -eq 0 ] && cmp -s C/campaign.csv $T/c2.csv && [ \$(grep -c '\"study\"' C/journal.jsonl) -eq $njr ] && clean C"
    done
fi

# ---- (4) sabot discard and sabot uncertainty: the same rules ----
cat >"$T/uq.yaml" <<EOF
name: small
design: $SRC/designs/lift-hole.yaml
discard: {output_interval_mm: 2}
shared: {run.until_downrange_m: 0.5}
inputs:
  - {key: initial.q_degps, petals: each, distribution: normal, mean: 0, sd: 300}
sampling: {method: lhs, samples: 8, seed: 5}
EOF
dis() { "$SABOT" discard "$SRC/designs/lift-hole.yaml" "$@" >"$T/out" 2>"$T/err"; }
uq() { "$SABOT" uncertainty "$T/uq.yaml" --jobs 1 --no-sensitivity --quiet "$@" >"$T/out" 2>"$T/err"; }
mkdir R && echo "notes" >R/notes.txt && ino=$(stat -c %i R/notes.txt)
dis --out R
check "discard into a folder with notes: refused without --force, named, nothing written" \
    "[ $? -eq 2 ] && one_line \"'notes.txt'\" && [ \"\$(ls -A R | grep -v '^.sabot-lock$')\" = notes.txt ] && [ ! -s $T/out ]"
dis --out R --force
check "discard --force: its set beside the notes (the same file), listed in the manifest" \
    "[ $? -eq 0 ] && [ -s R/petal3.csv ] && [ -s R/discard.png ] && [ \$(stat -c %i R/notes.txt) = $ino ] && grep -qx petal1.csv R/.sabot-outputs && grep -qx discard.svg R/.sabot-outputs && ! grep -q notes R/.sabot-outputs"
dis --out R
check "discard again without --force: refused (an earlier run's results)" \
    "[ $? -eq 2 ] && one_line 'holds the results of an earlier run (allowed: --force'"
uq --out R --force
check "uncertainty --force over the discard: the whole set replaced (no petal1.csv), notes kept" \
    "[ $? -eq 0 ] && [ -s R/samples.csv ] && [ -s R/impulse_polar.svg ] && [ ! -e R/petal1.csv ] && [ ! -e R/discard.png ] && [ \$(stat -c %i R/notes.txt) = $ino ] && clean R"
uq --out R
check "uncertainty again without --force: refused" "[ $? -eq 2 ] && one_line 'holds the results of an earlier run'"
mkdir -p Rf && echo mine >Rf/summary.json
uq --out Rf --force
check "uncertainty --force never replaces a user's summary.json" \
    "[ $? -eq 2 ] && one_line \"Rf/summary.json: not sabot's\" && [ \"\$(cat Rf/summary.json)\" = mine ]"
"$SABOT" discard "$SRC/designs/lift-hole.yaml" --out Rs >/dev/full 2>"$T/err"
check "discard with standard output on /dev/full: exit 1, said" \
    "[ $? -eq 1 ] && one_line 'cannot write to standard output'"
"$SABOT" uncertainty "$T/uq.yaml" --jobs 1 --no-sensitivity >/dev/full 2>"$T/err"
check "uncertainty with standard output on /dev/full: exit 1, said" \
    "[ $? -eq 1 ] && grep -q 'cannot write to standard output' $T/err"
# a failed write: the file and the reason, exit 1, the old set whole (ulimit -f: EFBIG, as a
# full disk gives ENOSPC; SIGXFSZ ignored so that the write fails instead)
sumR=$(cat R/* | md5sum)
(trap '' XFSZ; ulimit -f 8; "$SABOT" uncertainty "$T/uq.yaml" --jobs 1 --no-sensitivity --quiet --out R --force >/dev/null 2>"$T/err")
check "uncertainty --force under a file-size limit of 8 KiB: exit 1 naming the file, the old set whole" \
    "[ $? -eq 1 ] && kept_old 'R/samples.csv: .*File too large' && [ \"\$(cat R/* | md5sum)\" = '$sumR' ] && clean R"
(trap '' XFSZ; ulimit -f 64; "$SABOT" discard "$SRC/designs/lift-hole.yaml" --out R --force >/dev/null 2>"$T/err")
check "discard --force under a limit of 64 KiB: exit 1 naming the file, the old set whole" \
    "[ $? -eq 1 ] && kept_old 'R/petal1.csv: cannot write: File too large' && [ \"\$(cat R/* | md5sum)\" = '$sumR' ] && clean R"
if command -v strace >/dev/null && strace -f -o /dev/null true 2>/dev/null; then
    (strace -f -o /dev/null -e inject=renameat2:signal=SIGKILL:when=1 "$SABOT" discard "$SRC/designs/lift-hole.yaml" --out R --force >/dev/null 2>&1
        echo $? >"$T/rc") 2>/dev/null
    check "discard --force killed at its swap (exit $(cat "$T/rc")): the old set whole, cleaned by the next command" \
        "[ $(cat "$T/rc") -eq 137 ] && [ \"\$(cat R/* | md5sum)\" = '$sumR' ] && { dis --out R; [ \$? -eq 2 ]; } && clean R"
fi

finish
