#!/usr/bin/env bash
# cli_plot.sh: `sabot plot` on synthetic run, optimisation and Pareto folders, and on a shipped
# design: every figure exists, is non-empty, the SVG carries its axis labels and legend text,
# the PNG starts with the PNG signature, and every error exits 2 without leaving a file behind.
# usage: bash tests/cli_plot.sh /path/to/sabot /path/to/source
# (KEEP_PLOT_TMP=1 keeps the temporary folder, to look at the figures.)
set -u
SABOT=${1:?usage: cli_plot.sh SABOT SOURCE_DIR}
SRC=${2:?usage: cli_plot.sh SABOT SOURCE_DIR}
T=$(mktemp -d)
[ -n "${KEEP_PLOT_TMP:-}" ] && echo "keeping $T"
[ -n "${KEEP_PLOT_TMP:-}" ] || trap 'rm -rf "$T"' EXIT
# shellcheck source=tests/testlib.sh
. "$SRC/tests/testlib.sh"
lsan_font_caches "$T"

# own DIR COMMAND NAME...: DIR is a set of sabot's, as COMMAND writes it (its manifest)
own() {
    local d=$1 c=$2
    shift 2
    mkdir -p "$d"
    printf 'set %s\n' "$c" >"$d/.sabot-outputs"
    printf '%s\n' "$@" >>"$d/.sabot-outputs"
}

# ---- synthetic inputs ----
# run RUN_DIR DESIGN MODE K: a trajectory whose heel is below the projectile (clearance < 0)
# from 0.2 m to 2.3 m downrange, then rises; K scales the motion.
make_run() {
    mkdir -p "$1"
    awk -v k="$4" -v mode="$3" 'BEGIN {
        printf "t_s,downrange_m,x_m,z_m,theta_deg,u_mps,w_mps,q_degps,vx_mps,heel_clearance_m,"
        printf "front_clearance_m,min_clearance_m,Fx_N,Fz_N,My_Nm,regime,reflections"
        if (mode == "contact") printf ",contact_force_N"
        printf "\n"
        for (i = 0; i <= 120; i++) {
            s = 0.05 * i; t = s / 1020.0
            z = 0.0065 + 0.0004 * k * s * s
            th = 9.0 * k * s
            if (s < 0.2) h = 0.0; else if (s < 2.3) h = -0.0004 * sin(3.14159265 * (s - 0.2) / 2.1)
            else h = 0.0008 * k * (s - 2.3) * (s - 2.3)
            vx = -3.0 * k * s
            if (s < 0.2) r = "no-gap"; else if (s < 1.5) r = "attached"
            else if (s < 3.0) r = "mach-reflection"; else r = "detached"
            printf "%.9g,%.6g,%.6g,%.9g,%.6g,%.4g,%.4g,%.4g,%.6g,%.9g,%.9g,%.9g,1,2,0.01,%s,%d",
                   t, s, -0.001 * s, z, th, vx, 5 * k, 50 * k, vx, h, h + 0.001, h, r, i % 4
            if (mode == "contact") printf ",%.4g", (h < 0 ? -h * 1e6 : 0)
            printf "\n"
        }
    }' >"$1/trajectory.csv"
    printf '{"design": "%s", "mode": "%s", "contact_time_s": 0.00206, "separation_distance_m": %s}\n' \
        "$2" "$3" "$([ "$3" = heel ] && echo 3.1 || echo null)" >"$1/summary.json"
}
make_run "$T/run_conv" conventional cg 1.0
make_run "$T/run_lift" lift cg 1.6
make_run "$T/run_heel_c" conventional heel 0.6
make_run "$T/run_heel_l" lift heel 0.9
make_run "$T/run_contact" lift-hole contact 1.2
make_run "$T/run_tumble" lift contact 2.0 # pitches past 90 deg beyond 5 m

own "$T/opt" optimize history.csv summary.json
# rows 9, 18, 27, 36 infeasible designs (penalised), row 20 a kernel failure, every 7th ok row
# breaks a constraint (feasible 0) with an objective below every feasible one: the figure's
# best must be the feasible rows' best, as summary.json reports it
{
    echo "eval,objective,status,contact_time_s,geometry.scoop.position_mm,geometry.cavity.amplitude_mm,mass.petal_mass_kg,feasible"
    awk 'BEGIN { for (i = 1; i <= 40; i++) {
        p = 10 + 8 * sin(i * 0.7); a = 1.5 + sin(i * 1.3); m = 0.004 + 0.001 * cos(i);
        st = (i % 9 == 0) ? "infeasible" : (i == 20 ? "kernel-failure" : "ok")
        feas = (st == "ok" && i % 7 != 0) ? 1 : 0
        obj = (st == "ok") ? sprintf("%.6g", 1 + (p - 14)^2 / 20 + (a - 2)^2 + 10 / i) : (i == 18 ? "" : sprintf("%.6g", 8 + i / 10))
        if (st == "ok" && !feas) obj = sprintf("%.6g", 0.5 + i / 1000)
        printf "%d,%s,%s,0.001,%.6g,%.6g,%.6g,%d\n", i, obj, st, p, a, m, feas } }'
} >"$T/opt/history.csv"
feasible_best=$(awk -F, 'NR > 1 && $3 == "ok" && $8 == 1 && (m == "" || $2 + 0 < m + 0) { m = $2 } END { print m }' "$T/opt/history.csv")
cat >"$T/opt/summary.json" <<EOF
{"objective": $feasible_best, "feasible": true, "best": {"eval": 33, "objective": $feasible_best,
 "contact_time_s": 0.001, "geometry.scoop.position_mm": 14.1, "geometry.cavity.amplitude_mm": 2.05,
 "mass.petal_mass_kg": 0.0042}}
