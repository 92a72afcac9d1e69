/* test_geometry.c: the petal section, its faces and its mass properties (geometry.h), checked
 * against closed forms: rectangles and triangles integrated independently (iterated integrals
 * and the barycentric-monomial formula), Pappus-type decompositions of the reference designs of
 * docs/model.md section 11, and the cavity's closed-form volume and moments. Designs are built by
 * hand so the test does not depend on design.c's defaults (the validation cases put their
 * sections into the default design, for its valid flight and run settings). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sabot/design.h"
#include "sabot/geometry.h"

#include "sabot/units.h"
#include "core/util.h"
#include "kernel_testutil.h"

/* Relative tolerance of results that are exact up to rounding. */
#define TOL_EXACT 1e-12
/* The brief's tolerance for the reference designs against their decompositions. */
#define TOL_REF 1e-10

/* ---- reference designs (docs/model.md section 11) ---- */

static void conventional(sb_design *d)
{
    memset(d, 0, sizeof *d);
    snprintf(d->name, sizeof d->name, "conventional");
    sb_geometry *g = &d->geom;
    g->r_p = 4.0 * SB_M_PER_MM;
    g->R_b = 12.5 * SB_M_PER_MM;
    g->L = 45.0 * SB_M_PER_MM;
    g->sector = 120.0 * SB_RAD_PER_DEG;
    g->density = 2800.0;
    g->leading_edge = SB_LE_BLUNT;
    g->xi_ls = 0.0;
    g->r_s = 9.0 * SB_M_PER_MM;
    g->delta_s = 35.0 * SB_RAD_PER_DEG;
}

static void lift(sb_design *d)
{
    conventional(d);
    snprintf(d->name, sizeof d->name, "lift");
    sb_geometry *g = &d->geom;
    g->leading_edge = SB_LE_RING;
    g->xi_ls = 14.0 * SB_M_PER_MM;
    g->chamfer_side = SB_CHAMFER_OUTER;
    g->chamfer_angle = 25.0 * SB_RAD_PER_DEG;
    g->chamfer_height = 3.5 * SB_M_PER_MM; /* full height: R_b - r_s */
    g->web_fraction = 0.2;
}

static void lift_hole(sb_design *d)
{
    lift(d);
    snprintf(d->name, sizeof d->name, "lift-hole");
    sb_geometry *g = &d->geom;
    g->has_cavity = 1;
    g->xi_c = 21.5 * SB_M_PER_MM;
    g->cav_l = 12.0 * SB_M_PER_MM;
    g->cav_h = 3.0 * SB_M_PER_MM;
    g->cav_pressurised = 1;
}

static double scoop_foot(const sb_geometry *g)
{
    return g->xi_ls + (g->r_s - g->r_p) / tan(g->delta_s);
}

/* ---- independent integrals of xi^a r^b over simple regions ---- */

/* M[k] for (a, b) = (0,1), (1,1), (2,1), (0,2), (0,3). */
enum { NMOM = 5 };
static const int mom_a[NMOM] = {0, 1, 2, 0, 0};
static const int mom_b[NMOM] = {1, 1, 1, 2, 3};

static double ipow(double x, int n)
{
    double y = 1.0;
    for (int i = 0; i < n; i++)
        y *= x;
    return y;
}

/* Rectangle [x1, x2] x [r1, r2]: iterated integral. */
static void rect_add(double M[NMOM], double w, double x1, double x2, double r1, double r2)
{
    for (int k = 0; k < NMOM; k++) {
        int a = mom_a[k], b = mom_b[k];
        M[k] += w * (ipow(x2, a + 1) - ipow(x1, a + 1)) / (a + 1) *
                (ipow(r2, b + 1) - ipow(r1, b + 1)) / (b + 1);
    }
}

static double factorial(int n)
{
    double f = 1.0;
    for (int i = 2; i <= n; i++)
        f *= i;
    return f;
}

/* Triangle (any orientation): Int of a product of linear functions, each written in barycentric
 * coordinates, by Int lambda0^c0 lambda1^c1 lambda2^c2 dA = 2 A c0! c1! c2! / (c0+c1+c2+2)!. */
static void tri_add(double M[NMOM], double w, const double X[3], const double R[3])
{
    double A = 0.5 * fabs((X[1] - X[0]) * (R[2] - R[0]) - (X[2] - X[0]) * (R[1] - R[0]));
    for (int k = 0; k < NMOM; k++) {
        int a = mom_a[k], b = mom_b[k], n = a + b, combos = 1;
        for (int i = 0; i < n; i++)
            combos *= 3;
        double sum = 0.0;
        for (int t = 0; t < combos; t++) {
            int c[3] = {0, 0, 0}, code = t;
            double prod = 1.0;
            for (int i = 0; i < n; i++) {
                int v = code % 3;
                code /= 3;
                c[v]++;
                prod *= i < a ? X[v] : R[v];
            }
            sum += prod * factorial(c[0]) * factorial(c[1]) * factorial(c[2]);
        }
        M[k] += w * 2.0 * A * sum / factorial(n + 2);
    }
}

/* Mass properties of the sector-revolved region with moments M at density rho (docs/model.md 2). */
static void props(const double M[NMOM], double zeta, double rho, sb_massprops *mp)
{
    double V = 2.0 * zeta * M[0];
    double xi_cg = 2.0 * zeta * M[1] / V, r_cg = 2.0 * sin(zeta) * M[3] / V;
    double Ixx = 2.0 * zeta * M[2] - V * xi_cg * xi_cg;
    double Izz = (zeta + sin(2.0 * zeta) / 2.0) * M[4] - V * r_cg * r_cg;
    mp->volume = V;
    mp->mass = rho * V;
    mp->xi_cg = xi_cg;
    mp->r_cg = r_cg;
    mp->Iyy = rho * (Ixx + Izz);
    mp->density = rho;
}

static void assert_props(const sb_massprops *got, const sb_massprops *want, double tol)
{
    assert_rel(got->volume, want->volume, tol, "volume");
    assert_rel(got->mass, want->mass, tol, "mass");
    assert_rel(got->xi_cg, want->xi_cg, tol, "xi_cg");
    assert_rel(got->r_cg, want->r_cg, tol, "r_cg");
    assert_rel(got->Iyy, want->Iyy, tol, "Iyy");
}

static void build_ok(const sb_design *d, sb_petal *p)
{
    char err[512] = "";
    int rc = sb_petal_build(d, p, err, sizeof err);
    if (rc != SB_OK) print_error("%s: %s\n", d->name, err);
    assert_int_equal(rc, SB_OK);
}

static void report(const char *name, const sb_massprops *mp)
{
    print_message("%-12s mass %.6g g  xi_cg %.6g mm  r_cg %.6g mm  Iyy %.6g kg m^2\n", name,
                  mp->mass * 1e3, mp->xi_cg / SB_M_PER_MM, mp->r_cg / SB_M_PER_MM, mp->Iyy);
}

/* ---- the polygon integrator on shapes with closed forms ---- */

static void set_polygon(sb_petal *p, double zeta, const double *xi, const double *r, int n)
{
    memset(p, 0, sizeof *p);
    p->zeta = zeta;
    p->nverts = n;
    for (int i = 0; i < n; i++) {
        p->vxi[i] = xi[i];
        p->vr[i] = r[i];
    }
}

