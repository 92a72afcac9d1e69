/* aero.c: aerodynamic loads on a petal (docs/model.md sections 5-7): the loads' context, the
 * assembly of sb_aero_loads over the faces of the section, the inner face and the cavity under
 * the gap flow, the clearances of a pose, and the mode flag (sb_aero_classify) and event
 * functions (sb_aero_events) of the flow.
 * Each face of the section carries one pressure model, blended continuously with the exposed-
 * face law where the model's reach ends (revision 4): chamber faces the normal-shock stagnation
 * pressure scaled by cos^2 of the relative-wind angle while the scoop mouth is closed by the
 * projectile, exposed faces a pressure by their inclination to the relative wind at each azimuth
 * of the sector (tangent wedge, a smooth join, Newtonian blend, p_inf, Prandtl-Meyer or a base
 * pressure; faces.c), the inner face the gap flow under the petal (oblique-shock train with a
 * terminal Mach reflection, closed and sealed gaps; gap.c) near the projectile, faded out by a
 * proximity and a pitch weight and by the viscous weight of a thin gap, the ring underside and
 * the webs the exposed law away from the dart, and the two radial side faces the exposed law as
 * the slots between the petals open. Forces are integrated over the 120 deg sector in closed
 * form for straight faces, from the pressure moments of the continuous gap distributions
 * (gap_moments.c) for the inner face, and by composite Gauss-Legendre quadrature for the cavity.
 * All loads are relative to p_inf. Each face takes the relative wind at its own centroid (pitch
 * damping).
 * Depends on aero_impl.h (faces.c, gap.c, gap_moments.c), geometry.h (the faces), gasdyn.h,
 * design.h, units.h. */
#include "physics/aero_impl.h"
#include "sabot/units.h"

#include <math.h>
#include <string.h>

#include "sabot/gasdyn.h"

/* 4-point Gauss-Legendre nodes and weights on [-1, 1]. */
static const double GL_X[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                               0.8611363115940526};
static const double GL_W[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                               0.3478548451374538};
/* Panels of 4 points for the quadrature of the cavity (its smooth sinusoidal integrands; under
 * the gap flow, its pressure at each point). The inner face under a continuous gap distribution
 * is integrated by the pressure moments of gap_moments.c instead. */
#define QUAD_PANELS 8

/* The gap model's reach (docs/model.md s5, revision 4): the proximity weight fades the channel
 * out as the mean gap height h_mean grows from PROX_LO to PROX_LO + PROX_BAND face lengths, the
 * pitch weight as the face's inclination to the axis grows from PITCH_LO over PITCH_BAND. */
#define PROX_LO 0.25
#define PROX_BAND 0.75
#define PITCH_LO (60.0 * SB_RAD_PER_DEG)
#define PITCH_BAND (25.0 * SB_RAD_PER_DEG)

/* ---- integration of the inner face and the cavity ---- */

/* Inner face piece [xi1, xi2] (xi1 < xi2) at r_p under the gap pressure, from the gauge
 * pressure's moments (gap_moments.c: cells in closed form, continuous distributions in
 * Mach-number space), in the channel's axial stations s = (xi - xi_w0) cos theta, up to the
 * closure point x_end; times the weight w (the gap weight and the viscous fade). The element of
 * the inner face has normal (0, -1), so with the face coordinate u = s / cos theta, F_r =
 * 2 sin(zeta) r_p int pg du and M = 2 sin(zeta) r_p int pg (xi_cg - xi) du, xi = xi_w0 + u. */
static void inner_load(const sb_aero_ctx *c, const sb_gap_flow *g, double ct, double xi1,
                       double xi2, double w, acc *a)
{
    const sb_petal *pt = c->petal;
    double s1 = (xi1 - pt->xi_w0) * ct, s2 = fmin((xi2 - pt->xi_w0) * ct, g->x_end);
    if (s2 <= s1) return;
    double G0, G1;
    sb_gap_pressure_moments(g, c->gamma, c->p_inf, s1, s2, &G0, &G1);
    double U0 = G0 / ct, U1 = G1 / (ct * ct); /* int pg du, int pg u du */
    double k = w * 2.0 * sin(pt->zeta) * pt->r_p;
    a->F_r += k * U0;
    a->M += k * ((pt->mp.xi_cg - pt->xi_w0) * U0 - U1);
}

