/* design.c: design files (designs/NAME.yaml) to and from sb_design, and the physical checks
 * of a design (see design.h).
 *
 * One table, SB_DESIGN_KEYS below, lists every key of a design file in file order with its
 * struct field, its unit scale (file units to SI), its default and its allowed range in file
 * units. The parser, the writer, the defaults, the validation ranges and get/set by key path
 * all walk that table. The relations between fields that the section needs (r_p < r_s < R_b,
 * the scoop and the cavity lie on the petal...) are geometry.c's margins (sb_petal_margins),
 * reported here at the file position of their key; validate_design() interleaves them with
 * the ranges in file order. Depends on design.h, geometry.h, units.h, yamlutil.h (libyaml). */
#include "sabot/design.h"

#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/yamlutil.h"
#include "sabot/geometry.h"
#include "sabot/units.h"

#define SB_FIELD_MAX 256

/* ---- the key table ---- */

typedef enum {
    K_REAL,  /* double, scaled by scale */
    K_INT,   /* int */
    K_LONG,  /* long */
    K_BOOL,  /* int 0/1 */
    K_ENUM,  /* an enum field, one of words */
    K_STRING /* char[SB_NAME_MAX] */
} key_type;

enum {
    KF_REQUIRED = 1,   /* required whenever its section is present */
    KF_ZERO_UNSET = 2, /* 0 in the struct means "not set": never written, and 0 rejected in files */
    KF_RING_HEIGHT = 4, /* default R_b - r_s (full ring height) */
    KF_AUTO = 8         /* also takes the word `auto`, stored as SB_AUTO (written as auto) */
};

typedef struct design_key {
    const char *path;     /* dotted key path, units in the last word */
    size_t off;           /* offset of the field in sb_design */
    double scale;         /* SI value = file value * scale */
    double def;           /* default, file units (enums: word index; bools: 0/1) */
    double lo, hi;        /* allowed range, file units */
    int lo_open, hi_open; /* 1: the bound itself is excluded */
    unsigned flags;       /* KF_* */
    key_type type;
    const char *const *words; /* K_ENUM */
    const char *doc;          /* comment written beside the key */
} design_key;

static const char *const le_words[] = {"blunt", "ring", NULL};
static const char *const side_words[] = {"outer", "inner", NULL};
static const char *const windward_words[] = {"shock-train", "none", NULL};
static const char *const venting_words[] = {"lateral", "none", NULL};
static const char *const mode_words[] = {"cg", "heel", "contact", NULL};
static const char *const integrator_words[] = {"cvode", "rk4", NULL};

