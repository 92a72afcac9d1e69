/* test_closed_surface.c: far from the projectile the loads are those of the petal's closed
 * surface (docs/model.md sections 10.4 and 10.9, "Closed surface"). At 10 L from the dart
 * (CG at x = 0, z = r_cg + 10 L, L the petal length), at rest in frame F, the revised model
 * treats every face of the petal as an exposed face at its local incidence (the weights of
 * 10.2-10.4 saturated: the gap model off, the chamber faces exposed, the side faces fully
 * exposed). This test builds an independent 3-D panel model of that surface from the public
 * geometry (sb_petal: the outline vxi/vr, the sector half-angle, the cavity) and the public gas
 * dynamics (gasdyn.h), and compares it with sb_aero_loads over one full turn, theta 0..360 deg:
 *   (i)  the net work of the pitching moment over the turn, W = int M_y dtheta, model against
 *        panels: |W_model - W_panel| <= 1 % of int |M_panel| dtheta;
 *   (ii) the broadside drag coefficient C_D(90 deg) = -F_x / (q_inf pi R_b^2) within 2 %.
 * It prints beside them the agreement of F_x, F_z, M_y over the turn and the broadside C_D of
 * modified Newtonian (C_p = C_p,max sin^2 delta) on the same panels, for the docs. The panel
 * code is checked on its own first: a uniform pressure on the closed surface gives no force and
 * no moment, the enclosed volume is the petal's, and Newtonian loads on a cylinder segment, an
 * annulus and a flat plate match their closed forms.
 *
 * The surface (section coordinates xi rearward, r radial; a point (xi, r cos phi, r sin phi) in
 * (xi, z, y) axes, phi in [-zeta, zeta]):
 *   - the section outline p->vxi/vr (clockwise; the outward normal of an edge P1 -> P2 is
 *     (-(r2 - r1), xi2 - xi1) / length) revolved over the sector. The outline runs straight
 *     along the inner face r = r_p through the cavity ("less the cavity" in geometry.h is the
 *     mass properties'), so with p->has_cavity the piece xi_c..xi_c + l of the inner face is
 *     replaced by the sinusoid r = r_p + h sin(pi (xi - xi_c) / l), as NCAV chords;
 *   - the two planar radial side faces at phi = +-zeta: the section (less the cavity), outward
 *     normals (0, -sin zeta, +-cos zeta);
 *   - for a lift petal (leading_edge ring, web_fraction f > 0) the web under the ring, the
 *     rectangle 0..xi_ls x r_p..r_s (src/physics/geometry.c): its front face (xi = 0, normal
 *     -xi) and foot (r = r_p, normal -r), revolved, each loaded at f times the exposed law
 *     (a porous appendage).
 * A revolved chord is cut into NPHI azimuthal strips; a strip carries the face law at the
 * incidence of its mid-azimuth normal, and its area vector and first moments are integrated
 * exactly (so a uniform pressure on the closed surface balances to rounding). A straight edge
 * is not cut along its length: at rest the wind is uniform and the edge's normal constant, so
 * the pressure is uniform along it and the exact integrals over the whole edge are those of any
 * subdivision. For the same reason a planar side face carries one pressure and is one panel.
 * The pressure is symmetric in phi (no sideslip), so each strip is paired with its mirror.
 *
 * Face law (absolute pressure, every panel): sin(delta) = -(n . w), w the unit vector of the
 * air's motion relative to the petal (at rest and pitch theta: w = (cos theta, sin theta, 0) in
 * (xi, z, y), as sbi_faces_relative_wind gives); delta <= 0: p_inf; 0 < delta < theta_max - D
 * (D = 2 deg): the weak oblique shock; theta_max - D <= delta < theta_max: a cubic Hermite in
 * delta matching the wedge's value and slope at theta_max - D and the Newtonian-type blend's at
 * theta_max; delta >= theta_max: p_w + (p02 - p_w) (sin^2 delta - sin^2 theta_max) /
 * (1 - sin^2 theta_max) (docs/model.md section 3, exposed faces, and 10.6). Loads are of the
 * gauge pressure; M_y about the CG, nose-up positive, M_y = sum F_z (xi_cg - xi) +
 * F_xi (z - r_cg); frame F as src/physics/aero.c: F_xb = -F_xi, F_zb = F_z,
 * F_x = F_xb cos theta - F_zb sin theta, F_z = F_xb sin theta + F_zb cos theta.
 * Under the sanitizers (SABOT_SANITIZED) the turn and the strips are thinned 5x. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sabot/aero.h"
#include "sabot/design.h"
#include "sabot/gasdyn.h"
#include "sabot/geometry.h"
#include "sabot/kernel.h"

#include "kernel_testutil.h"

#define DEG (M_PI / 180.0)

#define FAR_LENGTHS 10.0 /* the CG's height above r_cg, in petal lengths */
#define NPHI_HALF 100    /* azimuthal strips over [0, zeta] (200 over the sector) */
#define NCAV 64          /* chords of the cavity's sinusoid */
#define NTURN 721        /* poses over the turn, 0.5 deg apart */
#define BAND (2.0 * DEG) /* the exposed law's Hermite band below theta_max */
#define TOL_WORK 0.01    /* (i): |W_model - W_panel| / int |M_panel| */
#define TOL_CD 0.02      /* (ii): C_D(90 deg), relative */
#define TOL_CLOSED 1e-12 /* a uniform pressure on the closed surface: no load */
#define THIN 5           /* thinning under the sanitizers */

