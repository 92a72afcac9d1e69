#!/usr/bin/env bash
# cli_badinput.sh: the catalogue of bad inputs. Each bad design, objective or campaign file (or
# bad command-line value) is run through the real program (run, coeffs, optimize, campaign,
# compare) and must exit 2 with exactly one line on stderr, "FILE:LINE:COL: error: FIELD: ..."
# (or "FILE: error: ..." without a position, "sabot CMD: ..." for a command-line value) naming
# the expected field and a stated key phrase, nothing on stdout, and no output written. Also: an
# existing output folder is not overwritten without --force, and no *.tmp.* file is left behind.
# usage: bash tests/cli_badinput.sh /path/to/sabot /path/to/source
set -u
SABOT=${1:?usage: cli_badinput.sh SABOT SOURCE_DIR}
SRC=${2:?usage: cli_badinput.sh SABOT SOURCE_DIR}
T=$(mktemp -d /tmp/sabot-cli-bad.XXXXXX)
trap 'rm -rf "$T"' EXIT
ncase=0
# shellcheck source=tests/testlib.sh
. "$SRC/tests/testlib.sh"

# regex-quote a literal string for grep -E
req() { printf '%s' "$1" | sed 's/[][\.*^$+?(){}|/]/\\&/g'; }

# expect LOC FIELD PHRASE -- CMD ARGS...
#   LOC: "FILE:L" (a located line FILE:L:COL), "FILE:*" (located, any line),
#        "FILE:" (FILE: error: ..., no position), "cli:CMD" (sabot CMD: ..., a command-line value)
#   FIELD: the field the message is about ("" for none); PHRASE: a key phrase of the message.
# The command gets --out $T/out.N appended when it takes one (run, optimize, campaign), unless
# NOOUT=1 is set.
expect() {
    local loc=$1 field=$2 phrase=$3
    shift 4
    ncase=$((ncase + 1))
    local out="$T/out.$ncase" cmd=$1
    local args=("$@")
    # NOOUT=1: the case is about the arguments as given (an option without its value)
    case $cmd in run | optimize | campaign | pareto) [ -z "${NOOUT:-}" ] && args+=(--out "$out") ;; esac
    timeout 60 "$SABOT" "${args[@]}" >"$T/stdout" 2>"$T/stderr" # a hang fails, not blocks
    local rc=$?
    local nl re file line
    nl=$(wc -l <"$T/stderr")
    case $loc in
    cli:*) re="^sabot ${loc#cli:}: .*" ;;
    *:\*) re="^$(req "${loc%:\*}"):[0-9]+:[0-9]+: error: " ;;
    *:) re="^$(req "${loc%:}"): error: " ;;
    *)
        file=${loc%:*}
        line=${loc##*:}
        [ -z "$line" ] && line='[0-9]+'
        re="^$(req "$file"):$line:[0-9]+: error: "
        ;;
    esac
    [ -n "$field" ] && re="$re.*$(req "$field"): "
    re="$re.*$(req "$phrase")"
    local what="case $ncase: $cmd ${args[1]##*/} -> $field '$phrase'"
    local why=""
    [ $rc -eq 2 ] || why="$why exit $rc;"
    [ "$nl" -eq 1 ] || why="$why $nl stderr lines;"
    grep -Eq -- "$re" "$T/stderr" || why="$why message does not match /$re/;"
    [ -s "$T/stdout" ] && why="$why stdout not empty;"
    [ -e "$out" ] && why="$why $out created;"
    if [ -z "$why" ]; then ok "$what"; else
        bad "$what:$why"
        sed 's/^/    stderr: /' "$T/stderr" | head -3
    fi
}

# ---- design files: variants of designs/lift-hole.yaml ----
BASE="$SRC/designs/lift-hole.yaml"
D="$T/d"
mkdir -p "$D"
# dvar NAME SED-EXPR: the shipped design with one edit
dvar() { sed "$2" "$BASE" >"$D/$1.yaml"; }
# line of the first match of a pattern in a file
ln() { grep -n -m1 -- "$2" "$1" | cut -d: -f1; }

