/* test_invariants.c: property tests of the kernel's metrics over random designs of the
 * parametric family, in every rotation mode (cg, heel, contact).
 *
 * Why: the metrics of docs/model.md section 9 (contact time and distance, in contact at the end,
 * separation) are bookkeeping on top of the integration, and a bookkeeping error (a seated
 * start counted as contact, a flag left set when the petal is far clear, a separation level
 * that ignores part of the section) does not show on one hand-checked design but does on a
 * few hundred. Each test checks one invariant that ties a metric to the time history the same
 * run returns, so none depends on a reference value.
 *
 * The family: seeded, reproducible random designs (splitmix64, fixed seed SWEEP_SEED, one
 * independent stream per case) around designs/lift-hole.yaml (scoop position 8..13 mm,
 * cavity amplitude 0..4 mm) and designs/conventional.yaml (scoop at 0: blunt leading edge),
 * alternately, with the petal mass in 0.010..0.020 kg and perturbed initial conditions
 * (q0 in +-2000 deg/s, w0 in +-5 m/s: petals that dig in as well as petals that lift off).
 * 100 designs x 3 modes (20 designs under sanitizers), each to the design's 6 m, plus up to 10
 * runs per mode cut short in the middle of a contact (so that some runs end in contact). The
 * sweep runs once, on two threads, and every sweep test checks its invariant over all of it.
 * Each failure prints the seed, the case, the design variables, the mode and the metric values;
 * each test also asserts that its implication was exercised both ways (some runs with contact
 * and some without, some separated, some ending in contact ...) so that none passes vacuously.
 *
 * Outside the sweep: the seated start of every shipped design in every mode, CVODE against
 * RK4 on three designs, and the number of solver re-initialisations on the conventional
 * design. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "sabot/design.h"
#include "sabot/geometry.h"
#include "sabot/kernel.h"
#include "kernel_testutil.h"
#include "core/util.h"

#define SWEEP_SEED UINT64_C(0x5AB07C0FFEE15EED)
#define NDESIGNS 100          /* random designs of the sweep (each run in the 3 modes) */
#define NDESIGNS_SANITIZED 20 /* the same, under ASan + UBSan (~5x slower) */
#define NMODES 3
#define MAX_REPORTS 12 /* violations printed in full per test (all are counted) */
#define RAD2DEG (180.0 / M_PI)

/* ---- the random family ---- */

/* the project's generator (core/util.h: splitmix64) */
static double uniform(uint64_t *s, double lo, double hi)
{
    return lo + (hi - lo) * sb_rng_uniform(s);
}

typedef struct case_vars {
    int index;       /* case number in the stream of SWEEP_SEED */
    int lift_hole;   /* base design: 1 lift-hole, 0 conventional */
    double scoop_mm; /* geometry.scoop.position_mm */
    double cav_mm;   /* geometry.cavity.amplitude_mm (lift-hole base only) */
    double mass_kg;  /* mass.petal_mass_kg */
    double q_degps;  /* initial.q_degps */
    double w_mps;    /* initial.w_mps */
} case_vars;

/* Case k: its own stream (seed mixed with k), so any case is reproducible on its own. Even
 * cases on the lift-hole base, odd ones on the conventional base. */
static void draw_case(int k, case_vars *c)
{
    uint64_t s = SWEEP_SEED ^ (UINT64_C(0xD1B54A32D192ED03) * (uint64_t)(k + 1));
    memset(c, 0, sizeof *c);
    c->index = k;
    c->lift_hole = (k % 2) == 0;
    if (c->lift_hole) {
        /* from just behind the ring chamfer (3.2 mm) to the scoop foot at the cavity start */
        c->scoop_mm = uniform(&s, 4.0, 12.2);
        c->cav_mm = uniform(&s, 0.0, 4.0);
        if (sb_rng_next(&s) % 8 == 0) c->cav_mm = 0.0; /* the end point: no cavity depth */
    }
    c->mass_kg = uniform(&s, 0.010, 0.020);
    c->q_degps = uniform(&s, -2000.0, 2000.0);
    c->w_mps = uniform(&s, -5.0, 5.0);
}

/* The case as the values set on its base design (%.17g: they read back to the same doubles),
 * so that a failing run can be rebuilt by hand. until_m: the run's run.until_downrange_m when
 * it is not the design's (0: the design's). */
