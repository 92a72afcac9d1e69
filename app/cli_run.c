/* cli_run.c: `sabot run` (one trajectory) and `sabot coeffs` (seated coefficients, paper
 * Table 3). Depends on kernel.h, design.h, output.h (the --out folder: sb_run_output),
 * input.h (the failing field located in the file: sb_yaml_locate), jansson. */
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "sabot/campaign.h"
#include "sabot/input.h"
#include "sabot/kernel.h"
#include "sabot/units.h"
#include "sabot/output.h"

#define ERRLEN 1024

static void run_usage(FILE *f)
{
    fprintf(f, "usage: sabot run DESIGN.yaml [--mode cg|heel|contact] [--integrator cvode|rk4]\n"
               "                 [--rtol R] [--mach M] [--until-downrange X_M] [--out DIR]\n"
               "                 [--force] [--json]\n"
               "Integrates one petal trajectory and prints its summary. With --out DIR writes\n"
               "DIR/trajectory.csv and DIR/summary.json (an existing DIR with results, or with\n"
               "files sabot did not write, needs --force, which replaces sabot's files only).\n"
               "Options override the design file's run section. Ctrl-C stops the run.\n");
}

static void print_summary(const sb_design *d, const sb_result *r)
{
    printf("design                 %s\n", d->name);
    printf("rotation mode          %s: %s\n", sb_mode_name(r->mode), sb_cli_mode_note(r->mode));
    printf("integrator             %s\n", sb_integrator_name(r->integrator));
    printf("Mach / velocity        %.3f / %.2f m/s\n", r->mach, r->velocity);
    printf("mass                   %.4f g\n", r->mp.mass * 1e3);
    printf("I_yy (about CG)        %.6e kg m^2\n", r->mp.Iyy);
    printf("CG (xi, r)             %.3f mm, %.3f mm\n", r->mp.xi_cg * 1e3, r->mp.r_cg * 1e3);
    char lt[48], ld[48]; /* mode cg: interference time and distance */
    snprintf(lt, sizeof lt, "%s time", sb_cli_contact_word(r->mode));
    snprintf(ld, sizeof ld, "%s distance", sb_cli_contact_word(r->mode));
    printf("%-22s %.6f ms  (%s%s%s)\n", lt, r->contact_time * 1e3,
           r->contact_point == SB_POINT_HEEL    ? "heel"
           : r->contact_point == SB_POINT_FRONT ? "front contact point"
                                                : "no contact",
           r->in_contact_at_end ? ", still in contact at the end" : "",
           r->mode == SB_MODE_CG && r->contact_point >= 0
               ? " inside the dart, not held out: --mode contact gives the contact time"
               : "");
    printf("%-22s %.4f m\n", ld, r->contact_distance);
    if (r->separation_reached)
        printf("separation distance    %.4f m  (clearance %.2f mm)\n", r->separation_distance,
               d->run.separation_clearance * 1e3);
    else
        printf("separation distance    not reached by %.3f m (clearance %.2f mm)\n",
               r->final_downrange, d->run.separation_clearance * 1e3);
    printf("max pitch              %.3f deg to separation, %.3f deg over the run\n",
           r->max_theta_to_sep * SB_DEG_PER_RAD, r->max_theta * SB_DEG_PER_RAD);
    if (r->separation_reached)
        printf("re-approach            %.4f mm at %.4f m%s\n", r->min_clearance_after_sep * 1e3,
               r->reapproach_distance,
               r->approaching_at_end ? "  (still approaching at the end)" : "");
    else
        printf("re-approach            not reached (no separation)\n");
    if (r->mode == SB_MODE_HEEL) {
        if (!r->pivot_started)
            printf("pivot                  released at the start (t = 0: %s)\n",
                   d->init.lift > 0.0 || d->init.theta != 0.0 ? "lifted start"
                                                              : "the pin would pull");
        else if (r->pivot_released)
            printf("pivot                  released at %.4f m (%.6f ms)\n",
                   r->pivot_release_distance, r->pivot_release_time * 1e3);
        else
            printf("pivot                  still pinned at the end\n");
    }
    printf("gap viscous limit h_v  %.4f mm%s\n", r->gap_threshold * 1e3,
           d->model.gap_threshold == SB_AUTO ? " (auto: boundary layer at the heel)" : "");
    printf("axial velocity lost    %.3f m/s\n", r->axial_velocity_lost);
    if (r->mode != SB_MODE_CG)
        printf("contact impulse / peak %.6e N s / %.2f N\n", r->contact_impulse,
               r->peak_contact_force);
    if (r->launch.computed)
        printf("strength margin        %.4f (%s at %.3f mm; groove shear %.4f, wall %.4f), "
               "setback %.0f g\n",
               r->launch.strength_margin, r->launch.governing ? "wall stress" : "groove shear",
               r->launch.xi_governing * SB_MM_PER_M, r->launch.groove_shear_margin,
               r->launch.wall_stress_margin, r->launch.setback_g);
    else
        printf("strength margin        not computed (the design has no launch section)\n");
    printf("solver                 %ld steps, %ld RHS evaluations, %ld events, %.4f s\n", r->steps,
           r->rhs_evals, r->events, r->wall_time);
}