EOF

own "$T/par" pareto pareto.csv baselines.csv
cat >"$T/par/pareto.csv" <<'EOF'
contact_time_s,separation_distance_m,geometry.scoop.position_mm,objective
0.0021,1.2,10,0
0.0004,3.9,18,0
0.0011,2.1,14,0
0.0016,1.6,12,0
0.0002,,20,0
0.0007,2.8,16,0
EOF
cat >"$T/par/baselines.csv" <<'EOF'
design,contact_time_s,separation_distance_m
conventional,0.0023,2.4
lift,0.0009,3.1
lift-hole,0.0005,4.2
EOF

# ---- helpers ----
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
        bad "$name: exit $rc, expected 2"
        return
    fi
    if [ "$(wc -l <"$T/err.txt")" -ne 1 ] || ! grep -qE -- "$pat" "$T/err.txt"; then
        bad "$name: stderr '$(cat "$T/err.txt")' does not match '$pat' on one line"
        return
    fi
    ok "$name"
}

# ---- plot trajectory ----
O=$T/fig_traj
check_run "trajectory: exit 0" "$SABOT" plot trajectory "$T/run_conv" "$T/run_lift" --out "$O"
for f in cg_displacement pitch heel_clearance axial_velocity regime; do
    check_run "trajectory: $f.svg is an SVG" is_svg "$O/$f.svg"
    check_run "trajectory: $f.png is a PNG" is_png "$O/$f.png"
    check_run "trajectory: $f.svg has the x label and both legend entries" \
        svg_has "$O/$f.svg" "downrange distance (m)" "conventional, about CG" "lift, about CG"
    check_run "trajectory: $f.svg title names rotation about the CG" \
        svg_has "$O/$f.svg" "rotation about the CG"
done
check_run "trajectory: y labels with units" svg_has "$O/cg_displacement.svg" "CG radial displacement z - z0 (mm)"
check_run "trajectory: pitch label" svg_has "$O/pitch.svg" "pitch angle θ (deg)"
check_run "trajectory: clearance label, zero line, contact legend" svg_has "$O/heel_clearance.svg" \
    "heel radial clearance (mm)" "projectile surface (clearance 0)" \
    "conventional, about CG: interference"
check_run "trajectory: axial velocity label" svg_has "$O/axial_velocity.svg" \
    "axial velocity relative to the projectile vx (m/s)"
check_run "trajectory: regime names on the axis" svg_has "$O/regime.svg" "flow regime" no-gap \
    attached mach-reflection detached unstarted closed
check_run "trajectory: no temporaries left" [ -z "$(find "$O" -name '*.tmp.*')" ]

check_run "trajectory: every shaded interval named, the run's in mode cg interference" svg_has "$O/heel_clearance.svg" \
    "conventional, about CG: interference" "lift, about CG: interference"
check_run "trajectory: the close-up up to separation in mm" svg_has "$O/heel_clearance.svg" \
    "Close-up up to separation: the heel's penetration into the dart (mm)"
# the synthetic heels go 0.4 mm into the dart: the close-up's axis reads below -0.4 mm
check_run "trajectory: the close-up's ticks reach the 0.4 mm penetration" bash -c \
    "grep -o 'y ticks: [^;]*' '$O/heel_clearance.svg' | sed -n 2p | grep -qE -- '-0\.4|-0\.5'"
check_run "trajectory: mode cg interference dashed, in the legend" svg_has "$O/cg_displacement.svg" \
    "beyond validity: heel in the dart"
O=$T/fig_tumble
check_run "trajectory tumbling: exit 0" "$SABOT" plot trajectory "$T/run_tumble" --out "$O" --format svg
check_run "trajectory tumbling: past 90 deg dashed, in the legend; contact named" svg_has "$O/pitch.svg" \
    "beyond validity: tumbling, |θ| &gt; 90°"
check_run "trajectory contact: its interval named as contact" svg_has "$O/heel_clearance.svg" \
    "lift, contact: in contact"
check_run "trajectory: no interference entry without a mode cg run" bash -c "! grep -q 'heel in the dart' '$O/pitch.svg'"

# ---- --xlim / --ylim ----
O=$T/fig_lim
check_run "trajectory --xlim 0,2 --ylim -20,40: exit 0" "$SABOT" plot trajectory "$T/run_conv" --xlim 0,2 --ylim -20,40 --out "$O" --format svg
for f in cg_displacement pitch axial_velocity; do
    check_run "trajectory --xlim/--ylim: $f's ticks span the windows" bash -c \
        "grep -q 'x ticks: 0.0, 0.5, 1.0, 1.5, 2.0; y ticks: -20, -10, 0, 10, 20, 30, 40' '$O/$f.svg'"
