/* uq_spec.c: uncertainty files (robust.h sb_uq_spec_load, docs/robust.md): the design, the
 * discard set-up (the perturbation file's sections), the uncertain inputs and their
 * distributions, the sampling and the sensitivity analysis; and the input space they span
 * (sb_uq_dims, sb_uq_dim_info). Every value is checked where it is read, with the project's
 * located messages; the nominal discard is built once so that a file that loads can be run.
 * Depends on robust_impl.h, core/keytable.h, core/yamlutil.h, design.h. */
#include "robust/robust_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/fsutil.h"
#include "core/keytable.h"
#include "core/numloc.h"

#define DEFAULT_SAMPLES 64
#define DEFAULT_BOOTSTRAP 200
#define DEFAULT_CONFIDENCE 0.95
#define MAX_SD_BOUND 37.0 /* beyond it the normal tail underflows in double precision */
/* The reach of a normal's draws checked against its key's range: mean +- 6 sd (a draw beyond
 * it has probability 2e-9; one that still happens is a failed sample). */
#define NORMAL_REACH_SD 6.0

static const char *const root_keys[] = {"name",     "description", "design", ROBUST_SETUP_KEYS,
                                        "sampling", "sensitivity", "inputs", NULL};

typedef struct root_fields {
    char name[SB_NAME_MAX];
    char design[SB_PATH_MAX];
} root_fields;

static const sb_key root_rows[] = {
    SB_KEY_STRING("name", root_fields, name, 0, "study name (default: the file's stem)"),
    SB_KEY_STRING("design", root_fields, design, SB_KEY_REQUIRED,
                  "design file, relative to this file's folder"),
};
static const char *const root_extra[] = {"description", ROBUST_SETUP_KEYS, "sampling",
                                         "sensitivity", "inputs",          NULL};
static const sb_keytable root_table = {root_rows, SB_NKEYS(root_rows), root_extra};

static const char *const method_words[] = {"sobol", "lhs", NULL};
typedef struct sampling_fields {
    int method;
    long samples;
    long seed;
} sampling_fields;
static const sb_key sampling_rows[] = {
    SB_KEY_ENUM("method", sampling_fields, method, method_words, 0,
                "sobol (default) or lhs (Latin hypercube)"),
    SB_KEY_LONG("samples", sampling_fields, samples, 8, 1e7, 0, "N, the base sample size"),
    SB_KEY_LONG("seed", sampling_fields, seed, 0, 4294967295.0, 0,
                "Sobol digital shift (0: the plain sequence), LHS permutations"),
};
static const sb_keytable sampling_table = {sampling_rows, SB_NKEYS(sampling_rows), NULL};

typedef struct sens_fields {
    int enabled;
    long bootstrap;
    double confidence;
} sens_fields;
static const sb_key sens_rows[] = {
    SB_KEY_BOOL("enabled", sens_fields, enabled, 0, "compute the Sobol indices"),
    SB_KEY_LONG("bootstrap", sens_fields, bootstrap, 0, 100000, 0, "bootstrap resamples"),
    SB_KEY_REAL("confidence", sens_fields, confidence, 1.0, 0, 1, SB_KEY_LO_OPEN | SB_KEY_HI_OPEN,
                "level of the bootstrap intervals"),
};
static const char *const sens_extra[] = {"outputs", NULL};
static const sb_keytable sens_table = {sens_rows, SB_NKEYS(sens_rows), sens_extra};

