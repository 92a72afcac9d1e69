/* design_keys.c: the key table of design files (designs/NAME.yaml) and its helpers.
 *
 * One table, SB_DESIGN_KEYS below, lists every key of a design file in file order with its
 * struct field, its unit scale (file units to SI), its default and its allowed range in file
 * units. The parser (design_parse.c), the writer (design_write.c), the defaults, the
 * validation ranges and get/set by key path (design.c) all walk that table; this file also
 * holds the sections, the exact number text that makes a written file read back bit for bit,
 * and the enum word lists (sb_mode_name ...). Depends on design_impl.h, design.h, units.h. */
#include "kernel/design_impl.h"

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sabot/units.h"

/* ---- the key table ---- */

static const char *const le_words[] = {"blunt", "ring", NULL};
static const char *const side_words[] = {"outer", "inner", NULL};
static const char *const windward_words[] = {"shock-train", "none", NULL};
static const char *const venting_words[] = {"lateral", "none", NULL};
static const char *const base_words[] = {"none", "empirical", NULL};
static const char *const mode_words[] = {"cg", "heel", "contact", NULL};
static const char *const integrator_words[] = {"cvode", "rk4", NULL};

/* Ranges: lo, hi, lo_open, hi_open (file units). */
#define ANY -INFINITY, INFINITY, 0, 0
#define GT(a) (a), INFINITY, 1, 0
#define GE(a) (a), INFINITY, 0, 0
#define OPEN(a, b) (a), (b), 1, 1   /* (a, b) */
#define LOPEN(a, b) (a), (b), 1, 0  /* (a, b] */
#define CLOSED(a, b) (a), (b), 0, 0 /* [a, b] */
/* Every length and position of the section is within a metre: (0, 1000] mm, [0, 1000] mm. */
#define MM_LEN LOPEN(0, 1000)
#define MM_POS CLOSED(0, 1000)
#define REQ KF_REQUIRED
#define OPT 0

/* X-macro over every key of a design file, in the order the writer writes them:
 *   NUM(path, member, scale, default, range, flags, doc)   double, file units * scale = SI
 *   INT(path, member, default, range, flags, doc)          int
 *   LNG(path, member, default, range, flags, doc)          long
 *   BOOL(path, member, default, flags, doc)
 *   ENUM(path, member, words, default, flags, doc)         default is a word index
 *   STR(path, member, flags, doc)
 * Defaults of the required keys are the reference conventional design of docs/model.md s11. */
