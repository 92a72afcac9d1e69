/* aero.c: aerodynamic loads on a petal (docs/model.md sections 5-7): the loads' context, the
 * assembly of sb_aero_loads over the faces of the section, the inner face and the cavity under
 * the gap flow, the clearances of a pose, and the mode flags (sb_aero_classify) and event
 * functions (sb_aero_events) of the flow.
 * Each face of the section carries one pressure model: chamber faces the normal-shock
 * stagnation pressure scaled by cos^2 of the relative-wind angle, exposed faces a pressure by
 * their inclination to the relative wind (tangent wedge, Newtonian blend, p_inf or
 * Prandtl-Meyer; faces.c), the inner face the gap flow under the petal (oblique-shock train with
 * a terminal Mach reflection, detached subsonic flow, closed and sealed gaps; gap.c), vented
 * faces p_inf. Forces are integrated over the 120 deg sector in closed form for straight faces
 * with uniform pressure, from the pressure moments of the continuous gap distributions
 * (gap_moments.c) for the inner face, and by composite Gauss-Legendre quadrature for the
 * cavity. All loads are relative to p_inf. The relative wind is the one at the CG (the q x r
 * term is left out, docs/model.md s5).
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

/* ---- integration of the inner face and the cavity ---- */

/* Inner face piece [xi1, xi2] (xi1 < xi2) at r_p under the gap pressure, from the gauge
 * pressure's moments (gap_moments.c: cells in closed form, continuous distributions in
 * Mach-number space); up to the closure point x_end. The element of the inner face has normal
 * (0, -1), so F_r = 2 sin(zeta) r_p int pg ds and M = 2 sin(zeta) r_p int pg (xi_cg - xi) ds,
 * xi = xi_w0 + s. */
static void inner_load(const sb_aero_ctx *c, const sb_gap_flow *g, double xi1, double xi2, acc *a)
{
    const sb_petal *pt = c->petal;
    double s1 = xi1 - pt->xi_w0, s2 = fmin(xi2 - pt->xi_w0, g->x_end);
    if (s2 <= s1) return;
    double G0, G1;
    sb_gap_pressure_moments(g, c->gamma, c->p_inf, s1, s2, &G0, &G1);
    double k = 2.0 * sin(pt->zeta) * pt->r_p;
    a->F_r += k * G0;
    a->M += k * ((pt->mp.xi_cg - pt->xi_w0) * G0 - G1);
}

/* Cavity face r = r_p + h sin(pi (xi - xi_c)/l), traversed from xi_c + l to xi_c (clockwise
 * outline), by Gauss-Legendre quadrature: under the pressure p_of (the gap's at each point, g;
 * g NULL: a unit gauge pressure, for the unit load of a pressurised cavity). */