/* Ranges: lo, hi, lo_open, hi_open (file units). */
#define ANY -INFINITY, INFINITY, 0, 0
#define GT(a) (a), INFINITY, 1, 0
#define GE(a) (a), INFINITY, 0, 0
#define OPEN(a, b) (a), (b), 1, 1   /* (a, b) */
#define LOPEN(a, b) (a), (b), 1, 0  /* (a, b] */
#define CLOSED(a, b) (a), (b), 0, 0 /* [a, b] */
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
    NUM("geometry.projectile_radius_mm", geom.r_p, SB_M_PER_MM, 4.0, GT(0), REQ,                   \
        "r_p, projectile (dart) radius")                                                           \
    NUM("geometry.bore_radius_mm", geom.R_b, SB_M_PER_MM, 12.5, GT(0), REQ,                        \
        "R_b, bore radius, > r_p")                                                                 \
    NUM("geometry.petal_length_mm", geom.L, SB_M_PER_MM, 45.0, GT(0), REQ, "L, petal length")      \
    NUM("geometry.sector_angle_deg", geom.sector, SB_RAD_PER_DEG, 120.0, LOPEN(0, 180), OPT,       \
        "sector angle of one petal (zeta = half of it)")                                           \
    NUM("geometry.density_kg_m3", geom.density, 1.0, 2800.0, GT(0), REQ, "material density")       \
    ENUM("geometry.leading_edge", geom.leading_edge, le_words, SB_LE_BLUNT, REQ,                   \
         "blunt face (conventional) or bore-rider ring (lift separation)")                         \
    NUM("geometry.scoop.position_mm", geom.xi_ls, SB_M_PER_MM, 0.0, GE(0), REQ,                    \
        "xi_ls, axial position of the scoop's top, rearward of the leading edge")                  \
    NUM("geometry.scoop.radius_mm", geom.r_s, SB_M_PER_MM, 9.0, GT(0), REQ,                        \
        "r_s, radius of the scoop's top, r_p < r_s < R_b")                                         \
    NUM("geometry.scoop.angle_deg", geom.delta_s, SB_RAD_PER_DEG, 35.0, OPEN(0, 90), REQ,          \
        "delta_s, scoop cone inclination to the axis")                                             \
    NUM("geometry.ring.chamfer_angle_deg", geom.chamfer_angle, SB_RAD_PER_DEG, 25.0, OPEN(0, 90),  \
        OPT, "ring leading-edge chamfer angle to the axis")                                        \
    ENUM("geometry.ring.chamfer_side", geom.chamfer_side, side_words, SB_CHAMFER_OUTER, OPT,       \
         "side of the ring the chamfer cuts")                                                      \
    NUM("geometry.ring.chamfer_height_mm", geom.chamfer_height, SB_M_PER_MM, 3.5, GE(0),           \
        OPT | KF_RING_HEIGHT, "radial extent of the chamfer, <= R_b - r_s (default: all of it)")   \
    NUM("geometry.ring.web_fraction", geom.web_fraction, 1.0, 0.2, CLOSED(0, 1), OPT,              \
        "web mass as a fraction of the volume under the ring")                                     \
    NUM("geometry.cavity.start_mm", geom.xi_c, SB_M_PER_MM, 22.2, GE(0), REQ,                      \
        "xi_c, cavity start on the inner face")                                                    \
    NUM("geometry.cavity.length_mm", geom.cav_l, SB_M_PER_MM, 8.0, GT(0), REQ, "l, cavity length") \
    NUM("geometry.cavity.amplitude_mm", geom.cav_h, SB_M_PER_MM, 0.0, GE(0), REQ,                  \
        "h, cavity depth amplitude, d(s) = h sin(pi s / l), < R_b - r_p")                          \
    BOOL("geometry.cavity.pressurised", geom.cav_pressurised, 1, OPT,                              \
         "holes carry the chamber pressure into the cavity")                                       \
    NUM("mass.petal_mass_kg", mass.petal_mass, 1.0, 0.0, GT(0), OPT | KF_ZERO_UNSET,               \
        "fixes the petal mass by scaling the density")                                             \
    NUM("mass.explicit.mass_kg", mass.mass, 1.0, 0.0, GT(0), REQ, "petal mass")                    \
    NUM("mass.explicit.xi_cg_mm", mass.xi_cg, SB_M_PER_MM, 0.0, GE(0), REQ,                        \
        "CG rearward of the leading edge, in [0, L]")                                              \
    NUM("mass.explicit.r_cg_mm", mass.r_cg, SB_M_PER_MM, 0.0, GT(0), REQ,                          \
        "CG radius, in [r_p, R_b]")                                                                \
    NUM("mass.explicit.Iyy_kg_m2", mass.Iyy, 1.0, 0.0, GT(0), REQ,                                 \
        "pitch moment of inertia about the CG")                                                    \
    NUM("flight.mach", flight.mach, 1.0, 3.0, GT(1), REQ, "free-stream Mach number")               \
    NUM("flight.p_inf_Pa", flight.p_inf, 1.0, 101325.0, GT(0), REQ, "free-stream pressure")        \
    NUM("flight.T_inf_K", flight.T_inf, 1.0, 288.15, GT(0), REQ, "free-stream temperature")        \
    NUM("flight.gamma", flight.gamma, 1.0, 1.4, LOPEN(1, 5.0 / 3.0), OPT,                          \
        "ratio of specific heats")                                                                 \
    NUM("flight.R_J_kgK", flight.R_gas, 1.0, 287.05, GT(0), OPT, "gas constant of air")            \
    ENUM("model.windward", model.windward, windward_words, SB_WINDWARD_SHOCK_TRAIN, OPT,           \
         "inner-face gap model")                                                                   \
    ENUM("model.gap_venting", model.venting, venting_words, SB_VENT_LATERAL, OPT,                  \
         "gap sides open to the slots between petals, or sealed")                                  \
    NUM("model.pressure_recovery", model.eta, 1.0, 1.0, LOPEN(0, 1), OPT,                          \
        "eta, chamber pressure recovery factor")                                                   \
    BOOL("model.expansion", model.expansion, 0, OPT, "Prandtl-Meyer expansion on leeward faces")   \
    INT("model.max_reflection_cells", model.max_cells, 200, CLOSED(1, 1000), OPT,                  \
        "shock-train cells before the quasi-1-D limit")                                            \
    NUM("model.gap_threshold_mm", model.gap_threshold, SB_M_PER_MM, SB_AUTO, CLOSED(0, 100),       \
        OPT | KF_AUTO,                                                                             \
        "h_v, viscous limit of the gap: below it the gap is blocked (auto: boundary layer, 0: "    \
        "inviscid)")                                                                               \
    NUM("contact.stiffness_N_m", contact.stiffness, 1.0, 0.0, GE(0), OPT,                          \
        "penalty stiffness, 0 = derived default")                                                  \
    NUM("contact.damping_Ns_m", contact.damping, 1.0, -1.0, ANY, OPT,                              \
        "penalty damping, < 0 = derived default")                                                  \
    NUM("initial.u_mps", init.u, 1.0, 0.0, ANY, OPT, "axial CG velocity relative to the dart")     \
    NUM("initial.w_mps", init.w, 1.0, 0.0, ANY, OPT, "radial CG velocity relative to the dart")    \
    NUM("initial.q_degps", init.q, SB_RAD_PER_DEG, 0.0, ANY, OPT, "pitch rate, nose-up positive")  \
    ENUM("run.mode", run.mode, mode_words, SB_MODE_CG, OPT, "rotation mode")                       \
    ENUM("run.integrator", run.integrator, integrator_words, SB_INTEGRATOR_CVODE, OPT,             \
         "ODE integrator")                                                                         \
    NUM("run.until_downrange_m", run.until_downrange, 1.0, 6.0, LOPEN(0, 1000), OPT,               \
        "end of the run, downrange distance")                                                      \
    NUM("run.separation_clearance_mm", run.separation_clearance, SB_M_PER_MM, 1.0, GT(0), OPT,     \
        "clearance that counts as separated")                                                      \
    NUM("run.rtol", run.rtol, 1.0, 1e-8, CLOSED(1e-14, 1e-2), OPT, "CVODE relative tolerance")     \
    NUM("run.atol_m", run.atol_length, 1.0, 1e-9, GT(0), OPT, "absolute tolerance on positions")   \
    NUM("run.rk4_step_s", run.rk4_step, 1.0, 2e-7, LOPEN(0, 1e-3), OPT, "RK4 fixed step")          \
    NUM("run.output_interval_m", run.output_interval, 1.0, 0.01, GT(0), OPT,                       \
        "downrange distance between output samples")                                               \
    LNG("run.max_steps", run.max_steps, 50000, GE(100), OPT, "integrator step limit")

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

