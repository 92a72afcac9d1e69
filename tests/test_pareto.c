/* test_pareto.c: Pareto fronts of named metrics (the pareto section, campaign.h) on analytic
 * metric runners with known fronts in place of the kernel (the same evaluation code as the
 * kernel's), in the scaled variables u, w in [0, 1] of the lift design's scoop position and
 * petal mass:
 * - a convex quadratic pair f1 = u^2 + w^2, f2 = (u - 1)^2 + w^2, whose front is
 *   sqrt f1 + sqrt f2 = 1 (w = 0, 0 <= u <= 1): every front point lies on it to 1e-4, the
 *   front is non-dominated, and its hypervolume against the file's reference (1.1, 1.1) is
 *   within 1 % of the exact r1 r2 - 1/6 (the area under the curve in the unit square is 1/6);
 *   its tables are byte-identical on 1 and 2 threads;
 * - aligned objectives (both least at one point): "no trade-off", one point, never a front;
 * - three metrics, f_i = |x - a_i|^2 for the corners a_i of a right triangle, whose Pareto set
 *   is the triangle: every point of the 3-D front lies in it to 1e-4, no point of the
 *   non-dominated set of a dense 101 x 101 sample of the square dominates one, and the front
 *   covers that set (its IGD, measured, below IGD_MAX). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "campaign/front.h"
#include "sabot/campaign.h"
#include "sabot/objective.h"

#include "campaign_testutil.h"

static char dir[256];

#define XI_LO 8.0
#define XI_HI 30.0
#define M_LO 0.005
#define M_HI 0.015
#define F1 "contact_impulse_Ns"
#define F2 "peak_contact_force_N"
#define F3 "penetration_integral_m_s"
/* the 3-D front's coverage of the dense sample's front (IGD, in the metrics' units, which span
 * 0 .. 2), measured: 0.206 with 6 x 6 bounds (28 points; many bounds give the same design); 28
 * points of a uniform grid of the Pareto set give 0.105 */
#define IGD_MAX 0.25

static int setup(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/sabot-test-pareto-XXXXXX");
    assert_non_null(mkdtemp(dir));
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
    return 0;
}

static void write_in(const char *name, const char *text)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    write_file(path, text);
}

/* An objective over the lift design (scoop position, petal mass) with a front section, and a
 * campaign of one pareto study over it. */
static void front_files(const char *pareto, const char *method)
{
    const char *src = getenv("SABOT_SOURCE_DIR");
    char text[4096];
    snprintf(text, sizeof text,
             "base_design: %s/designs/lift.yaml\n"
             "variables:\n"
             "  geometry.scoop.position_mm: {lower: %g, upper: %g, initial: 12}\n"
             "  mass.petal_mass_kg: {lower: %g, upper: %g, initial: 0.007}\n"
             "objective:\n  " F1 ": {weight: 1, scale: 1}\n"
             "penalties: {infeasible: 1000, kernel_failure: 1000}\n"
             "method: %s\n"
             "pareto: %s\n",
             src ? src : ".", XI_LO, XI_HI, M_LO, M_HI, method, pareto);
    write_in("front.yaml", text);
    write_in("camp.yaml", "name: fronts\nstudies:\n"
                          "  - {name: front, kind: pareto, objective: front.yaml}\n");
}

static double u_of(const sb_design *d)
{
    double xi = 0;
    assert_int_equal(sb_design_get_number(d, "geometry.scoop.position_mm", &xi), SB_OK);
    return (xi - XI_LO) / (XI_HI - XI_LO);
}

static double w_of(const sb_design *d)
{
    double m = 0;
    assert_int_equal(sb_design_get_number(d, "mass.petal_mass_kg", &m), SB_OK);
    return (m - M_LO) / (M_HI - M_LO);
}

