/* geometry.c: the petal's meridian section (outline polygon, faces, contact points) built from
 * the design, and its mass properties (docs/model.md section 3). Depends on geometry.h,
 * geometry_impl.h, design.h, sb_status.h and libm.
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
 * with the r integral in closed form. No state outside the caller's structs: re-entrant.
 *
 * What this file checks of a design: the geometric margins (sb_petal_margins), the relations
 * between fields the section needs, and a positive volume. Each field's own range is the
 * design's key table's (src/kernel/design_keys.c, through the key-table engine): that table is
 * the design file's and lives in the kernel, above this layer, which never includes it; the
 * kernel checks every design against it before a run (sb_design_validate in sb_run) and then
 * builds the section with sbi_petal_build_checked (geometry_impl.h), without testing the
 * margins a second time. */
#include "sabot/geometry.h"

#include <math.h>
#include <stdio.h>

#include "physics/geometry_impl.h"
#include "sabot/units.h"

/* Two section points closer than this fraction of the petal's size are one point (a zero-length
 * edge is dropped); inputs that meet a limit within it (a full-height chamfer, a cavity that
 * starts at the inner face's front end) are taken as meeting it exactly. */
#define GEOM_REL_TOL 1e-12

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

/* ---- geometric margins (geometry.h) ---- */

static const struct {
    const char *name, *key, *after;
    int strict;
} margin_defs[SB_NMARGINS] = {
    [SB_MARGIN_BORE] = {"bore_mm", "geometry.bore_radius_mm", "geometry.bore_radius_mm", 1},
    [SB_MARGIN_SCOOP_POSITION] = {"scoop_position_mm", "geometry.scoop.position_mm",
                                  "geometry.scoop.position_mm", 0},
    [SB_MARGIN_SCOOP_RADIUS] = {"scoop_radius_mm", "geometry.scoop.radius_mm",
                                "geometry.scoop.radius_mm", 1},
    [SB_MARGIN_SCOOP_TOP] = {"scoop_top_mm", "geometry.scoop.radius_mm", "geometry.scoop.radius_mm",
                             1},
    [SB_MARGIN_INNER_FACE] = {"inner_face_mm", "geometry.scoop.position_mm",
                              "geometry.scoop.angle_deg", 1},
    [SB_MARGIN_FRONT_FACE] = {"front_face_mm", "geometry.ring.chamfer_height_mm",
                              "geometry.ring.chamfer_height_mm", 0},
    [SB_MARGIN_CHAMFER_LENGTH] = {"chamfer_length_mm", "geometry.ring.chamfer_angle_deg",
                                  "geometry.ring.chamfer_height_mm", 0},
    [SB_MARGIN_CAVITY_FRONT] = {"cavity_front_mm", "geometry.cavity.start_mm",
                                "geometry.cavity.start_mm", 0},
    [SB_MARGIN_CAVITY_REAR] = {"cavity_rear_mm", "geometry.cavity.length_mm",
                               "geometry.cavity.length_mm", 0},
    [SB_MARGIN_CAVITY_WALL] = {"cavity_wall_mm", "geometry.cavity.amplitude_mm",
                               "geometry.cavity.amplitude_mm", 1},
};

/* xi_a, where the scoop cone meets the inner face (the same expression everywhere, so every
 * margin built on it is the same double). */
static double scoop_foot(const sb_geometry *g)
{
    return g->xi_ls + (g->r_s - g->r_p) / tan(g->delta_s);
}

/* l_ch, the chamfer's axial length (0 without a chamfer). */
static double chamfer_length(const sb_geometry *g)
{
    int ring = g->leading_edge == SB_LE_RING;
    return ring && g->chamfer_height > 0 && g->chamfer_angle > 0
               ? g->chamfer_height / tan(g->chamfer_angle)
               : 0;
}