static const char *describe(const case_vars *c, sb_mode mode, double until_m, char *buf, size_t n)
{
    char until[64] = "";
    if (until_m > 0.0) snprintf(until, sizeof until, ", run.until_downrange_m %.17g", until_m);
    if (c->lift_hole)
        snprintf(buf, n,
                 "seed 0x%016llx case %d: base lift-hole, geometry.scoop.position_mm %.17g, "
                 "geometry.cavity.amplitude_mm %.17g, mass.petal_mass_kg %.17g, initial.q_degps "
                 "%.17g, initial.w_mps %.17g, mode %s%s",
                 (unsigned long long)SWEEP_SEED, c->index, c->scoop_mm, c->cav_mm, c->mass_kg,
                 c->q_degps, c->w_mps, sb_mode_name(mode), until);
    else
        snprintf(buf, n,
                 "seed 0x%016llx case %d: base conventional, geometry.scoop.position_mm 0, "
                 "mass.petal_mass_kg %.17g, initial.q_degps %.17g, initial.w_mps %.17g, mode "
                 "%s%s",
                 (unsigned long long)SWEEP_SEED, c->index, c->mass_kg, c->q_degps, c->w_mps,
                 sb_mode_name(mode), until);
    return buf;
}

/* Builds the design of a case and its section; SB_OK, or not valid (sb_design_validate or the
 * geometry builder refuses it: the caller skips it, err says why). */
static int make_design(const case_vars *c, const sb_design *lift_hole,
                       const sb_design *conventional, sb_design *d, sb_petal *p, char *err,
                       size_t errlen)
{
    *d = c->lift_hole ? *lift_hole : *conventional;
    int rc = SB_OK;
    if (c->lift_hole) {
        if (rc == SB_OK)
            rc = sb_design_set_number(d, "geometry.scoop.position_mm", c->scoop_mm, err, errlen);
        if (rc == SB_OK)
            rc = sb_design_set_number(d, "geometry.cavity.amplitude_mm", c->cav_mm, err, errlen);
    } else {
        rc = sb_design_set_number(d, "geometry.scoop.position_mm", 0.0, err, errlen);
    }
    if (rc == SB_OK) rc = sb_design_set_number(d, "mass.petal_mass_kg", c->mass_kg, err, errlen);
    if (rc == SB_OK) rc = sb_design_set_number(d, "initial.q_degps", c->q_degps, err, errlen);
    if (rc == SB_OK) rc = sb_design_set_number(d, "initial.w_mps", c->w_mps, err, errlen);
    /* a failing set_number is a broken key, not an invalid point: fail loudly */
    if (rc != SB_OK) {
        print_error("sb_design_set_number: %s\n", err);
        fail();
    }
    rc = sb_design_validate(d, err, errlen);
    if (rc == SB_OK) rc = sb_petal_build(d, p, err, errlen);
    return rc;
}

/* ---- the sweep: run once, checked by every sweep test ---- */

typedef struct run_rec {
    case_vars cv;
    sb_mode mode;
    double until_m; /* > 0: a run cut short to end inside a contact (see ensure_sweep) */
    sb_design d;
    sb_petal petal; /* the section, for the lowest point of the whole petal (web included) */
    int rc;
    char err[512];
    sb_result res;
} run_rec;

static struct sweep {
    int done;
    int attempted, skipped;
    char first_skip[512];
    run_rec *runs;
    size_t nruns;
    size_t ntrunc; /* of which cut short to end inside a contact (the last ones) */
    double wall;   /* s, wall-clock time of the sweep */
} S;

static const sb_mode modes[NMODES] = {SB_MODE_CG, SB_MODE_HEEL, SB_MODE_CONTACT};

/* The runs are shared out over SWEEP_THREADS threads (the kernel is re-entrant); the workers
 * only call the library, never cmocka. */
#define SWEEP_THREADS 2
static pthread_mutex_t sweep_lock = PTHREAD_MUTEX_INITIALIZER;
static size_t sweep_next, sweep_end;

static void *sweep_worker(void *arg)
{
    (void)arg;
    for (;;) {
        pthread_mutex_lock(&sweep_lock);
        size_t i = sweep_next++;
        pthread_mutex_unlock(&sweep_lock);
        if (i >= sweep_end) return NULL;
        run_rec *r = &S.runs[i];
        r->rc = sb_run(&r->d, &r->res, r->err, sizeof r->err);
    }
}

static void run_range(size_t from, size_t to)
{
    sweep_next = from;
    sweep_end = to;
    pthread_t th[SWEEP_THREADS];
    int started = 0;
    for (int i = 0; i < SWEEP_THREADS; i++)
        if (pthread_create(&th[i], NULL, sweep_worker, NULL) == 0) started++;
    if (started == 0) sweep_worker(NULL);
    for (int i = 0; i < started; i++)
        pthread_join(th[i], NULL);
}

/* In contact at a sample: cg, a contact point below the surface; modes contact and heel, a
 * contact force (the penalty's, or the pivot's reaction while pinned) or a pinned heel (so that
 * a run cut there ends well inside the contact). */
static int sample_in_contact(sb_mode mode, const sb_sample *s)
{
    if (mode != SB_MODE_CG) return s->contact_force > 0.0 || s->pinned;
    return fmin(s->heel_clearance, s->front_clearance) < 0.0;
}

