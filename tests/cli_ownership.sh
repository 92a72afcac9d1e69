#!/usr/bin/env bash
# cli_ownership.sh: no command destroys results it did not write (docs/reliability.md,
# "Ownership at every level"). (1) `campaign --resume` continues a campaign's folder only: onto
# an optimisation's set, a run's folder or a user's folder it is refused (exit 2, one line at
# the folder), and the folder stays byte-identical. (2) A user's file inside a study's folder
# survives `campaign --force` and `--resume` (refused by name). (3) An --out inside another
# command's set (a campaign into a study's folder, a run inside a campaign's, figures into a
# subfolder of an optimisation's) is refused, and the set stays byte-identical; figures into a
# study's own folder (what `sabot plot optimize` does, and the campaign itself) still work. Each
# "byte-identical" compares a sha256 listing of the whole tree (names, types and contents).
# usage: bash tests/cli_ownership.sh /path/to/sabot /path/to/source
set -u
SABOT=${1:?usage: cli_ownership.sh SABOT SOURCE_DIR}
SRC=${2:?usage: cli_ownership.sh SABOT SOURCE_DIR}
T=$(mktemp -d /tmp/sabot-cli-own.XXXXXX)
trap 'rm -rf "$T"' EXIT
# shellcheck source=tests/testlib.sh
. "$SRC/tests/testlib.sh"
lsan_font_caches "$T" # plot draws figures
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
method: {strategy: starts, algorithm: LN_COBYLA, maxeval: 3, seed: 1}
EOF
printf 'name: c\nstudies:\n  - {name: s, kind: parameter, objective: %s, variables: {mass.petal_mass_kg: {lower: 0.012, upper: 0.016, points: 2}}}\n' \
    "$T/obj.yaml" >"$T/c.yaml"
camp() { "$SABOT" campaign "$T/c.yaml" --quiet "$@" >/dev/null 2>"$T/err"; }
one_line() { [ "$(wc -l <"$T/err")" -eq 1 ] && grep -q -- "$1" "$T/err"; }
# the tree under $1: every entry's path and type, and a file's sha256
tree() { (cd "$1" && find . -printf '%p %y\n' | sort && find . -type f -print0 | sort -z | xargs -0 sha256sum); }
snap() { tree "$1" >"$T/before"; }
same() { tree "$1" | cmp -s - "$T/before"; }

# ---- (1) --resume onto what is not a campaign ----
"$SABOT" optimize "$T/obj.yaml" --quiet --out O >/dev/null 2>&1
snap O
camp --out O --resume
check "campaign --resume onto an optimisation's set: refused at the folder, the set byte-identical" \
    "[ $? -eq 2 ] && one_line \"O holds the outputs of \\\`sabot optimize\\\`: no campaign to resume here\" && same O"
"$SABOT" run "$SRC/designs/lift-hole.yaml" --out R >/dev/null 2>&1
snap R
camp --out R --resume
check "campaign --resume onto a run's folder: refused, the folder byte-identical" \
    "[ $? -eq 2 ] && one_line \"R holds the outputs of \\\`sabot run\\\`: no campaign to resume here\" && same R"
mkdir U && echo "my notes" >U/notes.txt && echo "my table" >U/campaign.md
snap U
camp --out U --resume
check "campaign --resume onto a user's folder: refused, named, the folder byte-identical" \
    "[ $? -eq 2 ] && one_line \"U: no campaign to resume here: it holds files that sabot did not write\" && same U"
camp --out E --resume
check "campaign --resume onto a folder that does not exist: starts the campaign" \
    "[ $? -eq 0 ] && [ -s E/campaign.csv ]"

# ---- (2) a user's file inside a study's folder ----
camp --out C
cp C/campaign.csv "$T/c.csv"
echo "my note on s" >C/s/notes.txt
snap C
camp --out C --force
check "campaign --force over a study's folder holding a user's file: refused by name, byte-identical" \
    "[ $? -eq 2 ] && one_line \"C/s/notes.txt: not sabot's\" && same C"
camp --out C --resume
check "... and --resume: refused by name, byte-identical" \
    "[ $? -eq 2 ] && one_line \"C/s/notes.txt: not sabot's\" && same C"
mkdir C/s/mine && echo x >C/s/mine/a.txt && mv C/s/notes.txt C/s/mine/
snap C
camp --out C --force
check "a user's folder inside a study's folder: refused by name, byte-identical" \
    "[ $? -eq 2 ] && one_line \"C/s/mine: not sabot's\" && same C"
rm -r C/s/mine

# ---- (3) an --out inside another command's set ----
snap C
camp --out C/s --force
check "a campaign into a study's folder of another campaign (--force): refused, byte-identical" \
    "[ $? -eq 2 ] && one_line \"C/s lies inside .*/C, the outputs of \\\`sabot campaign\\\`\" && same C"
camp --out C/s/inner
check "a campaign into a new folder inside a study's folder: refused, nothing made" \
    "[ $? -eq 2 ] && one_line 'C/s/inner lies inside' && same C"
"$SABOT" run "$SRC/designs/lift-hole.yaml" --out C/runs/r1 >/dev/null 2>"$T/err"
check "a run inside a campaign's folder: refused, nothing made" \
    "[ $? -eq 2 ] && one_line 'C/runs/r1 lies inside' && same C"
snap O
"$SABOT" plot optimize O --out O/figs >/dev/null 2>"$T/err"
check "figures into a subfolder of an optimisation's set: refused, the set byte-identical" \
    "[ $? -eq 2 ] && one_line 'O/figs lies inside' && same O"
"$SABOT" plot optimize C/s >/dev/null 2>"$T/err"
check "figures into a study's own folder (as sabot plot draws them): written" \
    "[ $? -eq 0 ] && [ -s C/s/convergence.svg ] && grep -qx convergence.svg C/s/.sabot-outputs"
camp --out C --resume
check "the campaign with its study's figures: --resume ends it with the same table" \
    "[ $? -eq 0 ] && cmp -s C/campaign.csv $T/c.csv"
camp --out C --force --no-plot
check "... and --force (--no-plot) replaces the whole set, figures with it" \
    "[ $? -eq 0 ] && cmp -s C/campaign.csv $T/c.csv && [ ! -e C/s/convergence.svg ]"

finish
