/* gap_moments.c: the pressure moments of the gap flow over a piece s1 <= s <= s2 of the inner
 * face (docs/model.md sections 6-7), int (p - p_ref) ds and int (p - p_ref) s ds, from which
 * the loads of the face follow. Piecewise-constant cells in closed form. The continuous
 * distributions are isentropic area-Mach flows along a channel of height h(s) = h_in - s
 * tan(alpha): the subsonic one with a sonic exit (detached, unstarted: A/A* = h/h_e) and the
 * quasi-1-D compression (A/A* = (A/A*)(M1) h/h_in, up to the Mach reflection at s_mr, p_mr after
 * it). In Mach-number space the station s and the pressure are explicit, so they are integrated
 * there: P0 exactly by the impulse function (dI = p dA, I = p A (1 + g M^2)), P1 by Gauss-Legendre
 * in q = 1/M on panels of ratio at most 2 (smooth there, also at the sonic throat where s(M) has a
 * double point and at small M where A ~ 1/M). Only the Mach numbers at the ends of the piece need
 * an area-Mach inversion (none at a sonic exit or at the inlet of the quasi-1-D flow). Depends on
 * aero.h (sb_gap_flow), gasdyn.h. */
#include "sabot/aero.h"

#include <math.h>

#include "sabot/gasdyn.h"
#include "physics/pow_exact.h"

/* 6-point Gauss-Legendre nodes and weights on [-1, 1]. */
static const double GL6_X[6] = {-0.9324695142031521, -0.6612093864662645, -0.2386191860831969,
                                0.2386191860831969,  0.6612093864662645,  0.9324695142031521};
static const double GL6_W[6] = {0.1713244923791704, 0.3607615730481386, 0.4679139345726910,
                                0.4679139345726910, 0.3607615730481386, 0.1713244923791704};
/* Largest ratio of a panel's ends in q = 1/M. */
#define Q_PANEL_RATIO 2.0
#define Q_MAX_PANELS 64

/* An isentropic channel flow: total pressure P0, A/A* = h(s) / hstar, h(s) = h_in - s ta. */
typedef struct channel {
    double g, a, k, dsk; /* gamma, (g-1)/2, (g+1)/(2(g-1)), ((g+1)/2)^k */
    double P0, hstar, h_in, ta;
    int supersonic;
} channel;

static channel channel_of(double gamma, double P0, double hstar, double h_in, double ta,
                          int supersonic)
{
    channel c;
    c.g = gamma;
    c.a = 0.5 * (gamma - 1.0);
    c.k = (gamma + 1.0) / (2.0 * (gamma - 1.0));
    c.dsk = pow_exact(0.5 * (gamma + 1.0), c.k);
    c.P0 = P0;
    c.hstar = hstar;
    c.h_in = h_in;
    c.ta = ta;
    c.supersonic = supersonic;
    return c;
}

/* Station of Mach number M: s = (h_in - hstar A/A*(M)) / tan(alpha). */
static double station(const channel *c, double M)
{
    double D = 1.0 + c->a * M * M;
    return (c->h_in - c->hstar * pow_exact(D, c->k) / (M * c->dsk)) / c->ta;
}

/* Impulse function I = p A (1 + g M^2) per unit A*: P0 (1 + g M^2) / (M ((g+1)/2)^k sqrt(D)). */
static double impulse(const channel *c, double M)
{
    double D = 1.0 + c->a * M * M;
    return c->P0 * (1.0 + c->g * M * M) / (M * c->dsk * sqrt(D));
}

/* Mach number at station s (on the channel's branch); 1 at or past the throat. */
static double mach_at(const channel *c, double s)
{
    double ratio = (c->h_in - s * c->ta) / c->hstar, M;
    if (!(ratio > 1.0) || sb_gas_area_mach_inverse(ratio, c->g, c->supersonic, &M) != SB_OK)
        return 1.0;
    return M;
}

/* The integrand of P1 in q = 1/M: p s ds/dM dM/dq = -P0 (hstar/ta) s(M) (1 - M^2) D^(-3/2) /
 * ((g+1)/2)^k, D = 1 + (g-1)/2 M^2 (the factors 1/M^2 of ds/dM and M^2 of dM/dq cancel). */
static double p1_integrand(const channel *c, double q)
{
    double M = 1.0 / q, D = 1.0 + c->a * M * M;
    return -c->P0 * c->hstar / c->ta * station(c, M) * (1.0 - M * M) / (D * sqrt(D) * c->dsk);
}

