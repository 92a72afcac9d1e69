#!/usr/bin/env bash
# cli_edges.sh: the rough edges of issue #26 through the program: `sabot discard --json` prints
# its summary.json (jq reads it: the impulse it prints is the one --out writes); `sabot run` and
# `sabot discard` name their rotation mode on a line of its own and call a mode-cg contact time
# interference, with a pointer to mode contact. `sabot uncertainty` stopped by SIGINT counts
# only the rows done, its header says how many samples the statistics use ("not started" when
# none), and --resume completes it to the tables of an uninterrupted run (refused for another
# study); on a terminal (a pseudo-terminal, python3's pty) the uncertainty studies of a campaign
# print progress lines whose elapsed time is the study's own (the second study began after the
# first: its elapsed is below the time since the campaign started) and whose time left is that
# elapsed at the study's rate; the lines after the outputs name the final folders, never the
# staging folder, and "none" for a study without a baseline. A design's flight condition by
# flight.velocity_mps runs at V / a_inf; with flight.mach too, or out of the Mach range, one
# located line and exit 2; mach: 1650 asks "did you mean flight.velocity_mps?".
# usage: bash tests/cli_edges.sh /path/to/sabot /path/to/source
set -u
SABOT=${1:?usage: cli_edges.sh SABOT SOURCE_DIR}
SRC=${2:?usage: cli_edges.sh SABOT SOURCE_DIR}
T=$(mktemp -d /tmp/sabot-cli-edges.XXXXXX)
trap 'rm -rf "$T"' EXIT
. "$SRC/tests/testlib.sh"
D=$SRC/designs

# ---- sabot discard --json ----
printf 'discard: {output_interval_mm: 1}\nshared: {run.until_downrange_m: 0.6}\npetal:\n  - {initial.q_degps: 200}\n' >"$T/p.yaml"
"$SABOT" discard "$D/conventional.yaml" --perturb "$T/p.yaml" --json --out "$T/d" --no-plot >"$T/j" 2>"$T/e"
rc=$?
check "discard --json: exit 0, one line of JSON (jq reads it), no table" \
    "[ $rc -eq 0 ] && [ \$(wc -l <$T/j) -eq 1 ] && jq -e . $T/j >/dev/null && ! grep -q 'dart lateral impulse' $T/j"
check "discard --json: the summary.json --out writes (petals 3, mode contact, the same impulse)" \
    "[ \$(jq .petals $T/j) -eq 3 ] && [ \$(jq -r .mode $T/j) = contact ] && jq -e --slurpfile f $T/d/summary.json '(.outputs.dart_impulse_Ns - \$f[0].outputs.dart_impulse_Ns) | fabs <= 1e-12 * \$f[0].outputs.dart_impulse_Ns' $T/j >/dev/null && jq -e '.outputs.dart_impulse_Ns > 1e-4' $T/j >/dev/null"

# ---- the rotation mode, and a mode-cg contact time called interference ----
"$SABOT" run "$D/conventional.yaml" >"$T/run-cg" 2>&1
"$SABOT" run "$D/conventional.yaml" --mode contact >"$T/run-contact" 2>&1
check "run: the rotation mode on line 2; mode cg: interference time 1.306158 ms, not held out, pointer to --mode contact" \
    "sed -n 2p $T/run-cg | grep -q '^rotation mode  *cg: .*not held out of the dart' && grep -q '^interference time  *1.306158 ms  (heel inside the dart, not held out: --mode contact gives the contact time)' $T/run-cg && grep -q '^interference distance  *1.3334 m' $T/run-cg && ! grep -q '^contact time' $T/run-cg"
check "run --mode contact: contact time 0.343174 ms, no interference" \
    "sed -n 2p $T/run-contact | grep -q '^rotation mode  *contact: ' && grep -q '^contact time  *0.343174 ms  (heel)\$' $T/run-contact && ! grep -q interference $T/run-contact"
printf 'discard: {mode: cg, output_interval_mm: 1}\nshared: {run.until_downrange_m: 0.6}\n' >"$T/cg.yaml"
"$SABOT" discard "$D/conventional.yaml" --perturb "$T/cg.yaml" >"$T/dcg" 2>&1
"$SABOT" discard "$D/conventional.yaml" --perturb "$T/p.yaml" >"$T/dct" 2>&1
check "discard: the rotation mode on line 2; mode cg: each petal's interference, no contact force on the dart" \
    "sed -n 2p $T/dcg | grep -q '^rotation mode  *cg: .*mode contact gives the contact' && [ \$(grep -c '^petal [123] .*interference [0-9.]* ms' $T/dcg) -eq 3 ] && grep -q 'mode cg: no contact force reaches the dart' $T/dcg"