static const design_key keys[] = {
    SB_DESIGN_KEYS(ROW_NUM, ROW_INT, ROW_LNG, ROW_BOOL, ROW_ENUM, ROW_STR)};
#define NKEYS (sizeof keys / sizeof keys[0])

static const char *const number_keys[] = {
    SB_DESIGN_KEYS(PATH_OF, PATH_OF, PATH_OF, NO_PATH, NO_PATH, NO_PATH) NULL};

_Static_assert(sizeof(sb_leading_edge) == sizeof(int) && sizeof(sb_chamfer_side) == sizeof(int) &&
                   sizeof(sb_windward_model) == sizeof(int) &&
                   sizeof(sb_gap_venting) == sizeof(int) && sizeof(sb_mode) == sizeof(int) &&
                   sizeof(sb_integrator) == sizeof(int),
               "enum fields are stored through int");

/* Sections: a mapping in the file. A flagged section sets (and is written only with) an int
 * flag of the struct: geometry.cavity -> has_cavity, mass.explicit -> has_explicit. */
typedef struct design_section {
    const char *path;
    int required;
    int flagged;
    size_t flag_off;
    const char *doc;
} design_section;

static const design_section sections[] = {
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
#define NSECTIONS (sizeof sections / sizeof sections[0])

/* ---- table helpers ---- */

static double *real_field(sb_design *d, const design_key *k)
{
    return (double *)(void *)((char *)d + k->off);
}

static int *int_field(sb_design *d, const design_key *k)
{
    return (int *)(void *)((char *)d + k->off);
}

static long *long_field(sb_design *d, const design_key *k)
{
    return (long *)(void *)((char *)d + k->off);
}

/* Read-only views for const designs. */
static double real_value(const sb_design *d, const design_key *k)
{
    return *(const double *)(const void *)((const char *)d + k->off);
}

static int int_value(const sb_design *d, const design_key *k)
{
    return *(const int *)(const void *)((const char *)d + k->off);
}

static long long_value(const sb_design *d, const design_key *k)
{
    return *(const long *)(const void *)((const char *)d + k->off);
}

static int is_numeric(const design_key *k)
{
    return k->type == K_REAL || k->type == K_INT || k->type == K_LONG;
}

static const design_key *find_key(const char *path)
{
    for (size_t i = 0; i < NKEYS; i++)
        if (strcmp(keys[i].path, path) == 0) return &keys[i];
    return NULL;
}

/* The last word of a dotted path. */
static const char *leaf(const char *path)
{
    const char *dot = strrchr(path, '.');
    return dot ? dot + 1 : path;
}

/* 1 when path's parent section is exactly sec ("" for the top level). */
static int is_child_of(const char *path, const char *sec)
{
    const char *dot = strrchr(path, '.');
    size_t plen = dot ? (size_t)(dot - path) : 0;
    return strlen(sec) == plen && strncmp(path, sec, plen) == 0;
}

/* The section a key belongs to (NULL for a top-level key). */
static const design_section *section_of(const char *path)
{
    for (size_t i = 0; i < NSECTIONS; i++)
        if (is_child_of(path, sections[i].path)) return &sections[i];
    return NULL;
}

/* A key is active unless it sits in a flagged section whose flag is off. */
static int key_active(const sb_design *d, const design_key *k)
{
    const design_section *s = section_of(k->path);
    if (!s || !s->flagged) return 1;
    return *(const int *)(const void *)((const char *)d + s->flag_off) != 0;
}

/* The shortest %.Ng text (N = 1..17) that strtod reads back as exactly x ("120", not
 * "1.2e+02"); returns its length. */
static size_t format_exact(char *buf, size_t len, double x)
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
    return format_exact(buf, sizeof buf, x);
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
static double file_value(double si, double scale)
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

/* "(0, 180]", "> 0", ">= 100", "any finite number". */
static void range_text(char *buf, size_t len, const design_key *k)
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

static int in_range(double x, const design_key *k)
{
    if (!isfinite(x)) return 0;
    double lo = k->lo * k->scale, hi = k->hi * k->scale; /* same product as the parser's */
    if (k->lo_open ? !(x > lo) : !(x >= lo)) return 0;
    if (k->hi_open ? !(x < hi) : !(x <= hi)) return 0;
    return 1;
}

/* Full ring height R_b - r_s, computed in mm so it is a value a file can hold exactly. */
static double ring_height(double R_b_mm, double r_s_mm)
{
    return (R_b_mm - r_s_mm) * SB_M_PER_MM;
}

/* ---- defaults, names ---- */

/* A KF_AUTO key holding SB_AUTO (the word `auto` in a file). */
static int holds_auto(const design_key *k, double si)
{
    return (k->flags & KF_AUTO) && si == SB_AUTO;
}

static void set_default(sb_design *d, const design_key *k)
{
    switch (k->type) {
    case K_REAL:
        *real_field(d, k) = holds_auto(k, k->def) ? SB_AUTO : k->def * k->scale;
        break;
    case K_INT:
    case K_BOOL:
    case K_ENUM:
        *int_field(d, k) = (int)k->def;
        break;
    case K_LONG:
        *long_field(d, k) = (long)k->def;
        break;
    case K_STRING:
        break;
    }
}

void sb_design_defaults(sb_design *d)
{
    memset(d, 0, sizeof *d);
    snprintf(d->name, sizeof d->name, "default");
    for (size_t i = 0; i < NKEYS; i++)
        set_default(d, &keys[i]);
    d->geom.chamfer_height = ring_height(find_key("geometry.bore_radius_mm")->def,
                                         find_key("geometry.scoop.radius_mm")->def);
}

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

/* ---- validation ---- */

typedef struct key_pos {
    int line, col; /* 0 = not from the file */
} key_pos;

typedef struct vctx {
    const char *where;  /* file name or "design 'NAME'" */
    const key_pos *pos; /* per key (index into keys[]), or NULL */
    char *err;
    size_t errlen;
} vctx;

/* "WHERE:LINE:COL: error: FIELD: message", the position being that of field's value. */
__attribute__((format(printf, 3, 4))) static int verr(const vctx *v, const char *field,
                                                      const char *fmt, ...)
{
    if (!v->err || v->errlen == 0) return SB_ERR_INPUT;
    const design_key *k = find_key(field);
    const key_pos *p = (k && v->pos) ? &v->pos[k - keys] : NULL;
    int n;
    if (p && p->line > 0)
        n = snprintf(v->err, v->errlen, "%s:%d:%d: error: %s: ", v->where, p->line, p->col, field);
    else
        n = snprintf(v->err, v->errlen, "%s: error: %s: ", v->where, field);
    if (n >= 0 && (size_t)n < v->errlen) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(v->err + n, v->errlen - (size_t)n, fmt, ap);
        va_end(ap);
    }
    return SB_ERR_INPUT;
}

