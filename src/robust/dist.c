/* dist.c: the distributions of uncertain inputs (robust.h sb_dist): normal, uniform and
 * truncated normal, by their inverse CDF, so that a point of the unit hypercube maps to one
 * value (Sobol and Latin-hypercube samples keep their stratification). The standard normal
 * quantile and tails are GSL's (gsl_cdf_ugaussian_*, double precision). Depends on robust.h,
 * GSL (gsl_cdf). */
#include "sabot/robust.h"

#include <gsl/gsl_cdf.h>
#include <math.h>

const char *sb_dist_name(sb_dist_kind k)
{
    switch (k) {
    case SB_DIST_NORMAL:
        return "normal";
    case SB_DIST_UNIFORM:
        return "uniform";
    case SB_DIST_TRUNCNORMAL:
        return "truncated-normal";
    default:
        return "?";
    }
}

/* Quantile u of the standard normal truncated to [a, b]. Both bounds in the upper tail: by
 * the upper-tail probabilities Q, which keep their digits where P rounds to 1. */
static double truncated_std_quantile(double a, double b, double u)
{
    double x;
    if (a >= 0.0) {
        double Qa = gsl_cdf_ugaussian_Q(a), Qb = gsl_cdf_ugaussian_Q(b);
        x = gsl_cdf_ugaussian_Qinv(Qa - u * (Qa - Qb));
    } else {
        double Pa = gsl_cdf_ugaussian_P(a), Pb = gsl_cdf_ugaussian_P(b);
        x = gsl_cdf_ugaussian_Pinv(Pa + u * (Pb - Pa));
    }
    return fmin(b, fmax(a, x));
}

double sb_dist_quantile(const sb_dist *d, double x0, double u)
{
    double mean = d->centred ? x0 : d->mean;
    switch (d->kind) {
    case SB_DIST_UNIFORM: {
        double lo = d->half_width > 0.0 ? x0 - d->half_width : d->lo;
        double hi = d->half_width > 0.0 ? x0 + d->half_width : d->hi;
        return lo + u * (hi - lo);
    }
    case SB_DIST_TRUNCNORMAL: {
        double a = (d->lo - mean) / d->sd, b = (d->hi - mean) / d->sd;
        return mean + d->sd * truncated_std_quantile(a, b, u);
    }
    case SB_DIST_NORMAL:
    default:
        return mean + d->sd * gsl_cdf_ugaussian_Pinv(u);
    }
}