#define SB_DESIGN_KEYS(NUM, INT, LNG, BOOL, ENUM, STR)                                             \
    STR("name", name, REQ, "design name")                                                          \
    NUM("geometry.projectile_radius_mm", geom.r_p, SB_M_PER_MM, 4.0, MM_LEN, REQ,                  \
        "r_p, projectile (dart) radius")                                                           \
    NUM("geometry.bore_radius_mm", geom.R_b, SB_M_PER_MM, 12.5, MM_LEN, REQ,                       \
        "R_b, bore radius, > r_p")                                                                 \
    NUM("geometry.petal_length_mm", geom.L, SB_M_PER_MM, 45.0, MM_LEN, REQ, "L, petal length")     \
    NUM("geometry.sector_angle_deg", geom.sector, SB_RAD_PER_DEG, 120.0, LOPEN(0, 180), OPT,       \
        "sector angle of one petal (zeta = half of it)")                                           \
    NUM("geometry.density_kg_m3", geom.density, 1.0, 2800.0, LOPEN(0, 25000), REQ,                 \
        "material density")                                                                        \
    ENUM("geometry.leading_edge", geom.leading_edge, le_words, SB_LE_BLUNT, REQ,                   \
         "blunt face (conventional) or bore-rider ring (lift separation)")                         \
    NUM("geometry.scoop.position_mm", geom.xi_ls, SB_M_PER_MM, 0.0, MM_POS, REQ,                   \
        "xi_ls, axial position of the scoop's top, rearward of the leading edge")                  \
    NUM("geometry.scoop.radius_mm", geom.r_s, SB_M_PER_MM, 9.0, MM_LEN, REQ,                       \
        "r_s, radius of the scoop's top, r_p < r_s < R_b")                                         \
    NUM("geometry.scoop.angle_deg", geom.delta_s, SB_RAD_PER_DEG, 35.0, OPEN(0, 90), REQ,          \
        "delta_s, scoop cone inclination to the axis")                                             \
    NUM("geometry.ring.chamfer_angle_deg", geom.chamfer_angle, SB_RAD_PER_DEG, 25.0, OPEN(0, 90),  \
        OPT, "ring leading-edge chamfer angle to the axis")                                        \
    ENUM("geometry.ring.chamfer_side", geom.chamfer_side, side_words, SB_CHAMFER_OUTER, OPT,       \
         "side of the ring the chamfer cuts")                                                      \
    NUM("geometry.ring.chamfer_height_mm", geom.chamfer_height, SB_M_PER_MM, 3.5, MM_POS,          \
        OPT | KF_RING_HEIGHT, "radial extent of the chamfer, <= R_b - r_s (default: all of it)")   \
    NUM("geometry.ring.web_fraction", geom.web_fraction, 1.0, 0.2, CLOSED(0, 1), OPT,              \
        "web mass as a fraction of the volume under the ring")                                     \
    NUM("geometry.cavity.start_mm", geom.xi_c, SB_M_PER_MM, 22.2, MM_POS, REQ,                     \
        "xi_c, cavity start on the inner face")                                                    \
    NUM("geometry.cavity.length_mm", geom.cav_l, SB_M_PER_MM, 8.0, MM_LEN, REQ,                    \
        "l, cavity length")                                                                        \
    NUM("geometry.cavity.amplitude_mm", geom.cav_h, SB_M_PER_MM, 0.0, MM_POS, REQ,                 \
        "h, cavity depth amplitude, d(s) = h sin(pi s / l), < R_b - r_p")                          \
    BOOL("geometry.cavity.pressurised", geom.cav_pressurised, 1, OPT,                              \
         "holes carry the chamber pressure into the cavity")                                       \
    NUM("mass.petal_mass_kg", mass.petal_mass, 1.0, 0.0, LOPEN(0, 1000), OPT | KF_ZERO_UNSET,      \
        "fixes the petal mass by scaling the density")                                             \
    NUM("mass.explicit.mass_kg", mass.mass, 1.0, 0.0, LOPEN(0, 1000), REQ, "petal mass")           \
    NUM("mass.explicit.xi_cg_mm", mass.xi_cg, SB_M_PER_MM, 0.0, MM_POS, REQ,                       \
        "CG rearward of the leading edge, in [0, L]")                                              \
    NUM("mass.explicit.r_cg_mm", mass.r_cg, SB_M_PER_MM, 0.0, MM_LEN, REQ,                         \
        "CG radius, in [r_p, R_b]")                                                                \
    NUM("mass.explicit.Iyy_kg_m2", mass.Iyy, 1.0, 0.0, LOPEN(0, 1000), REQ,                        \
        "pitch moment of inertia about the CG")                                                    \
    NUM("flight.mach", flight.mach, 1.0, 3.0, LOPEN(1, 30), REQ, "free-stream Mach number")        \
    NUM("flight.p_inf_Pa", flight.p_inf, 1.0, 101325.0, LOPEN(0, 1e8), REQ,                        \
        "free-stream pressure")                                                                    \
    NUM("flight.T_inf_K", flight.T_inf, 1.0, 288.15, LOPEN(0, 5000), REQ,                          \
        "free-stream temperature")                                                                 \
    NUM("flight.gamma", flight.gamma, 1.0, 1.4, LOPEN(1, 5.0 / 3.0), OPT,                          \
        "ratio of specific heats")                                                                 \
    NUM("flight.R_J_kgK", flight.R_gas, 1.0, 287.05, LOPEN(0, 10000), OPT, "gas constant of air")  \
    ENUM("model.windward", model.windward, windward_words, SB_WINDWARD_SHOCK_TRAIN, OPT,           \
         "inner-face gap model")                                                                   \
    ENUM("model.gap_venting", model.venting, venting_words, SB_VENT_LATERAL, OPT,                  \
         "gap sides open to the slots between petals, or sealed")                                  \
    NUM("model.pressure_recovery", model.eta, 1.0, 1.0, LOPEN(0, 1), OPT,                          \
        "eta, chamber pressure recovery factor")                                                   \
    BOOL("model.expansion", model.expansion, 0, OPT, "Prandtl-Meyer expansion on leeward faces")   \
    BOOL("model.train_table", model.train_table, 1, OPT,                                           \
         "reflection train interpolated from a table over (M1, alpha)")                            \
    BOOL("model.far_field", model.far_field, 1, OPT,                                               \
         "far-field blends: gap reach, exposed chambers, side faces, ring underside and webs")     \
    ENUM("model.base_pressure", model.base_pressure, base_words, SB_BASE_NONE, OPT,                \
         "base pressure on leeward faces: none, or empirical Cp_b = -1/M^2")                       \
    INT("model.max_reflection_cells", model.max_cells, 200, CLOSED(1, 1000), OPT,                  \
        "shock-train cells before the quasi-1-D limit")                                            \
    NUM("model.gap_threshold_mm", model.gap_threshold, SB_M_PER_MM, SB_AUTO, CLOSED(0, 100),       \
        OPT | KF_AUTO,                                                                             \
        "h_v, viscous limit of the gap: its pressure fades out from 1.5 h_v to 0.5 h_v (auto: "    \
        "boundary layer, 0: inviscid)")                                                            \
    NUM("contact.stiffness_N_m", contact.stiffness, 1.0, 0.0, CLOSED(0, 1e15), OPT,                \
        "penalty stiffness, 0 = derived default")                                                  \
    NUM("contact.damping_Ns_m", contact.damping, 1.0, -1.0, ANY, OPT,                              \
        "penalty damping, < 0 = derived default")                                                  \
    NUM("initial.u_mps", init.u, 1.0, 0.0, CLOSED(-1e4, 1e4), OPT,                                 \
        "axial CG velocity relative to the dart")                                                  \
    NUM("initial.w_mps", init.w, 1.0, 0.0, CLOSED(-1e4, 1e4), OPT,                                 \
        "radial CG velocity relative to the dart")                                                 \
    NUM("initial.q_degps", init.q, SB_RAD_PER_DEG, 0.0, CLOSED(-1e7, 1e7), OPT,                    \
        "pitch rate, nose-up positive")                                                            \
    NUM("initial.lift_mm", init.lift, SB_M_PER_MM, 0.0, CLOSED(0, 10000), OPT,                     \
        "radial displacement of the CG from its seated position (0: seated)")                      \
    NUM("initial.theta_deg", init.theta, SB_RAD_PER_DEG, 0.0, CLOSED(-360, 360), OPT,              \
        "initial pitch about the CG, nose-up positive")                                            \
    ENUM("run.mode", run.mode, mode_words, SB_MODE_CG, OPT, "rotation mode")                       \
    ENUM("run.integrator", run.integrator, integrator_words, SB_INTEGRATOR_CVODE, OPT,             \
         "ODE integrator")                                                                         \
    NUM("run.until_downrange_m", run.until_downrange, 1.0, 6.0, LOPEN(0, 1000), OPT,               \
        "end of the run, downrange distance")                                                      \
    NUM("run.separation_clearance_mm", run.separation_clearance, SB_M_PER_MM, 1.0, GT(0), OPT,     \
        "clearance that counts as separated")                                                      \
    NUM("run.rtol", run.rtol, 1.0, 1e-5, CLOSED(1e-14, 1e-2), OPT, "CVODE relative tolerance")     \
    NUM("run.atol_m", run.atol_length, 1.0, 3e-10, LOPEN(0, 1e-3), OPT,                            \
        "absolute tolerance on positions")                                                         \
    NUM("run.rk4_step_s", run.rk4_step, 1.0, 2e-7, LOPEN(0, 1e-3), OPT, "RK4 fixed step")          \
    NUM("run.output_interval_m", run.output_interval, 1.0, 0.01, CLOSED(1e-6, 1000), OPT,          \
        "downrange distance between output samples")                                               \
    LNG("run.max_steps", run.max_steps, 50000, CLOSED(100, 1e8), OPT, "integrator step limit")     \
    NUM("run.max_wall_s", run.max_wall, 1.0, 60.0, LOPEN(0, 86400), OPT,                           \
        "wall-time budget of one run: a run that takes longer fails")