static void set_metrics(const char *const *names, size_t n, double *values, int *reached,
                        const double *f)
{
    for (size_t i = 0; i < n; i++) {
        values[i] = 0;
        reached[i] = 1;
        if (!strcmp(names[i], F1)) values[i] = f[0];
        if (!strcmp(names[i], F2)) values[i] = f[1];
        if (!strcmp(names[i], F3)) values[i] = f[2];
    }
}

/* f1 = u^2 + w^2, f2 = (u - 1)^2 + w^2 */
static int convex_runner(const sb_design *d, const sb_run_opts *opts, const char *const *names,
                         size_t n, double *values, int *reached, char *err, size_t errlen, void *ud)
{
    (void)opts, (void)err, (void)errlen, (void)ud;
    double u = u_of(d), w = w_of(d);
    double f[3] = {u * u + w * w, (u - 1) * (u - 1) + w * w, 0};
    set_metrics(names, n, values, reached, f);
    return SB_OK;
}

/* both least at (0.3, 0.6) */
static int aligned_runner(const sb_design *d, const sb_run_opts *opts, const char *const *names,
                          size_t n, double *values, int *reached, char *err, size_t errlen,
                          void *ud)
{
    (void)opts, (void)err, (void)errlen, (void)ud;
    double du = u_of(d) - 0.3, dw = w_of(d) - 0.6;
    double f[3] = {du * du + dw * dw, 2 * du * du + 0.5 * dw * dw + 1, 0};
    set_metrics(names, n, values, reached, f);
    return SB_OK;
}

/* f_i = |x - a_i|^2, a = (0, 0), (1, 0), (0, 1) */
static void tri(double u, double w, double *f)
{
    f[0] = u * u + w * w;
    f[1] = (u - 1) * (u - 1) + w * w;
    f[2] = u * u + (w - 1) * (w - 1);
}

static int tri_runner(const sb_design *d, const sb_run_opts *opts, const char *const *names,
                      size_t n, double *values, int *reached, char *err, size_t errlen, void *ud)
{
    (void)opts, (void)err, (void)errlen, (void)ud;
    double f[3];
    tri(u_of(d), w_of(d), f);
    set_metrics(names, n, values, reached, f);
    return SB_OK;
}

static int run(const char *out, int jobs, sb_metric_runner fn, sb_campaign **keep)
{
    char path[512], od[512], err[4096] = "";
    snprintf(path, sizeof path, "%s/camp.yaml", dir);
    snprintf(od, sizeof od, "%s/%s", dir, out);
    int st = run_campaign_file(path, od, jobs, 0, fn, keep, err, sizeof err);
    if (st) fprintf(stderr, "%s\n", err);
    return st;
}

static json_t *summary(const char *out)
{
    char path[600];
    snprintf(path, sizeof path, "%s/%s/front/summary.json", dir, out);
    json_error_t je;
    json_t *j = json_load_file(path, 0, &je);
    assert_non_null(j);
    return j;
}

/* The front's metric values (n points x d) from summary.json's front array. */
static size_t front_points(json_t *j, size_t d, double *p, double *uw)
{
    const char *names[] = {F1, F2, F3};
    json_t *front = json_object_get(j, "front");
    size_t n = json_array_size(front);
    assert_true(n <= SBI_FRONT_MAX);
    for (size_t i = 0; i < n; i++) {
        json_t *pt = json_array_get(front, i);
        json_t *m = json_object_get(pt, "metrics"), *v = json_object_get(pt, "variables");
        for (size_t k = 0; k < d; k++)
            p[i * d + k] = json_real_value(json_object_get(m, names[k]));
        if (uw) {
            uw[2 * i] =
                (json_real_value(json_object_get(v, "geometry.scoop.position_mm")) - XI_LO) /
                (XI_HI - XI_LO);
            uw[2 * i + 1] =
                (json_real_value(json_object_get(v, "mass.petal_mass_kg")) - M_LO) / (M_HI - M_LO);
        }
    }
    return n;
}