/* Cavity face r = r_p + h sin(pi (xi - xi_c)/l), traversed from xi_c + l to xi_c (clockwise
 * outline), by Gauss-Legendre quadrature: under the gap pressure at each point (g, at the
 * axial station (xi - xi_w0) ct), times the weight w; g NULL: a unit gauge pressure, for the
 * unit load of a pressurised cavity. */
static void cavity_quadrature(const sb_aero_ctx *c, const sb_gap_flow *g, double ct, double w,
                              acc *a)
{
    const sb_petal *pt = c->petal;
    double xc = pt->xi_c, l = pt->cav_l, h = pt->cav_h;
    double hp = l / QUAD_PANELS;
    for (int k = 0; k < QUAD_PANELS; k++) {
        double mid = xc + (k + 0.5) * hp;
        for (int q = 0; q < 4; q++) {
            double xi = mid + 0.5 * hp * GL_X[q];
            double wq = 0.5 * hp * GL_W[q];
            double ph = SB_PI * (xi - xc) / l;
            double r = pt->r_p + h * sin(ph);
            double drdxi = h * SB_PI / l * cos(ph);
            /* traversal dxi = -wq, dr = -drdxi wq; normal*ds = (-dr, dxi) */
            double nds_xi = drdxi * wq, nds_r = -wq;
            double pg =
                g ? w * (sb_gap_pressure_at(g, c->gamma, (xi - pt->xi_w0) * ct) - c->p_inf) : 1.0;
            sbi_faces_elem(pt, xi, r, nds_xi, nds_r, pg, a);
        }
    }
}

/* A load per unit gauge pressure, times pg, into a. */
static void add_unit(acc *a, const double *unit, double pg)
{
    a->F_xi += pg * unit[0];
    a->F_r += pg * unit[1];
    a->M += pg * unit[2];
}

/* The constant data of the straight face (xi1, r1)-(xi2, r2) with outward normal (n_xi, n_r):
 * its unit loads (sbi_faces_seg_uniform), the coefficients of its azimuthal moments, its area
 * centroid. */
static void face_geometry(const sb_petal *pt, double xi1, double r1, double xi2, double r2,
                          double n_xi, double n_r, double weight, sb_aero_face *f)
{
    memset(f, 0, sizeof *f);
    acc u = {0, 0, 0};
    sbi_faces_seg_uniform(pt, xi1, r1, xi2, r2, n_xi, n_r, 1.0, &u);
    f->unit[0] = u.F_xi;
    f->unit[1] = u.F_r;
    f->unit[2] = u.M;
    double len = hypot(xi2 - xi1, r2 - r1);
    double Ir = len * (r1 + r2) / 2.0;
    double Ixr = len * (2 * xi1 * r1 + xi1 * r2 + xi2 * r1 + 2 * xi2 * r2) / 6.0;
    double Irr = len * (r1 * r1 + r1 * r2 + r2 * r2) / 3.0;
    double xc = pt->mp.xi_cg, rc = pt->mp.r_cg;
    /* F_xi = -n_xi I_r A0, F_r = -n_r I_r A1, M = -n_r (xc I_r - I_xr) A1 - n_xi (I_rr A1 -
     * rc I_r A0): at uniform pressure (A0 = 2 zeta p_g, A1 = 2 sin(zeta) p_g) the unit loads */
    f->k0[0] = -n_xi * Ir;
    f->k0[2] = n_xi * rc * Ir;
    f->k1[1] = -n_r * Ir;
    f->k1[2] = -n_r * (xc * Ir - Ixr) - n_xi * Irr;
    f->n_xi = n_xi;
    f->n_r = n_r;
    f->weight = weight;
    if (Ir > 0.0) {
        f->xb = xc - Ixr / Ir;
        f->zb = sin(pt->zeta) / pt->zeta * Irr / Ir - rc;
    }
}

