#!/usr/bin/env bash
# cli_journal.sh: a campaign's journal is read back as any input is (docs/reliability.md, "The
# journal"). A small campaign (an optimisation of 2 starts, a 2x2 grid, an uncertainty study
# of 8 rows over tests/objectives/small-uq.yaml; 0.7 s) is run once for the reference; then
# copies of its folder get a damaged or edited journal and are resumed with --resume:
# - a torn last line (the bytes after the last newline: what a kill leaves, or a crash's
#   NULs) is dropped with a note at its line, cut, and the resume ends with the reference
#   tables, each evaluation journalled once;
# - anything else (a NUL byte, a binary or truncated or empty line in the middle, a field
#   out of its range or of the wrong type, an unknown status or field, a key twice) is
#   refused at load: exit 2, one line "sabot campaign: DIR/journal.jsonl:LINE: error: ...",
#   nothing on stdout, the folder byte for byte as it was (a sha256 listing of every file but
#   the lock, which holds its last holder's pid), nothing left beside it;
# - a journal that does not match the campaign (an edited variable, an extra element in a
#   record, a record the campaign never asks for, a changed file) is refused the same way
#   before anything is committed, even when the run had appended evaluations first (they are
#   cut again and a torn last line put back);
# - a complete journal resumes to the reference with the journal unchanged, and --force after
#   a refusal starts afresh.
# usage: bash tests/cli_journal.sh /path/to/sabot /path/to/source
set -u
SABOT=${1:?usage: cli_journal.sh SABOT SOURCE_DIR}
SRC=${2:?usage: cli_journal.sh SABOT SOURCE_DIR}
T=$(mktemp -d /tmp/sabot-cli-journal.XXXXXX)
trap 'rm -rf "$T"' EXIT
# shellcheck source=tests/testlib.sh
. "$SRC/tests/testlib.sh"
if ! command -v jq >/dev/null || ! command -v sha256sum >/dev/null; then
    echo "jq or sha256sum not found: cannot edit and compare the journals"
    echo "0 passed, 1 failed"
    exit 1
fi

cat >"$T/camp.yaml" <<EOF
name: jtest
studies:
  - {name: opt, kind: optimize, objective: $SRC/objectives/min-contact.yaml, starts: 2, maxeval: 6}
  - name: sweep
    kind: parameter
    objective: $SRC/objectives/min-contact.yaml
    sampling: grid
    variables:
      geometry.cavity.amplitude_mm: {lower: 2, upper: 5, points: 2}
      mass.petal_mass_kg: {lower: 0.012, upper: 0.016, points: 2}
  - {name: rows, kind: uncertainty, uncertainty: $SRC/tests/objectives/small-uq.yaml, sensitivity: false}
EOF
resume() { # resume DIR [OPTIONS]: stdout to DIR.out, stderr to DIR.err; the exit status
    local d=$1
    shift
    "${RUN[@]}" "$SABOT" campaign "$T/camp.yaml" --out "$d" --resume --quiet --no-plot "$@" >"$d.out" 2>"$d.err"
}
RUN=() # the resumes' launcher: none, or mpirun (the MPI cases at the end)
"$SABOT" campaign "$T/camp.yaml" --out "$T/ref" --jobs 2 --quiet --no-plot >/dev/null 2>"$T/ref.err"
check "reference campaign exits 0" "[ $? -eq 0 ]"
REF=$T/ref/journal.jsonl
NREF=$(wc -l <"$REF")
same_tables() { # the reference's campaign.csv, history tables and samples in $1
    cmp -s "$T/ref/campaign.csv" "$1/campaign.csv" && cmp -s "$T/ref/opt/history.csv" "$1/opt/history.csv" &&
        cmp -s "$T/ref/sweep/history.csv" "$1/sweep/history.csv" && cmp -s "$T/ref/rows/samples.csv" "$1/rows/samples.csv"
}
keys() { jq -r 'select(.study != null) | "\(.study) \(.task) \(.eval)"' "$1"; }
once() { # the reference's evaluation keys, each once, in journal $1
    [ -z "$(keys "$1" | sort | uniq -d)" ] && [ "$(keys "$1" | sort)" = "$(keys "$REF" | sort)" ]
}
# the line of a key in a journal, and a line rewritten through jq -c (only that line)
lineof() { grep -n "\"study\":\"$2\",\"task\":$3,\"eval\":$4," "$1" | cut -d: -f1; }
jqline() { # jqline FILE LINE FILTER
    local new
    new=$(sed -n "$2p" "$1" | jq -c "$3") || return 1
    NEW=$new awk -v n="$2" 'NR == n { print ENVIRON["NEW"]; next } { print }' "$1" >"$1.new" && mv "$1.new" "$1"
}
listing() { (cd "$1" && find . -type f ! -name .sabot-lock -print0 | sort -z | xargs -0 sha256sum); }
check_run "reference: $NREF journal lines, each key once" once "$REF"
L=$(lineof "$REF" opt 0 5)  # an optimisation record: x ["12.164", "3", ...]
R=$(lineof "$REF" rows -10 3) # an uncertainty row's record
check "the records the cases edit are there (lines $L and $R)" "[ -n '$L' ] && [ -n '$R' ]"

