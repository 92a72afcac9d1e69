/* test_continuity.c: the loads have no jump (docs/model.md section 10.9, "Continuity"). For each
 * shipped design the loads F_x, F_z, M_y of sb_aero_loads are swept at rest in frame F (CG at
 * x = 0, z = r_cg + offset, pitch theta, vx = vz = 0, so the relative wind is the free stream),
 * with the mode flags classified afresh at every point (sb_aero_classify, prev = NULL):
 *   (a) pitch -30..390 deg in 0.01 deg at CG offsets 0, 5, 20, 200 mm (at offset 0 the petal
 *       intersects the projectile at some pitches; the loads are still defined);
 *   (b) CG offset 0..200 mm at pitches 0, 2, 10, 45, 80, 95, 170 deg: 1 um steps to 5 mm, then a
 *       geometric grid (1.2 to 49 um) to 200 mm, 20,000 points;
 *   (c) Mach 1.5..10 in 0.001 at pitches 2, 10, 30, 60 deg and offsets 0.5, 2, 20 mm (the
 *       context re-initialised at each Mach number).
 * Every step that stands out from its neighbours (|delta| above STANDOUT times the median |delta|
 * of its NEIGH neighbouring steps and above FLOOR of the sweep's scale, max |load| along it) is
 * bisected (HALVINGS halvings, or until the interval is two adjacent doubles), following the half
 * that carries the larger change. A jump is a change that does not tend to zero: the change over
 * the final interval above JUMP_FINAL of the scale, or above FLOOR of it and not falling by
 * DECAY over the last 10 halvings. A steep but continuous change is allowed (and its size is
 * printed). The sealed gap (model.gap_venting none) has an intended hysteresis (started /
 * unstarted inlet): its sweep asserts continuity only where the mode flags at the two ends of
 * the final interval agree, and reports the rest.
 * Only the public headers are used; the mode flags are compared as a whole (memcmp of a zeroed
 * sb_aero_mode), so the test does not depend on their fields. Under the sanitizers
 * (SABOT_SANITIZED) the sweeps are thinned 5x. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sabot/aero.h"
#include "sabot/design.h"
#include "sabot/geometry.h"
#include "sabot/kernel.h"

#include "kernel_testutil.h"

#define DEG (M_PI / 180.0)
#define MM 1e-3

/* ---- the rules (docs/model.md 10.9) ---- */
#define NEIGH 20        /* neighbouring steps whose median |delta| a step is measured against */
#define STANDOUT 20.0   /* a step stands out above this multiple of that median ... */
#define FLOOR 1e-6      /* ... and above this fraction of the sweep's scale */
#define HALVINGS 40     /* halvings of a bisected step */
#define JUMP_FINAL 1e-3 /* a final change above this fraction of the scale is a jump */
#define DECAY 10.0      /* so is one (above FLOOR) that falls by less than this in 10 halvings */
#define THIN 5          /* the sweeps' thinning under the sanitizers */

enum { NLOADS = 3 };
static const char *const LOAD_NAME[NLOADS] = {"Fx", "Fz", "My"};
static const char *const LOAD_UNIT[NLOADS] = {"N", "N", "N m"};

typedef enum { SW_PITCH = 0, SW_OFFSET, SW_MACH } sweep_kind;

/* A design under test and the loads' context (c points into d and p: a bench is not copied). */
typedef struct bench {
    const char *name;
    sb_design d;
    sb_petal p;
    sb_aero_ctx c;
    double ctx_mach; /* the Mach number c was initialised at */
} bench;

/* One sweep: its kind, and the fixed parameters (the swept one is ignored). */
typedef struct series {
    sweep_kind kind;
    double theta, offset, mach; /* rad, m, - */
    char label[96];
} series;

/* The loads at one point, with the mode flags and the regime that produced them. */
typedef struct point {
    double L[NLOADS];
    sb_aero_mode m;
    sb_regime regime;
    int rc;
} point;

/* What the sweeps of one test found. */
typedef struct tally {
    int jumps;    /* genuine jumps (asserted) */
    int allowed;  /* jumps across a mode-flag change of the sealed gap (reported only) */
    int failed;   /* points where sb_aero_loads did not return SB_OK */
    int bisected; /* steps bisected, all sweeps */
} tally;