/* The face data of the petal's faces, the cavity's chords, the web's faces and the side faces
 * (sb_aero_ctx_init). */
static void face_data(sb_aero_ctx *c, const sb_design *d)
{
    const sb_petal *pt = c->petal;
    for (int i = 0; i < pt->nfaces && i < SB_MAX_FACES; i++) {
        const sb_face *f = &pt->faces[i];
        face_geometry(pt, f->xi1, f->r1, f->xi2, f->r2, f->n_xi, f->n_r, 1.0, &c->face[i]);
        memcpy(c->face_unit[i], c->face[i].unit, sizeof c->face_unit[i]);
    }
    acc u = {0, 0, 0};
    /* the section's area and first moments (shoelace), less the cavity: the side faces */
    double A = 0.0, Sx = 0.0, Sr = 0.0;
    for (int k = 0; k < pt->nverts; k++) {
        int j = (k + 1) % pt->nverts;
        double cr = pt->vxi[k] * pt->vr[j] - pt->vxi[j] * pt->vr[k];
        A += 0.5 * cr;
        Sx += (pt->vxi[k] + pt->vxi[j]) * cr / 6.0;
        Sr += (pt->vr[k] + pt->vr[j]) * cr / 6.0;
    }
    if (A < 0.0) { /* clockwise outline */
        A = -A;
        Sx = -Sx;
        Sr = -Sr;
    }
    if (pt->has_cavity) {
        double l = pt->cav_l, h = pt->cav_h, Ac = 2.0 * h * l / SB_PI;
        cavity_quadrature(c, NULL, 1.0, 1.0, &u);
        A -= Ac;
        Sx -= (pt->xi_c + 0.5 * l) * Ac;
        Sr -= pt->r_p * Ac + 0.25 * h * h * l;
        for (int j = 0; j < SB_CAVITY_CHORDS; j++) {
            double xa = pt->xi_c + l * (1.0 - (double)j / SB_CAVITY_CHORDS);
            double xb = pt->xi_c + l * (1.0 - (double)(j + 1) / SB_CAVITY_CHORDS);
            double ra = pt->r_p + h * sin(SB_PI * (xa - pt->xi_c) / l);
            double rb = pt->r_p + h * sin(SB_PI * (xb - pt->xi_c) / l);
            double len = hypot(xb - xa, rb - ra);
            face_geometry(pt, xa, ra, xb, rb, -(rb - ra) / len, (xb - xa) / len, 1.0,
                          &c->cav_chord[j]);
        }
        c->cav_xb = pt->mp.xi_cg - (pt->xi_c + 0.5 * l);
        c->cav_zb = pt->r_p + 0.5 * h - pt->mp.r_cg;
    }
    c->cavity_unit[0] = u.F_xi;
    c->cavity_unit[1] = u.F_r;
    c->cavity_unit[2] = u.M;
    c->side_A = A;
    c->side_Sxi = Sx;
    if (A > 0.0) {
        c->side_xb = pt->mp.xi_cg - Sx / A;
        c->side_zb = Sr / A * cos(pt->zeta) - pt->mp.r_cg;
    }
    /* the web under a lift petal's ring (docs/model.md s3): its front (xi = 0) and its foot (r =
     * r_p), each at the web's fraction (thin webs spanning the volume) */
    const sb_geometry *g = &d->geom;
    c->nweb = 0;
    if (g->leading_edge == SB_LE_RING && g->xi_ls > 0.0 && g->web_fraction > 0.0) {
        face_geometry(pt, 0.0, pt->r_p, 0.0, g->r_s, -1.0, 0.0, g->web_fraction, &c->web[0]);
        face_geometry(pt, 0.0, pt->r_p, g->xi_ls, pt->r_p, 0.0, -1.0, g->web_fraction, &c->web[1]);
        c->nweb = 2;
    }
    c->inner_xb = pt->mp.xi_cg - 0.5 * (pt->xi_w0 + pt->xi_heel);
    c->inner_zb = pt->r_p - pt->mp.r_cg;
    c->L_w = pt->xi_heel - pt->xi_w0;
    c->h_m = g->r_s - pt->r_p;
    c->thickness = g->R_b - pt->r_p;
}