static const char *const dist_words[] = {"normal", "uniform", "truncated-normal", NULL};
typedef struct input_fields {
    char key[96];
    char petals[16];
    int dist;
    double mean, sd, min, max, half_width;
} input_fields;
static const sb_key input_rows[] = {
    SB_KEY_STRING("key", input_fields, key, SB_KEY_REQUIRED,
                  "a numeric design key or dart.mass_kg, dart.length_mm"),
    SB_KEY_STRING("petals", input_fields, petals, 0, "all (one shared draw), each, or K"),
    SB_KEY_ENUM("distribution", input_fields, dist, dist_words, SB_KEY_REQUIRED,
                "normal, uniform or truncated-normal"),
    SB_KEY_REAL("mean", input_fields, mean, 1.0, -INFINITY, INFINITY, 0,
                "mean (default: the nominal value)"),
    SB_KEY_REAL("sd", input_fields, sd, 1.0, 0, INFINITY, SB_KEY_LO_OPEN, "standard deviation"),
    SB_KEY_REAL("min", input_fields, min, 1.0, -INFINITY, INFINITY, 0, "lower bound"),
    SB_KEY_REAL("max", input_fields, max, 1.0, -INFINITY, INFINITY, 0, "upper bound"),
    SB_KEY_REAL("half_width", input_fields, half_width, 1.0, 0, INFINITY, SB_KEY_LO_OPEN,
                "uniform about the nominal value"),
};
static const sb_keytable input_table = {input_rows, SB_NKEYS(input_rows), NULL};

/* Which parameters a distribution takes: required and allowed. */
static int check_params(sb_ynode row, const char *ctx, const input_fields *f,
                        const unsigned char *has, char *err, size_t errlen)
{
    enum { KEY, PETALS, DIST, MEAN, SD, MIN, MAX, HW };
    const char *name = dist_words[f->dist];
    static const unsigned char allowed[3][8] = {{1, 1, 1, 1, 1, 0, 0, 0},  /* normal */
                                                {1, 1, 1, 0, 0, 1, 1, 1},  /* uniform */
                                                {1, 1, 1, 1, 1, 1, 1, 0}}; /* truncated */
    static const char *const allowed_text[3] = {"mean (default: nominal), sd",
                                                "min and max, or half_width",
                                                "mean (default: nominal), sd, min and/or max"};
    for (int k = MEAN; k <= HW; k++)
        if (has[k] && !allowed[f->dist][k])
            return sb_yerr(sb_ymap_get(row, input_rows[k].path), ctx, err, errlen,
                           "'%s' is not a parameter of a %s distribution (allowed: %s)",
                           input_rows[k].path, name, allowed_text[f->dist]);
    if (f->dist != SB_DIST_UNIFORM && !has[SD])
        return sb_yerr(row, ctx, err, errlen, "a %s distribution needs sd (allowed: %s)", name,
                       allowed_text[f->dist]);
    if (f->dist == SB_DIST_UNIFORM && !has[HW] && !(has[MIN] && has[MAX]))
        return sb_yerr(row, ctx, err, errlen, "a uniform distribution needs %s",
                       allowed_text[SB_DIST_UNIFORM]);
    if (f->dist == SB_DIST_UNIFORM && has[HW] && (has[MIN] || has[MAX]))
        return sb_yerr(sb_ymap_get(row, "half_width"), ctx, err, errlen,
                       "give half_width or min and max, not both");
    if (f->dist == SB_DIST_TRUNCNORMAL && !has[MIN] && !has[MAX])
        return sb_yerr(row, ctx, err, errlen,
                       "a truncated-normal distribution needs min and/or max (without them: "
                       "normal)");
    if (has[MIN] && has[MAX] && !(f->min < f->max))
        return sb_yerr(sb_ymap_get(row, "max"), ctx, err, errlen,
                       "max %g is not above min %g (allowed: min < max)", f->max, f->min);
    if (f->dist == SB_DIST_TRUNCNORMAL && has[MEAN]) {
        double a = has[MIN] ? (f->min - f->mean) / f->sd : -INFINITY;
        double b = has[MAX] ? (f->max - f->mean) / f->sd : INFINITY;
        if (a > MAX_SD_BOUND || b < -MAX_SD_BOUND)
            return sb_yerr(row, ctx, err, errlen,
                           "the bounds lie more than %g sd from the mean (allowed: an interval "
                           "with some probability)",
                           MAX_SD_BOUND);
    }
    return SB_OK;
}