done
check_run "trajectory --xlim: the regime figure's downrange window too" grep -q 'x ticks: 0.0, 0.5, 1.0, 1.5, 2.0;' "$O/regime.svg"
check_run "trajectory without limits: the data's window (0 to 6 m)" grep -q 'x ticks: 0, 1, 2, 3, 4, 5, 6;' "$T/fig_traj/pitch.svg"
for v in 3,1 2,2 a,1 1 1,2,3 nan,1 1,inf ,1; do
    expect_2 "trajectory --xlim '$v' refused" "--xlim '$v': (A must be below B|not two numbers A,B) \(allowed: A,B with A < B, downrange in m\)" \
        "$SABOT" plot trajectory "$T/run_conv" --xlim "$v" --out "$T/e_lim"
done
expect_2 "trajectory --ylim '5,-5' refused" "--ylim '5,-5': A must be below B .*mm, deg, m/s" \
    "$SABOT" plot trajectory "$T/run_conv" --ylim 5,-5 --out "$T/e_lim"
expect_2 "trajectory --ylim without a value" "--ylim needs a value" "$SABOT" plot trajectory "$T/run_conv" --out "$T/e_lim" --ylim
expect_2 "optimize --xlim refused" "--xlim applies to plot trajectory only" "$SABOT" plot optimize "$T/opt" --xlim 0,1
check_run "refused limits: nothing written" no_files "$T/e_lim"

O=$T/fig_heel
check_run "trajectory heel: --format svg exit 0" "$SABOT" plot trajectory "$T/run_heel_c" "$T/run_heel_l" --out "$O" --format svg
check_run "trajectory heel: labelled rotation about the heel" svg_has "$O/pitch.svg" \
    "rotation about the heel" "conventional, about heel" "lift, about heel"
check_run "trajectory heel: --format svg writes no PNG" [ ! -e "$O/pitch.png" ]

O=$T/fig_contact
check_run "trajectory contact: --format png exit 0" "$SABOT" plot trajectory "$T/run_contact" --out "$O" --format png
check_run "trajectory contact: PNG written" is_png "$O/heel_clearance.png"
check_run "trajectory contact: --format png writes no SVG" [ ! -e "$O/heel_clearance.svg" ]

O=$T/fig_dup
check_run "trajectory: two runs of one design" "$SABOT" plot trajectory "$T/run_conv" "$T/run_conv/" --out "$O" --format svg
check_run "trajectory: duplicate labels told apart by folder" svg_has "$O/pitch.svg" "conventional, about CG [run_conv]"

# ---- plot optimize ----
check_run "optimize: exit 0" "$SABOT" plot optimize "$T/opt"
for f in convergence variables; do
    check_run "optimize: $f.svg" is_svg "$T/opt/$f.svg"
    check_run "optimize: $f.png" is_png "$T/opt/$f.png"
done
check_run "optimize: convergence labels and legend, each kind of row counted" \
    svg_has "$T/opt/convergence.svg" evaluation "objective (-)" "feasible: 30" \
    "constraint violated (status ok, feasible 0): 5" "infeasible design (status infeasible): 4, along the top" \
    "failed (status kernel-failure): 1, along the top" "best so far over the feasible evaluations"
ok_best=$(awk -F, 'NR > 1 && $3 == "ok" && (m == "" || $2 + 0 < m + 0) { m = $2 } END { print m }' "$T/opt/history.csv")
summary_best=$(jq -r .objective "$T/opt/summary.json")
title_best=$(grep -o '<title>Convergence (minimisation): best feasible objective [^<]*' "$T/opt/convergence.svg" | awk '{ print $NF }')
check_run "optimize: a violating row ($ok_best) beats the feasible best ($summary_best): the case is real" \
    awk -v a="$ok_best" -v b="$summary_best" 'BEGIN { exit !(a + 0 < b + 0) }'
check_run "optimize: the title's best ($title_best) is summary.json's feasible best ($summary_best)" \
    awk -v a="$title_best" -v b="$summary_best" 'BEGIN { d = a - b; exit !(a != "" && (d < 0 ? -d : d) <= 1e-6 * b) }'
best_eval=$(awk -F, -v b="$summary_best" 'NR > 1 && $3 == "ok" && $8 == 1 && $2 + 0 == b + 0 { print $1; exit }' "$T/opt/history.csv")
check_run "optimize: the best design starred at its evaluation ($best_eval)" \
    svg_has "$T/opt/convergence.svg" "best design (evaluation $best_eval)"
check_run "optimize: variables in their display units, the kinds of rows told apart" \
    svg_has "$T/opt/variables.svg" "geometry.scoop.position_mm (mm)" "mass.petal_mass_kg (shown in g)" \
    "constraint violated (status ok, feasible 0): 5" "infeasible design (status infeasible): 4"
h_old=$T/opt_nofeas
own "$h_old" optimize history.csv summary.json && cut -d, -f1-7 "$T/opt/history.csv" >"$h_old/history.csv" && cp "$T/opt/summary.json" "$h_old/"
check_run "optimize: a history without the feasible column (older sabot): exit 0" "$SABOT" plot optimize "$h_old" --format svg
check_run "optimize: without the column every ok row counts as feasible" \
    svg_has "$h_old/convergence.svg" "best feasible objective $ok_best" "feasible: 35"