/* The downrange of the middle sample of the run's longest contact (at least 5 samples in
 * contact in a row), or 0 when it has none. */
static double mid_contact_downrange(const run_rec *rr)
{
    const sb_result *r = &rr->res;
    size_t best_len = 0, best_mid = 0, len = 0;
    for (size_t i = 1; i < r->nsamples; i++) {
        len = sample_in_contact(rr->mode, &r->samples[i]) ? len + 1 : 0;
        if (len > best_len) {
            best_len = len;
            best_mid = i - len / 2;
        }
    }
    return best_len >= 5 ? r->samples[best_mid].downrange : 0.0;
}

/* The sweep. Phase 1: the random designs in every mode to the design's 6 m. Every petal of the
 * family separates well within 6 m once the kernel is right, so no 6 m run ends in contact;
 * phase 2 exercises the other side of in_contact_at_end: up to NTRUNC runs per mode that had
 * a contact are run again with run.until_downrange cut to the middle of their longest contact. */
#define NTRUNC 10
#define NTRUNC_SANITIZED 4
static void ensure_sweep(void)
{
    if (S.done) return;
    sb_design lh, conv;
    load("lift-hole", &lh);
    load("conventional", &conv);
    int n = sanitized() ? NDESIGNS_SANITIZED : NDESIGNS;
    int ntrunc = sanitized() ? NTRUNC_SANITIZED : NTRUNC;
    S.runs = calloc((size_t)n * NMODES + (size_t)ntrunc * NMODES, sizeof *S.runs);
    assert_non_null(S.runs);
    for (int k = 0; k < n; k++) {
        case_vars cv;
        draw_case(k, &cv);
        sb_design d;
        sb_petal petal;
        char err[512];
        S.attempted++;
        if (make_design(&cv, &lh, &conv, &d, &petal, err, sizeof err) != SB_OK) {
            if (S.skipped++ == 0) snprintf(S.first_skip, sizeof S.first_skip, "%s", err);
            continue;
        }
        for (int m = 0; m < NMODES; m++) {
            run_rec *r = &S.runs[S.nruns++];
            r->cv = cv;
            r->mode = modes[m];
            r->d = d;
            r->d.run.mode = modes[m];
            r->petal = petal;
        }
    }
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    run_range(0, S.nruns);
    size_t nfull = S.nruns;
    for (int m = 0; m < NMODES; m++) {
        int picked = 0;
        for (size_t i = 0; i < nfull && picked < ntrunc; i++) {
            const run_rec *full = &S.runs[i];
            if (full->mode != modes[m] || full->rc != SB_OK) continue;
            double until = mid_contact_downrange(full);
            if (!(until > 0.0)) continue;
            run_rec *r = &S.runs[S.nruns++];
            r->cv = full->cv;
            r->mode = full->mode;
            r->until_m = until;
            r->d = full->d;
            r->d.run.until_downrange = until;
            r->petal = full->petal;
            picked++;
        }
    }
    S.ntrunc = S.nruns - nfull;
    run_range(nfull, S.nruns);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    S.wall = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    S.done = 1;
}

static int sweep_teardown(void **st)
{
    (void)st;
    for (size_t i = 0; i < S.nruns; i++)
        sb_result_free(&S.runs[i].res);
    free(S.runs);
    memset(&S, 0, sizeof S);
    return 0;
}

/* ---- helpers on a run's time history ---- */

/* Output interval in s. */
static double dt_out(const sb_design *d, const sb_result *r)
{
    return d->run.output_interval / r->velocity;
}

static double contact_clearance(const sb_sample *s)
{
    return fmin(s->heel_clearance, s->front_clearance);
}

/* Radial clearance above the projectile of the section point (xi, r) in the sample's pose. */
static double point_clearance(const sb_petal *p, const sb_result *r, const sb_sample *s, double xi,
                              double rr)
{
    double xb = r->mp.xi_cg - xi, zb = rr - r->mp.r_cg;
    return s->z + xb * sin(s->theta) + zb * cos(s->theta) - p->r_p;
}

/* The lowest point of the whole petal section, computed here from the section: the outline's
 * vertices, the contact points and the corners of the web under the ring (the rectangle
 * 0..xi_ls x r_p..r_s: its two feet at r_p; its top corners are the outline's A and G). The
 * lower of this and the sample's own min_clearance is returned, so a kernel whose
 * min_clearance leaves out part of the section cannot hide it. */
