/* front.h: measures of a Pareto front of 2 or 3 minimised objectives (docs/optimizer.md,
 * "Reading a front"), pure functions over n points given row by row (p[i * d + k]: objective k
 * of point i, d = 2 or 3), at most SBI_FRONT_MAX points (more: the measures are NAN / -1).
 * Nothing is allocated, nothing global: safe from any thread. Unit-tested against hand-computed
 * values in tests/test_front.c. Used by pareto.c (the front of a study) and study_pareto.c.
 * Depends on nothing but libm. */
#ifndef SB_FRONT_H
#define SB_FRONT_H

#include <stddef.h>

#define SBI_FRONT_MAX 256 /* points a measure takes */
#define SBI_FRONT_DIM 3   /* objectives at most */

/* The non-dominated points: keep[i] = 1 unless another point is no worse in every objective
 * and better in one, or is the same point given earlier (the first of equal points stays).
 * Returns how many are kept. NAN values are the caller's to avoid. */
size_t sbi_front_filter(const double *p, size_t n, size_t d, int *keep);

/* The hypervolume (d = 2: area, d = 3: volume, in the objectives' product units) of the region
 * the points dominate below the reference point ref (d values): exact, by a sweep in 2-D and by
 * slices of 2-D sweeps in 3-D (O(n^2 log n)). Points not strictly better than ref in every
 * objective add nothing; dominated points are allowed (they add nothing either). 0 for n = 0. */
double sbi_front_hypervolume(const double *p, size_t n, size_t d, const double *ref);

/* Each objective's least and greatest value over the points (lo, hi: d values each). */
void sbi_front_bounds(const double *p, size_t n, size_t d, double *lo, double *hi);

/* The spread Delta of the points in objectives normalised to [0, 1] over their own range (an
 * objective with no range counts 0): 0 for evenly spaced points, larger for uneven ones.
 * d = 2 (Deb's Delta, Deb et al. 2002, with the front's own ends as its extremes, d_f = d_l =
 * 0): sum |d_i - mean d| / ((n - 1) mean d) over the n - 1 gaps d_i between neighbours sorted
 * by the first objective. d = 3 (the generalised form, Zhou et al. 2006, extremes in the set):
 * sum |d_i - mean d| / (n mean d) over each point's distance d_i to its nearest neighbour.
 * NAN for n < 2 or when every distance is 0. */
double sbi_front_spread(const double *p, size_t n, size_t d);

/* The knee: in objectives normalised to [0, 1] over their range, the point of least sum of
 * its normalised objectives, when that sum is below the least of the ends' (each objective's
 * minimiser; by 1e-9) - in 2-D the point farthest from the line through the two ends on the
 * ideal point's side; in 3-D the point farthest on that side from the plane
 * x + y + z = const through the best-balanced end. -1 when there is none (n < 3, a straight or
 * concave front). */
long sbi_front_knee(const double *p, size_t n, size_t d);

#endif
