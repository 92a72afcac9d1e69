#!/usr/bin/env bash
# cli_plot_pareto.sh: `sabot plot pareto` on hand-written front folders of the shapes
# `sabot pareto` and a campaign's pareto study write (docs/plots.md): a two-metric front with a
# knee, a front without a trade-off, a three-metric front, a folder written before fronts named
# their metrics, and a front whose grey cloud and baselines lie far beyond it (the main job's
# shape). Each plots to SVG and PNG; the SVG's <title>/<desc> carry the axis labels in
# engineering units, the sentence on the front composed in those labels and units (never the
# metric names), the knee, the measures converted from SI, the axes' ranges, and the counts of
# grey evaluations drawn and beyond the axes (computed here from history.csv and those ranges).
# The default view frames the front (its tick labels span the front, not the cloud; a baseline
# beyond is labelled at the edge with its coordinates), --view all everything. A folder whose
# summary.json names a metric a file lacks, or whose "pareto" object is malformed, exits 2 with
# one line naming the file and the key or column, and writes nothing (an earlier figure stays
# as it was).
# usage: bash tests/cli_plot_pareto.sh /path/to/sabot /path/to/source
# (KEEP_PLOT_TMP=1 keeps the temporary folder, to look at the figures.)
set -u
SABOT=${1:?usage: cli_plot_pareto.sh SABOT SOURCE_DIR}
SRC=${2:?usage: cli_plot_pareto.sh SABOT SOURCE_DIR}
T=$(mktemp -d)
[ -n "${KEEP_PLOT_TMP:-}" ] && echo "keeping $T"
[ -n "${KEEP_PLOT_TMP:-}" ] || trap 'rm -rf "$T"' EXIT
# shellcheck source=tests/testlib.sh
. "$SRC/tests/testlib.sh"
lsan_font_caches "$T"

