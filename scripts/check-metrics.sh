#!/usr/bin/env bash
# check-metrics.sh: records or compares the metrics of every shipped design (designs/*.yaml) in
# every mode (cg, heel, contact), as `sabot run D --mode M --json` prints them.
#
#   scripts/check-metrics.sh record  DIR [SABOT]   writes DIR/<design>-<mode>.json
#   scripts/check-metrics.sh compare DIR [SABOT]   compares this build against DIR
#
# SABOT defaults to build/sabot. compare prints one line per design and mode with the largest
# relative difference and exits 1 when any metric differs by more than TOL (default 1e-3, the
# 0.1 % of issue #11) relative, |a - ref| / max(|ref|, floor), with the absolute floors of values
# that can be near zero: contact time 1 us, distances 1 mm, angles 0.01 deg, velocity 1 mm/s,
# impulse 1e-6 N s, force 1e-3 N. Mass properties, separation_reached, contact_point and
# in_contact_at_end must be equal. Depends on bash and jq.
set -euo pipefail

usage() {
    echo "usage: $0 record|compare DIR [SABOT]" >&2
    exit 2
}
[ $# -ge 2 ] || usage
action=$1
dir=$2
root=$(cd "$(dirname "$0")/.." && pwd)
sabot=${3:-$root/build/sabot}
tol=${TOL:-1e-3}
[ -x "$sabot" ] || { echo "$0: $sabot is not an executable" >&2; exit 2; }
modes="cg heel contact"

case $action in
record)
    mkdir -p "$dir"
    for f in "$root"/designs/*.yaml; do
        d=$(basename "$f" .yaml)
        for m in $modes; do
            "$sabot" run "$f" --mode "$m" --json >"$dir/$d-$m.json"
        done
    done
    echo "recorded $(ls "$dir"/*.json | wc -l) runs in $dir"
    ;;
compare)
    [ -d "$dir" ] || { echo "$0: no reference folder $dir" >&2; exit 2; }
    fails=0
    for f in "$root"/designs/*.yaml; do
        d=$(basename "$f" .yaml)
        for m in $modes; do
            ref="$dir/$d-$m.json"
            [ -f "$ref" ] || { echo "$d $m: no reference $ref" >&2; fails=$((fails + 1)); continue; }
            new=$("$sabot" run "$f" --mode "$m" --json)
            # the worst relative difference and its metric; "bad" when an exact field differs
            line=$(jq -rn --argjson a "$new" --slurpfile r "$ref" --argjson tol "$tol" '
                ($r[0]) as $b |
                {contact_time_s: 1e-6, contact_distance_m: 1e-3, separation_distance_m: 1e-3,
                 max_theta_deg: 1e-2, max_theta_to_separation_deg: 1e-2,
                 final_downrange_m: 1e-3, axial_velocity_lost_mps: 1e-3,
                 contact_impulse_Ns: 1e-6, peak_contact_force_N: 1e-3} as $floor |
                [$floor | keys[] | select($b[.] != null) |
                 {k: ., e: (((($a[.] // 0) - $b[.]) | fabs) / ([($b[.] | fabs), $floor[.]] | max))}]
                | max_by(.e) as $w |
                ([ "mass_kg", "Iyy_kg_m2", "x_cg_m", "r_cg_m", "separation_reached",
                   "contact_point", "in_contact_at_end" ] | map(select($a[.] != $b[.]))) as $x |
                "\($w.e)\t\($w.k)\t\(if ($x | length) > 0 then ($x | join(",")) else "-" end)\t\($b.rhs_evals)\t\($a.rhs_evals)"')
            IFS=$'\t' read -r err key exact rhs0 rhs1 <<<"$line"
            status=ok
            if [ "$exact" != "-" ]; then
                status="FAIL (differs: $exact)"
            elif awk -v e="$err" -v t="$tol" 'BEGIN { exit !(e > t) }'; then
                status=FAIL
            fi
            [ "$status" = ok ] || fails=$((fails + 1))
            printf '%-14s %-8s worst %-10.3g %-28s rhs %5s -> %5s: %s\n' "$d" "$m" "$err" "($key)" \
                "$rhs0" "$rhs1" "$status"
        done
    done
    [ "$fails" -eq 0 ] || { echo "$fails runs outside tolerance $tol" >&2; exit 1; }
    echo "every metric within $tol of $dir"
    ;;
*) usage ;;
esac