static void bench_init(bench *b, const char *name, sb_gap_venting venting)
{
    char err[1024];
    b->name = name;
    load(name, &b->d);
    b->d.model.venting = venting;
    if (sb_petal_build(&b->d, &b->p, err, sizeof err) != SB_OK) {
        print_error("%s: %s\n", name, err);
        fail();
    }
    if (sb_aero_ctx_init(&b->c, &b->d, &b->p, err, sizeof err) != SB_OK) {
        print_error("%s: %s\n", name, err);
        fail();
    }
    b->ctx_mach = b->d.flight.mach;
}

/* The loads at the sweep's parameter x (rad, m or Mach number), the flags classified afresh. */
static void eval(bench *b, const series *s, double x, point *out)
{
    double theta = s->theta, offset = s->offset, mach = s->mach;
    if (s->kind == SW_PITCH) theta = x;
    if (s->kind == SW_OFFSET) offset = x;
    if (s->kind == SW_MACH) mach = x;
    if (mach != b->ctx_mach) {
        char err[512];
        b->d.flight.mach = mach;
        if (sb_aero_ctx_init(&b->c, &b->d, &b->p, err, sizeof err) != SB_OK) {
            print_error("%s at Mach %g: %s\n", b->name, mach, err);
            fail();
        }
        b->ctx_mach = mach;
    }
    sb_pose pose = {0.0, b->p.mp.r_cg + offset, theta, 0.0, 0.0, 0.0};
    memset(&out->m, 0, sizeof out->m);
    sb_aero_classify(&b->c, &pose, NULL, &out->m);
    sb_loads l;
    memset(&l, 0, sizeof l);
    out->rc = sb_aero_loads(&b->c, &pose, &out->m, &l);
    out->L[0] = l.Fx;
    out->L[1] = l.Fz;
    out->L[2] = l.My;
    out->regime = l.regime;
}

/* x in the sweep's display unit (deg, mm, -). */
static double shown(const series *s, double x)
{
    return s->kind == SW_PITCH ? x / DEG : s->kind == SW_OFFSET ? x / MM : x;
}

static const char *shown_unit(const series *s)
{
    return s->kind == SW_PITCH ? "deg" : s->kind == SW_OFFSET ? "mm" : "(Mach)";
}

static const char *shown_name(const series *s)
{
    return s->kind == SW_PITCH ? "theta" : s->kind == SW_OFFSET ? "offset" : "M";
}

/* Median of n (<= NEIGH) values (insertion sort of a copy). */
static double median(const double *v, int n)
{
    double a[NEIGH];
    for (int i = 0; i < n; i++) {
        double t = v[i];
        int j = i;
        for (; j > 0 && a[j - 1] > t; j--)
            a[j] = a[j - 1];
        a[j] = t;
    }
    return n % 2 ? a[n / 2] : 0.5 * (a[n / 2 - 1] + a[n / 2]);
}

/* The result of bisecting one step for one load. */
typedef struct bisection {
    double a, b;  /* the final interval */
    point pa, pb; /* the loads at its ends */
    double d_end; /* the change over it */
    double d_10;  /* the change ten halvings earlier */
    int halvings;
    int jump;
} bisection;

static void bisect(bench *b, const series *s, int k, double scale, double a, double bb,
                   const point *pa0, const point *pb0, bisection *r)
{
    point pa = *pa0, pb = *pb0;
    double hist[HALVINGS + 1];
    hist[0] = fabs(pb.L[k] - pa.L[k]);
    int it = 0;
    while (it < HALVINGS) {
        double m = a + 0.5 * (bb - a);
        if (!(m > a && m < bb)) break; /* adjacent doubles */
        point pm;
        eval(b, s, m, &pm);
        if (fabs(pm.L[k] - pa.L[k]) >= fabs(pb.L[k] - pm.L[k])) {
            bb = m;
            pb = pm;
        } else {
            a = m;
            pa = pm;
        }
        hist[++it] = fabs(pb.L[k] - pa.L[k]);
    }
    r->a = a;
    r->b = bb;
    r->pa = pa;
    r->pb = pb;
    r->halvings = it;
    r->d_end = hist[it];
    r->d_10 = hist[it >= 10 ? it - 10 : 0];
    r->jump = !(r->d_end <= JUMP_FINAL * scale) ||
              (r->d_end > FLOOR * scale && !(r->d_10 >= DECAY * r->d_end));
}

/* Sweeps s over the n points x[], bisects every step that stands out and reports the jumps;
 * flags_excuse: a jump whose final interval has different mode flags at its two ends is
 * reported but not counted (the sealed gap's hysteresis). */