static void test_polygon_rectangle_matches_annular_sector_closed_form(void **state)
{
    (void)state;
    const double a = 4.0 * SB_M_PER_MM, b = 12.5 * SB_M_PER_MM, L = 45.0 * SB_M_PER_MM,
                 rho = 2800.0;
    const double zetas[] = {SB_PI / 6.0, SB_PI / 3.0, SB_PI / 2.0, 2.0 * SB_PI / 3.0, SB_PI};
    for (size_t i = 0; i < sizeof zetas / sizeof zetas[0]; i++) {
        double zeta = zetas[i];
        double xi[4] = {0.0, 0.0, L, L}, r[4] = {a, b, b, a}; /* clockwise */
        sb_petal p;
        sb_massprops mp;
        set_polygon(&p, zeta, xi, r, 4);
        assert_int_equal(sb_section_massprops(&p, rho, 0.0, 0, 0, 0, 0, &mp), SB_OK);

        double V = zeta * (b * b - a * a) * L, m = rho * V;
        double r_cg = 2.0 * sin(zeta) / (3.0 * zeta) * (b * b * b - a * a * a) / (b * b - a * a);
        /* Int (r cos phi)^2 dm / m = (zeta + sin 2zeta / 2)/(2 zeta) (a^2 + b^2)/2 */
        double z2 = (zeta + sin(2.0 * zeta) / 2.0) / (2.0 * zeta) * (a * a + b * b) / 2.0;
        double Iyy = m * L * L / 12.0 + m * (z2 - r_cg * r_cg);
        assert_rel(mp.volume, V, TOL_EXACT, "rectangle volume");
        assert_rel(mp.mass, m, TOL_EXACT, "rectangle mass");
        assert_rel(mp.xi_cg, L / 2.0, TOL_EXACT, "rectangle xi_cg");
        assert_rel(mp.r_cg, r_cg, TOL_EXACT, "rectangle r_cg");
        assert_rel(mp.Iyy, Iyy, TOL_EXACT, "rectangle Iyy");
        assert_rel(mp.density, rho, 0.0, "rectangle density");
    }
}

static void test_polygon_triangle_matches_barycentric_formula_from_any_start_vertex(void **state)
{
    (void)state;
    /* a scalene triangle, clockwise in (xi, r): (2,5) -> (6,9) -> (11,3) mm */
    const double X[3] = {2.0 * SB_M_PER_MM, 6.0 * SB_M_PER_MM, 11.0 * SB_M_PER_MM},
                 R[3] = {5.0 * SB_M_PER_MM, 9.0 * SB_M_PER_MM, 3.0 * SB_M_PER_MM};
    double shoelace = 0.0;
    for (int i = 0; i < 3; i++)
        shoelace += X[i] * R[(i + 1) % 3] - X[(i + 1) % 3] * R[i];
    assert_true(shoelace < 0.0); /* clockwise */

    const double zeta = SB_PI / 3.0, rho = 7800.0;
    double M[NMOM] = {0};
    tri_add(M, 1.0, X, R);
    sb_massprops want;
    props(M, zeta, rho, &want);
    /* the barycentric formula itself: area times the centroid radius (Pappus) */
    double A = -shoelace / 2.0;
    assert_rel(M[0], A * (R[0] + R[1] + R[2]) / 3.0, TOL_EXACT, "Pappus");

    for (int s = 0; s < 3; s++) {
        double xi[3], r[3];
        for (int i = 0; i < 3; i++) {
            xi[i] = X[(i + s) % 3];
            r[i] = R[(i + s) % 3];
        }
        sb_petal p;
        sb_massprops mp;
        set_polygon(&p, zeta, xi, r, 3);
        assert_int_equal(sb_section_massprops(&p, rho, 0.0, 0, 0, 0, 0, &mp), SB_OK);
        assert_props(&mp, &want, TOL_EXACT);
    }
}

static void test_section_massprops_rejects_counterclockwise_and_bad_density(void **state)
{
    (void)state;
    double xi[4] = {0.0, 10.0 * SB_M_PER_MM, 10.0 * SB_M_PER_MM, 0.0},
           r[4] = {4.0 * SB_M_PER_MM, 4.0 * SB_M_PER_MM, 9.0 * SB_M_PER_MM,
                   9.0 * SB_M_PER_MM}; /* counter-clockwise */
    sb_petal p;
    sb_massprops mp;
    set_polygon(&p, SB_PI / 3.0, xi, r, 4);
    assert_int_equal(sb_section_massprops(&p, 2800.0, 0.0, 0, 0, 0, 0, &mp), SB_ERR_INPUT);
    double xc[4] = {0.0, 0.0, 10.0 * SB_M_PER_MM, 10.0 * SB_M_PER_MM},
           rc[4] = {4.0 * SB_M_PER_MM, 9.0 * SB_M_PER_MM, 9.0 * SB_M_PER_MM, 4.0 * SB_M_PER_MM};
    set_polygon(&p, SB_PI / 3.0, xc, rc, 4);
    assert_int_equal(sb_section_massprops(&p, 0.0, 0.0, 0, 0, 0, 0, &mp), SB_ERR_INPUT);
    assert_int_equal(sb_section_massprops(&p, NAN, 0.0, 0, 0, 0, 0, &mp), SB_ERR_INPUT);
    assert_int_equal(sb_section_massprops(&p, 2800.0, 0.0, 0, 0, 0, 0, &mp), SB_OK);
}

/* ---- the reference designs against hand decompositions ---- */

static void test_conventional_reference_equals_rectangle_minus_scoop_triangle(void **state)
{
    (void)state;
    sb_design d;
    conventional(&d);
    const sb_geometry *g = &d.geom;
    sb_petal p;
    build_ok(&d, &p);

    double xi_a = scoop_foot(g);
    double M[NMOM] = {0};
    rect_add(M, 1.0, 0.0, g->L, g->r_p, g->R_b);
    const double TX[3] = {0.0, 0.0, xi_a}, TR[3] = {g->r_p, g->r_s, g->r_p};
    tri_add(M, -1.0, TX, TR);
    sb_massprops want;
    props(M, g->sector / 2.0, g->density, &want);
    assert_props(&p.mp, &want, TOL_REF);
    assert_rel(p.mp.density, g->density, 0.0, "density");
    report("conventional", &p.mp);
}

static void test_lift_reference_equals_its_decomposition_with_web_at_fraction(void **state)
{
    (void)state;
    sb_design d;
    lift(&d);
    const sb_geometry *g = &d.geom;
    sb_petal p;
    build_ok(&d, &p);

    double xi_a = scoop_foot(g), l_ch = g->chamfer_height / tan(g->chamfer_angle);
    double M[NMOM] = {0};
    rect_add(M, 1.0, 0.0, g->L, g->r_p, g->R_b);
    const double CX[3] = {0.0, 0.0, l_ch}, CR[3] = {g->R_b - g->chamfer_height, g->R_b, g->R_b};
    tri_add(M, -1.0, CX, CR);                                             /* outer chamfer */
    rect_add(M, -(1.0 - g->web_fraction), 0.0, g->xi_ls, g->r_p, g->r_s); /* under the ring */
    const double SX[3] = {g->xi_ls, g->xi_ls, xi_a}, SR[3] = {g->r_p, g->r_s, g->r_p};
    tri_add(M, -1.0, SX, SR); /* chamber under the scoop */
    sb_massprops want;
    props(M, g->sector / 2.0, g->density, &want);
    assert_props(&p.mp, &want, TOL_REF);
    report("lift", &p.mp);
}

