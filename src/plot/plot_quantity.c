/* plot_quantity.c: how a figure shows a metric (plot.h sb_plot_quantity_of): the one table
 * from a metric's name to its axis label, the engineering unit a design review reads it in,
 * the factor from the SI value in the files, and the smallest span worth an axis; names
 * decorated as the objective's metric namespace has them (petalK.METRIC, OUTPUT.mean / .sd /
 * .p95 / .mean_plus_k_sigma, METRIC@CASE) are taken apart first. Depends on plot.h only. */
#include "sabot/plot.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* One row: a metric's name, or "*SUFFIX" for any name ending in SUFFIX (the unit suffix of
 * the project's names: a metric the table does not list is still shown in its unit). The
 * first row that matches is taken: exact names come first, longer suffixes before shorter. */
typedef struct quantity_row {
    const char *name;
    const char *label; /* NULL in a suffix row: the name without the suffix, '_' read as ' ' */
    const char *unit;  /* display unit; "" dimensionless */
    double factor;     /* display value per SI value */
    double min_span;   /* display units */
    int nonnegative;
} quantity_row;

#define MS_PER_S 1e3
#define MM_PER_M 1e3
#define G_PER_KG 1e3
#define KG_MM2_PER_KG_M2 1e6
#define MM_MS_PER_M_S 1e6
#define KM_PER_M 1e-3

