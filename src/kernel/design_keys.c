/* design_keys.c: the key table of design files (designs/NAME.yaml), as rows of the one
 * key-table engine (core/keytable.h), and the enum word lists.
 *
 * One table, SB_DESIGN_KEYS below, lists every key and section of a design file in file order
 * with its struct field, its unit scale (file units to SI), its default and its allowed range
 * in file units. The parser (design_parse.c: sb_keytable_read), the writer (design_write.c:
 * sb_keytable_write), the defaults (sb_keytable_defaults), the validation ranges of a design
 * from a file or built in code (design.c: sb_keytable_check, with the relations between keys)
 * and get/set by key path all walk that table; the command line's overrides check its ranges
 * too (sb_design_check_range). Depends on design_impl.h, design.h, keytable.h, units.h. */
#include "kernel/design_impl.h"

#include <math.h>
#include <stddef.h>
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

/* Ranges: lo, hi and which bounds are open (file units). */
#define ANY -INFINITY, INFINITY, 0
#define GT(a) (a), INFINITY, SB_KEY_LO_OPEN
#define GE(a) (a), INFINITY, 0
#define OPEN(a, b) (a), (b), SB_KEY_LO_OPEN | SB_KEY_HI_OPEN /* (a, b) */
#define LOPEN(a, b) (a), (b), SB_KEY_LO_OPEN                 /* (a, b] */
#define CLOSED(a, b) (a), (b), 0                             /* [a, b] */
/* Physical ranges: every value a file or a program gives is one a sabot petal in flight can
 * have, so a value such as 1e-300 Pa is refused at its own key instead of failing later as a
 * step limit or a non-finite load elsewhere. Every length of the section is between 10 um
 * (below machining) and a metre, every position within a metre: [0.01, 1000] mm,
 * [0, 1000] mm. */
#define MM_LEN CLOSED(0.01, 1000)
#define MM_POS CLOSED(0, 1000)
/* A petal's mass and pitch inertia: a milligram-sized petal (1e-6 kg, 1e-12 kg m^2) to a
 * tonne; densities from a foam (1 kg/m^3) to above osmium's 22590 kg/m^3. */
#define KG_MASS CLOSED(1e-6, 1000)
#define KG_M2_INERTIA CLOSED(1e-12, 1000)
#define KG_M3_DENSITY CLOSED(1, 30000)
#define REQ SB_KEY_REQUIRED
#define OPT 0

/* X-macro over every key and section of a design file, in the order the writer writes them
 * (a section before its keys):
 *   TXT(path, doc)                                         a key the table does not store (a free
 *                                                          comment; flight.velocity_mps, which
 *                                                          design_parse.c turns into flight.mach)
 *   SEC(path, flags, doc)                                  a section
 *   SWS(path, member, flags, doc)                          a section that sets int member
 *   NUM(path, member, scale, default, range, flags, doc)   double, file units * scale = SI
 *   INT(path, member, default, range, flags, doc)          int
 *   LNG(path, member, default, range, flags, doc)          long
 *   BOOL(path, member, default, flags, doc)
 *   ENUM(path, member, words, default, flags, doc)         default is a word index
 *   STR(path, member, flags, doc)
 * Defaults of the required keys are the reference conventional design of docs/model.md s11. */
