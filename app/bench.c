/* bench.c: the benchmarks of `sabot bench` (see bench.h). Each figure is timed with
 * CLOCK_MONOTONIC around library calls (sb_run, sb_aero_loads, sb_campaign_run, the gas-dynamics
 * primitives) and reported as the median of repeated runs. Optimisations and campaigns write
 * into a temporary folder that is removed afterwards.
 * Depends on kernel.h, aero.h, gasdyn.h, campaign.h and jansson. */
#define _GNU_SOURCE /* mkdtemp, nftw (also in POSIX 2008 / XSI) */
#include "bench.h"

#include <ftw.h>
#include <limits.h>
#include <stdarg.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "sabot/aero.h"
#include "sabot/campaign.h"
#include "sabot/gasdyn.h"
#include "sabot/kernel.h"
#include "sabot/status.h"

#define BENCH_DEFAULT_REPEATS 5
#define BENCH_QUICK_REPEATS 3
#define BENCH_CAMPAIGN_REPEATS 3  /* the default campaign takes ~6 s on 1 + 2 threads */
#define BENCH_RK4_FIRST_STEP 1e-6 /* s: the RK4 search starts here and halves */
#define BENCH_RK4_MAX_HALVINGS 6  /* down to 1.6e-8 s */
#define BENCH_RK4_BUDGET_S 4.0    /* no halving whose run would take longer than this */
#define BENCH_RK4_QUICK_BUDGET_S 0.4
#define BENCH_RK4_REL_TOL 1e-3 /* equal accuracy: contact time and separation to 0.1 % */
#define BENCH_MAX_POSES 256    /* poses sampled from a trajectory for the loads bench */
#define BENCH_QUICK_MAXEVAL 8  /* optimisation budget per start with --quick */
#define BENCH_GAS_CALLS 200000 /* calls per gas-dynamics timing (quick: a quarter) */
/* Targets (issue "Performance"): trajectories per second on one core, metrics-only runs as an
 * optimiser makes them; a 3-variable optimisation; the default campaign on 2 threads. */
#define TARGET_TRAJ_PER_S 1000.0      /* designs/conventional.yaml, mode cg */
#define TARGET_LIFT_TRAJ_PER_S 3000.0 /* the slower of lift and lift-hole, mode cg */
#define TARGET_OPT_S 0.2
#define TARGET_SPEEDUP_2 1.8
/* Absolute floors of the relative errors of quantities that can be 0 (a contact time of 1e-12 s
 * is no contact): |a - ref| / max(|ref|, floor). */
#define CONTACT_TIME_FLOOR_S 1e-6
#define SEPARATION_FLOOR_M 1e-3

static const char *const bench_designs[] = {"conventional", "lift", "lift-hole", "hvp016"};
static const char *const bench_objectives[] = {"min-contact", "min-separation", "balanced"};
#define NDESIGNS (sizeof bench_designs / sizeof bench_designs[0])
#define NOBJECTIVES (sizeof bench_objectives / sizeof bench_objectives[0])

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