/* The petals field: all (default), each, or K. */
static int parse_petals(sb_ynode row, const char *ctx, const char *text, int has, sb_uq_input *in,
                        char *err, size_t errlen)
{
    in->petal = -1;
    in->per_petal = 0;
    if (!has || !strcmp(text, "all")) return SB_OK;
    if (!strcmp(text, "each")) {
        in->per_petal = 1;
        return SB_OK;
    }
    char *end = NULL;
    long k = strtol(text, &end, 10);
    if (end == text || *end || k < 1 || k > SB_DISCARD_MAX_PETALS)
        return sb_yerr(sb_ymap_get(row, "petals"), ctx, err, errlen,
                       "'%s' (allowed: all, each, or a petal number 1 to %d)", text,
                       SB_DISCARD_MAX_PETALS);
    in->petal = (int)k - 1;
    return SB_OK;
}

static int key_known(const char *key)
{
    if (!strcmp(key, "dart.mass_kg") || !strcmp(key, "dart.length_mm")) return 1;
    sb_design d;
    double v;
    sb_design_defaults(&d);
    return sb_design_get_number(&d, key, &v) == SB_OK;
}

static int parse_input(sb_ynode row, size_t i, sb_uq_spec *s, char *err, size_t errlen)
{
    char ctx[32];
    snprintf(ctx, sizeof ctx, "inputs[%zu]", i + 1);
    input_fields f;
    memset(&f, 0, sizeof f);
    unsigned char has[SB_NKEYS(input_rows)];
    int st = sb_keytable_apply(row, &input_table, ctx, &f, has, err, errlen);
    if (st) return st;
    sb_uq_input *in = &s->input[s->ninputs];
    memset(in, 0, sizeof *in);
    sb_ynode kn = sb_ymap_get(row, "key");
    char kctx[48];
    snprintf(kctx, sizeof kctx, "%s.key", ctx);
    if (!key_known(f.key)) {
        const char *sg = sb_suggest(f.key, sb_design_number_keys());
        return sb_yerr(kn, kctx, err, errlen,
                       "unknown key '%s'%s%s%s (allowed: a numeric design key, dart.mass_kg, "
                       "dart.length_mm)",
                       f.key, sg ? ": did you mean '" : "", sg ? sg : "", sg ? "'?" : "");
    }
    for (size_t k = 0; k < s->ninputs; k++)
        if (!strcmp(s->input[k].key, f.key))
            return sb_yerr(kn, kctx, err, errlen, "'%s' is given twice (first at line %d)", f.key,
                           s->input[k].line);
    st = parse_petals(row, ctx, f.petals, has[1], in, err, errlen);
    if (st) return st;
    if ((in->per_petal || in->petal >= 0) && sb_discard_key_shared_only(f.key))
        return sb_yerr(sb_ymap_get(row, "petals"), ctx, err, errlen,
                       "%s is shared by every petal (one dart in one air, one run setting) "
                       "(allowed: all)",
                       f.key);
    st = check_params(row, ctx, &f, has, err, errlen);
    if (st) return st;
    snprintf(in->key, sizeof in->key, "%s", f.key);
    in->line = sb_ynode_line(row);
    in->col = sb_ynode_col(row);
    in->dist.kind = (sb_dist_kind)f.dist;
    in->dist.mean = f.mean;
    in->dist.sd = f.sd;
    in->dist.centred = !has[3];
    in->dist.lo = has[5] ? f.min : -INFINITY;
    in->dist.hi = has[6] ? f.max : INFINITY;
    in->dist.half_width = has[7] ? f.half_width : 0.0;
    s->ninputs++;
    return SB_OK;
}

static int parse_inputs(sb_ynode root, sb_uq_spec *s, char *err, size_t errlen)
{
    sb_ynode in = sb_ymap_get(root, "inputs");
    if (!sb_ynode_present(in))
        return sb_yerr(root, "inputs", err, errlen, "missing required field");
    if (!sb_ynode_is_seq(in) || sb_yseq_len(in) == 0)
        return sb_yerr(in, "inputs", err, errlen,
                       "expected a list of inputs ({key, distribution, ...}), found %s",
                       sb_ynode_kind(in));
    size_t n = sb_yseq_len(in);
    if (n > SB_UQ_MAX_INPUTS)
        return sb_yerr(in, "inputs", err, errlen, "%zu inputs (allowed: at most %d)", n,
                       SB_UQ_MAX_INPUTS);
    for (size_t i = 0; i < n; i++) {
        int st = parse_input(sb_yseq_at(in, i), i, s, err, errlen);
        if (st) return st;
    }
    return SB_OK;
}

