/* geometry.c: the petal's meridian section (outline polygon, faces, contact points) built from
 * the design, and its mass properties (docs/model.md section 3). Depends on geometry.h, design.h,
 * sb_status.h and libm.
 *
 * Mass properties: the petal is the section revolved over phi in [-zeta, zeta], volume element
 * r dr dxi dphi, z = r cos(phi) in the plane of symmetry. For a region R of the section, with
 * M_ab = Int_R xi^a r^b dA:
 *   V = 2 zeta M_01,  Int xi dV = 2 zeta M_11,  Int z dV = 2 sin(zeta) M_02,
 *   Int xi^2 dV = 2 zeta M_21,  Int z^2 dV = (zeta + sin(2 zeta)/2) M_03.
 * Polygon moments by Green's theorem: for the clockwise outline,
 *   M_ab = closed-integral of xi^a r^(b+1)/(b+1) dxi,
 * each edge integrated with 3-point Gauss-Legendre, exact for the degree <= 4 edge integrands.
 * The cavity {xi_c <= xi <= xi_c + l, r_p <= r <= r_p + d(xi)} is integrated in xi by composite
 * 8-point Gauss-Legendre on 32 panels (error far below 1e-12 relative for the smooth sine),
 * with the r integral in closed form. No state outside the caller's structs: re-entrant. */
#include "sabot/geometry.h"

#include <math.h>

#define SB_PI 3.14159265358979323846

/* Two section points closer than this fraction of the petal's size are one point (a zero-length
 * edge is dropped); inputs that meet a limit within it (a full-height chamfer, a cavity that
 * starts at the inner face's front end) are taken as meeting it exactly. */
#define GEOM_REL_TOL 1e-12

#define M_TO_MM 1e3
#define RAD_TO_DEG (180.0 / SB_PI)

/* Cavity quadrature: composite Gauss-Legendre. */
#define CAV_PANELS 32
#define GL8_HALF 4
static const double gl8_x[GL8_HALF] = {0.183434642495649804950, 0.525532409916328985830,
                                       0.796666477413626739621, 0.960289856497536231661};
static const double gl8_w[GL8_HALF] = {0.362683783378361982949, 0.313706645877887287284,
                                       0.222381034453374470532, 0.101228536290376259222};

/* Edge quadrature: 3-point Gauss-Legendre on [0, 1]. */
#define GL3_N 3
static const double gl3_t[GL3_N] = {0.11270166537925831148, 0.5, 0.88729833462074168852};
static const double gl3_w[GL3_N] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};

/* Area moments M_ab = Int xi^a r^b dA of a region of the section. */
typedef struct moments {
    double m01, m11, m21, m02, m03;
} moments;

static void moments_axpy(moments *acc, double w, const moments *m)
{
    acc->m01 += w * m->m01;
    acc->m11 += w * m->m11;
    acc->m21 += w * m->m21;
    acc->m02 += w * m->m02;
    acc->m03 += w * m->m03;
}

/* Moments of a clockwise polygon (Green's theorem, exact per edge). */
static void polygon_moments(const double *vxi, const double *vr, int n, moments *out)
{
    *out = (moments){0};
    for (int i = 0; i < n; i++) {
        int j = (i + 1) % n;
        double dxi = vxi[j] - vxi[i], dr = vr[j] - vr[i];
        if (dxi == 0.0) continue; /* xi constant along the edge: no contribution */
        for (int k = 0; k < GL3_N; k++) {
            double xi = vxi[i] + gl3_t[k] * dxi, r = vr[i] + gl3_t[k] * dr;
            double w = gl3_w[k] * dxi, r2 = r * r;
            out->m01 += w * r2 / 2.0;
            out->m11 += w * xi * r2 / 2.0;
            out->m21 += w * xi * xi * r2 / 2.0;
            out->m02 += w * r2 * r / 3.0;
            out->m03 += w * r2 * r2 / 4.0;
        }
    }
}

