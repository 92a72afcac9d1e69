#!/usr/bin/env bash
# The README's main command: installs the dependencies, builds sabot (Release), and runs the main
# job: the optimisation campaign on the shipped designs (objectives/default-campaign.yaml, which
# draws each study's figures into its folder), the baseline trajectories of the shipped designs,
# their comparison table, the figures of the runs and designs, and the campaign's report
# (results/campaign/report.html, whose path it prints last).
# Everything is written under results/ (results/campaign, results/runs, results/figures,
# results/comparison.md); earlier main-job results there are replaced (--force).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${SABOT_SKIP_INSTALL:-0}" != "1" ]; then bash scripts/install-deps.sh; fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
S=./build/sabot
mkdir -p results
# Folders of a main job older than the output manifest (.sabot-outputs) are not sabot's to this
# version, and --force refuses them: move them aside once instead of failing (nothing deleted).
for f in results/campaign results/runs/* results/figures/*; do
  if [ -d "$f" ] && [ ! -e "$f/.sabot-outputs" ]; then
    mkdir -p "results/pre-manifest/$(dirname "$f")"
    mv "$f" "results/pre-manifest/$f.$(date +%Y%m%d%H%M%S)"
    echo "== moved $f (written by an older sabot, without a manifest) to results/pre-manifest/"
  fi
done
echo "== campaign: objectives/default-campaign.yaml -> results/campaign"
$S campaign objectives/default-campaign.yaml --out results/campaign --force --jobs "$(nproc)"
echo "== baseline trajectories -> results/runs"
for d in conventional lift lift-hole hvp016; do
  $S run "designs/$d.yaml" --out "results/runs/$d" --force >/dev/null
  $S run "designs/$d.yaml" --mode heel --out "results/runs/$d-heel" --force >/dev/null
done
echo "== figures -> results/figures"
$S plot trajectory results/runs/conventional results/runs/lift results/runs/lift-hole \
  --out results/figures/mach3-cg
$S plot trajectory results/runs/conventional-heel results/runs/lift-heel results/runs/lift-hole-heel \
  --out results/figures/mach3-heel
$S plot trajectory results/runs/hvp016 --out results/figures/hvp016
for d in conventional lift lift-hole; do
  $S plot design "designs/$d.yaml" --out "results/figures/design-$d"
done
echo "== report -> results/campaign/report.html"
$S report results/campaign --force >/dev/null
echo "== comparison table -> results/comparison.md"
$S compare designs/conventional.yaml designs/lift.yaml designs/lift-hole.yaml \
  results/campaign/conventional/best.yaml results/campaign/conventional-robust/best.yaml \
  results/campaign/lift/best.yaml results/campaign/lift-hole/best.yaml \
  results/campaign/lift-hole-strength/best.yaml \
  --format md --at-downrange 2 > results/comparison.md.tmp
mv results/comparison.md.tmp results/comparison.md
$S coeffs designs/conventional.yaml designs/lift.yaml designs/lift-hole.yaml designs/hvp016.yaml \
  > results/coeffs.txt
echo
cat results/campaign/campaign.md
echo
cat results/comparison.md
echo "done: results/campaign/campaign.csv and campaign.md, results/comparison.md, results/figures/"
echo "report: results/campaign/report.html (one self-contained page for a design review)"