/* Events in one run beyond which a limit that stopped it counts as chattering. */
#define CHATTER_EVENTS 1000

/* A run the kernel could not finish, as an error of the design file: the field most likely
 * responsible (located where the file sets it, else at its section), the reason and what is
 * allowed. Returns the exit status: 2 when the design's own setting is at fault (a step limit
 * too low for the run), 1 otherwise (the wall-time budget, which a faster machine may meet,
 * chattering, a solver failure). */
static int kernel_failure(const sb_design *d, const sb_result *res, const char *path,
                          const char *why)
{
    static const struct {
        const char *phrase, *field, *allowed;
        int input;
    } hints[] = {
        {"RK4 step limit", "run.rk4_step_s",
         "a larger run.rk4_step_s or run.max_steps (at most 1e8), or a shorter "
         "run.until_downrange_m",
         1},
        {"step limit (run.max_steps", "run.max_steps",
         "a larger run.max_steps (at most 1e8), or a shorter run.until_downrange_m", 1},
        {"wall-time budget", "run.max_wall_s",
         "a larger run.max_wall_s (at most 86400 s), or a shorter run.until_downrange_m", 0},
    };
    const char *field = "run", *allowed = "a design the kernel can integrate; see the reason";
    int input = 0;
    /* a limit reached after this many events is chattering: more steps would not help */
    if (strstr(why, "event limit") || res->events >= CHATTER_EVENTS) {
        if (d->model.venting == SB_VENT_NONE) {
            field = "model.gap_venting";
            allowed = "lateral; a sealed gap chatters at the heel of some petals (docs/model.md)";
        }
    } else {
        for (size_t i = 0; i < sizeof hints / sizeof hints[0]; i++) {
            if (!strstr(why, hints[i].phrase)) continue;
            field = hints[i].field;
            allowed = hints[i].allowed;
            input = hints[i].input;
            break;
        }
    }
    int line = 0, col = 0;
    sb_yaml_locate(path, field, &line, &col, NULL, 0); /* no line when the file cannot be read */
    if (line > 0)
        fprintf(stderr,
                "%s:%d:%d: error: %s: the kernel could not finish the run: %s (allowed: %s)\n",
                path, line, col, field, why, allowed);
    else
        fprintf(stderr, "%s: error: %s: the kernel could not finish the run: %s (allowed: %s)\n",
                path, field, why, allowed);
    return input ? 2 : 1;
}