static const char *const default_outputs[] = {"dart_impulse_Ns",
                                              "dart_peak_force_N",
                                              "sabot_contact_time_s",
                                              "sabot_separation_distance_m",
                                              "petal1.contact_time_s",
                                              "petal1.max_theta_to_separation_deg",
                                              NULL};

static int parse_outputs(sb_ynode sens, sb_uq_spec *s, int npetals, char *err, size_t errlen)
{
    char **names = sb_discard_metric_names(npetals);
    if (!names) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    sb_ynode on = sb_ymap_get(sens, "outputs");
    int st = SB_OK;
    s->noutputs = 0;
    if (!sb_ynode_present(on)) {
        for (size_t i = 0; default_outputs[i]; i++)
            snprintf(s->output[s->noutputs++], sizeof s->output[0], "%s", default_outputs[i]);
    } else if (!sb_ynode_is_seq(on) || sb_yseq_len(on) == 0 ||
               sb_yseq_len(on) > SB_UQ_MAX_OUTPUTS) {
        st = sb_yerr(on, "sensitivity.outputs", err, errlen,
                     "expected a list of 1 to %d output names, found %s", SB_UQ_MAX_OUTPUTS,
                     sb_ynode_kind(on));
    } else {
        for (size_t i = 0; i < sb_yseq_len(on) && st == SB_OK; i++) {
            sb_ynode n = sb_yseq_at(on, i);
            char buf[96];
            st = sb_ynode_string(n, "sensitivity.outputs", buf, sizeof buf, err, errlen);
            int known = 0;
            for (size_t k = 0; st == SB_OK && names[k] && !known; k++)
                known = !strcmp(names[k], buf);
            if (st == SB_OK && !known) {
                const char *sg = sb_suggest(buf, (const char *const *)names);
                st = sb_yerr(n, "sensitivity.outputs", err, errlen,
                             "unknown output '%s'%s%s%s (allowed: the outputs of "
                             "docs/robust.md, e.g. dart_impulse_Ns, petal1.contact_time_s)",
                             buf, sg ? ": did you mean '" : "", sg ? sg : "", sg ? "'?" : "");
            }
            if (st == SB_OK) snprintf(s->output[s->noutputs++], sizeof s->output[0], "%s", buf);
        }
    }
    sb_discard_metric_names_free(names);
    return st;
}

static int parse_sampling(sb_ynode root, sb_uq_spec *s, char *err, size_t errlen)
{
    sampling_fields sf = {SB_SAMPLING_SOBOL, DEFAULT_SAMPLES, 1};
    sb_ynode sn = sb_ymap_get(root, "sampling");
    if (sb_ynode_present(sn)) {
        int st = sb_keytable_apply(sn, &sampling_table, "sampling", &sf, NULL, err, errlen);
        if (st) return st;
    }
    s->sampling = (sb_sampling)sf.method;
    s->samples = sf.samples;
    s->seed = (uint64_t)sf.seed;
    return SB_OK;
}

static int parse_sensitivity(sb_ynode root, sb_uq_spec *s, int npetals, char *err, size_t errlen)
{
    sens_fields ef = {0, DEFAULT_BOOTSTRAP, DEFAULT_CONFIDENCE};
    sb_ynode en = sb_ymap_get(root, "sensitivity");
    if (sb_ynode_present(en)) {
        int st = sb_keytable_apply(en, &sens_table, "sensitivity", &ef, NULL, err, errlen);
        if (st) return st;
    }
    s->sensitivity = ef.enabled;
    s->bootstrap = ef.bootstrap;
    s->confidence = ef.confidence;
    return parse_outputs(en, s, npetals, err, errlen);
}