check "discard in mode contact: contact, no interference" \
    "sed -n 2p $T/dct | grep -q '^rotation mode  *contact: ' && [ \$(grep -c '^petal [123] .*) *contact [0-9.]* ms' $T/dct) -eq 3 ] && ! grep -q interference $T/dct"

# ---- flight.velocity_mps in place of flight.mach ----
n_mach=$(grep -n '^  mach: 3 ' "$D/conventional.yaml" | cut -d: -f1)
flight() { sed "s/^  mach: 3 .*/$1/" "$D/conventional.yaml" >"$T/$2.yaml"; }
flight '  velocity_mps: 1000' v
"$SABOT" run "$T/v.yaml" >"$T/v.txt" 2>&1
check "velocity_mps: 1000 runs at Mach 2.939 (V / sqrt(1.4 x 287.05 x 288.15 K) = 1000 / 340.29)" \
    "[ $? -eq 0 ] && grep -q '^Mach / velocity  *2.939 / 1000.00 m/s' $T/v.txt"
flight '  mach: 3\n  velocity_mps: 1000' both
"$SABOT" run "$T/both.yaml" >"$T/out" 2>"$T/e"
check "velocity_mps with mach: exit 2, one located line naming both, nothing on stdout" \
    "[ $? -eq 2 ] && [ \$(wc -l <$T/e) -eq 1 ] && [ ! -s $T/out ] && grep -q '^$T/both.yaml:$((n_mach + 1)):17: error: flight.velocity_mps: given with flight.mach (line $n_mach)' $T/e"
flight '  velocity_mps: 300' slowv
"$SABOT" run "$T/slowv.yaml" >"$T/out" 2>"$T/e"
check "velocity_mps: 300 (Mach 0.88): exit 2, one located line with the allowed velocities" \
    "[ $? -eq 2 ] && [ \$(wc -l <$T/e) -eq 1 ] && grep -q '^$T/slowv.yaml:$n_mach:17: error: flight.velocity_mps: 300 m/s is Mach 0.8816 .*(allowed: above 340.3 and at most 10208.8 m/s here' $T/e"
flight '  mach: 1650' m1650
"$SABOT" run "$T/m1650.yaml" >"$T/out" 2>"$T/e"
check "mach: 1650: exit 2, one located line asking 'did you mean flight.velocity_mps: 1650'" \
    "[ $? -eq 2 ] && [ \$(wc -l <$T/e) -eq 1 ] && grep -q '^$T/m1650.yaml:$n_mach:9: error: flight.mach: 1650 is out of range (allowed: (1, 30\]); did you mean flight.velocity_mps: 1650 (Mach 4.85 at T_inf = 288.15 K)?' $T/e"


# ---- a pseudo-terminal: each line of the output with the time it arrived ----
cat >"$T/onterm.py" <<'EOF2'
import glob, os, pty, select, signal, sys, time
# onterm.py WHEN CMD...: CMD on a pseudo-terminal, SIGINT when WHEN comes (SECONDS after the
# start, 0: never; @GLOB: as soon as a path matches GLOB; %TEXT: as soon as CMD has printed
# TEXT); prints each line (a carriage return ends one too) as "ARRIVAL_S<TAB>LINE" and exits
# with CMD's status.
when, cmd = sys.argv[1], sys.argv[2:]
t = 0.0 if when[:1] in '@%' else float(when)
seen = b''
pid, fd = pty.fork()
if pid == 0:
    os.execvp(cmd[0], cmd)
start, sent, buf = time.monotonic(), False, b''
def flush(final):
    global buf
    parts = buf.replace(b'\r', b'\n').split(b'\n')
    buf = b'' if final else parts.pop()
    for p in parts:
        if p.strip():
            print('%.3f\t%s' % (time.monotonic() - start, p.decode(errors='replace')))
while True:
    if when[:1] == '@':
        due = glob.glob(when[1:])
    elif when[:1] == '%':
        due = when[1:].encode() in seen
    else:
        due = t > 0 and time.monotonic() - start > t
    if due and not sent:
        os.kill(pid, signal.SIGINT)
        sent = True
    r, _, _ = select.select([fd], [], [], 0.005)
    if r:
        try:
            d = os.read(fd, 65536)
        except OSError:
            break
        if not d:
            break
        buf += d
        seen = (seen + d)[-4096:]
        flush(False)
flush(True)
_, status = os.waitpid(pid, 0)
sys.exit(os.waitstatus_to_exitcode(status))
EOF2