# own DIR NAME...: DIR is a set of sabot's, as `sabot pareto` writes it (its manifest)
own() {
    local d=$1
    shift
    mkdir -p "$d"
    printf 'set pareto\n' >"$d/.sabot-outputs"
    printf '%s\n' "$@" >>"$d/.sabot-outputs"
}
svg_has() { # svg_has FILE TEXT...: every TEXT is in the SVG (its <title>/<desc>)
    local f=$1
    shift
    for s in "$@"; do
        if ! grep -qF -- "$s" "$f"; then
            echo "  $f lacks '$s'"
            return 1
        fi
    done
}
is_png() { [ -s "$1" ] && [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ]; }
is_svg() { [ -s "$1" ] && grep -q '<svg' "$1" && tail -c 20 "$1" | grep -q '</svg>'; }
no_files() { # no_files DIR: DIR is absent or holds no figure and no temporary
    [ ! -d "$1" ] || [ -z "$(find "$1" -name '*.svg*' -o -name '*.png*' | head -1)" ]
}
expect_2() { # expect_2 NAME PATTERN COMMAND...: exit 2, one stderr line matching PATTERN
    local name=$1 pat=$2
    shift 2
    "$@" >"$T/out.txt" 2>"$T/err.txt"
    local rc=$?
    if [ $rc -ne 2 ]; then
        bad "$name: exit $rc, expected 2 ($(cat "$T/err.txt"))"
        return
    fi
    if [ "$(wc -l <"$T/err.txt")" -ne 1 ] || ! grep -qE -- "$pat" "$T/err.txt"; then
        bad "$name: stderr '$(cat "$T/err.txt")' does not match '$pat' on one line"
        return
    fi
    ok "$name"
}
# axis SVG LABEL: "LO HI" of the axis LABEL (display units) from the SVG's <desc>
axis() {
    grep -o "$2 axis from [-0-9.e+]* to [-0-9.e+]*" "$1" | head -1 | awk '{ print $(NF - 2), $NF }'
}
# grey DIR COLUMN FACTOR [LO HI] ...: the evaluations of DIR/history.csv drawn in grey (status
# ok, feasible 1 and every named column a number) whose COLUMN * FACTOR lies in LO..HI for each
# column given with a range (a column given as COLUMN FACTOR - - has no range)
grey() {
    local h=$1/history.csv
    shift
    awk -F, -v want="$*" 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; n = split(want, m, " "); next }
        $col["status"] == "ok" && $col["feasible"] == "1" {
            for (k = 1; k <= n; k += 4) {
                v = $col[m[k]]
                if (v == "") next
                if (m[k + 2] != "-" && (v * m[k + 1] < m[k + 2] + 0 || v * m[k + 1] > m[k + 3] + 0)) next
            }
            c++ }
        END { print c + 0 }' "$h"
}
# grey_in SVG DIR COLUMN FACTOR LABEL ...: grey DIR over the ranges of the SVG's axes LABEL
grey_in() {
    local svg=$1 dir=$2 args=()
    shift 2
    while [ $# -gt 0 ]; do
        # shellcheck disable=SC2046
        args+=("$1" "$2" $(axis "$svg" "$3"))
        shift 3
    done
    grey "$dir" "${args[@]}"
}

# ---- a two-metric front with a knee: contact time against contact impulse (mode contact) ----
F=$T/knee
own "$F" pareto.csv baselines.csv history.csv summary.json
cat >"$F/pareto.csv" <<'EOF'
point,phase,geometry.scoop.position_mm,contact_time_s,contact_impulse_Ns,objective,design
1,1,4,0.0002,4.1,0.2,front-01.yaml
2,1,6,0.0004,2.2,0.4,front-02.yaml
3,2,8,0.0006,1.1,0.6,front-03.yaml
4,2,10,0.0009,0.8,0.9,front-04.yaml
5,3,12,0.0012,0.55,1.2,front-05.yaml
EOF
cat >"$F/baselines.csv" <<'EOF'
design,contact_time_s,contact_impulse_Ns
conventional,0.0011,3.0
EOF
{
    echo "eval,start,start_eval,stage,geometry.scoop.position_mm,contact_time_s,contact_impulse_Ns,separation_distance_m,separation_distance_m_reached,objective,margin_mass_kg,feasible,status,reason"
    echo "0,-1,0,baseline,12,0.0011,3.0,0.5,1,1.1,0.001,1,ok,"
    # the other evaluations: each one dominated by a point of the front (later and harder)
    awk 'BEGIN { split("0.0002 0.0004 0.0006 0.0009 0.0012", ft, " "); split("4.1 2.2 1.1 0.8 0.55", fj, " ")
        for (i = 1; i <= 30; i++) {
        k = 1 + i % 5; t = ft[k] + 0.00003 * (1 + i % 4); j = fj[k] + 0.15 + 0.09 * (i % 6)
        st = (i % 7 == 0) ? "kernel-failure" : "ok"; fe = (i % 5 == 0) ? 0 : 1
        jc = (i == 11) ? "" : sprintf("%.6g", j)
        printf "%d,-3,%d,sample,%d,%.6g,%s,0.5,1,%.6g,0.001,%d,%s,\n", i, i, 4 + i % 9, t, jc, t * 1e3, fe, st } }'
} >"$F/history.csv"
cat >"$F/summary.json" <<'EOF'
{"study": "knee", "kind": "pareto",
 "pareto": {"metrics": ["contact_time_s", "contact_impulse_Ns"], "units": ["s", "N s"],
  "tradeoff": true,
  "verdict": "trade-off: 5 non-dominated designs, contact_time_s from 0.0002 to 0.0012 and contact_impulse_Ns from 0.55 to 4.1",
  "reference": [0.0013, 4.5], "reference_source": "file", "hypervolume": 0.003065,
  "hypervolume_normalised": 0.62, "spread": 0.35, "knee": 3, "points": 5},
 "front": []}
