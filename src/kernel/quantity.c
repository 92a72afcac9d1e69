/* quantity.c: how a person reads a quantity (units.h sb_quantity_of): the one table from a
 * metric's, design key's or margin's name to its label, the engineering unit every table and
 * figure shows it in, the factor from the value in the files, the unit the files give it in,
 * and the smallest span worth an axis; names decorated as the objective's metric namespace
 * has them (petalK.METRIC, OUTPUT.mean / .sd / .p95 / .mean_plus_k_sigma, METRIC@CASE) are
 * taken apart first. The campaign's tables (src/campaign) and the figures (src/plot) both read
 * it, so a quantity has one unit everywhere. Depends on units.h only. */
#include "sabot/units.h"

#include <stdio.h>
#include <string.h>

/* A unit suffix of the project's names: the unit of the value in the files, and how a name
 * the exact rows do not list is shown. Longer suffixes come before the shorter ones they end
 * in ("_Ns_m" before "_m"). */
typedef struct suffix_row {
    const char *suffix;
    const char *si;   /* unit in the files, "" none (the suffix is then no unit: "_margin") */
    const char *unit; /* display unit */
    double factor;    /* display value per file value */
    double min_span;  /* display units */
} suffix_row;

/* One metric the tables and figures know by name; its unit in the files is its suffix's (or
 * si_named's). */
typedef struct quantity_row {
    const char *name;
    const char *label;
    const char *unit; /* display unit; "" dimensionless */
    double factor;    /* display value per file value */
    double min_span;  /* display units */
    int nonnegative;
} quantity_row;

#define MS_PER_S 1e3
#define MM_PER_M 1e3
#define G_PER_KG 1e3
#define KG_MM2_PER_KG_M2 1e6
#define MM_MS_PER_M_S 1e6
#define KM_PER_M 1e-3

static const suffix_row suffixes[] = {
    {"_kg_m2", "kg m^2", "kg mm²", KG_MM2_PER_KG_M2, 0.05},
    {"_kg_m3", "kg/m^3", "kg/m^3", 1.0, 1.0},
    {"_J_kgK", "J/(kg K)", "J/(kg K)", 1.0, 1.0},
    {"_Ns_m", "N s/m", "N s/m", 1.0, 1.0},
    {"_N_m", "N/m", "N/m", 1.0, 1.0},
    {"_m_s", "m s", "mm ms", MM_MS_PER_M_S, 1e-3},
    {"_mps2", "m/s^2", "km/s²", KM_PER_M, 10.0},
    {"_degps", "deg/s", "deg/s", 1.0, 1.0},
    {"_mps", "m/s", "m/s", 1.0, 1.0},
    {"_Ns", "N s", "N s", 1.0, 0.01},
    {"_MPa", "MPa", "MPa", 1.0, 10.0},
    {"_Pa", "Pa", "Pa", 1.0, 1.0},
    {"_mrad", "mrad", "mrad", 1.0, 0.01},
    {"_deg", "deg", "deg", 1.0, 1.0},
    {"_mm", "mm", "mm", 1.0, 1.0},
    {"_kg", "kg", "g", G_PER_KG, 0.5},
    {"_K", "K", "K", 1.0, 1.0},
    {"_N", "N", "N", 1.0, 10.0},
    {"_s", "s", "ms", MS_PER_S, 0.1},
    {"_m", "m", "mm", MM_PER_M, 1.0},
    {"_margin", "", "", 1.0, 0.05},
};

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
    /* a campaign's uncertainty study (campaign.csv's columns, src/campaign/uq_campaign.c) */
    {"dart_impulse_mean_Ns", "mean dart lateral impulse", "N s", 1.0, 0.01, 1},
    {"dart_impulse_p95_Ns", "95th percentile of dart lateral impulse", "N s", 1.0, 0.01, 1},
    {"contact_probability", "probability of contact", "", 1.0, 0.1, 1},
};

/* The metrics whose suffix is no unit of suffixes[] (their stem keeps it): their file unit. */
static const struct {
    const char *name, *si;
} si_named[] = {
    {"setback_g", "g"}, /* standard gravities */
};

/* The robust statistics of a discard output (objective.h), as the label reads them. */
static const struct {
    const char *suffix, *prefix;
} stats[] = {
    {".mean_plus_k_sigma", "mean + k s.d. of "},
    {".mean", "mean "},
    {".sd", "s.d. of "},
    {".p95", "95th percentile of "},
};

#define DEFAULT_MIN_SPAN 1.0

static int ends_with(const char *s, size_t n, const char *suffix)
{
    size_t k = strlen(suffix);
    return n > k && !memcmp(s + n - k, suffix, k);
}