# ---- sabot uncertainty: an interrupted study, its header, its resume ----
cat >"$T/uq.yaml" <<EOF2
name: edges
design: $D/lift-hole.yaml
discard: {output_interval_mm: 1}
shared: {run.until_downrange_m: 0.8}
inputs:
  - {key: initial.q_degps, petals: each, distribution: normal, mean: 0, sd: 300}
sampling: {method: lhs, samples: 96, seed: 5}
sensitivity: {enabled: false}
EOF2
"$SABOT" uncertainty "$T/uq.yaml" --jobs 2 --out "$T/uref" --no-plot >"$T/uref.txt" 2>&1
# the signal once 16 rows are done (the terminal's progress line says so); stdout and stderr
# share the terminal
python3 "$T/onterm.py" "%16 / 96 discards" "$SABOT" uncertainty "$T/uq.yaml" --jobs 2 \
    --out "$T/us" --no-plot >"$T/us.pty"
rc=$?
cut -f2- "$T/us.pty" >"$T/us.txt"
cp "$T/us.txt" "$T/us.err"
n_done=$(jq '.discards - .not_evaluated' "$T/us/summary.json" 2>/dev/null)
n_ok=$(awk -F, 'NR > 1 && $3 == "ok"' "$T/us/samples.csv" 2>/dev/null | wc -l)
check "SIGINT: exit 130, $n_done of 96 discards done, each an ok row of samples.csv" \
    "[ $rc -eq 130 ] && [ $n_done -gt 0 ] && [ $n_done -lt 96 ] && [ $n_ok -eq $n_done ]"
check "SIGINT: the header counts the rows done only and says the statistics use them" \
    "grep -q '^96 samples (lhs), $n_done of 96 discards done ($((96 - n_done)) not evaluated: interrupted), 0 failed' $T/us.txt && grep -q '^statistics over $n_done of the 96 samples' $T/us.txt && grep -q 'over $n_done samples\$' $T/us.txt"
check "SIGINT: the message names --out's folder and --resume, not the staging folder" \
    "grep -q '^sabot uncertainty: interrupted: $((96 - n_done)) of 96 discards not evaluated, marked so in $T/us/samples.csv; the same command with --resume runs them\$' $T/us.err && ! grep -q sabot-new $T/us.err $T/us.txt"
"$SABOT" uncertainty "$T/uq.yaml" --jobs 1 --out "$T/us" --no-plot --resume >"$T/ur.txt" 2>"$T/ur.err"
rc=$?
check "--resume: exit 0, takes the $n_done rows done, the tables of an uninterrupted run byte for byte" \
    "[ $rc -eq 0 ] && grep -q '^sabot uncertainty: resuming: $n_done of 96 discards taken from $T/us\$' $T/ur.err && (for f in samples.csv statistics.csv convergence.csv; do cmp -s $T/uref/\$f $T/us/\$f || exit 1; done) && [ \$(jq .not_evaluated $T/us/summary.json) -eq 0 ]"
check "--resume: the summary's statistics are the uninterrupted run's" \
    "diff <(sed -n '/^output/,\$p' $T/uref.txt) <(sed -n '/^output/,\$p' $T/ur.txt) >/dev/null"
cp -r "$T/us" "$T/us2"
"$SABOT" uncertainty "$T/uq.yaml" --seed 6 --out "$T/us2" --no-plot --resume >/dev/null 2>"$T/e"
check "--resume with another seed: exit 2, one line naming summary.json's fingerprint, the folder kept" \
    "[ $? -eq 2 ] && [ \$(wc -l <$T/e) -eq 1 ] && grep -q '^sabot uncertainty: $T/us2/summary.json: fingerprint [0-9a-f]*, this study.s [0-9a-f]*: not the folder of an interrupted run of this study' $T/e && cmp -s $T/us/samples.csv $T/us2/samples.csv"
"$SABOT" uncertainty "$T/uq.yaml" --resume >/dev/null 2>"$T/e"
check "--resume without --out: exit 2, one line" "[ $? -eq 2 ] && [ \$(wc -l <$T/e) -eq 1 ] && grep -q -- '--resume needs --out DIR' $T/e"
"$SABOT" uncertainty "$T/uq.yaml" --resume --force --out "$T/us" >/dev/null 2>"$T/e"
check "--resume with --force: exit 2, one line" "[ $? -eq 2 ] && [ \$(wc -l <$T/e) -eq 1 ] && grep -q -- '--resume and --force exclude each other' $T/e"
# a stop before any discard finished (each takes about 0.15 s here; the signal as soon as the
# study has taken its folder): "not started", no statistics, no figure
sed -e 's/until_downrange_m: 0.8/until_downrange_m: 2.0/' -e 's/output_interval_mm: 1/output_interval_mm: 0.5/' \
    "$T/uq.yaml" >"$T/slow.yaml"