double sb_bench_median(double *v, size_t n)
{
    if (n == 0) return NAN;
    qsort(v, n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static void logf_bench(const sb_bench_opts *o, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
static void logf_bench(const sb_bench_opts *o, const char *fmt, ...)
{
    if (!o->log) return;
    va_list ap;
    va_start(ap, fmt);
    vfprintf(o->log, fmt, ap);
    va_end(ap);
    fputc('\n', o->log);
    fflush(o->log);
}

/* ---- the machine ---- */

static json_t *machine_json(void)
{
    char host[256] = "unknown", model[256] = "unknown";
    if (gethostname(host, sizeof host) != 0) snprintf(host, sizeof host, "unknown");
    host[sizeof host - 1] = '\0';
    FILE *f = fopen("/proc/cpuinfo", "r");
    if (f) {
        char line[512];
        while (fgets(line, sizeof line, f)) {
            if (strncmp(line, "model name", 10) != 0) continue;
            const char *c = strchr(line, ':');
            if (!c) continue;
            c++;
            while (*c == ' ' || *c == '\t')
                c++;
            snprintf(model, sizeof model, "%s", c);
            model[strcspn(model, "\n")] = '\0';
            break;
        }
        fclose(f);
    }
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    return json_pack("{s:s, s:s, s:I}", "hostname", host, "cpu_model", model, "cores",
                     (json_int_t)(cores > 0 ? cores : 1));
}

/* ---- trajectories ---- */

/* Runs d once; *wall is its wall time. The result is freed unless keep is given. */
static int run_once(const sb_design *d, sb_result *keep, double *wall, long *rhs, long *steps,
                    char *err, size_t errlen)
{
    sb_result res;
    double t0 = now_s();
    int rc = sb_run_metrics(d, &res, err, errlen); /* as an optimiser runs the kernel */
    *wall = now_s() - t0;
    if (rhs) *rhs = res.rhs_evals;
    if (steps) *steps = res.steps;
    if (keep && rc == SB_OK)
        *keep = res;
    else
        sb_result_free(&res);
    return rc;
}

/* Poses of a trajectory's samples (cg and contact modes: the samples' CG state). */
static size_t poses_of(const sb_result *res, sb_pose *poses, size_t cap)
{
    size_t n = res->nsamples < cap ? res->nsamples : cap;
    if (n == 0) return 0;
    for (size_t k = 0; k < n; k++) {
        size_t i = res->nsamples <= cap ? k : k * (res->nsamples - 1) / (n - 1);
        const sb_sample *s = &res->samples[i];
        double ct = cos(s->theta), st = sin(s->theta);
        poses[k].x = s->x;
        poses[k].z = s->z;
        poses[k].theta = s->theta;
        poses[k].vx = s->u * ct - s->w * st;
        poses[k].vz = s->u * st + s->w * ct;
    }
    return n;
}

/* Median ns per sb_aero_loads call over the poses of res. */
static int time_loads(const sb_design *d, const sb_result *res, int repeats, double *ns,
                      size_t *nposes, char *err, size_t errlen)
{
    sb_petal petal;
    sb_aero_ctx ctx;
    int rc = sb_petal_build(d, &petal, err, errlen);
    if (rc == SB_OK) rc = sb_aero_ctx_init(&ctx, d, &petal, err, errlen);
    if (rc != SB_OK) return rc;
    sb_pose poses[BENCH_MAX_POSES];
    sb_aero_mode modes[BENCH_MAX_POSES];
    size_t n = poses_of(res, poses, BENCH_MAX_POSES);
    if (n == 0) return sb_fail(err, errlen, SB_ERR_SOLVER, "%s: run gave no samples", d->name);
    for (size_t k = 0; k < n; k++)
        sb_aero_classify(&ctx, &poses[k], k ? &modes[k - 1] : NULL, &modes[k]);
    /* enough passes over the poses for ~20 ms per timing */
    double t0 = now_s();
    sb_loads L;
    volatile double sink = 0.0;
    for (size_t k = 0; k < n; k++) {
        if (sb_aero_loads(&ctx, &poses[k], &modes[k], &L) == SB_OK) sink += L.Fz;
    }
    double one = now_s() - t0;
    int passes = one > 0.0 ? (int)(0.02 / one) + 1 : 100;
    if (passes > 10000) passes = 10000;
    double t[32];
    int nr = repeats < 32 ? repeats : 32;
    for (int r = 0; r < nr; r++) {
        t0 = now_s();
        for (int p = 0; p < passes; p++)
            for (size_t k = 0; k < n; k++)
                if (sb_aero_loads(&ctx, &poses[k], &modes[k], &L) == SB_OK) sink += L.Fz;
        t[r] = (now_s() - t0) / ((double)passes * (double)n);
    }
    (void)sink;
    *ns = 1e9 * sb_bench_median(t, (size_t)nr);
    *nposes = n;
    return SB_OK;
}

static double rel_err(double a, double ref, double floor)
{
    return fabs(a - ref) / fmax(fabs(ref), floor);
}

/* CVODE against RK4: halves the RK4 step from BENCH_RK4_FIRST_STEP until contact time (mode
 * heel: pinned time) and separation distance agree with CVODE's to BENCH_RK4_REL_TOL (or the
 * halvings run out). */
static json_t *cvode_vs_rk4(const sb_design *base, const sb_result *cv, double cv_wall, int repeats,
                            double budget, char *err, size_t errlen)
{
    sb_design d = *base;
    d.run.integrator = SB_INTEGRATOR_RK4;
    double h = BENCH_RK4_FIRST_STEP, h_ok = h, wall = NAN, e_ct = NAN, e_sd = NAN;
    long rhs = 0;
    int matched = 0;
    for (int k = 0; k <= BENCH_RK4_MAX_HALVINGS; k++, h *= 0.5) {
        if (!isnan(wall) && 2.0 * wall > budget) break; /* the next run would cost 2x */
        d.run.rk4_step = h;
        /* the step limit must not cut the run short */
        long need = (long)(4.0 * d.run.until_downrange / (cv->velocity * h)) + 1000;
        if (d.run.max_steps < need) d.run.max_steps = need;
        sb_result r;
        double w;
        if (run_once(&d, &r, &w, &rhs, NULL, err, errlen) != SB_OK) continue;
        wall = w;
        h_ok = h;
        /* mode heel: the pinned time (the grazing re-contact after the pivot's release is the
         * integrators' noise, below 1 us: docs/model.md s2) */
        e_ct = d.run.mode == SB_MODE_HEEL
                   ? rel_err(r.pinned_time, cv->pinned_time, CONTACT_TIME_FLOOR_S)
                   : rel_err(r.contact_time, cv->contact_time, CONTACT_TIME_FLOOR_S);
        e_sd = r.separation_reached == cv->separation_reached
                   ? (cv->separation_reached ? rel_err(r.separation_distance,
                                                       cv->separation_distance, SEPARATION_FLOOR_M)
                                             : 0.0)
                   : INFINITY;
        sb_result_free(&r);
        if (e_ct <= BENCH_RK4_REL_TOL && e_sd <= BENCH_RK4_REL_TOL) {
            matched = 1;
            break;
        }
    }
    if (isnan(wall)) return NULL;
    d.run.rk4_step = h_ok; /* the matching step, or the last one that ran */
    if (matched && repeats > 1) {
        double t[32];
        int nr = repeats < 32 ? repeats : 32;
        t[0] = wall;
        for (int r = 1; r < nr; r++)
            if (run_once(&d, NULL, &t[r], NULL, NULL, err, errlen) != SB_OK) t[r] = wall;
        wall = sb_bench_median(t, (size_t)nr);
    }
    return json_pack("{s:f, s:f, s:f, s:I, s:b, s:f, s:f, s:f}", "cvode_wall_s", cv_wall,
                     "rk4_wall_s", wall, "rk4_step_s", h_ok, "rk4_rhs_evals", (json_int_t)rhs,
                     "matched", matched, "contact_time_rel_err", e_ct, "separation_rel_err",
                     isfinite(e_sd) ? e_sd : 1.0, "rk4_over_cvode", wall / cv_wall);
}

static int bench_trajectory(const sb_bench_opts *o, const char *src, const char *name, sb_mode mode,
                            int repeats, json_t *arr, char *err, size_t errlen)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/designs/%s.yaml", src, name);
    sb_design d;
    int rc = sb_design_load(path, &d, err, errlen);
    if (rc != SB_OK) return rc;
    d.run.mode = mode;
    d.run.integrator = SB_INTEGRATOR_CVODE;
    double t[32];
    int nr = repeats < 32 ? repeats : 32;
    long rhs = 0, steps = 0, events = 0;
    sb_result first;
    for (int r = 0; r < nr; r++) {
        rc = run_once(&d, r == 0 ? &first : NULL, &t[r], &rhs, &steps, err, errlen);
        if (rc != SB_OK) {
            if (r > 0) sb_result_free(&first);
            return rc;
        }
    }
    double wall = sb_bench_median(t, (size_t)nr);
    events = first.events;
    double ns_loads = NAN;
    size_t nposes = 0;
    rc = time_loads(&d, &first, repeats, &ns_loads, &nposes, err, errlen);
    json_t *cr = NULL;
    if (rc == SB_OK)
        cr = cvode_vs_rk4(&d, &first, wall, o->quick ? 1 : repeats,
                          o->quick ? BENCH_RK4_QUICK_BUDGET_S : BENCH_RK4_BUDGET_S, err, errlen);
    sb_result_free(&first);
    if (rc != SB_OK) return rc;
    if (!cr) return sb_fail(err, errlen, SB_ERR_SOLVER, "%s: RK4 failed at every step", name);
    json_array_append_new(
        arr, json_pack("{s:s, s:s, s:f, s:f, s:I, s:I, s:I, s:f, s:f, s:I, s:o}", "design", name,
                       "mode", sb_mode_name(mode), "trajectories_per_s", 1.0 / wall, "wall_time_s",
                       wall, "rhs_evals", (json_int_t)rhs, "steps", (json_int_t)steps, "events",
                       (json_int_t)events, "ns_per_rhs", 1e9 * wall / (double)(rhs > 0 ? rhs : 1),
                       "ns_per_aero_loads", ns_loads, "aero_poses", (json_int_t)nposes,
                       "cvode_vs_rk4", cr));
    logf_bench(o, "bench: %-12s %-7s %9.1f traj/s  %6ld rhs  %8.0f ns/rhs  %8.0f ns/loads", name,
               sb_mode_name(mode), 1.0 / wall, rhs, 1e9 * wall / (double)(rhs > 0 ? rhs : 1),
               ns_loads);
    return SB_OK;
}

/* ---- optimisations and campaigns (in a temporary folder) ---- */

static int rm_entry(const char *p, const struct stat *sb, int flag, struct FTW *ftw)
{
    (void)sb;
    (void)flag;
    (void)ftw;
    return remove(p);
}

static void rm_tree(const char *dir)
{
    nftw(dir, rm_entry, 16, FTW_DEPTH | FTW_PHYS);
}

static int make_tmp(char *buf, size_t len, char *err, size_t errlen)
{
    const char *tmp = getenv("TMPDIR");
    snprintf(buf, len, "%s/sabot-bench-XXXXXX", tmp && *tmp ? tmp : "/tmp");
    if (!mkdtemp(buf)) return sb_fail(err, errlen, SB_ERR_IO, "%s: cannot create a folder", buf);
    return SB_OK;
}

/* Runs campaign c into a fresh subfolder of tmp; *wall its wall time, *evals its evaluations. */
static int run_campaign_timed(sb_campaign *c, const char *tmp, int jobs, int flat, int journal,
                              double *wall, long *evals, char *err, size_t errlen)
{
    char dir[4096];
    snprintf(dir, sizeof dir, "%s/run", tmp);
    rm_tree(dir);
    sb_campaign_opts co;
    sb_campaign_opts_default(&co);
    co.jobs = jobs;
    co.journal = journal;
    co.force = 1;
    co.flat = flat;
    double t0 = now_s();
    int rc = sb_campaign_run(c, dir, &co, err, errlen);
    *wall = now_s() - t0;
    if (rc != SB_OK) return rc;
    *evals = 0;
    for (size_t i = 0; i < sb_campaign_nstudies(c); i++) {
        const sb_study_result *s = sb_campaign_study_result(c, i);
        if (s) *evals += (long)s->evaluations;
    }
    rm_tree(dir);
    return SB_OK;
}

/* A run that timed its work: done, or a study that ended without a feasible point. */
static int timed(int rc)
{
    return rc == SB_OK || rc == SB_ERR_SOLVER;
}

static int bench_optimisations(const sb_bench_opts *o, const char *src, const char *tmp,
                               int repeats, json_t *arr, char *err, size_t errlen)
{
    for (size_t i = 0; i < NOBJECTIVES; i++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/objectives/%s.yaml", src, bench_objectives[i]);
        sb_campaign *c = NULL;
        int rc = sb_campaign_single(path, SB_STUDY_OPTIMIZE, 0, &c, err, errlen);
        if (rc != SB_OK) return rc;
        if (o->quick) sb_campaign_set_maxeval(c, BENCH_QUICK_MAXEVAL);
        double t[32], t2[32];
        int nr = repeats < 32 ? repeats : 32;
        long evals = 0;
        for (int r = 0; r < nr && timed(rc); r++) {
            rc = run_campaign_timed(c, tmp, 1, 1, 0, &t[r], &evals, err, errlen);
            if (timed(rc)) rc = run_campaign_timed(c, tmp, 2, 1, 0, &t2[r], &evals, err, errlen);
        }
        sb_campaign_free(c);
        if (!timed(rc)) return rc;
        double wall = sb_bench_median(t, (size_t)nr), wall2 = sb_bench_median(t2, (size_t)nr);
        json_array_append_new(
            arr,
            json_pack("{s:s, s:f, s:f, s:I, s:f, s:I}", "objective", bench_objectives[i],
                      "wall_time_s", wall, "wall_time_2_threads_s", wall2, "evaluations",
                      (json_int_t)evals, "s_per_evaluation", wall / (double)(evals > 0 ? evals : 1),
                      "maxeval_override", (json_int_t)(o->quick ? BENCH_QUICK_MAXEVAL : 0)));
        logf_bench(o, "bench: optimise %-15s %7.3f s (%.3f s on 2 threads)  %ld evaluations",
                   bench_objectives[i], wall, wall2, evals);
    }
    return SB_OK;
}

/* With --quick, a 16-point parameter study of lift-hole.yaml's cavity depth (one task per
 * point); else the default campaign itself (objectives/default-campaign.yaml: every phase of
 * the sample-polish strategy, the Pareto front, the journal), as the main job runs it. */
static int write_quick_campaign(const char *path, const char *src, char *err, size_t errlen)
{
    FILE *f = fopen(path, "w");
    if (!f) return sb_fail(err, errlen, SB_ERR_IO, "%s: cannot write", path);
    char abs_src[PATH_MAX];
    if (!realpath(src, abs_src)) {
        fclose(f);
        return sb_fail(err, errlen, SB_ERR_IO, "%s: cannot resolve the source folder", src);
    }
    fprintf(f,
            "name: bench\n"
            "studies:\n"
            "  - name: sweep\n"
            "    kind: parameter\n"
            "    objective: %s/objectives/min-contact.yaml\n"
            "    sampling: grid\n"
            "    variables:\n"
            "      geometry.cavity.amplitude_mm: {lower: 1, upper: 5, points: 16}\n",
            abs_src);
    if (fclose(f) != 0) return sb_fail(err, errlen, SB_ERR_IO, "%s: cannot write", path);
    return SB_OK;
}

static int bench_campaign(const sb_bench_opts *o, const char *src, const char *tmp, int repeats,
                          json_t **out, char *err, size_t errlen)
{
    char path[4096];
    int rc = SB_OK;
    if (o->quick) {
        snprintf(path, sizeof path, "%s/campaign.yaml", tmp);
        rc = write_quick_campaign(path, src, err, errlen);
    } else {
        snprintf(path, sizeof path, "%s/objectives/default-campaign.yaml", src);
    }
    sb_campaign *c = NULL;
    if (rc == SB_OK) rc = sb_campaign_load(path, &c, err, errlen);
    if (rc != SB_OK) return rc;
    double t1[32], t2[32];
    int cap = o->quick ? 32 : BENCH_CAMPAIGN_REPEATS, nr = repeats < cap ? repeats : cap;
    long evals = 0;
    for (int r = 0; r < nr && rc == SB_OK; r++) {
        rc = run_campaign_timed(c, tmp, 1, 0, 1, &t1[r], &evals, err, errlen);
        if (rc == SB_OK) rc = run_campaign_timed(c, tmp, 2, 0, 1, &t2[r], &evals, err, errlen);
    }
    sb_campaign_free(c);
    if (rc != SB_OK) return rc;
    double w1 = sb_bench_median(t1, (size_t)nr), w2 = sb_bench_median(t2, (size_t)nr);
    const char *name = o->quick ? "16-point parameter study" : "default campaign";
    *out = json_pack("{s:s, s:I, s:f, s:f, s:f, s:f, s:f}", "campaign", name, "evaluations",
                     (json_int_t)evals, "wall_time_1_s", w1, "wall_time_2_s", w2, "evals_per_s_1",
                     (double)evals / w1, "evals_per_s_2", (double)evals / w2, "parallel_efficiency",
                     w1 / (2.0 * w2));
    logf_bench(o, "bench: %s, %ld evaluations: %.3f s on 1 thread, %.3f s on 2 (%.0f %%)", name,
               evals, w1, w2, 100.0 * w1 / (2.0 * w2));
    return SB_OK;
}

/* ---- gas dynamics ---- */

enum {
    GAS_NORMAL,
    GAS_OBLIQUE,
    GAS_OBLIQUE_TRAIN,
    GAS_THETAMAX,
    GAS_PMINV,
    GAS_AREAMACH,
    GAS_COUNT
};
static const char *const gas_names[GAS_COUNT] = {
    "normal_shock_ns", "oblique_shock_ns",         "oblique_train_shock_ns",
    "theta_max_ns",    "prandtl_meyer_inverse_ns", "area_mach_inverse_ns"};
#define GAS_SWEEP 1000 /* inputs swept over this many values */

/* ns per call of primitive k over n calls with inputs swept across their ranges. The train's
 * shock (sb_gas_oblique_weak_turn) takes its deflection prepared, as a reflection train does. */
static double gas_time(int k, int n)
{
    const double g = SB_GAMMA_AIR;
    static sb_gas_turn turns[GAS_SWEEP];
    for (int i = 0; i < GAS_SWEEP; i++)
        sb_gas_turn_init(0.03 + 0.2 * (double)i / GAS_SWEEP, &turns[i]);
    volatile double sink = 0.0;
    double t0 = now_s();
    for (int i = 0; i < n; i++) {
        double f = (double)(i % GAS_SWEEP) / GAS_SWEEP; /* 0 .. 1 */
        double M = 1.2 + 3.8 * f, out = 0.0, b = 0.0;
        sb_normal_shock ns;
        sb_oblique_shock os;
        switch (k) {
        case GAS_NORMAL:
            if (sb_gas_normal_shock(M, g, &ns) == SB_OK) out = ns.p2_p1;
            break;
        case GAS_OBLIQUE: /* half of theta_max at this M (theta_max(1.2) ~ 3.9 deg) */
            if (sb_gas_oblique_shock(M, 0.03 + 0.2 * f, g, 0, &os) == SB_OK) out = os.beta;
            break;
        case GAS_OBLIQUE_TRAIN: {
            sb_oblique_weak ow;
            if (sb_gas_oblique_weak_turn(M, g, &turns[i % GAS_SWEEP], &ow) == SB_OK)
                out = ow.tan_beta;
            break;
        }
        case GAS_THETAMAX:
            if (sb_gas_theta_max(M, g, &out, &b) == SB_OK) out += b;
            break;
        case GAS_PMINV: /* nu from 1 to 70 deg */
            sb_gas_prandtl_meyer_inverse((1.0 + 69.0 * f) * M_PI / 180.0, g, &out);
            break;
        default:
            sb_gas_area_mach_inverse(1.01 + 9.0 * f, g, i & 1, &out);
            break;
        }
        sink += out;
    }
    (void)sink;
    return 1e9 * (now_s() - t0) / (double)n;
}

static json_t *bench_gas(const sb_bench_opts *o, int repeats)
{
    json_t *j = json_object();
    int n = o->quick ? BENCH_GAS_CALLS / 4 : BENCH_GAS_CALLS;
    for (int k = 0; k < GAS_COUNT; k++) {
        double t[32];
        int nr = repeats < 32 ? repeats : 32;
        for (int r = 0; r < nr; r++)
            t[r] = gas_time(k, n);
        json_object_set_new(j, gas_names[k], json_real(sb_bench_median(t, (size_t)nr)));
    }
    return j;
}

/* ---- the reflection train: its cost against its length ---- */

/* Trains at M1 5, alpha 0.5 deg in a 20 mm gap, from 4 mm down to 0.1 mm at the front end: 1 to
 * about 150 reflections. Each timed with the train table and shock by shock. */
#define TRAIN_M1 5.0
#define TRAIN_ALPHA_DEG 0.5
#define TRAIN_LW 0.02
static const double train_h_in[] = {4e-3, 1e-3, 5e-4, 3e-4, 1e-4};
#define NTRAINS (sizeof train_h_in / sizeof train_h_in[0])

/* ns per sb_gap_solve of the train with front-end height h_in; *points: its reflections. */
static double train_time(double h_in, int table, int n, int *points)
{
    double alpha = TRAIN_ALPHA_DEG * M_PI / 180.0;
    sb_gap_in in = {0};
    in.M1 = TRAIN_M1;
    in.p1 = 1e5;
    in.gamma = SB_GAMMA_AIR;
    in.h_in = h_in;
    in.h_e = h_in - TRAIN_LW * tan(alpha);
    in.Lw = TRAIN_LW;
    in.venting = SB_VENT_LATERAL;
    in.max_cells = 1000;
    in.skip_totals = 1;
    in.train_table = table;
    static sb_gap_flow g;
    sb_gap_solve(&in, &g); /* builds the table's nodes first */
    *points = g.reflections;
    volatile double sink = 0.0;
    double t0 = now_s();
    for (int i = 0; i < n; i++) {
        in.M1 = TRAIN_M1 + 1e-9 * (i & 7); /* a new state each call, as in a run */
        sb_gap_solve(&in, &g);
        sink += g.pc[0];
    }
    (void)sink;
    return 1e9 * (now_s() - t0) / (double)n;
}

static json_t *bench_trains(const sb_bench_opts *o, int repeats)
{
    json_t *arr = json_array();
    int n = o->quick ? BENCH_GAS_CALLS / 40 : BENCH_GAS_CALLS / 10;
    for (size_t k = 0; k < NTRAINS; k++) {
        double t[2][32];
        int nr = repeats < 32 ? repeats : 32, points = 0;
        for (int table = 0; table < 2; table++)
            for (int r = 0; r < nr; r++)
                t[table][r] = train_time(train_h_in[k], table, n, &points);
        json_array_append_new(arr, json_pack("{s:f, s:f, s:f, s:i, s:f, s:f}", "M1", TRAIN_M1,
                                             "alpha_deg", TRAIN_ALPHA_DEG, "h_in_mm",
                                             1e3 * train_h_in[k], "reflections", points, "exact_ns",
                                             sb_bench_median(t[0], (size_t)nr), "table_ns",
                                             sb_bench_median(t[1], (size_t)nr)));
    }
    return arr;
}

/* ---- everything ---- */

/* One target: the measured figure, the target, and met / missed, or "not judged" with the
 * reason (a --quick run caps the optimisations' budgets and runs a tiny campaign). */
static json_t *target(double value, double goal, int higher_better, const char *not_judged)
{
    const char *verdict = not_judged                                       ? "not judged"
                          : !isfinite(value)                               ? "missed"
                          : (higher_better ? value >= goal : value < goal) ? "met"
                                                                           : "missed";
    json_t *t = json_pack("{s:f, s:f, s:s}", "value", isfinite(value) ? value : -1.0, "target",
                          goal, "verdict", verdict);
    if (not_judged) json_object_set_new(t, "why_not_judged", json_string(not_judged));
    return t;
}

static json_t *targets_json(const json_t *traj, const json_t *opts, const json_t *camp, int quick)
{
    double conv = NAN, lift = INFINITY, best_opt = INFINITY;
    size_t i;
    json_t *v;
    json_array_foreach(traj, i, v)
    {
        const char *d = json_string_value(json_object_get(v, "design"));
        if (strcmp(json_string_value(json_object_get(v, "mode")), "cg") != 0) continue;
        double tps = json_real_value(json_object_get(v, "trajectories_per_s"));
        if (!strcmp(d, "conventional")) conv = tps;
        if (!strcmp(d, "lift") || !strcmp(d, "lift-hole")) lift = fmin(lift, tps);
    }
    json_array_foreach(opts, i, v)
    {
        double w = json_real_value(json_object_get(v, "wall_time_s"));
        if (w < best_opt) best_opt = w;
    }
    double speedup = 2.0 * json_real_value(json_object_get(camp, "parallel_efficiency"));
    const char *why_q = quick ? "--quick caps the budgets: run without --quick" : NULL;
    const char *why_c = quick ? "--quick runs a 16-point study, not the default campaign" : NULL;
    return json_pack("{s:o, s:o, s:o, s:o}", "conventional_cg_traj_per_s",
                     target(conv, TARGET_TRAJ_PER_S, 1, NULL), "lift_cg_traj_per_s",
                     target(lift, TARGET_LIFT_TRAJ_PER_S, 1, NULL), "fastest_3var_optimisation_s",
                     target(best_opt, TARGET_OPT_S, 0, why_q), "campaign_speedup_2_threads",
                     target(speedup, TARGET_SPEEDUP_2, 1, why_c));
}

int sb_bench_run(const sb_bench_opts *o, json_t **out, char *err, size_t errlen)
{
    *out = NULL;
    const char *src = o->source_dir && *o->source_dir ? o->source_dir : ".";
    int repeats = o->repeats > 0 ? o->repeats
                  : o->quick     ? BENCH_QUICK_REPEATS
                                 : BENCH_DEFAULT_REPEATS;
    json_t *j = json_object(), *traj = json_array(), *opts = json_array(), *camp = NULL;
    json_object_set_new(j, "machine", machine_json());
    json_object_set_new(j, "settings",
                        json_pack("{s:b, s:i}", "quick", o->quick, "repeats", repeats));
    static const sb_mode modes[] = {SB_MODE_CG, SB_MODE_HEEL, SB_MODE_CONTACT};
    int rc = SB_OK;
    for (size_t i = 0; i < NDESIGNS && rc == SB_OK; i++)
        for (size_t m = 0; m < 3 && rc == SB_OK; m++)
            rc = bench_trajectory(o, src, bench_designs[i], modes[m], repeats, traj, err, errlen);
    char tmp[4096] = "";
    if (rc == SB_OK) rc = make_tmp(tmp, sizeof tmp, err, errlen);
    if (rc == SB_OK)
        rc = bench_optimisations(o, src, tmp, o->quick ? 1 : repeats, opts, err, errlen);
    if (rc == SB_OK) rc = bench_campaign(o, src, tmp, repeats, &camp, err, errlen);
    if (tmp[0]) rm_tree(tmp);
    json_object_set_new(j, "trajectories", traj);
    json_object_set_new(j, "optimisations", opts);
    if (rc != SB_OK) {
        json_decref(j);
        return rc;
    }
    json_object_set_new(j, "campaign", camp);
    json_object_set_new(j, "gasdyn", bench_gas(o, repeats));
    json_object_set_new(j, "trains", bench_trains(o, repeats));
    json_object_set_new(j, "targets", targets_json(traj, opts, camp, o->quick));
    *out = j;
    return SB_OK;
}

static double num(const json_t *o, const char *k)
{
    const json_t *v = json_object_get(o, k);
    return json_is_number(v) ? json_number_value(v) : NAN;
}

void sb_bench_print(const json_t *j, FILE *f)
{
    const json_t *m = json_object_get(j, "machine");
    fprintf(f, "machine: %s, %s, %lld cores\n", json_string_value(json_object_get(m, "hostname")),
            json_string_value(json_object_get(m, "cpu_model")),
            (long long)json_integer_value(json_object_get(m, "cores")));
    const json_t *s = json_object_get(j, "settings");
    fprintf(f, "medians of %lld runs%s\n\n",
            (long long)json_integer_value(json_object_get(s, "repeats")),
            json_is_true(json_object_get(s, "quick")) ? " (--quick)" : "");
    fprintf(f, "trajectories: metrics-only runs (sb_run_metrics, as an optimiser makes them); "
               "events = events and resyncs handled (CVODE re-initialised at those that change the "
               "right-hand side); rk4: the fixed-step RK4 at equal accuracy "
               "(contact time and separation within 0.1 %%, floors 1 us and 1 mm)\n");
    fprintf(f, "%-12s %-7s %10s %8s %6s %9s %9s %10s %10s %10s %8s %6s\n", "design", "mode",
            "traj/s", "rhs", "events", "ns/rhs", "ns/loads", "cvode_s", "rk4_s", "rk4_step",
            "rk4/cv", "match");
    size_t i;
    json_t *v;
    json_array_foreach(json_object_get(j, "trajectories"), i, v)
    {
        const json_t *c = json_object_get(v, "cvode_vs_rk4");
        fprintf(f, "%-12s %-7s %10.1f %8lld %6lld %9.0f %9.0f %10.4f %10.4f %10.2e %8.1f %6s\n",
                json_string_value(json_object_get(v, "design")),
                json_string_value(json_object_get(v, "mode")), num(v, "trajectories_per_s"),
                (long long)json_integer_value(json_object_get(v, "rhs_evals")),
                (long long)json_integer_value(json_object_get(v, "events")), num(v, "ns_per_rhs"),
                num(v, "ns_per_aero_loads"), num(c, "cvode_wall_s"), num(c, "rk4_wall_s"),
                num(c, "rk4_step_s"), num(c, "rk4_wall_s") / num(c, "cvode_wall_s"),
                json_is_true(json_object_get(c, "matched")) ? "yes" : "no");
    }
    fprintf(f, "\n%-16s %10s %12s %6s %10s\n", "objective", "wall_s", "wall_2thr_s", "evals",
            "s/eval");
    json_array_foreach(json_object_get(j, "optimisations"), i, v)
    {
        fprintf(f, "%-16s %10.3f %12.3f %6lld %10.4f%s\n",
                json_string_value(json_object_get(v, "objective")), num(v, "wall_time_s"),
                num(v, "wall_time_2_threads_s"),
                (long long)json_integer_value(json_object_get(v, "evaluations")),
                num(v, "s_per_evaluation"),
                json_integer_value(json_object_get(v, "maxeval_override")) ? "  (maxeval capped)"
                                                                           : "");
    }
    const json_t *c = json_object_get(j, "campaign");
    fprintf(f,
            "\ncampaign (%s): %lld evaluations, %.3f s on 1 thread (%.1f eval/s), %.3f s on 2 "
            "(%.1f eval/s), parallel efficiency %.1f %%\n",
            json_string_value(json_object_get(c, "campaign")),
            (long long)json_integer_value(json_object_get(c, "evaluations")),
            num(c, "wall_time_1_s"), num(c, "evals_per_s_1"), num(c, "wall_time_2_s"),
            num(c, "evals_per_s_2"), 100.0 * num(c, "parallel_efficiency"));
    const json_t *g = json_object_get(j, "gasdyn");
    fprintf(f, "\ngas dynamics (ns/call):");
    for (int k = 0; k < GAS_COUNT; k++)
        fprintf(f, " %s %.1f", gas_names[k], num(g, gas_names[k]));
    const json_t *tr = json_object_get(j, "trains");
    fprintf(f, "\n\nreflection trains (M1 %g, alpha %g deg, %g mm gap; ns per sb_gap_solve):\n",
            TRAIN_M1, TRAIN_ALPHA_DEG, 1e3 * TRAIN_LW);
    fprintf(f, "  %8s %11s %10s %10s %10s %12s\n", "h_in_mm", "reflections", "exact_ns", "table_ns",
            "exact/table", "table_ns/refl");
    for (size_t i = 0; i < json_array_size(tr); i++) {
        const json_t *x = json_array_get(tr, i);
        double r = num(x, "reflections");
        fprintf(f, "  %8.3g %11.0f %10.0f %10.0f %10.1f %12.1f\n", num(x, "h_in_mm"), r,
                num(x, "exact_ns"), num(x, "table_ns"), num(x, "exact_ns") / num(x, "table_ns"),
                num(x, "table_ns") / (r > 0 ? r : 1));
    }
    const json_t *t = json_object_get(j, "targets");
    static const char *const tnames[4] = {"conventional_cg_traj_per_s", "lift_cg_traj_per_s",
                                          "fastest_3var_optimisation_s",
                                          "campaign_speedup_2_threads"};
    fprintf(f, "\n\ntargets:\n");
    for (int k = 0; k < 4; k++) {
        const json_t *x = json_object_get(t, tnames[k]);
        const char *why = json_string_value(json_object_get(x, "why_not_judged"));
        fprintf(f, "  %-30s %10.4g (target %s %g): %s%s%s\n", tnames[k], num(x, "value"),
                k == 2 ? "<" : ">=", num(x, "target"),
                json_string_value(json_object_get(x, "verdict")), why ? ", " : "", why ? why : "");
    }
}