dvar unclosed 's/^  mach: 3 .*/  mach: [3, 4/'
expect "$D/unclosed.yaml:*" "yaml" "did not find expected" -- run "$D/unclosed.yaml"
dvar tab 's/^  mach: 3/\tmach: 3/'
expect "$D/tab.yaml:*" "yaml" "tabs cannot indent" -- run "$D/tab.yaml"
dvar wrongtype 's/^  mach: 3 .*/  mach: fast/'
expect "$D/wrongtype.yaml:$(ln "$D/wrongtype.yaml" 'mach: fast')" "flight.mach" "number" -- run "$D/wrongtype.yaml"
dvar mapfornum 's/^  mach: 3 .*/  mach: {a: 1}/'
expect "$D/mapfornum.yaml:$(ln "$D/mapfornum.yaml" 'mach: {')" "flight.mach" "" -- coeffs "$D/mapfornum.yaml"
dvar missing '/^  mach: 3/d'
expect "$D/missing.yaml:*" "flight.mach" "missing required" -- run "$D/missing.yaml"
dvar unknown 's/^  mach: 3/  mahc: 3/'
expect "$D/unknown.yaml:$(ln "$D/unknown.yaml" 'mahc')" "flight.mahc" "did you mean 'mach'" -- run "$D/unknown.yaml"
dvar dup 's/^  mach: 3 .*/  mach: 3\n  mach: 4/'
expect "$D/dup.yaml:$(ln "$D/dup.yaml" 'mach: 4')" "flight.mach" "duplicate" -- run "$D/dup.yaml"
dvar unit 's/^  petal_length_mm: 45 .*/  petal_length_mm: 45mm/'
expect "$D/unit.yaml:$(ln "$D/unit.yaml" '45mm')" "geometry.petal_length_mm" "number" -- run "$D/unit.yaml"
dvar nan 's/^  mach: 3 .*/  mach: .nan/'
expect "$D/nan.yaml:$(ln "$D/nan.yaml" 'mach: .nan')" "flight.mach" "finite" -- run "$D/nan.yaml"
dvar nanword 's/^  mach: 3 .*/  mach: nan/'
expect "$D/nanword.yaml:$(ln "$D/nanword.yaml" 'mach: nan')" "flight.mach" "" -- compare "$D/nanword.yaml"
dvar inf 's/^  p_inf_Pa: 101325 .*/  p_inf_Pa: .inf/'
expect "$D/inf.yaml:$(ln "$D/inf.yaml" 'p_inf_Pa: .inf')" "flight.p_inf_Pa" "finite" -- run "$D/inf.yaml"
dvar mach1 's/^  mach: 3 .*/  mach: 1.0/'
expect "$D/mach1.yaml:$(ln "$D/mach1.yaml" 'mach: 1.0')" "flight.mach" "" -- run "$D/mach1.yaml"
dvar mach05 's/^  mach: 3 .*/  mach: 0.5/'
expect "$D/mach05.yaml:$(ln "$D/mach05.yaml" 'mach: 0.5')" "flight.mach" "" -- coeffs "$D/mach05.yaml"
dvar neglen 's/^  petal_length_mm: 45 .*/  petal_length_mm: -45/'
expect "$D/neglen.yaml:$(ln "$D/neglen.yaml" 'petal_length_mm: -45')" "geometry.petal_length_mm" "" -- run "$D/neglen.yaml"
dvar zerorp 's/^  projectile_radius_mm: 4.0 .*/  projectile_radius_mm: 0/'
expect "$D/zerorp.yaml:$(ln "$D/zerorp.yaml" 'projectile_radius_mm: 0')" "geometry.projectile_radius_mm" "" -- run "$D/zerorp.yaml"
dvar zerorho 's/^  density_kg_m3: 2800 .*/  density_kg_m3: 0/'
expect "$D/zerorho.yaml:$(ln "$D/zerorho.yaml" 'density_kg_m3: 0')" "geometry.density_kg_m3" "" -- run "$D/zerorho.yaml"
dvar negmass 's/^model:/mass:\n  petal_mass_kg: -0.01\nmodel:/'
expect "$D/negmass.yaml:$(ln "$D/negmass.yaml" 'petal_mass_kg: -0.01')" "mass.petal_mass_kg" "" -- run "$D/negmass.yaml"
dvar deepcav 's/^    amplitude_mm: 3 .*/    amplitude_mm: 9/'
expect "$D/deepcav.yaml:$(ln "$D/deepcav.yaml" 'amplitude_mm: 9')" "geometry.cavity.amplitude_mm" "" -- run "$D/deepcav.yaml"
# the launch section (docs/model.md s14): each bad value located at its key
dvar negpb 's/^  base_pressure_MPa: 350 .*/  base_pressure_MPa: -350/'
expect "$D/negpb.yaml:$(ln "$D/negpb.yaml" 'base_pressure_MPa: -350')" "launch.base_pressure_MPa" "out of range" -- run "$D/negpb.yaml"
dvar nodart '/^  dart_mass_kg: auto/d'
expect "$D/nodart.yaml:*" "launch.dart_mass_kg" "missing required" -- run "$D/nodart.yaml"
dvar lowsf 's/^  safety_factor: 1.0 .*/  safety_factor: 0.8/'
expect "$D/lowsf.yaml:$(ln "$D/lowsf.yaml" 'safety_factor: 0.8')" "launch.safety_factor" "out of range (allowed: [1, 100])" -- run "$D/lowsf.yaml"
dvar grooveoff 's/^  groove_end_mm: auto .*/  groove_end_mm: 50/'
expect "$D/grooveoff.yaml:$(ln "$D/grooveoff.yaml" 'groove_end_mm: 50')" "launch.groove_end_mm" "off the inner face" -- run "$D/grooveoff.yaml"
dvar groovefront 's/^  groove_start_mm: auto .*/  groove_start_mm: 10/'
expect "$D/groovefront.yaml:$(ln "$D/groovefront.yaml" 'groove_start_mm: 10')" "launch.groove_start_mm" "off the inner face" -- coeffs "$D/groovefront.yaml"
dvar groovecav 's/^  groove_start_mm: auto .*/  groove_start_mm: 23/; s/^  groove_end_mm: auto .*/  groove_end_mm: 29/'
expect "$D/groovecav.yaml:$(ln "$D/groovecav.yaml" 'groove_end_mm: 29')" "launch.groove_end_mm" "under the cavity" -- run "$D/groovecav.yaml"
dvar manypetals 's/^  petals: 0 .*/  petals: 4/'
expect "$D/manypetals.yaml:$(ln "$D/manypetals.yaml" 'petals: 4')" "launch.petals" "out of range" -- run "$D/manypetals.yaml"
dvar fe 's/^  engagement_factor: 0.5 .*/  engagement_factor: 1.5/'
expect "$D/fe.yaml:$(ln "$D/fe.yaml" 'engagement_factor: 1.5')" "launch.engagement_factor" "out of range" -- compare "$D/fe.yaml"
dvar cavoff 's/^    start_mm: 22.2 .*/    start_mm: 40/'
expect "$D/cavoff.yaml:*" "geometry.cavity.length_mm" "runs off the inner face" -- run "$D/cavoff.yaml"
dvar cavfront 's/^    start_mm: 22.2 .*/    start_mm: 5/'
expect "$D/cavfront.yaml:$(ln "$D/cavfront.yaml" 'start_mm: 5')" "geometry.cavity.start_mm" "" -- run "$D/cavfront.yaml"
dvar scoopoff 's/^    position_mm: 12 .*/    position_mm: 44/'
expect "$D/scoopoff.yaml:$(ln "$D/scoopoff.yaml" 'position_mm: 44')" "geometry.scoop.position_mm" "" -- run "$D/scoopoff.yaml"
dvar rsout 's/^    radius_mm: 11.0 .*/    radius_mm: 13/'
expect "$D/rsout.yaml:$(ln "$D/rsout.yaml" 'radius_mm: 13')" "geometry.scoop.radius_mm" "" -- run "$D/rsout.yaml"
# the ring's chamfer must lie on the ring, ahead of the scoop (inner or outer): one test of what
# can be built (geometry.h), located at the chamfer's angle by run and coeffs alike
dvar chamferin 's/^    chamfer_side: outer/    chamfer_side: inner/; s/^    chamfer_angle_deg: 25 /    chamfer_angle_deg: 5 /'
expect "$D/chamferin.yaml:$(ln "$D/chamferin.yaml" 'chamfer_angle_deg: 5 ')" "geometry.ring.chamfer_angle_deg" "inner chamfer of height 1.5 mm 17.1451 mm long, longer than the ring" -- run "$D/chamferin.yaml"
dvar chamferout 's/^    position_mm: 12 .*/    position_mm: 3/'
expect "$D/chamferout.yaml:$(ln "$D/chamferout.yaml" 'chamfer_angle_deg: 25')" "geometry.ring.chamfer_angle_deg" "longer than the ring ahead of the scoop, scoop.position_mm = 3" -- coeffs "$D/chamferout.yaml"
dvar enum 's/^  leading_edge: ring .*/  leading_edge: rnig/'
expect "$D/enum.yaml:$(ln "$D/enum.yaml" 'rnig')" "geometry.leading_edge" "did you mean 'ring'" -- run "$D/enum.yaml"
dvar mode 's/^  mode: cg .*/  mode: contakt/'
expect "$D/mode.yaml:$(ln "$D/mode.yaml" 'contakt')" "run.mode" "allowed" -- run "$D/mode.yaml"
dvar bool 's/^    pressurised: true .*/    pressurised: maybe/'
expect "$D/bool.yaml:$(ln "$D/bool.yaml" 'maybe')" "geometry.cavity.pressurised" "" -- run "$D/bool.yaml"
printf 'just a string\n' >"$D/scalar.yaml"
expect "$D/scalar.yaml:1" "document" "found a scalar" -- run "$D/scalar.yaml"
: >"$D/empty.yaml"
expect "$D/empty.yaml:1" "yaml" "empty" -- run "$D/empty.yaml"
expect "$T/nonexistent.yaml:" "" "cannot open" -- run "$T/nonexistent.yaml"
expect "$T/nonexistent.yaml:" "" "cannot open" -- compare "$BASE" "$T/nonexistent.yaml"
# files that are not regular files, or too large, are refused without being read: a FIFO (no
# writer: reading it would block forever), a device (endless), a folder, a sparse 20 MiB design
# (the YAML cap is 16 MiB) and a sparse 70 MiB objective (the input cap is 64 MiB); `timeout`
# turns a hang into a failure
mkfifo "$D/fifo.yaml"
expect "$D/fifo.yaml:" "" "not a regular file" -- run "$D/fifo.yaml"
expect "/dev/zero:" "" "not a regular file" -- run /dev/zero
expect "/dev/zero:" "" "not a regular file" -- optimize /dev/zero
expect "$D:" "" "is a folder, not a file" -- run "$D"
truncate -s 20M "$D/huge.yaml"
expect "$D/huge.yaml:" "" "file too large" -- run "$D/huge.yaml"
truncate -s 70M "$D/huge-objective.yaml"
expect "$D/huge-objective.yaml:" "" "file too large" -- optimize "$D/huge-objective.yaml"
# nesting, width and aliases are checked on the parser's events before the document is built:
# 80,000 nested lists (19 s and a wrong message before the limit), 200,000 values, an alias
{ printf 'name: deep\ngeometry: '; head -c 80000 /dev/zero | tr '\0' '['; head -c 80000 /dev/zero | tr '\0' ']'; echo; } >"$D/deep.yaml"
expect "$D/deep.yaml:2" "yaml" "nested more than 64 deep" -- run "$D/deep.yaml"
{ printf 'name: wide\ngeometry: [1'; head -c 400000 /dev/zero | sed 's/\x0\x0/,1/g'; echo ']'; } >"$D/wide.yaml"
expect "$D/wide.yaml:2" "yaml" "more than 100000 values" -- coeffs "$D/wide.yaml"
dvar alias 's/^  mach: 3 .*/  mach: \&m 3\n  gamma: *m/'
expect "$D/alias.yaml:$(ln "$D/alias.yaml" 'gamma: \*m')" "yaml" "alias '*m'" -- run "$D/alias.yaml"
# physically meaningless values: the file's ranges are the command line's (one table)
dvar mach1e6 's/^  mach: 3 .*/  mach: 1e6/'
expect "$D/mach1e6.yaml:$(ln "$D/mach1e6.yaml" 'mach: 1e6')" "flight.mach" "1e6 is out of range (allowed: (1, 30])" -- run "$D/mach1e6.yaml"
dvar hot 's/^  T_inf_K: 288.15 .*/  T_inf_K: 1e5/'
expect "$D/hot.yaml:$(ln "$D/hot.yaml" 'T_inf_K: 1e5')" "flight.T_inf_K" "out of range (allowed: [1, 5000])" -- coeffs "$D/hot.yaml"
# every field a physical range, refused at its own line (not later as a step limit or a
# non-finite load elsewhere: docs/reliability.md class "exit status and messages tell the truth")
dvar pvac 's/^  p_inf_Pa: 101325 .*/  p_inf_Pa: 1e-300/'
expect "$D/pvac.yaml:$(ln "$D/pvac.yaml" 'p_inf_Pa: 1e-300')" "flight.p_inf_Pa" "1e-300 is out of range (allowed: [1e-06, 1e+08])" -- run "$D/pvac.yaml"
dvar sliver 's/^  sector_angle_deg: 120 .*/  sector_angle_deg: 1e-308/'
expect "$D/sliver.yaml:$(ln "$D/sliver.yaml" 'sector_angle_deg: 1e-308')" "geometry.sector_angle_deg" "1e-308 is out of range (allowed: [1, 180])" -- run "$D/sliver.yaml"
dvar rare 's/^  density_kg_m3: 2800 .*/  density_kg_m3: 1e-320/'
expect "$D/rare.yaml:$(ln "$D/rare.yaml" 'density_kg_m3: 1e-320')" "geometry.density_kg_m3" "1e-320 is out of range (allowed: [1, 30000])" -- run "$D/rare.yaml"
dvar stiffdamp 's/^run:/contact:\n  damping_Ns_m: 1e300\nrun:/'
expect "$D/stiffdamp.yaml:$(ln "$D/stiffdamp.yaml" 'damping_Ns_m: 1e300')" "contact.damping_Ns_m" "1e300 is out of range (allowed: [0, 1e+06] or auto)" -- run "$D/stiffdamp.yaml"
dvar negdamp 's/^run:/contact:\n  damping_Ns_m: -5\nrun:/'
expect "$D/negdamp.yaml:$(ln "$D/negdamp.yaml" 'damping_Ns_m: -5')" "contact.damping_Ns_m" "-5 is out of range (allowed: [0, 1e+06] or auto)" -- run "$D/negdamp.yaml"
# an uncertainty study whose draws leave a key's range is refused at the input's line
printf 'design: %s\ninputs:\n  - {key: flight.mach, petals: all, distribution: uniform, half_width: 2.5}\n' "$BASE" >"$D/uqwide.yaml"
expect "$D/uqwide.yaml:3" "inputs[1].half_width" "the uniform draws reach flight.mach = 0.5" -- uncertainty "$D/uqwide.yaml"
printf 'design: %s\ninputs:\n  - {key: flight.mach, petals: all, distribution: normal, sd: 0.5}\n' "$BASE" >"$D/uqsd.yaml"
expect "$D/uqsd.yaml:3" "inputs[1].sd" "the normal draws reach flight.mach = 0: 0 out of range (allowed: (1, 30], as flight.mach; a normal's draws reach its mean +- 6 sd)" -- uncertainty "$D/uqsd.yaml"
# bounded runs: the step limit has a ceiling, the wall-time budget a range, the samples a cap
dvar steps 's/^run:/run:\n  max_steps: 1000000000/'
expect "$D/steps.yaml:$(ln "$D/steps.yaml" 'max_steps: 1000000000')" "run.max_steps" "out of range (allowed: [100, 100000000])" -- run "$D/steps.yaml"
dvar wall0 's/^run:/run:\n  max_wall_s: 0/'
expect "$D/wall0.yaml:$(ln "$D/wall0.yaml" 'max_wall_s: 0')" "run.max_wall_s" "out of range (allowed: [0.001, 86400])" -- run "$D/wall0.yaml"
dvar samples 's/^run:/run:\n  output_interval_m: 0.00001/'
expect "$D/samples.yaml:$(ln "$D/samples.yaml" 'output_interval_m')" "run.output_interval_m" "output samples" -- run "$D/samples.yaml"
# bytes that are not text, and a link to an endless device
printf 'name: a\0b\n' >"$D/nul.yaml"
expect "$D/nul.yaml:1" "yaml" "control characters are not allowed" -- run "$D/nul.yaml"
command ln -s /dev/zero "$D/zero-link.yaml"
expect "$D/zero-link.yaml:" "" "not a regular file" -- coeffs "$D/zero-link.yaml"
# a design that loads but that the kernel cannot finish: located at the field most likely
# responsible (exit 2 when the design's own setting is at fault)
dvar steplimit 's/^run:/run:\n  max_steps: 100/'
expect "$D/steplimit.yaml:$(ln "$D/steplimit.yaml" 'max_steps: 100')" "run.max_steps" "the kernel could not finish the run: step limit (run.max_steps = 100) reached" -- run "$D/steplimit.yaml"
# numbers: one reading for files and the command line (decimal, finite, no leading zero)
dvar lead0 's/^  mach: 3 .*/  mach: 03/'
expect "$D/lead0.yaml:$(ln "$D/lead0.yaml" 'mach: 03')" "flight.mach" "leading zero" -- run "$D/lead0.yaml"
dvar hex 's/^  p_inf_Pa: 101325 .*/  p_inf_Pa: 0x18bcd/'
expect "$D/hex.yaml:$(ln "$D/hex.yaml" 'p_inf_Pa: 0x')" "flight.p_inf_Pa" "is not a number" -- run "$D/hex.yaml"
# a design name goes into tables: no '|', no line break
dvar pipe 's/^name: .*/name: "lift|hole"/'
expect "$D/pipe.yaml:$(ln "$D/pipe.yaml" '^name:')" "name" "holds '|'" -- compare "$D/pipe.yaml"
dvar newline 's/^name: .*/name: "lift\\nhole"/'
expect "$D/newline.yaml:$(ln "$D/newline.yaml" '^name:')" "name" "line break" -- run "$D/newline.yaml"
# a path longer than the program's buffers is refused, never cut to another file's name
LONGP="$D/$(printf 'x%.0s' $(seq 1 1100)).yaml"
expect "${LONGP:0:60}...:" "" "path too long: $((${#LONGP})) characters (allowed: at most 1023)" -- run "$LONGP"

