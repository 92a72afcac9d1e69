/* uq_output.c: the outputs of an uncertainty study (robust.h sb_uq_write_files and its output
 * set, sb_uq_output_*, sb_uq_write_outputs; sb_uq_print_summary): every sample's inputs and
 * outputs (samples.csv), the statistics of every output (statistics.csv), their convergence
 * with the sample size at N/8, N/4, N/2, N (convergence.csv), the Sobol indices
 * (sobol_indices.csv, sobol_indices.md) and summary.json. Depends on robust_impl.h (the files,
 * the set), jansson. */
#include "robust/robust_impl.h"
#include "core/numloc.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NCONV 4 /* N/8, N/4, N/2, N */

/* Values of output column col over the statistics rows 0..n-1 (a malloc'd array). */
static double *column(const sb_uq_study *st, int col, size_t n)
{
    double *v = malloc((n ? n : 1) * sizeof *v);
    if (!v) return NULL;
    for (size_t r = 0; r < n; r++)
        v[r] = col >= 0 ? st->table.values[sb_uq_study_row(st, r) * st->table.nout + (size_t)col]
                        : NAN;
    return v;
}

/* Rows whose discard failed; rows a stop left unevaluated (SB_ERR_INTERRUPTED) are not. */
static size_t failed_rows(const sb_uq_study *st)
{
    size_t k = 0;
    for (size_t r = 0; r < st->table.nrows; r++)
        k += st->table.status[r] != SB_OK && st->table.status[r] != SB_ERR_INTERRUPTED;
    return k;
}

static size_t unevaluated_rows(const sb_uq_study *st)
{
    size_t k = 0;
    for (size_t r = 0; r < st->table.nrows; r++)
        k += st->table.status[r] == SB_ERR_INTERRUPTED;
    return k;
}

double *sbi_uq_input_values(const sb_uq_study *st, char *err, size_t errlen)
{
    const sb_uq_spec *s = st->spec;
    size_t nr = st->table.nrows, d = st->dims;
    double *x = malloc((nr * d > 0 ? nr * d : 1) * sizeof *x);
    sb_discard *nominal = malloc(sizeof *nominal);
    int rc =
        x && nominal ? sb_discard_build(&s->setup, &s->design, nominal, err, errlen) : SB_ERR_NOMEM;
    for (size_t j = 0; j < d && rc == SB_OK; j++) {
        size_t i;
        int petal;
        sb_uq_dim_info(s, st->npetals, j, &i, &petal, NULL, 0);
        double x0 = 0.0;
        sb_discard_get(nominal, petal, s->input[i].key, &x0);
        for (size_t r = 0; r < nr; r++)
            x[r * d + j] = sb_dist_quantile(&s->input[i].dist, x0, st->u[r * d + j]);
    }
    free(nominal);
    if (rc != SB_OK) {
        free(x);
        return NULL;
    }
    return x;
}

const char *sbi_uq_block_name(const sb_uq_study *st, size_t row, char *buf, size_t len)
{
    if (!st->saltelli) return "sample";
    size_t b = row % (st->dims + 2);
    if (b < 2) return b == 0 ? "A" : "B";
    snprintf(buf, len, "AB%zu", b - 1);
    return buf;
}

void sbi_uq_samples_header(const sb_uq_study *st, FILE *f)
{
    fprintf(f, "row,block,status");
    for (size_t j = 0; j < st->dims; j++) {
        char label[128];
        sb_uq_dim_info(st->spec, st->npetals, j, NULL, NULL, label, sizeof label);
        fprintf(f, ",%s", label);
    }
    for (size_t k = 0; k < st->table.nout; k++)
        fprintf(f, ",%s", st->table.names[k]);
    fputc('\n', f);
}

static int write_samples(const sb_uq_study *st, FILE *f, char *err, size_t errlen)
{
    double *x = sbi_uq_input_values(st, err, errlen);
    if (!x) return SB_ERR_NOMEM;
    sbi_uq_samples_header(st, f);
    for (size_t r = 0; r < st->table.nrows; r++) {
        char b[32];
        fprintf(f, "%zu,%s,%s", r, sbi_uq_block_name(st, r, b, sizeof b),
                sb_status_name(st->table.status[r]));
        for (size_t j = 0; j < st->dims; j++)
            fprintf(f, ",%.17g", x[r * st->dims + j]);
        for (size_t k = 0; k < st->table.nout; k++)
            fprintf(f, ",%.17g", st->table.values[r * st->table.nout + k]);
        fputc('\n', f);
    }
    free(x);
    return ferror(f) ? SB_ERR_IO : SB_OK;
}