check_run "optimize: one panel per variable, metrics are not variables" svg_has "$T/opt/variables.svg" \
    geometry.scoop.position_mm geometry.cavity.amplitude_mm mass.petal_mass_kg "best design"
check_run "optimize: contact_time_s is not a variable panel" bash -c "! grep -q 'contact_time_s' '$T/opt/variables.svg'"
# a baseline row whose petal mass is 0 (unset: the base design's mass comes from its geometry)
# is no value of the key: not drawn at 0 g, and the panel says so
h_un=$T/opt_unset
own "$h_un" optimize history.csv summary.json && cp "$T/opt/summary.json" "$h_un/" &&
    { head -1 "$T/opt/history.csv"; echo "0,2.5,ok,0.001,12,1.5,0,1"; tail -n +2 "$T/opt/history.csv"; } >"$h_un/history.csv"
check_run "optimize: an unset petal mass (0) is not drawn and the panel says so" \
    bash -c "'$SABOT' plot optimize '$h_un' --format svg && grep -q 'mass.petal_mass_kg (shown in g); 1 row unset, not drawn' '$h_un/variables.svg'"
check_run "optimize: --out elsewhere" "$SABOT" plot optimize "$T/opt" --out "$T/opt_out" --format svg
check_run "optimize: --out folder used" is_svg "$T/opt_out/variables.svg"

# ---- plot pareto ----
check_run "pareto: exit 0" "$SABOT" plot pareto "$T/par"
check_run "pareto: SVG" is_svg "$T/par/pareto.svg"
check_run "pareto: PNG" is_png "$T/par/pareto.png"
check_run "pareto: labels, legend, baselines" svg_has "$T/par/pareto.svg" "contact time (ms)" \
    "separation distance (m)" "Pareto front (5 designs)" "baseline design" conventional lift-hole \
    "not shown, separation distance not reached: 1 front row"
own "$T/par3" pareto pareto.csv baselines.csv && cp "$T/par/pareto.csv" "$T/par3/"
printf 'design,contact_time_s,separation_distance_m\r\n"lift, ""v2""",0.0009,3.1\r\n\r\nplain,0.001,null\r\n' >"$T/par3/baselines.csv"
check_run "pareto: quoted fields and CRLF in baselines.csv" "$SABOT" plot pareto "$T/par3" --format svg
check_run "pareto: quoted design name read whole" svg_has "$T/par3/pareto.svg" 'lift, &quot;v2&quot;' \
    "1 baseline"
own "$T/par2" pareto pareto.csv && cp "$T/par/pareto.csv" "$T/par2/"
check_run "pareto: without baselines" "$SABOT" plot pareto "$T/par2" --format png
check_run "pareto: without baselines PNG" is_png "$T/par2/pareto.png"

# ---- plot design ----
D=$SRC/designs/conventional.yaml
check_run "design: exit 0" "$SABOT" plot design "$D" --out "$T/fig_design"
check_run "design: files named after the design" bash -c \
    "[ \"\$(ls '$T/fig_design' | grep -v '^\.' | tr '\n' ' ')\" = 'conventional-design.png conventional-design.svg conventional-launch.png conventional-launch.svg ' ]"
check_run "design: SVG" is_svg "$T/fig_design/conventional-design.svg"
check_run "design: PNG" is_png "$T/fig_design/conventional-design.png"
check_run "design: axes in mm, face kinds, CG and heel" svg_has "$T/fig_design/conventional-design.svg" \
    "rearward from the leading edge (mm)" "r, radius (mm)" "chamber face" "exposed face" \
    "windward inner face" "centre of gravity (CG)" "heel" "bore R_b" "projectile surface r_p"
check_run "design: mass, I_yy and lengths in g, kg mm², mm, plain numbers" svg_has "$T/fig_design/conventional-design.svg" \
    "mass 17.9 g, I_yy 2.97 kg mm², r_p 4.00 mm, R_b 12.5 mm, L 45.0 mm"
check_run "design: the launch figure's dart mass in g, setback in km/s²" svg_has "$T/fig_design/conventional-launch.svg" \
    "dart 191 g" "km/s² (71558 × g)"
for n in lift lift-hole; do
    check_run "design $n: exit 0" "$SABOT" plot design "$SRC/designs/$n.yaml" --out "$T/fig_$n" --format svg
    check_run "design $n: SVG" is_svg "$T/fig_$n/$n-design.svg"
done
check_run "design lift-hole: cavity, vented face and web" svg_has "$T/fig_lift-hole/lift-hole-design.svg" \
    "cavity d = h sin" "vented face" "web ("
mkdir -p "$T/odd" && sed 's/^name: .*/name: "my design\/v2"/' "$SRC/designs/lift.yaml" >"$T/odd/odd.yaml"
check_run "design: a name with a slash and a space is written safely" bash -c \
    "'$SABOT' plot design '$T/odd/odd.yaml' --out '$T/fig_odd' --format svg && [ -s '$T/fig_odd/my_design_v2-design.svg' ]"