#define ROW_NUM(p, m, sc, df, rg, fl, doc)                                                         \
    {p, offsetof(sb_design, m), sc, df, rg, fl, K_REAL, NULL, doc},
#define ROW_INT(p, m, df, rg, fl, doc)                                                             \
    {p, offsetof(sb_design, m), 1.0, df, rg, fl, K_INT, NULL, doc},
#define ROW_LNG(p, m, df, rg, fl, doc)                                                             \
    {p, offsetof(sb_design, m), 1.0, df, rg, fl, K_LONG, NULL, doc},
#define ROW_BOOL(p, m, df, fl, doc)                                                                \
    {p, offsetof(sb_design, m), 1.0, df, ANY, fl, K_BOOL, NULL, doc},
#define ROW_ENUM(p, m, w, df, fl, doc)                                                             \
    {p, offsetof(sb_design, m), 1.0, df, ANY, fl, K_ENUM, w, doc},
#define ROW_STR(p, m, fl, doc) {p, offsetof(sb_design, m), 1.0, 0, ANY, fl, K_STRING, NULL, doc},
#define PATH_OF(p, ...) p,
#define NO_PATH(...)

const design_key sbi_dk_keys[] = {
    SB_DESIGN_KEYS(ROW_NUM, ROW_INT, ROW_LNG, ROW_BOOL, ROW_ENUM, ROW_STR)};
