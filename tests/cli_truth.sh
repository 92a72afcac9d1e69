#!/usr/bin/env bash
# cli_truth.sh: exit statuses and messages tell the truth (docs/reliability.md, "Exit status
# and messages tell the truth"):
#   - a study whose every evaluation failed is not exit 0: `sabot uncertainty` whose every
#     discard fails, `sabot optimize` whose every point fails in the kernel, a campaign's study
#     with no valid result: exit 1 and a line saying so (the tables still record the failures);
#   - after a failed write of the --out set (a file-size limit standing in for a full disk,
#     SIGXFSZ ignored; and, as root, small tmpfs disks of several sizes) nothing says "written
#     to" unless the set is on disk, and the last line names what the folder kept: its earlier
#     set (byte for byte), a journal, or nothing.
# usage: bash tests/cli_truth.sh /path/to/sabot /path/to/source
set -u
SABOT=${1:?usage: cli_truth.sh SABOT SOURCE_DIR}
SRC=${2:?usage: cli_truth.sh SABOT SOURCE_DIR}
T=$(mktemp -d /tmp/sabot-cli-truth.XXXXXX)
MNT="$T/disk"
cleanup() {
    mountpoint -q "$MNT" 2>/dev/null && umount "$MNT"
    rm -rf "$T"
}
trap cleanup EXIT
# shellcheck source=tests/testlib.sh
. "$SRC/tests/testlib.sh"
KEPT='^sabot [a-z]+: (nothing of this run was written: .* (keeps its earlier result set|was not created|holds none of its results)|no result set was written: .* keeps journal.jsonl only)'

# ---- every evaluation failed: exit 1 ----
# a design whose every run stops at its step limit
sed 's/^run:/run:\n  max_steps: 100/' "$SRC/designs/lift-hole.yaml" >"$T/fail.yaml"
cat >"$T/uq.yaml" <<EOF2
design: $SRC/designs/conventional.yaml
shared: {run.until_downrange_m: 0.3, run.max_steps: 100}
inputs:
  - {key: flight.mach, petals: all, distribution: uniform, half_width: 0.05}
sampling: {samples: 8}
EOF2
"$SABOT" uncertainty "$T/uq.yaml" --out "$T/u" --quiet >"$T/out" 2>"$T/err"
rc=$?
check "uncertainty, every discard failed: exit 1, says so, the tables record it" \
    "[ $rc -eq 1 ] && grep -q 'every one of the 8 discards failed' $T/err && [ -s $T/u/samples.csv ] && ! ls $T/u/*.png $T/u/*.svg >/dev/null 2>&1"
sed "s|^base_design:.*|base_design: $T/fail.yaml|" "$SRC/objectives/min-contact.yaml" >"$T/minfail.yaml"
"$SABOT" optimize "$T/minfail.yaml" --maxeval 4 --out "$T/o" --quiet >"$T/out" 2>"$T/err"
rc=$?
check "optimize, every point failed in the kernel: exit 1, says so" \
    "[ $rc -eq 1 ] && grep -q 'every one of the [0-9]* evaluations failed in the kernel' $T/err && [ -s $T/o/history.csv ]"
printf 'name: allfail\nstudies:\n  - name: uq\n    kind: uncertainty\n    uncertainty: uq.yaml\n    samples: 8\n' >"$T/campu.yaml"
"$SABOT" campaign "$T/campu.yaml" --out "$T/c" --quiet >"$T/out" 2>"$T/err"
rc=$?
check "campaign, a study with no valid result: exit 1, names it, draws nothing for it" \
    "[ $rc -eq 1 ] && grep -q 'study uq: every one of its 8 evaluations failed' $T/err && ! grep -q 'figures' $T/err"
check "... and campaign.csv says so: status all-failed" \
    "[ \"\$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if (\$i == \"status\") c = i } NR == 2 { print \$c }' $T/c/campaign.csv)\" = all-failed ]"