# ---- objective files: variants of a small objective over designs/lift-hole.yaml ----
O="$T/o"
mkdir -p "$O"
# ovar NAME SED-EXPR: the small objective with one edit
ovar() {
    cat >"$O/$1.yaml" <<EOF
name: small
base_design: $BASE
fixed: {run.until_downrange_m: 1, run.max_steps: 5000}
variables:
  geometry.scoop.position_mm: {lower: 8, upper: 16, initial: 14}
  mass.petal_mass_kg: {lower: 0.010, upper: 0.018, initial: 0.0142}
objective:
  contact_time_s: {weight: 1, scale: 1.0e-3}
  separation_distance_m: {weight: 1, scale: 1, if_not_reached: 6}
penalties: {infeasible: 100, kernel_failure: 100}
constraints: {petal_mass_min_kg: 0.011, petal_mass_max_kg: 0.017}
method: {algorithm: LN_COBYLA, maxeval: 3, seed: 1}
EOF
    sed -i "$2" "$O/$1.yaml"
}
ovar metric 's/^  contact_time_s:/  contact_tim_s:/'
expect "$O/metric.yaml:8" "objective.contact_tim_s" "did you mean 'contact_time_s'" -- optimize "$O/metric.yaml"
ovar dkey 's/geometry.scoop.position_mm:/geometry.scoop.positon_mm:/'
expect "$O/dkey.yaml:5" "variables.geometry.scoop.positon_mm" "did you mean 'geometry.scoop.position_mm'" -- optimize "$O/dkey.yaml"
ovar inverted 's/lower: 8, upper: 16/lower: 16, upper: 8/'
expect "$O/inverted.yaml:5" "geometry.scoop.position_mm" "lower" -- optimize "$O/inverted.yaml"
ovar initout 's/initial: 14}/initial: 20}/'
expect "$O/initout.yaml:5" "geometry.scoop.position_mm" "initial" -- optimize "$O/initout.yaml"
ovar algo 's/LN_COBYLA/LN_COBYLAA/'
expect "$O/algo.yaml:12" "method.algorithm" "did you mean 'LN_COBYLA'" -- optimize "$O/algo.yaml"
ovar grad 's/LN_COBYLA/LD_MMA/'
expect "$O/grad.yaml:12" "method.algorithm" "needs gradients" -- optimize "$O/grad.yaml"
ovar global 's/algorithm: LN_COBYLA, maxeval: 3,/algorithm: GN_ISRES,/'
expect "$O/global.yaml:12" "method" "needs a stopping budget" -- optimize "$O/global.yaml"
ovar nobase "s|^base_design: .*|base_design: $T/no-such-design.yaml|"
expect "$O/nobase.yaml:2" "base_design" "cannot read" -- optimize "$O/nobase.yaml"
ovar multiline "s|^base_design: .*|base_design: $T/no\\n\\n  such.yaml|"
expect "$O/multiline.yaml:2" "base_design" "cannot read" -- optimize "$O/multiline.yaml"
ovar nopen '/^penalties:/d'
expect "$O/nopen.yaml:*" "penalties" "missing required" -- optimize "$O/nopen.yaml"
ovar notreached 's/, if_not_reached: 6//'
expect "$O/notreached.yaml:9" "objective.separation_distance_m" "if_not_reached" -- optimize "$O/notreached.yaml"
ovar topkey 's/^penalties:/penaltys:/'
expect "$O/topkey.yaml:10" "penaltys" "did you mean 'penalties'" -- optimize "$O/topkey.yaml"
ovar fixed 's/run.until_downrange_m: 1/run.until_downrang_m: 1/'
expect "$O/fixed.yaml:3" "fixed.run.until_downrang_m" "did you mean 'run.until_downrange_m'" -- optimize "$O/fixed.yaml"
ovar weight 's/weight: 1, scale: 1.0e-3/weight: one, scale: 1.0e-3/'
expect "$O/weight.yaml:8" "objective.contact_time_s.weight" "not a number" -- optimize "$O/weight.yaml"
ovar scale0 's/scale: 1.0e-3/scale: 0/'
expect "$O/scale0.yaml:8" "objective.contact_time_s" "scale 0" -- optimize "$O/scale0.yaml"
ovar maxevalneg 's/maxeval: 3/maxeval: -3/'
expect "$O/maxevalneg.yaml:12" "method.maxeval" "out of range" -- optimize "$O/maxevalneg.yaml"
ovar tab 's/^  mass.petal_mass_kg/\tmass.petal_mass_kg/'
expect "$O/tab.yaml:*" "yaml" "tabs cannot indent" -- optimize "$O/tab.yaml"
ovar dupvar 's/^  mass.petal_mass_kg:/  geometry.scoop.position_mm:/'
expect "$O/dupvar.yaml:6" "geometry.scoop.position_mm" "duplicate" -- optimize "$O/dupvar.yaml"
expect "$T/no-such-objective.yaml:" "" "cannot open" -- optimize "$T/no-such-objective.yaml"
# an integer key cannot be a continuous variable
ovar intvar 's/^  mass.petal_mass_kg: .*/  run.max_steps: {lower: 1000, upper: 9000, initial: 5000}/; s/run.max_steps: 5000//'
expect "$O/intvar.yaml:6" "variables.run.max_steps" "an integer parameter cannot be a continuous variable" -- optimize "$O/intvar.yaml"
# names become folders: one that climbs out, an empty one, one that is an output file's name
ovar climb 's|^name: small|name: "../../designs"|'
expect "$O/climb.yaml:1" "name" "cannot name the output folder" -- optimize "$O/climb.yaml"
ovar emptyname 's|^name: small|name: ""|'
expect "$O/emptyname.yaml:1" "name" "cannot name the output folder" -- optimize "$O/emptyname.yaml"
ovar reserved 's|^name: small|name: best.yaml|'
expect "$O/reserved.yaml:1" "name" "not the name of an output file" -- optimize "$O/reserved.yaml"