const size_t sbi_dk_nkeys = sizeof sbi_dk_keys / sizeof sbi_dk_keys[0];
_Static_assert(sizeof sbi_dk_keys / sizeof sbi_dk_keys[0] <= DK_MAX_KEYS,
               "DK_MAX_KEYS (design_impl.h) holds every key of the table");

static const char *const number_keys[] = {
    SB_DESIGN_KEYS(PATH_OF, PATH_OF, PATH_OF, NO_PATH, NO_PATH, NO_PATH) NULL};
static const char *const all_keys[] = {
    SB_DESIGN_KEYS(PATH_OF, PATH_OF, PATH_OF, PATH_OF, PATH_OF, PATH_OF) NULL};

_Static_assert(sizeof(sb_leading_edge) == sizeof(int) && sizeof(sb_chamfer_side) == sizeof(int) &&
                   sizeof(sb_windward_model) == sizeof(int) &&
                   sizeof(sb_gap_venting) == sizeof(int) && sizeof(sb_mode) == sizeof(int) &&
                   sizeof(sb_base_pressure) == sizeof(int) && sizeof(sb_integrator) == sizeof(int),
               "enum fields are stored through int");

const design_section sbi_dk_sections[] = {
    {"geometry", 1, 0, 0, "meridian section of the petal"},
    {"geometry.scoop", 1, 0, 0, "primary lifting surface (conical scoop)"},
    {"geometry.ring", 0, 0, 0, "bore-rider ring (used when leading_edge: ring)"},
    {"geometry.cavity", 0, 1, offsetof(sb_design, geom.has_cavity),
     "sinusoidal cavity in the inner face"},
    {"mass", 0, 0, 0, "mass overrides"},
    {"mass.explicit", 0, 1, offsetof(sb_design, mass.has_explicit),
     "explicit mass properties, overriding the computed ones"},
    {"flight", 1, 0, 0, "free-stream condition"},
    {"model", 0, 0, 0, "pressure-model settings"},
    {"contact", 0, 0, 0, "penalty contact (run.mode: contact)"},
    {"initial", 0, 0, 0, "initial state relative to the projectile"},
    {"run", 0, 0, 0, "integration settings"},
};
const size_t sbi_dk_nsections = sizeof sbi_dk_sections / sizeof sbi_dk_sections[0];

/* ---- table helpers ---- */

const design_key *sbi_dk_find(const char *path)
{
    for (size_t i = 0; i < sbi_dk_nkeys; i++)
        if (strcmp(sbi_dk_keys[i].path, path) == 0) return &sbi_dk_keys[i];
    return NULL;
}

const char *sbi_dk_leaf(const char *path)
{
    const char *dot = strrchr(path, '.');
    return dot ? dot + 1 : path;
}

int sbi_dk_is_child_of(const char *path, const char *sec)
{
    const char *dot = strrchr(path, '.');
    size_t plen = dot ? (size_t)(dot - path) : 0;
    return strlen(sec) == plen && strncmp(path, sec, plen) == 0;
}

const design_section *sbi_dk_section_of(const char *path)
{
    for (size_t i = 0; i < sbi_dk_nsections; i++)
        if (sbi_dk_is_child_of(path, sbi_dk_sections[i].path)) return &sbi_dk_sections[i];
    return NULL;
}

int sbi_dk_active(const sb_design *d, const design_key *k)
{
    const design_section *s = sbi_dk_section_of(k->path);
    if (!s || !s->flagged) return 1;
    return *(const int *)(const void *)((const char *)d + s->flag_off) != 0;
}

/* The shortest %.Ng text (N = 1..17) that strtod reads back as exactly x ("120", not
 * "1.2e+02"); returns its length. */