/* ---- the face law ---- */

typedef enum { LAW_EXPOSED = 0, LAW_NEWTONIAN, LAW_UNIFORM } law_kind;

typedef struct law {
    double M, gamma, p_inf;
    double tm;     /* theta_max(M) */
    double d0;     /* tm - BAND, the band's start */
    double p0, s0; /* the wedge's pressure and slope dp/ddelta at d0 */
    double pw, s1; /* the wedge pressure at tm and the Newtonian blend's slope there */
    double p02;    /* pitot pressure */
} law;

/* Weak oblique-shock pressure at deflection delta (0 < delta < tm). */
static double wedge_pressure(const law *lw, double delta)
{
    sb_oblique_shock os;
    int rc = sb_gas_oblique_shock(lw->M, delta, lw->gamma, 0, &os);
    if (rc != SB_OK) {
        print_error("oblique shock at M %g, %g deg: status %d\n", lw->M, delta / DEG, rc);
        fail();
    }
    return lw->p_inf * os.p2_p1;
}

static void law_init(law *lw, double M, double gamma, double p_inf)
{
    lw->M = M;
    lw->gamma = gamma;
    lw->p_inf = p_inf;
    double beta_max, pitot;
    assert_int_equal(sb_gas_theta_max(M, gamma, &lw->tm, &beta_max), SB_OK);
    assert_int_equal(sb_gas_pitot_ratio(M, gamma, &pitot), SB_OK);
    lw->p02 = p_inf * pitot;
    /* the wedge pressure at theta_max: the normal shock on the wave's normal Mach number */
    sb_normal_shock ns;
    assert_int_equal(sb_gas_normal_shock(M * sin(beta_max), gamma, &ns), SB_OK);
    lw->pw = p_inf * ns.p2_p1;
    double s2 = sin(lw->tm) * sin(lw->tm);
    lw->s1 = (lw->p02 - lw->pw) * sin(2.0 * lw->tm) / (1.0 - s2);
    lw->d0 = lw->tm - BAND;
    lw->p0 = wedge_pressure(lw, lw->d0);
    /* the wedge's slope at d0: fourth-order central difference */
    double h = 1e-4;
    lw->s0 = (-wedge_pressure(lw, lw->d0 + 2 * h) + 8 * wedge_pressure(lw, lw->d0 + h) -
              8 * wedge_pressure(lw, lw->d0 - h) + wedge_pressure(lw, lw->d0 - 2 * h)) /
             (12 * h);
}

