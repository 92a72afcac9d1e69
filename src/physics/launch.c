/* launch.c: the launch-load check of a petal (launch.h; docs/model.md section 14): setback,
 * groove shear, and the axial force and stress along the petal at peak base pressure.
 * Depends on launch.h, geometry.h (the built section: outline, cavity, faces, mass properties;
 * sb_section_massprops, sb_cavity_depth), status.h, units.h and libm. No state outside the
 * caller's structs: re-entrant.
 *
 * Cross-section. The petal is its meridian section revolved over phi in [-zeta, zeta], so a cut
 * at xi has the area A(xi) = zeta Sum (r_2^2 - r_1^2) over the radial extents [r_1, r_2] of the
 * section there. For the clockwise outline (geometry.h) that is zeta Sum_e s_e r_e(xi)^2 over
 * the edges e that cross xi, s_e the sign of the edge's d xi (the outer edges run rearward, the
 * inner ones forward): the same signed-edge sum as the mass integrals' Green's theorem
 * (M_01 = contour integral of r^2/2 dxi), cut at one xi. The cavity takes zeta ((r_p + d)^2 -
 * r_p^2) off, the web under a ring adds web_fraction zeta (r_s^2 - r_p^2). Between two vertices
 * A_poly is a quadratic in xi, so its volume aft of a station is exact with 3-point
 * Gauss-Legendre per interval; the cavity's volume (a sine and its square) and the web's
 * (a constant) are in closed form.
 *
 * The web. sb_petal does not carry the web's fraction. geometry.c counts it in mp.volume (the
 * solid's volume, the web at its fraction) over the rectangle [0, xi_ls] x [r_p, r_s] under
 * the ring, whose underside is the vented face (xi_ls, r_s) -> (., r_s). So the fraction is
 * recovered as (mp.volume - V_outline less cavity) / V_rectangle, with V_outline less cavity
 * from sb_section_massprops at web fraction 0 (geometry.c's own integration). To be replaced by
 * the petal's own field once sb_petal carries it.
 *
 * The mass aft of a station is this section's volume there times mp.density, the density that
 * gives mp.mass with mp.volume (geometry.c: petal_mass and explicit mass scale the density
 * uniformly): m_behind(front) = mp.mass to rounding, whatever sets the mass.
 *
 * Choices where the model contract (its section 11) leaves room, and why:
 *  - R_b is the outline's largest radius: sb_petal carries no bore radius, and every section of
 *    geometry.h has its outer face at R_b.
 *  - At a step of A (the web's end, a radial face) a station takes the smaller side: the larger
 *    stress, the one a strength check must see.
 *  - The wall check's maximum is refined between stations (golden section), not only taken over
 *    them, so that the margin and its station move smoothly with the design (an optimiser
 *    differentiates them).
 *  - The groove shear margin takes |tau|: a petal whose inertia exceeds its rear-face load pulls
 *    on the dart (t < 0), which shears the grooves as much. Its station is the grooves' front
 *    end (the traction is uniform).
 *  - n is an integer, the n petals may not overlap; with fewer than fill the bore the package's
 *    residual is not zero, and says so. SF >= 1: a factor below 1 would accept yield. */
#include "sabot/launch.h"

#include <math.h>
#include <stdlib.h>

#include "sabot/status.h"
#include "sabot/units.h"

/* Two stations closer than this fraction of the petal's size are one; a groove end within it of
 * the inner face's end is on the face. The same as geometry.c's GEOM_REL_TOL. */
#define LAUNCH_REL_TOL 1e-12
/* Slack of the overlap test n x sector <= 360 deg (as robust/discard.c). */
#define OVERLAP_SLACK 1e-9
/* Golden-section refinement of the wall check's maximum: each step keeps 0.618 of the bracket,
 * 80 steps leave 2e-17 of it (below rounding). */
#define GOLDEN_STEPS 80
/* Candidate stations of the wall check: the profile, the vertices, and the cavity's ends and
 * middle, the grooves' ends and the end of the checked zone. */
#define EXTRA_BREAKS 6
#define MAX_CANDIDATES (SB_LAUNCH_NSTATIONS + SB_MAX_VERTS + EXTRA_BREAKS)

/* 3-point Gauss-Legendre on [0, 1] (geometry.c's edge rule). */
#define GL3_N 3
static const double gl3_t[GL3_N] = {0.11270166537925831148, 0.5, 0.88729833462074168852};
static const double gl3_w[GL3_N] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};