/* Moments of the rectangle [xi1, xi2] x [r1, r2] (closed form). */
static void rectangle_moments(double xi1, double xi2, double r1, double r2, moments *out)
{
    double x1 = xi2 - xi1, x2 = (xi2 * xi2 - xi1 * xi1) / 2.0;
    double x3 = (xi2 * xi2 * xi2 - xi1 * xi1 * xi1) / 3.0;
    double y2 = (r2 * r2 - r1 * r1) / 2.0, y3 = (r2 * r2 * r2 - r1 * r1 * r1) / 3.0;
    double y4 = (r2 * r2 * r2 * r2 - r1 * r1 * r1 * r1) / 4.0;
    out->m01 = x1 * y2;
    out->m11 = x2 * y2;
    out->m21 = x3 * y2;
    out->m02 = x1 * y3;
    out->m03 = x1 * y4;
}

/* Moments of the cavity under the inner face r = r_p: depth d = h sin(pi (xi - xi_c)/l).
 * The r integrals Int_{r_p}^{r_p+d} r^b dr are expanded in d, which keeps them accurate where
 * the depth is small. */
static void cavity_moments(double r_p, double xi_c, double l, double h, moments *out)
{
    *out = (moments){0};
    double panel = l / CAV_PANELS;
    for (int k = 0; k < CAV_PANELS; k++) {
        double mid = xi_c + (k + 0.5) * panel, half = panel / 2.0;
        for (int q = 0; q < 2 * GL8_HALF; q++) {
            double x = q < GL8_HALF ? -gl8_x[q] : gl8_x[q - GL8_HALF];
            double w = half * gl8_w[q % GL8_HALF];
            double xi = mid + half * x;
            double d = h * sin(SB_PI * (xi - xi_c) / l);
            double i1 = d * (2.0 * r_p + d) / 2.0;                           /* r dr */
            double i2 = d * (3.0 * r_p * r_p + 3.0 * r_p * d + d * d) / 3.0; /* r^2 dr */
            double i3 =
                d * (4.0 * r_p * r_p * r_p + 6.0 * r_p * r_p * d + 4.0 * r_p * d * d + d * d * d) /
                4.0; /* r^3 dr */
            out->m01 += w * i1;
            out->m11 += w * xi * i1;
            out->m21 += w * xi * xi * i1;
            out->m02 += w * i2;
            out->m03 += w * i3;
        }
    }
}

/* Mass properties at a density from the area moments (sector half-angle zeta). Returns
 * SB_ERR_INPUT when the volume is not positive. */
static int massprops_from_moments(const moments *m, double zeta, double density, sb_massprops *mp)
{
    double V = 2.0 * zeta * m->m01;
    mp->volume = V;
    if (!(V > 0.0) || !isfinite(V)) return SB_ERR_INPUT;
    double Sxi = 2.0 * zeta * m->m11, Sz = 2.0 * sin(zeta) * m->m02;
    double Jxi = 2.0 * zeta * m->m21, Jz = (zeta + sin(2.0 * zeta) / 2.0) * m->m03;
    double xi_cg = Sxi / V, r_cg = Sz / V;
    /* I_yy about the CG: Int (xi - xi_cg)^2 dm + Int (z - r_cg)^2 dm */
    double Iyy_rho = (Jxi - Sxi * xi_cg) + (Jz - Sz * r_cg);
    mp->density = density;
    mp->mass = density * V;
    mp->xi_cg = xi_cg;
    mp->r_cg = r_cg;
    mp->Iyy = density * Iyy_rho;
    return SB_OK;
}

int sb_section_massprops(const sb_petal *p, double density, double web_fraction, double web_xi1,
                         double web_xi2, double web_r1, double web_r2, sb_massprops *mp)
{
    if (!(density > 0.0) || !isfinite(density) || p->nverts < 3) return SB_ERR_INPUT;
    moments tot, part;
    polygon_moments(p->vxi, p->vr, p->nverts, &tot);
    if (web_fraction > 0.0 && web_xi2 > web_xi1 && web_r2 > web_r1) {
        rectangle_moments(web_xi1, web_xi2, web_r1, web_r2, &part);
        moments_axpy(&tot, web_fraction, &part);
    }
    if (p->has_cavity && p->cav_h > 0.0 && p->cav_l > 0.0) {
        cavity_moments(p->r_p, p->xi_c, p->cav_l, p->cav_h, &part);
        moments_axpy(&tot, -1.0, &part);
    }
    return massprops_from_moments(&tot, p->zeta, density, mp);
}