int sb_aero_ctx_init(sb_aero_ctx *c, const sb_design *d, const sb_petal *p, char *err,
                     size_t errlen)
{
    memset(c, 0, sizeof *c);
    c->petal = p;
    c->design = d;
    c->gamma = d->flight.gamma;
    c->p_inf = d->flight.p_inf;
    double T = d->flight.T_inf, R = d->flight.R_gas;
    if (!(c->gamma > 1.0) || !(T > 0.0) || !(R > 0.0) || !(c->p_inf > 0.0) ||
        !(d->flight.mach > 1.0))
        return sb_fail(err, errlen, SB_ERR_INPUT,
                       "flight: non-physical condition (need Mach > 1, p_inf > 0, T_inf > 0, "
                       "gamma > 1)");
    c->a_inf = sqrt(c->gamma * R * T);
    c->V = d->flight.mach * c->a_inf;
    c->rho_inf = c->p_inf / (R * T);
    c->h_v = sb_gap_threshold(d);
    face_data(c, d);
    return SB_OK;
}

/* ---- poses and clearances ---- */

double sb_point_clearance_sc(const sb_petal *p, const sb_pose *s, double st, double ct, double xi,
                             double r)
{
    double xb = p->mp.xi_cg - xi, zb = r - p->mp.r_cg;
    return s->z + xb * st + zb * ct - p->r_p;
}

double sb_point_clearance(const sb_petal *p, const sb_pose *s, double xi, double r)
{
    return sb_point_clearance_sc(p, s, sin(s->theta), cos(s->theta), xi, r);
}

/* The view of pose s (st, ct: sine and cosine of its pitch): the relative wind at the inner
 * face (the gap's inlet flow), the gap heights. */
static void view_of(const sb_aero_ctx *c, const sb_pose *s, double st, double ct, pose_view *v)
{
    const sb_petal *p = c->petal;
    v->st = st;
    v->ct = ct;
    sbi_faces_wind_at(c, s, st, ct, c->inner_xb, c->inner_zb, &v->w);
    v->h_in = sb_point_clearance_sc(p, s, v->st, v->ct, p->xi_w0, p->r_p);
    v->h_e = sb_point_clearance_sc(p, s, v->st, v->ct, p->xi_heel, p->r_p);
}

/* The gap's inputs at a pose: the channel along the axis, of axial length L_w cos theta. */
static void gap_input(const sb_aero_ctx *c, const pose_view *v, const sb_aero_mode *m,
                      sb_gap_in *in)
{
    const sb_design *d = c->design;
    in->h_in = v->h_in;
    in->h_e = v->h_e;
    in->M1 = v->w.M;
    in->p1 = c->p_inf;
    in->gamma = c->gamma;
    in->Lw = c->L_w * v->ct;
    in->venting = d->model.venting;
    in->started = m->started;
    in->max_cells = d->model.max_cells;
    in->train_table = d->model.train_table;
    in->table = c->train_table;
    in->skip_totals =
        d->model.venting != SB_VENT_NONE; /* only the sealed gap's margin needs them */
}

/* The viscous weight beta(h_in) = S((h_in - h_v/2) / h_v): 0 below h_v/2, 1 above 3 h_v/2; the
 * inviscid gap (h_v = 0) has 1 wherever it is open. */
static double viscous_weight(const sb_aero_ctx *c, double h_in)
{
    if (!(c->h_v > 0.0)) return h_in > 0.0 ? 1.0 : 0.0;
    return sb_smoothstep((h_in - 0.5 * c->h_v) / c->h_v);
}

/* The gap model's weight chi on the inner face: the proximity weight times the pitch weight
 * (docs/model.md s5). The pitch weight alone with model.far_field false. */
