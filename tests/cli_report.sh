#!/usr/bin/env bash
# cli_report.sh: `sabot report` through the program, on a run, an optimisation, a campaign (an
# optimize, a parameter, a pareto and an uncertainty study) and an uncertainty study made here
# by small fast commands. Each page: written (exit 0, its path printed) into the folder's set;
# valid HTML5 (tidy -q -e: nothing to say); self-contained (no http, no <link>, <script> or
# external url(), every image a data: URI); every figure the folder has or the plot commands
# draw for it there (counted against `sabot plot` into scratch folders), every table by its id;
# numbers in engineering units against summary.json (ms, g) and the variables at a bound
# against its diagnostics; the version and the commit. Loaded in headless Chromium: no broken
# image (naturalWidth > 0, checked after the load event by a script in a copy of the page), the
# figures and tables in the browser's DOM, the screenshot 1280x4000 and not blank (more than 50
# distinct colours). The output rules: an existing page refused without --force and kept, a
# folder that is no sabot output or a bad --out / --design exits 2 and writes nothing, a page
# that fails half-way leaves no file. Chromium and tidy missing: the browser checks fail under
# SABOT_REQUIRE_BROWSER=1 (scripts/test.sh, CI), are skipped otherwise.
# usage: bash tests/cli_report.sh /path/to/sabot /path/to/source
set -u
SABOT=${1:?usage: cli_report.sh SABOT SOURCE_DIR}
SRC=${2:?usage: cli_report.sh SABOT SOURCE_DIR}
T=$(mktemp -d /tmp/sabot-cli-report.XXXXXX)
trap 'rm -rf "$T"' EXIT
. "$SRC/tests/testlib.sh"
lsan_font_caches "$T"
REQUIRE=${SABOT_REQUIRE_BROWSER:-0}
cd "$T" || exit 1

# ---- the folders: small fast commands ----
cat >small.yaml <<EOF
name: small
base_design: $SRC/designs/lift-hole.yaml
fixed: {run.until_downrange_m: 2, run.max_steps: 20000}
variables:
  geometry.scoop.position_mm: {lower: 4, upper: 12.2, initial: 11}
  geometry.cavity.amplitude_mm: {lower: 2.5, upper: 6, initial: 3}
  mass.petal_mass_kg: {lower: 0.010, upper: 0.018, initial: 0.0136}
objective:
  contact_time_s: {weight: 1, scale: 1.0e-3}
  separation_distance_m: {weight: 1, scale: 1, if_not_reached: 6}
penalties: {infeasible: 100, kernel_failure: 100}
constraints: {petal_mass_min_kg: 0.011, petal_mass_max_kg: 0.017, sabot_mass_max_kg: 0.048}
method: {algorithm: LN_COBYLA, sample_points: 4, polish: 1, maxeval: 8, initial_step: 0.2, seed: 1}
EOF
cat >uq.yaml <<EOF
name: small-uq
design: $SRC/designs/lift-hole.yaml
discard: {output_interval_mm: 2}
shared: {run.until_downrange_m: 0.5}
inputs:
  - {key: initial.q_degps, petals: each, distribution: normal, mean: 0, sd: 300}
  - {key: mass.petal_mass_kg, petals: 2, distribution: truncated-normal, mean: 0.0136, sd: 0.0005, min: 0.0130, max: 0.0140}
sampling: {method: lhs, samples: 8, seed: 5}
sensitivity: {enabled: true, bootstrap: 10, outputs: [dart_impulse_Ns]}
EOF
cat >camp.yaml <<EOF
name: report-campaign
studies:
  - {name: opt, kind: optimize, objective: small.yaml, starts: 1, maxeval: 6}
  - name: sweep
    kind: parameter
    objective: small.yaml
    sampling: grid
    variables:
      geometry.cavity.amplitude_mm: {lower: 3, upper: 5, points: 2}
  - {name: front, kind: pareto, objective: small.yaml, points: 1, maxeval: 6}
  - {name: hole, kind: uncertainty, uncertainty: uq.yaml, samples: 8, sensitivity: false}