double sb_cavity_depth(const sb_petal *p, double xi)
{
    if (!p->has_cavity || !(p->cav_l > 0.0) || xi < p->xi_c || xi > p->xi_c + p->cav_l) return 0.0;
    return p->cav_h * sin(SB_PI * (xi - p->xi_c) / p->cav_l);
}

/* ---- validation ---- */

#define FAIL(...) sb_fail(err, errlen, SB_ERR_INPUT, __VA_ARGS__)

static int check_length(const char *key, double v, char *err, size_t errlen)
{
    if (!isfinite(v) || !(v > 0.0))
        return FAIL("%s = %g mm: must be a finite length (allowed: > 0)", key, v * M_TO_MM);
    return SB_OK;
}

/* The quantities the outline needs, derived from a validated design. */
typedef struct section_dims {
    double zeta, r_p, R_b, L, r_s, xi_ls, xi_a;
    int ring;          /* a ring ahead of the scoop (xi_ls > 0): A-B is exposed, G-A vented */
    int web;           /* web under the ring (ring and web_fraction > 0) */
    int inner_chamfer; /* chamfer on the ring's inner edge */
    double h_ch, l_ch; /* chamfer height and length (0: no chamfer) */
    int cavity;
    double tol;
} section_dims;

static int validate(const sb_design *d, section_dims *s, char *err, size_t errlen)
{
    const sb_geometry *g = &d->geom;
    int rc;
    *s = (section_dims){0};
    if ((rc = check_length("geometry.projectile_radius_mm", g->r_p, err, errlen))) return rc;
    if ((rc = check_length("geometry.bore_radius_mm", g->R_b, err, errlen))) return rc;
    if ((rc = check_length("geometry.petal_length_mm", g->L, err, errlen))) return rc;
    if (!(g->R_b > g->r_p))
        return FAIL("geometry.bore_radius_mm = %g mm: must exceed the projectile radius "
                    "(allowed: > projectile_radius_mm = %g)",
                    g->R_b * M_TO_MM, g->r_p * M_TO_MM);
    if (!isfinite(g->sector) || !(g->sector > 0.0) || g->sector > 2.0 * SB_PI)
        return FAIL("geometry.sector_angle_deg = %g deg: out of range (allowed: 0 < angle <= 360)",
                    g->sector * RAD_TO_DEG);
    if (!isfinite(g->density) || !(g->density > 0.0))
        return FAIL("geometry.density_kg_m3 = %g kg/m^3: out of range (allowed: > 0)", g->density);
    if (!isfinite(g->r_s) || !(g->r_s > g->r_p && g->r_s < g->R_b))
        return FAIL("geometry.scoop.radius_mm = %g mm: out of range (allowed: projectile_radius_mm "
                    "%g < r_s < bore_radius_mm %g)",
                    g->r_s * M_TO_MM, g->r_p * M_TO_MM, g->R_b * M_TO_MM);
    if (!isfinite(g->delta_s) || !(g->delta_s > 0.0) || g->delta_s > SB_PI / 2.0)
        return FAIL("geometry.scoop.angle_deg = %g deg: out of range (allowed: 0 < angle <= 90)",
                    g->delta_s * RAD_TO_DEG);
    if (!isfinite(g->xi_ls) || g->xi_ls < 0.0)
        return FAIL("geometry.scoop.position_mm = %g mm: out of range (allowed: >= 0)",
                    g->xi_ls * M_TO_MM);
    if (g->leading_edge != SB_LE_BLUNT && g->leading_edge != SB_LE_RING)
        return FAIL("geometry leading edge = %d: unknown (allowed: blunt, ring)",
                    (int)g->leading_edge);

    s->tol = GEOM_REL_TOL * fmax(g->L, g->R_b);
    s->zeta = g->sector / 2.0;
    s->r_p = g->r_p;
    s->R_b = g->R_b;
    s->L = g->L;
    s->r_s = g->r_s;
    s->xi_ls = g->xi_ls;
    /* foot of the scoop: xi_a = xi_ls + (r_s - r_p)/tan(delta_s) */
    s->xi_a = g->xi_ls + (g->r_s - g->r_p) / tan(g->delta_s);
    if (!(s->xi_a < g->L - s->tol))
        return FAIL("geometry.scoop.position_mm = %g mm: the scoop's foot xi_ls + (r_s - r_p)/"
                    "tan(delta_s) = %g mm must lie ahead of the base (allowed: xi_ls < %g mm)",
                    g->xi_ls * M_TO_MM, s->xi_a * M_TO_MM,
                    (g->L - (g->r_s - g->r_p) / tan(g->delta_s)) * M_TO_MM);
    s->ring = g->xi_ls > s->tol; /* a ring of no length is no ring */

    if (g->leading_edge == SB_LE_RING) {
        double wall = g->R_b - g->r_s; /* radial extent of the ring */
        if (!isfinite(g->web_fraction) || g->web_fraction < 0.0 || g->web_fraction > 1.0)
            return FAIL("geometry.ring.web_fraction = %g: out of range (allowed: 0 to 1)",
                        g->web_fraction);
        s->web = s->ring && g->web_fraction > 0.0;
        if (!isfinite(g->chamfer_height) || g->chamfer_height < 0.0 ||
            g->chamfer_height > wall + s->tol)
            return FAIL("geometry.ring.chamfer_height_mm = %g mm: out of range (allowed: 0 to "
                        "bore_radius_mm - scoop.radius_mm = %g)",
                        g->chamfer_height * M_TO_MM, wall * M_TO_MM);
        if (g->chamfer_height > 0.0) {
            if (g->chamfer_side != SB_CHAMFER_OUTER && g->chamfer_side != SB_CHAMFER_INNER)
                return FAIL("geometry.ring.chamfer_side = %d: unknown (allowed: outer, inner)",
                            (int)g->chamfer_side);
            if (!isfinite(g->chamfer_angle) || !(g->chamfer_angle > 0.0) ||
                !(g->chamfer_angle < SB_PI / 2.0))
                return FAIL("geometry.ring.chamfer_angle_deg = %g deg: out of range (allowed: "
                            "0 < angle < 90)",
                            g->chamfer_angle * RAD_TO_DEG);
            s->h_ch = fmin(g->chamfer_height, wall);
            s->l_ch = s->h_ch / tan(g->chamfer_angle);
            s->inner_chamfer = g->chamfer_side == SB_CHAMFER_INNER;
            if (s->inner_chamfer && s->l_ch > g->xi_ls + s->tol)
                return FAIL("geometry.ring.chamfer_angle_deg = %g deg: an inner chamfer of height "
                            "%g mm is %g mm long, longer than the ring (allowed: length <= "
                            "scoop.position_mm = %g mm)",
                            g->chamfer_angle * RAD_TO_DEG, s->h_ch * M_TO_MM, s->l_ch * M_TO_MM,
                            g->xi_ls * M_TO_MM);
            if (s->inner_chamfer) s->l_ch = fmin(s->l_ch, g->xi_ls);
            if (!s->inner_chamfer && s->l_ch > g->L + s->tol)
                return FAIL("geometry.ring.chamfer_angle_deg = %g deg: an outer chamfer of height "
                            "%g mm is %g mm long, longer than the petal (allowed: length <= "
                            "petal_length_mm = %g mm)",
                            g->chamfer_angle * RAD_TO_DEG, s->h_ch * M_TO_MM, s->l_ch * M_TO_MM,
                            g->L * M_TO_MM);
            if (!s->inner_chamfer) s->l_ch = fmin(s->l_ch, g->L);
        }
    }

    if (g->has_cavity) {
        if (!isfinite(g->cav_h) || g->cav_h < 0.0)
            return FAIL("geometry.cavity.amplitude_mm = %g mm: out of range (allowed: >= 0, "
                        "0 = no cavity)",
                        g->cav_h * M_TO_MM);
        s->cavity = g->cav_h > 0.0;
    }
    if (s->cavity) {
        if ((rc = check_length("geometry.cavity.length_mm", g->cav_l, err, errlen))) return rc;
        if (!isfinite(g->xi_c) || g->xi_c < s->xi_a - s->tol)
            return FAIL("geometry.cavity.start_mm = %g mm: the cavity must lie on the inner face "
                        "(allowed: >= the scoop's foot at %g mm)",
                        g->xi_c * M_TO_MM, s->xi_a * M_TO_MM);
        if (g->xi_c + g->cav_l > g->L + s->tol)
            return FAIL("geometry.cavity.length_mm = %g mm: the cavity runs past the base at "
                        "%g mm (allowed: start_mm + length_mm <= petal_length_mm = %g)",
                        g->cav_l * M_TO_MM, (g->xi_c + g->cav_l) * M_TO_MM, g->L * M_TO_MM);
        /* The wall above the inner face is thinnest at the cavity's start (the outer boundary
         * does not descend rearward); the cavity must not break through it. */
        double top = g->R_b;
        if (!s->inner_chamfer && s->l_ch > 0.0 && g->xi_c < s->l_ch)
            top = g->R_b - s->h_ch + g->xi_c * tan(g->chamfer_angle);
        if (!(g->r_p + g->cav_h < top))
            return FAIL("geometry.cavity.amplitude_mm = %g mm: the cavity breaks through the "
                        "wall (allowed: < %g mm, the wall thickness at the cavity)",
                        g->cav_h * M_TO_MM, (top - g->r_p) * M_TO_MM);
    }

    const sb_mass_override *m = &d->mass;
    if (!isfinite(m->petal_mass) || m->petal_mass < 0.0)
        return FAIL("mass.petal_mass_kg = %g kg: out of range (allowed: > 0, or 0 = unset)",
                    m->petal_mass);
    if (m->has_explicit) {
        if (!isfinite(m->mass) || !(m->mass > 0.0))
            return FAIL("mass.explicit.mass_kg = %g kg: out of range (allowed: > 0)", m->mass);
        if (!isfinite(m->Iyy) || !(m->Iyy > 0.0))
            return FAIL("mass.explicit.Iyy_kg_m2 = %g kg m^2: out of range (allowed: > 0)", m->Iyy);
        if (!isfinite(m->xi_cg))
            return FAIL("mass.explicit.xi_cg_mm = %g mm: must be finite", m->xi_cg * M_TO_MM);
        if (!isfinite(m->r_cg) || m->r_cg < 0.0)
            return FAIL("mass.explicit.r_cg_mm = %g mm: out of range (allowed: >= 0)",
                        m->r_cg * M_TO_MM);
    }
    return SB_OK;
}

