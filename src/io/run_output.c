/* run_output.c: a run's outputs: the summary (JSON, jansson) and the time history (CSV) of
 * sb_run, and the folder `sabot run --out DIR` writes (trajectory.csv and summary.json: one set,
 * core/outset.h). Depends on kernel.h, launch.h (the governing check's word), output.h,
 * core/fsutil.h, core/outset.h and jansson. */
#include "io/run_output.h"

#include <jansson.h>
#include <math.h>
#include <stdlib.h>

#include "core/fsutil.h"
#include "core/outset.h"
#include "sabot/launch.h"
#include "sabot/output.h"
#include "sabot/units.h"
#include "core/numloc.h"

static const char *point_name(int p)
{
    return p == SB_POINT_HEEL ? "heel" : p == SB_POINT_FRONT ? "front" : "none";
}

/* The launch-load metrics (sb_result.launch) under their metric names: launch_computed
 * false and every one null for a design without a launch section; strength_governing is the
 * check's word (groove_shear, wall_stress). */
static void launch_json(json_t *o, const sb_result *res)
{
    static const char *const names[] = {
        "groove_shear_margin", "wall_stress_margin", "strength_margin", "strength_station_m",
        "groove_shear_MPa",    "wall_stress_MPa",    "setback_mps2",    "setback_g"};
    int on = res->launch.computed;
    json_object_set_new(o, "launch_computed", json_boolean(on));
    json_object_set_new(
        o, "strength_governing",
        on ? json_string(sb_launch_governing_name((sb_launch_governing)res->launch.governing))
           : json_null());
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        double v = NAN;
        int reached = 0;
        if (sb_result_metric(res, names[i], &v, &reached) != SB_OK) reached = 0;
        json_object_set_new(o, names[i], on && reached && isfinite(v) ? json_real(v) : json_null());
    }
}

json_t *sb_result_summary_json(const sb_design *d, const sb_result *res)
{
    json_t *o = json_object();
    json_object_set_new(o, "design", json_string(d->name));
    json_object_set_new(o, "mode", json_string(sb_mode_name(res->mode)));
    if (res->mode == SB_MODE_HEEL)
        json_object_set_new(o, "mode_note",
                            json_string("a unilateral pivot at the heel (pinned radially, free to "
                                        "slide axially, while its reaction pushes), then a free "
                                        "body with the penalty contact of mode contact"));
    json_object_set_new(o, "integrator", json_string(sb_integrator_name(res->integrator)));
    json_object_set_new(o, "mach", json_real(res->mach));
    json_object_set_new(o, "velocity_mps", json_real(res->velocity));
    json_object_set_new(o, "mass_kg", json_real(res->mp.mass));
    json_object_set_new(o, "Iyy_kg_m2", json_real(res->mp.Iyy));
    json_object_set_new(o, "x_cg_m", json_real(res->mp.xi_cg));
    json_object_set_new(o, "r_cg_m", json_real(res->mp.r_cg));
    json_object_set_new(o, "contact_time_s", json_real(res->contact_time));
    json_object_set_new(o, "contact_distance_m", json_real(res->contact_distance));
    json_object_set_new(o, "contact_point", json_string(point_name(res->contact_point)));
    json_object_set_new(o, "in_contact_at_end", json_boolean(res->in_contact_at_end));
    json_object_set_new(o, "separation_distance_m",
                        res->separation_reached ? json_real(res->separation_distance)
                                                : json_null());
    json_object_set_new(o, "separation_reached", json_boolean(res->separation_reached));
    json_object_set_new(o, "separation_clearance_m", json_real(d->run.separation_clearance));
    json_object_set_new(o, "max_theta_deg", json_real(res->max_theta * SB_DEG_PER_RAD));
    json_object_set_new(o, "max_theta_to_separation_deg",
                        json_real(res->max_theta_to_sep * SB_DEG_PER_RAD));
    json_object_set_new(o, "gap_threshold_m", json_real(res->gap_threshold));
    json_object_set_new(o, "final_downrange_m", json_real(res->final_downrange));
    json_object_set_new(o, "axial_velocity_lost_mps", json_real(res->axial_velocity_lost));
    json_object_set_new(o, "penetration_integral_m_s", json_real(res->penetration_integral));
    json_object_set_new(o, "min_contact_clearance_m", json_real(res->min_contact_clearance));
    int sep = res->separation_reached;
    json_object_set_new(o, "min_clearance_after_separation_m",
                        sep ? json_real(res->min_clearance_after_sep) : json_null());
    json_object_set_new(o, "reapproach_distance_m",
                        sep ? json_real(res->reapproach_distance) : json_null());
    json_object_set_new(o, "approaching_at_end", json_boolean(res->approaching_at_end));
    json_object_set_new(o, "final_lowest_clearance_m", json_real(res->final_lowest_clearance));
    if (res->mode == SB_MODE_HEEL) {
        int rel = res->pivot_released;
        json_object_set_new(o, "pivot_started", json_boolean(res->pivot_started));
        json_object_set_new(o, "pivot_released", json_boolean(rel));
        json_object_set_new(o, "pivot_release_distance_m",
                            rel ? json_real(res->pivot_release_distance) : json_null());
        json_object_set_new(o, "pivot_release_time_s",
                            rel ? json_real(res->pivot_release_time) : json_null());
        json_object_set_new(o, "pinned_time_s", json_real(res->pinned_time));
    }
    json_object_set_new(o, "rhs_evals", json_integer(res->rhs_evals));
    json_object_set_new(o, "steps", json_integer(res->steps));
    json_object_set_new(o, "events", json_integer(res->events));
    json_object_set_new(o, "wall_time_s", json_real(res->wall_time));
    if (res->mode != SB_MODE_CG) {
        json_object_set_new(o, "contact_impulse_Ns", json_real(res->contact_impulse));
        json_object_set_new(o, "peak_contact_force_N", json_real(res->peak_contact_force));
    }
    launch_json(o, res);
    return o;
}