/* Relations between fields. The geometric ones are geometry.c's margins (sb_petal_margins,
 * the same test sb_petal_build and the objective apply): each is reported at its key, right
 * after the range check of the last key it depends on (its `after`), once that key and every
 * key before it in the table are in range, so the first error reported is the first one in
 * file order. The explicit mass properties' relations are design.c's own (the section does not
 * depend on them). */

static int rel_cg_axial(const sb_design *d, const vctx *v)
{
    if (d->mass.xi_cg <= d->geom.L) return SB_OK;
    return verr(v, "mass.explicit.xi_cg_mm", "%g is not on the petal (allowed: [0, %g])",
                d->mass.xi_cg * SB_MM_PER_M, d->geom.L * SB_MM_PER_M);
}

static int rel_cg_radial(const sb_design *d, const vctx *v)
{
    const sb_geometry *g = &d->geom;
    if (d->mass.r_cg >= g->r_p && d->mass.r_cg <= g->R_b) return SB_OK;
    return verr(v, "mass.explicit.r_cg_mm",
                "%g is not between the projectile and the bore (allowed: [%g, %g])",
                d->mass.r_cg * SB_MM_PER_M, g->r_p * SB_MM_PER_M, g->R_b * SB_MM_PER_M);
}

typedef int (*relation_fn)(const sb_design *d, const vctx *v);