#define SB_DESIGN_KEYS(TXT, SEC, SWS, NUM, INT, LNG, BOOL, ENUM, STR)                              \
    TXT("description", "a free comment on the design, not stored")                                 \
    STR("name", name, REQ, "design name")                                                          \
    SEC("geometry", REQ, "meridian section of the petal")                                          \
    NUM("geometry.projectile_radius_mm", geom.r_p, SB_M_PER_MM, 4.0, MM_LEN, REQ,                  \
        "r_p, projectile (dart) radius")                                                           \
    NUM("geometry.bore_radius_mm", geom.R_b, SB_M_PER_MM, 12.5, MM_LEN, REQ,                       \
        "R_b, bore radius, > r_p")                                                                 \
    NUM("geometry.petal_length_mm", geom.L, SB_M_PER_MM, 45.0, MM_LEN, REQ, "L, petal length")     \
    NUM("geometry.sector_angle_deg", geom.sector, SB_RAD_PER_DEG, 120.0, CLOSED(1, 180), OPT,      \
        "sector angle of one petal (zeta = half of it), 1 to 180 deg (2 to 360 petals)")           \
    NUM("geometry.density_kg_m3", geom.density, 1.0, 2800.0, KG_M3_DENSITY, REQ,                   \
        "material density")                                                                        \
    ENUM("geometry.leading_edge", geom.leading_edge, le_words, SB_LE_BLUNT, REQ,                   \
         "blunt face (conventional) or bore-rider ring (lift separation)")                         \
    SEC("geometry.scoop", REQ, "primary lifting surface (conical scoop)")                          \
    NUM("geometry.scoop.position_mm", geom.xi_ls, SB_M_PER_MM, 0.0, MM_POS, REQ,                   \
        "xi_ls, axial position of the scoop's top, rearward of the leading edge")                  \
    NUM("geometry.scoop.radius_mm", geom.r_s, SB_M_PER_MM, 9.0, MM_LEN, REQ,                       \
        "r_s, radius of the scoop's top, r_p < r_s < R_b")                                         \
    NUM("geometry.scoop.angle_deg", geom.delta_s, SB_RAD_PER_DEG, 35.0, OPEN(0, 90), REQ,          \
        "delta_s, scoop cone inclination to the axis")                                             \
    SEC("geometry.ring", OPT, "bore-rider ring (used when leading_edge: ring)")                    \
    NUM("geometry.ring.chamfer_angle_deg", geom.chamfer_angle, SB_RAD_PER_DEG, 25.0, OPEN(0, 90),  \
        OPT, "ring leading-edge chamfer angle to the axis")                                        \
    ENUM("geometry.ring.chamfer_side", geom.chamfer_side, side_words, SB_CHAMFER_OUTER, OPT,       \
         "side of the ring the chamfer cuts")                                                      \
    NUM("geometry.ring.chamfer_height_mm", geom.chamfer_height, SB_M_PER_MM, 3.5, MM_POS,          \
        OPT | DK_RING_HEIGHT, "radial extent of the chamfer, <= R_b - r_s (default: all of it)")   \
    NUM("geometry.ring.web_fraction", geom.web_fraction, 1.0, 0.2, CLOSED(0, 1), OPT,              \
        "web mass as a fraction of the volume under the ring")                                     \
    SWS("geometry.cavity", geom.has_cavity, OPT, "sinusoidal cavity in the inner face")            \
    NUM("geometry.cavity.start_mm", geom.xi_c, SB_M_PER_MM, 22.2, MM_POS, REQ,                     \
        "xi_c, cavity start on the inner face")                                                    \
    NUM("geometry.cavity.length_mm", geom.cav_l, SB_M_PER_MM, 8.0, MM_LEN, REQ,                    \
        "l, cavity length")                                                                        \
    NUM("geometry.cavity.amplitude_mm", geom.cav_h, SB_M_PER_MM, 0.0, MM_POS, REQ,                 \
        "h, cavity depth amplitude, d(s) = h sin(pi s / l), < R_b - r_p")                          \
    BOOL("geometry.cavity.pressurised", geom.cav_pressurised, 1, OPT,                              \
         "holes carry the chamber pressure into the cavity")                                       \
    SEC("mass", OPT, "mass overrides")                                                             \
    NUM("mass.petal_mass_kg", mass.petal_mass, 1.0, 0.0, KG_MASS, OPT | SB_KEY_ZERO_UNSET,         \
        "fixes the petal mass by scaling the density")                                             \
    SWS("mass.explicit", mass.has_explicit, OPT,                                                   \
        "explicit mass properties, overriding the computed ones")                                  \
    NUM("mass.explicit.mass_kg", mass.mass, 1.0, 0.0, KG_MASS, REQ, "petal mass")                  \
    NUM("mass.explicit.xi_cg_mm", mass.xi_cg, SB_M_PER_MM, 0.0, MM_POS, REQ,                       \
        "CG rearward of the leading edge, in [0, L]")                                              \
    NUM("mass.explicit.r_cg_mm", mass.r_cg, SB_M_PER_MM, 0.0, MM_LEN, REQ,                         \
        "CG radius, in [r_p, R_b]")                                                                \
    NUM("mass.explicit.Iyy_kg_m2", mass.Iyy, 1.0, 0.0, KG_M2_INERTIA, REQ,                         \
        "pitch moment of inertia about the CG")                                                    \
    SWS("launch", launch.has_launch, OPT,                                                          \
        "launch loads: the petal at peak base pressure (docs/model.md s14)")                       \
    NUM("launch.base_pressure_MPa", launch.p_b, SB_PA_PER_MPA, 350.0, LOPEN(0, 10000), REQ,        \
        "p_b, peak base pressure")                                                                 \
    NUM("launch.dart_mass_kg", launch.m_d, 1.0, SB_AUTO, LOPEN(0, 1000), REQ | SB_KEY_AUTO,        \
        "m_d, dart mass (auto: the discard's default dart, tungsten L/D 27 on r_p)")               \
    NUM("launch.yield_strength_MPa", launch.sigma_y, SB_PA_PER_MPA, 503.0, LOPEN(0, 10000), REQ,   \
        "sigma_y, yield strength of the petal material")                                           \
    NUM("launch.safety_factor", launch.SF, 1.0, 1.0, CLOSED(1, 100), OPT,                          \
        "SF, required safety factor on yield")                                                     \
    NUM("launch.groove_start_mm", launch.xi_g0, SB_M_PER_MM, SB_AUTO, MM_POS, OPT | SB_KEY_AUTO,   \
        "front end of the grooves on the inner face (auto: the scoop's foot)")                     \
    NUM("launch.groove_end_mm", launch.xi_g1, SB_M_PER_MM, SB_AUTO, MM_POS, OPT | SB_KEY_AUTO,     \
        "rear end of the grooves (auto: the heel)")                                                \
    NUM("launch.engagement_factor", launch.f_e, 1.0, 0.5, LOPEN(0, 1), OPT,                        \
        "f_e, fraction of the inner face's arc whose teeth carry shear")                           \
    NUM("launch.load_introduction_mm", launch.l_intro, SB_M_PER_MM, SB_AUTO, MM_POS,               \
        OPT | SB_KEY_AUTO, "rear-face load-introduction length (auto: one wall thickness)")        \
    INT("launch.petals", launch.n, 0, CLOSED(0, 64), OPT,                                          \
        "n, petals of the launch package (0: 360 deg / sector angle)")                             \
    SEC("flight", REQ, "free-stream condition")                                                    \
    NUM("flight.mach", flight.mach, 1.0, 3.0, LOPEN(1, 30), OPT, "free-stream Mach number")        \
    TXT("flight.velocity_mps", "free-stream velocity in place of mach: M = V / sqrt(gamma R T)")   \
    NUM("flight.p_inf_Pa", flight.p_inf, 1.0, 101325.0, CLOSED(1e-6, 1e8), REQ,                    \
        "free-stream pressure (1e-6 Pa: low Earth orbit; 1e8 Pa: a gun chamber)")                  \
    NUM("flight.T_inf_K", flight.T_inf, 1.0, 288.15, CLOSED(1, 5000), REQ,                         \
        "free-stream temperature")                                                                 \
    NUM("flight.gamma", flight.gamma, 1.0, 1.4, CLOSED(1.05, 5.0 / 3.0), OPT,                      \
        "ratio of specific heats (heavy polyatomic gases ~1.1 to monatomic 5/3)")                  \
    NUM("flight.R_J_kgK", flight.R_gas, 1.0, 287.05, CLOSED(1, 10000), OPT,                        \
        "gas constant of air (hydrogen: 4124)")                                                    \
    SEC("model", OPT, "pressure-model settings")                                                   \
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
        OPT | SB_KEY_AUTO,                                                                         \
        "h_v, viscous limit of the gap: its pressure fades out from 1.5 h_v to 0.5 h_v (auto: "    \
        "boundary layer, 0: inviscid)")                                                            \
    SEC("contact", OPT, "penalty contact (run.mode: contact)")                                     \
    NUM("contact.stiffness_N_m", contact.stiffness, 1.0, 0.0, CLOSED(0, 1e15), OPT,                \
        "penalty stiffness, 0 = derived default")                                                  \
    NUM("contact.damping_Ns_m", contact.damping, 1.0, SB_KEY_AUTO_VALUE, CLOSED(0, 1e6),           \
        OPT | SB_KEY_AUTO, "penalty damping (auto: derived, damping ratio 0.2)")                   \
    SEC("initial", OPT, "initial state relative to the projectile")                                \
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
    SEC("run", OPT, "integration settings")                                                        \
    ENUM("run.mode", run.mode, mode_words, SB_MODE_CG, OPT, "rotation mode")                       \
    ENUM("run.integrator", run.integrator, integrator_words, SB_INTEGRATOR_CVODE, OPT,             \
         "ODE integrator")                                                                         \
    NUM("run.until_downrange_m", run.until_downrange, 1.0, 6.0, CLOSED(0.001, 1000), OPT,          \
        "end of the run, downrange distance")                                                      \
    NUM("run.separation_clearance_mm", run.separation_clearance, SB_M_PER_MM, 1.0,                 \
        CLOSED(0.001, 1000), OPT, "clearance that counts as separated")                            \
    NUM("run.rtol", run.rtol, 1.0, 1e-5, CLOSED(1e-14, 1e-2), OPT, "CVODE relative tolerance")     \
    NUM("run.atol_m", run.atol_length, 1.0, 3e-10, CLOSED(1e-30, 1e-3), OPT,                       \
        "absolute tolerance on positions (1e-30: stiff on purpose, tests/cli_resource.sh)")        \
    NUM("run.rk4_step_s", run.rk4_step, 1.0, 2e-7, CLOSED(1e-12, 1e-3), OPT, "RK4 fixed step")     \
    NUM("run.output_interval_m", run.output_interval, 1.0, 0.01, CLOSED(1e-6, 1000), OPT,          \
        "downrange distance between output samples")                                               \
    LNG("run.max_steps", run.max_steps, 50000, CLOSED(100, 1e8), OPT, "integrator step limit")     \
    NUM("run.max_wall_s", run.max_wall, 1.0, 60.0, CLOSED(0.001, 86400), OPT,                      \
        "wall-time budget of one run: a run that takes longer fails")