static int result_write_csv_in_c(const sb_result *res, FILE *f)
{
    int contact = res->mode != SB_MODE_CG;
    fprintf(f,
            "t_s,downrange_m,x_m,z_m,theta_deg,u_mps,w_mps,q_degps,vx_mps,heel_clearance_m,"
            "front_clearance_m,min_clearance_m,Fx_N,Fz_N,My_Nm,regime,reflections%s\n",
            contact ? ",contact_force_N" : "");
    for (size_t i = 0; i < res->nsamples; i++) {
        const sb_sample *s = &res->samples[i];
        fprintf(f,
                "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%s,%d",
                s->t, s->downrange, s->x, s->z, s->theta * SB_DEG_PER_RAD, s->u, s->w,
                s->q * SB_DEG_PER_RAD, s->vx, s->heel_clearance, s->front_clearance,
                s->min_clearance, s->Fx, s->Fz, s->My, sb_regime_name(s->regime), s->reflections);
        if (contact) fprintf(f, ",%.9g", s->contact_force);
        fputc('\n', f);
    }
    return ferror(f) ? SB_ERR_IO : SB_OK;
}

int sb_result_write_csv(const sb_result *res, FILE *f)
{
    SBI_IN_C_NUMBERS(int, result_write_csv_in_c(res, f));
}

static char *result_summary_text_in_c(const sb_design *d, const sb_result *res, int pretty)
{
    json_t *o = sb_result_summary_json(d, res);
    if (!o) return NULL;
    char *s = json_dumps(o, (pretty ? JSON_INDENT(2) : JSON_COMPACT) | JSON_REAL_PRECISION(12));
    json_decref(o);
    return s;
}

char *sb_result_summary_text(const sb_design *d, const sb_result *res, int pretty)
{
    SBI_IN_C_NUMBERS(char *, result_summary_text_in_c(d, res, pretty));
}

const char *const sb_run_output_names[] = {"trajectory.csv", "summary.json", NULL};