/* Absolute pressure on a face at incidence sin(delta) = sd. */
static double law_pressure(const law *lw, law_kind kind, double sd)
{
    if (kind == LAW_UNIFORM) return lw->p_inf + 1.0;
    if (!(sd > 0.0)) return lw->p_inf;
    double delta = asin(fmin(1.0, sd));
    if (kind == LAW_NEWTONIAN) return lw->p_inf + (lw->p02 - lw->p_inf) * sd * sd;
    if (delta < lw->d0) return wedge_pressure(lw, delta);
    if (delta < lw->tm) {
        double D = lw->tm - lw->d0, t = (delta - lw->d0) / D;
        double h00 = (2 * t - 3) * t * t + 1, h10 = ((t - 2) * t + 1) * t;
        double h01 = (3 - 2 * t) * t * t, h11 = (t - 1) * t * t;
        return h00 * lw->p0 + h10 * D * lw->s0 + h01 * lw->pw + h11 * D * lw->s1;
    }
    double s2m = sin(lw->tm) * sin(lw->tm);
    return lw->pw + (lw->p02 - lw->pw) * (sd * sd - s2m) / (1.0 - s2m);
}

/* ---- the panels ---- */

typedef struct panel {
    double n_xi, n_z; /* the normal's axial and z components at the panel's mid-azimuth */
    double A_xi, A_z; /* int n_xi dA, int n_z dA (the panel and its mirror) */
    double Mu;        /* int [n_z (xi_cg - xi) + n_xi (z - r_cg)] dA: -M_y per unit pressure */
    double weight;    /* 1, or the web fraction */
    int closed;       /* part of the closed surface (not the web) */
} panel;

typedef struct panels {
    panel *v;
    int n, cap;
    double xi_cg, r_cg, zeta;
    int nphi; /* strips over [0, zeta] */
} panels;

static panel *panels_new(panels *ps)
{
    if (ps->n == ps->cap) {
        ps->cap = ps->cap ? 2 * ps->cap : 1024;
        ps->v = realloc(ps->v, (size_t)ps->cap * sizeof *ps->v);
        assert_non_null(ps->v);
    }
    return &ps->v[ps->n++];
}

/* The chord (xi1, r1) -> (xi2, r2) revolved over [-zeta, zeta]: nphi strips over [0, zeta],
 * each paired with its mirror. Exact integrals over a strip [pa, pb] (s in [0, 1] along the
 * chord, dA = r len ds dphi, outward normal (-dr, dxi cos phi, dxi sin phi) / len):
 *   int n_xi dA = -dr (pb - pa) Ir,  int n_z dA = dxi (sin pb - sin pa) Ir,
 *   int n_z xi dA = dxi (sin pb - sin pa) Ixr,  int n_xi z dA = -dr (sin pb - sin pa) Irr,
 * with Ir = int r ds, Irr = int r^2 ds, Ixr = int xi r ds. */
static void panels_add_chord(panels *ps, double xi1, double r1, double xi2, double r2,
                             double weight, int closed)
{
    double dxi = xi2 - xi1, dr = r2 - r1, len = hypot(dxi, dr);
    if (!(len > 0.0)) return;
    double Ir = 0.5 * (r1 + r2);
    double Irr = (r1 * r1 + r1 * r2 + r2 * r2) / 3.0;
    double Ixr = (2 * xi1 * r1 + xi1 * r2 + xi2 * r1 + 2 * xi2 * r2) / 6.0;
    for (int k = 0; k < ps->nphi; k++) {
        double pa = ps->zeta * k / ps->nphi, pb = ps->zeta * (k + 1) / ps->nphi;
        double dphi = pb - pa, dsin = sin(pb) - sin(pa), pc = 0.5 * (pa + pb);
        panel *q = panels_new(ps);
        q->n_xi = -dr / len;
        q->n_z = dxi / len * cos(pc);
        q->A_xi = 2.0 * (-dr * dphi * Ir);
        q->A_z = 2.0 * (dxi * dsin * Ir);
        double Mz_xi = 2.0 * (dxi * dsin * Ixr), Mxi_z = 2.0 * (-dr * dsin * Irr);
        q->Mu = ps->xi_cg * q->A_z - Mz_xi + Mxi_z - ps->r_cg * q->A_xi;
        q->weight = weight;
        q->closed = closed;
    }
}

/* The two planar side faces of a section polygon (xi[], r[], n vertices, clockwise): outward
 * normals (0, -sin zeta, +-cos zeta); area A_s and first moment S_xi = int xi dA by the
 * shoelace formula. */