/* Rows: a range (lo, hi, open-bound flags) spread into the row's arguments. */
#define ROW_TXT(p, doc) SB_KEY_COMMENT(p, doc),
#define ROW_SEC(p, fl, doc) SB_KEY_SECTION(p, fl, doc),
#define ROW_SWS(p, m, fl, doc) SB_KEY_SWITCH_SECTION(p, sb_design, m, fl, doc),
#define NUM_ROW(p, m, sc, df, lo, hi, open, fl, doc)                                               \
    SB_KEY_REAL_D(p, sb_design, m, sc, df, lo, hi, (open) | (fl), doc),
#define INT_ROW(p, m, df, lo, hi, open, fl, doc)                                                   \
    SB_KEY_INT_D(p, sb_design, m, df, lo, hi, (open) | (fl), doc),
#define LNG_ROW(p, m, df, lo, hi, open, fl, doc)                                                   \
    SB_KEY_LONG_D(p, sb_design, m, df, lo, hi, (open) | (fl), doc),
#define ROW_NUM(p, m, sc, df, rg, fl, doc) NUM_ROW(p, m, sc, df, rg, fl, doc)
#define ROW_INT(p, m, df, rg, fl, doc) INT_ROW(p, m, df, rg, fl, doc)
#define ROW_LNG(p, m, df, rg, fl, doc) LNG_ROW(p, m, df, rg, fl, doc)
#define ROW_BOOL(p, m, df, fl, doc) SB_KEY_BOOL_D(p, sb_design, m, df, fl, doc),
#define ROW_ENUM(p, m, w, df, fl, doc) SB_KEY_ENUM_D(p, sb_design, m, w, df, fl, doc),
#define ROW_STR(p, m, fl, doc) SB_KEY_STRING(p, sb_design, m, fl, doc),
#define PATH_OF(p, ...) p,
#define NO_PATH(...)