static void test_lift_partial_outer_chamfer_keeps_exposed_front_face(void **state)
{
    (void)state;
    sb_design d;
    lift(&d);
    sb_geometry *g = &d.geom;
    g->chamfer_height = 2.0 * SB_M_PER_MM;
    sb_petal p;
    build_ok(&d, &p);
    double l_ch = g->chamfer_height / tan(g->chamfer_angle);

    assert_int_equal(p.nverts, 7);
    assert_string_equal(p.faces[0].label, "front");
    assert_int_equal(p.faces[0].kind, SB_FACE_EXPOSED);
    assert_rel(p.faces[0].r2, g->R_b - g->chamfer_height, TOL_EXACT, "front top");
    assert_string_equal(p.faces[1].label, "chamfer");
    assert_rel(p.faces[1].xi2, l_ch, TOL_EXACT, "chamfer length");

    double M[NMOM] = {0};
    rect_add(M, 1.0, 0.0, g->L, g->r_p, g->R_b);
    const double CX[3] = {0.0, 0.0, l_ch}, CR[3] = {g->R_b - g->chamfer_height, g->R_b, g->R_b};
    tri_add(M, -1.0, CX, CR);
    rect_add(M, -(1.0 - g->web_fraction), 0.0, g->xi_ls, g->r_p, g->r_s);
    const double SX[3] = {g->xi_ls, g->xi_ls, scoop_foot(g)}, SR[3] = {g->r_p, g->r_s, g->r_p};
    tri_add(M, -1.0, SX, SR);
    sb_massprops want;
    props(M, g->sector / 2.0, g->density, &want);
    assert_props(&p.mp, &want, TOL_REF);
}

static void test_inner_chamfer_outline_faces_and_mass(void **state)
{
    (void)state;
    sb_design d;
    lift(&d);
    sb_geometry *g = &d.geom;
    g->chamfer_side = SB_CHAMFER_INNER;
    g->chamfer_angle = 30.0 * SB_RAD_PER_DEG;
    g->chamfer_height = 2.0 * SB_M_PER_MM;
    sb_petal p;
    build_ok(&d, &p);
    double l_ch = g->chamfer_height / tan(g->chamfer_angle), xi_a = scoop_foot(g);

    const double want_xi[7] = {l_ch, 0.0, 0.0, g->L, g->L, xi_a, g->xi_ls};
    const double want_r[7] = {g->r_s, g->r_s + g->chamfer_height, g->R_b, g->R_b, g->r_p, g->r_p,
                              g->r_s};
    assert_int_equal(p.nverts, 7);
    for (int i = 0; i < 7; i++) {
        assert_true(fabs(p.vxi[i] - want_xi[i]) < 1e-15);
        assert_true(fabs(p.vr[i] - want_r[i]) < 1e-15);
    }
    const char *labels[7] = {"chamfer", "front", "outer",         "base",
                             "inner",   "scoop", "ring-underside"};
    const sb_face_kind kinds[7] = {SB_FACE_EXPOSED, SB_FACE_EXPOSED,  SB_FACE_EXPOSED,
                                   SB_FACE_EXPOSED, SB_FACE_WINDWARD, SB_FACE_CHAMBER,
                                   SB_FACE_VENTED};
    assert_int_equal(p.nfaces, 7);
    for (int i = 0; i < 7; i++) {
        assert_string_equal(p.faces[i].label, labels[i]);
        assert_int_equal(p.faces[i].kind, kinds[i]);
    }
    /* the inner chamfer faces forward and inward, at the chamfer angle to the axis */
    assert_true(p.faces[0].n_xi < 0.0 && p.faces[0].n_r < 0.0);
    assert_rel(atan2(-p.faces[0].n_xi, -p.faces[0].n_r), g->chamfer_angle, TOL_EXACT,
               "inner chamfer normal");

    double M[NMOM] = {0};
    rect_add(M, 1.0, 0.0, g->L, g->r_p, g->R_b);
    const double CX[3] = {0.0, 0.0, l_ch}, CR[3] = {g->r_s, g->r_s + g->chamfer_height, g->r_s};
    tri_add(M, -1.0, CX, CR);
    rect_add(M, -(1.0 - g->web_fraction), 0.0, g->xi_ls, g->r_p, g->r_s);
    const double SX[3] = {g->xi_ls, g->xi_ls, xi_a}, SR[3] = {g->r_p, g->r_s, g->r_p};
    tri_add(M, -1.0, SX, SR);
    sb_massprops want;
    props(M, g->sector / 2.0, g->density, &want);
    assert_props(&p.mp, &want, TOL_REF);
}

/* ---- the cavity ---- */

static void test_cavity_volume_and_moments_match_closed_form(void **state)
{
    (void)state;
    sb_design dh, dn;
    lift_hole(&dh);
    lift(&dn);
    sb_petal ph, pn;
    build_ok(&dh, &ph);
    build_ok(&dn, &pn);
    report("lift-hole", &ph.mp);

    const sb_geometry *g = &dh.geom;
    double zeta = g->sector / 2.0, r_p = g->r_p, h = g->cav_h, l = g->cav_l;
    /* Int_0^l sin = 2l/pi, sin^2 = l/2, sin^3 = 4l/(3 pi) */
    double V_cav = zeta * (2.0 * r_p * (2.0 * h * l / SB_PI) + h * h * l / 2.0);
    /* the depth is symmetric about the cavity's middle */
    double Sxi_cav = V_cav * (g->xi_c + l / 2.0);
    double Sz_cav = 2.0 * sin(zeta) *
                    (r_p * r_p * h * 2.0 * l / SB_PI + r_p * h * h * l / 2.0 +
                     h * h * h / 3.0 * 4.0 * l / (3.0 * SB_PI));

    assert_rel(pn.mp.volume - ph.mp.volume, V_cav, TOL_EXACT * 20, "cavity volume");
    assert_rel(pn.mp.mass - ph.mp.mass, g->density * V_cav, TOL_EXACT * 20, "cavity mass");
    assert_rel(pn.mp.volume * pn.mp.xi_cg - ph.mp.volume * ph.mp.xi_cg, Sxi_cav, TOL_EXACT * 50,
               "cavity axial moment");
    assert_rel(pn.mp.volume * pn.mp.r_cg - ph.mp.volume * ph.mp.r_cg, Sz_cav, TOL_EXACT * 50,
               "cavity radial moment");

    /* second moments of the cavity, s = xi - xi_c: Int_0^l s sin = l^2/pi,
     * s^2 sin = l^3 (pi^2 - 4)/pi^3, s sin^2 = l^2/4, s^2 sin^2 = l^3 (1/6 - 1/(4 pi^2)),
     * sin^4 = 3l/8 */
    double xc = g->xi_c, l2 = l * l, l3 = l2 * l;
    double I_sin_x2 = xc * xc * 2.0 * l / SB_PI + 2.0 * xc * l2 / SB_PI +
                      l3 * (SB_PI * SB_PI - 4.0) / (SB_PI * SB_PI * SB_PI);
    double I_sin2_x2 =
        xc * xc * l / 2.0 + 2.0 * xc * l2 / 4.0 + l3 * (1.0 / 6.0 - 1.0 / (4.0 * SB_PI * SB_PI));
    double Jxi_cav = 2.0 * zeta * (r_p * h * I_sin_x2 + h * h / 2.0 * I_sin2_x2);
    double Jz_cav =
        (zeta + sin(2.0 * zeta) / 2.0) *
        (r_p * r_p * r_p * h * 2.0 * l / SB_PI + 1.5 * r_p * r_p * h * h * l / 2.0 +
         r_p * h * h * h * 4.0 * l / (3.0 * SB_PI) + h * h * h * h / 4.0 * 3.0 * l / 8.0);
    /* I_yy/rho = J - V (xi_cg^2 + r_cg^2), J the second moment about the section origin */
    double J_n = pn.mp.Iyy / g->density +
                 pn.mp.volume * (pn.mp.xi_cg * pn.mp.xi_cg + pn.mp.r_cg * pn.mp.r_cg);
    double J_h = J_n - Jxi_cav - Jz_cav;
    double Iyy_h =
        g->density * (J_h - ph.mp.volume * (ph.mp.xi_cg * ph.mp.xi_cg + ph.mp.r_cg * ph.mp.r_cg));
    assert_rel(ph.mp.Iyy, Iyy_h, TOL_REF, "Iyy with the cavity");
    assert_true(ph.mp.Iyy < pn.mp.Iyy);
}