static void run_series(bench *b, const series *s, const double *x, int n, int flags_excuse,
                       tally *t)
{
    point *P = malloc((size_t)n * sizeof *P);
    double *dl = malloc((size_t)n * sizeof *dl);
    assert_non_null(P);
    assert_non_null(dl);
    int failed = 0;
    for (int i = 0; i < n; i++) {
        eval(b, s, x[i], &P[i]);
        if (P[i].rc != SB_OK) {
            if (failed < 5)
                print_message("NONFINITE %s, %s at %s = %.9g %s: sb_aero_loads returned %d\n",
                              b->name, s->label, shown_name(s), shown(s, x[i]), shown_unit(s),
                              P[i].rc);
            failed++;
        }
    }
    t->failed += failed;
    int bisected = 0, jumps = 0, allowed = 0;
    double worst = 0.0, worst_x = 0.0, worst_cont = 0.0, worst_cont_x = 0.0;
    int worst_k = -1, worst_cont_k = -1;
    for (int k = 0; k < NLOADS; k++) {
        double scale = 0.0;
        for (int i = 0; i < n; i++)
            if (isfinite(P[i].L[k])) scale = fmax(scale, fabs(P[i].L[k]));
        if (!(scale > 0.0)) continue;
        for (int i = 0; i + 1 < n; i++)
            dl[i] = fabs(P[i + 1].L[k] - P[i].L[k]);
        int nd = n - 1;
        for (int i = 0; i < nd; i++) {
            if (!(dl[i] > FLOOR * scale)) continue;
            /* the NEIGH neighbouring steps (the window shifted at the ends of the sweep) */
            int lo = i - NEIGH / 2, hi = i + NEIGH / 2;
            if (lo < 0) {
                hi -= lo;
                lo = 0;
            }
            if (hi > nd - 1) {
                lo -= hi - (nd - 1);
                hi = nd - 1;
            }
            if (lo < 0) lo = 0;
            double v[NEIGH];
            int nv = 0;
            for (int j = lo; j <= hi && nv < NEIGH; j++)
                if (j != i) v[nv++] = dl[j];
            double med = nv ? median(v, nv) : 0.0;
            if (!(dl[i] > STANDOUT * med)) continue;
            bisected++;
            bisection r;
            bisect(b, s, k, scale, x[i], x[i + 1], &P[i], &P[i + 1], &r);
            double rel = r.d_end / scale;
            double at = shown(s, 0.5 * (r.a + r.b));
            if (!r.jump) {
                if (dl[i] / scale > worst_cont) {
                    worst_cont = dl[i] / scale;
                    worst_cont_x = shown(s, x[i]);
                    worst_cont_k = k;
                }
                continue;
            }
            int same_flags = memcmp(&r.pa.m, &r.pb.m, sizeof r.pa.m) == 0;
            int excused = flags_excuse && !same_flags;
            print_message("%s %s, %s at %s = %.12g %s: %s %.6g -> %.6g %s (%.3g of the scale "
                          "%.4g %s; %d halvings, change %.3g ten halvings earlier) regime %s -> "
                          "%s%s\n",
                          excused ? "HYSTERESIS (flags change)" : "JUMP", b->name, s->label,
                          shown_name(s), at, shown_unit(s), LOAD_NAME[k], r.pa.L[k], r.pb.L[k],
                          LOAD_UNIT[k], rel, scale, LOAD_UNIT[k], r.halvings, r.d_10,
                          sb_regime_name(r.pa.regime), sb_regime_name(r.pb.regime),
                          same_flags ? "" : ", mode flags differ");
            if (excused) {
                allowed++;
                continue;
            }
            jumps++;
            if (rel > worst) {
                worst = rel;
                worst_x = at;
                worst_k = k;
            }
        }
    }
    char big[160] = "none", cont[160] = "none";
    if (worst_k >= 0)
        snprintf(big, sizeof big, "%s %.3g of scale at %s = %.9g %s", LOAD_NAME[worst_k], worst,
                 shown_name(s), worst_x, shown_unit(s));
    if (worst_cont_k >= 0)
        snprintf(cont, sizeof cont, "%s %.3g of scale per step near %s = %.6g %s",
                 LOAD_NAME[worst_cont_k], worst_cont, shown_name(s), worst_cont_x, shown_unit(s));
    print_message("continuity: %s, %s: %d points, %d steps bisected, %d jumps%s, largest jump: "
                  "%s; steepest continuous step: %s%s\n",
                  b->name, s->label, n, bisected, jumps, "", big, cont,
                  allowed ? " (plus flag-change jumps, reported above)" : "");
    if (failed)
        print_message("continuity: %s, %s: %d points not finite\n", b->name, s->label, failed);
    t->jumps += jumps;
    t->allowed += allowed;
    t->bisected += bisected;
    free(P);
    free(dl);
}