static void panels_add_sides(panels *ps, const double *xi, const double *r, int n)
{
    double A = 0.0, Sx = 0.0;
    for (int i = 0; i < n; i++) {
        int j = (i + 1) % n;
        double cr = xi[i] * r[j] - xi[j] * r[i];
        A += 0.5 * cr;
        Sx += (xi[i] + xi[j]) * cr / 6.0;
    }
    if (A < 0.0) { /* clockwise */
        A = -A;
        Sx = -Sx;
    }
    double sz = sin(ps->zeta);
    panel *q = panels_new(ps);
    q->n_xi = 0.0;
    q->n_z = -sz;
    q->A_xi = 0.0;
    q->A_z = -2.0 * sz * A;
    q->Mu = -2.0 * sz * (ps->xi_cg * A - Sx); /* int n_xi (z - r_cg) dA = 0 */
    q->weight = 1.0;
    q->closed = 1;
}

typedef struct surface {
    panels ps;
    double *sxi, *sr; /* the section polygon with the cavity's chords (for the side faces) */
    int ns;
    double area_total; /* sum of |area vector| of the closed surface's panels */
} surface;

/* The closed surface of petal p (and its web, from the design's ring and web fraction). */
static void surface_build(surface *s, const sb_design *d, const sb_petal *p, int nphi)
{
    memset(s, 0, sizeof *s);
    s->ps.xi_cg = p->mp.xi_cg;
    s->ps.r_cg = p->mp.r_cg;
    s->ps.zeta = p->zeta;
    s->ps.nphi = nphi;
    int cap = p->nverts + NCAV + 4;
    s->sxi = malloc((size_t)cap * sizeof *s->sxi);
    s->sr = malloc((size_t)cap * sizeof *s->sr);
    assert_non_null(s->sxi);
    assert_non_null(s->sr);
    int cavity_done = 0;
    double xa = p->xi_c + p->cav_l, xb = p->xi_c, tol = 1e-12;
    for (int k = 0; k < p->nverts; k++) {
        int j = (k + 1) % p->nverts;
        double xi1 = p->vxi[k], r1 = p->vr[k], xi2 = p->vxi[j], r2 = p->vr[j];
        s->sxi[s->ns] = xi1;
        s->sr[s->ns++] = r1;
        /* the inner face runs rearmost first (clockwise); the cavity lies on it */
        int on_inner = fabs(r1 - p->r_p) < tol && fabs(r2 - p->r_p) < tol && xi1 >= xa - tol &&
                       xi2 <= xb + tol;
        if (p->has_cavity && on_inner && !cavity_done) {
            cavity_done = 1;
            double px = xi1, pr = r1;
            for (int c = 0; c <= NCAV; c++) {
                double x = xa - p->cav_l * c / NCAV;
                double rr = p->r_p + p->cav_h * sin(M_PI * (x - p->xi_c) / p->cav_l);
                if (c == 0 || c == NCAV) rr = p->r_p;
                panels_add_chord(&s->ps, px, pr, x, rr, 1.0, 1);
                px = x;
                pr = rr;
                if (!(c == 0 && fabs(x - xi1) < tol) && !(c == NCAV && fabs(x - xi2) < tol)) {
                    s->sxi[s->ns] = x;
                    s->sr[s->ns++] = rr;
                }
            }
            panels_add_chord(&s->ps, px, pr, xi2, r2, 1.0, 1);
        } else {
            panels_add_chord(&s->ps, xi1, r1, xi2, r2, 1.0, 1);
        }
    }
    if (p->has_cavity && !cavity_done) {
        print_error("%s: no edge of the outline on r = r_p spans the cavity %g..%g mm\n", d->name,
                    xb * 1e3, xa * 1e3);
        fail();
    }
    panels_add_sides(&s->ps, s->sxi, s->sr, s->ns);
    const sb_geometry *g = &d->geom;
    if (g->leading_edge == SB_LE_RING && g->web_fraction > 0.0 && g->xi_ls > 0.0) {
        double f = g->web_fraction;
        panels_add_chord(&s->ps, 0.0, p->r_p, 0.0, g->r_s, f, 0);      /* front: normal -xi */
        panels_add_chord(&s->ps, g->xi_ls, p->r_p, 0.0, p->r_p, f, 0); /* foot: normal -r */
    }
    for (int i = 0; i < s->ps.n; i++)
        if (s->ps.v[i].closed) s->area_total += hypot(s->ps.v[i].A_xi, s->ps.v[i].A_z);
}