EOF
"$SABOT" run "$SRC/designs/lift-hole.yaml" --until-downrange 1 --out r >/dev/null 2>&1 &&
    "$SABOT" optimize small.yaml --out o --quiet >/dev/null 2>&1 &&
    "$SABOT" uncertainty uq.yaml --jobs 2 --out u --format svg >/dev/null 2>&1 &&
    "$SABOT" campaign camp.yaml --out c --jobs 2 --quiet >/dev/null 2>&1
check "the folders are made (run, optimize, uncertainty, campaign)" \
    "[ -s r/summary.json ] && [ -s o/summary.json ] && [ -s u/summary.json ] && [ -s c/campaign.csv ]"

# ---- the reports ----
"$SABOT" report r --design "$SRC/designs/lift-hole.yaml" >out.r 2>err.r
check "run report: exit 0, path printed, in the run's set" \
    "[ \$? -eq 0 ] && grep -qx 'report: r/report.html' out.r && [ -s r/report.html ] && grep -qx report.html r/.sabot-outputs && [ ! -s err.r ]"
for d in o u c; do
    "$SABOT" report "$d" >"out.$d" 2>"err.$d"
    check "report of $d: exit 0, path printed, in the folder's set" \
        "[ \$? -eq 0 ] && grep -qx 'report: $d/report.html' out.$d && [ -s $d/report.html ] && grep -qx report.html $d/.sabot-outputs"
done
check "the campaign's set stays the campaign's (--resume still takes it)" \
    "grep -qx 'set campaign' c/.sabot-outputs"

# ---- what each page holds ----
# figures: what `sabot plot` draws for the folder, or the folder's own SVGs
nsvg() { find "$1" -maxdepth 1 -name '*.svg' | wc -l; }
plotted() { # plotted KIND ARGS...: the SVGs `sabot plot KIND ARGS` draws into a scratch folder
    local k=$1 out
    shift
    out=$(mktemp -d "$T/plot.XXXXXX")
    rmdir "$out"
    "$SABOT" plot "$k" "$@" --out "$out" --format svg >/dev/null 2>&1
    nsvg "$out"
}
design_figs=$(plotted design "$SRC/designs/lift-hole.yaml")
best_figs=$(plotted design o/best.yaml)
exp_r=$(($(plotted trajectory r) + design_figs))
exp_o=$(($(plotted optimize o) + best_figs + design_figs))
exp_u=$(($(nsvg u) + design_figs))
exp_c=$((design_figs + $(plotted optimize c/opt) + $(plotted design c/opt/best.yaml) +
    $(plotted optimize c/sweep) + $(plotted design c/sweep/best.yaml) +
    $(plotted pareto c/front) + $(plotted design c/front/best.yaml) + $(nsvg c/hole) + design_figs))
check "figures expected: run $exp_r, optimize $exp_o, uncertainty $exp_u, campaign $exp_c" \
    "[ $design_figs -ge 1 ] && [ $exp_r -ge 6 ] && [ $exp_o -ge 4 ] && [ $exp_u -ge 4 ] && [ $exp_c -ge 12 ]"
nfig() { grep -o '<figure id=' "$1" | wc -l; }
nimg_data() { grep -o '<img src="data:image/\(svg+xml\|png\);base64,' "$1" | wc -l; }
for d in r o u c; do
    eval "exp=\$exp_$d"
    check "$d/report.html: $exp figures, each an inline data: image" \
        "[ \$(nfig $d/report.html) -eq $exp ] && [ \$(nimg_data $d/report.html) -eq $exp ] && [ \$(grep -o '<img ' $d/report.html | wc -l) -eq $exp ]"
    check "$d/report.html: self-contained (no http, <link>, <script>, external url())" \
        "! grep -q -i -E 'https?:|<link|<script|url\\(|src=\"[^d]' $d/report.html"
    check "$d/report.html: what the model leaves out, where the page comes from, the version" \
        "grep -q 'id=\"limitations\"' $d/report.html && grep -q 'id=\"provenance-table\"' $d/report.html && grep -q \"\$($SABOT --version)\" $d/report.html"
