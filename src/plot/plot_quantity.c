/* plot_quantity.c: how a figure shows a metric (plot.h sb_plot_quantity_of): the label, unit
 * and factor of units.h's one table (src/kernel/quantity.c, which the tables read too), the
 * axis label made of them, and an axis range for the values. Depends on plot.h, units.h. */
#include "sabot/plot.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void sb_plot_quantity_of(const char *metric, const char *si_unit, sb_plot_quantity *q)
{
    sb_quantity_of(metric, si_unit, q);
}
void sb_plot_quantity_axis(const sb_plot_quantity *q, char *buf, size_t n)
{
    if (n == 0) return;
    snprintf(buf, n, "%s (%s)", q->label, q->unit[0] ? q->unit : "-");
}

void sb_plot_quantity_text(const sb_plot_quantity *q, double si, int sig, char *buf, size_t n)
{
    if (n == 0) return;
    char num[64];
    sb_plot_format(num, sizeof num, si * q->factor, sig);
    snprintf(buf, n, "%s%s%s", num, q->unit[0] ? " " : "", q->unit);
}

/* Degenerate: no span worth drawing against the values' size. */
#define DEFAULT_MIN_SPAN 1.0
#define DEGENERATE_REL 1e-9
#define SINGLE_REL 0.1    /* a single value gets +- 10 % of itself ... */
#define NONNEG_BELOW 0.05 /* ... a non-negative one at most this share of the span below 0 */

void sb_plot_quantity_pad(const sb_plot_quantity *q, double *lo, double *hi, double frac)
{
    if (!isfinite(*lo) || !isfinite(*hi) || *hi < *lo) {
        *lo = 0.0;
        *hi = q->min_span > 0.0 ? q->min_span : DEFAULT_MIN_SPAN;
        return;
    }
    double span = *hi - *lo;
    double size = fmax(fmax(fabs(*lo), fabs(*hi)), q->min_span);
    if (span > DEGENERATE_REL * size) {
        *lo -= frac * span;
        *hi += frac * span;
        return;
    }
    double mid = 0.5 * (*lo + *hi);
    double half = fmax(SINGLE_REL * fabs(mid), 0.5 * q->min_span);
    if (!(half > 0.0)) half = 0.5 * DEFAULT_MIN_SPAN;
    *lo = mid - half;
    *hi = mid + half;
    if (q->nonnegative && mid >= 0.0 && *lo < -NONNEG_BELOW * 2.0 * half) {
        *lo = -NONNEG_BELOW * 2.0 * half;
        *hi = *lo + 2.0 * half;
    }
}