EOF
hv=$(awk 'BEGIN { printf "%.3g", 0.003065 * 1000 }') # s * N s -> ms * N s
check_run "knee: exit 0" "$SABOT" plot pareto "$F"
n_grey=$(grey_in "$F/pareto.svg" "$F" contact_time_s 1000 "contact time" contact_impulse_Ns 1 "contact impulse")
n_all=$(grey "$F" contact_time_s 1000 - - contact_impulse_Ns 1 - -)
check_run "knee: SVG" is_svg "$F/pareto.svg"
check_run "knee: PNG" is_png "$F/pareto.png"
check_run "knee: axes in engineering units, title, verdict" svg_has "$F/pareto.svg" \
    "contact time (ms)" "contact impulse (N s)" \
    "Pareto front: contact time against contact impulse" \
    "5 non-dominated designs: contact time 0.20-1.20 ms, contact impulse 0.55-4.10 N s; knee: point 3"
check_run "knee: summary.json's sentence with metric names not shown" \
    bash -c "! grep -qE 'contact_time_s|contact_impulse_Ns|trade-off: 5' '$F/pareto.svg'"
check_run "knee: every grey evaluation ($n_all) near the front, so all in the frame" [ "$n_grey" = "$n_all" ]
check_run "knee: the knee named, the front, baselines and $n_grey grey evaluations in the legend" \
    svg_has "$F/pareto.svg" "knee (point 3)" "Pareto front (5 designs)" "baseline design" \
    conventional "dominated / other evaluations ($n_grey)" "point numbers of pareto.csv"
check_run "knee: hypervolume in display units ($hv ms·N s), reference point from SI, spread" \
    svg_has "$F/pareto.svg" \
    "hypervolume $hv ms·N s (normalised 0.62) against the reference point (1.3 ms, 4.5 N s), from the objective file; spread 0.35" \
    "reference point"
check_run "knee: the grey count ($n_grey) is some of the rows, not all" bash -c "[ $n_grey -gt 0 ] && [ $n_grey -lt 31 ]"
check_run "knee: nothing beyond the axes" bash -c "! grep -qF 'beyond the axes' '$F/pareto.svg'"

# ---- no trade-off: one design minimises both ----
F=$T/none
own "$F" pareto.csv history.csv summary.json
printf 'point,phase,geometry.scoop.position_mm,contact_time_s,separation_distance_m,separation_distance_m_reached,objective,design\n1,1,12.2,0,0.40477135921,1,0.40477135921,front-01.yaml\n' >"$F/pareto.csv"
{
    echo "eval,stage,geometry.scoop.position_mm,contact_time_s,separation_distance_m,separation_distance_m_reached,objective,feasible,status"
    awk 'BEGIN { for (i = 1; i <= 20; i++) {
        r = (i % 6 == 0) ? 0 : 1; sd = r ? sprintf("%.6g", 0.41 + 0.01 * i) : ""
        printf "%d,sample,%d,%.6g,%s,%d,%.6g,1,ok\n", i, 4 + i % 8, (i % 3 == 0) ? 0.0001 * i : 0, sd, r, 0.4 + 0.01 * i } }'
} >"$F/history.csv"
cat >"$F/summary.json" <<'EOF'
{"pareto": {"metrics": ["contact_time_s", "separation_distance_m"], "units": ["s", "m"],
 "tradeoff": false,
 "verdict": "no trade-off: contact_time_s and separation_distance_m are minimised together at point 1",
 "reference": [0, 0.445], "reference_source": "nadir+10%", "hypervolume": 0,
 "hypervolume_normalised": 0, "spread": 0, "knee": null, "points": 1}}
EOF
check_run "no trade-off: exit 0 (SVG and PNG)" "$SABOT" plot pareto "$F" --out "$T/none_fig"
check_run "no trade-off: PNG" is_png "$T/none_fig/pareto.png"
G=$T/none_fig/pareto.svg
n_grey=$(grey_in "$G" "$F" contact_time_s 1000 "contact time" separation_distance_m 1 "separation distance")
n_all=$(grey "$F" contact_time_s 1000 - - separation_distance_m 1 - -)
check_run "no trade-off: said in the title, the verdict under it, the one design" \
    svg_has "$G" "No trade-off: contact time and separation distance" \
    "1 design minimises both: contact time 0 ms, separation distance 0.405 m (point 1)" \
    "design minimising both (point 1)" "dominated / other evaluations ($n_grey)" \
    "$((n_all - n_grey)) other evaluations beyond the axes" "the nadir + 10 % of each range"
