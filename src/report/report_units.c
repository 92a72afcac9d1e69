/* report_units.c: the unit a design review reads each quantity of the report in (report_impl.h
 * sbi_qty_of): a metric's label, its engineering unit and the factor from the SI value of the
 * files. Times in ms, small lengths in mm but the distances flown (separation, contact,
 * downrange) in m, masses in g, angles in deg, impulses in N s, forces in N, velocities in m/s,
 * stresses in MPa, margins dimensionless: the units of the figures' axes. Names decorated as
 * the objective's metric namespace has them (petalK.METRIC, OUTPUT.mean / .sd / .p95 /
 * .mean_plus_k_sigma, METRIC@CASE) and constraint names (petal_mass_min_kg,
 * peak_contact_force_N_max) are taken apart first; a design key (geometry.scoop.radius_mm) is
 * in its file unit. Depends on report_impl.h and units.h. */
#include <stdio.h>
#include <string.h>

#include "report/report_impl.h"
#include "sabot/units.h"

#define MS_PER_S 1e3
#define KG_MM2_PER_KG_M2 1e6
#define MM_MS_PER_M_S 1e6
#define KM_PER_M 1e-3

/* One row: a name, or "*SUFFIX" for any name ending in SUFFIX; the first row that matches is
 * taken (exact names first, longer suffixes before shorter). label NULL: the name without its
 * suffix. */
typedef struct qty_row {
    const char *name, *label, *unit;
    double factor;
} qty_row;

static const qty_row rows[] = {
    /* run metrics (kernel.h sb_metric_names) */
    {"contact_time_s", "contact time", "ms", MS_PER_S},
    {"contact_distance_m", "contact distance", "m", 1.0},
    {"separation_distance_m", "separation distance", "m", 1.0},
    {"separation_time_s", "separation time", "ms", MS_PER_S},
    {"max_theta_deg", "maximum pitch", "deg", 1.0},
    {"max_theta_to_separation_deg", "pitch reached at separation", "deg", 1.0},
    {"final_downrange_m", "final downrange distance", "m", 1.0},
    {"axial_velocity_lost_mps", "axial velocity lost", "m/s", 1.0},
    {"contact_impulse_Ns", "contact impulse", "N s", 1.0},
    {"peak_contact_force_N", "peak contact force", "N", 1.0},
    {"penetration_integral_m_s", "penetration integral", "mm ms", MM_MS_PER_M_S},
    {"min_contact_clearance_m", "minimum clearance in contact", "mm", SB_MM_PER_M},
    {"min_clearance_after_separation_m", "minimum clearance after separation", "mm", SB_MM_PER_M},
    {"reapproach_distance_m", "re-approach distance", "m", 1.0},
    {"approaching_at_end", "approaching at the end (0 or 1)", "", 1.0},
    {"mass_kg", "petal mass", "g", SB_G_PER_KG},
    {"Iyy_kg_m2", "pitch moment of inertia I_yy", "kg mm²", KG_MM2_PER_KG_M2},
    {"x_cg_m", "CG axial position x_cg", "mm", SB_MM_PER_M},
    {"r_cg_m", "CG radius r_cg", "mm", SB_MM_PER_M},
    /* launch loads (launch.h) */
    {"groove_shear_margin", "groove shear margin", "", 1.0},
    {"wall_stress_margin", "wall stress margin", "", 1.0},
    {"strength_margin", "strength margin", "", 1.0},
    {"strength_governing", "governing check (0 groove shear, 1 wall stress)", "", 1.0},
    {"strength_station_m", "governing strength station", "mm", SB_MM_PER_M},
    {"groove_shear_MPa", "groove shear stress", "MPa", 1.0},
    {"wall_stress_MPa", "wall stress", "MPa", 1.0},
    {"setback_mps2", "setback acceleration", "km/s²", KM_PER_M},
    {"setback_g", "setback acceleration", "g", 1.0},
    /* discard outputs (robust.h sb_discard_metric_names) */
    {"dart_impulse_Ns", "dart lateral impulse", "N s", 1.0},
    {"dart_impulse_az0_Ns", "dart impulse at azimuth 0°", "N s", 1.0},
    {"dart_impulse_az90_Ns", "dart impulse at azimuth 90°", "N s", 1.0},
    {"dart_impulse_azimuth_deg", "dart impulse azimuth", "deg", 1.0},
    {"dart_contact_impulse_Ns", "dart impulse from contact", "N s", 1.0},
    {"dart_gap_impulse_Ns", "dart impulse from gap pressure", "N s", 1.0},
    {"dart_asymmetry", "dart load asymmetry", "", 1.0},
    {"dart_peak_force_N", "dart peak lateral force", "N", 1.0},
    {"dart_peak_force_time_s", "time of the dart's peak force", "ms", MS_PER_S},
    {"dart_kick_mps", "dart lateral kick", "m/s", 1.0},
    {"dart_kick_angle_mrad", "dart kick angle", "mrad", 1.0},
    {"sabot_contact_time_s", "sabot contact time (longest petal)", "ms", MS_PER_S},
    {"sabot_separation_distance_m", "sabot separation distance (last petal)", "m", 1.0},
    {"sabot_strength_margin", "sabot strength margin (weakest petal)", "", 1.0},
    /* any other name, by its unit suffix (design keys in their file units) */
    {"*_kg_m2", NULL, "kg mm²", KG_MM2_PER_KG_M2},
    {"*_kg_m3", NULL, "kg/m³", 1.0},
    {"*_m_s", NULL, "mm ms", MM_MS_PER_M_S},
    {"*_mps2", NULL, "km/s²", KM_PER_M},
    {"*_degps", NULL, "deg/s", 1.0},
    {"*_mps", NULL, "m/s", 1.0},
    {"*_Ns", NULL, "N s", 1.0},
    {"*_N", NULL, "N", 1.0},
    {"*_MPa", NULL, "MPa", 1.0},
    {"*_Pa", NULL, "Pa", 1.0},
    {"*_mrad", NULL, "mrad", 1.0},
    {"*_deg", NULL, "deg", 1.0},
    {"*_kg", NULL, "g", SB_G_PER_KG},
    {"*_mm", NULL, "mm", 1.0},
    {"*_s", NULL, "ms", MS_PER_S},
    {"*_m", NULL, "mm", SB_MM_PER_M},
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

static int ends_with(const char *s, size_t n, const char *suffix)
{
    size_t k = strlen(suffix);
    return n > k && !memcmp(s + n - k, suffix, k);
}

/* The row of the first n bytes of name, or NULL. */
static const qty_row *find_row(const char *name, size_t n)
{
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
        const char *rn = rows[i].name;
        if (rn[0] == '*' ? ends_with(name, n, rn + 1) : strlen(rn) == n && !memcmp(name, rn, n))
            return &rows[i];
    }
    return NULL;
}