static int run_write_files_in_c(const sb_design *d, const sb_result *res, const char *dir,
                                char *err, size_t errlen)
{
    char p_csv[SB_PATH_MAX], p_json[SB_PATH_MAX];
    if (sb_path_join(p_csv, sizeof p_csv, dir, "trajectory.csv") ||
        sb_path_join(p_json, sizeof p_json, dir, "summary.json"))
        return sb_path_too_long(err, errlen, dir, SB_PATH_MAX - 16);
    sb_atomic_file a, b;
    int rc = sb_atomic_open(&a, p_csv, err, errlen);
    if (rc) return rc;
    if (sb_result_write_csv(res, a.f) != SB_OK) {
        sb_atomic_abort(&a);
        return sb_fail(err, errlen, SB_ERR_NOMEM, "%s: cannot write: out of memory", p_csv);
    }
    if ((rc = sb_atomic_open(&b, p_json, err, errlen))) {
        sb_atomic_abort(&a);
        return rc;
    }
    json_t *sum = sb_result_summary_json(d, res);
    int bad = !sum || json_dumpf(sum, b.f, JSON_INDENT(2) | JSON_REAL_PRECISION(12)) != 0;
    json_decref(sum);
    if (bad) {
        sb_atomic_abort(&a);
        sb_atomic_abort(&b);
        return sb_fail(err, errlen, SB_ERR_NOMEM, "%s: cannot write: out of memory", p_json);
    }
    fputc('\n', b.f);
    if ((rc = sb_atomic_close(&a, err, errlen))) {
        sb_atomic_abort(&b);
        return rc;
    }
    return sb_atomic_close(&b, err, errlen);
}

int sb_run_write_files(const sb_design *d, const sb_result *res, const char *dir, char *err,
                       size_t errlen)
{
    SBI_IN_C_NUMBERS(int, run_write_files_in_c(d, res, dir, err, errlen));
}

/* The output set of a run: the locked folder (core/outset.h). */
struct sb_run_output {
    sb_outset *os;
};

int sb_run_output_open(const char *dir, int force, sb_run_output **out, char *err, size_t errlen)
{
    *out = NULL;
    sb_run_output *o = calloc(1, sizeof *o);
    if (!o) return sb_fail(err, errlen, SB_ERR_NOMEM, "%s: out of memory", dir);
    int rc = sb_outset_open(dir, "run", force ? SB_OUT_FORCE : SB_OUT_NEW, sb_run_output_names,
                            NULL, &o->os, err, errlen);
    if (rc) {
        free(o);
        return rc;
    }
    *out = o;
    return SB_OK;
}

static int run_output_commit_in_c(sb_run_output *o, const sb_design *d, const sb_result *res,
                                  char *err, size_t errlen)
{
    if (!o) return sb_fail(err, errlen, SB_ERR_INPUT, "no output set (sb_run_output_open failed?)");
    int rc = sb_run_write_files(d, res, sb_outset_stage(o->os), err, errlen);
    return sb_outset_finish(o->os, rc, NULL, NULL, err, errlen);
}

int sb_run_output_commit(sb_run_output *o, const sb_design *d, const sb_result *res, char *err,
                         size_t errlen)
{
    SBI_IN_C_NUMBERS(int, run_output_commit_in_c(o, d, res, err, errlen));
}

void sb_run_output_close(sb_run_output *o)
{
    if (!o) return;
    sb_outset_close(o->os);
    free(o);
}

static int run_write_outputs_in_c(const sb_design *d, const sb_result *res, const char *dir,
                                  int force, char *err, size_t errlen)
{
    sb_run_output *o = NULL;
    int rc = sb_run_output_open(dir, force, &o, err, errlen);
    if (!rc) rc = sb_run_output_commit(o, d, res, err, errlen);
    sb_run_output_close(o);
    return rc;
}

int sb_run_write_outputs(const sb_design *d, const sb_result *res, const char *dir, int force,
                         char *err, size_t errlen)
{
    SBI_IN_C_NUMBERS(int, run_write_outputs_in_c(d, res, dir, force, err, errlen));
}