static void stats_of(const sb_uq_study *st, int col, size_t n, sb_stats *s)
{
    double *v = column(st, col, n);
    if (!v) {
        memset(s, 0, sizeof *s);
        return;
    }
    sb_stats_compute(v, n, 1, s);
    free(v);
}

static int write_statistics(const sb_uq_study *st, FILE *f)
{
    fprintf(f, "output,n,missing,mean,sd,p5,p50,p95,min,max\n");
    for (size_t k = 0; k < st->table.nout; k++) {
        sb_stats s;
        stats_of(st, (int)k, st->n, &s);
        fprintf(f, "%s,%zu,%zu,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g\n", st->table.names[k],
                s.n, s.nmissing, s.mean, s.sd, s.p5, s.p50, s.p95, s.min, s.max);
    }
    return ferror(f) ? SB_ERR_IO : SB_OK;
}

static size_t conv_n(const sb_uq_study *st, int c)
{
    size_t n = st->n >> (NCONV - 1 - c);
    return n ? n : 1;
}

static int write_convergence(const sb_uq_study *st, FILE *f)
{
    fprintf(f, "output,N,n,mean,sd,p95\n");
    for (size_t k = 0; k < st->table.nout; k++)
        for (int c = 0; c < NCONV; c++) {
            sb_stats s;
            stats_of(st, (int)k, conv_n(st, c), &s);
            fprintf(f, "%s,%zu,%zu,%.12g,%.12g,%.12g\n", st->table.names[k], conv_n(st, c), s.n,
                    s.mean, s.sd, s.p95);
        }
    return ferror(f) ? SB_ERR_IO : SB_OK;
}

static int write_indices_csv(const sb_uq_study *st, FILE *f)
{
    const sb_uq_spec *s = st->spec;
    fprintf(f, "output,input,S1,S1_lo,S1_hi,ST,ST_lo,ST_hi,rows_used,variance\n");
    for (size_t o = 0; o < s->noutputs; o++)
        for (size_t j = 0; j < st->dims; j++) {
            const sb_sobol_index *x = &st->idx[o * st->dims + j];
            char label[128];
            sb_uq_dim_info(s, st->npetals, j, NULL, NULL, label, sizeof label);
            fprintf(f, "%s,%s,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%zu,%.9g\n", s->output[o], label, x->S1,
                    x->S1_lo, x->S1_hi, x->ST, x->ST_lo, x->ST_hi, st->nused[o], st->variance[o]);
        }
    return ferror(f) ? SB_ERR_IO : SB_OK;
}

static int write_indices_md(const sb_uq_study *st, FILE *f)
{
    const sb_uq_spec *s = st->spec;
    fprintf(f, "# Sobol sensitivity indices: %s\n\n", s->name);
    fprintf(f,
            "First-order S1 (Saltelli 2010) and total ST (Jansen 1999) indices, %zu base rows "
            "(%zu discards), %s sampling, %.0f%% bootstrap intervals (%ld resamples).\n",
            st->n, st->table.nrows, s->sampling == SB_SAMPLING_SOBOL ? "Sobol" : "Latin-hypercube",
            100.0 * s->confidence, s->bootstrap);
    for (size_t o = 0; o < s->noutputs; o++) {
        fprintf(f, "\n## %s\n\nvariance %.6g, rows used %zu of %zu\n\n", s->output[o],
                st->variance[o], st->nused[o], st->n);
        fprintf(f, "| input | S1 | S1 interval | ST | ST interval |\n|---|---|---|---|---|\n");
        for (size_t j = 0; j < st->dims; j++) {
            const sb_sobol_index *x = &st->idx[o * st->dims + j];
            char label[128];
            sb_uq_dim_info(s, st->npetals, j, NULL, NULL, label, sizeof label);
            fprintf(f, "| %s | %.3f | [%.3f, %.3f] | %.3f | [%.3f, %.3f] |\n", label, x->S1,
                    x->S1_lo, x->S1_hi, x->ST, x->ST_lo, x->ST_hi);
        }
    }
    return ferror(f) ? SB_ERR_IO : SB_OK;
}