/* A constraint's bound word before the unit (petal_mass_min_kg) or at the end
 * (peak_contact_force_N_max): the name of its quantity without it, into buf. */
static void strip_bound(const char *s, size_t n, char *buf, size_t len)
{
    snprintf(buf, len, "%.*s", (int)n, s);
    size_t k = strlen(buf);
    if (ends_with(buf, k, "_min") || ends_with(buf, k, "_max")) {
        buf[k - 4] = '\0';
        return;
    }
    char *p = strstr(buf, "_min_");
    if (!p) p = strstr(buf, "_max_");
    if (p) memmove(p, p + 4, strlen(p + 4) + 1);
}

void sbi_qty_of(const char *name, sbi_qty *q)
{
    const char *at = strchr(name, '@');
    size_t n = at ? (size_t)(at - name) : strlen(name);
    const char *stat = "";
    for (size_t i = 0; i < sizeof stats / sizeof stats[0]; i++)
        if (ends_with(name, n, stats[i].suffix)) {
            stat = stats[i].prefix;
            n -= strlen(stats[i].suffix);
            break;
        }
    char petal[32] = "";
    if (!strncmp(name, "petal", 5) && name[5] >= '0' && name[5] <= '9') {
        const char *dot = memchr(name, '.', n);
        if (dot) {
            snprintf(petal, sizeof petal, "%.*s ", (int)(dot - name), name);
            n -= (size_t)(dot + 1 - name);
            name = dot + 1;
        }
    }
    const qty_row *row = find_row(name, n);
    char base[192];
    snprintf(base, sizeof base, "%.*s", (int)n, name);
    if (!row) {
        strip_bound(name, n, base, sizeof base);
        row = find_row(base, strlen(base));
        snprintf(base, sizeof base, "%.*s", (int)n, name);
    }
    char label[192];
    if (row && row->label) {
        snprintf(label, sizeof label, "%s", row->label);
    } else {
        size_t k = strlen(base);
        if (row) { /* the name without its unit suffix */
            size_t sl = strlen(row->name) - 1;
            if (k > sl) base[k - sl] = '\0';
        }
        snprintf(label, sizeof label, "%s", base);
    }
    char full[512];
    snprintf(full, sizeof full, "%s%s%s%s%s", stat, petal, label, at ? ", case " : "",
             at ? at + 1 : "");
    size_t k = strlen(full) < sizeof q->label - 1 ? strlen(full) : sizeof q->label - 1;
    memcpy(q->label, full, k);
    q->label[k] = '\0';
    snprintf(q->unit, sizeof q->unit, "%s", row ? row->unit : "");
    q->factor = row ? row->factor : 1.0;
}

void sbi_qty_head(const sbi_qty *q, char *buf, size_t n)
{
    if (q->unit[0])
        snprintf(buf, n, "%s [%s]", q->label, q->unit);
    else
        snprintf(buf, n, "%s", q->label);
}