static double gap_weight(const sb_aero_ctx *c, const pose_view *v, double theta)
{
    double th = fabs(remainder(theta, 2.0 * SB_PI));
    double wp = 1.0 - sb_smoothstep((th - PITCH_LO) / PITCH_BAND);
    if (!c->design->model.far_field || !(wp > 0.0)) return wp;
    double hm = 0.5 * (v->h_in + v->h_e) / c->L_w;
    return wp * (1.0 - sb_smoothstep((hm - PROX_LO) / PROX_BAND));
}

/* The lowest clearance of the petal's outline and contact points above the projectile. */
static double lowest_clearance(const sb_petal *p, const sb_pose *s, double st, double ct)
{
    double mc = INFINITY;
    for (int i = 0; i < p->nverts; i++)
        mc = fmin(mc, sb_point_clearance_sc(p, s, st, ct, p->vxi[i], p->vr[i]));
    for (int i = 0; i < SB_NPOINTS; i++)
        mc = fmin(mc, sb_point_clearance_sc(p, s, st, ct, p->pt_xi[i], p->pt_r[i]));
    return mc;
}

/* The exposed law on face f at its local incidence across the sector, in the wind w, times
 * weight, into a. */
static void exposed_face(const sb_aero_ctx *c, const sb_aero_face *f, const wind *w, double weight,
                         acc *a)
{
    if (!(weight > 0.0)) return;
    double A0, A1;
    sbi_faces_exposed_azimuthal(c, w->M, -f->n_xi * w->w_xi, -f->n_r * w->w_r, &A0, &A1);
    a->F_xi += weight * (f->k0[0] * A0 + f->k1[0] * A1);
    a->F_r += weight * (f->k0[1] * A0 + f->k1[1] * A1);
    a->M += weight * (f->k0[2] * A0 + f->k1[2] * A1);
}

/* The wind at face f's centroid. */
static void face_wind(const sb_aero_ctx *c, const sb_pose *s, const pose_view *v,
                      const sb_aero_face *f, wind *w)
{
    sbi_faces_wind_at(c, s, v->st, v->ct, f->xb, f->zb, w);
}

/* What the faces' pressure models share at a pose: the gap flow (NULL where its weight is 0)
 * and the weights of the blends. */
typedef struct blend {
    const sb_gap_flow *g;
    double chi, beta, chi_c, sigma;
} blend;

/* The cavity's load: pressurised, the chamber pressure while the scoop is closed and the
 * exposed law on its chords beyond; without holes, the gap pressure and the exposed law. */
static void cavity_load(const sb_aero_ctx *c, const sb_pose *s, const pose_view *v, const blend *b,
                        acc *a)
{
    wind wc;
    sbi_faces_wind_at(c, s, v->st, v->ct, c->cav_xb, c->cav_zb, &wc);
    double w_exp;
    if (c->petal->cav_pressurised) {
        add_unit(a, c->cavity_unit, b->chi_c * (sbi_faces_chamber_pressure(c, &wc) - c->p_inf));
        w_exp = 1.0 - b->chi_c;
    } else {
        if (b->g) cavity_quadrature(c, b->g, v->ct, b->chi * b->beta, a);
        w_exp = 1.0 - b->chi;
    }
    if (w_exp > 0.0)
        for (int j = 0; j < SB_CAVITY_CHORDS; j++)
            exposed_face(c, &c->cav_chord[j], &wc, w_exp, a);
}

/* The two radial side faces (planes at phi = +-zeta, outward normals (0, -sin zeta, +-cos
 * zeta) in (xi, z, y)): the exposed law at sin(delta) = sin(zeta) w_r, uniform over each
 * plane; their force is radial, F_r = 2 sin(zeta) p_g A_s, with the moment 2 sin(zeta) p_g
 * (xi_cg A_s - S_xi); times the shielding weight sigma. */