static json_t *inputs_json(const sb_uq_spec *s)
{
    json_t *a = json_array();
    for (size_t i = 0; i < s->ninputs; i++) {
        const sb_uq_input *in = &s->input[i];
        json_t *o =
            json_pack("{s:s,s:s}", "key", in->key, "distribution", sb_dist_name(in->dist.kind));
        json_object_set_new(o, "petals",
                            in->per_petal    ? json_string("each")
                            : in->petal >= 0 ? json_integer(in->petal + 1)
                                             : json_string("all"));
        if (in->dist.kind != SB_DIST_UNIFORM) {
            json_object_set_new(
                o, "mean", in->dist.centred ? json_string("nominal") : json_real(in->dist.mean));
            json_object_set_new(o, "sd", json_real(in->dist.sd));
        }
        if (in->dist.half_width > 0.0)
            json_object_set_new(o, "half_width", json_real(in->dist.half_width));
        if (isfinite(in->dist.lo)) json_object_set_new(o, "min", json_real(in->dist.lo));
        if (isfinite(in->dist.hi)) json_object_set_new(o, "max", json_real(in->dist.hi));
        json_array_append_new(a, o);
    }
    return a;
}

static json_t *stats_json(const sb_uq_study *st)
{
    json_t *o = json_object();
    for (size_t k = 0; k < st->table.nout; k++) {
        sb_stats s;
        stats_of(st, (int)k, st->n, &s);
        json_t *v = json_pack("{s:I,s:I}", "n", (json_int_t)s.n, "missing", (json_int_t)s.nmissing);
        json_object_set_new(v, "mean", sbi_robust_json_number(s.mean));
        json_object_set_new(v, "sd", sbi_robust_json_number(s.sd));
        json_object_set_new(v, "p5", sbi_robust_json_number(s.p5));
        json_object_set_new(v, "p50", sbi_robust_json_number(s.p50));
        json_object_set_new(v, "p95", sbi_robust_json_number(s.p95));
        json_object_set_new(o, st->table.names[k], v);
    }
    return o;
}

static json_t *probabilities_json(const sb_uq_study *st)
{
    json_t *o = json_object();
    json_object_set_new(
        o, "contact_any_petal",
        sbi_robust_json_number(sb_uq_study_probability(st, "sabot_contact_time_s", NULL)));
    for (int p = 0; p < st->npetals; p++) {
        char name[64], key[64];
        snprintf(name, sizeof name, "petal%d.contact_time_s", p + 1);
        snprintf(key, sizeof key, "contact_petal%d", p + 1);
        json_object_set_new(o, key,
                            sbi_robust_json_number(sb_uq_study_probability(st, name, NULL)));
    }
    json_object_set_new(
        o, "separation_all_petals",
        sbi_robust_json_number(sb_uq_study_probability(st, "sabot_separation_distance_m", NULL)));
    /* P(strength_margin < 0) of the weakest petal; null without a launch section */
    json_object_set_new(
        o, "strength_failure",
        sbi_robust_json_number(sb_uq_study_failure(st, "sabot_strength_margin", NULL)));
    return o;
}

static json_t *sensitivity_json(const sb_uq_study *st)
{
    const sb_uq_spec *s = st->spec;
    json_t *o = json_object();
    for (size_t k = 0; k < s->noutputs; k++) {
        json_t *a = json_array();
        for (size_t j = 0; j < st->dims; j++) {
            const sb_sobol_index *x = &st->idx[k * st->dims + j];
            char label[128];
            sb_uq_dim_info(s, st->npetals, j, NULL, NULL, label, sizeof label);
            json_t *e = json_pack("{s:s}", "input", label);
            json_object_set_new(e, "S1", sbi_robust_json_number(x->S1));
            json_object_set_new(e, "S1_interval",
                                json_pack("[o,o]", sbi_robust_json_number(x->S1_lo),
                                          sbi_robust_json_number(x->S1_hi)));
            json_object_set_new(e, "ST", sbi_robust_json_number(x->ST));
            json_object_set_new(e, "ST_interval",
                                json_pack("[o,o]", sbi_robust_json_number(x->ST_lo),
                                          sbi_robust_json_number(x->ST_hi)));
            json_array_append_new(a, e);
        }
        json_object_set_new(o, s->output[k], a);
    }
    return o;
}