int sb_petal_margins(const sb_design *d, sb_margins *ms)
{
    const sb_geometry *g = &d->geom;
    const double mm = SB_MM_PER_M;
    double xi_a = scoop_foot(g);
    int ring = g->leading_edge == SB_LE_RING;
    double value[SB_NMARGINS] = {
        [SB_MARGIN_BORE] = (g->R_b - g->r_p) * mm,
        [SB_MARGIN_SCOOP_POSITION] = g->xi_ls * mm,
        [SB_MARGIN_SCOOP_RADIUS] = (g->r_s - g->r_p) * mm,
        [SB_MARGIN_SCOOP_TOP] = (g->R_b - g->r_s) * mm,
        [SB_MARGIN_INNER_FACE] = (g->L - xi_a) * mm,
        [SB_MARGIN_FRONT_FACE] = (g->R_b - g->r_s - (ring ? g->chamfer_height : 0)) * mm,
        [SB_MARGIN_CHAMFER_LENGTH] = (g->xi_ls - chamfer_length(g)) * mm,
        [SB_MARGIN_CAVITY_FRONT] = (g->xi_c - xi_a) * mm,
        [SB_MARGIN_CAVITY_REAR] = (g->L - g->xi_c - g->cav_l) * mm,
        [SB_MARGIN_CAVITY_WALL] = (g->R_b - g->r_p - g->cav_h) * mm,
    };
    ms->tol = GEOM_REL_TOL * fmax(g->L, g->R_b) * mm;
    ms->first_unmet = -1;
    int unmet = 0;
    for (int i = 0; i < SB_NMARGINS; i++) {
        sb_margin *m = &ms->m[i];
        m->name = margin_defs[i].name;
        m->key = margin_defs[i].key;
        m->after = margin_defs[i].after;
        m->strict = margin_defs[i].strict;
        m->value = value[i];
        m->active = 1;
        if (i == SB_MARGIN_CHAMFER_LENGTH) m->active = ring;
        if (i >= SB_MARGIN_CAVITY_FRONT) m->active = g->has_cavity != 0;
        /* a blunt petal's front face is the scoop's top up to the bore */
        if (i == SB_MARGIN_FRONT_FACE && !ring) m->key = "geometry.scoop.radius_mm";
        m->met = !m->active || (m->strict ? m->value > ms->tol : m->value >= -ms->tol);
        if (!m->met) {
            unmet++;
            if (ms->first_unmet < 0) ms->first_unmet = i;
        }
    }
    return unmet;
}

void sb_margin_message(const sb_design *d, const sb_margins *ms, sb_margin_id id, char *buf,
                       size_t len)
{
    const sb_geometry *g = &d->geom;
    const double mm = SB_MM_PER_M;
    double xi_a = scoop_foot(g), l_ch = chamfer_length(g);
    switch (id) {
    case SB_MARGIN_BORE:
        snprintf(buf, len, "%g must exceed projectile_radius_mm = %g (allowed: > %g)", g->R_b * mm,
                 g->r_p * mm, g->r_p * mm);
        return;
    case SB_MARGIN_SCOOP_POSITION:
        snprintf(buf, len, "%g is out of range (allowed: >= 0)", g->xi_ls * mm);
        return;
    case SB_MARGIN_FRONT_FACE:
        if (g->leading_edge == SB_LE_RING) {
            double full = g->R_b - g->r_s;
            snprintf(buf, len,
                     "%g mm is taller than the ring, bore_radius_mm - scoop.radius_mm = %g "
                     "(allowed: [0, %g])",
                     g->chamfer_height * mm, full * mm, full * mm);
            return;
        }
        /* a blunt petal's front face runs from the scoop's top to the bore */
        sb_margin_message(d, ms, SB_MARGIN_SCOOP_TOP, buf, len);
        return;
    case SB_MARGIN_SCOOP_RADIUS:
    case SB_MARGIN_SCOOP_TOP:
        snprintf(buf, len,
                 "%g must lie between projectile_radius_mm and bore_radius_mm (allowed: (%g, %g))",
                 g->r_s * mm, g->r_p * mm, g->R_b * mm);
        return;
    case SB_MARGIN_INNER_FACE:
        snprintf(buf, len,
                 "the scoop runs off the petal: its foot xi_a = position + (r_s - r_p)/tan(angle) "
                 "= %g mm is not ahead of the base at petal_length_mm = %g (allowed: < %g)",
                 xi_a * mm, g->L * mm, (g->L - (xi_a - g->xi_ls)) * mm);
        return;
    case SB_MARGIN_CHAMFER_LENGTH: {
        double min_deg = g->xi_ls > 0 ? atan(g->chamfer_height / g->xi_ls) * SB_DEG_PER_RAD : 90;
        snprintf(buf, len,
                 "%g deg makes the %s chamfer of height %g mm %g mm long, longer than the ring "
                 "ahead of the scoop, scoop.position_mm = %g (allowed: a chamfer on the ring: "
                 "an angle >= %g deg, or a lower chamfer_height_mm)",
                 g->chamfer_angle * SB_DEG_PER_RAD,
                 g->chamfer_side == SB_CHAMFER_INNER ? "inner" : "outer", g->chamfer_height * mm,
                 l_ch * mm, g->xi_ls * mm, min_deg);
        return;
    }
    case SB_MARGIN_CAVITY_FRONT:
        snprintf(buf, len,
                 "the cavity starts off the inner face: %g mm is ahead of the scoop's foot xi_a = "
                 "%g mm (allowed: >= %g)",
                 g->xi_c * mm, xi_a * mm, xi_a * mm);
        return;
    case SB_MARGIN_CAVITY_REAR:
        snprintf(buf, len,
                 "the cavity runs off the inner face: start + length = %g mm > petal_length_mm = "
                 "%g (allowed: <= %g)",
                 (g->xi_c + g->cav_l) * mm, g->L * mm, (g->L - g->xi_c) * mm);
        return;
    case SB_MARGIN_CAVITY_WALL: {
        double wall = g->R_b - g->r_p;
        snprintf(buf, len,
                 "the cavity is deeper than the wall: %g mm >= bore_radius_mm - "
                 "projectile_radius_mm = %g (allowed: [0, %g))",
                 g->cav_h * mm, wall * mm, wall * mm);
        return;
    }
    case SB_NMARGINS:
        break;
    }
    snprintf(buf, len, "no such margin (allowed: 0 .. %d)", SB_NMARGINS - 1);
}