static void test_cavity_splits_inner_face_and_copies_fields(void **state)
{
    (void)state;
    sb_design d;
    lift_hole(&d);
    const sb_geometry *g = &d.geom;
    sb_petal p;
    build_ok(&d, &p);
    assert_int_equal(p.has_cavity, 1);
    assert_int_equal(p.cav_pressurised, 1);
    assert_rel(p.xi_c, g->xi_c, 0.0, "xi_c");
    assert_rel(p.cav_l, g->cav_l, 0.0, "cav_l");
    assert_rel(p.cav_h, g->cav_h, 0.0, "cav_h");
    assert_int_equal(p.nverts, 6); /* the outline is without the cavity */

    int k = -1;
    for (int i = 0; i < p.nfaces; i++)
        if (p.faces[i].kind == SB_FACE_CAVITY) k = i;
    assert_true(k >= 1 && k + 1 < p.nfaces);
    const sb_face *before = &p.faces[k - 1], *cav = &p.faces[k], *after = &p.faces[k + 1];
    assert_string_equal(cav->label, "cavity");
    assert_string_equal(before->label, "inner");
    assert_string_equal(after->label, "inner");
    assert_int_equal(before->kind, SB_FACE_WINDWARD);
    assert_int_equal(after->kind, SB_FACE_WINDWARD);
    assert_rel(before->xi1, g->L, 0.0, "inner from heel");
    assert_rel(cav->xi1, g->xi_c + g->cav_l, TOL_EXACT, "cavity rear end");
    assert_rel(cav->xi2, g->xi_c, TOL_EXACT, "cavity front end");
    assert_rel(cav->r1, g->r_p, 0.0, "cavity r1");
    assert_rel(cav->r2, g->r_p, 0.0, "cavity r2");
    assert_true(cav->n_xi == 0.0 && cav->n_r == -1.0);
    assert_rel(after->xi2, scoop_foot(g), TOL_EXACT, "inner to its front end");

    double xm = g->xi_c + g->cav_l / 2.0;
    assert_rel(sb_cavity_depth(&p, xm), g->cav_h, TOL_EXACT, "depth at the middle");
    assert_rel(sb_cavity_depth(&p, g->xi_c + g->cav_l / 4.0), g->cav_h * sqrt(0.5), TOL_EXACT,
               "depth at a quarter");
    assert_true(sb_cavity_depth(&p, g->xi_c - 1e-6) == 0.0);
    assert_true(sb_cavity_depth(&p, g->xi_c + g->cav_l + 1e-6) == 0.0);

    /* amplitude 0 means no cavity */
    d.geom.cav_h = 0.0;
    build_ok(&d, &p);
    assert_int_equal(p.has_cavity, 0);
    assert_true(sb_cavity_depth(&p, xm) == 0.0);
    for (int i = 0; i < p.nfaces; i++)
        assert_int_not_equal(p.faces[i].kind, SB_FACE_CAVITY);
}

static void test_cavity_reaching_the_base_drops_the_rear_inner_face(void **state)
{
    (void)state;
    sb_design d;
    lift_hole(&d);
    d.geom.cav_l = d.geom.L - d.geom.xi_c;
    sb_petal p;
    build_ok(&d, &p);
    int k = -1;
    for (int i = 0; i < p.nfaces; i++)
        if (p.faces[i].kind == SB_FACE_CAVITY) k = i;
    assert_true(k >= 1);
    assert_string_equal(p.faces[k - 1].label, "base");
}

/* ---- mass settings ---- */

static void test_petal_mass_scales_density_keeps_cg_and_radius_of_gyration(void **state)
{
    (void)state;
    sb_design d;
    lift_hole(&d);
    sb_petal p0, p1;
    build_ok(&d, &p0);
    d.mass.petal_mass = 0.030;
    build_ok(&d, &p1);
    double s = 0.030 / p0.mp.mass;
    assert_rel(p1.mp.mass, 0.030, TOL_EXACT, "mass");
    assert_rel(p1.mp.density, d.geom.density * s, TOL_EXACT, "density");
    assert_rel(p1.mp.xi_cg, p0.mp.xi_cg, TOL_EXACT, "xi_cg");
    assert_rel(p1.mp.r_cg, p0.mp.r_cg, TOL_EXACT, "r_cg");
    assert_rel(p1.mp.Iyy, p0.mp.Iyy * s, TOL_EXACT, "Iyy");
    assert_rel(p1.mp.volume, p0.mp.volume, TOL_EXACT, "volume");
}

static void test_explicit_mass_properties_override_computed_ones(void **state)
{
    (void)state;
    sb_design d;
    conventional(&d);
    d.mass.petal_mass = 0.05; /* the explicit values win over petal_mass */
    d.mass.has_explicit = 1;
    d.mass.mass = 0.021;
    d.mass.xi_cg = 17.0 * SB_M_PER_MM;
    d.mass.r_cg = 8.5 * SB_M_PER_MM;
    d.mass.Iyy = 3.25e-6;
    sb_petal p;
    build_ok(&d, &p);
    assert_rel(p.mp.mass, 0.021, 0.0, "mass");
    assert_rel(p.mp.xi_cg, 17.0 * SB_M_PER_MM, 0.0, "xi_cg");
    assert_rel(p.mp.r_cg, 8.5 * SB_M_PER_MM, 0.0, "r_cg");
    assert_rel(p.mp.Iyy, 3.25e-6, 0.0, "Iyy");
    assert_rel(p.mp.density, 0.021 / p.mp.volume, TOL_EXACT, "implied density");
}

/* Solid = rectangle - scoop triangle + (web_fraction - 1) x ring underside. The scoop triangle
 * only translates with xi_ls, so its volume (area x centroid radius) does not change: with a
 * full web the mass is invariant, and otherwise it falls by (1 - wf) zeta (r_s^2 - r_p^2) xi_ls. */