# the good case stays 0
"$SABOT" optimize "$SRC/objectives/min-contact.yaml" --maxeval 4 --out "$T/good" --quiet >"$T/out" 2>"$T/err"
rc=$?
check "optimize of a good objective: exit 0, says written to" "[ $rc -eq 0 ] && grep -q '^written to' $T/out"

# ---- a failed commit: no "written to", the last line names what was kept ----
# verdict CMD DIR RC: after a failed write of DIR (exit RC), stdout and stderr tell the truth
verdict() {
    local what=$1 dir=$2 rc=$3 why=""
    [ "$rc" -eq 1 ] || why="$why exit $rc;"
    if grep -q 'written to' "$T/out" && [ ! -e "$dir/summary.json" ] && [ ! -e "$dir/campaign.csv" ]; then
        why="$why says written to, but $dir holds no set;"
    fi
    if grep -q 'cannot write' "$T/err"; then
        tail -1 "$T/err" | grep -Eq "$KEPT" || why="$why last line '$(tail -1 "$T/err")';"
    fi
    if [ -z "$why" ]; then ok "$what"; else bad "$what:$why $(tail -1 "$T/err")"; fi
}
for cmd in optimize campaign; do
    if [ $cmd = optimize ]; then args=("$SRC/objectives/min-contact.yaml" --maxeval 4); else
        printf 'name: one\nstudies:\n  - name: one\n    kind: optimize\n    objective: %s\n    maxeval: 4\n' \
            "$SRC/objectives/min-contact.yaml" >"$T/camp1.yaml"
        args=("$T/camp1.yaml")
    fi
    (trap '' XFSZ; ulimit -f 2; exec "$SABOT" $cmd "${args[@]}" --out "$T/f-$cmd" --quiet) >"$T/out" 2>"$T/err"
    verdict "$cmd over a file-size limit, a new folder" "$T/f-$cmd" $?
    # an earlier set, replaced with --force under the limit: kept byte for byte, and said so
    "$SABOT" $cmd "${args[@]}" --out "$T/g-$cmd" --quiet >/dev/null 2>&1
    (cd "$T/g-$cmd" && find . -type f ! -name '.sabot-lock' -exec md5sum {} + | sort) >"$T/before"
    (trap '' XFSZ; ulimit -f 2; exec "$SABOT" $cmd "${args[@]}" --out "$T/g-$cmd" --force --quiet) >"$T/out" 2>"$T/err"
    rc=$?
    (cd "$T/g-$cmd" && find . -type f ! -name '.sabot-lock' -exec md5sum {} + | sort) >"$T/after"
    verdict "$cmd --force over a file-size limit" "$T/g-$cmd" $rc
    if [ $cmd = optimize ]; then
        check "optimize --force over the limit: the earlier set byte for byte, and the last line says so" \
            "cmp -s $T/before $T/after && tail -1 $T/err | grep -q 'keeps its earlier result set'"
    fi
done
# small disks of several sizes (root only): whichever file runs out, the messages stay true
mkdir -p "$MNT"
if [ "$(id -u)" -eq 0 ] && mount -t tmpfs -o size=64k tmpfs "$MNT" 2>/dev/null; then
    umount "$MNT"
    for size in 16k 64k 128k 192k; do
        mount -t tmpfs -o size=$size tmpfs "$MNT"
        "$SABOT" optimize "$SRC/objectives/min-contact.yaml" --maxeval 4 --out "$MNT/x" --quiet >"$T/out" 2>"$T/err"
        rc=$?
        [ $rc -ne 0 ] && verdict "optimize on a $size disk" "$MNT/x" $rc
        rm -rf "$MNT/x"
        "$SABOT" campaign "$T/campu.yaml" --out "$MNT/x" --quiet >"$T/out" 2>"$T/err"
        rc=$?
        verdict "campaign (an all-failed study) on a $size disk" "$MNT/x" $rc
        umount "$MNT"
    done
else
    echo "skip - small tmpfs disks: not root or no mount (the file-size limit cases stand)"
fi

finish
