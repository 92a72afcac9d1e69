/* discard_output.c: the outputs of one discard (robust.h sb_discard_write_files and its
 * output set, sb_discard_output_*, sb_discard_write_outputs): each petal's trajectory
 * (petalK.csv, the columns of `sabot run`'s trajectory.csv), the dart's lateral force history
 * (dart_force.csv) and summary.json (the set-up, the dart, every output of
 * sb_discard_metric_names, each petal's run summary; sb_discard_summary_text gives the same as
 * text, what `sabot discard --json` prints). Depends on robust_impl.h (the files, the
 * set), output.h (the trajectory CSV and run summary), jansson, units.h. */
#include "robust/robust_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sabot/output.h"
#include "sabot/units.h"
#include "core/numloc.h"

static int write_force_csv(const sb_discard_result *r, FILE *f)
{
    int np = r->npetals;
    fprintf(f, "t_s,downrange_m,F_az0_N,F_az90_N,F_N");
    for (int i = 0; i < np; i++)
        fprintf(f, ",radial_petal%d_N,gap_petal%d_N", i + 1, i + 1);
    fputc('\n', f);
    for (size_t k = 0; k < r->n; k++) {
        fprintf(f, "%.9g,%.9g,%.9g,%.9g,%.9g", r->t[k], r->t[k] * r->velocity, r->F_az0[k],
                r->F_az90[k], hypot(r->F_az0[k], r->F_az90[k]));
        for (int i = 0; i < np; i++)
            fprintf(f, ",%.9g,%.9g", r->radial[k * (size_t)np + (size_t)i],
                    r->radial_gap[k * (size_t)np + (size_t)i]);
        fputc('\n', f);
    }
    return ferror(f) ? SB_ERR_IO : SB_OK;
}

/* The values each petal's design has for the keys the set-up changed. */
static json_t *petal_json(const sb_discard *c, const sb_discard_result *r, int i)
{
    json_t *o = json_object();
    json_object_set_new(o, "petal", json_integer(i + 1));
    json_object_set_new(o, "azimuth_deg", json_real(c->azimuth[i] * SB_DEG_PER_RAD));
    double v;
    static const char *const init_keys[] = {"initial.u_mps", "initial.w_mps", "initial.q_degps"};
    for (size_t k = 0; k < 3; k++)
        if (sb_design_get_number(&c->petal[i], init_keys[k], &v) == SB_OK)
            json_object_set_new(o, init_keys[k], json_real(v));
    char *text = sb_result_summary_text(&c->petal[i], &r->petal[i], 0);
    json_t *run = text ? json_loads(text, 0, NULL) : NULL;
    free(text);
    json_object_set_new(o, "run", run ? run : json_null());
    return o;
}

static json_t *summary_json(const sb_discard *c, const sb_discard_result *r)
{
    json_t *o = json_object();
    const sb_design *d0 = &c->petal[0];
    json_object_set_new(o, "design", json_string(d0->name));
    json_object_set_new(o, "design_file", json_string(d0->source));
    json_object_set_new(o, "petals", json_integer(r->npetals));
    json_object_set_new(o, "mode", json_string(sb_mode_name(d0->run.mode)));
    json_object_set_new(o, "gap_reaction", json_string(sb_gap_reaction_name(c->gap_reaction)));
    json_object_set_new(o, "output_interval_m", json_real(d0->run.output_interval));
    json_object_set_new(o, "velocity_mps", json_real(r->velocity));
    json_object_set_new(o, "dart",
                        json_pack("{s:f,s:f,s:b,s:b}", "mass_kg", r->dart.mass, "length_m",
                                  r->dart.length, "mass_default", c->dart.mass <= 0.0,
                                  "length_default", c->dart.length <= 0.0));
    json_t *m = json_object();
    char **names = sb_discard_metric_names(r->npetals);
    for (size_t k = 0; names && names[k]; k++) {
        if (!strncmp(names[k], "petal", 5)) continue; /* in the petals' run summaries */
        double v = NAN;
        sb_discard_metric(r, names[k], &v);
        json_object_set_new(m, names[k], sbi_robust_json_number(v));
    }
    sb_discard_metric_names_free(names);
    json_object_set_new(o, "outputs", m);
    /* the force at the end of the run: not 0 when the run stopped before the petals' influence
     * on the dart did, and the impulse is then not complete */
    size_t e = r->n - 1;
    json_object_set_new(o, "force_at_end_N", json_real(hypot(r->F_az0[e], r->F_az90[e])));
    json_t *pa = json_array();
    for (int i = 0; i < r->npetals; i++)
        json_array_append_new(pa, petal_json(c, r, i));
    json_object_set_new(o, "petal", pa);
    return o;
}