static void test_mass_versus_ring_length_follows_web_fraction(void **state)
{
    (void)state;
    sb_design d;
    conventional(&d);
    sb_petal p0;
    build_ok(&d, &p0);
    const sb_geometry *g = &d.geom;
    double zeta = g->sector / 2.0, xi_a0 = scoop_foot(g);
    double V_tri = 2.0 * zeta * (g->r_s - g->r_p) * xi_a0 / 2.0 * (2.0 * g->r_p + g->r_s) / 3.0;

    const double wfs[] = {1.0, 0.2, 0.0};
    const double xls[] = {2.0 * SB_M_PER_MM, 7.5 * SB_M_PER_MM, 14.0 * SB_M_PER_MM,
                          20.0 * SB_M_PER_MM};
    for (size_t i = 0; i < sizeof wfs / sizeof wfs[0]; i++) {
        for (size_t j = 0; j < sizeof xls / sizeof xls[0]; j++) {
            sb_design dl = d;
            dl.geom.leading_edge = SB_LE_RING;
            dl.geom.chamfer_height = 0.0;
            dl.geom.web_fraction = wfs[i];
            dl.geom.xi_ls = xls[j];
            sb_petal p;
            build_ok(&dl, &p);
            double dV = (1.0 - wfs[i]) * zeta * (g->r_s * g->r_s - g->r_p * g->r_p) * xls[j];
            assert_rel(p.mp.volume, p0.mp.volume - dV, TOL_EXACT * 10, "volume");
            if (wfs[i] == 1.0) {
                assert_rel(p.mp.mass, p0.mp.mass, TOL_EXACT * 10, "mass invariant");
                /* the chamber moves rearward by xi_ls: the CG moves forward */
                assert_rel(p.mp.xi_cg, p0.mp.xi_cg - V_tri * xls[j] / p0.mp.volume, TOL_EXACT * 10,
                           "xi_cg shift");
            }
        }
    }
}

/* ---- faces and contact points ---- */

static int has_kind(const sb_petal *p, sb_face_kind kind)
{
    for (int i = 0; i < p->nfaces; i++)
        if (p->faces[i].kind == kind) return 1;
    return 0;
}

static void test_conventional_faces_points_and_inner_face(void **state)
{
    (void)state;
    sb_design d;
    conventional(&d);
    const sb_geometry *g = &d.geom;
    sb_petal p;
    build_ok(&d, &p);
    double xi_a = scoop_foot(g);

    assert_int_equal(p.nverts, 5); /* A B D E F: no chamfer, no ring */
    const char *labels[5] = {"front", "outer", "base", "inner", "scoop"};
    const sb_face_kind kinds[5] = {SB_FACE_CHAMBER, SB_FACE_EXPOSED, SB_FACE_EXPOSED,
                                   SB_FACE_WINDWARD, SB_FACE_CHAMBER};
    assert_int_equal(p.nfaces, 5);
    for (int i = 0; i < 5; i++) {
        assert_string_equal(p.faces[i].label, labels[i]);
        assert_int_equal(p.faces[i].kind, kinds[i]);
    }
    assert_true(has_kind(&p, SB_FACE_CHAMBER) && has_kind(&p, SB_FACE_EXPOSED) &&
                has_kind(&p, SB_FACE_WINDWARD));
    assert_false(has_kind(&p, SB_FACE_VENTED) || has_kind(&p, SB_FACE_CAVITY));
    /* the front face faces forward; the scoop forward-inward at delta_s to the axis */
    assert_true(p.faces[0].n_xi == -1.0 && p.faces[0].n_r == 0.0);
    assert_rel(p.faces[4].n_xi, -sin(g->delta_s), TOL_EXACT, "scoop normal xi");
    assert_rel(p.faces[4].n_r, -cos(g->delta_s), TOL_EXACT, "scoop normal r");

    assert_rel(p.zeta, g->sector / 2.0, 0.0, "zeta");
    assert_rel(p.r_p, g->r_p, 0.0, "r_p");
    assert_rel(p.xi_w0, xi_a, TOL_EXACT, "xi_w0");
    assert_rel(p.xi_heel, g->L, 0.0, "xi_heel");
    assert_rel(p.pt_xi[SB_POINT_HEEL], g->L, 0.0, "heel xi");
    assert_rel(p.pt_r[SB_POINT_HEEL], g->r_p, 0.0, "heel r");
    assert_rel(p.pt_xi[SB_POINT_FRONT], xi_a, TOL_EXACT, "front xi");
    assert_rel(p.pt_r[SB_POINT_FRONT], g->r_p, 0.0, "front r");
}

static void test_lift_faces_of_every_kind_and_front_contact_at_web_foot(void **state)
{
    (void)state;
    sb_design d;
    lift(&d);
    const sb_geometry *g = &d.geom;
    sb_petal p;
    build_ok(&d, &p);

    /* full-height chamfer: the front face has no length and is dropped */
    assert_int_equal(p.nverts, 6);
    const char *labels[6] = {"chamfer", "outer", "base", "inner", "scoop", "ring-underside"};
    const sb_face_kind kinds[6] = {SB_FACE_EXPOSED,  SB_FACE_EXPOSED, SB_FACE_EXPOSED,
                                   SB_FACE_WINDWARD, SB_FACE_CHAMBER, SB_FACE_VENTED};
    assert_int_equal(p.nfaces, 6);
    for (int i = 0; i < 6; i++) {
        assert_string_equal(p.faces[i].label, labels[i]);
        assert_int_equal(p.faces[i].kind, kinds[i]);
    }
    /* outer chamfer: forward-outward, at 25 deg to the axis */
    assert_rel(p.faces[0].n_xi, -sin(g->chamfer_angle), TOL_EXACT, "chamfer normal xi");
    assert_rel(p.faces[0].n_r, cos(g->chamfer_angle), TOL_EXACT, "chamfer normal r");
    assert_rel(p.faces[5].xi1, g->xi_ls, TOL_EXACT, "ring underside from the scoop top");
    assert_true(p.faces[5].xi2 == 0.0 && p.faces[5].n_r == -1.0);

    assert_rel(p.xi_w0, scoop_foot(g), TOL_EXACT, "xi_w0");
    assert_true(p.pt_xi[SB_POINT_FRONT] == 0.0); /* the web's foot */
    assert_rel(p.pt_r[SB_POINT_FRONT], g->r_p, 0.0, "front r");

    /* without a web the front of the inner side is the inner face's front end */
    d.geom.web_fraction = 0.0;
    build_ok(&d, &p);
    assert_rel(p.pt_xi[SB_POINT_FRONT], scoop_foot(g), TOL_EXACT, "front xi without web");
}