static const struct {
    const char *after; /* key path the relation is checked after */
    relation_fn check;
} relations[] = {
    {"mass.explicit.xi_cg_mm", rel_cg_axial},
    {"mass.explicit.r_cg_mm", rel_cg_radial},
};

/* The first geometric margin not met among those checked after key `after`. */
static int check_margins(const sb_design *d, const sb_margins *ms, const char *after, const vctx *v)
{
    for (int i = 0; i < SB_NMARGINS; i++) {
        const sb_margin *m = &ms->m[i];
        if (m->met || strcmp(m->after, after) != 0) continue;
        char msg[512];
        sb_margin_message(d, ms, (sb_margin_id)i, msg, sizeof msg);
        return verr(v, m->key, "%s", msg);
    }
    return SB_OK;
}

/* The table's ranges and the relations, in table order. */
static int validate_design(const sb_design *d, const vctx *v)
{
    char range[96];
    if (d->name[0] == '\0') return verr(v, "name", "empty (allowed: a non-empty string)");
    sb_margins ms;
    sb_petal_margins(d, &ms);
    for (size_t i = 0; i < NKEYS; i++) {
        const design_key *k = &keys[i];
        if (!is_numeric(k) || !key_active(d, k)) continue;
        double x = k->type == K_REAL  ? real_value(d, k)
                   : k->type == K_INT ? (double)int_value(d, k)
                                      : (double)long_value(d, k);
        if ((k->flags & KF_ZERO_UNSET) && x == 0.0) continue;
        if (k->type == K_REAL && holds_auto(k, x)) continue;
        if (!in_range(x, k)) {
            range_text(range, sizeof range, k);
            if (!isfinite(x)) return verr(v, k->path, "not a finite number (allowed: %s)", range);
            return verr(v, k->path, "%g is out of range (allowed: %s)", x / k->scale, range);
        }
        int rc = check_margins(d, &ms, k->path, v);
        if (rc != SB_OK) return rc;
        for (size_t r = 0; r < sizeof relations / sizeof relations[0]; r++) {
            if (strcmp(relations[r].after, k->path) != 0) continue;
            rc = relations[r].check(d, v);
            if (rc != SB_OK) return rc;
        }
    }
    return SB_OK;
}

int sb_design_validate(const sb_design *d, char *err, size_t errlen)
{
    char where[SB_PATH_MAX + SB_NAME_MAX];
    if (d->source[0])
        snprintf(where, sizeof where, "%s", d->source);
    else
        snprintf(where, sizeof where, "design '%s'", d->name);
    vctx v = {where, NULL, err, errlen};
    return validate_design(d, &v);
}

/* ---- parsing ---- */

typedef struct pctx {
    sb_design *d;
    key_pos pos[NKEYS];
    double fileval[NKEYS]; /* numbers as written in the file */
    int seen[NKEYS];
    char *err;
    size_t errlen;
} pctx;

/* Allowed words of section sec: its keys and its subsections. */
static void allowed_words(const char *sec, const char **words, size_t cap)
{
    size_t n = 0;
    for (size_t i = 0; i < NKEYS && n + 1 < cap; i++)
        if (is_child_of(keys[i].path, sec)) words[n++] = leaf(keys[i].path);
    for (size_t i = 0; i < NSECTIONS && n + 1 < cap; i++)
        if (is_child_of(sections[i].path, sec)) words[n++] = leaf(sections[i].path);
    if (sec[0] == '\0' && n + 1 < cap) words[n++] = "description";
    words[n] = NULL;
}

