/* design.h: the petal design, its flight condition and the model/run settings, in SI units.
 * Depends on sb_status.h. Design files (designs/NAME.yaml) are parsed into an sb_design by
 * sb_design_load(); every key of the file carries its unit in its name (mm, deg, kg, Pa, K...)
 * and is converted to SI here, by the key-table engine every input file shares (one table
 * of the design's keys: units, defaults, ranges). The same key paths
 * ("geometry.scoop.position_mm") name the numeric parameters that sb_design_get/set_number()
 * read and write in the file's units, which is how the optimizer varies a design.
 * Arguments: the rule status.h states for every header (no NULL pointer unless allowed; err
 * NULL or errlen 0 not written, errlen 1 the NUL only; NaN numbers refused; C-locale numbers). */
#ifndef SB_DESIGN_H
#define SB_DESIGN_H

#include <stdio.h>
#include "status.h"
#include "export.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { SB_LE_BLUNT = 0, SB_LE_RING = 1 } sb_leading_edge;
typedef enum { SB_CHAMFER_OUTER = 0, SB_CHAMFER_INNER = 1 } sb_chamfer_side;
typedef enum { SB_WINDWARD_SHOCK_TRAIN = 0, SB_WINDWARD_NONE = 1 } sb_windward_model;
typedef enum { SB_VENT_LATERAL = 0, SB_VENT_NONE = 1 } sb_gap_venting;
typedef enum { SB_BASE_NONE = 0, SB_BASE_EMPIRICAL = 1 } sb_base_pressure;
typedef enum { SB_MODE_CG = 0, SB_MODE_HEEL = 1, SB_MODE_CONTACT = 2 } sb_mode;
typedef enum { SB_INTEGRATOR_CVODE = 0, SB_INTEGRATOR_RK4 = 1 } sb_integrator;

#define SB_NAME_MAX 128
#define SB_PATH_MAX 1024

/* Section coordinates: xi is the axial distance measured rearward from the petal's leading
 * edge (xi = 0 at the front, xi = L at the base), r the radius from the projectile axis. */
typedef struct sb_geometry {
    double r_p;     /* projectile radius, m            (geometry.projectile_radius_mm) */
    double R_b;     /* bore radius, m                  (geometry.bore_radius_mm) */
    double L;       /* petal length, m                 (geometry.petal_length_mm) */
    double sector;  /* sector angle, rad (zeta = sector/2) (geometry.sector_angle_deg) */
    double density; /* material density, kg/m^3        (geometry.density_kg_m3) */
    sb_leading_edge leading_edge; /* blunt face (conventional) or bore-rider ring (lift) */
    /* primary lifting surface: conical scoop from (xi_ls, r_s) to (xi_ls + (r_s-r_p)/tan(delta_s),
     * r_p) */
    double xi_ls;   /* m   (geometry.scoop.position_mm) */
    double r_s;     /* m   (geometry.scoop.radius_mm) */
    double delta_s; /* rad (geometry.scoop.angle_deg) */
    /* bore-rider ring ahead of a lift-separation scoop (leading_edge = ring) */
    double chamfer_angle;         /* rad, to the axis  (geometry.ring.chamfer_angle_deg) */
    sb_chamfer_side chamfer_side; /*            (geometry.ring.chamfer_side) */
    double chamfer_height; /* m, radial extent of the chamfer (geometry.ring.chamfer_height_mm) */
    double web_fraction;   /* web mass as a fraction of the volume it spans
                              (geometry.ring.web_fraction) */
    /* sinusoidal cavity d(s) = h sin(pi s / l) in the inner face, s in [0, l] from xi_c */
    int has_cavity;
    double xi_c;         /* m (geometry.cavity.start_mm) */
    double cav_l;        /* m (geometry.cavity.length_mm) */
    double cav_h;        /* m (geometry.cavity.amplitude_mm); 0 = no cavity */
    int cav_pressurised; /* holes: the cavity carries the chamber pressure
                            (geometry.cavity.pressurised) */
} sb_geometry;

typedef struct sb_mass_override {
    double
        petal_mass; /* kg; > 0 fixes the mass by scaling density (mass.petal_mass_kg), 0 = unset */
    int has_explicit; /* explicit mass properties override the computed ones */
    double mass;      /* kg   (mass.explicit.mass_kg) */
    double xi_cg;     /* m    (mass.explicit.xi_cg_mm), rearward of the leading edge */
    double r_cg;      /* m    (mass.explicit.r_cg_mm) */
    double Iyy;       /* kg m^2 about the CG (mass.explicit.Iyy_kg_m2) */
} sb_mass_override;

/* The launch-load check's inputs (a `launch:` section; docs/model.md section 14): the petal at
 * peak base pressure in the bore. Optional: without it no strength metric is computed. The
 * words `auto` (SB_AUTO) and 0 (petals) take the value the built petal gives
 * (sb_launch_from_design in launch.h). */