done
# (the commit of the source; "-dirty" aside: the tree may have changed since the build)
commit=$(git -C "$SRC" describe --always --abbrev=12 2>/dev/null || true)
check "the build's commit (${commit:-unknown}; a build older than the last commit fails here) is on the page" \
    "grep -q -E \"build commit</th><td>${commit:-unknown}(-dirty)?</td>\" o/report.html"
check "a page ends in </body> and </html> (the probe below goes before them)" \
    "[ \"\$(tail -n 2 o/report.html | tr '\n' ' ')\" = '</body> </html> ' ]"
ids_r="run-facts run-metrics run-raw run-settings run-fig-heel_clearance run-fig-pitch"
ids_o="s-facts s-variables s-constraints s-sensitivity s-metrics s-raw s-settings s-fig-convergence s-fig-variables"
ids_u="s-facts s-inputs s-probabilities s-statistics s-statistics-petals s-sobol s-settings s-fig-impulse_histogram s-fig-sobol_indices"
ids_c="campaign-table campaign-bounds study-opt-variables study-opt-sensitivity study-opt-fig-convergence study-sweep-variables study-front-front study-front-fig-pareto study-hole-statistics study-hole-fig-impulse_histogram"
has_ids() { # has_ids FILE IDS...: every id="ID" in FILE
    local f=$1 id
    shift
    for id in "$@"; do grep -q "id=\"$id\"" "$f" || { echo "  missing id $id in $f"; return 1; }; done
}
for d in r o u c; do
    eval "ids=\$ids_$d"
    check "$d/report.html: its tables and figures by id" "has_ids $d/report.html $ids"
done
check "campaign report: the campaign's name in the title, a section per study" \
    "grep -q '<h1 id=\"top\">Campaign report: report-campaign</h1>' c/report.html && [ \$(grep -o '<section class=\"study\"' c/report.html | wc -l) -eq 4 ]"
# numbers: contact time in ms, mass in g, against summary.json (SI)
ms=$(jq -r '.metrics.separation_time_s * 1000' o/summary.json | awk '{ printf "%.4g", $1 }')
g=$(jq -r '.metrics.mass_kg * 1000' o/summary.json | awk '{ printf "%.4g", $1 }')
check "optimize: separation time $ms ms and petal mass $g g as summary.json's SI values give" \
    "grep -q '<td>separation time</td><td>ms</td><td class=\"num\">$ms</td>' o/report.html && grep -q '<td>petal mass</td><td>g</td><td class=\"num\">$g</td>' o/report.html"
bounds=$(jq -r '.diagnostics.variables_at_bounds[] | "\(.variable) \(.bound)"' o/summary.json)
at_bound_ok() {
    local v b
    while read -r v b; do
        [ -z "$v" ] && continue
        grep -q "<tr class=\"flag\"><td>$v</td>.*<td class=\"num\">$b</td></tr>" o/report.html || return 1
    done <<<"$bounds"
    [ "$(grep -c '^<tr class="flag"><td>geometry\|^<tr class="flag"><td>mass\.' o/report.html)" -eq \
        "$(jq '.diagnostics.variables_at_bounds | length' o/summary.json)" ]
}
check "optimize: the variables at a bound are those of summary.json's diagnostics ($(echo $bounds))" at_bound_ok
jact=$(jq '.diagnostics.active_constraints | length' o/summary.json)
check "optimize: $jact active constraint(s) marked, as summary.json says" \
    "[ \$(grep -c '<td class=\"num\">yes (' o/report.html) -eq $jact ]"
