/* front.c: the measures of a Pareto front (front.h): the non-dominated filter, the exact
 * hypervolume in 2-D and 3-D, the spread and the knee. Pure functions on the caller's arrays,
 * scratch on the stack (SBI_FRONT_MAX points at most).
 * Depends on front.h, libm. */
#include "campaign/front.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define KNEE_TOL 1e-9 /* a knee's normalised sum below the ends' by more than this */

size_t sbi_front_filter(const double *p, size_t n, size_t d, int *keep)
{
    size_t nk = 0;
    for (size_t i = 0; i < n; i++) {
        keep[i] = 1;
        for (size_t j = 0; j < n && keep[i]; j++) {
            if (j == i) continue;
            int le = 1, lt = 0;
            for (size_t k = 0; k < d; k++) {
                le &= p[j * d + k] <= p[i * d + k];
                lt |= p[j * d + k] < p[i * d + k];
            }
            if (le && (lt || j < i)) keep[i] = 0; /* dominated, or the same point given earlier */
        }
        nk += (size_t)keep[i];
    }
    return nk;
}

void sbi_front_bounds(const double *p, size_t n, size_t d, double *lo, double *hi)
{
    for (size_t k = 0; k < d; k++) {
        lo[k] = INFINITY;
        hi[k] = -INFINITY;
        for (size_t i = 0; i < n; i++) {
            lo[k] = fmin(lo[k], p[i * d + k]);
            hi[k] = fmax(hi[k], p[i * d + k]);
        }
    }
}

typedef struct xy {
    double x, y;
} xy;

static int by_x(const void *a, const void *b)
{
    const xy *p = a, *q = b;
    if (p->x != q->x) return p->x < q->x ? -1 : 1;
    return (p->y > q->y) - (p->y < q->y);
}

/* The area below (rx, ry) the m points dominate (each strictly below it); pts is sorted here. */
static double area2(xy *pts, size_t m, double rx, double ry)
{
    qsort(pts, m, sizeof *pts, by_x);
    double a = 0, ymin = ry;
    for (size_t i = 0; i < m; i++) {
        ymin = fmin(ymin, pts[i].y);
        double xn = i + 1 < m ? pts[i + 1].x : rx;
        a += (xn - pts[i].x) * (ry - ymin);
    }
    return a;
}

typedef struct xyz {
    double v[3];
} xyz;

static int by_z(const void *a, const void *b)
{
    const xyz *p = a, *q = b;
    return (p->v[2] > q->v[2]) - (p->v[2] < q->v[2]);
}

double sbi_front_hypervolume(const double *p, size_t n, size_t d, const double *ref)
{
    if (n > SBI_FRONT_MAX || (d != 2 && d != 3)) return NAN;
    xyz in[SBI_FRONT_MAX];
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        int below = 1;
        for (size_t k = 0; k < d; k++)
            below &= p[i * d + k] < ref[k];
        if (!below) continue;
        memset(&in[m], 0, sizeof in[m]);
        memcpy(in[m].v, &p[i * d], d * sizeof(double));
        m++;
    }
    xy s[SBI_FRONT_MAX];
    if (d == 2) {
        for (size_t i = 0; i < m; i++)
            s[i] = (xy){in[i].v[0], in[i].v[1]};
        return area2(s, m, ref[0], ref[1]);
    }
    /* 3-D: slices between successive z values, each the area of the points at or below it */
    qsort(in, m, sizeof *in, by_z);
    double vol = 0;
    for (size_t i = 0; i < m; i++) {
        double zn = i + 1 < m ? in[i + 1].v[2] : ref[2];
        if (!(zn > in[i].v[2])) continue;
        for (size_t j = 0; j <= i; j++)
            s[j] = (xy){in[j].v[0], in[j].v[1]};
        vol += area2(s, i + 1, ref[0], ref[1]) * (zn - in[i].v[2]);
    }
    return vol;
}

/* The points normalised to [0, 1] over each objective's range (0 where it has none). */
static void normalise(const double *p, size_t n, size_t d, double *u)
{
    double lo[SBI_FRONT_DIM], hi[SBI_FRONT_DIM];
    sbi_front_bounds(p, n, d, lo, hi);
    for (size_t i = 0; i < n; i++)
        for (size_t k = 0; k < d; k++)
            u[i * d + k] = hi[k] > lo[k] ? (p[i * d + k] - lo[k]) / (hi[k] - lo[k]) : 0;
}

static double dist(const double *a, const double *b, size_t d)
{
    double s = 0;
    for (size_t k = 0; k < d; k++)
        s += (a[k] - b[k]) * (a[k] - b[k]);
    return sqrt(s);
}

double sbi_front_spread(const double *p, size_t n, size_t d)
{
    if (n < 2 || n > SBI_FRONT_MAX || (d != 2 && d != 3)) return NAN;
    double u[SBI_FRONT_MAX * SBI_FRONT_DIM], g[SBI_FRONT_MAX];
    normalise(p, n, d, u);
    size_t ng = 0;
    if (d == 2) {
        xy s[SBI_FRONT_MAX];
        for (size_t i = 0; i < n; i++)
            s[i] = (xy){u[2 * i], u[2 * i + 1]};
        qsort(s, n, sizeof *s, by_x);
        for (size_t i = 0; i + 1 < n; i++)
            g[ng++] = hypot(s[i + 1].x - s[i].x, s[i + 1].y - s[i].y);
    } else {
        for (size_t i = 0; i < n; i++) {
            double best = INFINITY;
            for (size_t j = 0; j < n; j++)
                if (j != i) best = fmin(best, dist(&u[i * d], &u[j * d], d));
            g[ng++] = best;
        }
    }
    double mean = 0, dev = 0;
    for (size_t i = 0; i < ng; i++)
        mean += g[i] / (double)ng;
    if (!(mean > 0)) return NAN;
    for (size_t i = 0; i < ng; i++)
        dev += fabs(g[i] - mean);
    return dev / ((double)ng * mean);
}

long sbi_front_knee(const double *p, size_t n, size_t d)
{
    if (n < 3 || n > SBI_FRONT_MAX || (d != 2 && d != 3)) return -1;
    double u[SBI_FRONT_MAX * SBI_FRONT_DIM], sum[SBI_FRONT_MAX];
    normalise(p, n, d, u);
    int end[SBI_FRONT_MAX] = {0};
    for (size_t k = 0; k < d; k++) {
        size_t e = 0;
        for (size_t i = 1; i < n; i++)
            if (u[i * d + k] < u[e * d + k]) e = i;
        end[e] = 1;
    }
    double end_sum = INFINITY;
    for (size_t i = 0; i < n; i++) {
        sum[i] = 0;
        for (size_t k = 0; k < d; k++)
            sum[i] += u[i * d + k];
        if (end[i]) end_sum = fmin(end_sum, sum[i]);
    }
    long knee = -1;
    for (size_t i = 0; i < n; i++)
        if (!end[i] && sum[i] < end_sum - KNEE_TOL && (knee < 0 || sum[i] < sum[knee]))
            knee = (long)i;
    return knee;
}