static char *discard_summary_text_in_c(const sb_discard *c, const sb_discard_result *res,
                                       int pretty)
{
    json_t *sum = summary_json(c, res);
    char *text =
        sum ? json_dumps(sum, (pretty ? JSON_INDENT(2) : JSON_COMPACT) | JSON_REAL_PRECISION(12))
            : NULL;
    json_decref(sum);
    return text;
}

char *sb_discard_summary_text(const sb_discard *c, const sb_discard_result *res, int pretty)
{
    SBI_IN_C_NUMBERS(char *, discard_summary_text_in_c(c, res, pretty));
}

static int discard_write_files_in_c(const sb_discard *c, const sb_discard_result *res,
                                    const char *dir, char *err, size_t errlen)
{
    robust_files fs;
    sbi_robust_files_init(&fs, dir, err, errlen);
    int rc = SB_OK;
    for (int i = 0; i < res->npetals && rc == SB_OK; i++) {
        char name[32];
        snprintf(name, sizeof name, "petal%d.csv", i + 1);
        FILE *f = sbi_robust_files_open(&fs, name, err, errlen);
        rc = !f ? SB_ERR_IO : sb_result_write_csv(&res->petal[i], f);
    }
    FILE *f = rc == SB_OK ? sbi_robust_files_open(&fs, "dart_force.csv", err, errlen) : NULL;
    if (rc == SB_OK) rc = !f ? SB_ERR_IO : write_force_csv(res, f);
    f = rc == SB_OK ? sbi_robust_files_open(&fs, "summary.json", err, errlen) : NULL;
    if (rc == SB_OK) {
        json_t *sum = f ? summary_json(c, res) : NULL;
        rc = !f ? SB_ERR_IO : sbi_robust_json_write(sum, f);
        json_decref(sum);
    }
    return sbi_robust_files_end(&fs, rc, err, errlen);
}

int sb_discard_write_files(const sb_discard *c, const sb_discard_result *res, const char *dir,
                           char *err, size_t errlen)
{
    SBI_IN_C_NUMBERS(int, discard_write_files_in_c(c, res, dir, err, errlen));
}

/* The names of the set: the files and the figures of plot.h's sb_plot_discard. */
static const char *const set_names[] = {"petal*.csv",  "dart_force.csv", "summary.json",
                                        "discard.svg", "discard.png",    NULL};

int sb_discard_output_open(const char *dir, int force, sb_robust_output **out, char *err,
                           size_t errlen)
{
    return sbi_robust_output_open(dir, "discard", set_names, force, out, err, errlen);
}

static int discard_output_commit_in_c(sb_robust_output *o, const sb_discard *c,
                                      const sb_discard_result *res, sb_robust_extra_fn extra,
                                      void *ud, char *err, size_t errlen)
{
    const char *stage = sbi_robust_output_stage(o, "discard", err, errlen);
    if (!stage) return SB_ERR_INPUT;
    int rc = sb_discard_write_files(c, res, stage, err, errlen);
    return sbi_robust_output_finish(o, rc, extra, ud, err, errlen);
}

int sb_discard_output_commit(sb_robust_output *o, const sb_discard *c, const sb_discard_result *res,
                             sb_robust_extra_fn extra, void *ud, char *err, size_t errlen)
{
    SBI_IN_C_NUMBERS(int, discard_output_commit_in_c(o, c, res, extra, ud, err, errlen));
}

static int discard_write_outputs_in_c(const sb_discard *c, const sb_discard_result *res,
                                      const char *dir, int force, char *err, size_t errlen)
{
    sb_robust_output *o = NULL;
    int rc = sb_discard_output_open(dir, force, &o, err, errlen);
    if (rc == SB_OK) rc = sb_discard_output_commit(o, c, res, NULL, NULL, err, errlen);
    sb_robust_output_close(o);
    return rc;
}

int sb_discard_write_outputs(const sb_discard *c, const sb_discard_result *res, const char *dir,
                             int force, char *err, size_t errlen)
{
    SBI_IN_C_NUMBERS(int, discard_write_outputs_in_c(c, res, dir, force, err, errlen));
}