typedef struct sb_launch_design {
    int has_launch; /* a launch: section is present */
    double p_b;     /* Pa, peak base pressure (launch.base_pressure_MPa), required */
    double m_d;     /* kg, the dart's mass (launch.dart_mass_kg), required: a number or auto,
                       the discard's default dart (a tungsten cylinder of L/D 27 on r_p) */
    double sigma_y; /* Pa, the petal material's yield strength (launch.yield_strength_MPa),
                       required */
    double SF;      /* required safety factor (launch.safety_factor), default 1 */
    double xi_g0;   /* m, front end of the grooves (launch.groove_start_mm); auto: the scoop's
                       foot (the inner face's front end) */
    double xi_g1;   /* m, rear end of the grooves (launch.groove_end_mm); auto: the heel */
    double f_e;     /* groove engagement factor (launch.engagement_factor), default 0.5 */
    double l_intro; /* m, rear-face load-introduction length (launch.load_introduction_mm);
                       auto: one local wall thickness at the rear face */
    int n;          /* petals of the launch package (launch.petals); 0 (default): 360 deg /
                       geometry.sector_angle_deg, rounded */
} sb_launch_design;

typedef struct sb_flight {
    double mach;  /* flight.mach */
    double p_inf; /* Pa  flight.p_inf_Pa */
    double T_inf; /* K   flight.T_inf_K */
    double gamma; /* flight.gamma (default 1.4) */
    double R_gas; /* J/(kg K) flight.R_J_kgK (default 287.05) */
} sb_flight;

typedef struct sb_model {
    sb_windward_model windward; /* model.windward: shock-train (default) | none */
    sb_gap_venting venting;     /* model.gap_venting: lateral (default) | none */
    double eta;                 /* model.pressure_recovery, chamber recovery factor, default 1 */
    int expansion;              /* model.expansion: Prandtl-Meyer on leeward faces, default false */
    int train_table; /* model.train_table: the attached train from the table (default true) */
    int max_cells;   /* model.max_reflection_cells: above it, the quasi-1-D limit (default 200) */
    double gap_threshold; /* m, model.gap_threshold_mm: viscous limit h_v of the gap;
                             SB_AUTO (default) = turbulent boundary-layer thickness at
                             the heel (sb_gap_threshold in aero.h), 0 = inviscid gap */
    int far_field; /* model.far_field: the far-field blends of docs/model.md s5 (the gap model's
                      reach by proximity, the chamber faces' exposure away from the dart, the
                      side faces, the ring underside and the webs); default true. false keeps
                      the near-field model everywhere: a check of their effect near the dart */
    sb_base_pressure base_pressure; /* model.base_pressure: none (default, the paper's) |
                                       empirical (Cp_b = -1/M^2 on leeward faces) */
} sb_model;

/* Stored in a key that also takes the word `auto` (model.gap_threshold_mm): the value is derived
 * from the rest of the design. sb_design_set_number() takes it as the number -1. */
#define SB_AUTO (-1.0)

typedef struct sb_contact {
    double stiffness; /* N/m  (contact.stiffness_N_m); 0 = derived default (Al line contact on W) */
    double damping;   /* N s/m (contact.damping_Ns_m); SB_AUTO = derived (damping ratio 0.2) */
} sb_contact;

typedef struct sb_initial {
    double u,
        w; /* m/s body-axis CG velocity relative to the projectile (initial.u_mps, initial.w_mps) */
    double q;     /* rad/s pitch rate (initial.q_degps) */
    double lift;  /* m, radial displacement of the CG from its seated position at t = 0
                     (initial.lift_mm, default 0: seated); > 0 is a lifted start, not a seated one */
    double theta; /* rad, initial pitch about the CG (initial.theta_deg, default 0) */
} sb_initial;

typedef struct sb_runcfg {
    sb_mode mode;                /* run.mode: cg (default) | heel | contact */
    sb_integrator integrator;    /* run.integrator: cvode (default) | rk4 */
    double until_downrange;      /* m (run.until_downrange_m), default 6 */
    double separation_clearance; /* m (run.separation_clearance_mm), default 1 mm */
    double rtol;                 /* run.rtol, default 1e-5 (performance.md) */
    double atol_length;          /* m, absolute tolerance on positions (run.atol_m), default 1e-9 */
    double rk4_step;             /* s (run.rk4_step_s), default 2e-7 */
    double output_interval;      /* m of downrange between output samples (run.output_interval_m),
                                    default 0.01 */
    long max_steps;              /* run.max_steps, default 50000, at most 1e8 */
    double max_wall;             /* s, wall-time budget of one run (run.max_wall_s), default 60 */
} sb_runcfg;

typedef struct sb_design {
    char name[SB_NAME_MAX];   /* name */
    char source[SB_PATH_MAX]; /* the file it was loaded from ("" if built in code) */
    sb_geometry geom;
    sb_mass_override mass;
    sb_launch_design launch;
    sb_flight flight;
    sb_model model;
    sb_contact contact;
    sb_initial init;
    sb_runcfg run;
} sb_design;

/* Fills d with the defaults of every optional key and the reference conventional geometry of
 * docs/model.md section 11 (so a caller can build a design in code), name "default", source "".
 * Defaults of fields that are off: cavity start 21.5 mm, length 12 mm, amplitude 0, pressurised
 * (the lift-hole placement, so setting geometry.cavity.amplitude_mm alone gives a valid cavity);
 * explicit mass properties 0; petal_mass 0 (unset). chamfer_height defaults to R_b - r_s. */