static const quantity_row rows[] = {
    /* run metrics (kernel.h sb_metric_names) */
    {"contact_time_s", "contact time", "ms", MS_PER_S, 0.2, 1},
    {"contact_distance_m", "contact distance", "m", 1.0, 0.05, 1},
    {"separation_distance_m", "separation distance", "m", 1.0, 0.05, 1},
    {"separation_time_s", "separation time", "ms", MS_PER_S, 0.1, 1},
    {"max_theta_deg", "maximum pitch", "deg", 1.0, 1.0, 0},
    {"max_theta_to_separation_deg", "pitch reached at separation", "deg", 1.0, 0.5, 0},
    {"final_downrange_m", "final downrange distance", "m", 1.0, 0.1, 1},
    {"axial_velocity_lost_mps", "axial velocity lost", "m/s", 1.0, 1.0, 0},
    {"contact_impulse_Ns", "contact impulse", "N s", 1.0, 0.1, 1},
    {"peak_contact_force_N", "peak contact force", "N", 1.0, 10.0, 1},
    {"penetration_integral_m_s", "penetration integral", "mm ms", MM_MS_PER_M_S, 1e-3, 1},
    {"min_contact_clearance_m", "minimum clearance in contact", "mm", MM_PER_M, 0.1, 0},
    {"min_clearance_after_separation_m", "minimum clearance after separation", "mm", MM_PER_M, 1.0,
     0},
    {"reapproach_distance_m", "re-approach distance", "m", 1.0, 0.1, 1},
    {"approaching_at_end", "approaching at the end (0 or 1)", "", 1.0, 1.0, 1},
    {"mass_kg", "petal mass", "g", G_PER_KG, 0.5, 1},
    {"Iyy_kg_m2", "pitch moment of inertia I_yy", "kg mm²", KG_MM2_PER_KG_M2, 0.05, 1},
    {"x_cg_m", "CG axial position x_cg", "mm", MM_PER_M, 0.5, 0},
    {"r_cg_m", "CG radius r_cg", "mm", MM_PER_M, 0.2, 0},
    /* launch loads (launch.h) */
    {"groove_shear_margin", "groove shear margin", "", 1.0, 0.05, 0},
    {"wall_stress_margin", "wall stress margin", "", 1.0, 0.05, 0},
    {"strength_margin", "strength margin", "", 1.0, 0.05, 0},
    {"strength_governing", "governing check (0 groove shear, 1 wall stress)", "", 1.0, 1.0, 1},
    {"strength_station_m", "governing strength station", "mm", MM_PER_M, 1.0, 0},
    {"groove_shear_MPa", "groove shear stress", "MPa", 1.0, 10.0, 1},
    {"wall_stress_MPa", "wall stress", "MPa", 1.0, 10.0, 0},
    {"setback_mps2", "setback acceleration", "km/s²", KM_PER_M, 10.0, 1},
    {"setback_g", "setback acceleration", "g", 1.0, 1000.0, 1},
    /* discard outputs (robust.h sb_discard_metric_names) */
    {"dart_impulse_Ns", "dart lateral impulse", "N s", 1.0, 0.01, 1},
    {"dart_impulse_az0_Ns", "dart impulse at azimuth 0°", "N s", 1.0, 0.01, 0},
    {"dart_impulse_az90_Ns", "dart impulse at azimuth 90°", "N s", 1.0, 0.01, 0},
    {"dart_impulse_azimuth_deg", "dart impulse azimuth", "deg", 1.0, 5.0, 0},
    {"dart_contact_impulse_Ns", "dart impulse from contact", "N s", 1.0, 0.01, 0},
    {"dart_gap_impulse_Ns", "dart impulse from gap pressure", "N s", 1.0, 0.01, 0},
    {"dart_asymmetry", "dart load asymmetry", "", 1.0, 0.05, 1},
    {"dart_peak_force_N", "dart peak lateral force", "N", 1.0, 10.0, 1},
    {"dart_peak_force_time_s", "time of the dart's peak force", "ms", MS_PER_S, 0.1, 1},
    {"dart_kick_mps", "dart lateral kick", "m/s", 1.0, 0.01, 1},
    {"dart_kick_angle_mrad", "dart kick angle", "mrad", 1.0, 0.01, 1},
    {"sabot_contact_time_s", "sabot contact time (longest petal)", "ms", MS_PER_S, 0.2, 1},
    {"sabot_separation_distance_m", "sabot separation distance (last petal)", "m", 1.0, 0.05, 1},
    {"sabot_strength_margin", "sabot strength margin (weakest petal)", "", 1.0, 0.05, 0},
    /* any other name, by its unit suffix */
    {"*_kg_m2", NULL, "kg mm²", KG_MM2_PER_KG_M2, 0.05, 0},
    {"*_m_s", NULL, "mm ms", MM_MS_PER_M_S, 1e-3, 0},
    {"*_mps2", NULL, "km/s²", KM_PER_M, 10.0, 0},
    {"*_mps", NULL, "m/s", 1.0, 1.0, 0},
    {"*_Ns", NULL, "N s", 1.0, 0.01, 0},
    {"*_N", NULL, "N", 1.0, 10.0, 0},
    {"*_MPa", NULL, "MPa", 1.0, 10.0, 0},
    {"*_mrad", NULL, "mrad", 1.0, 0.01, 0},
    {"*_deg", NULL, "deg", 1.0, 1.0, 0},
    {"*_kg", NULL, "g", G_PER_KG, 0.5, 0},
    {"*_s", NULL, "ms", MS_PER_S, 0.1, 0},
    {"*_mm", NULL, "mm", 1.0, 0.1, 0}, /* design keys (geometry.scoop.position_mm) */
    {"*_m", NULL, "mm", MM_PER_M, 1.0, 0},
    {"*_margin", NULL, "", 1.0, 0.05, 0},
};

/* The robust statistics of a discard output (objective.h), as the label reads them. */
static const struct {
    const char *suffix, *prefix;
    int nonnegative; /* the statistic of a non-negative output is non-negative */
} stats[] = {
    {".mean_plus_k_sigma", "mean + k s.d. of ", 1},
    {".mean", "mean ", 1},
    {".sd", "s.d. of ", 1},
    {".p95", "95th percentile of ", 1},
};

#define DEFAULT_MIN_SPAN 1.0

static int ends_with(const char *s, size_t n, const char *suffix)
{
    size_t k = strlen(suffix);
    return n > k && !memcmp(s + n - k, suffix, k);
}

/* The row of base (n bytes), or NULL. */
static const quantity_row *find_row(const char *base, size_t n)
{
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
        const char *name = rows[i].name;
        if (name[0] == '*' ? ends_with(base, n, name + 1)
                           : strlen(name) == n && !memcmp(base, name, n))
            return &rows[i];
    }
    return NULL;
}