static void check_faces_closed_unit_outward(const sb_petal *p)
{
    double sx = 0.0, sr = 0.0, perim = 0.0, flux_xi = 0.0, flux_r = 0.0;
    for (int i = 0; i < p->nfaces; i++) {
        const sb_face *f = &p->faces[i], *next = &p->faces[(i + 1) % p->nfaces];
        double len = hypot(f->xi2 - f->xi1, f->r2 - f->r1);
        assert_true(len > 0.0);
        assert_true(fabs(hypot(f->n_xi, f->n_r) - 1.0) < 1e-15);
        /* the faces form a chain */
        assert_true(f->xi2 == next->xi1 && f->r2 == next->r1);
        sx += f->n_xi * len;
        sr += f->n_r * len;
        perim += len;
        /* divergence theorem: for outward normals, closed Int xi n_xi ds = area */
        flux_xi += (f->xi1 + f->xi2) / 2.0 * f->n_xi * len;
        flux_r += (f->r1 + f->r2) / 2.0 * f->n_r * len;
    }
    assert_true(fabs(sx) < 1e-14 * perim && fabs(sr) < 1e-14 * perim);
    double area = 0.0; /* shoelace of the outline, clockwise: negative */
    for (int i = 0; i < p->nverts; i++) {
        int j = (i + 1) % p->nverts;
        area -= (p->vxi[i] * p->vr[j] - p->vxi[j] * p->vr[i]) / 2.0;
    }
    assert_true(area > 0.0);
    assert_rel(flux_xi, area, TOL_EXACT, "outward flux (xi)");
    assert_rel(flux_r, area, TOL_EXACT, "outward flux (r)");
}

static void test_face_normals_unit_outward_and_outline_closed(void **state)
{
    (void)state;
    sb_design d[4];
    conventional(&d[0]);
    lift(&d[1]);
    lift_hole(&d[2]);
    lift(&d[3]);
    d[3].geom.chamfer_side = SB_CHAMFER_INNER;
    d[3].geom.chamfer_height = 1.5 * SB_M_PER_MM;
    for (int i = 0; i < 4; i++) {
        sb_petal p;
        build_ok(&d[i], &p);
        check_faces_closed_unit_outward(&p);
    }
    /* the conventional outline's area in closed form */
    sb_petal p;
    build_ok(&d[0], &p);
    const sb_geometry *g = &d[0].geom;
    double area = g->L * (g->R_b - g->r_p) - (g->r_s - g->r_p) * scoop_foot(g) / 2.0, shoe = 0.0;
    for (int i = 0; i < p.nverts; i++) {
        int j = (i + 1) % p.nverts;
        shoe -= (p.vxi[i] * p.vr[j] - p.vxi[j] * p.vr[i]) / 2.0;
    }
    assert_rel(shoe, area, TOL_EXACT, "conventional area");
}

/* ---- validation ---- */

typedef struct bad_case {
    const char *what, *field;
    void (*mutate)(sb_design *d);
    int margin; /* 1: a relation between fields (a geometric margin), 0: a field's own range */
} bad_case;

static void m_rs_at_bore(sb_design *d)
{
    d->geom.r_s = d->geom.R_b;
}
static void m_rs_below_rp(sb_design *d)
{
    d->geom.r_s = 3.0 * SB_M_PER_MM;
}
static void m_rb_below_rp(sb_design *d)
{
    d->geom.R_b = 3.0 * SB_M_PER_MM;
}
static void m_scoop_past_base(sb_design *d)
{
    d->geom.xi_ls = 40.0 * SB_M_PER_MM;
}
static void m_scoop_flat(sb_design *d)
{
    d->geom.delta_s = 0.0;
}
static void m_neg_length(sb_design *d)
{
    d->geom.L = -1.0 * SB_M_PER_MM;
}
static void m_sector_zero(sb_design *d)
{
    d->geom.sector = 0.0;
}
static void m_density_nan(sb_design *d)
{
    d->geom.density = NAN;
}
static void m_cav_before_foot(sb_design *d)
{
    d->geom.xi_c = 20.0 * SB_M_PER_MM;
}
static void m_cav_past_base(sb_design *d)
{
    d->geom.cav_l = 24.0 * SB_M_PER_MM;
}
static void m_cav_through_wall(sb_design *d)
{
    d->geom.cav_h = 8.5 * SB_M_PER_MM;
}
static void m_cav_neg(sb_design *d)
{
    d->geom.cav_h = -1.0 * SB_M_PER_MM;
}
static void m_chamfer_too_high(sb_design *d)
{
    d->geom.chamfer_height = 4.0 * SB_M_PER_MM;
}
static void m_inner_chamfer_too_long(sb_design *d)
{
    d->geom.chamfer_side = SB_CHAMFER_INNER;
    d->geom.chamfer_angle = 10.0 * SB_RAD_PER_DEG; /* 3.5 mm / tan 10 deg = 19.8 mm > 14 mm */
}
static void m_web_above_one(sb_design *d)
{
    d->geom.web_fraction = 1.5;
}
static void m_petal_mass_neg(sb_design *d)
{
    d->mass.petal_mass = -0.01;
}
static void m_explicit_zero_mass(sb_design *d)
{
    d->mass.has_explicit = 1;
    d->mass.Iyy = 1e-6;
}

/* A non-physical design is refused naming the field and what is allowed: a field out of its
 * own range by the design's key table (sb_design_validate, which every run applies), a
 * relation between fields, a geometric margin, by the table's check and by sb_petal_build
 * alike (the section's builder tests the margins only: the fields' ranges are the table's). */
static void test_non_physical_designs_rejected_naming_the_field(void **state)
{
    (void)state;
    const bad_case cases[] = {
        {"r_s at the bore", "geometry.scoop.radius_mm", m_rs_at_bore, 1},
        {"r_s below r_p", "geometry.scoop.radius_mm", m_rs_below_rp, 1},
        {"bore below projectile", "geometry.bore_radius_mm", m_rb_below_rp, 1},
        {"scoop foot past the base", "geometry.scoop.position_mm", m_scoop_past_base, 1},
        {"flat scoop", "geometry.scoop.angle_deg", m_scoop_flat, 0},
        {"negative length", "geometry.petal_length_mm", m_neg_length, 0},
        {"zero sector", "geometry.sector_angle_deg", m_sector_zero, 0},
        {"NaN density", "geometry.density_kg_m3", m_density_nan, 0},
        {"cavity ahead of the inner face", "geometry.cavity.start_mm", m_cav_before_foot, 1},
        {"cavity past the base", "geometry.cavity.length_mm", m_cav_past_base, 1},
        {"cavity through the wall", "geometry.cavity.amplitude_mm", m_cav_through_wall, 1},
        {"negative cavity", "geometry.cavity.amplitude_mm", m_cav_neg, 0},
        {"chamfer above the ring", "geometry.ring.chamfer_height_mm", m_chamfer_too_high, 1},
        {"inner chamfer longer than the ring", "geometry.ring.chamfer_angle_deg",
         m_inner_chamfer_too_long, 1},
        {"web fraction above 1", "geometry.ring.web_fraction", m_web_above_one, 0},
        {"negative petal mass", "mass.petal_mass_kg", m_petal_mass_neg, 0},
        {"explicit zero mass", "mass.explicit.mass_kg", m_explicit_zero_mass, 0},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        sb_design d, full;
        lift_hole(&d);
        cases[i].mutate(&d);
        /* the hand-built section in a design whose flight and run settings are valid */
        sb_design_defaults(&full);
        full.geom = d.geom;
        full.mass = d.mass;
        char err[512] = "";
        int rc = sb_design_validate(&full, err, sizeof err);
        if (rc != SB_ERR_INPUT || !strstr(err, cases[i].field) || !strstr(err, "allowed")) {
            print_error("%s: validate rc %d, message \"%s\" (want field %s and the allowed "
                        "range)\n",
                        cases[i].what, rc, err, cases[i].field);
            fail();
        }
        if (!cases[i].margin) continue;
        sb_petal p;
        rc = sb_petal_build(&d, &p, err, sizeof err);
        if (rc != SB_ERR_INPUT || !strstr(err, cases[i].field) || !strstr(err, "allowed")) {
            print_error("%s: build rc %d, message \"%s\" (want field %s and the allowed range)\n",
                        cases[i].what, rc, err, cases[i].field);
            fail();
        }
    }
}