static json_t *summary_json(const sb_uq_study *st)
{
    const sb_uq_spec *s = st->spec;
    json_t *o = json_object();
    json_object_set_new(o, "name", json_string(s->name));
    json_object_set_new(o, "uncertainty_file", json_string(s->source));
    json_object_set_new(o, "design", json_string(s->design.name));
    json_object_set_new(o, "design_file", json_string(s->design_path));
    json_object_set_new(o, "petals", json_integer(st->npetals));
    json_object_set_new(o, "sampling",
                        json_string(s->sampling == SB_SAMPLING_SOBOL ? "sobol" : "lhs"));
    json_object_set_new(o, "seed", json_integer((json_int_t)s->seed));
    char fp[32]; /* what a resume checks (robust.h sb_uq_study_resume) */
    snprintf(fp, sizeof fp, "%016llx", (unsigned long long)st->fingerprint);
    json_object_set_new(o, "fingerprint", json_string(fp));
    json_object_set_new(o, "samples", json_integer((json_int_t)st->n));
    json_object_set_new(o, "discards", json_integer((json_int_t)st->table.nrows));
    json_object_set_new(o, "failed", json_integer((json_int_t)failed_rows(st)));
    /* a stopped study: its rows not evaluated (status interrupted in samples.csv) */
    json_object_set_new(o, "interrupted", json_boolean(unevaluated_rows(st) > 0));
    json_object_set_new(o, "not_evaluated", json_integer((json_int_t)unevaluated_rows(st)));
    json_object_set_new(o, "dimensions", json_integer((json_int_t)st->dims));
    json_object_set_new(o, "jobs", json_integer(st->jobs));
    json_object_set_new(o, "wall_time_s", json_real(st->wall_time));
    json_object_set_new(o, "inputs", inputs_json(s));
    json_object_set_new(o, "probability", probabilities_json(st));
    json_object_set_new(o, "statistics", stats_json(st));
    if (st->saltelli) json_object_set_new(o, "sensitivity", sensitivity_json(st));
    return o;
}

typedef int (*writer_fn)(const sb_uq_study *, FILE *);

static int uq_write_files_in_c(const sb_uq_study *st, const char *dir, char *err, size_t errlen)
{
    robust_files fs;
    sbi_robust_files_init(&fs, dir, err, errlen);
    FILE *f = sbi_robust_files_open(&fs, "samples.csv", err, errlen);
    int rc = f ? write_samples(st, f, err, errlen) : SB_ERR_IO;
    static const struct {
        const char *name;
        writer_fn fn;
        int sens;
    } files[] = {{"statistics.csv", write_statistics, 0},
                 {"convergence.csv", write_convergence, 0},
                 {"sobol_indices.csv", write_indices_csv, 1},
                 {"sobol_indices.md", write_indices_md, 1}};
    for (size_t i = 0; i < sizeof files / sizeof files[0] && rc == SB_OK; i++) {
        if (files[i].sens && !st->saltelli) continue;
        f = sbi_robust_files_open(&fs, files[i].name, err, errlen);
        rc = f ? files[i].fn(st, f) : SB_ERR_IO;
    }
    if (rc == SB_OK) {
        f = sbi_robust_files_open(&fs, "summary.json", err, errlen);
        json_t *sum = f ? summary_json(st) : NULL;
        rc = f ? sbi_robust_json_write(sum, f) : SB_ERR_IO;
        json_decref(sum);
    }
    return sbi_robust_files_end(&fs, rc, err, errlen);
}

int sb_uq_write_files(const sb_uq_study *st, const char *dir, char *err, size_t errlen)
{
    SBI_IN_C_NUMBERS(int, uq_write_files_in_c(st, dir, err, errlen));
}

/* The names of the set: the files and the figures of plot.h's sb_plot_uncertainty. */
static const char *const set_names[] = {"samples.csv",
                                        "statistics.csv",
                                        "convergence.csv",
                                        "summary.json",
                                        "sobol_indices.csv",
                                        "sobol_indices.md",
                                        "impulse_histogram.svg",
                                        "impulse_histogram.png",
                                        "contact_time_histogram.svg",
                                        "contact_time_histogram.png",
                                        "impulse_polar.svg",
                                        "impulse_polar.png",
                                        "sobol_indices.svg",
                                        "sobol_indices.png",
                                        NULL};

int sb_uq_output_open(const char *dir, int force, sb_robust_output **out, char *err, size_t errlen)
{
    return sbi_robust_output_open(dir, "uncertainty", set_names, force, out, err, errlen);
}

static int uq_output_commit_in_c(sb_robust_output *o, const sb_uq_study *st,
                                 sb_robust_extra_fn extra, void *ud, char *err, size_t errlen)
{
    const char *stage = sbi_robust_output_stage(o, "uncertainty", err, errlen);
    if (!stage) return SB_ERR_INPUT;
    int rc = sb_uq_write_files(st, stage, err, errlen);
    return sbi_robust_output_finish(o, rc, extra, ud, err, errlen);
}