static void surface_free(surface *s)
{
    free(s->ps.v);
    free(s->sxi);
    free(s->sr);
}

/* Loads in section axes (F_xi rearward, F_z, M_y nose-up) of a law at pitch theta, at rest. */
typedef struct sect_loads {
    double F_xi, F_z, M;
} sect_loads;

static sect_loads panel_loads(const panels *ps, const law *lw, law_kind kind, double theta,
                              int closed_only)
{
    double wx = cos(theta), wz = sin(theta);
    sect_loads L = {0, 0, 0};
    for (int i = 0; i < ps->n; i++) {
        const panel *q = &ps->v[i];
        if (closed_only && !q->closed) continue;
        double sd = -(q->n_xi * wx + q->n_z * wz);
        double pg = (law_pressure(lw, kind, sd) - lw->p_inf) * q->weight;
        if (pg == 0.0) continue;
        L.F_xi += -pg * q->A_xi;
        L.F_z += -pg * q->A_z;
        L.M += -pg * q->Mu;
    }
    return L;
}

/* Frame F loads (F_x, F_z, M_y) from section axes at pitch theta. */
static void to_frame(const sect_loads *s, double theta, double out[3])
{
    double Fxb = -s->F_xi, Fzb = s->F_z, ct = cos(theta), st = sin(theta);
    out[0] = Fxb * ct - Fzb * st;
    out[1] = Fxb * st + Fzb * ct;
    out[2] = s->M;
}

static void build_design(const char *name, sb_design *d, sb_petal *p)
{
    char err[1024];
    load(name, d);
    if (sb_petal_build(d, p, err, sizeof err) != SB_OK) {
        print_error("%s: %s\n", name, err);
        fail();
    }
}

static int nphi_half(void)
{
    return sanitized() ? NPHI_HALF / THIN : NPHI_HALF;
}

static const char *const DESIGNS[] = {"conventional", "lift", "lift-hole", "hvp016"};
enum { NDESIGNS = sizeof DESIGNS / sizeof *DESIGNS };

/* ---- the panel code on its own ---- */

/* A uniform pressure on each design's closed surface: no force, no moment (to TOL_CLOSED of
 * p A and p A L); the volume it encloses (divergence theorem, V = int xi n_xi dA) is the
 * section's (sb_section_massprops less the cavity; the cavity's chords to 1e-4 of it). */
static void test_panel_surface_is_closed(void **st)
{
    (void)st;
    for (int k = 0; k < NDESIGNS; k++) {
        static sb_design d;
        static sb_petal p;
        build_design(DESIGNS[k], &d, &p);
        surface s;
        surface_build(&s, &d, &p, nphi_half());
        law lw;
        law_init(&lw, d.flight.mach, d.flight.gamma, d.flight.p_inf);
        sect_loads L = panel_loads(&s.ps, &lw, LAW_UNIFORM, 0.3, 1);
        double A = s.area_total, Lp = d.geom.L;
        print_message("closed surface %s: %d panels, area %.6g mm^2; uniform 1 Pa: F_xi %.3g N, "
                      "F_z %.3g N, M_y %.3g N m\n",
                      DESIGNS[k], s.ps.n, A * 1e6, L.F_xi, L.F_z, L.M);
        assert_true(fabs(L.F_xi) <= TOL_CLOSED * A);
        assert_true(fabs(L.F_z) <= TOL_CLOSED * A);
        assert_true(fabs(L.M) <= TOL_CLOSED * A * Lp);
        /* enclosed volume: int xi n_xi dA over the revolved chords (the side faces have
         * n_xi = 0), recomputed from the section polygon with the cavity's chords */
        double V = 0.0;
        for (int i = 0; i < s.ns; i++) {
            int j = (i + 1) % s.ns;
            double xi1 = s.sxi[i], r1 = s.sr[i], xi2 = s.sxi[j], r2 = s.sr[j];
            double Ixr = (2 * xi1 * r1 + xi1 * r2 + xi2 * r1 + 2 * xi2 * r2) / 6.0;
            V += -(r2 - r1) * 2.0 * p.zeta * Ixr;
        }
        sb_massprops mp;
        assert_int_equal(sb_section_massprops(&p, 1000.0, 0.0, 0, 0, 0, 0, &mp), SB_OK);
        double tol = p.has_cavity ? 1e-4 : 1e-12;
        print_message("closed surface %s: enclosed volume %.9g mm^3, section %.9g mm^3\n",
                      DESIGNS[k], V * 1e9, mp.volume * 1e9);
        assert_true(fabs(V - mp.volume) <= tol * mp.volume);
        surface_free(&s);
    }
}