/* Over 80 lines: one branch per option of `sabot run`, then one run and its outputs. */
int sb_cli_run(int argc, char **argv)
{
    const char *path = NULL, *out = NULL;
    int json = 0, force = 0;
    const char *mode = NULL, *integ = NULL;
    double rtol = 0, mach = 0, until = 0;
    int has_rtol = 0, has_mach = 0, has_until = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int valued = !strcmp(a, "--mode") || !strcmp(a, "--integrator") || !strcmp(a, "--out") ||
                     !strcmp(a, "--rtol") || !strcmp(a, "--mach") ||
                     !strcmp(a, "--until-downrange");
        if (valued && i + 1 >= argc) return sb_cli_missing_value("run", a);
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            run_usage(stdout);
            return 0;
        } else if (!strcmp(a, "--json")) {
            json = 1;
        } else if (!strcmp(a, "--force")) {
            force = 1;
        } else if (!strcmp(a, "--mode")) {
            mode = argv[++i];
        } else if (!strcmp(a, "--integrator")) {
            integ = argv[++i];
        } else if (!strcmp(a, "--out")) {
            out = argv[++i];
            if (sb_cli_check_out("run", out)) return 2;
        } else if (valued) {
            /* the design file's ranges (one table, design.h) */
            const char *key = !strcmp(a, "--rtol")   ? "run.rtol"
                              : !strcmp(a, "--mach") ? "flight.mach"
                                                     : "run.until_downrange_m";
            double v;
            char e2[256];
            if (sb_cli_number("run", a, argv[++i], &v)) return 2;
            if (sb_design_check_range(key, v, e2, sizeof e2)) {
                fprintf(stderr, "sabot run: %s %s\n", a, e2);
                return 2;
            }
            if (!strcmp(a, "--rtol")) {
                rtol = v;
                has_rtol = 1;
            } else if (!strcmp(a, "--mach")) {
                mach = v;
                has_mach = 1;
            } else {
                until = v;
                has_until = 1;
            }
        } else if (a[0] == '-') {
            fprintf(stderr, "sabot run: unknown option '%s' (see sabot run --help)\n", a);
            return 2;
        } else if (!path) {
            path = a;
        } else {
            fprintf(stderr, "sabot run: one design file expected, got '%s' too\n", a);
            return 2;
        }
    }
    if (!path) {
        run_usage(stderr);
        return 2;
    }
    sb_cli_install_stop_handlers(); /* before the file loads: a signal is never lost */
    char err[ERRLEN];
    sb_design d;
    if (sb_design_load(path, &d, err, sizeof err) != SB_OK) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    if (mode && sb_mode_parse(mode, &d.run.mode) != SB_OK) {
        fprintf(stderr, "sabot run: --mode '%s' unknown (allowed: cg, heel, contact)\n", mode);
        return 2;
    }
    if (integ && sb_integrator_parse(integ, &d.run.integrator) != SB_OK) {
        fprintf(stderr, "sabot run: --integrator '%s' unknown (allowed: cvode, rk4)\n", integ);
        return 2;
    }
    if (has_rtol) d.run.rtol = rtol;
    if (has_mach) d.flight.mach = mach;
    if (has_until) d.run.until_downrange = until;
    if ((has_mach || has_until) && sb_design_validate(&d, err, sizeof err) != SB_OK) {
        fprintf(stderr, "sabot run: with the options given: %s\n", err); /* e.g. too many samples */
        return 2;
    }
    /* the folder is taken (locked, checked) before the run, so a refusal costs no run */
    sb_run_output *os = NULL;
    int had = out && sb_dir_has_results(out);
    if (out && sb_run_output_open(out, force, &os, err, sizeof err) != SB_OK) {
        fprintf(stderr, "sabot run: %s\n", err);
        return 2;
    }
    sb_result res;
    sb_run_opts ro = {.stop = sb_cli_stop_flag()};
    int rc = sb_run_with(&d, &ro, &res, err, sizeof err);
    if (rc != SB_OK) {
        int status = 130;
        if (rc == SB_ERR_INTERRUPTED)
            fprintf(stderr, "sabot run: %s: %s (nothing written)\n", path, err);
        else
            status = kernel_failure(&d, &res, path, err);
        sb_result_free(&res);
        sb_run_output_close(os);
        return status;
    }
    int status = 0;
    /* the library's own writer of the set (output.h), in the folder taken above */
    int cst = os ? sb_run_output_commit(os, &d, &res, err, sizeof err) : SB_OK;
    if (cst != SB_OK) {
        fprintf(stderr, "sabot run: %s\n", err);
        status = 1;
    }
    sb_run_output_close(os);
    if (cst == SB_ERR_IO) sb_cli_report_kept("run", out, had); /* the last line: what was kept */
    if (status == 0) {
        if (json) {
            char *s = sb_result_summary_text(&d, &res, 0);
            if (s) printf("%s\n", s);
            free(s);
            if (!s) status = 1;
        } else {
            print_summary(&d, &res);
        }
    }
    sb_result_free(&res);
    return status;
}