static double lowest_point(const run_rec *rr, const sb_sample *s)
{
    const sb_petal *p = &rr->petal;
    const sb_geometry *g = &rr->d.geom;
    double c = s->min_clearance;
    for (int i = 0; i < p->nverts; i++)
        c = fmin(c, point_clearance(p, &rr->res, s, p->vxi[i], p->vr[i]));
    for (int i = 0; i < SB_NPOINTS; i++)
        c = fmin(c, point_clearance(p, &rr->res, s, p->pt_xi[i], p->pt_r[i]));
    if (g->leading_edge == SB_LE_RING && g->web_fraction > 0.0 && g->xi_ls > 0.0) {
        c = fmin(c, point_clearance(p, &rr->res, s, 0.0, g->r_p));
        c = fmin(c, point_clearance(p, &rr->res, s, g->xi_ls, g->r_p));
    }
    return c;
}

static double min_contact_clearance(const sb_result *r, double *at)
{
    double c = INFINITY;
    *at = 0.0;
    for (size_t i = 0; i < r->nsamples; i++) {
        double ci = contact_clearance(&r->samples[i]);
        if (ci < c) {
            c = ci;
            *at = r->samples[i].downrange;
        }
    }
    return c;
}

/* Time the samples account for as contact: every output interval with contact at either end
 * (cg/heel: a contact point below the surface; contact mode: that, or a contact force). An
 * upper bound on the contact time, less contacts that begin and end between two samples. */
static double sampled_contact_time(const sb_result *r, int contact_mode)
{
    double tc = 0.0;
    for (size_t i = 1; i < r->nsamples; i++) {
        const sb_sample *a = &r->samples[i - 1], *b = &r->samples[i];
        int ca =
            contact_clearance(a) < 0.0 || (contact_mode && (a->contact_force > 0.0 || a->pinned));
        int cb =
            contact_clearance(b) < 0.0 || (contact_mode && (b->contact_force > 0.0 || b->pinned));
        if (ca || cb) tc += b->t - a->t;
    }
    return tc;
}

static void print_metrics(const run_rec *rr)
{
    const sb_result *r = &rr->res;
    const sb_sample *l = &r->samples[r->nsamples - 1];
    double at;
    double mc = min_contact_clearance(r, &at);
    print_error("    contact_time %.9g s (%.3g output intervals), contact_distance %.9g m, "
                "contact_point %d, in_contact_at_end %d, separation_reached %d at %.6g m, "
                "max_theta %.6g deg, contact_impulse %.6g N s, peak_contact_force %.6g N, "
                "events %ld\n",
                r->contact_time, r->contact_time / dt_out(&rr->d, r), r->contact_distance,
                r->contact_point, r->in_contact_at_end, r->separation_reached,
                r->separation_distance, r->max_theta * RAD2DEG, r->contact_impulse,
                r->peak_contact_force, r->events);
    print_error("    samples %zu: min over samples of min(heel, front clearance) %.6g m at %.6g m "
                "downrange; last sample at %.6g m: heel %.6g m, front %.6g m, min_clearance "
                "%.6g m, lowest point (web included) %.6g m, contact_force %.6g N\n",
                r->nsamples, mc, at, l->downrange, l->heel_clearance, l->front_clearance,
                l->min_clearance, lowest_point(rr, l), l->contact_force);
}

/* A violation: printed in full for the first MAX_REPORTS, counted always. */
static void violation(int *count, const run_rec *rr, const char *fmt, ...)
    CMOCKA_PRINTF_ATTRIBUTE(3, 4);