static void test_design_defaults_build_the_reference_conventional_petal(void **state)
{
    (void)state;
    sb_design dd, dh;
    sb_design_defaults(&dd);
    conventional(&dh);
    sb_petal pd, ph;
    build_ok(&dd, &pd);
    build_ok(&dh, &ph);
    assert_props(&pd.mp, &ph.mp, TOL_EXACT);
    assert_int_equal(pd.nfaces, ph.nfaces);
}

static void test_builds_are_independent_reentrant(void **state)
{
    (void)state;
    sb_design a, b;
    lift_hole(&a);
    conventional(&b);
    sb_petal pa1, pb, pa2;
    build_ok(&a, &pa1);
    build_ok(&b, &pb);
    build_ok(&a, &pa2);
    assert_memory_equal(&pa1.mp, &pa2.mp, sizeof pa1.mp);
    assert_int_equal(pa1.nfaces, pa2.nfaces);
}

/* ---- one test of what can be built: sb_petal_margins, sb_petal_build, sb_design_validate ---- */

/* The margins of the reference lift-hole petal, from their definitions (geometry.h). */
static void test_margins_are_the_relations_of_the_section_in_mm(void **state)
{
    (void)state;
    sb_design d;
    lift_hole(&d);
    const sb_geometry *g = &d.geom;
    sb_margins ms;
    assert_int_equal(sb_petal_margins(&d, &ms), 0);
    assert_int_equal(ms.first_unmet, -1);
    double xi_a = scoop_foot(g) / SB_M_PER_MM, l_ch = 3.5 / tan(25.0 * SB_RAD_PER_DEG);
    const struct {
        sb_margin_id id;
        const char *name, *key;
        double want;
    } want[] = {
        {SB_MARGIN_BORE, "bore_mm", "geometry.bore_radius_mm", 8.5},
        {SB_MARGIN_SCOOP_POSITION, "scoop_position_mm", "geometry.scoop.position_mm", 14.0},
        {SB_MARGIN_SCOOP_RADIUS, "scoop_radius_mm", "geometry.scoop.radius_mm", 5.0},
        {SB_MARGIN_SCOOP_TOP, "scoop_top_mm", "geometry.scoop.radius_mm", 3.5},
        {SB_MARGIN_INNER_FACE, "inner_face_mm", "geometry.scoop.position_mm", 45.0 - xi_a},
        {SB_MARGIN_FRONT_FACE, "front_face_mm", "geometry.ring.chamfer_height_mm", 0.0},
        {SB_MARGIN_CHAMFER_LENGTH, "chamfer_length_mm", "geometry.ring.chamfer_angle_deg",
         14.0 - l_ch},
        {SB_MARGIN_CAVITY_FRONT, "cavity_front_mm", "geometry.cavity.start_mm", 21.5 - xi_a},
        {SB_MARGIN_CAVITY_REAR, "cavity_rear_mm", "geometry.cavity.length_mm", 45.0 - 33.5},
        {SB_MARGIN_CAVITY_WALL, "cavity_wall_mm", "geometry.cavity.amplitude_mm", 5.5},
    };
    assert_int_equal(sizeof want / sizeof want[0], SB_NMARGINS);
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
        const sb_margin *m = &ms.m[want[i].id];
        assert_string_equal(m->name, want[i].name);
        assert_string_equal(m->key, want[i].key);
        assert_true(m->active && m->met);
        if (!(fabs(m->value - want[i].want) < 1e-12)) {
            print_error("%s: %.17g, want %.17g\n", m->name, m->value, want[i].want);
            fail();
        }
    }
    /* a blunt petal has no chamfer margin, a petal without a cavity no cavity margins */
    conventional(&d);
    assert_int_equal(sb_petal_margins(&d, &ms), 0);
    assert_false(ms.m[SB_MARGIN_CHAMFER_LENGTH].active);
    assert_false(ms.m[SB_MARGIN_CAVITY_WALL].active);
    assert_string_equal(ms.m[SB_MARGIN_FRONT_FACE].key, "geometry.scoop.radius_mm");
    /* continuous: a cavity 0.1 mm deeper than the wall is -0.1 mm, and the wall itself (0) is
     * not met: a wall must keep some thickness */
    lift_hole(&d);
    d.geom.cav_h = 8.6 * SB_M_PER_MM;
    assert_int_equal(sb_petal_margins(&d, &ms), 1);
    assert_int_equal(ms.first_unmet, SB_MARGIN_CAVITY_WALL);
    assert_true(fabs(ms.m[SB_MARGIN_CAVITY_WALL].value + 0.1) < 1e-12);
    d.geom.cav_h = d.geom.R_b - d.geom.r_p;
    assert_int_equal(sb_petal_margins(&d, &ms), 1);
    char msg[512];
    sb_margin_message(&d, &ms, SB_MARGIN_CAVITY_WALL, msg, sizeof msg);
    assert_non_null(strstr(msg, "the cavity is deeper than the wall: 8.5 mm >= "));
    assert_non_null(strstr(msg, "(allowed: [0, 8.5))"));
}

/* An outer ring chamfer longer than the ring (the chamfer would run past the scoop's top) is
 * refused like an inner one, by the builder and by validation, at the chamfer's angle. */
static void test_ring_chamfer_longer_than_the_ring_is_refused_on_either_side(void **state)
{
    (void)state;
    for (int side = 0; side < 2; side++) {
        sb_design d;
        lift(&d);
        d.geom.chamfer_side = side ? SB_CHAMFER_INNER : SB_CHAMFER_OUTER;
        d.geom.xi_ls = 5.0 * SB_M_PER_MM; /* the 3.5 mm, 25 deg chamfer is 7.5 mm long */
        sb_margins ms;
        assert_int_equal(sb_petal_margins(&d, &ms), 1);
        assert_int_equal(ms.first_unmet, SB_MARGIN_CHAMFER_LENGTH);
        assert_true(fabs(ms.m[SB_MARGIN_CHAMFER_LENGTH].value -
                         (5.0 - 3.5 / tan(25 * SB_RAD_PER_DEG))) < 1e-12);
        sb_petal p;
        char err[512] = "";
        assert_int_equal(sb_petal_build(&d, &p, err, sizeof err), SB_ERR_INPUT);
        assert_non_null(strstr(err, "geometry.ring.chamfer_angle_deg: 25 deg makes the"));
        assert_non_null(strstr(err, "longer than the ring"));
        /* a steeper chamfer fits */
        d.geom.chamfer_angle = 40.0 * SB_RAD_PER_DEG;
        build_ok(&d, &p);
    }
}

/* the project's generator (core/util.h: splitmix64) */
static double uniform(uint64_t *s, double lo, double hi)
{
    return lo + (hi - lo) * sb_rng_uniform(s);
}