# refused NAME LINE PHRASE EDIT: a copy of the reference whose journal ($J) EDIT changes is
# resumed: exit 2, one line located at journal.jsonl:LINE with PHRASE, nothing on stdout, the
# folder byte for byte as before, nothing beside it
refused() {
    local name=$1 line=$2 phrase=$3 edit=$4 d=$T/$1
    cp -a "$T/ref" "$d"
    # shellcheck disable=SC2034 # J: the journal the edit changes
    J=$d/journal.jsonl
    eval "$edit"
    listing "$d" >"$d.before"
    resume "$d" --jobs "${JOBS:-2}"
    local rc=$? n
    n=$(wc -l <"$d.err")
    listing "$d" >"$d.after"
    # under MPI the ranks name the line as journal.jsonl:LINE, and mpirun adds its own lines
    local at="^sabot campaign: $d/journal.jsonl:$line: error: .*$phrase" lines=1
    [ ${#RUN[@]} -gt 0 ] && at="journal.jsonl:$line: error: .*$phrase" lines=20
    if [ $rc -eq 2 ] && [ "$n" -ge 1 ] && [ "$n" -le $lines ] && [ ! -s "$d.out" ] &&
        grep -q "$at" "$d.err" &&
        cmp -s "$d.before" "$d.after" && [ -z "$(find "$T" -maxdepth 1 -name ".$name.sabot-*")" ]; then
        ok "$name: exit 2 at journal.jsonl:$line, the folder byte for byte as it was"
    else
        bad "$name: exit $rc, $n stderr line(s), stdout $(wc -c <"$d.out") bytes, folder $(cmp -s "$d.before" "$d.after" && echo same || echo CHANGED)"
        head -c 400 "$d.err" | sed 's/^/    /'
    fi
}

# ---- damage: refused at load ----
refused nul "$L" "a NUL byte" 'sed -i "${L}s/\"status\"/\"sta\x00tus\"/" "$J"'
# with a torn last line as well: the refusal does not cut it (the load changes nothing)
refused binary "$L" "not a journal line" 'sed -i "${L}s/.*/\x01\x02\xff\xfe\x80garbage/" "$J" && truncate -s -30 "$J"'
refused truncated "$L" "not a journal line" 'sed -i "${L}s/\(.\{60\}\).*/\1/" "$J" && truncate -s -30 "$J"'
refused empty "$L" "not a journal line" 'sed -i "${L}s/.*//" "$J"'
refused negative-time "$L" "time_s: not a number of seconds >= 0" 'jqline "$J" $L ".time_s = -1.5"'
refused nan-time "$L" "time_s: not a number of seconds >= 0" 'jqline "$J" $L ".time_s = \"nan\""'
# 2^32 + 5 would become evaluation 5 if cut to an int
refused huge-index "$L" "eval: 4294967301 out of range (allowed: 0 to 2147483647)" 'jqline "$J" $L ".eval = 4294967301"'
refused negative-index "$L" "eval: -1 out of range" 'jqline "$J" $L ".eval = -1"'
refused unknown-task "$L" "task: -7 is not a task" 'jqline "$J" $L ".task = -7"'
refused fractional-index "$L" "eval: not an integer" 'sed -i "${L}s/\"eval\":5,/\"eval\":5.5,/" "$J"'
refused fractional-flag "$L" "reached\[0\]: not 0 or 1" 'jqline "$J" $L ".reached[0] = 0.5"'
refused unknown-status "$L" "status: not a status word (allowed: ok, infeasible, kernel-failure)" 'jqline "$J" $L ".status = \"okay\""'
refused unknown-flag "$L" "metrics\[2\]: not a number, \"nan\", \"inf\" or \"-inf\"" 'jqline "$J" $L ".metrics[2] = \"NaN\""'
refused unknown-field "$L" "unknown field 'extra'" 'jqline "$J" $L ".extra = 1"'
refused missing-field "$L" "no field 'status'" 'jqline "$J" $L "del(.status)"'
refused number-as-x "$L" "x\[0\]: not the %.17g text of a finite number" 'jqline "$J" $L ".x[0] = 12.164"'
refused flags-per-metric "$L" "reached: .* flags for .* metrics" 'jqline "$J" $L ".reached += [1]"'
refused row-status "$R" "objective: 0.5 is not a row's status" 'jqline "$J" $R ".objective = 0.5"'
refused unknown-study "$L" "study: 'nope' is not a study of this campaign" 'jqline "$J" $L ".study = \"nope\""'
refused duplicate $((NREF + 1)) "study opt task 0 evaluation 5 is journalled twice (first at line $L" 'sed -n "${L}p" "$J" >>"$J"'
refused header-version 1 "not the header of a sabot campaign journal" 'jqline "$J" 1 ".version = 2"'

# ---- a journal that does not match the campaign: refused before anything is committed ----
refused edited-value "$L" "study opt task 0 evaluation 5: x\[1\] is 4 where this run evaluates 3" 'jqline "$J" $L ".x[1] = \"4\""'
refused extra-variable "$L" "study opt task 0 evaluation 5: 4 variables where this run has 3" 'jqline "$J" $L ".x += [\"1\"]"'
refused extra-metric "$L" "study opt task 0 evaluation 5: .* metrics, .* reached flags and .* margins where this run has" \
    'jqline "$J" $L ".metrics += [1] | .reached += [1]"'
refused start-beyond-starts $((NREF + 1)) "study opt task 7 evaluation 5 is not an evaluation of this campaign" \
    'sed -n "${L}p" "$J" | jq -c ".task = 7" >>"$J"'
refused row-beyond-sample $((NREF + 1)) "study rows task -10 evaluation 8 is not an evaluation of this campaign" \
    'sed -n "${R}p" "$J" | jq -c ".eval = 8" >>"$J"'
# the grid's points dropped (run again and journalled in phase 1), an optimisation record of
# phase 2 edited and the last line torn: the appended lines are cut again, the torn line put back
S=$(lineof "$REF" sweep 0 0)
E=$(($(lineof "$REF" opt 1 3) - 4))
JOBS=1 refused after-new-work "$E" "study opt task 1 evaluation 3: x\[0\] is 1 where" \
    'sed -i "/\"study\":\"sweep\",\"task\":0,/d" "$J" && jqline "$J" $E ".x[0] = \"1\"" && head -c -20 "$J" >"$J.cut" && mv "$J.cut" "$J"'
check "... (the grid's 4 records were before that line: line $S)" "[ $S -lt $E ]"
# a changed file (a comment added to the campaign file): the fingerprint of line 1
cp "$T/camp.yaml" "$T/camp.orig"
refused changed-file 1 "the journal was written for other files" 'echo "# changed" >>"$T/camp.yaml"'
cp "$T/camp.orig" "$T/camp.yaml"

# ---- --force after a refusal: afresh ----
"$SABOT" campaign "$T/camp.yaml" --out "$T/nul" --force --quiet --no-plot >/dev/null 2>&1
check "--force over the refused journal: exit 0, the reference tables, each key once" \
    "[ $? -eq 0 ] && same_tables $T/nul && once $T/nul/journal.jsonl"

# ---- accepted ----
cp -a "$T/ref" "$T/good"
resume "$T/good" --jobs 2
check "a complete journal: resumed (exit 0) to the reference tables, the journal unchanged" \
    "[ $? -eq 0 ] && same_tables $T/good && cmp -s $REF $T/good/journal.jsonl"
# a kill mid-write: the last line cut (its evaluation runs again and is journalled once)
cp -a "$T/ref" "$T/torn"
head -c -40 "$REF" >"$T/torn/journal.jsonl"
resume "$T/torn" --jobs 1
check "a torn last line: resumed (exit 0) to the reference tables, $NREF lines, each key once" \
    "[ $? -eq 0 ] && same_tables $T/torn && [ \$(wc -l <$T/torn/journal.jsonl) -eq $NREF ] && once $T/torn/journal.jsonl"
# on a terminal (the progress log) the dropped line is named
if command -v script >/dev/null; then
    cp -a "$T/ref" "$T/tty"
    head -c -40 "$REF" >"$T/tty/journal.jsonl"
    script -qec "$SABOT campaign $T/camp.yaml --out $T/tty --resume --no-plot" /dev/null >"$T/tty.log" 2>&1
    check "... the log notes it: journal.jsonl:$NREF: note: a torn last line (.. bytes ...) was dropped" \
        "grep -q 'sabot: $T/tty/journal.jsonl:$NREF: note: a torn last line ([0-9]* bytes without a newline: a write cut short) was dropped; what it held runs again' $T/tty.log && same_tables $T/tty"
fi
# a crash: blocks of NULs after the last newline (the file grew, its data never reached the disk)
cp -a "$T/ref" "$T/crash"
head -n $((NREF - 3)) "$REF" >"$T/crash/journal.jsonl"
head -c 3000 /dev/zero >>"$T/crash/journal.jsonl"
resume "$T/crash" --jobs 2
check "NULs after the last newline (a crash): dropped, resumed (exit 0) to the reference tables, each key once" \
    "[ $? -eq 0 ] && same_tables $T/crash && once $T/crash/journal.jsonl && ! grep -qaP '\x00' $T/crash/journal.jsonl"
# a journal written before records had time_s (and its numbers as jq writes them: 0 for 0.0)
cp -a "$T/ref" "$T/old"
jq -c 'del(.time_s)' "$REF" >"$T/old/journal.jsonl"
resume "$T/old" --jobs 2
check "a journal without time_s, numbers reformatted: resumed (exit 0) to the reference tables, nothing appended" \
    "[ $? -eq 0 ] && same_tables $T/old && [ \$(wc -l <$T/old/journal.jsonl) -eq $NREF ]"
# only a piece of the header: a fresh journal
cp -a "$T/ref" "$T/header"
head -c 30 "$REF" >"$T/header/journal.jsonl"
resume "$T/header" --jobs 2
check "a journal holding part of its header: afresh (exit 0), the reference tables, each key once" \
    "[ $? -eq 0 ] && same_tables $T/header && once $T/header/journal.jsonl"

# ---- under MPI (rank 0 reads the journal as a threaded run does and streams the ranks' new
# records into it): the same refusals, the folder byte for byte as it was ----
if ldd "$SABOT" 2>/dev/null | grep -q libmpi && command -v mpirun >/dev/null; then
    export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" # Open MPI's own leaks
    RUN=(mpirun --allow-run-as-root --oversubscribe -n 2)
    refused mpi-nul "$L" "a NUL byte" 'sed -i "${L}s/\"status\"/\"sta\x00tus\"/" "$J" && truncate -s -30 "$J"'
    refused mpi-edited-value "$L" "study opt task 0 evaluation 5: x\[1\] is 4 where this run evaluates 3" 'jqline "$J" $L ".x[1] = \"4\""'
    refused mpi-start-beyond-starts $((NREF + 1)) "study opt task 7 evaluation 5 is not an evaluation of this campaign" \
        'sed -n "${L}p" "$J" | jq -c ".task = 7" >>"$J"'
    # the grid's points run again and streamed to the journal first: cut again, the torn line
    # put back
    refused mpi-after-new-work "$E" "study opt task 1 evaluation 3: x\[0\] is 1 where" \
        'sed -i "/\"study\":\"sweep\",\"task\":0,/d" "$J" && jqline "$J" $E ".x[0] = \"1\"" && head -c -20 "$J" >"$J.cut" && mv "$J.cut" "$J"'
    cp -a "$T/ref" "$T/mpitorn"
    head -c -40 "$REF" >"$T/mpitorn/journal.jsonl"
    resume "$T/mpitorn" --jobs 1
    check "under MPI, a torn last line: resumed (exit 0) to the reference tables, $NREF lines, each key once" \
        "[ $? -eq 0 ] && same_tables $T/mpitorn && [ \$(wc -l <$T/mpitorn/journal.jsonl) -eq $NREF ] && once $T/mpitorn/journal.jsonl"
    RUN=()
fi
finish