/* ---- the section's dimensions ---- */

#define FAIL(...) sb_fail(err, errlen, SB_ERR_INPUT, __VA_ARGS__)

/* The quantities the outline needs, derived from a design whose margins are met. */
typedef struct section_dims {
    double zeta, r_p, R_b, L, r_s, xi_ls, xi_a;
    int ring;          /* a ring ahead of the scoop (xi_ls > 0): A-B is exposed, G-A vented */
    int web;           /* web under the ring (ring and web_fraction > 0) */
    int inner_chamfer; /* chamfer on the ring's inner edge */
    double h_ch, l_ch; /* chamfer height and length (0: no chamfer) */
    int cavity;
    double tol;
} section_dims;

/* Fills s for the outline. No field is checked against its own range here: that is the
 * design's key table's (design.h sb_design_validate, in the kernel, which sb_run applies
 * before every run). A field out of its range builds a section of no use or fails the margins
 * or the volume test; it never makes the build read or write out of bounds. */
static void dims_of(const sb_design *d, section_dims *s)
{
    const sb_geometry *g = &d->geom;
    *s = (section_dims){0};
    s->tol = GEOM_REL_TOL * fmax(g->L, g->R_b);
    s->zeta = g->sector / 2.0;
    s->r_p = g->r_p;
    s->R_b = g->R_b;
    s->L = g->L;
    s->r_s = g->r_s;
    s->xi_ls = g->xi_ls;
    s->xi_a = scoop_foot(g);
    s->ring = g->xi_ls > s->tol; /* a ring of no length is no ring */
    if (g->leading_edge == SB_LE_RING) {
        double wall = g->R_b - g->r_s; /* radial extent of the ring */
        s->web = s->ring && g->web_fraction > 0.0;
        if (g->chamfer_height > 0.0) {
            /* within the margins' tolerance of the ring's height and length: clipped to them */
            s->h_ch = fmin(g->chamfer_height, wall);
            s->l_ch = fmin(s->h_ch / tan(g->chamfer_angle), g->xi_ls);
            s->inner_chamfer = g->chamfer_side == SB_CHAMFER_INNER;
        }
    }
    s->cavity = g->has_cavity && g->cav_h > 0.0;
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
    sb_margins ms;
    if (sb_petal_margins(d, &ms) > 0) {
        char msg[512];
        const sb_margin *m = &ms.m[ms.first_unmet];
        *p = (sb_petal){0};
        sb_margin_message(d, &ms, (sb_margin_id)ms.first_unmet, msg, sizeof msg);
        return FAIL("%s: %s", m->key, msg);
    }
    return sbi_petal_build_checked(d, p, err, errlen);
}

/* Over 80 lines: the outline is built vertex by vertex in the order of the section's faces
 * (geometry.h), which reads best as one sequence. */
int sbi_petal_build_checked(const sb_design *d, sb_petal *p, char *err, size_t errlen)
{
    section_dims s;
    *p = (sb_petal){0};
    dims_of(d, &s);
    const sb_geometry *g = &d->geom;
    int rc;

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
                    p->mp.volume * SB_MM_PER_M * SB_MM_PER_M * SB_MM_PER_M);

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