int sb_uq_output_commit(sb_robust_output *o, const sb_uq_study *st, sb_robust_extra_fn extra,
                        void *ud, char *err, size_t errlen)
{
    SBI_IN_C_NUMBERS(int, uq_output_commit_in_c(o, st, extra, ud, err, errlen));
}

static int uq_write_outputs_in_c(const sb_uq_study *st, const char *dir, int force, char *err,
                                 size_t errlen)
{
    sb_robust_output *o = NULL;
    int rc = sb_uq_output_open(dir, force, &o, err, errlen);
    if (rc == SB_OK) rc = sb_uq_output_commit(o, st, NULL, NULL, err, errlen);
    sb_robust_output_close(o);
    return rc;
}

int sb_uq_write_outputs(const sb_uq_study *st, const char *dir, int force, char *err, size_t errlen)
{
    SBI_IN_C_NUMBERS(int, uq_write_outputs_in_c(st, dir, force, err, errlen));
}

static void uq_print_summary_in_c(const sb_uq_study *st, FILE *f)
{
    const sb_uq_spec *s = st->spec;
    fprintf(f, "study %s: design %s, %d petals, %zu inputs (%zu dimensions)\n", s->name,
            s->design.name, st->npetals, s->ninputs, st->dims);
    size_t skipped = unevaluated_rows(st), ok = 0;
    if (!skipped)
        fprintf(f, "%zu samples (%s), %zu discards, %zu failed, %.1f s on %d jobs\n", st->n,
                s->sampling == SB_SAMPLING_SOBOL ? "sobol" : "lhs", st->table.nrows,
                failed_rows(st), st->wall_time, st->jobs);
    else /* interrupted: the rows a stop left are not done */
        fprintf(f,
                "%zu samples (%s), %zu of %zu discards done (%zu not evaluated: interrupted), "
                "%zu failed, %.1f s on %d jobs\n",
                st->n, s->sampling == SB_SAMPLING_SOBOL ? "sobol" : "lhs",
                st->table.nrows - skipped, st->table.nrows, skipped, failed_rows(st), st->wall_time,
                st->jobs);
    double pc = sb_uq_study_probability(st, "sabot_contact_time_s", &ok);
    if (skipped || ok < st->n)
        fprintf(f, "statistics over %zu of the %zu samples (the others %s)\n", ok, st->n,
                skipped ? "not evaluated or failed" : "failed");
    if (ok == 0) { /* nothing to sum up: no row of the sample done */
        fprintf(f, "statistics not started: no discard of the sample %s\n",
                skipped ? "was done before the interruption" : "succeeded");
        return;
    }
    fprintf(f, "%-36s %12s %12s %12s %12s %12s\n", "output", "mean", "sd", "p5", "p50", "p95");
    for (size_t k = 0; k < st->table.nout; k++) {
        const char *name = st->table.names[k];
        if (!strncmp(name, "petal", 5)) continue; /* statistics.csv has every petal's */
        sb_stats x;
        stats_of(st, (int)k, st->n, &x);
        if (x.n == 0) { /* no value of this output in the rows done */
            fprintf(f, "%-36s %12s %12s %12s %12s %12s\n", name, "none", "none", "none", "none",
                    "none");
            continue;
        }
        fprintf(f, "%-36s %12.5g %12.5g %12.5g %12.5g %12.5g\n", name, x.mean, x.sd, x.p5, x.p50,
                x.p95);
    }
    fprintf(f, "probability of contact (any petal) %.4f over %zu samples\n", pc, ok);
    double pf = sb_uq_study_failure(st, "sabot_strength_margin", &ok);
    if (ok)
        fprintf(f,
                "probability of failure (strength_margin < 0, weakest petal) %.4f over %zu "
                "samples\n",
                pf, ok);
    if (!st->saltelli) return;
    for (size_t o = 0; o < s->noutputs; o++) {
        fprintf(f, "Sobol indices of %s (rows used %zu):\n", s->output[o], st->nused[o]);
        for (size_t j = 0; j < st->dims; j++) {
            const sb_sobol_index *x = &st->idx[o * st->dims + j];
            char label[128];
            sb_uq_dim_info(s, st->npetals, j, NULL, NULL, label, sizeof label);
            fprintf(f, "  %-34s S1 %7.3f [%6.3f, %6.3f]  ST %7.3f [%6.3f, %6.3f]\n", label, x->S1,
                    x->S1_lo, x->S1_hi, x->ST, x->ST_lo, x->ST_hi);
        }
    }
}

void sb_uq_print_summary(const sb_uq_study *st, FILE *f)
{
    SBI_IN_C_NUMBERS_VOID(uq_print_summary_in_c(st, f));
}