# ---- campaign files ----
ovar good ''
cvar() { printf '%b' "$2" >"$O/$1.yaml"; }
cvar kind 'name: c\nstudies:\n  - {name: a, kind: optimise, objective: good.yaml}\n'
expect "$O/kind.yaml:3" "studies[0].kind" "did you mean 'optimize'" -- campaign "$O/kind.yaml"
cvar noobj 'name: c\nstudies:\n  - {name: a, kind: optimize, objective: missing.yaml}\n'
expect "$O/noobj.yaml:3" "objective" "cannot read" -- campaign "$O/noobj.yaml"
cvar nostudies 'name: c\n'
cvar campclimb 'name: ../x\nstudies:\n  - {name: a, kind: optimize, objective: good.yaml}\n'
expect "$O/campclimb.yaml:1" "name" "cannot name the campaign" -- campaign "$O/campclimb.yaml"
cvar studyfile 'name: c\nstudies:\n  - {name: campaign.csv, kind: optimize, objective: good.yaml}\n'
expect "$O/studyfile.yaml:3" "name" "not a folder name" -- campaign "$O/studyfile.yaml"
expect "$O/nostudies.yaml:*" "studies" "missing required" -- campaign "$O/nostudies.yaml"
cvar dupname 'name: c\nstudies:\n  - {name: a, kind: optimize, objective: good.yaml}\n  - {name: a, kind: optimize, objective: good.yaml}\n'
expect "$O/dupname.yaml:4" "name" "listed twice" -- campaign "$O/dupname.yaml"
cvar gridpts 'name: c\nstudies:\n  - name: s\n    kind: parameter\n    objective: good.yaml\n    sampling: grid\n    variables:\n      geometry.cavity.amplitude_mm: {lower: 1, upper: 5, points: 0}\n'
expect "$O/gridpts.yaml:8" "points" "" -- campaign "$O/gridpts.yaml"
cvar studykey 'name: c\nstudies:\n  - {name: a, kind: optimize, objective: good.yaml, startz: 2}\n'
expect "$O/studykey.yaml:3" "studies[0].startz" "did you mean 'starts'" -- campaign "$O/studykey.yaml"
cvar sampling 'name: c\nstudies:\n  - {name: s, kind: parameter, objective: good.yaml, sampling: random, variables: {geometry.cavity.amplitude_mm: {lower: 1, upper: 5, points: 2}}}\n'
expect "$O/sampling.yaml:3" "studies[0].sampling" "allowed" -- campaign "$O/sampling.yaml"
cvar pvar 'name: c\nstudies:\n  - {name: s, kind: parameter, objective: good.yaml, sampling: grid, variables: {geometry.cavity.amplitud_mm: {lower: 1, upper: 5, points: 2}}}\n'
expect "$O/pvar.yaml:3" "geometry.cavity.amplitud_mm" "did you mean 'geometry.cavity.amplitude_mm'" -- campaign "$O/pvar.yaml"
cvar pinv 'name: c\nstudies:\n  - {name: s, kind: parameter, objective: good.yaml, sampling: grid, variables: {geometry.cavity.amplitude_mm: {lower: 5, upper: 1, points: 2}}}\n'
expect "$O/pinv.yaml:3" "geometry.cavity.amplitude_mm" "lower" -- campaign "$O/pinv.yaml"
cvar starts17 'name: c\nstudies:\n  - {name: a, kind: optimize, objective: good.yaml, starts: 1.7}\n'
expect "$O/starts17.yaml:3" "studies[0].starts" "'1.7' is not an integer (allowed: [1, 1000])" -- campaign "$O/starts17.yaml"
cvar seedneg 'name: c\nstudies:\n  - {name: a, kind: optimize, objective: good.yaml, seed: -1}\n'
expect "$O/seedneg.yaml:3" "studies[0].seed" "-1 is out of range (allowed: [0, 2147483647])" -- campaign "$O/seedneg.yaml"
cvar gridstudypts 'name: c\nstudies:\n  - {name: s, kind: parameter, objective: good.yaml, points: 0, variables: {geometry.cavity.amplitude_mm: {lower: 1, upper: 5, points: 2}}}\n'
expect "$O/gridstudypts.yaml:3" "points" "a grid takes its points per variable" -- campaign "$O/gridstudypts.yaml"
cvar lhsnopts 'name: c\nstudies:\n  - {name: s, kind: parameter, objective: good.yaml, sampling: lhs, variables: {geometry.cavity.amplitude_mm: {lower: 1, upper: 5}}}\n'
expect "$O/lhsnopts.yaml:3" "studies[0].points" "missing required field" -- campaign "$O/lhsnopts.yaml"
cvar gridvarpts 'name: c\nstudies:\n  - {name: s, kind: parameter, objective: good.yaml, variables: {geometry.cavity.amplitude_mm: {lower: 1, upper: 5, points: 2.5}}}\n'
expect "$O/gridvarpts.yaml:3" "variables.geometry.cavity.amplitude_mm.points" "'2.5' is not an integer (allowed: [2, 1000])" -- campaign "$O/gridvarpts.yaml"
cvar intgrid 'name: c\nstudies:\n  - {name: s, kind: parameter, objective: good.yaml, variables: {model.max_reflection_cells: {lower: 10, upper: 50, points: 2}}}\n'
expect "$O/intgrid.yaml:3" "variables.model.max_reflection_cells" "an integer parameter cannot be a sampled variable" -- campaign "$O/intgrid.yaml"