p95=$(jq -r '.statistics.dart_impulse_Ns.p95' u/summary.json | awk '{ printf "%.4g", $1 }')
check "uncertainty: the p95 dart impulse ($p95 N s) in the statistics table" \
    "grep '<td>dart lateral impulse</td><td>N s</td>' u/report.html | grep -q -F '<td class=\"num\">$p95</td><td class=\"num\">'"

# ---- HTML5 validity ----
if command -v tidy >/dev/null 2>&1; then
    for d in r o u c; do
        tidy -q -e "$d/report.html" >"tidy.$d" 2>&1
        check "$d/report.html validates as HTML5 (tidy -q -e: nothing to say)" \
            "[ \$? -eq 0 ] && [ ! -s tidy.$d ]"
    done
    printf '<!DOCTYPE html><html lang="en"><head><title>x</title></head><body><table><p>x</table></body></html>\n' >bad.html
    tidy -q -e bad.html >/dev/null 2>&1
    check "tidy finds a broken page (the check can fail)" "[ \$? -ne 0 ]"
elif [ "$REQUIRE" = 1 ]; then
    bad "tidy is not installed (SABOT_REQUIRE_BROWSER=1: scripts/install-deps.sh installs it)"
else
    echo "skip - tidy is not installed: HTML5 validation not checked"
fi