static void convex_front_lies_on_the_analytic_front(void **state)
{
    (void)state;
    front_files("{metrics: [" F1 ", " F2 "], scales: [1, 1], points: 100, reference: [1.1, 1.1]}",
                "{strategy: starts, algorithm: LN_COBYLA, maxeval: 400, xtol_rel: 1.0e-12, "
                "initial_step: 0.1}");
    sb_campaign *c = NULL;
    assert_int_equal(run("one", 1, convex_runner, &c), SB_OK);
    const sb_study_result *r = sb_campaign_study_result(c, 0);
    assert_non_null(r);
    assert_true(r->front_tradeoff);
    assert_non_null(r->front_verdict);
    assert_true(!strncmp(r->front_verdict, "trade-off: ", 11));
    json_t *j = summary("one");
    static double p[SBI_FRONT_MAX * 2];
    size_t n = front_points(j, 2, p, NULL);
    assert_true(n >= 90); /* 2 ends and 100 bounds: nearly all distinct */
    int keep[SBI_FRONT_MAX];
    assert_int_equal(sbi_front_filter(p, n, 2, keep), n);
    double worst = 0;
    for (size_t i = 0; i < n; i++) {
        double f1 = p[2 * i], f2 = p[2 * i + 1];
        double on = (1 - sqrt(f2)) * (1 - sqrt(f2)); /* f1 on the front at this f2 */
        worst = fmax(worst, fabs(f1 - on));
    }
    printf("convex front: %zu points, largest distance from the analytic front %.3g\n", n, worst);
    assert_true(worst < 1e-4);
    json_t *pa = json_object_get(j, "pareto");
    assert_string_equal(json_string_value(json_object_get(pa, "reference_source")), "file");
    double hv = json_real_value(json_object_get(pa, "hypervolume"));
    double exact = 1.1 * 1.1 - 1.0 / 6.0;
    printf("convex front: hypervolume %.6f, exact %.6f (%.2f %%)\n", hv, exact,
           100 * (exact - hv) / exact);
    assert_true(fabs(hv - exact) <= 0.01 * exact);
    assert_true(json_is_true(json_object_get(pa, "tradeoff")));
    assert_int_equal(json_integer_value(json_object_get(pa, "points")), (json_int_t)n);
    assert_true(json_is_integer(json_object_get(pa, "knee"))); /* a convex front has one */
    json_decref(j);
    sb_campaign_free(c);
    /* the same tables on 2 threads */
    assert_int_equal(run("two", 2, convex_runner, NULL), SB_OK);
    const char *tables[] = {"pareto.csv", "history.csv", "baselines.csv", "front-01.yaml"};
    for (size_t i = 0; i < 4; i++) {
        char a[600], b[600];
        snprintf(a, sizeof a, "%s/one/front/%s", dir, tables[i]);
        snprintf(b, sizeof b, "%s/two/front/%s", dir, tables[i]);
        char *ta = slurp(a), *tb = slurp(b);
        assert_non_null(ta);
        assert_non_null(tb);
        assert_string_equal(ta, tb);
        free(ta);
        free(tb);
    }
}

static void aligned_objectives_are_no_tradeoff(void **state)
{
    (void)state;
    front_files("{metrics: [" F1 ", " F2 "], scales: [1, 1], points: 4}",
                "{strategy: starts, algorithm: LN_COBYLA, maxeval: 300, xtol_rel: 1.0e-10, "
                "initial_step: 0.1}");
    sb_campaign *c = NULL;
    assert_int_equal(run("aligned", 1, aligned_runner, &c), SB_OK);
    const sb_study_result *r = sb_campaign_study_result(c, 0);
    assert_non_null(r);
    assert_int_equal(r->front_points, 1);
    assert_false(r->front_tradeoff);
    const char *want = "no trade-off: " F1 " and " F2 " are minimised together at point 1";
    assert_true(!strncmp(r->front_verdict, want, strlen(want)));
    json_t *j = summary("aligned");
    json_t *pa = json_object_get(j, "pareto");
    assert_true(json_is_false(json_object_get(pa, "tradeoff")));
    assert_true(!strncmp(json_string_value(json_object_get(pa, "verdict")), want, strlen(want)));
    assert_int_equal(json_array_size(json_object_get(j, "front")), 1);
    assert_true(json_is_null(json_object_get(pa, "knee")));
    json_decref(j);
    char path[600];
    snprintf(path, sizeof path, "%s/aligned/front/pareto.csv", dir);
    char *t = slurp(path);
    assert_non_null(t);
    size_t lines = 0;
    for (const char *q = t; *q; q++)
        lines += *q == '\n';
    assert_int_equal(lines, 2); /* the header and one design */
    free(t);
    snprintf(path, sizeof path, "%s/aligned/campaign.md", dir);
    t = slurp(path);
    assert_non_null(strstr(t, want));
    free(t);
    sb_campaign_free(c);
}