/* ---- the three sweeps ---- */

static void sweep_pitch(bench *b, int flags_excuse, tally *t)
{
    const double offsets_mm[] = {0.0, 5.0, 20.0, 200.0};
    int thin = sanitized() ? THIN : 1;
    double step = 0.01 * thin;
    int n = (int)lround(420.0 / step) + 1;
    double *x = malloc((size_t)n * sizeof *x);
    assert_non_null(x);
    for (int i = 0; i < n; i++)
        x[i] = (-30.0 + step * i) * DEG;
    for (size_t o = 0; o < sizeof offsets_mm / sizeof *offsets_mm; o++) {
        series s = {SW_PITCH, 0.0, offsets_mm[o] * MM, b->d.flight.mach, ""};
        snprintf(s.label, sizeof s.label, "pitch -30..390 deg in %.2g deg at offset %g mm", step,
                 offsets_mm[o]);
        run_series(b, &s, x, n, flags_excuse, t);
    }
    free(x);
}

/* Offsets 0..5 mm in 1 um, then geometric to 200 mm (the step grows from 1.23 to 49 um). */
static int offset_grid(double **xo)
{
    int thin = sanitized() ? THIN : 1;
    int n1 = 5000 / thin, n2 = 15000 / thin;
    int n = n1 + n2 + 1;
    double *x = malloc((size_t)n * sizeof *x);
    assert_non_null(x);
    for (int i = 0; i <= n1; i++)
        x[i] = 5.0 * MM * i / n1;
    double ratio = pow(200.0 / 5.0, 1.0 / n2);
    for (int i = 1; i <= n2; i++)
        x[n1 + i] = 5.0 * MM * pow(ratio, i);
    x[n - 1] = 200.0 * MM;
    *xo = x;
    return n;
}

static void sweep_offset(bench *b, int flags_excuse, tally *t)
{
    const double pitches_deg[] = {0.0, 2.0, 10.0, 45.0, 80.0, 95.0, 170.0};
    double *x;
    int n = offset_grid(&x);
    for (size_t k = 0; k < sizeof pitches_deg / sizeof *pitches_deg; k++) {
        series s = {SW_OFFSET, pitches_deg[k] * DEG, 0.0, b->d.flight.mach, ""};
        snprintf(s.label, sizeof s.label, "offset 0..200 mm at pitch %g deg", pitches_deg[k]);
        run_series(b, &s, x, n, flags_excuse, t);
    }
    free(x);
}

static void sweep_mach(bench *b, int flags_excuse, tally *t)
{
    const double pitches_deg[] = {2.0, 10.0, 30.0, 60.0};
    const double offsets_mm[] = {0.5, 2.0, 20.0};
    int thin = sanitized() ? THIN : 1;
    double step = 0.001 * thin;
    int n = (int)lround(8.5 / step) + 1;
    double *x = malloc((size_t)n * sizeof *x);
    assert_non_null(x);
    for (int i = 0; i < n; i++)
        x[i] = 1.5 + step * i;
    double mach0 = b->d.flight.mach;
    for (size_t k = 0; k < sizeof pitches_deg / sizeof *pitches_deg; k++)
        for (size_t o = 0; o < sizeof offsets_mm / sizeof *offsets_mm; o++) {
            series s = {SW_MACH, pitches_deg[k] * DEG, offsets_mm[o] * MM, mach0, ""};
            snprintf(s.label, sizeof s.label, "Mach 1.5..10 in %.2g at pitch %g deg, offset %g mm",
                     step, pitches_deg[k], offsets_mm[o]);
            run_series(b, &s, x, n, flags_excuse, t);
        }
    /* back to the design's Mach number */
    series back = {SW_MACH, 0.0, 0.0, mach0, ""};
    point p;
    eval(b, &back, mach0, &p);
    free(x);
}