# one point: the quantity's smallest span round it (contact time 0: -0.01 to 0.19 ms)
check_run "no trade-off: one point framed by the quantity's span (contact time -0.01 to 0.19 ms)" \
    [ "$(axis "$G" "contact time")" = "-0.01 0.19" ]
check_run "no trade-off: some grey shown ($n_grey), some beyond ($((n_all - n_grey)))" \
    bash -c "[ $n_grey -gt 0 ] && [ $n_grey -lt $n_all ]"
check_run "no trade-off: no front drawn as one (no 'Pareto front (' entry)" \
    bash -c "! grep -qF 'Pareto front (' '$T/none_fig/pareto.svg'"

# ---- three metrics, one of them a robust statistic of a discard output ----
F=$T/three
own "$F" pareto.csv baselines.csv summary.json
{
    echo "point,phase,separation_distance_m,max_theta_to_separation_deg,dart_impulse_Ns.mean,separation_distance_m_reached,objective,design"
    echo "1,1,0.41,4.9,0.031,1,0.41,front-01.yaml"
    echo "2,1,0.45,3.2,0.027,1,0.45,front-02.yaml"
    echo "3,2,0.52,2.6,0.035,1,0.52,front-03.yaml"
    echo "4,2,0.58,2.4,0.022,1,0.58,front-04.yaml"
    echo "5,3,,2.3,0.020,0,,front-05.yaml"
} >"$F/pareto.csv"
printf 'design,separation_distance_m,max_theta_to_separation_deg,dart_impulse_Ns.mean\nconventional,0.5,3.1,0.04\n' >"$F/baselines.csv"
cat >"$F/summary.json" <<'EOF'
{"pareto": {"metrics": ["separation_distance_m", "max_theta_to_separation_deg", "dart_impulse_Ns.mean"],
 "units": ["m", "deg", "N s"], "tradeoff": true,
 "verdict": "trade-off: 5 non-dominated designs over three metrics",
 "reference": [0.637, 5.16, 0.0365], "reference_source": "nadir+10%", "hypervolume": 0.0012,
 "hypervolume_normalised": 0.41, "spread": 0.5, "knee": 2, "points": 5}}
EOF
check_run "three metrics: exit 0" "$SABOT" plot pareto "$F"
check_run "three metrics: PNG" is_png "$F/pareto.png"
check_run "three metrics: the three axes, knee, the row left out" svg_has "$F/pareto.svg" \
    "separation distance (m)" "pitch reached at separation (deg)" "mean dart lateral impulse (N s)" \
    "knee (point 2)" "not shown, separation distance not reached: 1 front row" \
    "5 non-dominated designs: separation distance 0.410-0.580 m, pitch reached at separation 2.40-4.90 deg, mean dart lateral impulse 0.0220-0.0350 N s; knee: point 2" \
    "Pareto front: separation distance, pitch reached at separation and mean dart lateral impulse" \
    "hypervolume 0.0012 m·deg·N s (normalised 0.41)"
check_run "three metrics: the front's own panels (three x labels)" \
    [ "$(grep -o 'mean dart lateral impulse (N s)' "$F/pareto.svg" | wc -l)" -ge 2 ]