/* Newtonian loads against closed forms (q_N = p02 - p_inf): an inner cylinder segment
 * (r = R, normal -r) broadside, F_z = q_N R L int cos^3 phi dphi = 2 q_N R L (sin zeta -
 * sin^3 zeta / 3), M_y = F_z (xi_cg - L/2); a front annulus (xi = 0, normal -xi) head-on,
 * F_xi = q_N zeta (r2^2 - r1^2); a rectangular side plate at pitch theta, incidence
 * sin(delta) = sin(zeta) sin(theta): F_z = 2 q_N sin^2(delta) sin(zeta) A. */
static void test_panel_newtonian_matches_closed_forms(void **st)
{
    (void)st;
    law lw;
    law_init(&lw, 3.0, 1.4, 101325.0);
    double qN = lw.p02 - lw.p_inf, zeta = 60 * DEG, R = 0.01, Lc = 0.04;
    panels ps = {NULL, 0, 0, 0.015, 0.012, zeta, nphi_half()};
    panels_add_chord(&ps, Lc, R, 0.0, R, 1.0, 1); /* rearmost first: normal -r */
    double th = 90 * DEG, out[3];
    sect_loads L = panel_loads(&ps, &lw, LAW_NEWTONIAN, th, 0);
    double Fz = 2.0 * qN * R * Lc * (sin(zeta) - pow(sin(zeta), 3) / 3.0);
    double tol = sanitized() ? 1e-3 : 1e-4; /* the strips' midpoint incidence: O(dphi^2) */
    print_message("Newtonian cylinder segment: F_z %.9g N (closed form %.9g), M_y %.9g N m "
                  "(%.9g)\n",
                  L.F_z, Fz, L.M, Fz * (ps.xi_cg - 0.5 * Lc));
    assert_true(fabs(L.F_z - Fz) <= tol * Fz);
    assert_true(fabs(L.M - Fz * (ps.xi_cg - 0.5 * Lc)) <= tol * fabs(Fz) * Lc);
    assert_true(fabs(L.F_xi) <= 1e-12 * Fz);
    to_frame(&L, th, out);
    assert_true(fabs(out[0] + L.F_z) <= 1e-9 * Fz); /* broadside: F_x = -F_zb */
    ps.n = 0;
    double r1 = 0.004, r2 = 0.009;
    panels_add_chord(&ps, 0.0, r1, 0.0, r2, 1.0, 1); /* upward: normal -xi */
    L = panel_loads(&ps, &lw, LAW_NEWTONIAN, 0.0, 0);
    double Fxi = qN * zeta * (r2 * r2 - r1 * r1);
    print_message("Newtonian annulus head-on: F_xi %.12g N (closed form %.12g)\n", L.F_xi, Fxi);
    assert_true(fabs(L.F_xi - Fxi) <= 1e-12 * Fxi);
    assert_true(fabs(L.F_z) <= 1e-12 * Fxi);
    ps.n = 0;
    const double rx[4] = {0.0, 0.0, 0.03, 0.03}, rr[4] = {0.004, 0.012, 0.012, 0.004};
    panels_add_sides(&ps, rx, rr, 4);
    for (int i = 1; i < 12; i++) {
        th = i * 15 * DEG;
        L = panel_loads(&ps, &lw, LAW_NEWTONIAN, th, 0);
        double sd = sin(zeta) * sin(th), A = 0.03 * 0.008;
        double want = sd > 0 ? 2.0 * qN * sd * sd * sin(zeta) * A : 0.0;
        assert_true(fabs(L.F_z - want) <= 1e-12 * qN * A);
        assert_true(fabs(L.M - want * (ps.xi_cg - 0.015)) <= 1e-12 * qN * A * 0.03);
    }
    free(ps.v);
}

/* The face law: continuous in value and slope at the band's ends (theta_max - 2 deg and
 * theta_max), p_inf leeward, p02 at 90 deg. */