# ---- command-line values ----
expect "cli:run" "--rtol" "not a number" -- run "$BASE" --rtol abc
expect "cli:run" "" "--mach" -- run "$BASE" --mach 0.5
expect "cli:run" "" "unknown option" -- run "$BASE" --bogus
expect "cli:run" "" "--mode" -- run "$BASE" --mode fast
expect "cli:coeffs" "" "unknown option" -- coeffs "$BASE" --bogus
expect "cli:optimize" "--maxeval" "whole number" -- optimize "$SRC/objectives/min-contact.yaml" --maxeval 2.5
expect "cli:campaign" "--jobs" "whole number" -- campaign "$SRC/objectives/default-campaign.yaml" --jobs 0
expect "cli:campaign" "" "exclude" -- campaign "$SRC/objectives/default-campaign.yaml" --resume --force
expect "cli:compare" "--format" "unknown format" -- compare "$BASE" --format xml
expect "cli:optimize" "" "unknown option" -- optimize "$O/good.yaml" --bogus
expect "cli:run" "" "--until-downrange -1 out of range" -- run "$BASE" --until-downrange -1
expect "cli:run" "" "--mach 31 out of range (allowed: (1, 30], as flight.mach)" -- run "$BASE" --mach 31
expect "cli:run" "--mach" "leading zero" -- run "$BASE" --mach 010
NOOUT=1 expect "cli:run" "" "--out needs a value" -- run "$BASE" --out
NOOUT=1 expect "cli:optimize" "" "--maxeval needs a value" -- optimize "$O/good.yaml" --maxeval
NOOUT=1 expect "cli:campaign" "" "--jobs needs a value" -- campaign "$SRC/objectives/default-campaign.yaml" --jobs
expect "cli:compare" "" "--format needs a value" -- compare "$BASE" --format
expect "cli:run" "--out" "empty folder name" -- run "$BASE" --out ""
expect "cli:optimize" "--out" "looks like an option" -- optimize "$O/good.yaml" --out --force
expect "cli:campaign" "--out" "path too long" -- campaign "$SRC/objectives/default-campaign.yaml" --out "$T/$(printf 'y%.0s' $(seq 1 900))"
expect "cli:run" "--out" "is a file, not a folder" -- run "$BASE" --out "$BASE"
expect "$SRC/designs:" "" "is a folder, not a file" -- run "$SRC/designs"
NOOUT=1 expect "cli:run" "" "cannot create folder: Not a directory" -- run "$BASE" --out "$T/d/empty.yaml/x"