/* Sides of a cut at a step of the section (a vertex, the web's end). */
enum { SIDE_FRONT = -1, SIDE_AFT = 1 };

/* What the check needs of the section, derived once. */
typedef struct section {
    const sb_petal *p;
    double xi_front, xi_rear;                    /* the outline's axial extent (0, L) */
    double R_b;                                  /* the outline's largest radius */
    double web_xi1, web_xi2, web_r1, web_r2, wf; /* the web rectangle and its fraction */
    double rho;                                  /* p->mp.density */
    double brk[SB_MAX_VERTS];                    /* the vertices' xi, sorted, distinct */
    int nbrk;
    double tol; /* m */
} section;

/* The loads of one check, for N(xi) anywhere. */
typedef struct loads {
    const section *s;
    double xi_g0, xi_g1; /* the grooves' extent */
    double F_rear, a, t;
} loads;

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Sorts v[0..n) and drops values within tol of the previous one; returns the new count. */
static int sort_unique(double *v, int n, double tol)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    int m = 0;
    for (int i = 0; i < n; i++)
        if (m == 0 || v[i] - v[m - 1] > tol) v[m++] = v[i];
    return m;
}

/* Sum over the outline's edges that cross xi of s_e r_e(xi)^power (power 1: the radial extent of
 * the solid, 2: the area over zeta). side says which edges a cut at a vertex takes: those aft of
 * it (SIDE_AFT) or ahead of it (SIDE_FRONT). */
static double edge_sum(const sb_petal *p, double xi, int side, int power)
{
    double sum = 0.0;
    for (int i = 0; i < p->nverts; i++) {
        int j = (i + 1) % p->nverts;
        double x1 = p->vxi[i], x2 = p->vxi[j];
        if (x1 == x2) continue; /* radial edge: no extent along xi */
        double lo = fmin(x1, x2), hi = fmax(x1, x2);
        int in = side == SIDE_AFT ? lo <= xi && xi < hi : lo < xi && xi <= hi;
        if (!in) continue;
        double r = p->vr[i] + (xi - x1) * (p->vr[j] - p->vr[i]) / (x2 - x1);
        double s = x2 > x1 ? 1.0 : -1.0;
        sum += s * (power == 1 ? r : r * r);
    }
    return sum;
}

/* The cavity's area at xi: zeta ((r_p + d)^2 - r_p^2). */
static double cavity_area(const sb_petal *p, double xi)
{
    double d = sb_cavity_depth(p, xi);
    return p->zeta * d * (2.0 * p->r_p + d);
}

static double web_area(const section *s, double xi, int side)
{
    if (!(s->wf != 0.0)) return 0.0;
    int in = side == SIDE_AFT ? s->web_xi1 <= xi && xi < s->web_xi2
                              : s->web_xi1 < xi && xi <= s->web_xi2;
    return in ? s->wf * s->p->zeta * (s->web_r2 * s->web_r2 - s->web_r1 * s->web_r1) : 0.0;
}

/* A(xi) on one side of a cut. */
static double section_area(const section *s, double xi, int side)
{
    const sb_petal *p = s->p;
    return p->zeta * edge_sum(p, xi, side, 2) - cavity_area(p, xi) + web_area(s, xi, side);
}

/* A(xi) at a station: the smaller side where the section steps (the larger stress), the side
 * inside the petal at its ends. */
static double station_area(const section *s, double xi)
{
    double af = section_area(s, xi, SIDE_FRONT), aa = section_area(s, xi, SIDE_AFT);
    if (!(af > 0.0)) return aa;
    if (!(aa > 0.0)) return af;
    return fmin(af, aa);
}

/* The outline's volume aft of x: zeta Int_x^L Sum s_e r_e^2 dxi, exact per vertex interval. */
static double outline_volume_behind(const section *s, double x)
{
    double v = 0.0;
    for (int k = 0; k + 1 < s->nbrk; k++) {
        double x1 = fmax(s->brk[k], x), x2 = s->brk[k + 1];
        if (!(x2 > x1)) continue;
        for (int q = 0; q < GL3_N; q++)
            v += gl3_w[q] * (x2 - x1) * edge_sum(s->p, x1 + gl3_t[q] * (x2 - x1), SIDE_AFT, 2);
    }
    return s->p->zeta * v;
}

