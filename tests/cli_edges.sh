#!/usr/bin/env bash
# cli_edges.sh: the rough edges of issue #26 through the program: `sabot discard --json` prints
# its summary.json (jq reads it: the impulse it prints is the one --out writes); `sabot run` and
# `sabot discard` name their rotation mode on a line of its own and call a mode-cg contact time
# interference, with a pointer to mode contact.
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

finish