static void side_load(const sb_aero_ctx *c, const sb_pose *s, const pose_view *v, double sigma,
                      acc *a)
{
    if (!(sigma > 0.0) || !(c->side_A > 0.0)) return;
    wind ws;
    sbi_faces_wind_at(c, s, v->st, v->ct, c->side_xb, c->side_zb, &ws);
    double sz = sin(c->petal->zeta);
    double pg = sbi_faces_exposed_pressure(c, ws.M, fmax(-1.0, fmin(1.0, sz * ws.w_r))) - c->p_inf;
    double k = sigma * 2.0 * sz * pg;
    a->F_r += k * c->side_A;
    a->M += k * (c->petal->mp.xi_cg * c->side_A - c->side_Sxi);
}

/* The loads of every face of the section into a, each face in the wind at its centroid:
 * chamber, exposed, inner, cavity, ring underside and web faces by their blended pressure
 * models (docs/model.md s5), then the side faces. out->F_windward collects the inner face's
 * radial force. */
static void face_loads(const sb_aero_ctx *c, const sb_pose *s, const pose_view *v, const blend *b,
                       sb_loads *out, acc *a)
{
    const sb_petal *pt = c->petal;
    const sb_design *d = c->design;
    for (int i = 0; i < pt->nfaces; i++) {
        const sb_face *f = &pt->faces[i];
        const sb_aero_face *af = &c->face[i];
        wind w;
        switch (f->kind) {
        case SB_FACE_CHAMBER:
            face_wind(c, s, v, af, &w);
            add_unit(a, af->unit, b->chi_c * (sbi_faces_chamber_pressure(c, &w) - c->p_inf));
            exposed_face(c, af, &w, 1.0 - b->chi_c, a);
            break;
        case SB_FACE_EXPOSED:
            face_wind(c, s, v, af, &w);
            exposed_face(c, af, &w, 1.0, a);
            break;
        case SB_FACE_WINDWARD: {
            double before = a->F_r;
            if (b->g) {
                inner_load(c, b->g, v->ct, fmin(f->xi1, f->xi2), fmax(f->xi1, f->xi2),
                           b->chi * b->beta, a);
            } else if (d->model.windward != SB_WINDWARD_SHOCK_TRAIN && d->model.expansion &&
                       out->alpha < 0.0) {
                /* no gap model but an expansion setting: diverging inner face expands */
                double p = sbi_faces_expansion_pressure(v->w.M, c->p_inf, c->gamma, -out->alpha);
                add_unit(a, af->unit, b->chi * (p - c->p_inf));
            }
            if (b->chi < 1.0) {
                face_wind(c, s, v, af, &w);
                exposed_face(c, af, &w, 1.0 - b->chi, a);
            }
            out->F_windward += a->F_r - before;
            break;
        }
        case SB_FACE_CAVITY:
            cavity_load(c, s, v, b, a);
            break;
        case SB_FACE_VENTED:
            if (b->chi < 1.0 && d->model.far_field) {
                face_wind(c, s, v, af, &w);
                exposed_face(c, af, &w, 1.0 - b->chi, a);
            }
            break;
        default:
            break;
        }
    }
    if (b->chi < 1.0 && d->model.far_field)
        for (int i = 0; i < c->nweb; i++) {
            wind w;
            face_wind(c, s, v, &c->web[i], &w);
            exposed_face(c, &c->web[i], &w, c->web[i].weight * (1.0 - b->chi), a);
        }
    side_load(c, s, v, b->sigma, a);
}

int sb_aero_loads(const sb_aero_ctx *c, const sb_pose *s, const sb_aero_mode *m, sb_loads *out)
{
    return sb_aero_loads_sc(c, s, sin(s->theta), cos(s->theta), m, out);
}