/* Over 80 lines: options, then every file loaded before anything is printed, then the table
 * or the JSON array. */
int sb_cli_coeffs(int argc, char **argv)
{
    int json = 0, n = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            printf("usage: sabot coeffs DESIGN.yaml... [--json]\n"
                   "Seated, zero-incidence aerodynamic coefficients (paper Table 3): C_D, C_L,\n"
                   "C_M about the CG (nose-up positive), S_ref = pi R_b^2, L_ref = petal "
                   "length.\n");
            return 0;
        }
        if (!strcmp(argv[i], "--json"))
            json = 1;
        else if (argv[i][0] == '-') {
            fprintf(stderr, "sabot coeffs: unknown option '%s' (allowed: --json)\n", argv[i]);
            return 2;
        } else
            n++;
    }
    if (n == 0) {
        fprintf(stderr, "usage: sabot coeffs DESIGN.yaml... [--json]\n");
        return 2;
    }
    char err[ERRLEN];
    /* every file is loaded before anything is printed: bad input writes nothing to stdout */
    for (int i = 1; i < argc; i++) {
        sb_design d;
        if (argv[i][0] != '-' && sb_design_load(argv[i], &d, err, sizeof err) != SB_OK) {
            fprintf(stderr, "%s\n", err);
            return 2;
        }
    }
    json_t *arr = json_array();
    int status = 0;
    if (!json)
        printf("%-14s %9s %9s %9s %11s %8s %10s %10s %10s %8s\n", "design", "C_D", "C_L", "C_M",
               "S_ref_mm2", "L_ref_mm", "Fx_N", "Fz_N", "My_Nm", "h_v_mm");
    for (int i = 1; i < argc && status == 0; i++) {
        if (argv[i][0] == '-') continue;
        sb_design d;
        sb_coeffs c;
        if (sb_design_load(argv[i], &d, err, sizeof err) != SB_OK) {
            fprintf(stderr, "%s\n", err);
            status = 2;
            break;
        }
        if (sb_compute_coeffs(&d, &c, err, sizeof err) != SB_OK) {
            fprintf(stderr, "sabot coeffs: %s: %s\n", argv[i], err);
            status = 1;
            break;
        }
        if (json) {
            json_t *o = json_object();
            json_object_set_new(o, "design", json_string(d.name));
            json_object_set_new(o, "C_D", json_real(c.CD));
            json_object_set_new(o, "C_L", json_real(c.CL));
            json_object_set_new(o, "C_M", json_real(c.CM));
            json_object_set_new(o, "S_ref_m2", json_real(c.S_ref));
            json_object_set_new(o, "L_ref_m", json_real(c.L_ref));
            json_object_set_new(o, "q_inf_Pa", json_real(c.q_inf));
            json_object_set_new(
                o, "reference_point",
                json_pack("{s:s,s:f,s:f}", "name", "CG", "xi_m", c.xi_ref, "r_m", c.r_ref));
            json_object_set_new(o, "Fx_N", json_real(c.Fx));
            json_object_set_new(o, "Fz_N", json_real(c.Fz));
            json_object_set_new(o, "My_Nm", json_real(c.My));
            json_object_set_new(o, "gap_threshold_m", json_real(c.h_v));
            json_array_append_new(arr, o);
        } else {
            printf("%-14s %9.4f %9.4f %9.4f %11.2f %8.2f %10.3f %10.3f %10.5f %8.4f\n", d.name,
                   c.CD, c.CL, c.CM, c.S_ref * 1e6, c.L_ref * 1e3, c.Fx, c.Fz, c.My, c.h_v * 1e3);
        }
    }
    if (status == 0 && json) {
        char *s = json_dumps(arr, JSON_COMPACT | JSON_REAL_PRECISION(12));
        printf("%s\n", s);
        free(s);
    }
    if (status == 0 && !json)
        printf(
            "reference: S_ref = pi R_b^2, L_ref = petal length, moment about the CG, nose-up "
            "positive; seated, zero incidence; h_v: viscous limit of the gap (its pressure fades "
            "in from 0.5 h_v to 1.5 h_v)\n");
    json_decref(arr);
    return status;
}