# ---- in a real browser ----
CHROMIUM=$(command -v chromium || command -v chromium-browser || true)
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
# headless, no background networking: every host name fails to resolve and any request goes to
# a closed port (the pages need none)
chrome() {
    "$CHROMIUM" --headless --no-sandbox --disable-gpu --hide-scrollbars --no-first-run \
        --no-default-browser-check --disable-background-networking --disable-component-update \
        --disable-sync --disable-domain-reliability --disable-client-side-phishing-detection \
        --no-pings --dns-prefetch-disable --disable-extensions --disable-default-apps \
        --proxy-server=127.0.0.1:9 "--host-resolver-rules=MAP * ~NOTFOUND" \
        --user-data-dir="$T/chrome-profile" "$@" 2>/dev/null
}
# after the load event: how many images, how many broken (not complete or naturalWidth 0)
probe='<script>window.addEventListener("load",function(){var im=document.images,b=0;for(var i=0;i<im.length;i++)if(!(im[i].complete&&im[i].naturalWidth>0))b++;document.body.setAttribute("data-check","images="+im.length+" broken="+b+" figures="+document.querySelectorAll("figure").length+" tables="+document.querySelectorAll("table").length);});</script>'
if [ -n "$CHROMIUM" ] && "$PY" -c 'import PIL' 2>/dev/null; then
    for d in r o u c; do
        eval "exp=\$exp_$d"
        eval "ids=\$ids_$d"
        ntab=$(grep -o '<table' "$d/report.html" | wc -l)
        # the page with the probe before </body> (its last two lines: </body>, </html>)
        { head -n -2 "$d/report.html"; echo "$probe"; tail -n 2 "$d/report.html"; } >"$d/probe.html"
        chrome --screenshot="$T/$d.png" --window-size=1280,4000 --dump-dom "file://$T/$d/probe.html" >"dom.$d"
        check "$d: Chromium loads the page: $exp images, none broken, $exp figures, $ntab tables" \
            "grep -q 'data-check=\"images=$exp broken=0 figures=$exp tables=$ntab\"' dom.$d"
        check "$d: the browser's DOM has its tables and figures by id" "has_ids dom.$d $ids"
        colours=$("$PY" -c 'import sys
from PIL import Image
im = Image.open(sys.argv[1]).convert("RGB")
c = im.getcolors(1 << 24)
print(im.size[0], im.size[1], len(c) if c else 0)' "$T/$d.png" 2>/dev/null)
        check "$d: the screenshot is 1280x4000 and not blank ($colours: width, height, colours)" \
            "[ \"\$(echo $colours | cut -d' ' -f1-2)\" = '1280 4000' ] && [ \$(echo $colours | cut -d' ' -f3) -gt 50 ]"
    done
    printf '<!DOCTYPE html><html><head><title>x</title></head><body><img src="data:image/png;base64,AAAA">%s</body></html>\n' "$probe" >broken.html
    chrome --dump-dom "file://$T/broken.html" >dom.broken
    check "the browser check finds a broken image (it can fail)" "grep -q 'broken=1' dom.broken"
elif [ "$REQUIRE" = 1 ]; then
    bad "chromium (or python3 with PIL) is not installed (SABOT_REQUIRE_BROWSER=1: scripts/install-deps.sh installs chromium and python3-pil)"
else
    echo "skip - chromium or python3-pil is not installed: the browser checks did not run"
fi

# ---- the output rules ----
cp o/report.html before.html
"$SABOT" report o >/dev/null 2>err
check "an existing page is refused without --force (exit 2, says --force) and kept" \
    "[ \$? -eq 2 ] && grep -q -- '--force' err && cmp -s before.html o/report.html"
"$SABOT" report o --force >/dev/null 2>&1
check "--force replaces it" "[ \$? -eq 0 ] && [ -s o/report.html ]"
"$SABOT" report o --out "$T/elsewhere.html" >out 2>&1
check "--out FILE outside any set: written there, path printed" \
    "[ \$? -eq 0 ] && [ -s elsewhere.html ] && grep -qx 'report: $T/elsewhere.html' out"
mkdir plain
"$SABOT" report plain >/dev/null 2>err
check "a folder that is no sabot output: exit 2, says so, nothing written" \
    "[ \$? -eq 2 ] && grep -q 'plain: error: not a sabot output folder' err && [ -z \"\$(ls -A plain)\" ]"
"$SABOT" report missing >/dev/null 2>err
check "a missing folder: exit 2, named" "[ \$? -eq 2 ] && grep -q '^sabot report: missing: error' err"
"$SABOT" report o --out "$T/o.txt" >/dev/null 2>err
check "--out not ending in .html: exit 2, nothing written" "[ \$? -eq 2 ] && [ ! -e o.txt ]"
"$SABOT" report o --out "$T/nodir/x.html" >/dev/null 2>err
check "--out into a missing folder: exit 2" "[ \$? -eq 2 ] && grep -q 'does not exist' err"
"$SABOT" report o --design "$SRC/designs/lift.yaml" --out "$T/d.html" >/dev/null 2>err
check "--design on an optimisation folder: exit 2" "[ \$? -eq 2 ] && [ ! -e d.html ]"
printf 'geometry: {projectile_radius_mm: -1}\n' >bad.yaml
"$SABOT" report r --design bad.yaml --out "$T/rb.html" >/dev/null 2>err
check "a bad --design file: exit 2, located, nothing written" \
    "[ \$? -eq 2 ] && grep -q 'bad.yaml:' err && [ ! -e rb.html ]"
"$SABOT" report o --bogus >/dev/null 2>err
check "an unknown option: exit 2" "[ \$? -eq 2 ] && grep -q 'unknown option' err"
# a page that fails half-way (a malformed table of the study) leaves no file and no scratch
cp -a u ubad && rm -f ubad/report.html && printf 'output,n\ndart_impulse_Ns\n' >ubad/statistics.csv
mkdir scratch
TMPDIR="$T/scratch" "$SABOT" report ubad --out "$T/ubad.html" >/dev/null 2>err
check "a malformed statistics.csv: exit 2 naming it, no page, no temporary left" \
    "[ \$? -eq 2 ] && grep -q 'statistics.csv' err && [ ! -e ubad.html ] && [ -z \"\$(ls -A scratch)\" ] && ! ls -a | grep -q 'ubad.html.tmp'"
"$SABOT" report --help >out 2>&1
check "report --help: exit 0, usage" "[ \$? -eq 0 ] && grep -q '^usage: sabot report DIR' out"
finish