int sb_aero_loads_sc(const sb_aero_ctx *c, const sb_pose *s, double st, double ct,
                     const sb_aero_mode *m, sb_loads *out)
{
    const sb_petal *pt = c->petal;
    const sb_design *d = c->design;
    pose_view v;
    view_of(c, s, st, ct, &v);
    acc a = {0, 0, 0};
    memset(out, 0, sizeof *out);
    out->regime = SB_REGIME_OFF;
    out->x_mr = -1.0;
    blend b = {NULL, gap_weight(c, &v, s->theta), viscous_weight(c, v.h_in), 1.0, 0.0};
    if (d->model.far_field) {
        /* the chamber is closed by the projectile until the scoop mouth (its foot: the inner
         * face's front end) has cleared by its own height; exposed once clear by twice it */
        b.chi_c = 1.0 - sb_smoothstep((v.h_in - c->h_m) / c->h_m);
        b.sigma = sb_smoothstep(lowest_clearance(pt, s, st, ct) / c->thickness);
    }
    /* the gap flow, where it carries weight (needed by the inner face and an open cavity) */
    sb_gap_flow gbuf;
    if (!(b.chi > 0.0)) {
        out->regime = SB_REGIME_FAR_FIELD;
        out->alpha = atan2(v.h_in - v.h_e, c->L_w * fabs(ct));
    } else if (d->model.windward == SB_WINDWARD_SHOCK_TRAIN) {
        sb_gap_in in;
        gap_input(c, &v, m, &in);
        out->alpha = atan2(v.h_in - v.h_e, in.Lw);
        if (b.beta > 0.0 || v.h_in <= 0.0 || v.h_in <= v.h_e) {
            sb_gap_solve(&in, &gbuf);
            if (b.beta > 0.0) b.g = &gbuf;
            out->regime = gbuf.regime;
            out->reflections = gbuf.reflections;
            out->x_mr = gbuf.x_mr;
        } else {
            out->regime = SB_REGIME_BLOCKED; /* converging and thinner than h_v / 2 */
        }
    } else {
        out->alpha = atan2(v.h_in - v.h_e, c->L_w * ct);
    }
    out->gap_weight = b.chi;
    out->viscous_weight = b.beta;
    out->chamber_weight = b.chi_c;
    out->side_weight = b.sigma;

    face_loads(c, s, &v, &b, out, &a);
    /* section axes -> body axes (x_b = -xi) -> frame F */
    double Fxb = -a.F_xi, Fzb = a.F_r;
    out->Fx = Fxb * v.ct - Fzb * v.st;
    out->Fz = Fxb * v.st + Fzb * v.ct;
    out->My = a.M;
    wind wcg;
    sbi_faces_relative_wind(c, s, st, ct, &wcg);
    out->M_rel = wcg.M;
    out->theta_rel = atan2(wcg.w_r, wcg.w_xi);
    out->h_in = v.h_in;
    out->h_e = v.h_e;
    if (!isfinite(out->Fx) || !isfinite(out->Fz) || !isfinite(out->My)) return SB_ERR_SOLVER;
    return SB_OK;
}

/* ---- mode flag and events ---- */

/* A started sealed gap's mass-flow margin, the same for the classifier and the event function:
 * of the inviscid channel (the gap flow has no viscous limit: the loads' viscous weight is
 * applied outside it). */
static double sealed_massflow_margin(const sb_gap_in *in, double gamma)
{
    sb_gap_flow g;
    sb_gap_solve(in, &g);
    return sbi_gap_massflow_margin(&g, gamma);
}

/* The detachment margin of the gap at a pose, tan theta_max(M_rel) - tan alpha (by tangents,
 * no atan2); -1 at M_rel <= 1. */
static double detach_margin(const sb_aero_ctx *c, const pose_view *v, const sb_gap_in *in)
{
    double ttm = 0.0;
    if (!(v->w.M > 1.0) || sb_gas_tan_theta_max(v->w.M, c->gamma, &ttm, NULL) != SB_OK) return -1.0;
    return ttm - (in->h_in - in->h_e) / in->Lw;
}

/* The sealed gap's event function, whose sign the classifier reads too: started, the smaller of
 * the mass-flow margin and the detachment margin (it unstarts at either); unstarted, the
 * smaller of h_e - K h_in (scaled by the petal length; the Kantrowitz restart) and the
 * detachment margin. */
