/* nvec_fast.c: the vector operations CVODE calls on the kernel's serial vectors, as compiled
 * with the project's flags. The packaged SUNDIALS library (Debian 12's libsundials 6.4) is built
 * without optimisation: its serial operations on a vector of six doubles cost several hundred
 * instructions each, about 30 % of a trajectory's instructions (callgrind, docs/performance.md).
 * These replace the function pointers of a serial vector (NVECTOR_SERIAL, its content and ID
 * unchanged, so the dense linear solver and CVodeGetDky still accept it); its clones, CVODE's
 * internal vectors, inherit them. Each one computes what the serial operation of SUNDIALS
 * computes, with its special cases where they round differently (a c (x + y) for a linear sum
 * with equal coefficients, the order of every sum), so that a run is the same either way.
 * Depends on SUNDIALS 6 (nvector_serial.h). */
#include "kernel/nvec_fast.h"

#include <math.h>
#include <nvector/nvector_serial.h>

/* zd[i] = EXPR for i < n, EXPR in the index i. The kernel's vectors have six components: for
 * exactly six the loop has a fixed count, which the compiler unrolls and vectorises, and every
 * value is computed before any is stored, so an output that is also an input stays right (the
 * same values, bit for bit, as the plain loop). */
#define NV_KERNEL_LEN 6
#define ELEMENTWISE(n, zd, EXPR)                                                                   \
    do {                                                                                           \
        if ((n) == NV_KERNEL_LEN) {                                                                \
            sunrealtype t_[NV_KERNEL_LEN];                                                         \
            for (int i = 0; i < NV_KERNEL_LEN; i++)                                                \
                t_[i] = (EXPR);                                                                    \
            for (int i = 0; i < NV_KERNEL_LEN; i++)                                                \
                (zd)[i] = t_[i];                                                                   \
        } else {                                                                                   \
            for (sunindextype i = 0; i < (n); i++)                                                 \
                (zd)[i] = (EXPR);                                                                  \
        }                                                                                          \
    } while (0)

static void lin_sum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z)
{
    sunindextype n = NV_LENGTH_S(x);
    const sunrealtype *xd = NV_DATA_S(x), *yd = NV_DATA_S(y);
    sunrealtype *zd = NV_DATA_S(z);
    if (a == b && !(a == 1.0)) { /* SUNDIALS' VScaleSum */
        ELEMENTWISE(n, zd, a * (xd[i] + yd[i]));
    } else if (a == -b && !(a == 1.0 || a == -1.0)) { /* VScaleDiff */
        ELEMENTWISE(n, zd, a * (xd[i] - yd[i]));
    } else { /* every other case rounds as a x + b y (the factors 1 and -1 are exact) */
        ELEMENTWISE(n, zd, a * xd[i] + b * yd[i]);
    }
}

static void set_const(sunrealtype c, N_Vector z)
{
    sunindextype n = NV_LENGTH_S(z);
    sunrealtype *zd = NV_DATA_S(z);
    for (sunindextype i = 0; i < n; i++)
        zd[i] = c;
}

static void prod(N_Vector x, N_Vector y, N_Vector z)
{
    sunindextype n = NV_LENGTH_S(x);
    const sunrealtype *xd = NV_DATA_S(x), *yd = NV_DATA_S(y);
    sunrealtype *zd = NV_DATA_S(z);
    ELEMENTWISE(n, zd, xd[i] * yd[i]);
}

static void divide(N_Vector x, N_Vector y, N_Vector z)
{
    sunindextype n = NV_LENGTH_S(x);
    const sunrealtype *xd = NV_DATA_S(x), *yd = NV_DATA_S(y);
    sunrealtype *zd = NV_DATA_S(z);
    ELEMENTWISE(n, zd, xd[i] / yd[i]);
}

static void scale(sunrealtype c, N_Vector x, N_Vector z)
{
    sunindextype n = NV_LENGTH_S(x);
    const sunrealtype *xd = NV_DATA_S(x);
    sunrealtype *zd = NV_DATA_S(z);
    ELEMENTWISE(n, zd, c * xd[i]);
}

static void vabs(N_Vector x, N_Vector z)
{
    sunindextype n = NV_LENGTH_S(x);
    const sunrealtype *xd = NV_DATA_S(x);
    sunrealtype *zd = NV_DATA_S(z);
    ELEMENTWISE(n, zd, fabs(xd[i]));
}