/* The cavity's volume aft of x: zeta Int (2 r_p d + d^2) dxi over [max(x, xi_c), xi_c + l],
 * d = h sin(k u), k = pi / l, u = xi - xi_c: Int_u0^l d = (h / k)(1 + cos(k u0)),
 * Int_u0^l d^2 = h^2 ((l - u0) / 2 + sin(2 k u0) / (4 k)). */
static double cavity_volume_behind(const sb_petal *p, double x)
{
    if (!p->has_cavity || !(p->cav_l > 0.0)) return 0.0;
    double l = p->cav_l, h = p->cav_h, k = SB_PI / l;
    double u0 = fmin(fmax(x - p->xi_c, 0.0), l);
    double i1 = h / k * (1.0 + cos(k * u0));
    double i2 = h * h * ((l - u0) / 2.0 + sin(2.0 * k * u0) / (4.0 * k));
    return p->zeta * (2.0 * p->r_p * i1 + i2);
}

static double web_volume_behind(const section *s, double x)
{
    if (!(s->wf != 0.0)) return 0.0;
    double len = s->web_xi2 - fmax(x, s->web_xi1);
    if (!(len > 0.0)) return 0.0;
    return s->wf * s->p->zeta * (s->web_r2 * s->web_r2 - s->web_r1 * s->web_r1) * len;
}

static double mass_behind(const section *s, double x)
{
    double v =
        outline_volume_behind(s, x) - cavity_volume_behind(s->p, x) + web_volume_behind(s, x);
    return s->rho * v;
}

/* Length of [a, b] inside [c, d] (0 when they do not overlap). */
static double overlap(double a, double b, double c, double d)
{
    return fmax(0.0, fmin(b, d) - fmax(a, c));
}

/* Groove length aft of x: [max(x, xi_g0), xi_g1] less the cavity. */
static double groove_behind(const sb_petal *p, double xi_g0, double xi_g1, double x)
{
    double a = fmax(x, xi_g0);
    if (!(xi_g1 > a)) return 0.0;
    double len = xi_g1 - a;
    if (p->has_cavity) len -= overlap(a, xi_g1, p->xi_c, p->xi_c + p->cav_l);
    return fmax(len, 0.0);
}

/* N(xi) = F_rear - a m_behind(xi) - t l_g,behind(xi). */
static double axial_force(const loads *ld, double x)
{
    return ld->F_rear - ld->a * mass_behind(ld->s, x) -
           ld->t * groove_behind(ld->s->p, ld->xi_g0, ld->xi_g1, x);
}

/* |sigma| strictly inside an interval free of steps (either side gives the same area). */
static double stress_inside(const loads *ld, double x)
{
    return fabs(axial_force(ld, x)) / section_area(ld->s, x, SIDE_AFT);
}

/* The largest |sigma| on the open interval (x1, x2), free of steps, by golden-section search;
 * fills *at. */