mkdir -p "$T/bad_design"
printf 'name: broken\ngeometry: {projectile_radius_mm: -4}\n' >"$T/bad_design/broken.yaml"
expect_2 "design: invalid design file" "broken.yaml" "$SABOT" plot design "$T/bad_design/broken.yaml" --out "$T/e_design"
check_run "design: invalid design leaves no file" no_files "$T/e_design"
expect_2 "design: missing design file" "nope.yaml" "$SABOT" plot design "$T/nope.yaml" --out "$T/e_design"
expect_2 "design: missing --out" "--out" "$SABOT" plot design "$D"

# ---- errors: exit 2, one line naming the file and what is missing, no file left ----
"$SABOT" plot >/dev/null 2>&1
check_run "no subcommand: exit 2" [ $? -eq 2 ]
expect_2 "unknown subcommand" "unknown subcommand 'trajectroy'" "$SABOT" plot trajectroy "$T/run_conv" --out "$T/e1"
expect_2 "unknown option" "unknown option '--colour'" "$SABOT" plot trajectory "$T/run_conv" --out "$T/e1" --colour red
expect_2 "bad --format" "--format 'jpg'" "$SABOT" plot trajectory "$T/run_conv" --out "$T/e1" --format jpg
expect_2 "--out without value" "--out needs a value" "$SABOT" plot trajectory "$T/run_conv" --out
expect_2 "missing run folder" "nowhere: no such run folder" "$SABOT" plot trajectory "$T/run_conv" "$T/nowhere" --out "$T/e1"
check_run "missing run folder: no figure" no_files "$T/e1"

mkdir -p "$T/r_nosum" && cp "$T/run_conv/trajectory.csv" "$T/r_nosum/"
expect_2 "missing summary.json" "r_nosum/summary.json: no such file" "$SABOT" plot trajectory "$T/run_conv" "$T/r_nosum" --out "$T/e2"
check_run "missing summary.json: no figure" no_files "$T/e2"

mkdir -p "$T/r_nocol" && cp "$T/run_conv/summary.json" "$T/r_nocol/"
cut -d, -f1-9,11- "$T/run_conv/trajectory.csv" >"$T/r_nocol/trajectory.csv"
expect_2 "missing column" "r_nocol/trajectory.csv: missing column 'heel_clearance_m'" "$SABOT" plot trajectory "$T/run_conv" "$T/r_nocol" --out "$T/e3"
check_run "missing column: no figure" no_files "$T/e3"

mkdir -p "$T/r_empty" && cp "$T/run_conv/summary.json" "$T/r_empty/"
head -1 "$T/run_conv/trajectory.csv" >"$T/r_empty/trajectory.csv"
expect_2 "empty trajectory" "r_empty/trajectory.csv: no data rows" "$SABOT" plot trajectory "$T/r_empty" --out "$T/e4"
check_run "empty trajectory: no figure" no_files "$T/e4"

mkdir -p "$T/r_badnum" && cp "$T/run_conv/summary.json" "$T/r_badnum/"
sed '5s/^\([^,]*\),[^,]*,/\1,oops,/' "$T/run_conv/trajectory.csv" >"$T/r_badnum/trajectory.csv"
expect_2 "non-numeric value" "trajectory.csv:5: column 'downrange_m': 'oops'" "$SABOT" plot trajectory "$T/r_badnum" --out "$T/e5"

mkdir -p "$T/r_badreg" && cp "$T/run_conv/summary.json" "$T/r_badreg/"
sed '7s/attached/sideways/;7s/no-gap/sideways/' "$T/run_conv/trajectory.csv" >"$T/r_badreg/trajectory.csv"
expect_2 "unknown regime" "'sideways' is not a regime" "$SABOT" plot trajectory "$T/r_badreg" --out "$T/e5"

mkdir -p "$T/r_badmode" && cp "$T/run_conv/trajectory.csv" "$T/r_badmode/"
echo '{"design": "x", "mode": "spin"}' >"$T/r_badmode/summary.json"
expect_2 "unknown mode" "mode 'spin' unknown" "$SABOT" plot trajectory "$T/r_badmode" --out "$T/e5"
check_run "bad inputs: no figure" no_files "$T/e5"

