/* sampling.c: the points of a parameter study: a full grid (the last key varying fastest, both
 * bounds included) or a Latin hypercube (in each dimension a random permutation of the n
 * strata and a uniform point inside each stratum, from the study's seed); the unit-cube Latin
 * hypercube is also the global sample's (strategy.c).
 * Depends on campaign_impl.h (study), core/util.h (the generator), objective.h (the seed). */
#include "campaign/campaign_impl.h"

#include <assert.h>
#include <stdlib.h>

void sbi_lhs_unit(uint64_t *state, size_t n, size_t dim, size_t *perm, double *u)
{
    for (size_t j = 0; j < dim; j++) {
        for (size_t i = 0; i < n; i++)
            perm[i] = i;
        for (size_t i = n; i-- > 1;) {
            size_t k = (size_t)(sb_rng_next(state) % (uint64_t)(i + 1));
            size_t t = perm[i];
            perm[i] = perm[k];
            perm[k] = t;
        }
        for (size_t i = 0; i < n; i++)
            u[i * dim + j] = ((double)perm[i] + sb_rng_uniform(state)) / (double)n;
    }
}

static int latin_hypercube(study *s, size_t n)
{
    uint64_t state =
        (uint64_t)(s->seed >= 0 ? (unsigned long)s->seed : sb_objective_method(s->obj)->seed) *
            0x2545F4914F6CDD1Dull +
        17;
    size_t *perm = malloc(n * sizeof *perm);
    if (!perm) return SB_ERR_NOMEM;
    sbi_lhs_unit(&state, n, s->npv, perm, s->pts);
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < s->npv; j++) {
            double u = s->pts[i * s->npv + j];
            s->pts[i * s->npv + j] = s->plo[j] + u * (s->phi[j] - s->plo[j]);
        }
    free(perm);
    return SB_OK;
}

static void grid(study *s, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        size_t rem = i;
        for (size_t j = s->npv; j-- > 0;) {
            assert(s->pgrid[j] >= 1);
            size_t q = rem % (size_t)s->pgrid[j];
            rem /= (size_t)s->pgrid[j];
            double u = (double)q / (double)(s->pgrid[j] - 1);
            s->pts[i * s->npv + j] =
                q + 1 == (size_t)s->pgrid[j] ? s->phi[j] : s->plo[j] + u * (s->phi[j] - s->plo[j]);
        }
    }
}

int sbi_sampling_points(study *s)
{
    assert(s->npv >= 1 && (!s->lhs || s->npoints >= 1));
    size_t n = 1;
    if (s->lhs) {
        n = (size_t)s->npoints;
    } else {
        for (size_t j = 0; j < s->npv; j++)
            n *= (size_t)s->pgrid[j];
    }
    s->pts = calloc(n * s->npv > 0 ? n * s->npv : 1, sizeof(double)); /* npv >= 1 */
    s->prec = calloc(n, sizeof(sb_eval));
    if (!s->pts || !s->prec) return SB_ERR_NOMEM;
    s->npts = n;
    if (s->lhs) return latin_hypercube(s, n);
    grid(s, n);
    return SB_OK;
}