# ---- a folder written before fronts named their metrics ----
F=$T/old
own "$F" pareto.csv baselines.csv history.csv summary.json
printf 'point,phase,geometry.scoop.position_mm,contact_time_s,separation_distance_m,separation_distance_m_reached,objective,design\n1,1,12.2,0,0.40477135921,1,0.4047,front-01.yaml\n' >"$F/pareto.csv"
printf 'design,contact_time_s,separation_distance_m,separation_distance_m_reached\nlift-hole,0,0.514909663847,1\n' >"$F/baselines.csv"
cp "$T/none/history.csv" "$F/"
echo '{"study": "lift-hole-front", "kind": "pareto", "front": []}' >"$F/summary.json"
check_run "old folder: exit 0" "$SABOT" plot pareto "$F"
n_grey=$(grey_in "$F/pareto.svg" "$F" contact_time_s 1000 "contact time" separation_distance_m 1 "separation distance")
check_run "old folder: contact time against separation distance, the grey cloud" svg_has "$F/pareto.svg" \
    "Pareto front: contact time against separation distance" "contact time (ms)" \
    "separation distance (m)" "Pareto front (1 design)" "dominated / other evaluations ($n_grey)" \
    "1 non-dominated design: contact time 0 ms, separation distance 0.405 m" \
    "lift-hole: 0 ms, 0.515 m ↑"
check_run "old folder: PNG" is_png "$F/pareto.png"

# ---- the main job's shape: a front squeezed by a far grey cloud and a far baseline ----
# separation distance 1.00-1.40 m against pitch 5.40-2.48 deg, knee at point 6; the cloud reaches
# 1.9 m and 100 deg, the baselines 22.6 deg (above the frame) and 0.5 m, 0.5 deg (below left)
F=$T/far
own "$F" pareto.csv baselines.csv history.csv summary.json
{
    echo "point,phase,geometry.scoop.radius_mm,separation_distance_m,max_theta_to_separation_deg,separation_distance_m_reached,objective,design"
    echo "1,0,8.9,1.0017,5.4039,1,1.86,front-01.yaml"
    echo "2,6,8.6,1.0032,4.9158,1,1.86,front-02.yaml"
    echo "3,5,8.3,1.0094,4.4298,1,1.87,front-03.yaml"
    echo "4,4,7.8,1.0219,3.9427,1,1.89,front-04.yaml"
    echo "5,3,7.3,1.0465,3.4557,1,1.94,front-05.yaml"
    echo "6,2,6.7,1.0944,2.9686,1,2.03,front-06.yaml"
    echo "7,1,6,1.4021,2.4815,1,2.61,front-07.yaml"
} >"$F/pareto.csv"
printf 'design,separation_distance_m,max_theta_to_separation_deg,separation_distance_m_reached\nconventional,1.4597,22.641,1\nlift,0.5,0.5,1\n' >"$F/baselines.csv"
{
    echo "eval,stage,geometry.scoop.radius_mm,separation_distance_m,separation_distance_m_reached,max_theta_to_separation_deg,objective,feasible,status"
    awk 'BEGIN { split("1.0017 1.0032 1.0094 1.0219 1.0465 1.0944 1.4021", fs, " ")
        split("5.4039 4.9158 4.4298 3.9427 3.4557 2.9686 2.4815", fp, " ")
        for (i = 1; i <= 40; i++) { # near the front, each dominated by a point of it
            k = 1 + i % 7; sd = fs[k] + 0.004 * (1 + i % 5); th = fp[k] + 0.05 * (1 + i % 4)
            printf "%d,sample,7,%.6g,1,%.6g,%.6g,1,%s\n", i, sd, th, sd, (i % 9 == 0) ? "kernel-failure" : "ok" }
        for (i = 1; i <= 15; i++) { # far off: the cloud that squeezed the front
            sd = 1.1 + 0.055 * i; th = 8 + 6.2 * i
            printf "%d,sample,7,%.6g,1,%.6g,%.6g,%d,ok\n", 40 + i, sd, th, sd, (i == 3) ? 0 : 1 } }'
} >"$F/history.csv"
cat >"$F/summary.json" <<'EOF'
{"pareto": {"metrics": ["separation_distance_m", "max_theta_to_separation_deg"], "units": ["m", "deg"],
 "tradeoff": true,
 "verdict": "trade-off: 7 non-dominated designs, separation_distance_m from 1.002 to 1.402 m, max_theta_to_separation_deg from 2.482 to 5.404 deg; knee at point 6",
 "reference": [1.44217, 5.69618], "reference_source": "nadir+10%", "hypervolume": 1.13966,
 "hypervolume_normalised": 0.8048, "spread": 0.6069, "knee": 6, "points": 7}}