/* int_{q1}^{q2} of the P1 integrand (oriented), on geometric panels of ratio <= 2. */
static double p1_quadrature(const channel *c, double q1, double q2)
{
    double lo = fmin(q1, q2), hi = fmax(q1, q2);
    if (!(hi > lo)) return 0.0;
    int n = (int)ceil(log(hi / lo) / log(Q_PANEL_RATIO));
    if (n < 1) n = 1;
    if (n > Q_MAX_PANELS) n = Q_MAX_PANELS;
    double r = pow(hi / lo, 1.0 / n), a = lo, sum = 0.0;
    for (int i = 0; i < n; i++) {
        double b = i == n - 1 ? hi : a * r, mid = 0.5 * (a + b), half = 0.5 * (b - a);
        for (int j = 0; j < 6; j++)
            sum += GL6_W[j] * half * p1_integrand(c, mid + half * GL6_X[j]);
        a = b;
    }
    return q2 >= q1 ? sum : -sum;
}

/* Moments of the channel flow over [s1, s2], with the Mach numbers M1, M2 there. */
static void channel_moments(const channel *c, double M1, double M2, double *P0, double *P1)
{
    *P0 = -c->hstar / c->ta * (impulse(c, M2) - impulse(c, M1));
    *P1 = p1_quadrature(c, 1.0 / M1, 1.0 / M2);
}

/* Uniform pressure p over [s1, s2]. */
static void uniform_moments(double p, double s1, double s2, double *P0, double *P1)
{
    *P0 += p * (s2 - s1);
    *P1 += 0.5 * p * (s2 - s1) * (s2 + s1);
}

/* The continuous distributions (g->continuous) over [s1, s2] within [0, x_end]. */
static void continuous_moments(const sb_gap_flow *g, double gamma, double s1, double s2, double *P0,
                               double *P1)
{
    double ta = tan(g->alpha), c0 = 0.0, c1 = 0.0;
    if (g->regime == SB_REGIME_QUASI1D) {
        sb_isentropic i1;
        sb_gas_isentropic(g->M1, gamma, &i1);
        double e = fmin(s2, g->s_mr);
        if (e > s1) {
            channel c = channel_of(gamma, g->p1 / i1.p_p0, g->h_in / i1.A_Astar, g->h_in, ta, 1);
            double Ma = s1 <= 0.0 ? g->M1 : mach_at(&c, s1), Mb = mach_at(&c, e);
            channel_moments(&c, Ma, Mb, &c0, &c1);
        }
        uniform_moments(g->p_mr, fmax(s1, g->s_mr), fmax(s2, g->s_mr), &c0, &c1);
    } else if (g->h_e > 0.0) {
        /* subsonic with a sonic exit at the heel (s = Lw) */
        channel c = channel_of(gamma, g->p0, g->h_e, g->h_in, ta, 0);
        double Mb = s2 >= g->Lw ? 1.0 : mach_at(&c, s2);
        channel_moments(&c, mach_at(&c, s1), Mb, &c0, &c1);
    } else {
        uniform_moments(sb_gap_pressure_at(g, gamma, 0.5 * (s1 + s2)), s1, s2, &c0, &c1);
    }
    *P0 += c0;
    *P1 += c1;
}

void sb_gap_pressure_moments(const sb_gap_flow *g, double gamma, double p_ref, double s1, double s2,
                             double *G0, double *G1)
{
    *G0 = *G1 = 0.0;
    /* beyond the closure point the face is buried: p1 there (as sb_gap_pressure_at) */
    double e = fmin(s2, g->x_end);
    if (s2 > e) uniform_moments(g->p1 - p_ref, fmax(s1, e), s2, G0, G1);
    if (!(e > s1)) return;
    if (g->continuous) {
        double P0 = 0.0, P1 = 0.0;
        continuous_moments(g, gamma, s1, e, &P0, &P1);
        *G0 += P0 - p_ref * (e - s1);
        *G1 += P1 - 0.5 * p_ref * (e - s1) * (e + s1);
        return;
    }
    if (g->ncells <= 0) uniform_moments(g->p1 - p_ref, s1, e, G0, G1); /* no cells: p1 */
    for (int k = 0; k < g->ncells; k++) {
        double a = fmax(s1, g->xb[k]), b = fmin(e, g->xb[k + 1]);
        if (b > a) uniform_moments(g->pc[k] - p_ref, a, b, G0, G1);
    }
}