/* The design: its path relative to the file's folder, loaded and validated. */
static int load_design(sb_ynode root, const root_fields *rf, sb_uq_spec *s, char *err,
                       size_t errlen)
{
    sb_ynode dn = sb_ymap_get(root, "design");
    if (sbi_robust_resolve_path(s->design_path, sizeof s->design_path, s->source, rf->design))
        return sb_yerr(dn, "design", err, errlen, "path too long (allowed: < %d bytes)",
                       SB_PATH_MAX);
    char e2[1024];
    if (!sb_path_exists(s->design_path))
        return sb_yerr(dn, "design", err, errlen,
                       "cannot open '%s' (resolved to %s) (allowed: a design file path "
                       "relative to this file's folder)",
                       rf->design, s->design_path);
    if (sb_design_load(s->design_path, &s->design, e2, sizeof e2) != SB_OK)
        return sb_yerr(dn, "design", err, errlen, "invalid design: %s", e2);
    return SB_OK;
}

static int parse(sb_ynode root, sb_uq_spec *s, char *err, size_t errlen)
{
    int st = sb_keytable_expect_map(root, "uncertainty file",
                                    "design, inputs and optional sections", err, errlen);
    if (!st) st = sb_ymap_check_keys(root, root_keys, "", err, errlen);
    root_fields rf;
    memset(&rf, 0, sizeof rf);
    sb_stem(s->source, rf.name, sizeof rf.name);
    if (!st) st = sb_keytable_apply(root, &root_table, "", &rf, NULL, err, errlen);
    if (st) return st;
    snprintf(s->name, sizeof s->name, "%s", rf.name);
    st = load_design(root, &rf, s, err, errlen);
    if (!st) st = sbi_robust_setup_parse(root, &s->setup, err, errlen);
    if (!st) st = parse_inputs(root, s, err, errlen);
    if (!st) st = parse_sampling(root, s, err, errlen);
    if (st) return st;
    /* the nominal discard, once: petal numbers, values and the petal count are checked */
    sb_discard *c = malloc(sizeof *c);
    if (!c) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    st = sb_discard_build(&s->setup, &s->design, c, err, errlen);
    int np = c->npetals;
    for (size_t i = 0; !st && i < s->ninputs; i++)
        if (s->input[i].petal >= np) {
            char msg[160];
            snprintf(msg, sizeof msg,
                     "petal %d: the sabot has %d petals (allowed: all, each, 1 "
                     "to %d)",
                     s->input[i].petal + 1, np, np);
            st = sb_fail(err, errlen, SB_ERR_INPUT, "%s:%d: error: inputs[%zu].petals: %s",
                         s->source, s->input[i].line, i + 1, msg);
        }
    if (!st && sb_uq_dims(s, np) > SB_UQ_MAX_DIMS)
        st = sb_yerr(sb_ymap_get(root, "inputs"), "inputs", err, errlen,
                     "%zu dimensions (allowed: at most %d; a per-petal input counts one a "
                     "petal)",
                     sb_uq_dims(s, np), SB_UQ_MAX_DIMS);
    free(c);
    if (!st) st = parse_sensitivity(root, s, np, err, errlen);
    return st;
}

/* The two ends an input's draws reach about the nominal value x0, and the parameter that sets
 * each end (for the message). */
static void draw_reach(const sb_dist *d, double x0, double end[2], const char *by[2])
{
    double mean = d->centred ? x0 : d->mean, k = NORMAL_REACH_SD * d->sd;
    switch (d->kind) {
    case SB_DIST_UNIFORM:
        end[0] = d->half_width > 0.0 ? x0 - d->half_width : d->lo;
        end[1] = d->half_width > 0.0 ? x0 + d->half_width : d->hi;
        by[0] = d->half_width > 0.0 ? "half_width" : "min";
        by[1] = d->half_width > 0.0 ? "half_width" : "max";
        return;
    case SB_DIST_TRUNCNORMAL:
        end[0] = fmax(d->lo, mean - k);
        end[1] = fmin(d->hi, mean + k);
        by[0] = d->lo >= mean - k ? "min" : "sd";
        by[1] = d->hi <= mean + k ? "max" : "sd";
        return;
    case SB_DIST_NORMAL:
    default:
        end[0] = mean - k;
        end[1] = mean + k;
        by[0] = by[1] = "sd";
        return;
    }
}