EOF
check_run "far cloud: exit 0" "$SABOT" plot pareto "$F"
check_run "far cloud: PNG" is_png "$F/pareto.png"
G=$F/pareto.svg
read -r xlo xhi <<<"$(axis "$G" "separation distance")"
read -r ylo yhi <<<"$(axis "$G" "pitch reached at separation")"
# the frame: the front (and the reference point, which is near) with 15-25 % of the range round
# it, so its tick labels span the front, not the cloud (1.9 m, 100 deg) nor the baseline (22.6 deg)
check_run "far cloud: separation distance axis $xlo-$xhi m spans the front and reference point only" \
    awk -v lo="$xlo" -v hi="$xhi" 'BEGIN { r = 1.44217 - 1.0017
        exit !(lo <= 1.0017 - 0.15 * r && lo >= 1.0017 - 0.25 * r && hi >= 1.44217 + 0.15 * r && hi <= 1.44217 + 0.25 * r) }'
check_run "far cloud: pitch axis $ylo-$yhi deg spans the front and reference point only" \
    awk -v lo="$ylo" -v hi="$yhi" 'BEGIN { r = 5.69618 - 2.4815
        exit !(lo <= 2.4815 - 0.15 * r && lo >= 2.4815 - 0.25 * r && hi >= 5.69618 + 0.15 * r && hi <= 5.69618 + 0.25 * r) }'
n_grey=$(grey_in "$G" "$F" separation_distance_m 1 "separation distance" max_theta_to_separation_deg 1 "pitch reached at separation")
n_all=$(grey "$F" separation_distance_m 1 - - max_theta_to_separation_deg 1 - -)
check_run "far cloud: $n_grey grey drawn, the $((n_all - n_grey)) beyond the axes counted, baselines at the edge" \
    svg_has "$G" "dominated / other evaluations ($n_grey)" "$((n_all - n_grey)) other evaluations beyond the axes" \
    "conventional: 1.46 m, 22.6 deg ↑" "lift: 0.5 m, 0.5 deg ↙" "knee (point 6)" "reference point"
check_run "far cloud: the far ones (14 of the $n_all) are the ones beyond" [ "$((n_all - n_grey))" -eq 14 ]
check_run "far cloud: the sentence in the axes' labels and display units" svg_has "$G" \
    "7 non-dominated designs: separation distance 1.00-1.40 m, pitch reached at separation 2.48-5.40 deg; knee: point 6" \
    "hypervolume 1.14 m·deg (normalised 0.805) against the reference point (1.44 m, 5.7 deg), the nadir + 10 % of each range; spread 0.607"
check_run "far cloud: no metric name in the figure's text" \
    bash -c "! grep -qE 'separation_distance_m|max_theta_to_separation_deg' '$G'"
check_run "--view all: exit 0" "$SABOT" plot pareto "$F" --view all --out "$T/far_all"
G=$T/far_all/pareto.svg
read -r ylo yhi <<<"$(axis "$G" "pitch reached at separation")"
check_run "--view all: the pitch axis reaches the cloud's 101 deg ($ylo-$yhi)" \
    awk -v hi="$yhi" 'BEGIN { exit !(hi >= 8 + 6.2 * 15) }'
check_run "--view all: every grey evaluation drawn, baselines by name at their place" svg_has "$G" \
    "dominated / other evaluations ($n_all)" conventional lift
check_run "--view all: nothing beyond the axes, no edge label" \
    bash -c "! grep -qE 'beyond the axes|conventional: ' '$G'"
expect_2 "--view wide: exit 2" "^sabot plot pareto: --view 'wide' unknown \(allowed: front, all\)$" \
    "$SABOT" plot pareto "$F" --view wide --out "$T/far_bad"