/* The unit suffix base (n bytes) ends in, or NULL. */
static const suffix_row *find_suffix(const char *base, size_t n)
{
    for (size_t i = 0; i < sizeof suffixes / sizeof suffixes[0]; i++)
        if (ends_with(base, n, suffixes[i].suffix)) return &suffixes[i];
    return NULL;
}

/* The row of base (n bytes), or NULL. */
static const quantity_row *find_row(const char *base, size_t n)
{
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++)
        if (strlen(rows[i].name) == n && !memcmp(base, rows[i].name, n)) return &rows[i];
    return NULL;
}

/* name's decorations: the statistic's label prefix ("" none) and its length in *n cut, the
 * petal (0 none) and the offset of the base name. */
static const char *undecorate(const char *name, size_t *n, int *petal, size_t *base)
{
    const char *stat = "";
    for (size_t i = 0; i < sizeof stats / sizeof stats[0]; i++)
        if (ends_with(name, *n, stats[i].suffix)) {
            stat = stats[i].prefix;
            *n -= strlen(stats[i].suffix);
            break;
        }
    int used = 0;
    *petal = 0;
    *base = 0;
    if (!strncmp(name, "petal", 5) && sscanf(name, "petal%d.%n", petal, &used) == 1 && *petal > 0 &&
        used > 0 && (size_t)used < *n) {
        *base = (size_t)used;
        *n -= (size_t)used;
    } else {
        *petal = 0;
    }
    return stat;
}

void sb_quantity_of(const char *name, const char *si_unit, sb_quantity *q)
{
    memset(q, 0, sizeof *q);
    const char *at = strrchr(name, '@');
    size_t n = at ? (size_t)(at - name) : strlen(name), off;
    int petal;
    const char *stat = undecorate(name, &n, &petal, &off);
    const char *base = name + off;
    const quantity_row *r = find_row(base, n);
    const suffix_row *sx = find_suffix(base, n);
    char label[sizeof q->label];
    if (r) {
        snprintf(label, sizeof label, "%s", r->label);
    } else {
        size_t k = sx ? n - strlen(sx->suffix) : n; /* the name without its unit suffix */
        if (k >= sizeof label) k = sizeof label - 1;
        for (size_t i = 0; i < k; i++)
            label[i] = base[i] == '_' ? ' ' : base[i];
        label[k] = '\0';
    }
    char who[32] = "";
    if (petal > 0) snprintf(who, sizeof who, "petal %d ", petal);
    char where[sizeof q->label] = "";
    if (at) snprintf(where, sizeof where, ", case %s", at + 1);
    if (snprintf(q->label, sizeof q->label, "%s%s%s%s", stat, who, label, where) >=
        (int)sizeof q->label)
        q->label[sizeof q->label - 1] = '\0'; /* a label longer than a table shows: cut */
    /* the stem: the name with its unit suffix cut (a suffix that is a unit) */
    size_t cut = sx && sx->si[0] ? strlen(sx->suffix) : 0, end = off + n;
    snprintf(q->stem, sizeof q->stem, "%.*s%s", (int)(end - cut), name, name + end);
    if (r) {
        snprintf(q->unit, sizeof q->unit, "%s", r->unit);
        q->factor = r->factor;
        q->min_span = r->min_span;
        q->nonnegative = r->nonnegative;
    } else if (sx) {
        snprintf(q->unit, sizeof q->unit, "%s", sx->unit);
        q->factor = sx->factor;
        q->min_span = sx->min_span;
    } else { /* unknown: shown as written, in the unit the files give */
        snprintf(q->unit, sizeof q->unit, "%s", si_unit ? si_unit : "");
        q->factor = 1.0;
        q->min_span = DEFAULT_MIN_SPAN;
    }
    const char *si = sx ? sx->si : si_unit ? si_unit : "";
    for (size_t i = 0; r && i < sizeof si_named / sizeof si_named[0]; i++)
        if (!strcmp(r->name, si_named[i].name)) si = si_named[i].si;
    snprintf(q->si_unit, sizeof q->si_unit, "%s", si);
    if (!strcmp(stat, "s.d. of ")) q->nonnegative = 1; /* whatever the output */
}

void sb_quantity_header(const sb_quantity *q, char *buf, size_t n)
{
    if (n == 0) return;
    const char *s = strncmp(q->stem, "geometry.", 9) ? q->stem : q->stem + 9;
    if (q->unit[0])
        snprintf(buf, n, "%s [%s]", s, q->unit);
    else
        snprintf(buf, n, "%s", s);
}