static void test_panel_face_law_is_smooth(void **st)
{
    (void)st;
    const double Ms[3] = {1.5, 3.0, 7.5};
    for (int k = 0; k < 3; k++) {
        law lw;
        law_init(&lw, Ms[k], 1.4, 101325.0);
        double e = 1e-9, h = 1e-5;
        for (int j = 0; j < 2; j++) {
            double d = j ? lw.tm : lw.d0;
            double f[2][3]; /* [left, right][d -+ (e + i h)] */
            for (int i = 0; i < 3; i++) {
                f[0][i] = law_pressure(&lw, LAW_EXPOSED, sin(d - e - i * h));
                f[1][i] = law_pressure(&lw, LAW_EXPOSED, sin(d + e + i * h));
            }
            /* one-sided second-order slopes at the join, from either side */
            double sl = (3 * f[0][0] - 4 * f[0][1] + f[0][2]) / (2 * h);
            double sr = -(3 * f[1][0] - 4 * f[1][1] + f[1][2]) / (2 * h);
            double want = j ? lw.s1 : lw.s0;
            print_message("face law M %g at %s = %.4f deg: p %.9g | %.9g Pa, slope %.6g | %.6g "
                          "Pa/rad (joined at %.6g)\n",
                          Ms[k], j ? "theta_max" : "theta_max - 2 deg", d / DEG, f[0][0], f[1][0],
                          sl, sr, want);
            assert_true(fabs(f[1][0] - f[0][0]) <= 1e-9 * lw.p02 + 4 * e * fabs(want));
            assert_true(fabs(sl - want) <= 1e-4 * fabs(want));
            assert_true(fabs(sr - want) <= 1e-4 * fabs(want));
        }
        assert_true(law_pressure(&lw, LAW_EXPOSED, -0.3) == lw.p_inf);
        assert_true(fabs(law_pressure(&lw, LAW_EXPOSED, 1.0) - lw.p02) <= 1e-12 * lw.p02);
    }
}

/* ---- the model against the panels ---- */