void sb_plot_quantity_of(const char *metric, const char *si_unit, sb_plot_quantity *q)
{
    memset(q, 0, sizeof *q);
    const char *at = strrchr(metric, '@');
    size_t n = at ? (size_t)(at - metric) : strlen(metric);
    const char *stat = "";
    for (size_t i = 0; i < sizeof stats / sizeof stats[0]; i++)
        if (ends_with(metric, n, stats[i].suffix)) {
            stat = stats[i].prefix;
            n -= strlen(stats[i].suffix);
            break;
        }
    const char *base = metric;
    int petal = 0, used = 0;
    if (!strncmp(base, "petal", 5) && sscanf(base, "petal%d.%n", &petal, &used) == 1 && petal > 0 &&
        used > 0 && (size_t)used < n) {
        base += used;
        n -= (size_t)used;
    } else {
        petal = 0;
    }
    const quantity_row *r = find_row(base, n);
    char label[sizeof q->label];
    if (r && r->label) {
        snprintf(label, sizeof label, "%s", r->label);
    } else {
        size_t k = r ? n - (strlen(r->name) - 1) : n; /* the name without its unit suffix */
        if (k >= sizeof label) k = sizeof label - 1;
        for (size_t i = 0; i < k; i++)
            label[i] = base[i] == '_' ? ' ' : base[i];
        label[k] = '\0';
    }
    char who[32] = "";
    if (petal > 0) snprintf(who, sizeof who, "petal %d ", petal);
    char where[SB_NAME_MAX + 16] = "";
    if (at) snprintf(where, sizeof where, ", case %s", at + 1);
    if (snprintf(q->label, sizeof q->label, "%s%s%s%s", stat, who, label, where) >=
        (int)sizeof q->label)
        q->label[sizeof q->label - 1] = '\0'; /* a label longer than a figure shows: cut */
    if (r) {
        snprintf(q->unit, sizeof q->unit, "%s", r->unit);
        q->factor = r->factor;
        q->min_span = r->min_span;
        q->nonnegative = r->nonnegative;
    } else { /* unknown: shown as written, in the unit the files give */
        snprintf(q->unit, sizeof q->unit, "%s", si_unit ? si_unit : "");
        q->factor = 1.0;
        q->min_span = DEFAULT_MIN_SPAN;
    }
    if (stat[0] && !strcmp(stat, "s.d. of ")) q->nonnegative = 1;
}

void sb_plot_quantity_axis(const sb_plot_quantity *q, char *buf, size_t n)
{
    if (n == 0) return;
    snprintf(buf, n, "%s (%s)", q->label, q->unit[0] ? q->unit : "-");
}

void sb_plot_quantity_text(const sb_plot_quantity *q, double si, int sig, char *buf, size_t n)
{
    if (n == 0) return;
    char num[64];
    sb_plot_format(num, sizeof num, si * q->factor, sig);
    snprintf(buf, n, "%s%s%s", num, q->unit[0] ? " " : "", q->unit);
}

/* Degenerate: no span worth drawing against the values' size. */
#define DEGENERATE_REL 1e-9
#define SINGLE_REL 0.1    /* a single value gets +- 10 % of itself ... */
#define NONNEG_BELOW 0.05 /* ... a non-negative one at most this share of the span below 0 */

void sb_plot_quantity_pad(const sb_plot_quantity *q, double *lo, double *hi, double frac)
{
    if (!isfinite(*lo) || !isfinite(*hi) || *hi < *lo) {
        *lo = 0.0;
        *hi = q->min_span > 0.0 ? q->min_span : DEFAULT_MIN_SPAN;
        return;
    }
    double span = *hi - *lo;
    double size = fmax(fmax(fabs(*lo), fabs(*hi)), q->min_span);
    if (span > DEGENERATE_REL * size) {
        *lo -= frac * span;
        *hi += frac * span;
        return;
    }
    double mid = 0.5 * (*lo + *hi);
    double half = fmax(SINGLE_REL * fabs(mid), 0.5 * q->min_span);
    if (!(half > 0.0)) half = 0.5 * DEFAULT_MIN_SPAN;
    *lo = mid - half;
    *hi = mid + half;
    if (q->nonnegative && mid >= 0.0 && *lo < -NONNEG_BELOW * 2.0 * half) {
        *lo = -NONNEG_BELOW * 2.0 * half;
        *hi = *lo + 2.0 * half;
    }
}
