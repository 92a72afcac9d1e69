#!/bin/sh
# Regenerates results/paper/report.md and its figures from the shipped designs: the paper's
# Table 3, Figs. 16-19, the HVP_016 case and the six findings (Mohanan & Rajesh 2021; see
# docs/model.md section 11 and docs/paper.md).
#
# usage: results/paper/make.sh [SABOT_BINARY]     (default: ./build/sabot under the repo root)
set -eu

HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
SABOT=${1:-"$ROOT/build/sabot"}
case "$SABOT" in /*) ;; *) SABOT="$(pwd)/$SABOT" ;; esac
if [ ! -x "$SABOT" ]; then
    echo "make.sh: sabot binary not found or not executable: $SABOT" >&2
    echo "make.sh: build it (cmake -S . -B build && cmake --build build) or pass its path" >&2
    exit 2
fi
command -v python3 >/dev/null 2>&1 || { echo "make.sh: python3 is required" >&2; exit 2; }

PY="python3 $HERE/findings.py"
RUNS="$HERE/runs"
FIGS="$HERE/figures"
DES="$ROOT/designs"

# Start clean: only the generated folders of results/paper are removed.
rm -rf "$RUNS" "$FIGS" "$HERE/designs"
mkdir -p "$RUNS" "$FIGS" "$HERE/designs"

run() { # run NAME DESIGN [options...]
    name=$1; design=$2; shift 2
    "$SABOT" run "$design" --out "$RUNS/$name" --force "$@" >"$RUNS/$name.log" 2>&1 ||
        { echo "make.sh: sabot run $design $* failed, see $RUNS/$name.log" >&2; exit 1; }
    rm -f "$RUNS/$name.log"     # the printed summary carries a wall time: not kept
}

# Table 3: seated, zero-incidence coefficients of the three Mach-3 designs.
"$SABOT" coeffs "$DES/conventional.yaml" "$DES/lift.yaml" "$DES/lift-hole.yaml" --json \
    >"$RUNS/coeffs.json"

# Figs. 16, 18: rotation about the CG; Fig. 19: rotation about the heel; HVP_016 at Mach 7.5.
for d in conventional lift lift-hole hvp016; do run "cg-$d" "$DES/$d.yaml" --mode cg; done
for d in conventional lift lift-hole; do run "heel-$d" "$DES/$d.yaml" --mode heel; done

# Fig. 17: the lift-hole petal with its own mass and CG but the conventional petal's I_yy.
$PY variant "$DES/lift-hole.yaml" "$RUNS/cg-lift-hole/summary.json" \
    "$RUNS/cg-conventional/summary.json" "$HERE/designs/lift-hole-equal-inertia.yaml"
run cg-lift-hole-equal-inertia "$HERE/designs/lift-hole-equal-inertia.yaml" --mode cg

# Wall times are not results: drop them so that the outputs are deterministic.
$PY strip "$RUNS"/*/summary.json

plot() { # plot OUTDIR RUN...
    out=$1; shift
    "$SABOT" plot trajectory "$@" --out "$FIGS/$out" --format png >/dev/null
}
plot fig16-18-cg "$RUNS/cg-conventional" "$RUNS/cg-lift" "$RUNS/cg-lift-hole"
plot fig17-equal-inertia "$RUNS/cg-conventional" "$RUNS/cg-lift-hole" \
    "$RUNS/cg-lift-hole-equal-inertia"
plot fig19-heel "$RUNS/heel-conventional" "$RUNS/heel-lift" "$RUNS/heel-lift-hole"
plot hvp016 "$RUNS/cg-hvp016"
for d in conventional lift lift-hole hvp016; do
    "$SABOT" plot design "$DES/$d.yaml" --out "$FIGS/design-$d" --format png >/dev/null
done

# sabot's per-folder lock (it holds the pid of the command) and output manifest are not
# results: drop them so that the checked-in outputs are deterministic (the folders are wiped
# and rewritten above, so the manifest is not needed to replace them).
find "$RUNS" "$FIGS" \( -name .sabot-lock -o -name .sabot-outputs \) -type f -exec rm -f {} +

COMMIT=$(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown)
if [ "$COMMIT" != unknown ] && [ -n "$(git -C "$ROOT" --no-optional-locks status --porcelain -- src include app designs 2>/dev/null)" ]; then
    COMMIT="$COMMIT (with uncommitted changes in src/, include/, app/ or designs/)"
fi
$PY report "$HERE" --commit "$COMMIT" --generated "$(date -u +%Y-%m-%d)"
echo "make.sh: wrote $HERE/report.md"