static double sealed_event(const sb_aero_ctx *c, const pose_view *v, int started)
{
    sb_aero_mode tmp = {started};
    sb_gap_in in;
    gap_input(c, v, &tmp, &in);
    if (!(in.Lw > 0.0)) return -1.0;
    double dm = detach_margin(c, v, &in);
    if (started) return fmin(sealed_massflow_margin(&in, c->gamma), dm);
    double K = sbi_gap_kantrowitz_ratio(v->w.M, c->gamma);
    return fmin((in.h_e - K * in.h_in) / c->petal->xi_heel, dm);
}

void sb_aero_classify(const sb_aero_ctx *c, const sb_pose *s, const sb_aero_mode *prev,
                      sb_aero_mode *out)
{
    sb_aero_classify_sc(c, s, sin(s->theta), cos(s->theta), prev, out);
}

void sb_aero_classify_sc(const sb_aero_ctx *c, const sb_pose *s, double st, double ct,
                         const sb_aero_mode *prev, sb_aero_mode *out)
{
    if (c->design->model.venting != SB_VENT_NONE) {
        out->started = 1;
        return;
    }
    pose_view v;
    view_of(c, s, st, ct, &v);
    /* the seated, closed gap starts as a dead-end cavity; afterwards the flag keeps its
     * hysteresis: an open, converging gap starts when the restart test passes and unstarts
     * when the started test fails */
    out->started = prev ? prev->started : 0;
    if (v.h_in > 0.0 && v.h_e > 0.0 && v.h_in > v.h_e && ct > 0.0) {
        if (!out->started && sealed_event(c, &v, 0) > 0.0) out->started = 1;
        if (out->started && sealed_event(c, &v, 1) < 0.0) out->started = 0;
    }
}

void sb_aero_events(const sb_aero_ctx *c, const sb_pose *s, const sb_aero_mode *m, double *g)
{
    sb_aero_events_sc(c, s, sin(s->theta), cos(s->theta), m, g);
}

void sb_aero_events_sc(const sb_aero_ctx *c, const sb_pose *s, double st, double ct,
                       const sb_aero_mode *m, double *g)
{
    for (int i = 0; i < SB_AERO_NEVENTS; i++)
        g[i] = 1.0;
    if (c->design->model.windward != SB_WINDWARD_SHOCK_TRAIN) return;
    pose_view v;
    view_of(c, s, st, ct, &v);
    int sealed = c->design->model.venting == SB_VENT_NONE;
    /* the sealed inlet's test, continuous wherever the channel is defined (cos theta > 0), so
     * that its flag changes at its own roots only */
    if (sealed && ct > 0.0) g[SB_AEV_SEALED] = sealed_event(c, &v, m->started);
    if (!(gap_weight(c, &v, s->theta) > 0.0)) return;
    sb_gap_in in;
    gap_input(c, &v, m, &in);
    double scale = c->petal->xi_heel; /* lengths scaled by the petal length */
    /* the opening and the convergence of the gap are discontinuities only of the sealed gap
     * (dead end / unstarted against diverging) and of the inviscid gap (a train at once) */
    if (sealed || !(c->h_v > 0.0)) {
        g[SB_AEV_GAP_OPEN] = in.h_in / scale;
        g[SB_AEV_CONVERGENCE] = (in.h_in - in.h_e) / scale;
    }
    if (in.h_in > 0.0 && in.h_in - in.h_e > 0.0) { /* open and converging (alpha > 0) */
        if (!(viscous_weight(c, in.h_in) > 0.0)) return;
        /* only the regime and the cell-cap test: the events need no shock train */
        sb_gap_flow gf;
        if (!sbi_gap_regime_before_train(&in, &gf)) {
            gap_train_start st0;
            if (sbi_gap_train_surely_within_cap(&in, &gf))
                gf.regime = SB_REGIME_ATTACHED;
            else
                gf.regime = sbi_gap_train_beyond_cap(&in, &gf, &st0) ? SB_REGIME_QUASI1D
                                                                     : SB_REGIME_ATTACHED;
            g[SB_AEV_CELL_CAP] = (gf.x_cap - gf.x_end) / scale;
        }
    }
}
