/* pow_exact.h: x^e for the exponents of the gas dynamics, which are functions of gamma alone
 * ((g+1)/(2(g-1)), g/(g-1), 1/(g-1)): for gamma = 1.4 they are 3, 3.5 and 2.5, up to the
 * rounding of gamma - 1. A half-integer exponent n/2 (|n| <= 16, within 1e-12 relative of 2e)
 * is taken by multiplications and one square root, about a tenth of the cost of pow; any other
 * exponent goes to pow. The two differ by |e - n/2| |ln x| relative plus a few roundings: at
 * gamma = 1.4 about 3e-15 (tests/test_kernel.c bounds it). Header-only, for the files of
 * src/physics/. Depends on math.h. */
#ifndef SB_PHYSICS_POW_EXACT_H
#define SB_PHYSICS_POW_EXACT_H

#include <math.h>

#define POW_EXACT_MAX_2E 16.0
#define POW_EXACT_TOL 1e-12

static inline double pow_exact(double x, double e)
{
    double n2 = 2.0 * e, r = floor(n2 + 0.5);
    if (!(x > 0.0) || fabs(r) > POW_EXACT_MAX_2E ||
        fabs(n2 - r) > POW_EXACT_TOL * fmax(1.0, fabs(n2)))
        return pow(x, e);
    int n = (int)r, neg = n < 0;
    if (neg) n = -n;
    double v = 1.0, b = x;
    for (int m = n / 2; m; m >>= 1) {
        if (m & 1) v *= b;
        b *= b;
    }
    if (n & 1) v *= sqrt(x);
    return neg ? 1.0 / v : v;
}

#endif