size_t sbi_dk_format_exact(char *buf, size_t len, double x)
{
    char cand[40];
    size_t best = SIZE_MAX;
    for (int prec = 1; prec <= 17; prec++) {
        snprintf(cand, sizeof cand, "%.*g", prec, x);
        size_t n = strlen(cand);
        if (n < best && strtod(cand, NULL) == x) {
            best = n;
            snprintf(buf, len, "%s", cand);
        }
    }
    return best;
}

/* Length of the shortest exact text of x. */
static size_t exact_length(double x)
{
    char buf[40];
    return sbi_dk_format_exact(buf, sizeof buf, x);
}

static int same_bits(double a, double b)
{
    /* bit identity is the point here (a file value that reads back to the same double) */
    return memcmp(&a, &b, sizeof a) == 0; // NOLINT(bugprone-suspicious-memory-comparison)
}

/* The file value x with x * scale == si bit for bit (so a file holding x loads to si): of the
 * candidates within a few ulps of si / scale, the one with the shortest decimal text, the
 * nearest on a tie. Every value that came from a file or from set_number has one. Others (SI
 * values set directly in code) get si / scale and round trip to within an ulp. */
double sbi_dk_file_value(double si, double scale)
{
    if (scale == 1.0 || !isfinite(si) || si == 0.0) return si / scale;
    enum { SEARCH_ULPS = 8 };
    double v0 = si / scale, best = v0, up = v0, down = v0;
    size_t best_len = same_bits(v0 * scale, si) ? exact_length(v0) : SIZE_MAX;
    for (int i = 0; i < SEARCH_ULPS; i++) {
        up = nextafter(up, INFINITY);
        down = nextafter(down, -INFINITY);
        double cand[2] = {up, down};
        for (int j = 0; j < 2; j++) {
            if (!same_bits(cand[j] * scale, si)) continue;
            size_t n = exact_length(cand[j]);
            if (n < best_len) {
                best_len = n;
                best = cand[j];
            }
        }
    }
    return best;
}

void sbi_dk_range_text(char *buf, size_t len, const design_key *k)
{
    int has_lo = isfinite(k->lo), has_hi = isfinite(k->hi);
    if (has_lo && has_hi)
        snprintf(buf, len, "%c%g, %g%c", k->lo_open ? '(' : '[', k->lo, k->hi,
                 k->hi_open ? ')' : ']');
    else if (has_lo)
        snprintf(buf, len, "%s %g", k->lo_open ? ">" : ">=", k->lo);
    else if (has_hi)
        snprintf(buf, len, "%s %g", k->hi_open ? "<" : "<=", k->hi);
    else
        snprintf(buf, len, "any finite number");
    if (k->flags & KF_AUTO) snprintf(buf + strlen(buf), len - strlen(buf), " or auto");
}

int sbi_dk_in_range(double x, const design_key *k)
{
    if (!isfinite(x)) return 0;
    double lo = k->lo * k->scale, hi = k->hi * k->scale; /* same product as the parser's */
    if (k->lo_open ? !(x > lo) : !(x >= lo)) return 0;
    if (k->hi_open ? !(x < hi) : !(x <= hi)) return 0;
    return 1;
}

double sbi_dk_ring_height(double R_b_mm, double r_s_mm)
{
    return (R_b_mm - r_s_mm) * SB_M_PER_MM;
}

/* ---- names ---- */

const char *sb_mode_name(sb_mode m)
{
    return (m >= SB_MODE_CG && m <= SB_MODE_CONTACT) ? mode_words[m] : "?";
}

const char *sb_integrator_name(sb_integrator i)
{
    return (i >= SB_INTEGRATOR_CVODE && i <= SB_INTEGRATOR_RK4) ? integrator_words[i] : "?";
}

static int word_index(const char *s, const char *const *words)
{
    for (int i = 0; s && words[i]; i++)
        if (strcmp(s, words[i]) == 0) return i;
    return -1;
}

int sb_mode_parse(const char *s, sb_mode *m)
{
    int i = word_index(s, mode_words);
    if (i < 0) return SB_ERR_INPUT;
    *m = (sb_mode)i;
    return SB_OK;
}

int sb_integrator_parse(const char *s, sb_integrator *it)
{
    int i = word_index(s, integrator_words);
    if (i < 0) return SB_ERR_INPUT;
    *it = (sb_integrator)i;
    return SB_OK;
}

const char *const *sb_design_number_keys(void)
{
    return number_keys;
}

const char *const *sb_design_keys(void)
{
    return all_keys;
}