static double golden_max(const loads *ld, double x1, double x2, double *at)
{
    const double g = (sqrt(5.0) - 1.0) / 2.0;
    double a = x1, b = x2;
    double c = b - g * (b - a), d = a + g * (b - a);
    double fc = stress_inside(ld, c), fd = stress_inside(ld, d);
    for (int k = 0; k < GOLDEN_STEPS && d > c; k++) {
        if (fc >= fd) {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = stress_inside(ld, c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = stress_inside(ld, d);
        }
    }
    *at = fc >= fd ? c : d;
    return fmax(fc, fd);
}

/* Derives what the check needs of p: extent, bore radius, vertex breaks, the web. */
static int section_init(const sb_petal *p, section *s)
{
    *s = (section){.p = p, .xi_front = INFINITY, .xi_rear = -INFINITY, .rho = p->mp.density};
    for (int i = 0; i < p->nverts; i++) {
        s->xi_front = fmin(s->xi_front, p->vxi[i]);
        s->xi_rear = fmax(s->xi_rear, p->vxi[i]);
        s->R_b = fmax(s->R_b, p->vr[i]);
        s->brk[i] = p->vxi[i];
    }
    s->tol = LAUNCH_REL_TOL * fmax(s->xi_rear - s->xi_front, s->R_b);
    s->nbrk = sort_unique(s->brk, p->nverts, 0.0);
    for (int f = 0; f < p->nfaces; f++) {
        const sb_face *fc = &p->faces[f];
        if (fc->kind != SB_FACE_VENTED) continue;
        /* the ring's underside, (xi_ls, r_s) -> (., r_s): the web lies under it, ahead of xi_ls */
        s->web_xi1 = s->xi_front;
        s->web_xi2 = fmax(fc->xi1, fc->xi2);
        s->web_r1 = p->r_p;
        s->web_r2 = fc->r1;
    }
    double v_web =
        p->zeta * (s->web_r2 * s->web_r2 - s->web_r1 * s->web_r1) * (s->web_xi2 - s->web_xi1);
    if (v_web > 0.0) {
        sb_massprops bare;
        int rc = sb_section_massprops(p, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, &bare);
        if (rc) return rc;
        s->wf = (p->mp.volume - bare.volume) / v_web;
    }
    return SB_OK;
}

void sb_launch_defaults(const sb_petal *p, sb_launch_in *in)
{
    *in = (sb_launch_in){0};
    in->n = p->zeta > 0.0 ? (int)floor(SB_PI / p->zeta + 0.5) : 0;
    in->SF = SB_LAUNCH_SAFETY_DEFAULT;
    in->xi_g0 = p->xi_w0;
    in->xi_g1 = p->xi_heel;
    in->f_e = SB_LAUNCH_ENGAGEMENT_DEFAULT;
    /* one wall thickness at the rear face: the solid's radial extent just ahead of it */
    in->l_intro = edge_sum(p, p->xi_heel, SIDE_FRONT, 1) - sb_cavity_depth(p, p->xi_heel);
}

const char *sb_launch_governing_name(sb_launch_governing g)
{
    switch (g) {
    case SB_LAUNCH_GROOVE_SHEAR:
        return "groove_shear";
    case SB_LAUNCH_WALL_STRESS:
        return "wall_stress";
    }
    return "unknown";
}

/* ---- validation ---- */

#define FAIL(...) sb_fail(err, errlen, SB_ERR_INPUT, __VA_ARGS__)

/* A required positive input, shown in its key's unit (scale: SI to that unit). */
static int check_positive(const char *key, double v, double scale, char *err, size_t errlen)
{
    if (v == 0.0) return FAIL("%s: not set (allowed: > 0)", key);
    if (!isfinite(v) || !(v > 0.0))
        return FAIL("%s = %g: out of range (allowed: > 0)", key, v * scale);
    return SB_OK;
}

/* What sb_petal_build leaves in p that the check relies on. */
static int check_petal(const sb_petal *p, char *err, size_t errlen)
{
    if (p->nverts < 3 || p->nverts > SB_MAX_VERTS || p->nfaces < 0 || p->nfaces > SB_MAX_FACES ||
        !(p->zeta > 0.0) || p->zeta > SB_PI || !(p->r_p > 0.0) || !(p->mp.mass > 0.0) ||
        !isfinite(p->mp.mass) || !(p->mp.volume > 0.0) || !(p->mp.density > 0.0) ||
        !(p->xi_heel > p->xi_w0))
        return FAIL("petal: not a built petal (%d vertices, mass %g kg) (allowed: a petal from "
                    "sb_petal_build)",
                    p->nverts, p->mp.mass);
    return SB_OK;
}

/* Every input in its range, in the order of sb_launch_in. */
static int check_inputs(const sb_petal *p, const section *s, const sb_launch_in *in, char *err,
                        size_t errlen)
{
    const double mm = SB_MM_PER_M;
    int rc;
    if ((rc = check_positive("launch.base_pressure_MPa", in->p_b, SB_MPA_PER_PA, err, errlen)))
        return rc;
    if ((rc = check_positive("launch.dart_mass_kg", in->m_d, 1.0, err, errlen))) return rc;
    double sector = 2.0 * p->zeta;
    int n_max = (int)floor(2.0 * SB_PI * (1.0 + OVERLAP_SLACK) / sector);
    if (in->n < 1 || in->n > n_max)
        return FAIL("launch.petals = %d: out of range (allowed: 1 to %d, petals x "
                    "geometry.sector_angle_deg %g <= 360)",
                    in->n, n_max, sector * SB_DEG_PER_RAD);
    if ((rc = check_positive("launch.yield_strength_MPa", in->sigma_y, SB_MPA_PER_PA, err, errlen)))
        return rc;
    if (!isfinite(in->SF) || !(in->SF >= 1.0))
        return FAIL("launch.safety_factor = %g: out of range (allowed: >= 1)", in->SF);
    double w0 = p->xi_w0, w1 = p->xi_heel;
    if (!isfinite(in->xi_g0) || in->xi_g0 < w0 - s->tol || in->xi_g0 > w1 + s->tol)
        return FAIL("launch.groove_start_mm = %g: off the inner face (allowed: %g to %g)",
                    in->xi_g0 * mm, w0 * mm, w1 * mm);
    if (!isfinite(in->xi_g1) || in->xi_g1 < w0 - s->tol || in->xi_g1 > w1 + s->tol)
        return FAIL("launch.groove_end_mm = %g: off the inner face (allowed: %g to %g)",
                    in->xi_g1 * mm, w0 * mm, w1 * mm);
    if (!(in->xi_g1 > in->xi_g0))
        return FAIL("launch.groove_end_mm = %g: not behind launch.groove_start_mm = %g "
                    "(allowed: > %g)",
                    in->xi_g1 * mm, in->xi_g0 * mm, in->xi_g0 * mm);
    if (!(groove_behind(p, in->xi_g0, in->xi_g1, -INFINITY) > s->tol))
        return FAIL("launch.groove_end_mm = %g: the grooves from %g mm lie under the cavity "
                    "(%g to %g mm), which has no groove contact (allowed: grooves reaching "
                    "past the cavity)",
                    in->xi_g1 * mm, in->xi_g0 * mm, p->xi_c * mm, (p->xi_c + p->cav_l) * mm);
    if (!isfinite(in->f_e) || !(in->f_e > 0.0) || in->f_e > 1.0)
        return FAIL("launch.engagement_factor = %g: out of range (allowed: 0 < f_e <= 1)", in->f_e);
    double L = s->xi_rear - s->xi_front;
    if (!isfinite(in->l_intro) || in->l_intro < 0.0 || !(in->l_intro < L))
        return FAIL("launch.load_introduction_mm = %g: out of range (allowed: 0 <= l < %g, the "
                    "petal's length)",
                    in->l_intro * mm, L * mm);
    return SB_OK;
}

/* The checks of both entry points: a built petal with a section of positive volume (into s)
 * and inputs in range for it. */
static int prepare(const sb_petal *p, const sb_launch_in *in, section *s, char *err, size_t errlen)
{
    int rc = check_petal(p, err, errlen);
    if (rc) return rc;
    if (section_init(p, s) != SB_OK || !(s->xi_rear > s->xi_front))
        return FAIL("petal: the section has no positive volume (allowed: a petal from "
                    "sb_petal_build)");
    return check_inputs(p, s, in, err, errlen);
}

int sb_launch_validate(const sb_petal *p, const sb_launch_in *in, char *err, size_t errlen)
{
    section s;
    return prepare(p, in, &s, err, errlen);
}

/* ---- from a design ---- */

double sb_dart_default_mass(double r_p)
{
    double length = SB_DART_LD_DEFAULT * 2.0 * r_p;
    return SB_DART_DENSITY_DEFAULT * SB_PI * r_p * r_p * length;
}

void sb_launch_from_design(const sb_design *d, const sb_petal *p, sb_launch_in *in)
{
    const sb_launch_design *l = &d->launch;
    sb_launch_defaults(p, in);
    in->p_b = l->p_b;
    in->m_d = l->m_d == SB_AUTO ? sb_dart_default_mass(d->geom.r_p) : l->m_d;
    in->sigma_y = l->sigma_y;
    in->SF = l->SF;
    in->f_e = l->f_e;
    if (l->xi_g0 != SB_AUTO) in->xi_g0 = l->xi_g0;
    if (l->xi_g1 != SB_AUTO) in->xi_g1 = l->xi_g1;
    if (l->l_intro != SB_AUTO) in->l_intro = l->l_intro;
    if (l->n != 0) in->n = l->n;
}

/* ---- the check ---- */

/* The wall check: the largest |sigma| over [front, xi_end], at the profile's stations and the
 * section's breaks, refined between the neighbours of the largest. */
static void wall_check(const loads *ld, const sb_launch_in *in, double xi_end, sb_launch_out *out)
{
    const section *s = ld->s;
    const sb_petal *p = s->p;
    double c[MAX_CANDIDATES];
    int nc = 0;
    for (int k = 0; k < SB_LAUNCH_NSTATIONS; k++)
        if (out->xi[k] <= xi_end) c[nc++] = out->xi[k];
    for (int k = 0; k < s->nbrk; k++)
        if (s->brk[k] <= xi_end) c[nc++] = s->brk[k];
    double extra[EXTRA_BREAKS] = {in->xi_g0, in->xi_g1, xi_end, -1.0, -1.0, -1.0};
    if (p->has_cavity) {
        extra[3] = p->xi_c;
        extra[4] = p->xi_c + p->cav_l / 2.0;
        extra[5] = p->xi_c + p->cav_l;
    }
    for (int k = 0; k < EXTRA_BREAKS; k++)
        if (extra[k] >= s->xi_front && extra[k] <= xi_end) c[nc++] = extra[k];
    nc = sort_unique(c, nc, s->tol);

    int best = 0;
    double smax = -1.0;
    for (int k = 0; k < nc; k++) {
        double sg = fabs(axial_force(ld, c[k])) / station_area(s, c[k]);
        if (sg > smax) {
            smax = sg;
            best = k;
        }
    }
    double at = c[best];
    for (int side = -1; side <= 1; side += 2) {
        int nb = best + side;
        if (nb < 0 || nb >= nc) continue;
        double x, sg = golden_max(ld, fmin(c[best], c[nb]), fmax(c[best], c[nb]), &x);
        if (sg > smax) {
            smax = sg;
            at = x;
        }
    }
    out->sigma_max = smax;
    out->xi_wall = at;
}

int sb_launch_check(const sb_petal *p, const sb_launch_in *in, sb_launch_out *out, char *err,
                    size_t errlen)
{
    section s;
    int rc = prepare(p, in, &s, err, errlen);
    if (rc) return rc;

    *out = (sb_launch_out){0};
    const double zeta = p->zeta, r_p = p->r_p;
    out->m_petal = p->mp.mass;
    out->R_b = s.R_b;
    out->web_fraction = s.wf;
    /* setback of the launch package: the base pressure over the bore drives dart and petals */
    out->a = in->p_b * SB_PI * s.R_b * s.R_b / (in->m_d + in->n * out->m_petal);
    out->a_g = out->a / SB_STANDARD_GRAVITY;
    out->A_rear = zeta * (s.R_b * s.R_b - r_p * r_p);
    out->F_rear = in->p_b * out->A_rear;
    /* the petal's equilibrium: what its rear face takes, less its own inertia, goes to the dart */
    out->l_g = groove_behind(p, in->xi_g0, in->xi_g1, -INFINITY);
    out->t = (out->F_rear - out->m_petal * out->a) / out->l_g;
    out->tau = out->t / (2.0 * zeta * r_p * in->f_e);
    out->groove_shear_margin = in->sigma_y / (sqrt(3.0) * in->SF * fabs(out->tau)) - 1.0;

    const loads ld = {.s = &s,
                      .xi_g0 = in->xi_g0,
                      .xi_g1 = in->xi_g1,
                      .F_rear = out->F_rear,
                      .a = out->a,
                      .t = out->t};
    double L = s.xi_rear - s.xi_front;
    for (int k = 0; k < SB_LAUNCH_NSTATIONS; k++) {
        double x = k == SB_LAUNCH_NSTATIONS - 1
                       ? s.xi_rear
                       : s.xi_front + L * (double)k / (SB_LAUNCH_NSTATIONS - 1);
        out->xi[k] = x;
        out->area[k] = station_area(&s, x);
        out->m_behind[k] = mass_behind(&s, x);
        out->lg_behind[k] = groove_behind(p, in->xi_g0, in->xi_g1, x);
        out->N[k] = out->F_rear - out->a * out->m_behind[k] - out->t * out->lg_behind[k];
        out->sigma[k] = out->N[k] / out->area[k];
    }

    out->l_intro = in->l_intro;
    out->xi_check_end = s.xi_rear - in->l_intro;
    wall_check(&ld, in, out->xi_check_end, out);
    out->wall_stress_margin = in->sigma_y / (in->SF * out->sigma_max) - 1.0;

    if (out->groove_shear_margin <= out->wall_stress_margin) {
        out->strength_margin = out->groove_shear_margin;
        out->governing = SB_LAUNCH_GROOVE_SHEAR;
        out->xi_governing = in->xi_g0;
    } else {
        out->strength_margin = out->wall_stress_margin;
        out->governing = SB_LAUNCH_WALL_STRESS;
        out->xi_governing = out->xi_wall;
    }

    out->m_behind_front = out->m_behind[0];
    out->residual_petal = out->N[0] / out->F_rear;
    double drive = in->p_b * SB_PI * s.R_b * s.R_b;
    out->residual_package =
        (in->n * out->t * out->l_g + in->p_b * SB_PI * r_p * r_p - in->m_d * out->a) / drive;
    return SB_OK;
}