static void inv(N_Vector x, N_Vector z)
{
    sunindextype n = NV_LENGTH_S(x);
    const sunrealtype *xd = NV_DATA_S(x);
    sunrealtype *zd = NV_DATA_S(z);
    ELEMENTWISE(n, zd, 1.0 / xd[i]);
}

static void add_const(N_Vector x, sunrealtype b, N_Vector z)
{
    sunindextype n = NV_LENGTH_S(x);
    const sunrealtype *xd = NV_DATA_S(x);
    sunrealtype *zd = NV_DATA_S(z);
    ELEMENTWISE(n, zd, xd[i] + b);
}

static sunrealtype max_norm(N_Vector x)
{
    sunindextype n = NV_LENGTH_S(x);
    const sunrealtype *xd = NV_DATA_S(x);
    sunrealtype m = 0.0;
    for (sunindextype i = 0; i < n; i++)
        if (fabs(xd[i]) > m) m = fabs(xd[i]);
    return m;
}

static sunrealtype wsqr_sum(N_Vector x, N_Vector w)
{
    sunindextype n = NV_LENGTH_S(x);
    const sunrealtype *xd = NV_DATA_S(x), *wd = NV_DATA_S(w);
    sunrealtype sum = 0.0;
    for (sunindextype i = 0; i < n; i++) {
        sunrealtype p = xd[i] * wd[i];
        sum += p * p;
    }
    return sum;
}

static sunrealtype wrms_norm(N_Vector x, N_Vector w)
{
    return sqrt(wsqr_sum(x, w) / (sunrealtype)NV_LENGTH_S(x));
}

/* z = sum c[i] X[i], accumulated vector by vector (X[0] may be z). */
static int lin_comb(int nvec, sunrealtype *c, N_Vector *X, N_Vector z)
{
    if (nvec < 1) return -1;
    if (nvec == 1) {
        scale(c[0], X[0], z);
        return 0;
    }
    if (nvec == 2) {
        lin_sum(c[0], X[0], c[1], X[1], z);
        return 0;
    }
    sunindextype n = NV_LENGTH_S(z);
    sunrealtype *zd = NV_DATA_S(z);
    if (X[0] != z || !(c[0] == 1.0)) {
        const sunrealtype *xd = NV_DATA_S(X[0]);
        ELEMENTWISE(n, zd, c[0] * xd[i]);
    }
    for (int k = 1; k < nvec; k++) {
        const sunrealtype *xd = NV_DATA_S(X[k]);
        sunrealtype ci = c[k];
        ELEMENTWISE(n, zd, zd[i] + ci * xd[i]);
    }
    return 0;
}

/* Z[i] = a[i] x + Y[i]. */
static int scale_add_multi(int nvec, sunrealtype *a, N_Vector x, N_Vector *Y, N_Vector *Z)
{
    if (nvec < 1) return -1;
    if (nvec == 1) {
        lin_sum(a[0], x, 1.0, Y[0], Z[0]);
        return 0;
    }
    sunindextype n = NV_LENGTH_S(x);
    const sunrealtype *xd = NV_DATA_S(x);
    for (int k = 0; k < nvec; k++) {
        const sunrealtype *yd = NV_DATA_S(Y[k]);
        sunrealtype *zd = NV_DATA_S(Z[k]);
        sunrealtype ai = a[k];
        ELEMENTWISE(n, zd, ai * xd[i] + yd[i]);
    }
    return 0;
}

/* Z[i] = c[i] X[i]. */
static int scale_array(int nvec, sunrealtype *c, N_Vector *X, N_Vector *Z)
{
    if (nvec < 1) return -1;
    for (int i = 0; i < nvec; i++)
        scale(c[i], X[i], Z[i]);
    return 0;
}

void sbi_nvec_fast_ops(N_Vector v)
{
    if (!v || N_VGetVectorID(v) != SUNDIALS_NVEC_SERIAL) return;
    v->ops->nvlinearsum = lin_sum;
    v->ops->nvconst = set_const;
    v->ops->nvprod = prod;
    v->ops->nvdiv = divide;
    v->ops->nvscale = scale;
    v->ops->nvabs = vabs;
    v->ops->nvinv = inv;
    v->ops->nvaddconst = add_const;
    v->ops->nvmaxnorm = max_norm;
    v->ops->nvwrmsnorm = wrms_norm;
    v->ops->nvwsqrsumlocal = wsqr_sum;
    v->ops->nvmaxnormlocal = max_norm;
    v->ops->nvlinearcombination = lin_comb;
    v->ops->nvscaleaddmulti = scale_add_multi;
    v->ops->nvscalevectorarray = scale_array;
}