int sbi_uq_check_reach(const sb_uq_spec *s, const sb_discard *nominal, char *err, size_t errlen)
{
    sb_discard *c = malloc(sizeof *c);
    if (!c) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    int st = SB_OK;
    size_t dims = sb_uq_dims(s, nominal->npetals);
    for (size_t dim = 0; st == SB_OK && dim < dims; dim++) {
        size_t i = 0;
        int petal = -1;
        sb_uq_dim_info(s, nominal->npetals, dim, &i, &petal, NULL, 0);
        const sb_uq_input *in = &s->input[i];
        double x0 = 0.0, end[2];
        const char *by[2];
        sb_discard_get(nominal, petal, in->key, &x0);
        draw_reach(&in->dist, x0, end, by);
        for (int e = 0; st == SB_OK && e < 2; e++) {
            char why[512];
            *c = *nominal;
            /* sb_discard_set checks the dart's keys; a design key's range is the table's */
            if (sb_discard_set(c, petal, in->key, end[e], why, sizeof why) == SB_OK &&
                (!strncmp(in->key, "dart.", 5) ||
                 sb_design_check_range(in->key, end[e], why, sizeof why) == SB_OK))
                continue;
            char pt[24] = "";
            if (petal >= 0) snprintf(pt, sizeof pt, " (petal %d)", petal + 1);
            /* why: "V out of range (allowed: RANGE, as KEY)"; a normal's reach is said inside */
            size_t n = strlen(why);
            int normal = in->dist.kind != SB_DIST_UNIFORM && n > 0 && why[n - 1] == ')';
            char reach[64] = "";
            if (normal) {
                why[n - 1] = '\0';
                snprintf(reach, sizeof reach, "; a normal's draws reach its mean +- %g sd)",
                         NORMAL_REACH_SD);
            }
            st = sb_fail(err, errlen, SB_ERR_INPUT,
                         "%s:%d:%d: error: inputs[%zu].%s: the %s draws reach %s = %.17g%s: %s%s",
                         s->source, in->line, in->col, i + 1, by[e], sb_dist_name(in->dist.kind),
                         in->key, end[e], pt, why, reach);
        }
    }
    free(c);
    return st;
}

static int uq_spec_load_in_c(const char *path, sb_uq_spec *s, char *err, size_t errlen)
{
    memset(s, 0, sizeof *s);
    snprintf(s->source, sizeof s->source, "%s", path);
    sb_yaml_doc *doc = NULL;
    int st = sb_yaml_load_file(path, &doc, err, errlen);
    if (st != SB_OK) return st == SB_ERR_IO ? SB_ERR_INPUT : st;
    st = parse(sb_yaml_root(doc), s, err, errlen);
    sb_yaml_free(doc);
    return st;
}

int sb_uq_spec_check(const sb_uq_spec *s, char *err, size_t errlen)
{
    sb_discard *nominal = malloc(sizeof *nominal);
    if (!nominal) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    int st = sb_discard_build(&s->setup, &s->design, nominal, err, errlen);
    if (st == SB_OK) st = sbi_uq_check_reach(s, nominal, err, errlen);
    free(nominal);
    return st;
}

int sb_uq_spec_load(const char *path, sb_uq_spec *s, char *err, size_t errlen)
{
    SBI_IN_C_NUMBERS(int, uq_spec_load_in_c(path, s, err, errlen));
}

size_t sb_uq_dims(const sb_uq_spec *s, int npetals)
{
    size_t n = 0;
    for (size_t i = 0; i < s->ninputs; i++)
        n += s->input[i].per_petal ? (size_t)npetals : 1;
    return n;
}

int sb_uq_dim_info(const sb_uq_spec *s, int npetals, size_t dim, size_t *input, int *petal,
                   char *label, size_t len)
{
    size_t d = 0;
    for (size_t i = 0; i < s->ninputs; i++) {
        const sb_uq_input *in = &s->input[i];
        size_t m = in->per_petal ? (size_t)npetals : 1;
        if (dim < d + m) {
            int p = in->per_petal ? (int)(dim - d) : in->petal;
            if (input) *input = i;
            if (petal) *petal = p;
            if (label) {
                if (p >= 0)
                    snprintf(label, len, "%s[petal%d]", in->key, p + 1);
                else
                    snprintf(label, len, "%s", in->key);
            }
            return SB_OK;
        }
        d += m;
    }
    return SB_ERR_INPUT;
}