# ---- an existing output folder is not overwritten without --force; no temporary left ----
R="$T/runout"
"$SABOT" run "$BASE" --until-downrange 0.3 --out "$R" >/dev/null 2>"$T/stderr"
rc=$?
if [ $rc -eq 0 ] && [ -s "$R/summary.json" ] && [ -s "$R/trajectory.csv" ]; then ok "run --out writes summary.json and trajectory.csv"; else bad "run --out writes its outputs (exit $rc)"; fi
sum0=$(cksum <"$R/summary.json")
"$SABOT" run "$BASE" --until-downrange 0.2 --out "$R" >"$T/stdout" 2>"$T/stderr"
rc=$?
if [ $rc -eq 2 ] && [ "$(wc -l <"$T/stderr")" -eq 1 ] && grep -q 'holds the results of an earlier run (allowed: --force' "$T/stderr" && [ ! -s "$T/stdout" ] && [ "$(cksum <"$R/summary.json")" = "$sum0" ]; then
    ok "run --out over results without --force: exit 2, one line, results untouched"
else bad "run --out over results without --force (exit $rc)"; fi
"$SABOT" run "$BASE" --until-downrange 0.2 --out "$R" --force >/dev/null 2>"$T/stderr"
rc=$?
if [ $rc -eq 0 ] && [ "$(cksum <"$R/summary.json")" != "$sum0" ]; then ok "run --out --force overwrites"; else bad "run --out --force overwrites (exit $rc)"; fi
P="$T/optout"
"$SABOT" optimize "$O/good.yaml" --out "$P" --quiet >/dev/null 2>"$T/stderr"
rc=$?
if [ -s "$P/summary.json" ] && [ -s "$P/history.csv" ]; then ok "optimize --out writes its outputs (exit $rc)"; else bad "optimize --out writes its outputs (exit $rc)"; fi
h0=$(cksum <"$P/history.csv")
"$SABOT" optimize "$O/good.yaml" --out "$P" --quiet >"$T/stdout" 2>"$T/stderr"
rc=$?
if [ $rc -eq 2 ] && [ "$(wc -l <"$T/stderr")" -eq 1 ] && [ ! -s "$T/stdout" ] && [ "$(cksum <"$P/history.csv")" = "$h0" ]; then
    ok "optimize --out over results without --force: exit 2, one line, results untouched"