python3 "$T/onterm.py" "@$T/.u0.sabot-new.*" "$SABOT" uncertainty "$T/slow.yaml" --jobs 1 --out "$T/u0" >"$T/u0.txt"
rc=$?
check "SIGINT before the first discard: exit 130, 'statistics not started', no nan, no figure" \
    "[ $rc -eq 130 ] && grep -q 'statistics not started: no discard of the sample was done before the interruption' $T/u0.txt && ! grep -qi nan $T/u0.txt && [ \$(jq .not_evaluated $T/u0/summary.json) -eq 96 ] && [ ! -e $T/u0/impulse_histogram.svg ]"

# ---- progress on a terminal: sabot uncertainty, then a campaign's uncertainty studies ----
python3 "$T/onterm.py" 0 "$SABOT" uncertainty "$T/uq.yaml" --jobs 1 --out "$T/up" --no-plot >"$T/up.txt"
check "uncertainty on a terminal: progress lines 'N / 96 discards, E s, ~L s left', E within the time since the start" \
    "[ \$(grep -c 'sabot uncertainty: [0-9]* / 96 discards, [0-9.]* s, ~[0-9]* s left' $T/up.txt) -ge 4 ] && awk -F'\t' '/sabot uncertainty: .* discards, / { split(\$2, a, \", \"); e = a[2] + 0; if (e > \$1 + 0.05) bad = 1; n++ } END { exit bad || !n }' $T/up.txt"
sed -e 's/samples: 96/samples: 40/' -e 's/until_downrange_m: 0.8/until_downrange_m: 1.2/' \
    -e 's/output_interval_mm: 1/output_interval_mm: 0.5/' "$T/uq.yaml" >"$T/uq40.yaml"
printf 'name: edges\nstudies:\n  - {name: first, kind: uncertainty, uncertainty: uq40.yaml}\n  - {name: second, kind: uncertainty, uncertainty: uq40.yaml, design: %s}\n' \
    "$D/conventional.yaml" >"$T/camp.yaml"
python3 "$T/onterm.py" 0 "$SABOT" campaign "$T/camp.yaml" --jobs 1 --out "$T/cp" --no-plot >"$T/cp.txt"
rc=$?
# each progress line: its arrival, then "NAME: n/40 discards, E s since the study began, ~L s left"
awk -F'\t' '/discards, .* since the study began/ { split($2, a, /[ :\/,~]+/); print $1, a[2], a[3], a[4], a[6], a[12] }' "$T/cp.txt" >"$T/lines"
t_first_end=$(awk '$2 == "first" { t = $1 } END { print t }' "$T/lines")
check "campaign on a terminal: both uncertainty studies print progress (n/40 discards) with the time left" \
    "[ $rc -eq 0 ] && [ \$(awk '\$2 == \"first\"' $T/lines | wc -l) -ge 3 ] && [ \$(awk '\$2 == \"second\"' $T/lines | wc -l) -ge 3 ] && awk '\$4 != 40 { bad = 1 } END { exit bad }' $T/lines"
check "campaign: the second study's elapsed is its own (below the time since the campaign began less the first study's $t_first_end s)" \
    "awk -v t1=$t_first_end '\$2 == \"second\" { if (\$5 > \$1 - t1 + 0.2 || \$5 <= 0) bad = 1; n++ } END { exit bad || !n }' $T/lines"
check "campaign: the time left is the study's elapsed at its own rate, E (40 - n) / n (to 1 s)" \
    "awk '{ want = \$5 * (40 - \$3) / \$3; d = \$6 - want; if (d < 0) d = -d; if (d > 1) bad = 1; n++ } END { exit bad || n < 6 }' $T/lines"
check "campaign: the lines after the outputs name the final folders and 'baseline none', never the staging folder or nan" \
    "grep -q 'first: ok, objective [0-9.e-]* (baseline none), $T/cp/first\$' $T/cp.txt && grep -q 'second: ok, objective [0-9.e-]* (baseline none), $T/cp/second\$' $T/cp.txt && ! grep -q 'sabot-new' $T/cp.txt && ! grep -qi nan $T/cp.txt && grep -q 'first: lateral impulse mean .* (over 40 of 40 samples)' $T/cp.txt"

finish