static int parse_key(pctx *c, size_t i, sb_ynode val)
{
    const design_key *k = &keys[i];
    sb_design *d = c->d;
    double x;
    long l;
    int rc = SB_OK, b = 0, idx = 0;
    switch (k->type) {
    case K_REAL:
        if ((k->flags & KF_AUTO) && sb_ynode_scalar(val) &&
            strcmp(sb_ynode_scalar(val), "auto") == 0) {
            c->fileval[i] = SB_AUTO;
            *real_field(d, k) = SB_AUTO;
            break;
        }
        rc = sb_ynode_number(val, k->path, &x, c->err, c->errlen);
        if (rc != SB_OK && (k->flags & KF_AUTO) && sb_ynode_present(val)) {
            char range[96];
            range_text(range, sizeof range, k);
            return sb_yerr(val, k->path, c->err, c->errlen,
                           "expected a number or the word auto (allowed: %s)", range);
        }
        if (rc != SB_OK) break;
        if (holds_auto(k, x * k->scale)) {
            /* a number that would read as the auto sentinel (-1000 mm) is out of range */
            char range[96];
            range_text(range, sizeof range, k);
            return sb_yerr(val, k->path, c->err, c->errlen, "%g is out of range (allowed: %s)", x,
                           range);
        }
        if ((k->flags & KF_ZERO_UNSET) && x == 0.0) {
            char range[96];
            range_text(range, sizeof range, k);
            return sb_yerr(val, k->path, c->err, c->errlen,
                           "0 is not allowed; leave the key out to leave it unset (allowed: %s)",
                           range);
        }
        c->fileval[i] = x;
        *real_field(d, k) = x * k->scale;
        break;
    case K_INT:
    case K_LONG: {
        long lo =
            isfinite(k->lo) ? (long)ceil(k->lo) : (k->type == K_INT ? (long)INT_MIN : LONG_MIN);
        long hi =
            isfinite(k->hi) ? (long)floor(k->hi) : (k->type == K_INT ? (long)INT_MAX : LONG_MAX);
        rc = sb_ynode_integer(val, k->path, lo, hi, &l, c->err, c->errlen);
        if (rc != SB_OK) break;
        if (k->type == K_INT)
            *int_field(d, k) = (int)l;
        else
            *long_field(d, k) = l;
        c->fileval[i] = (double)l;
        break;
    }
    case K_BOOL:
        rc = sb_ynode_bool(val, k->path, &b, c->err, c->errlen);
        if (rc == SB_OK) *int_field(d, k) = b;
        break;
    case K_ENUM:
        rc = sb_ynode_enum(val, k->path, k->words, &idx, c->err, c->errlen);
        if (rc == SB_OK) *int_field(d, k) = idx;
        break;
    case K_STRING:
        rc = sb_ynode_string(val, k->path, d->name, sizeof d->name, c->err, c->errlen);
        break;
    }
    if (rc != SB_OK) return rc;
    c->seen[i] = 1;
    c->pos[i].line = sb_ynode_line(val);
    c->pos[i].col = sb_ynode_col(val);
    return SB_OK;
}

static int parse_section(pctx *c, sb_ynode map, const char *sec)
{
    const char *words[64];
    allowed_words(sec, words, sizeof words / sizeof words[0]);
    int rc = sb_ymap_check_keys(map, words, sec, c->err, c->errlen);
    if (rc != SB_OK) return rc;
    /* "description" is a free comment of the file, checked for type and not stored. */
    if (sec[0] == '\0') {
        char desc[4096];
        rc = sb_yget_string_opt(map, "description", "", desc, sizeof desc, c->err, c->errlen);
        if (rc != SB_OK) return rc;
    }
    for (size_t i = 0; i < NKEYS; i++) {
        if (!is_child_of(keys[i].path, sec)) continue;
        sb_ynode val = sb_ymap_get(map, leaf(keys[i].path));
        if (!sb_ynode_present(val)) {
            if (keys[i].flags & KF_REQUIRED)
                return sb_yerr(map, keys[i].path, c->err, c->errlen, "missing required field");
            continue;
        }
        rc = parse_key(c, i, val);
        if (rc != SB_OK) return rc;
    }
    for (size_t i = 0; i < NSECTIONS; i++) {
        const design_section *s = &sections[i];
        if (!is_child_of(s->path, sec)) continue;
        sb_ynode sub = sb_ymap_get(map, leaf(s->path));
        if (!sb_ynode_present(sub)) {
            if (s->required)
                return sb_yerr(map, s->path, c->err, c->errlen, "missing required section");
            continue;
        }
        if (!sb_ynode_is_map(sub))
            return sb_yerr(sub, s->path, c->err, c->errlen,
                           "expected a section (a mapping of keys), found %s", sb_ynode_kind(sub));
        if (s->flagged) *(int *)(void *)((char *)c->d + s->flag_off) = 1;
        rc = parse_section(c, sub, s->path);
        if (rc != SB_OK) return rc;
    }
    return SB_OK;
}

