/* stats.c: summary statistics of a sample (robust.h sb_stats_compute): mean, standard
 * deviation (n - 1), percentiles by linear interpolation between order statistics (Hyndman &
 * Fan 1996 type 7, as GSL's gsl_stats_quantile_from_sorted_data), over the finite values.
 * Depends on robust.h, GSL (gsl_sort, gsl_statistics). */
#include "sabot/robust.h"

#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void sb_stats_compute(const double *x, size_t n, size_t stride, sb_stats *st)
{
    memset(st, 0, sizeof *st);
    st->mean = st->sd = st->p5 = st->p50 = st->p95 = st->min = st->max = NAN;
    double *v = malloc((n ? n : 1) * sizeof *v);
    if (!v) {
        st->nmissing = n;
        return;
    }
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        double xi = x[i * stride];
        if (isfinite(xi))
            v[m++] = xi;
        else
            st->nmissing++;
    }
    st->n = m;
    if (m > 0) {
        gsl_sort(v, 1, m);
        st->mean = gsl_stats_mean(v, 1, m);
        st->sd = m > 1 ? gsl_stats_sd_m(v, 1, m, st->mean) : 0.0;
        st->p5 = gsl_stats_quantile_from_sorted_data(v, 1, m, 0.05);
        st->p50 = gsl_stats_quantile_from_sorted_data(v, 1, m, 0.50);
        st->p95 = gsl_stats_quantile_from_sorted_data(v, 1, m, 0.95);
        st->min = v[0];
        st->max = v[m - 1];
    }
    free(v);
}