static void check_design(const char *name)
{
    static bench b; /* large (the petal, the context): not on the stack */
    bench_init(&b, name, SB_VENT_LATERAL);
    tally t = {0, 0, 0, 0};
    sweep_pitch(&b, 0, &t);
    sweep_offset(&b, 0, &t);
    sweep_mach(&b, 0, &t);
    print_message("continuity: %s: %d steps bisected, %d jumps, %d points not finite\n", name,
                  t.bisected, t.jumps, t.failed);
    if (t.jumps || t.failed) {
        print_error("%s: %d jumps and %d non-finite points in the loads (listed above)\n", name,
                    t.jumps, t.failed);
        fail();
    }
}

static void test_conventional_loads_have_no_jump(void **st)
{
    (void)st;
    check_design("conventional");
}

static void test_lift_loads_have_no_jump(void **st)
{
    (void)st;
    check_design("lift");
}

static void test_lift_hole_loads_have_no_jump(void **st)
{
    (void)st;
    check_design("lift-hole");
}

static void test_hvp016_loads_have_no_jump(void **st)
{
    (void)st;
    check_design("hvp016");
}

/* The sealed gap: continuous wherever the mode flags hold along the bisected interval; the
 * jumps across a flag change (started / unstarted inlet: the intended hysteresis) are listed. */
static void test_conventional_sealed_gap_no_jump_where_flags_hold(void **st)
{
    (void)st;
    static bench b;
    bench_init(&b, "conventional", SB_VENT_NONE);
    b.name = "conventional (gap_venting none)";
    tally t = {0, 0, 0, 0};
    sweep_pitch(&b, 1, &t);
    sweep_offset(&b, 1, &t);
    sweep_mach(&b, 1, &t);
    print_message("continuity: %s: %d steps bisected, %d jumps with the flags held, %d across a "
                  "flag change (allowed), %d points not finite\n",
                  b.name, t.bisected, t.jumps, t.allowed, t.failed);
    if (t.jumps || t.failed) {
        print_error("%s: %d jumps with the mode flags held and %d non-finite points (listed "
                    "above)\n",
                    b.name, t.jumps, t.failed);
        fail();
    }
}

/* The leeward law's options (docs/model.md s5): the empirical base pressure, reached over a band
 * of sin(delta), with and without the Prandtl-Meyer expansion, is continuous too. Pitch and
 * CG-offset sweeps of the conventional petal and of the petal with holes. */
static void test_base_pressure_and_expansion_have_no_jump(void **st)
{
    (void)st;
    const char *const names[2] = {"conventional", "lift-hole"};
    for (int k = 0; k < 2; k++)
        for (int expansion = 0; expansion < 2; expansion++) {
            static bench b;
            bench_init(&b, names[k], SB_VENT_LATERAL);
            /* the seated drag without the options, to check below that they act */
            sb_pose seated = {0.0, b.p.mp.r_cg, 0.0, 0.0, 0.0, 0.0};
            sb_aero_mode m0;
            sb_aero_classify(&b.c, &seated, NULL, &m0);
            sb_loads L0, L1;
            assert_int_equal(sb_aero_loads(&b.c, &seated, &m0, &L0), SB_OK);
            char err[1024];
            b.d.model.base_pressure = SB_BASE_EMPIRICAL;
            b.d.model.expansion = expansion;
            if (sb_aero_ctx_init(&b.c, &b.d, &b.p, err, sizeof err) != SB_OK) {
                print_error("%s: %s\n", names[k], err);
                fail();
            }
            /* the base's gauge pressure -0.7 p_inf: more drag (F_x more negative) */
            assert_int_equal(sb_aero_loads(&b.c, &seated, &m0, &L1), SB_OK);
            assert_true(L1.Fx < L0.Fx - 1.0);
            tally t = {0, 0, 0, 0};
            sweep_pitch(&b, 0, &t);
            if (!sanitized()) sweep_offset(&b, 0, &t);
            print_message("continuity: %s, base pressure empirical, expansion %s: %d steps "
                          "bisected, %d jumps, %d points not finite\n",
                          names[k], expansion ? "on" : "off", t.bisected, t.jumps, t.failed);
            if (t.jumps || t.failed) {
                print_error("%s: %d jumps and %d non-finite points (listed above)\n", names[k],
                            t.jumps, t.failed);
                fail();
            }
        }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_conventional_loads_have_no_jump),
        cmocka_unit_test(test_lift_loads_have_no_jump),
        cmocka_unit_test(test_lift_hole_loads_have_no_jump),
        cmocka_unit_test(test_hvp016_loads_have_no_jump),
        cmocka_unit_test(test_conventional_sealed_gap_no_jump_where_flags_hold),
        cmocka_unit_test(test_base_pressure_and_expansion_have_no_jump),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