static const sb_key design_keys[] = {SB_DESIGN_KEYS(ROW_TXT, ROW_SEC, ROW_SWS, ROW_NUM, ROW_INT,
                                                    ROW_LNG, ROW_BOOL, ROW_ENUM, ROW_STR)};
const sb_keytable sbi_design_table = {design_keys, SB_NKEYS(design_keys), NULL};

static const char *const number_keys[] = {SB_DESIGN_KEYS(
    NO_PATH, NO_PATH, NO_PATH, PATH_OF, PATH_OF, PATH_OF, NO_PATH, NO_PATH, NO_PATH) NULL};
static const char *const all_keys[] = {SB_DESIGN_KEYS(NO_PATH, NO_PATH, NO_PATH, PATH_OF, PATH_OF,
                                                      PATH_OF, PATH_OF, PATH_OF, PATH_OF) NULL};

_Static_assert(sizeof(sb_leading_edge) == sizeof(int) && sizeof(sb_chamfer_side) == sizeof(int) &&
                   sizeof(sb_windward_model) == sizeof(int) &&
                   sizeof(sb_gap_venting) == sizeof(int) && sizeof(sb_mode) == sizeof(int) &&
                   sizeof(sb_base_pressure) == sizeof(int) && sizeof(sb_integrator) == sizeof(int),
               "enum fields are stored through int");
/* design.h's SB_AUTO (-1) is the engine's SB_KEY_AUTO_VALUE (-1): the word auto of
 * model.gap_threshold_mm is stored as the value design.h names. */

/* ---- table helpers ---- */

const sb_key *sbi_dk_find(const char *path)
{
    const sb_key *k = path ? sb_keytable_find(&sbi_design_table, path) : NULL;
    return k && k->type != SB_KEY_TYPE_SECTION && k->type != SB_KEY_TYPE_COMMENT ? k : NULL;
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