static void check_design(const char *name, int *failures)
{
    static sb_design d;
    static sb_petal p;
    static sb_aero_ctx c;
    char err[1024];
    build_design(name, &d, &p);
    assert_int_equal(sb_aero_ctx_init(&c, &d, &p, err, sizeof err), SB_OK);
    surface s;
    surface_build(&s, &d, &p, nphi_half());
    law lw;
    law_init(&lw, d.flight.mach, d.flight.gamma, d.flight.p_inf);
    int n = sanitized() ? (NTURN - 1) / THIN + 1 : NTURN;
    double dth = 2.0 * M_PI / (n - 1);
    double W_m = 0.0, W_p = 0.0, I_p = 0.0, W_n = 0.0, prev_m = 0.0, prev_p = 0.0, prev_n = 0.0;
    double dmax[3] = {0, 0, 0}, lmax[3] = {0, 0, 0}, at90_m[3] = {0}, at90_p[3] = {0};
    int i90 = (n - 1) / 4;
    for (int i = 0; i < n; i++) {
        double th = i * dth;
        if (i == i90) th = 0.5 * M_PI;
        sb_pose pose = {0.0, p.mp.r_cg + FAR_LENGTHS * d.geom.L, th, 0.0, 0.0, 0.0};
        sb_aero_mode m;
        memset(&m, 0, sizeof m);
        sb_aero_classify(&c, &pose, NULL, &m);
        sb_loads l;
        assert_int_equal(sb_aero_loads(&c, &pose, &m, &l), SB_OK);
        double mod[3] = {l.Fx, l.Fz, l.My}, pan[3];
        sect_loads sl = panel_loads(&s.ps, &lw, LAW_EXPOSED, th, 0);
        to_frame(&sl, th, pan);
        double newt_M = panel_loads(&s.ps, &lw, LAW_NEWTONIAN, th, 0).M;
        for (int k = 0; k < 3; k++) {
            dmax[k] = fmax(dmax[k], fabs(mod[k] - pan[k]));
            lmax[k] = fmax(lmax[k], fabs(pan[k]));
        }
        if (i == i90)
            for (int k = 0; k < 3; k++) {
                at90_m[k] = mod[k];
                at90_p[k] = pan[k];
            }
        if (i > 0) {
            W_m += 0.5 * (prev_m + mod[2]) * dth;
            W_p += 0.5 * (prev_p + pan[2]) * dth;
            I_p += 0.5 * (fabs(prev_p) + fabs(pan[2])) * dth;
            W_n += 0.5 * (prev_n + newt_M) * dth;
        }
        prev_m = mod[2];
        prev_p = pan[2];
        prev_n = newt_M;
    }
    double q = 0.5 * d.flight.gamma * d.flight.p_inf * d.flight.mach * d.flight.mach;
    double Sref = M_PI * d.geom.R_b * d.geom.R_b;
    double cd_m = -at90_m[0] / (q * Sref), cd_p = -at90_p[0] / (q * Sref);
    sect_loads sn = panel_loads(&s.ps, &lw, LAW_NEWTONIAN, 0.5 * M_PI, 0);
    double newt[3];
    to_frame(&sn, 0.5 * M_PI, newt);
    double cd_n = -newt[0] / (q * Sref);
    /* the web's share (a lift petal's porous appendage at f times the law) */
    sect_loads sc = panel_loads(&s.ps, &lw, LAW_EXPOSED, 0.5 * M_PI, 1);
    double closed90[3];
    to_frame(&sc, 0.5 * M_PI, closed90);
    double cd_closed = -closed90[0] / (q * Sref);
    double work_err = fabs(W_m - W_p) / I_p, cd_err = fabs(cd_m - cd_p) / fabs(cd_p);
    print_message("closed surface %s: one turn at %g L, %d poses: net work model %.5g J, panels "
                  "%.5g J, int |M_panel| %.5g J: |dW| / int |M| = %.4g (allowed %.2g)\n",
                  name, FAR_LENGTHS, n, W_m, W_p, I_p, work_err, TOL_WORK);
    print_message("closed surface %s: C_D(90 deg) model %.4f, panels %.4f (model / panels %.4f, "
                  "allowed +-%.0f %%); modified Newtonian on the panels %.4f (panels / Newtonian "
                  "%.4f, model / Newtonian %.4f; Newtonian's net work over the turn %.5g J)\n",
                  name, cd_m, cd_p, cd_m / cd_p, 100 * TOL_CD, cd_n, cd_p / cd_n, cd_m / cd_n, W_n);
    if (cd_closed != cd_p)
        print_message("closed surface %s: the web's share of the panels' C_D(90 deg): %.4f "
                      "(%.2f %%)\n",
                      name, cd_p - cd_closed, 100 * (cd_p - cd_closed) / cd_p);
    print_message("closed surface %s: over the turn, max |model - panels| / max |panels|: F_x "
                  "%.4g (of %.4g N), F_z %.4g (of %.4g N), M_y %.4g (of %.4g N m); at 90 deg "
                  "F_z model %.4g / panels %.4g N, M_y %.4g / %.4g N m\n",
                  name, dmax[0] / lmax[0], lmax[0], dmax[1] / lmax[1], lmax[1], dmax[2] / lmax[2],
                  lmax[2], at90_m[1], at90_p[1], at90_m[2], at90_p[2]);
    if (!(work_err <= TOL_WORK)) {
        print_error("%s: net work over a turn %.5g J, panels %.5g J: off by %.4g of int |M| "
                    "(allowed %.2g)\n",
                    name, W_m, W_p, work_err, TOL_WORK);
        (*failures)++;
    }
    if (!(cd_err <= TOL_CD)) {
        print_error("%s: broadside C_D %.4f, panels %.4f: off by %.3g %% (allowed %.0f %%)\n", name,
                    cd_m, cd_p, 100 * cd_err, 100 * TOL_CD);
        (*failures)++;
    }
    surface_free(&s);
}

static void test_far_field_loads_match_closed_surface_panels(void **st)
{
    (void)st;
    int failures = 0;
    for (int k = 0; k < NDESIGNS; k++)
        check_design(DESIGNS[k], &failures);
    if (failures) {
        print_error("%d of %d far-field checks failed (listed above)\n", failures, 2 * NDESIGNS);
        fail();
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_panel_surface_is_closed),
        cmocka_unit_test(test_panel_newtonian_matches_closed_forms),
        cmocka_unit_test(test_panel_face_law_is_smooth),
        cmocka_unit_test(test_far_field_loads_match_closed_surface_panels),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