SB_API void sb_design_defaults(sb_design *d);

/* Parses and validates a design file. On failure returns SB_ERR_INPUT with
 * "FILE:LINE:COL: error: FIELD: what is wrong (allowed: ...)" in err, and d is unspecified
 * (a file that cannot be opened: "FILE: error: cannot open: <strerror>", also SB_ERR_INPUT).
 * The optional "description" key is checked to be a string and not stored. d->source is set
 * to the path. */
SB_API int sb_design_load(const char *path, sb_design *d, char *err, size_t errlen);
/* Same, from a string already in memory (name is used in messages in place of the path, and
 * stored in d->source). */
SB_API int sb_design_load_string(const char *text, const char *name, sb_design *d, char *err,
                                 size_t errlen);

/* Physical validation of a design (also run by load, and by sb_run before every run): every
 * key in its range (lengths > 0, Mach > 1, ...: the design file's one table of keys), the
 * geometric margins of geometry.h (sb_petal_margins: r_p < r_s < R_b, the scoop, the ring's
 * chamfer and the cavity lie on the petal, the cavity fits in the wall: the test sb_petal_build
 * applies, so a design that validates can be built), the explicit CG on the petal and at most
 * 100,000 output samples. Checks run in file order and the first failure is reported, as
 * "SOURCE:LINE:COL: error: FIELD: ..." at the key's value when loading a file (an
 * out-of-range number as the file writes it: "1.0e6 is out of range (allowed: (1, 30])"),
 * else "SOURCE: error: FIELD: ..." (or "design 'NAME': error: ..." when source is ""; the
 * value as %g: "1e+06 is out of range ..."); a margin is reported at its key, after the last
 * key it depends on. The cavity and explicit-mass fields are checked only when has_cavity /
 * has_explicit are set; the ring's chamfer only when leading_edge is ring; petal_mass only
 * when it is not 0. */
SB_API int sb_design_validate(const sb_design *d, char *err, size_t errlen);

/* Writes d as a design file that sb_design_load() reads back to the same values: each number is
 * the shortest text that reads back to the same double (at most %.17g), in file units. Values
 * that came from a file, from the defaults or from sb_design_set_number() come back bit for
 * bit; an SI value stored directly in code that no file value scales to exactly comes back to
 * within an ulp. The cavity and explicit-mass sections are written only when they are on,
 * petal_mass only when set. Returns SB_OK or SB_ERR_IO. */
SB_API int sb_design_write(const sb_design *d, FILE *f, char *err, size_t errlen);

/* Numeric parameters by key path, in the file's units (mm, deg, kg ...):
 * "geometry.scoop.position_mm", "geometry.cavity.amplitude_mm", "mass.petal_mass_kg",
 * "flight.mach", ... Returns SB_ERR_INPUT for an unknown or non-numeric key. set_number checks
 * only that the key exists, the value is finite (and an integer for model.max_reflection_cells
 * and run.max_steps), not the physics (see sb_design_validate); setting a key of
 * geometry.cavity or mass.explicit turns that section on (has_cavity / has_explicit = 1). */
SB_API int sb_design_get_number(const sb_design *d, const char *key, double *value);
SB_API int sb_design_set_number(sb_design *d, const char *key, double value, char *err,
                                size_t errlen);
/* The one table of ranges, for values that do not come from a file (command-line overrides):
 * SB_OK when value (file units) lies in key's range, else SB_ERR_INPUT with "VALUE out of range
 * (allowed: RANGE)" in err. */
SB_API int sb_design_check_range(const char *key, double value, char *err, size_t errlen);
/* 1 when key is an integer parameter (model.max_reflection_cells, run.max_steps). */
SB_API int sb_design_key_is_integer(const char *key);
/* NULL-terminated list of every numeric key path (for messages and suggestions). */
SB_API const char *const *sb_design_number_keys(void);
/* Every key path of a design file: numbers, booleans, enums (run.mode, model.gap_venting ...)
 * and the name. */
SB_API const char *const *sb_design_keys(void);
/* Any key from the text a design file holds for it: a number (or `auto` where the key takes
 * it), true / false / yes / no, an enum word ("contact"), the name. SB_ERR_INPUT with what is
 * allowed (the nearest word for an enum); like set_number, no physics check, and a key of a
 * flagged section turns it on. */
SB_API int sb_design_set_text(sb_design *d, const char *key, const char *text, char *err,
                              size_t errlen);
/* The text of a key's value, as sb_design_set_text takes it (numbers exact, shortest form). */
SB_API int sb_design_get_text(const sb_design *d, const char *key, char *buf, size_t len);

SB_API const char *sb_mode_name(sb_mode m);
SB_API const char *sb_integrator_name(sb_integrator i);
SB_API int sb_mode_parse(const char *s, sb_mode *m);
SB_API int sb_integrator_parse(const char *s, sb_integrator *i);

#ifdef __cplusplus
}
#endif

#endif