else bad "optimize --out over results without --force (exit $rc)"; sed 's/^/    stderr: /' "$T/stderr"; fi
"$SABOT" optimize "$O/good.yaml" --out "$P" --force --quiet >/dev/null 2>"$T/stderr"
rc=$?
if [ $rc -ne 2 ] && [ "$(cksum <"$P/history.csv")" = "$h0" ]; then ok "optimize --force reruns to the same history (exit $rc)"; else bad "optimize --force reruns (exit $rc)"; fi
# ---- every write is checked: standard output, and result files on a full disk ----
# /dev/full fails every write with ENOSPC; each command must say so and exit non-zero
for c in "run $BASE" "coeffs $BASE" "compare $BASE" "gas normal 2" "run $BASE --json"; do
    # shellcheck disable=SC2086
    "$SABOT" $c >/dev/full 2>"$T/stderr"
    rc=$?
    if [ $rc -eq 1 ] && [ "$(wc -l <"$T/stderr")" -eq 1 ] && grep -q 'cannot write to standard output: No space left on device' "$T/stderr"; then
        ok "sabot $c >/dev/full: exit 1, the reason on one line"
    else bad "sabot $c >/dev/full: exit $rc, $(head -1 "$T/stderr")"; fi
done
# a file-size limit stands in for a full disk (SIGXFSZ ignored: the write fails with EFBIG)
F="$T/fsize"
(trap '' XFSZ; ulimit -f 8; exec "$SABOT" run "$BASE" --out "$F") >/dev/null 2>"$T/stderr"
rc=$?
if [ $rc -eq 1 ] && grep -q "$F/trajectory.csv: cannot write: File too large" "$T/stderr" && [ -z "$(ls -A "$F" 2>/dev/null)" ]; then
    ok "run --out over the file-size limit: exit 1, names the file and the reason, writes nothing"
else bad "run --out over the file-size limit: exit $rc, $(head -1 "$T/stderr"), left: $(ls "$F" 2>/dev/null | tr '\n' ' ')"; fi
(trap '' XFSZ; ulimit -f 1; exec "$SABOT" optimize "$O/good.yaml" --out "$F/opt" --quiet) >/dev/null 2>"$T/stderr"
rc=$?
if [ $rc -eq 1 ] && grep -q "$F/opt/history.csv: cannot write: File too large" "$T/stderr"; then
    ok "optimize --out over the file-size limit: exit 1, names the file and the reason"
else bad "optimize --out over the file-size limit: exit $rc, $(head -1 "$T/stderr")"; fi
tmps=$(find "$T" -name '*.tmp.*' | head -3)
if [ -z "$tmps" ]; then ok "no *.tmp.* file left anywhere"; else bad "temporary files left: $tmps"; fi

finish "$ncase cases"