/* A random design: every field in its own range (the design file's key table: lengths > 0,
 * angles in (0, 90), web fraction in [0, 1]...), the relations between fields free, so that
 * every margin fails in some draws; some draws sit exactly on a limit (a full-height chamfer,
 * a cavity starting at the scoop's foot, a cavity as deep as the wall, no ring). */
static void random_design(uint64_t *s, sb_design *d)
{
    sb_design_defaults(d); /* valid flight, model and run settings */
    snprintf(d->name, sizeof d->name, "random");
    sb_geometry *g = &d->geom;
    g->r_p = uniform(s, 2, 8) * SB_M_PER_MM;
    g->R_b = uniform(s, 3, 16) * SB_M_PER_MM;
    g->L = uniform(s, 10, 60) * SB_M_PER_MM;
    g->sector = uniform(s, 30, 180) * SB_RAD_PER_DEG;
    g->density = uniform(s, 1000, 9000);
    g->leading_edge = sb_rng_next(s) & 1 ? SB_LE_RING : SB_LE_BLUNT;
    g->xi_ls = sb_rng_next(s) % 5 == 0 ? 0.0 : uniform(s, 0, 30) * SB_M_PER_MM;
    g->r_s = uniform(s, 1, 17) * SB_M_PER_MM;
    g->delta_s = uniform(s, 5, 85) * SB_RAD_PER_DEG;
    g->chamfer_angle = uniform(s, 5, 85) * SB_RAD_PER_DEG;
    g->chamfer_side = sb_rng_next(s) & 1 ? SB_CHAMFER_INNER : SB_CHAMFER_OUTER;
    switch (sb_rng_next(s) % 4) {
    case 0:
        g->chamfer_height = 0.0;
        break;
    case 1:
        g->chamfer_height = fabs(g->R_b - g->r_s); /* the full ring height */
        break;
    default:
        g->chamfer_height = uniform(s, 0, 6) * SB_M_PER_MM;
    }
    g->web_fraction = uniform(s, 0, 1);
    g->has_cavity = (int)(sb_rng_next(s) & 1);
    g->xi_c = sb_rng_next(s) % 6 == 0 ? fabs(scoop_foot(g)) : uniform(s, 0, 50) * SB_M_PER_MM;
    g->cav_l = uniform(s, 0.5, 30) * SB_M_PER_MM;
    switch (sb_rng_next(s) % 6) {
    case 0:
        g->cav_h = 0.0;
        break;
    case 1:
        g->cav_h = fabs(g->R_b - g->r_p); /* exactly the wall: not inside it */
        break;
    default:
        g->cav_h = uniform(s, 0, 10) * SB_M_PER_MM;
    }
    g->cav_pressurised = (int)(sb_rng_next(s) & 1);
}

/* sb_design_validate OK <=> every margin of sb_petal_margins met <=> sb_petal_build OK, and a
 * refusal names the key of the first margin not met, in both messages. */
static void test_validate_margins_and_build_agree_on_random_designs(void **state)
{
    (void)state;
    enum { NDESIGNS = 20000 };
    uint64_t seed = UINT64_C(0x5AB07F3A51B1E);
    int buildable = 0, first[SB_NMARGINS] = {0};
    for (int k = 0; k < NDESIGNS; k++) {
        sb_design d;
        random_design(&seed, &d);
        sb_margins ms;
        char verr[1024] = "", berr[512] = "";
        int unmet = sb_petal_margins(&d, &ms);
        int valid = sb_design_validate(&d, verr, sizeof verr) == SB_OK;
        sb_petal p;
        int built = sb_petal_build(&d, &p, berr, sizeof berr) == SB_OK;
        if (valid != (unmet == 0) || built != (unmet == 0)) {
            print_error("design %d: validate %d (%s), %d margins not met (first %s = %.17g), "
                        "build %d (%s)\n",
                        k, valid, verr, unmet, unmet ? ms.m[ms.first_unmet].name : "-",
                        unmet ? ms.m[ms.first_unmet].value : 0.0, built, berr);
            sb_design_write(&d, stderr, berr, sizeof berr);
            fail();
        }
        if (unmet) {
            const sb_margin *m = &ms.m[ms.first_unmet];
            first[ms.first_unmet]++;
            if (!strstr(verr, m->key) || !strstr(berr, m->key) || !strstr(berr, "allowed")) {
                print_error("design %d: %s not named: validate '%s', build '%s'\n", k, m->key, verr,
                            berr);
                fail();
            }
        } else {
            buildable++;
            assert_true(p.mp.mass > 0.0 && p.mp.volume > 0.0);
        }
    }
    print_message("random designs: %d of %d buildable; first margin broken:", buildable,
                  (int)NDESIGNS);
    for (int i = 0; i < SB_NMARGINS; i++)
        print_message(" %d", first[i]);
    print_message("\n");
    /* both outcomes are common, and every margin is the first one broken in some draws
     * (scoop_position_mm only through its range: xi_ls < 0 is not drawn) */
    assert_true(buildable > NDESIGNS / 20 && buildable < NDESIGNS - NDESIGNS / 20);
    for (int i = 0; i < SB_NMARGINS; i++) {
        if (i == SB_MARGIN_SCOOP_POSITION) continue;
        if (first[i] == 0) {
            print_error("margin %d never the first one broken\n", i);
            fail();
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_polygon_rectangle_matches_annular_sector_closed_form),
        cmocka_unit_test(test_polygon_triangle_matches_barycentric_formula_from_any_start_vertex),
        cmocka_unit_test(test_section_massprops_rejects_counterclockwise_and_bad_density),
        cmocka_unit_test(test_conventional_reference_equals_rectangle_minus_scoop_triangle),
        cmocka_unit_test(test_lift_reference_equals_its_decomposition_with_web_at_fraction),
        cmocka_unit_test(test_lift_partial_outer_chamfer_keeps_exposed_front_face),
        cmocka_unit_test(test_inner_chamfer_outline_faces_and_mass),
        cmocka_unit_test(test_cavity_volume_and_moments_match_closed_form),
        cmocka_unit_test(test_cavity_splits_inner_face_and_copies_fields),
        cmocka_unit_test(test_cavity_reaching_the_base_drops_the_rear_inner_face),
        cmocka_unit_test(test_petal_mass_scales_density_keeps_cg_and_radius_of_gyration),
        cmocka_unit_test(test_explicit_mass_properties_override_computed_ones),
        cmocka_unit_test(test_mass_versus_ring_length_follows_web_fraction),
        cmocka_unit_test(test_conventional_faces_points_and_inner_face),
        cmocka_unit_test(test_lift_faces_of_every_kind_and_front_contact_at_web_foot),
        cmocka_unit_test(test_face_normals_unit_outward_and_outline_closed),
        cmocka_unit_test(test_non_physical_designs_rejected_naming_the_field),
        cmocka_unit_test(test_design_defaults_build_the_reference_conventional_petal),
        cmocka_unit_test(test_builds_are_independent_reentrant),
        cmocka_unit_test(test_margins_are_the_relations_of_the_section_in_mm),
        cmocka_unit_test(test_ring_chamfer_longer_than_the_ring_is_refused_on_either_side),
        cmocka_unit_test(test_validate_margins_and_build_agree_on_random_designs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
