#!/usr/bin/env bash
# cli_resource.sh: the inputs that once ran without bound (time or memory) end within a bound.
# Each case runs the program under `timeout` and, outside the sanitizers (whose shadow memory
# needs terabytes of address space), under `ulimit -v` (400 MB of address space; a run needs
# about 150 MB), and must end with its stated exit status and message, not a crash, a hang or
# a memory failure: deep and wide YAML, a run asking for a billion output samples or steps, a
# trajectory of minutes under a wall-time budget, a stiff trajectory, endless and huge
# input files.
# usage: bash tests/cli_resource.sh /path/to/sabot /path/to/source
set -u
SABOT=${1:?usage: cli_resource.sh SABOT SOURCE_DIR}
SRC=${2:?usage: cli_resource.sh SABOT SOURCE_DIR}
T=$(mktemp -d /tmp/sabot-cli-res.XXXXXX)
trap 'rm -rf "$T"' EXIT
# shellcheck source=tests/testlib.sh
. "$SRC/tests/testlib.sh"
VMEM=400000 # KB of address space
[ "${SABOT_SANITIZED:-0}" = 1 ] && VMEM=unlimited

# bounded SECONDS RC PHRASE WHAT -- ARGS...: sabot ARGS under the limits ends with exit RC and
# the literal PHRASE on stderr ("": any)
bounded() {
    local secs=$1 want=$2 phrase=$3 what=$4
    shift 5
    local t0 t1 rc
    t0=$(date +%s.%N)
    (ulimit -v $VMEM && exec timeout -s KILL "$secs" "$SABOT" "$@") >/dev/null 2>"$T/err"
    rc=$?
    t1=$(date +%s.%N)
    local e
    e=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }')
    if [ $rc -eq "$want" ] && { [ -z "$phrase" ] || grep -qF -- "$phrase" "$T/err"; }; then
        ok "$what: exit $rc in $e s"
    else
        bad "$what: exit $rc in $e s (want $want and '$phrase'): $(head -c 300 "$T/err")"
    fi
}
D="$SRC/designs/conventional.yaml"
nest() { head -c "$1" /dev/zero | tr '\0' "$2"; }

# ---- YAML: nesting and width are refused before libyaml builds the document ----
{ printf 'name: deep\ngeometry: '; nest 80000 '['; nest 80000 ']'; echo; } >"$T/deep.yaml"
bounded 10 2 "nested more than 64 deep" "80,000 nested lists in a design (was 18 s)" -- run "$T/deep.yaml"
{ printf 'name: deep\nbase_design: %s\nfixed: ' "$D"; nest 100000 '{'; echo; } >"$T/deep-obj.yaml"
bounded 10 2 "nested more than 64 deep" "100,000 open mappings in an objective" -- optimize "$T/deep-obj.yaml" --out "$T/o1"
{ printf 'name: c\nstudies: '; nest 100000 '['; echo; } >"$T/deep-camp.yaml"
bounded 10 2 "nested more than 64 deep" "100,000 open lists in a campaign" -- campaign "$T/deep-camp.yaml" --out "$T/c1"
{ printf 'name: wide\ngeometry: [1'; head -c 8000000 /dev/zero | sed 's/\x0\x0/,1/g'; echo ']'; } >"$T/wide.yaml"
bounded 10 2 "more than 100000 values" "a list of 4 million numbers (8 MB; was 650 MB and 4.5 s)" -- coeffs "$T/wide.yaml"
{ echo 'name: keys'; for i in $(seq 1 120000); do echo "k$i: 1"; done; } >"$T/keys.yaml"
bounded 10 2 "more than 100000 values" "a mapping of 120,000 keys" -- run "$T/keys.yaml"
{ printf 'name: "'; head -c 15000000 /dev/zero | tr '\0' 'x'; printf '"\n'; } >"$T/longname.yaml"
bounded 10 2 "name: too long" "a 15 MB design name" -- run "$T/longname.yaml"
{ for i in $(seq 1 300000); do echo "# a comment line of fifty characters, more or less"; done; cat "$D"; } >"$T/comments.yaml"
bounded 20 0 "" "a 15 MB design of comments is read (under the 16 MiB cap)" -- coeffs "$T/comments.yaml"

# ---- inputs that are endless or huge ----
bounded 10 2 "not a regular file" "/dev/zero as a design" -- run /dev/zero
mkfifo "$T/fifo.yaml"
bounded 10 2 "not a regular file" "a FIFO without a writer as a campaign" -- campaign "$T/fifo.yaml" --out "$T/c2"
mkdir -p "$T/j" && truncate -s 70M "$T/j/journal.jsonl"
printf 'name: j\nstudies:\n  - {name: a, kind: optimize, objective: %s/objectives/min-contact.yaml}\n' "$SRC" >"$T/j.yaml"
bounded 10 2 "file too large" "a 70 MB journal to resume from" -- campaign "$T/j.yaml" --out "$T/j" --resume

# ---- runs: samples and steps have ceilings, time has a budget ----
sed 's/^run:/run:\n  output_interval_m: 0.000001/; s/until_downrange_m: 6 /until_downrange_m: 1000 /' "$D" >"$T/samples.yaml"
bounded 10 2 "output samples" "a billion output samples asked for" -- run "$T/samples.yaml"
sed 's/^run:/run:\n  max_steps: 1000000000/' "$D" >"$T/steps.yaml"
bounded 10 2 "out of range (allowed: [100, 100000000])" "a billion steps asked for" -- run "$T/steps.yaml"
sed 's/^  integrator: cvode .*/  integrator: rk4\n  rk4_step_s: 1.0e-10\n  max_steps: 10000000\n  max_wall_s: 1/' "$D" >"$T/rk4.yaml"
bounded 20 1 "wall-time budget (run.max_wall_s = 1 s) spent" "an RK4 trajectory of minutes under a 1 s budget" -- run "$T/rk4.yaml"
# a stiff trajectory: rtol 1e-14 and a 1e15 N/m penalty contact in mode contact take about
# 10 million steps (30 s of CPU) to the step limit of 1e7; the budget ends it
sed 's/^run:/run:\n  max_steps: 10000000\n  max_wall_s: 2\n  rtol: 1.0e-14\n  atol_m: 1.0e-30/; s/^  mode: cg .*/  mode: contact/' "$D" >"$T/stiff.yaml"
printf 'contact:\n  stiffness_N_m: 1.0e15\n' >>"$T/stiff.yaml"
bounded 30 1 "wall-time budget (run.max_wall_s = 2 s) spent" "a stiff CVODE trajectory under a 2 s budget" -- run "$T/stiff.yaml"

finish