static int parse_doc(sb_yaml_doc *doc, sb_design *d, char *err, size_t errlen)
{
    pctx *c = calloc(1, sizeof *c);
    if (!c)
        return sb_fail(err, errlen, SB_ERR_NOMEM, "%s: error: out of memory", sb_yaml_name(doc));
    c->d = d;
    c->err = err;
    c->errlen = errlen;
    sb_design_defaults(d);
    d->name[0] = '\0';
    snprintf(d->source, sizeof d->source, "%s", sb_yaml_name(doc));
    sb_ynode root = sb_yaml_root(doc);
    int rc;
    if (!sb_ynode_is_map(root))
        rc = sb_yerr(root, "document", err, errlen,
                     "expected a design (a mapping of sections), found %s", sb_ynode_kind(root));
    else
        rc = parse_section(c, root, "");
    if (rc == SB_OK) {
        for (size_t i = 0; i < NKEYS; i++) {
            if ((keys[i].flags & KF_RING_HEIGHT) && !c->seen[i]) {
                const design_key *rb = find_key("geometry.bore_radius_mm");
                const design_key *rs = find_key("geometry.scoop.radius_mm");
                *real_field(d, &keys[i]) =
                    ring_height(c->fileval[rb - keys], c->fileval[rs - keys]);
            }
        }
        vctx v = {sb_yaml_name(doc), c->pos, err, errlen};
        rc = validate_design(d, &v);
    }
    free(c);
    return rc;
}

int sb_design_load(const char *path, sb_design *d, char *err, size_t errlen)
{
    sb_yaml_doc *doc;
    int rc = sb_yaml_load_file(path, &doc, err, errlen);
    if (rc != SB_OK) return rc;
    rc = parse_doc(doc, d, err, errlen);
    sb_yaml_free(doc);
    return rc;
}

int sb_design_load_string(const char *text, const char *name, sb_design *d, char *err,
                          size_t errlen)
{
    sb_yaml_doc *doc;
    int rc = sb_yaml_load_string(text, name, &doc, err, errlen);
    if (rc != SB_OK) return rc;
    rc = parse_doc(doc, d, err, errlen);
    sb_yaml_free(doc);
    return rc;
}

/* ---- writing ---- */

static void write_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        if (*p == '"' || *p == '\\')
            fprintf(f, "\\%c", *p);
        else if (*p < 0x20 || *p == 0x7f)
            fprintf(f, "\\x%02x", *p);
        else
            fputc(*p, f);
    }
    fputc('"', f);
}

/* Depth of a dotted path: "a" 0, "a.b" 1. */
static int depth_of(const char *path)
{
    int n = 0;
    for (; *path; path++)
        n += *path == '.';
    return n;
}

/* Number of leading path components that a and b share ("geometry.scoop", "geometry.ring": 1). */
static int common_depth(const char *a, const char *b)
{
    int n = 0;
    size_t i = 0;
    if (!*a || !*b) return 0;
    for (;; i++) {
        int end_a = a[i] == '.' || a[i] == '\0', end_b = b[i] == '.' || b[i] == '\0';
        if (end_a || end_b) {
            if (!(end_a && end_b)) return n;
            n++;
            if (a[i] == '\0' || b[i] == '\0') return n;
        } else if (a[i] != b[i]) {
            return n;
        }
    }
}

/* Writes the headers of section sec that are not open yet (open: the section of the last key
 * written), and makes sec the open one. */
static void open_section(FILE *f, const char *sec, char *open, size_t openlen)
{
    if (strcmp(sec, open) == 0) return;
    int keep = common_depth(open, sec), comp = 0;
    char part[SB_FIELD_MAX];
    for (size_t j = 0;; j++) {
        if (sec[j] == '.' || sec[j] == '\0') {
            if (comp >= keep) {
                memcpy(part, sec, j);
                part[j] = '\0';
                const char *doc = "";
                for (size_t s = 0; s < NSECTIONS; s++)
                    if (strcmp(sections[s].path, part) == 0) doc = sections[s].doc;
                if (comp == 0) fputc('\n', f);
                fprintf(f, "%*s%s:", 2 * comp, "", leaf(part));
                if (*doc) fprintf(f, "  # %s", doc);
                fputc('\n', f);
            }
            comp++;
            if (sec[j] == '\0') break;
        }
    }
    snprintf(open, openlen, "%s", sec);
}