static void cavity_quadrature(const sb_aero_ctx *c, const sb_gap_flow *g, acc *a)
{
    const sb_petal *pt = c->petal;
    double xc = pt->xi_c, l = pt->cav_l, h = pt->cav_h;
    double hp = l / QUAD_PANELS;
    for (int k = 0; k < QUAD_PANELS; k++) {
        double mid = xc + (k + 0.5) * hp;
        for (int q = 0; q < 4; q++) {
            double xi = mid + 0.5 * hp * GL_X[q];
            double w = 0.5 * hp * GL_W[q];
            double ph = SB_PI * (xi - xc) / l;
            double r = pt->r_p + h * sin(ph);
            double drdxi = h * SB_PI / l * cos(ph);
            /* traversal dxi = -w, dr = -drdxi w; normal*ds = (-dr, dxi) */
            double nds_xi = drdxi * w, nds_r = -w;
            double pg = g ? sb_gap_pressure_at(g, c->gamma, xi - pt->xi_w0) - c->p_inf : 1.0;
            faces_elem(pt, xi, r, nds_xi, nds_r, pg, a);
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

/* The unit loads of the straight faces and of the cavity (sb_aero_ctx_init). */
static void unit_loads(sb_aero_ctx *c)
{
    const sb_petal *pt = c->petal;
    for (int i = 0; i < pt->nfaces && i < SB_MAX_FACES; i++) {
        const sb_face *f = &pt->faces[i];
        acc u = {0, 0, 0};
        faces_seg_uniform(pt, f->xi1, f->r1, f->xi2, f->r2, f->n_xi, f->n_r, 1.0, &u);
        c->face_unit[i][0] = u.F_xi;
        c->face_unit[i][1] = u.F_r;
        c->face_unit[i][2] = u.M;
    }
    acc u = {0, 0, 0};
    if (pt->has_cavity) cavity_quadrature(c, NULL, &u);
    c->cavity_unit[0] = u.F_xi;
    c->cavity_unit[1] = u.F_r;
    c->cavity_unit[2] = u.M;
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
    unit_loads(c);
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

/* The view of pose s (st, ct: sine and cosine of its pitch): the relative wind, the gap
 * heights. */
static void view_of(const sb_aero_ctx *c, const sb_pose *s, double st, double ct, pose_view *v)
{
    const sb_petal *p = c->petal;
    v->st = st;
    v->ct = ct;
    faces_relative_wind(c, s, v->st, v->ct, &v->w);
    v->h_in = sb_point_clearance_sc(p, s, v->st, v->ct, p->xi_w0, p->r_p);
    v->h_e = sb_point_clearance_sc(p, s, v->st, v->ct, p->xi_heel, p->r_p);
}

/* The gap's inputs at a pose. */
static void gap_input(const sb_aero_ctx *c, const pose_view *v, const sb_aero_mode *m,
                      sb_gap_in *in)
{
    const sb_design *d = c->design;
    in->h_in = v->h_in;
    in->h_e = v->h_e;
    in->M1 = v->w.M;
    in->p1 = c->p_inf;
    in->gamma = c->gamma;
    in->Lw = c->petal->xi_heel - c->petal->xi_w0;
    in->h_v = c->h_v;
    in->venting = d->model.venting;
    in->started = m->started;
    in->detached = m->detached;
    in->max_cells = d->model.max_cells;
    in->train_table = d->model.train_table;
    in->skip_totals =
        d->model.venting != SB_VENT_NONE; /* only the sealed gap's margin needs them */
}

/* The loads of every face of the section into a: chamber and exposed faces by their pressure
 * models, the inner face under the gap flow g (NULL: none) or as an exposed face when it faces
 * away, the cavity under the chamber pressure or the gap flow. out->F_windward collects the
 * inner face's radial force. */
static void face_loads(const sb_aero_ctx *c, const wind *w, double pch, int face_away,
                       const sb_gap_flow *g, sb_loads *out, acc *a)
{
    const sb_petal *pt = c->petal;
    const sb_design *d = c->design;
    for (int i = 0; i < pt->nfaces; i++) {
        const sb_face *f = &pt->faces[i];
        switch (f->kind) {
        case SB_FACE_CHAMBER:
            add_unit(a, c->face_unit[i], pch - c->p_inf);
            break;
        case SB_FACE_EXPOSED: {
            double sd = fmax(-1.0, fmin(1.0, -(f->n_xi * w->w_xi + f->n_r * w->w_r)));
            add_unit(a, c->face_unit[i], faces_exposed_pressure(c, w->M, sd) - c->p_inf);
            break;
        }
        case SB_FACE_WINDWARD:
            if (face_away) {
                double sd = fmax(-1.0, fmin(1.0, -(f->n_xi * w->w_xi + f->n_r * w->w_r)));
                add_unit(a, c->face_unit[i], faces_exposed_pressure(c, w->M, sd) - c->p_inf);
            } else if (g) {
                double before = a->F_r;
                inner_load(c, g, fmin(f->xi1, f->xi2), fmax(f->xi1, f->xi2), a);
                out->F_windward += a->F_r - before;
            } else if (d->model.expansion && out->alpha < 0.0) {
                /* no gap model but an expansion setting: diverging inner face expands */
                double p = faces_expansion_pressure(w->M, c->p_inf, c->gamma, -out->alpha);
                add_unit(a, c->face_unit[i], p - c->p_inf);
            }
            break;
        case SB_FACE_CAVITY:
            if (pt->cav_pressurised)
                add_unit(a, c->cavity_unit, pch - c->p_inf);
            else if (g && !face_away)
                cavity_quadrature(c, g, a);
            break;
        case SB_FACE_VENTED:
        default:
            break;
        }
    }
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
    const wind w = v.w;
    acc a = {0, 0, 0};
    double pch = faces_chamber_pressure(c, &w);

    /* the gap flow (needed by the inner face and an open cavity) */
    sb_gap_flow *g = NULL;
    sb_gap_flow gbuf;
    memset(out, 0, sizeof *out);
    out->regime = SB_REGIME_OFF;
    out->x_mr = -1.0;
    /* the gap is a channel only while the inner face faces the projectile (|theta| < 90 deg);
     * beyond, the inner face is an exposed face like any other */
    int face_away = v.ct <= 0.0;
    if (face_away) {
        out->regime = SB_REGIME_FACE_AWAY;
        out->alpha = 0.0;
    } else if (d->model.windward == SB_WINDWARD_SHOCK_TRAIN) {
        sb_gap_in in;
        gap_input(c, &v, m, &in);
        sb_gap_solve(&in, &gbuf);
        g = &gbuf;
        out->regime = g->regime;
        out->reflections = g->reflections;
        out->x_mr = g->x_mr;
        out->alpha = g->alpha;
    } else {
        out->alpha = atan2(v.h_in - v.h_e, pt->xi_heel - pt->xi_w0);
    }

    face_loads(c, &w, pch, face_away, g, out, &a);
    /* section axes -> body axes (x_b = -xi) -> frame F */
    double Fxb = -a.F_xi, Fzb = a.F_r;
    out->Fx = Fxb * v.ct - Fzb * v.st;
    out->Fz = Fxb * v.st + Fzb * v.ct;
    out->My = a.M;
    out->M_rel = w.M;
    out->theta_rel = atan2(w.w_r, w.w_xi);
    out->h_in = v.h_in;
    out->h_e = v.h_e;
    if (!isfinite(out->Fx) || !isfinite(out->Fz) || !isfinite(out->My)) return SB_ERR_SOLVER;
    return SB_OK;
}

/* A started sealed gap's mass-flow margin: of the inviscid channel (no viscous limit), the same
 * for the classifier and the event function. */
static double sealed_massflow_margin(const sb_gap_in *in, double gamma)
{
    sb_gap_in inv = *in;
    sb_gap_flow g;
    inv.h_v = 0.0;
    sb_gap_solve(&inv, &g);
    return gap_massflow_margin(&g, gamma);
}

/* ---- mode flags and events ---- */

void sb_aero_classify(const sb_aero_ctx *c, const sb_pose *s, const sb_aero_mode *prev,
                      sb_aero_mode *out)
{
    sb_aero_classify_sc(c, s, sin(s->theta), cos(s->theta), prev, out);
}

/* The detachment margin of the gap at a pose, tan theta_max(M_rel) - tan alpha: the event
 * function of the detached flag, whose sign the classifier reads (the same value, so that the two
 * agree bit for bit); by tangents, with no atan2. *ok = 0 (and 0 returned) at M_rel <= 1. */
static double detach_margin(const sb_aero_ctx *c, const pose_view *v, int *ok)
{
    double ta = (v->h_in - v->h_e) / (c->petal->xi_heel - c->petal->xi_w0), ttm = 0.0;
    *ok = v->w.M > 1.0 && sb_gas_tan_theta_max(v->w.M, c->gamma, &ttm, NULL) == SB_OK;
    return *ok ? ttm - ta : 0.0;
}

/* The detached flag at a pose: no supersonic relative wind, or a margin <= 0. */
static int detached_at(const sb_aero_ctx *c, const pose_view *v)
{
    int ok;
    double margin = detach_margin(c, v, &ok);
    return !ok || margin <= 0.0;
}

void sb_aero_classify_sc(const sb_aero_ctx *c, const sb_pose *s, double st, double ct,
                         const sb_aero_mode *prev, sb_aero_mode *out)
{
    pose_view v;
    view_of(c, s, st, ct, &v);
    const wind w = v.w;
    double h_in = v.h_in, h_e = v.h_e;
    out->detached = detached_at(c, &v);
    if (c->design->model.venting == SB_VENT_NONE) {
        /* the seated, closed gap starts as a dead-end cavity; afterwards the flag keeps its
         * hysteresis */
        out->started = prev ? prev->started : 0;
        if (h_in > 0.0 && h_e > 0.0 && !out->detached) {
            if (!out->started && h_e / h_in > gap_kantrowitz_ratio(w.M, c->gamma)) out->started = 1;
            if (out->started) {
                sb_aero_mode tmp = *out;
                sb_gap_in in;
                gap_input(c, &v, &tmp, &in);
                if (sealed_massflow_margin(&in, c->gamma) < 0.0) out->started = 0;
            }
        }
    } else {
        out->started = 1;
    }
}

int sb_aero_detached_sc(const sb_aero_ctx *c, const sb_pose *s, double st, double ct)
{
    pose_view v;
    view_of(c, s, st, ct, &v);
    return detached_at(c, &v);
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
    g[SB_AEV_FACE_AWAY] = ct;
    if (c->design->model.windward != SB_WINDWARD_SHOCK_TRAIN || g[SB_AEV_FACE_AWAY] <= 0.0) return;
    pose_view v;
    view_of(c, s, st, ct, &v);
    const wind w = v.w;
    sb_gap_in in;
    gap_input(c, &v, m, &in);
    double scale = c->petal->xi_heel; /* lengths scaled by the petal length */
    g[SB_AEV_GAP_OPEN] = in.h_in / scale;
    g[SB_AEV_CONVERGENCE] = (in.h_in - in.h_e) / scale;
    g[SB_AEV_VISCOUS] = (in.h_in - in.h_v) / scale;
    int ok;
    double margin = detach_margin(c, &v, &ok);
    if (ok) g[SB_AEV_DETACH] = margin;
    if (in.h_in > 0.0 && in.h_in - in.h_e > 0.0) { /* open and converging (alpha > 0) */
        /* only the regime and the cell-cap test: the events need no shock train */
        sb_gap_flow gf;
        if (!gap_regime_before_train(&in, &gf)) {
            gap_train_start st;
            if (gap_train_surely_within_cap(&in, &gf))
                gf.regime = SB_REGIME_ATTACHED;
            else
                gf.regime =
                    gap_train_beyond_cap(&in, &gf, &st) ? SB_REGIME_QUASI1D : SB_REGIME_ATTACHED;
        }
        if (c->design->model.venting == SB_VENT_NONE && in.h_e > 0.0 && !m->detached) {
            if (m->started)
                g[SB_AEV_SEALED] = sealed_massflow_margin(&in, c->gamma);
            else
                g[SB_AEV_SEALED] = in.h_e / in.h_in - gap_kantrowitz_ratio(w.M, c->gamma);
        }
        if (gf.regime == SB_REGIME_QUASI1D || gf.regime == SB_REGIME_ATTACHED ||
            gf.regime == SB_REGIME_MACH_REFLECTION)
            g[SB_AEV_CELL_CAP] = (gf.x_cap - gf.x_end) / scale;
    }
}