static void violation(int *count, const run_rec *rr, const char *fmt, ...)
{
    if ((*count)++ >= MAX_REPORTS) return;
    char buf[1024], what[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    print_error("VIOLATION (%s): %s\n", describe(&rr->cv, rr->mode, rr->until_m, buf, sizeof buf),
                what);
    print_metrics(rr);
}

static void end_of_checks(const char *test, int violations, int checked)
{
    print_message("%s: %d runs checked, %d violations (seed 0x%016llx)\n", test, checked,
                  violations, (unsigned long long)SWEEP_SEED);
    if (violations > 0) {
        print_error("%s: %d of %d runs violate the invariant (the first %d printed above)\n", test,
                    violations, checked, violations < MAX_REPORTS ? violations : MAX_REPORTS);
        fail();
    }
}

/* A side of an implication must have been seen at least this often among n runs. */
static int needed(size_t n)
{
    size_t k = n / 20;
    return k < 2 ? 2 : (int)k;
}

static void exercised(const char *what, int count, size_t n)
{
    if (count < needed(n)) {
        print_error("not exercised: %s in %d of %zu runs (need >= %d): the invariant would pass "
                    "vacuously\n",
                    what, count, n, needed(n));
        fail();
    }
}

/* ---- sweep tests ---- */

/* The family is mostly valid (fewer than 20% of the random points refused by
 * sb_design_validate or the geometry builder, and skipped) and every valid
 * point runs in every mode without a solver failure. */
static void test_random_family_is_mostly_valid_and_every_design_runs(void **st)
{
    (void)st;
    ensure_sweep();
    double kernel = 0.0;
    const run_rec *slowest = NULL;
    for (size_t i = 0; i < S.nruns; i++) {
        kernel += S.runs[i].res.wall_time;
        if (!slowest || S.runs[i].res.wall_time > slowest->res.wall_time) slowest = &S.runs[i];
    }
    print_message("sweep: %d designs drawn, %d skipped as invalid, %zu runs (%zu of them cut "
                  "short inside a contact) in %.2f s (%d threads, %.2f s of kernel time)\n",
                  S.attempted, S.skipped, S.nruns, S.ntrunc, S.wall, SWEEP_THREADS, kernel);
    if (S.skipped) print_message("first invalid design: %s\n", S.first_skip);
    if (slowest) {
        char buf[1024];
        print_message("slowest run: %.3f s, %ld events, %ld rhs evaluations (%s)\n",
                      slowest->res.wall_time, slowest->res.events, slowest->res.rhs_evals,
                      describe(&slowest->cv, slowest->mode, slowest->until_m, buf, sizeof buf));
    }
    if (!(5 * S.skipped < S.attempted)) {
        print_error("%d of %d random designs are invalid (>= 20%%); the first: %s\n", S.skipped,
                    S.attempted, S.first_skip);
        fail();
    }
    int failed = 0;
    for (size_t i = 0; i < S.nruns; i++) {
        const run_rec *rr = &S.runs[i];
        if (rr->rc == SB_OK) continue;
        char buf[1024];
        if (failed++ < MAX_REPORTS)
            print_error("FAILED RUN (%s): status %d: %s\n",
                        describe(&rr->cv, rr->mode, rr->until_m, buf, sizeof buf), rr->rc, rr->err);
    }
    if (failed) {
        print_error("%d of %zu valid runs failed\n", failed, S.nruns);
        fail();
    }
    assert_true(S.nruns >= NMODES * (size_t)(S.attempted - S.skipped));
}

/* Invariant 1. cg: contact_time > 0 iff some sample has a contact point below the
 * surface (min over samples of min(heel, front clearance) < 0); a contact seen by no sample
 * must be shorter than two output intervals. Modes contact and heel (whose pivot's reaction
 * counts as a contact force, the pinned time as contact time): contact_time > 0 iff
 * contact_impulse > 0, and peak_contact_force > 0 iff contact_time > 0. The impulse and the
 * peak force are accumulated at the samples too, so there the same allowance holds for a
 * contact without an impulse (shorter than two output intervals); an impulse or a peak force
 * without any contact time has no allowance. */
static void test_contact_time_positive_iff_clearance_went_negative(void **st)
{
    (void)st;
    ensure_sweep();
    int bad = 0, checked = 0, with_contact[2] = {0, 0}, without[2] = {0, 0};
    size_t n[2] = {0, 0};
    for (size_t i = 0; i < S.nruns; i++) {
        const run_rec *rr = &S.runs[i];
        if (rr->rc != SB_OK) continue;
        const sb_result *r = &rr->res;
        checked++;
        double two = 2.0 * dt_out(&rr->d, r);
        int cm = rr->mode != SB_MODE_CG; /* heel: the pivot, then the penalty contact */
        n[cm]++;
        if (r->contact_time > 0.0)
            with_contact[cm]++;
        else
            without[cm]++;
        if (!cm) {
            double at;
            double mc = min_contact_clearance(r, &at);
            if (r->contact_time > 0.0 && !(mc < 0.0) && !(r->contact_time < two))
                violation(&bad, rr,
                          "contact_time %.9g s >= 2 output intervals (%.9g s) but no sample "
                          "shows a contact point below the surface (min clearance %.6g m)",
                          r->contact_time, two, mc);
            if (r->contact_time <= 0.0 && mc < 0.0)
                violation(&bad, rr,
                          "contact_time %.9g s but a sample has a contact point %.6g m below "
                          "the surface (at %.6g m downrange)",
                          r->contact_time, mc, at);
        } else {
            if (r->contact_time > 0.0 && !(r->contact_impulse > 0.0) && !(r->contact_time < two))
                violation(&bad, rr,
                          "contact_time %.9g s >= 2 output intervals (%.9g s) but "
                          "contact_impulse %.6g N s",
                          r->contact_time, two, r->contact_impulse);
            if (r->contact_time <= 0.0 && r->contact_impulse > 0.0)
                violation(&bad, rr, "contact_impulse %.6g N s but contact_time %.9g s",
                          r->contact_impulse, r->contact_time);
            if (r->contact_time > 0.0 && !(r->peak_contact_force > 0.0) && !(r->contact_time < two))
                violation(&bad, rr,
                          "contact_time %.9g s >= 2 output intervals (%.9g s) but "
                          "peak_contact_force %.6g N",
                          r->contact_time, two, r->peak_contact_force);
            if (r->contact_time <= 0.0 && r->peak_contact_force > 0.0)
                violation(&bad, rr, "peak_contact_force %.6g N but contact_time %.9g s",
                          r->peak_contact_force, r->contact_time);
        }
    }
    print_message("cg runs: %d with contact, %d without; contact/heel-mode runs: %d with "
                  "contact, %d without\n",
                  with_contact[0], without[0], with_contact[1], without[1]);
    end_of_checks("contact_time > 0 iff clearance < 0", bad, checked);
    exercised("cg runs with contact_time > 0", with_contact[0], n[0]);
    exercised("cg runs with contact_time = 0", without[0], n[0]);
    exercised("contact/heel-mode runs with contact_time > 0", with_contact[1], n[1]);
    exercised("contact/heel-mode runs with contact_time = 0", without[1], n[1]);
}

/* Invariant 2. A separated petal is not in contact at the end, and from one output interval
 * past the separation distance on, the lowest point of the whole section (the web's foot
 * included) stays at or above the separation clearance (less 1e-6 m). */
static void test_separated_petal_is_clear_of_contact_and_stays_above_separation_clearance(void **st)
{
    (void)st;
    ensure_sweep();
    int bad = 0, checked = 0, separated = 0, not_separated = 0;
    long samples_checked = 0;
    for (size_t i = 0; i < S.nruns; i++) {
        const run_rec *rr = &S.runs[i];
        if (rr->rc != SB_OK) continue;
        const sb_result *r = &rr->res;
        checked++;
        if (!r->separation_reached) {
            not_separated++;
            continue;
        }
        separated++;
        if (r->in_contact_at_end)
            violation(&bad, rr, "separation reached at %.6g m but in_contact_at_end = 1",
                      r->separation_distance);
        double from = r->separation_distance + rr->d.run.output_interval;
        double level = rr->d.run.separation_clearance - 1e-6;
        double worst = INFINITY, worst_at = 0, worst_mc = 0;
        for (size_t k = 0; k < r->nsamples; k++) {
            const sb_sample *s = &r->samples[k];
            if (s->downrange < from) continue;
            samples_checked++;
            double c = lowest_point(rr, s);
            if (c < worst) {
                worst = c;
                worst_at = s->downrange;
                worst_mc = s->min_clearance;
            }
        }
        if (worst < level)
            violation(&bad, rr,
                      "separation reached at %.6g m (separation clearance %.6g m) but at %.6g m "
                      "downrange the lowest point of the section is %.6g m (sample "
                      "min_clearance %.6g m)",
                      r->separation_distance, rr->d.run.separation_clearance, worst_at, worst,
                      worst_mc);
    }
    print_message("%d runs separated, %d did not; %ld samples after separation checked\n",
                  separated, not_separated, samples_checked);
    end_of_checks("separated => clear", bad, checked);
    exercised("runs that separated", separated, (size_t)checked);
    assert_true(samples_checked > 0);
}

/* Invariant 3. in_contact_at_end agrees with the last sample: cg/heel, a contact point below
 * the surface; contact mode, a contact force. In mode contact a point below the surface whose
 * damped force has already fallen to zero (the very end of a contact) is still in contact
 * (docs/model.md section 9: in contact while the penalty contact is on, i.e. the point is
 * below the surface), so there a point below the surface also means in contact. A last
 * clearance within 1e-9 m of zero is the boundary and may go either way. The runs cut short
 * inside a contact (phase 2 of the sweep) give the in-contact side. */
static void test_in_contact_at_end_matches_last_sample(void **st)
{
    (void)st;
    ensure_sweep();
    int bad = 0, checked = 0, yes = 0, no = 0;
    for (size_t i = 0; i < S.nruns; i++) {
        const run_rec *rr = &S.runs[i];
        if (rr->rc != SB_OK) continue;
        const sb_result *r = &rr->res;
        checked++;
        const sb_sample *l = &r->samples[r->nsamples - 1];
        double c = contact_clearance(l);
        int expect = c < 0.0 || (rr->mode != SB_MODE_CG && (l->contact_force > 0.0 || l->pinned));
        if (expect)
            yes++;
        else
            no++;
        if (!!r->in_contact_at_end != expect && !(fabs(c) <= 1e-9))
            violation(&bad, rr,
                      "in_contact_at_end = %d but the last sample (%.6g m downrange) has "
                      "min(heel, front clearance) %.6g m and contact_force %.6g N",
                      r->in_contact_at_end, l->downrange, c, l->contact_force);
    }
    print_message("last sample in contact in %d runs, clear in %d\n", yes, no);
    end_of_checks("in_contact_at_end = last sample", bad, checked);
    exercised("runs ending in contact", yes, (size_t)checked);
    exercised("runs ending clear", no, (size_t)checked);
}

/* Invariant 4. contact_distance = velocity x contact_time, to 1e-12 relative. */
static void test_contact_distance_is_velocity_times_contact_time(void **st)
{
    (void)st;
    ensure_sweep();
    int bad = 0, checked = 0, nonzero = 0;
    for (size_t i = 0; i < S.nruns; i++) {
        const run_rec *rr = &S.runs[i];
        if (rr->rc != SB_OK) continue;
        const sb_result *r = &rr->res;
        checked++;
        double want = r->velocity * r->contact_time;
        if (want > 0.0) nonzero++;
        if (!(fabs(r->contact_distance - want) <= 1e-12 * fabs(want)))
            violation(&bad, rr,
                      "contact_distance %.17g m but velocity %.17g m/s x contact_time %.17g s = "
                      "%.17g m",
                      r->contact_distance, r->velocity, r->contact_time, want);
    }
    end_of_checks("contact_distance = V contact_time", bad, checked);
    exercised("runs with a contact distance > 0", nonzero, (size_t)checked);
}

/* ---- shipped designs ---- */

/* Invariant 5. The seated start is not contact: for each shipped design and mode whose first
 * sample after t = 0 has both contact points clear, no contact may be counted from the start.
 * A later, real contact (a tumbling petal that comes back down) is allowed: the contact time
 * may exceed the time the samples account for as contact (every output interval with contact
 * at either end) by less than two output intervals, which with no contact seen at all is the
 * rule of invariant 1 (contact_time 0 or below two output intervals). */
static void test_seated_start_is_not_contact(void **st)
{
    (void)st;
    const char *names[] = {"conventional", "lift", "lift-hole", "hvp016"};
    int bad = 0, checked = 0, lifted = 0;
    for (int k = 0; k < 4; k++)
        for (int m = 0; m < NMODES; m++) {
            sb_design d;
            load(names[k], &d);
            d.run.mode = modes[m];
            sb_result r;
            run_ok(&d, &r);
            checked++;
            assert_true(r.nsamples >= 2);
            const sb_sample *s1 = &r.samples[1];
            double two = 2.0 * dt_out(&d, &r);
            double seen = sampled_contact_time(&r, modes[m] != SB_MODE_CG);
            int clear = s1->heel_clearance > 0.0 && s1->front_clearance > 0.0 && !s1->pinned;
            print_message("%s %s: first sample at %.6g m: heel %.4g m, front %.4g m; "
                          "contact_time %.6g s, sampled contact %.6g s, in_contact_at_end %d\n",
                          names[k], sb_mode_name(modes[m]), s1->downrange, s1->heel_clearance,
                          s1->front_clearance, r.contact_time, seen, r.in_contact_at_end);
            if (clear) {
                lifted++;
                if (!(r.contact_time < seen + two)) {
                    if (bad++ < MAX_REPORTS)
                        print_error("VIOLATION (%s, mode %s): the petal is clear at the first "
                                    "sample (%.6g m: heel %.6g m, front %.6g m) but "
                                    "contact_time %.9g s = %.3g output intervals, of which the "
                                    "samples show %.9g s (allowed: less than that + 2 output "
                                    "intervals = %.9g s); in_contact_at_end %d, "
                                    "contact_impulse %.6g N s\n",
                                    names[k], sb_mode_name(modes[m]), s1->downrange,
                                    s1->heel_clearance, s1->front_clearance, r.contact_time,
                                    r.contact_time / dt_out(&d, &r), seen, seen + two,
                                    r.in_contact_at_end, r.contact_impulse);
                }
            }
            sb_result_free(&r);
        }
    print_message("seated start: %d of %d runs clear at the first sample\n", lifted, checked);
    if (bad) {
        print_error("%d of %d lifted-off runs count the seated start as contact\n", bad, lifted);
        fail();
    }
    assert_true(lifted >= 2);
}

/* Invariant 6. CVODE and fixed-step RK4 (default step) agree on the metrics, mode cg, over
 * 1.5 m: contact time within 2% + 2 RK4 steps, separation reached by both or neither and its
 * distance within 1% + 2 cm, max pitch within 1% + 0.1 deg. Designs: the shipped conventional
 * and lift-hole and the first valid random lift-hole-base design of the sweep's stream. RK4 is
 * not skipped under sanitizers: the three RK4 runs take about 1.5 s there (measured, ASan +
 * UBSan Debug build), against ~1 s in Release. */
static void test_cvode_and_rk4_agree_on_metrics(void **st)
{
    (void)st;
    sb_design lh, conv, rnd;
    load("lift-hole", &lh);
    load("conventional", &conv);
    case_vars cv;
    sb_petal petal;
    int found = 0;
    for (int k = 0; k < 40 && !found; k += 2) {
        char err[512];
        draw_case(k, &cv);
        found = make_design(&cv, &lh, &conv, &rnd, &petal, err, sizeof err) == SB_OK;
    }
    assert_true(found);
    const sb_design *designs[3] = {&conv, &lh, &rnd};
    const char *labels[3] = {"conventional", "lift-hole", "random"};
    int bad = 0, with_contact = 0, with_sep = 0;
    for (int k = 0; k < 3; k++) {
        sb_design d = *designs[k];
        d.run.mode = SB_MODE_CG;
        d.run.until_downrange = 1.5;
        d.run.integrator = SB_INTEGRATOR_CVODE;
        sb_result a, b;
        run_ok(&d, &a);
        d.run.integrator = SB_INTEGRATOR_RK4;
        double h = d.run.rk4_step;
        run_ok(&d, &b);
        char desc[1024];
        if (k == 2)
            describe(&cv, SB_MODE_CG, 1.5, desc, sizeof desc);
        else
            snprintf(desc, sizeof desc, "designs/%s.yaml, mode cg", labels[k]);
        print_message("%s over 1.5 m: contact_time cvode %.6g s rk4 %.6g s; separation cvode "
                      "%d %.6g m rk4 %d %.6g m; max_theta cvode %.6g deg rk4 %.6g deg; rk4 "
                      "%.2f s\n",
                      labels[k], a.contact_time, b.contact_time, a.separation_reached,
                      a.separation_distance, b.separation_reached, b.separation_distance,
                      a.max_theta * RAD2DEG, b.max_theta * RAD2DEG, b.wall_time);
        if (a.contact_time > 0.0) with_contact++;
        if (a.separation_reached) with_sep++;
        double tol = 0.02 * a.contact_time + 2.0 * h;
        if (!(fabs(b.contact_time - a.contact_time) <= tol)) {
            bad++;
            print_error("VIOLATION (%s): contact_time rk4 %.9g s vs cvode %.9g s (tol %.3g s)\n",
                        desc, b.contact_time, a.contact_time, tol);
        }
        if (a.separation_reached != b.separation_reached) {
            bad++;
            print_error("VIOLATION (%s): separation reached: cvode %d (%.6g m), rk4 %d (%.6g m)\n",
                        desc, a.separation_reached, a.separation_distance, b.separation_reached,
                        b.separation_distance);
        } else if (a.separation_reached) {
            tol = 0.01 * a.separation_distance + 0.02;
            if (!(fabs(b.separation_distance - a.separation_distance) <= tol)) {
                bad++;
                print_error("VIOLATION (%s): separation distance rk4 %.9g m vs cvode %.9g m "
                            "(tol %.3g m)\n",
                            desc, b.separation_distance, a.separation_distance, tol);
            }
        }
        tol = 0.01 * a.max_theta + 0.1 / RAD2DEG;
        if (!(fabs(b.max_theta - a.max_theta) <= tol)) {
            bad++;
            print_error("VIOLATION (%s): max_theta rk4 %.9g deg vs cvode %.9g deg (tol %.3g "
                        "deg)\n",
                        desc, b.max_theta * RAD2DEG, a.max_theta * RAD2DEG, tol * RAD2DEG);
        }
        sb_result_free(&a);
        sb_result_free(&b);
    }
    if (bad) {
        print_error("%d CVODE/RK4 disagreements\n", bad);
        fail();
    }
    /* not vacuous: a real contact time and a separation distance were compared */
    if (with_contact < 1 || with_sep < 1) {
        print_error("not exercised: %d of 3 designs with contact, %d with separation (need >= 1 "
                    "each)\n",
                    with_contact, with_sep);
        fail();
    }
}

/* The conventional design in mode cg re-initialises the solver seldom: events <= 20 (after
 * the kernel fix about 6; before it 136, one per change of the reflection count). */
static void test_conventional_cg_reinitialisations_fell(void **st)
{
    (void)st;
    sb_design d;
    load("conventional", &d);
    d.run.mode = SB_MODE_CG;
    sb_result r;
    run_ok(&d, &r);
    print_message("conventional cg: events %ld, rhs_evals %ld, steps %ld\n", r.events, r.rhs_evals,
                  r.steps);
    long events = r.events;
    sb_result_free(&r);
    if (!(events <= 20)) {
        print_error("conventional cg: %ld events (solver re-initialisations), want <= 20\n",
                    events);
        fail();
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_family_is_mostly_valid_and_every_design_runs),
        cmocka_unit_test(test_contact_time_positive_iff_clearance_went_negative),
        cmocka_unit_test(
            test_separated_petal_is_clear_of_contact_and_stays_above_separation_clearance),
        cmocka_unit_test(test_in_contact_at_end_matches_last_sample),
        cmocka_unit_test(test_contact_distance_is_velocity_times_contact_time),
        cmocka_unit_test(test_seated_start_is_not_contact),
        cmocka_unit_test(test_cvode_and_rk4_agree_on_metrics),
        cmocka_unit_test(test_conventional_cg_reinitialisations_fell),
    };
    return cmocka_run_group_tests(tests, NULL, sweep_teardown);
}