int sb_design_write(const sb_design *d, FILE *f, char *err, size_t errlen)
{
    char open[SB_FIELD_MAX] = "", sec[SB_FIELD_MAX], num[64], range[96];
    const char *skipped = "";
    fprintf(f,
            "# sabot design file, written by sabot %s. Units are in the key names; every "
            "number\n# is written so that it reads back to the same binary value.\n",
            SABOT_VERSION);
    if (d->source[0]) fprintf(f, "# from: %s\n", d->source);
    for (size_t i = 0; i < NKEYS; i++) {
        const design_key *k = &keys[i];
        const char *dot = strrchr(k->path, '.');
        size_t slen = dot ? (size_t)(dot - k->path) : 0;
        memcpy(sec, k->path, slen);
        sec[slen] = '\0';
        if (!key_active(d, k)) {
            if (strcmp(skipped, section_of(k->path)->path) != 0) {
                skipped = section_of(k->path)->path;
                fprintf(f, "# %s: none (%s)\n", skipped, section_of(k->path)->doc);
            }
            continue;
        }
        if ((k->flags & KF_ZERO_UNSET) && k->type == K_REAL && real_value(d, k) == 0.0) {
            fprintf(f, "# %s: not set (%s)\n", k->path, k->doc);
            continue;
        }
        if (slen) open_section(f, sec, open, sizeof open);
        fprintf(f, "%*s%s: ", 2 * depth_of(k->path), "", leaf(k->path));
        switch (k->type) {
        case K_REAL:
            if (holds_auto(k, real_value(d, k))) {
                fputs("auto", f);
                break;
            }
            format_exact(num, sizeof num, file_value(real_value(d, k), k->scale));
            fputs(num, f);
            break;
        case K_INT:
            fprintf(f, "%d", int_value(d, k));
            break;
        case K_LONG:
            fprintf(f, "%ld", long_value(d, k));
            break;
        case K_BOOL:
            fputs(int_value(d, k) ? "true" : "false", f);
            break;
        case K_ENUM: {
            int w = int_value(d, k), nw = 0;
            while (k->words[nw])
                nw++;
            fputs(w >= 0 && w < nw ? k->words[w] : "?", f);
            break;
        }
        case K_STRING:
            write_string(f, d->name);
            break;
        }
        if (is_numeric(k)) {
            range_text(range, sizeof range, k);
            fprintf(f, "  # %s (allowed: %s)\n", k->doc, range);
        } else if (k->type == K_ENUM) {
            char list[128] = "";
            for (size_t w = 0; k->words[w]; w++)
                snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", w ? " | " : "",
                         k->words[w]);
            fprintf(f, "  # %s: %s\n", k->doc, list);
        } else {
            fprintf(f, "  # %s\n", k->doc);
        }
    }
    if (fflush(f) != 0 || ferror(f))
        return sb_fail(err, errlen, SB_ERR_IO, "cannot write design '%s'", d->name);
    return SB_OK;
}

/* ---- numeric parameters by key path ---- */

int sb_design_get_number(const sb_design *d, const char *key, double *value)
{
    const design_key *k = key ? find_key(key) : NULL;
    if (!k || !is_numeric(k)) return SB_ERR_INPUT;
    switch (k->type) {
    case K_REAL:
        *value = holds_auto(k, real_value(d, k)) ? SB_AUTO : file_value(real_value(d, k), k->scale);
        break;
    case K_INT:
        *value = int_value(d, k);
        break;
    default:
        *value = (double)long_value(d, k);
        break;
    }
    return SB_OK;
}

int sb_design_set_number(sb_design *d, const char *key, double value, char *err, size_t errlen)
{
    const design_key *k = key ? find_key(key) : NULL;
    if (!k) {
        const char *near = key ? sb_suggest(key, number_keys) : NULL;
        if (near)
            return sb_fail(err, errlen, SB_ERR_INPUT,
                           "%s: unknown design parameter: did you mean '%s'?", key, near);
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "%s: unknown design parameter (allowed: the numeric keys of a design file, "
                       "e.g. geometry.scoop.position_mm)",
                       key ? key : "(null)");
    }
    if (!is_numeric(k))
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "%s: not a numeric parameter (allowed: numeric keys only)", key);
    if (!isfinite(value))
        return sb_fail(err, errlen, SB_ERR_INPUT, "%s: %g is not a finite number", key, value);
    if (k->type != K_REAL) {
        double lim = k->type == K_INT ? (double)INT_MAX : 9.2e18;
        if (value != floor(value) || fabs(value) > lim)
            return sb_fail(err, errlen, SB_ERR_INPUT, "%s: %.17g is not an integer", key, value);
    }
    switch (k->type) {
    case K_REAL:
        *real_field(d, k) = holds_auto(k, value) ? SB_AUTO : value * k->scale;
        break;
    case K_INT:
        *int_field(d, k) = (int)value;
        break;
    default:
        *long_field(d, k) = (long)value;
        break;
    }
    const design_section *s = section_of(k->path);
    if (s && s->flagged) *(int *)(void *)((char *)d + s->flag_off) = 1;
    return SB_OK;
}

const char *const *sb_design_number_keys(void)
{
    return number_keys;
}