/* ---- outline and faces ---- */

/* The outline under construction: vertex k starts the edge (kind[k], label[k]) to vertex k+1. */
typedef struct outline {
    double xi[SB_MAX_VERTS], r[SB_MAX_VERTS];
    sb_face_kind kind[SB_MAX_VERTS];
    const char *label[SB_MAX_VERTS];
    int n;
    double tol;
} outline;

static int same_point(double xi1, double r1, double xi2, double r2, double tol)
{
    return fabs(xi2 - xi1) <= tol && fabs(r2 - r1) <= tol;
}

/* Appends a vertex and the edge leaving it; a vertex on top of the previous one replaces that
 * one's edge instead (the zero-length edge between them is dropped). */
static void outline_add(outline *o, double xi, double r, sb_face_kind kind, const char *label)
{
    if (o->n > 0 && same_point(o->xi[o->n - 1], o->r[o->n - 1], xi, r, o->tol)) {
        o->kind[o->n - 1] = kind;
        o->label[o->n - 1] = label;
        return;
    }
    o->xi[o->n] = xi;
    o->r[o->n] = r;
    o->kind[o->n] = kind;
    o->label[o->n] = label;
    o->n++;
}

/* Closes the outline: a last vertex on top of the first goes (its edge has no length). */
static void outline_close(outline *o)
{
    while (o->n > 1 && same_point(o->xi[o->n - 1], o->r[o->n - 1], o->xi[0], o->r[0], o->tol))
        o->n--;
}