"$SABOT" plot trajectory "$T/run_conv" --out "$T/e_keep" --format svg
sum_keep=$(cat "$T/e_keep"/* | md5sum)
expect_2 "error keeps an earlier figure untouched" "no such run folder" "$SABOT" plot trajectory "$T/nowhere" --out "$T/e_keep"
check_run "earlier figures untouched" [ "$(cat "$T/e_keep"/* | md5sum)" = "$sum_keep" ]

echo x >"$T/afile"
expect_2 "--out under a file" "afile/figs: (cannot create folder|not a folder)" "$SABOT" plot trajectory "$T/run_conv" --out "$T/afile/figs"
mkdir -p "$T/ro" && chmod 555 "$T/ro"
if [ "$(id -u)" -ne 0 ]; then
    expect_2 "unwritable --out" "cannot write" "$SABOT" plot trajectory "$T/run_conv" --out "$T/ro"
    check_run "unwritable --out: no file" no_files "$T/ro"
fi

expect_2 "optimize: missing folder" "nope: no such folder" "$SABOT" plot optimize "$T/nope"
own "$T/o1" optimize history.csv summary.json && cp "$T/opt/summary.json" "$T/o1/"
expect_2 "optimize: missing history.csv" "o1/history.csv: no such file" "$SABOT" plot optimize "$T/o1"
cut -d, -f1,3- "$T/opt/history.csv" >"$T/o1/history.csv"
expect_2 "optimize: missing objective column" "o1/history.csv: missing column 'objective'" "$SABOT" plot optimize "$T/o1"
cut -d, -f1-5,7 "$T/opt/history.csv" >"$T/o1/history.csv"
expect_2 "optimize: missing variable column" "missing column 'geometry.cavity.amplitude_mm'" "$SABOT" plot optimize "$T/o1"
head -1 "$T/opt/history.csv" >"$T/o1/history.csv"
expect_2 "optimize: empty history" "o1/history.csv: no data rows" "$SABOT" plot optimize "$T/o1"
cp "$T/opt/history.csv" "$T/o1/" && echo '{"objective": 1}' >"$T/o1/summary.json"
expect_2 "optimize: no best object" "o1/summary.json: missing object 'best'" "$SABOT" plot optimize "$T/o1"
rm "$T/o1/summary.json"
expect_2 "optimize: missing summary.json" "o1/summary.json: no such file" "$SABOT" plot optimize "$T/o1"
check_run "optimize errors: no figure" no_files "$T/o1"

expect_2 "pareto: missing folder" "nope: no such folder" "$SABOT" plot pareto "$T/nope"
own "$T/p1" pareto pareto.csv baselines.csv
expect_2 "pareto: missing pareto.csv" "p1/pareto.csv: no such file" "$SABOT" plot pareto "$T/p1"
printf 'contact_time_s,objective\n0.001,1\n' >"$T/p1/pareto.csv"
expect_2 "pareto: missing column" "p1/pareto.csv: missing column 'separation_distance_m'" "$SABOT" plot pareto "$T/p1"
printf 'contact_time_s,separation_distance_m\n' >"$T/p1/pareto.csv"
expect_2 "pareto: empty" "p1/pareto.csv: no data rows" "$SABOT" plot pareto "$T/p1"
cp "$T/par/pareto.csv" "$T/p1/" && printf 'contact_time_s,separation_distance_m\n0.001,2\n' >"$T/p1/baselines.csv"
expect_2 "pareto: baselines without design column" "p1/baselines.csv: missing column 'design'" "$SABOT" plot pareto "$T/p1"
check_run "pareto errors: no figure" no_files "$T/p1"

# ---- hostile inputs: each one located line, exit 2, nothing written ----
hostile() { # hostile NAME PATTERN: run folder $T/h_NAME (a copy of run_conv changed by the caller)
    expect_2 "hostile $1" "$2" timeout 60 "$SABOT" plot trajectory "$T/h_$1" --out "$T/hf_$1"
    check_run "hostile $1: no folder, nothing beside" bash -c "[ ! -e '$T/hf_$1' ] && [ -z \"\$(ls -A '$T' | grep '^\.hf_')\" ]"
}
mk_h() { mkdir -p "$T/h_$1" && cp "$T/run_conv/summary.json" "$T/h_$1/"; }
mk_h cut && head -c 5000 "$T/run_conv/trajectory.csv" >"$T/h_cut/trajectory.csv"
hostile cut "h_cut/trajectory.csv:[0-9]+: [0-9]+ fields where the header has 17"
mk_h binary && head -c 3000 /dev/urandom | tr -d ',\n' | sed 's/^/x,/' >"$T/h_binary/trajectory.csv"
hostile binary "h_binary/trajectory.csv"
mk_h fifo && mkfifo "$T/h_fifo/trajectory.csv"
hostile fifo "h_fifo/trajectory.csv: error: not a regular file"
mk_h huge && truncate -s 70M "$T/h_huge/trajectory.csv"
hostile huge "h_huge/trajectory.csv: error: file too large"
mk_h zero && ln -s /dev/zero "$T/h_zero/trajectory.csv"
hostile zero "h_zero/trajectory.csv: error: not a regular file"
mkdir -p "$T/h_sumdir/summary.json" && cp "$T/run_conv/trajectory.csv" "$T/h_sumdir/"
hostile sumdir "h_sumdir/summary.json: error: is a folder"
mk_h nul && { head -3 "$T/run_conv/trajectory.csv"; printf '1,2\0,3\n'; } >"$T/h_nul/trajectory.csv"
hostile nul "h_nul/trajectory.csv:4: "
# without its cairo drivers PLplot asks for a device on standard input and exits: refused first
PLPLOT_DRV_DIR=$T/nowhere "$SABOT" plot trajectory "$T/run_conv" --out "$T/nodrv" </dev/null >"$T/out.txt" 2>"$T/err.txt"
rc=$?
check_run "no PLplot drivers: exit 1 ($rc), said, nothing on stdout, nothing written or left beside" bash -c \
    "[ $rc -eq 1 ] && grep -q 'PLplot has no svgcairo driver' '$T/err.txt' && [ ! -s '$T/out.txt' ] && [ ! -e '$T/nodrv' ] && [ -z \"\$(ls -A '$T' | grep '^\.nodrv')\" ]"
mkdir -p "$T/userdir" && echo mine >"$T/userdir/lift.yaml" && ln -s "$T/userdir" "$T/userlink"
expect_2 "--out through a symbolic link to the user's folder: refused" "holds files that sabot did not write: 'lift.yaml'" \
    "$SABOT" plot trajectory "$T/run_conv" --out "$T/userlink"
expect_2 "--out a design file" "is a file, not a folder" "$SABOT" plot trajectory "$T/run_conv" --out "$T/userdir/lift.yaml"
mkdir -p "$T/runs" && cp -r "$T/run_conv" "$T/run_lift" "$T/runs/"
expect_2 "--out the folder holding the input runs, with --force: refused (it cannot carry them over)" \
    "runs/run_(conv|lift): a folder that sabot did not write" \
    "$SABOT" plot trajectory "$T/runs/run_conv" --out "$T/runs" --force
check_run "the input runs untouched" [ -s "$T/runs/run_conv/trajectory.csv" ]

# ---- the output folder's rules (core/outset.h): a set of sabot's, added to ----
R=$T/real_run
"$SABOT" run "$SRC/designs/lift.yaml" --out "$R" >/dev/null
check_run "into a run's folder: exit 0" "$SABOT" plot trajectory "$R" --out "$R" --format svg
check_run "into a run's folder: the set keeps the run's files and its command" \
    grep -qx 'set run' "$R/.sabot-outputs"
check_run "into a run's folder: the figures join its set" bash -c \
    "grep -qx trajectory.csv '$R/.sabot-outputs' && grep -qx pitch.svg '$R/.sabot-outputs'"
ino=$(stat -c %i "$R/trajectory.csv")
check_run "again, PNG: exit 0 and the SVG figures stay" bash -c \
    "'$SABOT' plot trajectory '$R' --out '$R' --format png && [ -s '$R/pitch.svg' ] && [ -s '$R/pitch.png' ]"
check_run "the run's files carried over (same inode)" [ "$(stat -c %i "$R/trajectory.csv")" = "$ino" ]
check_run "run --force replaces the set, figures included" bash -c \
    "'$SABOT' run '$SRC/designs/lift.yaml' --out '$R' --force >/dev/null && [ ! -e '$R/pitch.svg' ]"
mkdir -p "$T/designs_copy" && cp "$SRC/designs/lift.yaml" "$T/designs_copy/"
expect_2 "into a folder of the user's files: refused" "designs_copy holds files that sabot did not write: 'lift.yaml'" \
    "$SABOT" plot design "$SRC/designs/lift.yaml" --out "$T/designs_copy"
check_run "refused: nothing written" no_files "$T/designs_copy"
ino=$(stat -c %i "$T/designs_copy/lift.yaml")
check_run "with --force: written beside them" "$SABOT" plot design "$SRC/designs/lift.yaml" --out "$T/designs_copy" --force --format svg
check_run "with --force: the user's file left alone (same inode)" [ "$(stat -c %i "$T/designs_copy/lift.yaml")" = "$ino" ]
check_run "with --force: the figure is sabot's" grep -qx lift-design.svg "$T/designs_copy/.sabot-outputs"
mkdir -p "$T/theirs" && echo mine >"$T/theirs/pitch.svg"
expect_2 "--force never replaces a user's file of a figure's name" "theirs/pitch.svg: not sabot's" \
    "$SABOT" plot trajectory "$T/run_conv" --out "$T/theirs" --force
check_run "the user's pitch.svg untouched" [ "$(cat "$T/theirs/pitch.svg")" = mine ]
own "$T/camp" campaign study1 campaign.csv
mkdir -p "$T/camp/study1" && cp "$T/opt/history.csv" "$T/opt/summary.json" "$T/camp/study1/"
check_run "into a campaign's study folder (no manifest of its own): exit 0" \
    "$SABOT" plot optimize "$T/camp/study1" --format svg
check_run "the study folder's files are kept and listed" bash -c \
    "[ -s '$T/camp/study1/history.csv' ] && grep -qx history.csv '$T/camp/study1/.sabot-outputs'"
check_run "nothing left beside the folders" [ -z "$(find "$T" -name '.*sabot-new*' -o -name '.*sabot-old*' -o -name '*.tmp.*')" ]

# ---- a failed write: a full disk ----
# Each figure is rendered into memory and written with write(2) and fsync: a failed write names
# the file and the reason, exit 1, and the figures of the folder are the old ones.
F=$T/full
"$SABOT" plot pareto "$T/par" --out "$F" --format both
sum_full=$(cat "$F"/pareto.* | md5sum)
if command -v strace >/dev/null && strace -f -o /dev/null true 2>/dev/null; then
    noleak="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" # LeakSanitizer fails under ptrace
    nw=$(ASAN_OPTIONS=$noleak strace -f -c -e trace=write -o "$T/strace.txt" "$SABOT" plot pareto "$T/par" --out "$T/full_probe" >/dev/null 2>&1
        awk '$NF == "write" { print $4 }' "$T/strace.txt")
    echo "plot pareto: ${nw:-?} write calls"
    # a kill while figures are added to a run's set: at the link carrying the run's files in,
    # at the swap (both: the old set), at the removal of the old set's folder (the new one)
    K=$T/kill_run
    "$SABOT" run "$SRC/designs/lift.yaml" --out "$K" >/dev/null
    "$SABOT" plot trajectory "$K" --out "$K" --format svg
    old_names=$(ls -A "$K" | sort | tr '\n' ' ')
    old_sum=$(cat "$K"/*.svg | md5sum)
    for inj in link:1 renameat2:1 rmdir:1; do
        (ASAN_OPTIONS=$noleak strace -f -o /dev/null -e inject="${inj%:*}":signal=SIGKILL:when="${inj#*:}" \
            "$SABOT" plot trajectory "$K" --out "$K" --format both >/dev/null 2>&1
            echo $? >"$T/rc") 2>/dev/null
        rc=$(cat "$T/rc")
        if [ "${inj%:*}" = rmdir ]; then
            check_run "plot killed at ${inj%:*} no. ${inj#*:} (exit $rc): the new set, PNGs too" \
                bash -c "[ $rc -eq 137 ] && [ -s '$K/pitch.png' ] && [ -s '$K/trajectory.csv' ]"
        else
            check_run "plot killed at ${inj%:*} no. ${inj#*:} (exit $rc): the old set, byte for byte" \
                bash -c "[ $rc -eq 137 ] && [ \"\$(ls -A '$K' | sort | tr '\n' ' ')\" = '$old_names' ] && [ \"\$(cat '$K'/*.svg | md5sum)\" = '$old_sum' ]"
        fi
        "$SABOT" plot trajectory "$K" --out "$K" --format svg
        check_run "... and the next plot leaves nothing beside" [ -z "$(ls -A "$T" | grep '^\.kill_run\.')" ]
    done
    for n in 1 2 3 $((nw / 2)) $((nw - 1)) "$nw"; do
        ASAN_OPTIONS=$noleak strace -f -o /dev/null -e inject=write:error=ENOSPC:when="$n" \
            "$SABOT" plot pareto "$T/par" --out "$F" >"$T/out.txt" 2>"$T/err.txt"
        rc=$?
        # a write of sabot's fails with the file's name and the reason, one of the cairo
        # driver's with the file's name and what is wrong with the figure; PLplot itself,
        # failing a write of its own, exits with its own message
        if [ $rc -eq 0 ]; then
            check_run "ENOSPC at write $n: a whole new set" bash -c "cmp -s '$F/pareto.png' '$T/full_probe/pareto.png'"
        else
            check_run "ENOSPC at write $n: exit $rc (2 when the folder cannot be set up), naming the file and the reason" bash -c \
                "[ $rc -eq 1 ] || [ $rc -eq 2 ] && grep -qE 'full(/pareto\.(svg|png)|/\.sabot-outputs)?: cannot write.*: .*(No space left on device|not a whole|is empty)|PLPLOT ERROR' '$T/err.txt'"
            check_run "ENOSPC at write $n: the old figures intact" [ "$(cat "$F"/pareto.* | md5sum)" = "$sum_full" ]
        fi
    done
else
    echo "strace missing or not allowed to trace: the injected ENOSPC cases are skipped"
fi
# a 128 KiB tmpfs holds the PNG (40 kB) but not the SVG (114 kB) beside it
if [ "$(id -u)" -eq 0 ] && mkdir -p "$T/small" && mount -t tmpfs -o size=128k tmpfs "$T/small" 2>/dev/null; then
    trap 'umount "$T/small" 2>/dev/null; rm -rf "$T"' EXIT
    "$SABOT" plot pareto "$T/par" --out "$T/small/figs" --format png
    sum_small=$(md5sum <"$T/small/figs/pareto.png")
    "$SABOT" plot pareto "$T/par" --out "$T/small/figs" --format both >"$T/out.txt" 2>"$T/err.txt"
    rc=$?
    check_run "a full 128 KiB tmpfs: exit 1 ($rc), one line naming the figure and ENOSPC" bash -c \
        "[ $rc -eq 1 ] && [ \$(wc -l <'$T/err.txt') -eq 1 ] && grep -q 'small/figs/pareto\.svg: cannot write: No space left on device' '$T/err.txt'"
    check_run "a full tmpfs: the old figure intact, no SVG" bash -c \
        "[ \"\$(md5sum <'$T/small/figs/pareto.png')\" = '$sum_small' ] && [ ! -e '$T/small/figs/pareto.svg' ]"
    check_run "a full tmpfs: nothing left beside" [ "$(ls -A "$T/small")" = figs ]
    umount "$T/small"
else
    echo "not root or no tmpfs: the full-tmpfs case is skipped"
fi

# every figure the test drew: no exponent in its text (titles, labels, legends, ticks)
nsvg=$(find "$T" -name '*.svg' | wc -l)
check_run "no '(x10^k)' nor e+NN in the text of any of the $nsvg SVGs" bash -c \
    "! find '$T' -name '*.svg' -exec sed -n '/<title>/,/<\/desc>/p' {} + | grep -E 'x10|10\^|[0-9]e[-+][0-9]'"
check_run "every figure records its tick labels" bash -c \
    "[ -z \"\$(find '$T' -name '*.svg' ! -name '*.tmp.*' ! -path '*/theirs/*' -exec grep -L 'ticks: ' {} +)\" ]"

check_run "plot --help exits 0" bash -c "'$SABOT' plot --help >/dev/null"
check_run "plot --help names the subcommands" bash -c "'$SABOT' plot --help | grep -q 'plot pareto DIR'"

finish