check_run "... nothing written" no_files "$T/far_bad"
expect_2 "--view on another figure: exit 2" "sabot plot optimize: unknown option '--view'" \
    "$SABOT" plot optimize "$F" --view all --out "$T/far_bad"

# ---- bad folders: one located line, exit 2, nothing written ----
"$SABOT" plot pareto "$T/knee" --out "$T/keep" --format both
sum_keep=$(cat "$T/keep"/pareto.* | md5sum)
bad_copy() { rm -rf "$T/$1" && cp -r "$T/knee" "$T/$1" && rm -f "$T/$1"/pareto.svg "$T/$1"/pareto.png; }
bad_copy b1 && cut -d, -f1-4,6- "$T/knee/pareto.csv" >"$T/b1/pareto.csv"
expect_2 "a metric missing from pareto.csv" \
    "b1/pareto.csv: missing column 'contact_impulse_Ns' \(a metric named by .*b1/summary.json pareto.metrics\)" \
    "$SABOT" plot pareto "$T/b1" --out "$T/keep"
check_run "... nothing written, the earlier figures intact" bash -c \
    "[ \"\$(cat '$T/keep'/pareto.* | md5sum)\" = '$sum_keep' ] && [ ! -e '$T/b1/pareto.svg' ] && [ -z \"\$(find '$T/keep' -name '*.tmp.*')\" ]"
bad_copy b2 && cut -d, -f1-6,8- "$T/knee/history.csv" >"$T/b2/history.csv"
expect_2 "a metric missing from history.csv" "b2/history.csv: missing column 'contact_impulse_Ns'" \
    "$SABOT" plot pareto "$T/b2"
bad_copy b3 && printf 'design,contact_time_s\nconventional,0.001\n' >"$T/b3/baselines.csv"
expect_2 "a metric missing from baselines.csv" "b3/baselines.csv: missing column 'contact_impulse_Ns'" \
    "$SABOT" plot pareto "$T/b3"
bad_copy b4 && sed -i 's/"knee": 3/"knee": 9/' "$T/b4/summary.json"
expect_2 "a knee that is no point" "b4/summary.json: pareto.knee: 9 is not a point of .*b4/pareto.csv" \
    "$SABOT" plot pareto "$T/b4"
bad_copy b5 && sed -i 's/"metrics": \["contact_time_s", "contact_impulse_Ns"\]/"metrics": ["contact_time_s"]/' "$T/b5/summary.json"
expect_2 "one metric" "b5/summary.json: pareto.metrics: expected a list of 2 or 3 metric names" \
    "$SABOT" plot pareto "$T/b5"
bad_copy b6 && sed -i 's/"contact_impulse_Ns"\], "units"/"contact_time_s"], "units"/' "$T/b6/summary.json"
expect_2 "a metric named twice" "b6/summary.json: pareto.metrics: 'contact_time_s' named twice" \
    "$SABOT" plot pareto "$T/b6"
bad_copy b7 && sed -i 's/"reference": \[0.0013, 4.5\]/"reference": [0.0013]/' "$T/b7/summary.json"
expect_2 "a reference point of the wrong length" "b7/summary.json: pareto.reference: expected one finite number per metric" \
    "$SABOT" plot pareto "$T/b7"
bad_copy b8 && echo '{"pareto": {"metrics": ' >"$T/b8/summary.json"
expect_2 "summary.json not JSON" "b8/summary.json:[0-9]+: " "$SABOT" plot pareto "$T/b8"
bad_copy b9 && sed -i '3s/0.0004/fast/' "$T/b9/pareto.csv"
expect_2 "a value that is not a number" "b9/pareto.csv:3: column 'contact_time_s': 'fast'" \
    "$SABOT" plot pareto "$T/b9"
for b in b1 b2 b3 b4 b5 b6 b7 b8 b9; do
    no_files "$T/$b" || bad "$b: a figure was written"
done
ok "bad folders: no figure written"

finish