static void add_face(sb_petal *p, double xi1, double r1, double xi2, double r2, sb_face_kind kind,
                     const char *label, double tol)
{
    if (same_point(xi1, r1, xi2, r2, tol)) return;
    sb_face *f = &p->faces[p->nfaces++];
    double len = hypot(xi2 - xi1, r2 - r1);
    f->xi1 = xi1;
    f->r1 = r1;
    f->xi2 = xi2;
    f->r2 = r2;
    /* outward normal of a clockwise outline */
    f->n_xi = -(r2 - r1) / len;
    f->n_r = (xi2 - xi1) / len;
    f->kind = kind;
    f->label = label;
}

int sb_petal_build(const sb_design *d, sb_petal *p, char *err, size_t errlen)
{
    section_dims s;
    *p = (sb_petal){0};
    int rc = validate(d, &s, err, errlen);
    if (rc) return rc;
    const sb_geometry *g = &d->geom;

    outline o = {.n = 0, .tol = s.tol};
    sb_face_kind front_kind = s.ring ? SB_FACE_EXPOSED : SB_FACE_CHAMBER;
    if (s.inner_chamfer) {
        outline_add(&o, s.l_ch, s.r_s, SB_FACE_EXPOSED, "chamfer");
        outline_add(&o, 0.0, s.r_s + s.h_ch, front_kind, "front");
        outline_add(&o, 0.0, s.R_b, SB_FACE_EXPOSED, "outer");
    } else {
        outline_add(&o, 0.0, s.r_s, front_kind, "front");
        outline_add(&o, 0.0, s.R_b - s.h_ch, SB_FACE_EXPOSED, "chamfer");
        outline_add(&o, s.l_ch, s.R_b, SB_FACE_EXPOSED, "outer");
    }
    outline_add(&o, s.L, s.R_b, SB_FACE_EXPOSED, "base");
    outline_add(&o, s.L, s.r_p, SB_FACE_WINDWARD, "inner");
    outline_add(&o, s.xi_a, s.r_p, SB_FACE_CHAMBER, "scoop");
    outline_add(&o, s.xi_ls, s.r_s, SB_FACE_VENTED, "ring-underside");
    outline_close(&o);

    p->zeta = s.zeta;
    p->r_p = s.r_p;
    p->nverts = o.n;
    for (int k = 0; k < o.n; k++) {
        p->vxi[k] = o.xi[k];
        p->vr[k] = o.r[k];
    }
    p->xi_w0 = s.xi_a;
    p->xi_heel = s.L;
    if (s.cavity) {
        p->has_cavity = 1;
        p->cav_pressurised = g->cav_pressurised;
        p->xi_c = g->xi_c;
        p->cav_l = g->cav_l;
        p->cav_h = g->cav_h;
    }

    for (int k = 0; k < o.n; k++) {
        int j = (k + 1) % o.n;
        double xi1 = o.xi[k], r1 = o.r[k], xi2 = o.xi[j], r2 = o.r[j];
        if (o.kind[k] == SB_FACE_WINDWARD && p->has_cavity) {
            /* inner face E -> F (rearmost first), split around the cavity */
            double xb = p->xi_c + p->cav_l, xf = p->xi_c;
            add_face(p, xi1, r1, xb, s.r_p, SB_FACE_WINDWARD, "inner", s.tol);
            add_face(p, xb, s.r_p, xf, s.r_p, SB_FACE_CAVITY, "cavity", s.tol);
            add_face(p, xf, s.r_p, xi2, r2, SB_FACE_WINDWARD, "inner", s.tol);
        } else {
            add_face(p, xi1, r1, xi2, r2, o.kind[k], o.label[k], s.tol);
        }
    }

    p->pt_xi[SB_POINT_HEEL] = s.L;
    p->pt_r[SB_POINT_HEEL] = s.r_p;
    p->pt_xi[SB_POINT_FRONT] = s.web ? 0.0 : s.xi_a; /* the web's foot, else the inner face's */
    p->pt_r[SB_POINT_FRONT] = s.r_p;

    double wf = s.web ? g->web_fraction : 0.0;
    rc = sb_section_massprops(p, g->density, wf, 0.0, s.xi_ls, s.r_p, s.r_s, &p->mp);
    if (rc)
        return FAIL("geometry: the section has no positive volume (%g mm^3); check the "
                    "geometry.* dimensions",
                    p->mp.volume * 1e9);

    if (d->mass.petal_mass > 0.0) {
        /* fixed mass, geometry unchanged: density scales, CG stays, I_yy scales with the mass */
        double scale = d->mass.petal_mass / p->mp.mass;
        p->mp.density *= scale;
        p->mp.Iyy *= scale;
        p->mp.mass = d->mass.petal_mass;
    }
    if (d->mass.has_explicit) {
        p->mp.mass = d->mass.mass;
        p->mp.xi_cg = d->mass.xi_cg;
        p->mp.r_cg = d->mass.r_cg;
        p->mp.Iyy = d->mass.Iyy;
        p->mp.density = d->mass.mass / p->mp.volume; /* the mean density the override implies */
    }
    return SB_OK;
}
