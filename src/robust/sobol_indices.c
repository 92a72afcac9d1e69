/* sobol_indices.c: variance-based sensitivity indices by Saltelli's scheme (robust.h):
 * the A, B and AB_i matrices (Saltelli et al., "Variance based sensitivity analysis of model
 * output. Design and estimator for the total sensitivity index", Comput. Phys. Commun. 181,
 * 2010), the first-order estimator of that paper (its Table 2 (b)),
 *     S_i  = (1/N) sum_j f(B)_j (f(AB_i)_j - f(A)_j) / V,
 * and Jansen's total-effect estimator (Jansen 1999; Table 2 (f) of Saltelli 2010),
 *     ST_i = (1/2N) sum_j (f(A)_j - f(AB_i)_j)^2 / V,
 * V the variance of f over the A and B rows. f(B) in S_i is taken about the mean f0 of the A
 * and B rows (the sum of f(AB_i) - f(A) tends to 0, so the estimate is the same in the limit;
 * without it an output with a large mean and a small spread, a contact time for instance,
 * carries the mean's square as noise); bootstrap percentile intervals by resampling the
 * rows (Efron). Depends on robust.h, core/util.h (the generator), GSL (gsl_sort). */
#include "sabot/robust.h"

#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/util.h"

void sb_saltelli_points(const double *u2, size_t n, size_t dims, double *x)
{
    size_t nb = dims + 2;
    for (size_t j = 0; j < n; j++) {
        const double *a = u2 + j * 2 * dims, *b = a + dims;
        double *row = x + j * nb * dims;
        memcpy(row, a, dims * sizeof *row);
        memcpy(row + dims, b, dims * sizeof *row);
        for (size_t i = 0; i < dims; i++) {
            double *ab = row + (2 + i) * dims;
            memcpy(ab, a, dims * sizeof *ab);
            ab[i] = b[i];
        }
    }
}

/* The indices from the rows rows[0..m-1] of y (with repetition, for the bootstrap). */
static void estimate(const double *y, size_t dims, const size_t *rows, size_t m, double *S1,
                     double *ST, double *V)
{
    size_t nb = dims + 2;
    double mean = 0.0;
    for (size_t r = 0; r < m; r++) {
        const double *yr = y + rows[r] * nb;
        mean += yr[0] + yr[1];
    }
    mean /= (double)(2 * m);
    double var = 0.0;
    for (size_t r = 0; r < m; r++) {
        const double *yr = y + rows[r] * nb;
        var += (yr[0] - mean) * (yr[0] - mean) + (yr[1] - mean) * (yr[1] - mean);
    }
    var /= (double)(2 * m - 1);
    *V = var;
    for (size_t i = 0; i < dims; i++) {
        double s = 0.0, t = 0.0;
        for (size_t r = 0; r < m; r++) {
            const double *yr = y + rows[r] * nb;
            double fa = yr[0], fb = yr[1], fab = yr[2 + i];
            s += (fb - mean) * (fab - fa);
            t += (fa - fab) * (fa - fab);
        }
        S1[i] = var > 0.0 ? s / (double)m / var : NAN;
        ST[i] = var > 0.0 ? t / (2.0 * (double)m) / var : NAN;
    }
}

/* Percentile interval of nboot values (sorted in place) at the confidence level. */
static void interval(double *v, size_t nboot, double confidence, double *lo, double *hi)
{
    size_t m = 0;
    for (size_t b = 0; b < nboot; b++)
        if (isfinite(v[b])) v[m++] = v[b];
    if (m == 0) {
        *lo = *hi = NAN;
        return;
    }
    gsl_sort(v, 1, m);
    *lo = gsl_stats_quantile_from_sorted_data(v, 1, m, 0.5 * (1.0 - confidence));
    *hi = gsl_stats_quantile_from_sorted_data(v, 1, m, 0.5 * (1.0 + confidence));
}

static int bootstrap(const double *y, size_t dims, const size_t *rows, size_t m, long nboot,
                     double confidence, uint64_t seed, sb_sobol_index *idx)
{
    size_t nbt = (size_t)nboot;
    size_t *pick = malloc(m * sizeof *pick);
    double *S1 = malloc(2 * dims * sizeof *S1);
    double *bs = malloc(2 * dims * nbt * sizeof *bs); /* [i][b] S1 then ST */
    if (!pick || !S1 || !bs) {
        free(pick);
        free(S1);
        free(bs);
        return SB_ERR_NOMEM;
    }
    double *ST = S1 + dims, V;
    uint64_t state = seed * 0xD1B54A32D192ED03ull + 0x8BB84B93962EACC9ull;
    for (size_t b = 0; b < nbt; b++) {
        for (size_t r = 0; r < m; r++)
            pick[r] = rows[sb_rng_next(&state) % (uint64_t)m];
        estimate(y, dims, pick, m, S1, ST, &V);
        for (size_t i = 0; i < dims; i++) {
            bs[i * nbt + b] = S1[i];
            bs[(dims + i) * nbt + b] = ST[i];
        }
    }
    for (size_t i = 0; i < dims; i++) {
        interval(bs + i * nbt, nbt, confidence, &idx[i].S1_lo, &idx[i].S1_hi);
        interval(bs + (dims + i) * nbt, nbt, confidence, &idx[i].ST_lo, &idx[i].ST_hi);
    }
    free(pick);
    free(S1);
    free(bs);
    return SB_OK;
}

int sb_sobol_indices(const double *y, size_t n, size_t dims, long nboot, double confidence,
                     uint64_t seed, sb_sobol_index *idx, size_t *nused, double *variance)
{
    size_t nb = dims + 2;
    size_t *rows = malloc((n ? n : 1) * sizeof *rows);
    double *S1 = malloc(2 * (dims ? dims : 1) * sizeof *S1);
    if (!rows || !S1) {
        free(rows);
        free(S1);
        return SB_ERR_NOMEM;
    }
    size_t m = 0;
    for (size_t j = 0; j < n; j++) {
        int ok = 1;
        for (size_t b = 0; b < nb && ok; b++)
            ok = isfinite(y[j * nb + b]);
        if (ok) rows[m++] = j;
    }
    *nused = m;
    for (size_t i = 0; i < dims; i++) {
        idx[i].S1 = idx[i].ST = NAN;
        idx[i].S1_lo = idx[i].S1_hi = idx[i].ST_lo = idx[i].ST_hi = NAN;
    }
    *variance = NAN;
    int st = SB_OK;
    if (m >= 2) {
        double *ST = S1 + dims;
        estimate(y, dims, rows, m, S1, ST, variance);
        for (size_t i = 0; i < dims; i++) {
            idx[i].S1 = S1[i];
            idx[i].ST = ST[i];
        }
        if (nboot > 0 && *variance > 0.0)
            st = bootstrap(y, dims, rows, m, nboot, confidence, seed, idx);
    }
    free(rows);
    free(S1);
    return st;
}