static void three_metric_front_lies_in_the_pareto_set(void **state)
{
    (void)state;
    front_files("{metrics: [" F1 ", " F2 ", " F3 "], scales: [1, 1, 1], points: 6, "
                "reference: [1.1, 1.1, 1.1]}",
                "{strategy: starts, algorithm: LN_COBYLA, maxeval: 400, xtol_rel: 1.0e-12, "
                "initial_step: 0.1}");
    assert_int_equal(run("tri", 2, tri_runner, NULL), SB_OK);
    json_t *j = summary("tri");
    static double p[SBI_FRONT_MAX * 3], uw[SBI_FRONT_MAX * 2];
    size_t n = front_points(j, 3, p, uw);
    assert_true(n >= 20);
    double out = 0;
    for (size_t i = 0; i < n; i++) { /* the triangle u, w >= 0, u + w <= 1 */
        double u = uw[2 * i], w = uw[2 * i + 1];
        out = fmax(out, fmax(fmax(-u, -w), u + w - 1));
    }
    printf("3-D front: %zu points, farthest from the Pareto set %.3g\n", n, out);
    assert_true(out < 1e-4);
    /* against the non-dominated set of a dense 101 x 101 sample of the square: no sample point
     * dominates a front point (by more than 1e-6 in every metric), and the front covers the
     * set (IGD: the mean distance from its points to the nearest front point) */
    enum { G = 101 };
    static double sample[G * G * 3];
    static int keep[G * G];
    size_t ns = 0;
    for (int a = 0; a < G; a++)
        for (int b = 0; b < G; b++)
            tri(a / (G - 1.0), b / (G - 1.0), &sample[3 * ns++]);
    size_t nd = sbi_front_filter(sample, ns, 3, keep);
    double igd = 0;
    int dominated = 0;
    for (size_t i = 0; i < ns; i++) {
        if (!keep[i]) continue;
        const double *q = &sample[3 * i];
        double near = INFINITY;
        for (size_t k = 0; k < n; k++) {
            const double *f = &p[3 * k];
            near = fmin(near, sqrt((q[0] - f[0]) * (q[0] - f[0]) + (q[1] - f[1]) * (q[1] - f[1]) +
                                   (q[2] - f[2]) * (q[2] - f[2])));
            dominated |= q[0] < f[0] - 1e-6 && q[1] < f[1] - 1e-6 && q[2] < f[2] - 1e-6;
        }
        igd += near / (double)nd;
    }
    double hv = json_real_value(json_object_get(json_object_get(j, "pareto"), "hypervolume"));
    printf("3-D front: %zu points against %zu non-dominated sample points: IGD %.4f, "
           "hypervolume %.4f\n",
           n, nd, igd, hv);
    assert_false(dominated);
    assert_true(igd < IGD_MAX);
    json_decref(j);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(convex_front_lies_on_the_analytic_front, setup, teardown),
        cmocka_unit_test_setup_teardown(aligned_objectives_are_no_tradeoff, setup, teardown),
        cmocka_unit_test_setup_teardown(three_metric_front_lies_in_the_pareto_set, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
