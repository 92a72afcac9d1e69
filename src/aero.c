/* aero.c: aerodynamic loads on a petal (MODEL.md sections 3 and 4).
 * Depends on geometry.h (the faces), gasdyn.h (shocks, expansions, area-Mach) and design.h.
 *
 * Each face of the section carries one pressure model: chamber faces the normal-shock
 * stagnation pressure scaled by cos^2 of the relative-wind angle, exposed faces a pressure by
 * their inclination to the relative wind (tangent wedge, Newtonian blend, p_inf or
 * Prandtl-Meyer), the inner face the gap flow under the petal (oblique-shock train with a
 * terminal Mach reflection, detached subsonic flow, closed and sealed gaps), vented faces p_inf.
 * Forces are integrated over the 120 deg sector in closed form for straight faces with uniform
 * pressure and by composite Gauss-Legendre quadrature otherwise. All loads are relative to
 * p_inf. The relative wind is the one at the CG (the q x r term is left out, MODEL.md 3.2). */
#include "aero.h"

#include <math.h>
#include <string.h>

#include "gasdyn.h"

static const char *const regime_names[SB_REGIME_COUNT] = {
    "off",      "no-gap",   "diverging", "attached", "mach-reflection",
    "quasi-1d", "detached", "unstarted", "closed",   "face-away"};

const char *sb_regime_name(sb_regime r)
{
    return (r >= 0 && r < SB_REGIME_COUNT) ? regime_names[r] : "unknown";
}

/* 4-point Gauss-Legendre nodes and weights on [-1, 1]. */
static const double GL_X[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                               0.8611363115940526};
static const double GL_W[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                               0.3478548451374538};
/* Panels for the quadrature of continuous gap distributions and of the cavity. Measured with
 * 4 points a panel (README, "Numerical accuracy"): the quasi-1-D distribution integrates to
 * < 1e-9 relative, the detached one (square-root behaviour at the sonic exit) to < 1e-4. */
#define QUAD_PANELS 8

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
    return SB_OK;
}

/* ---- relative wind ---- */

typedef struct wind {
    double w_xi, w_r; /* unit vector of the air's motion relative to the petal, section axes */
    double M;         /* relative Mach number */
    double theta_rel; /* angle of the relative wind to the petal axis */
} wind;

static void relative_wind(const sb_aero_ctx *c, const sb_pose *s, wind *w)
{
    double ct = cos(s->theta), st = sin(s->theta);
    /* air velocity relative to the petal in F: (-V - vx, -vz); section axes xi = -x_b, r = z_b */
    double ax = c->V + s->vx, az = s->vz;
    double wxi = ax * ct + az * st;
    double wr = ax * st - az * ct;
    double speed = hypot(wxi, wr);
    w->M = speed / c->a_inf;
    w->w_xi = wxi / speed;
    w->w_r = wr / speed;
    w->theta_rel = atan2(wr, wxi);
}

/* ---- face pressures ---- */

/* Pitot pressure behind a normal shock at M (isentropic stagnation when subsonic). */
static double stagnation_pressure(double M, double gamma, double p)
{
    if (M >= 1.0) {
        sb_normal_shock ns;
        if (sb_gas_normal_shock(M, gamma, &ns) == SB_OK) return p * ns.p02_p1;
    }
    sb_isentropic is;
    if (sb_gas_isentropic(M, gamma, &is) == SB_OK) return p / is.p_p0;
    return p;
}

static double chamber_pressure(const sb_aero_ctx *c, const wind *w)
{
    if (fabs(w->theta_rel) >= M_PI / 2) return c->p_inf;
    double ct = cos(w->theta_rel);
    double p02 = stagnation_pressure(w->M, c->gamma, c->p_inf);
    return c->p_inf + c->design->model.eta * (p02 - c->p_inf) * ct * ct;
}

/* Prandtl-Meyer expansion from (M, p) through a turn of dnu; vacuum beyond nu_max. */
static double expansion_pressure(double M, double p, double gamma, double dnu)
{
    double nu1, M2;
    if (M < 1.0 || sb_gas_prandtl_meyer(M, gamma, &nu1) != SB_OK) return p;
    if (sb_gas_prandtl_meyer_inverse(nu1 + dnu, gamma, &M2) != SB_OK) return 0.0;
    sb_isentropic i1, i2;
    sb_gas_isentropic(M, gamma, &i1);
    sb_gas_isentropic(M2, gamma, &i2);
    return p * i2.p_p0 / i1.p_p0;
}

/* Exposed face at inclination delta (rad) to a wind of Mach M: MODEL.md 3.2. */
static double exposed_pressure(const sb_aero_ctx *c, double M, double delta)
{
    double g = c->gamma, p = c->p_inf;
    if (delta <= 0.0) return c->design->model.expansion ? expansion_pressure(M, p, g, -delta) : p;
    double tmax, bmax;
    if (M <= 1.0 || sb_gas_theta_max(M, g, &tmax, &bmax) != SB_OK) {
        /* subsonic relative wind: Newtonian between p_inf and the stagnation pressure */
        double sd = sin(delta);
        return p + (stagnation_pressure(M, g, p) - p) * sd * sd;
    }
    sb_oblique_shock os;
    if (delta < tmax && sb_gas_oblique_shock(M, delta, g, 0, &os) == SB_OK) return p * os.p2_p1;
    /* Newtonian-type blend, continuous at theta_max, p02 at 90 deg */
    double pw = p;
    if (sb_gas_oblique_shock(M, tmax, g, 0, &os) == SB_OK) pw = p * os.p2_p1;
    double p02 = stagnation_pressure(M, g, p);
    double s2 = sin(delta) * sin(delta), s2m = sin(tmax) * sin(tmax);
    return pw + (p02 - pw) * (s2 - s2m) / (1.0 - s2m);
}

/* ---- integrated loads of a face ---- */

typedef struct acc {
    double F_xi, F_r, M; /* section axes (xi rearward, r outward), moment nose-up about CG */
} acc;

/* Straight segment (xi1,r1)-(xi2,r2) with outward normal (n_xi, n_r) and uniform gauge
 * pressure pg, revolved over [-zeta, zeta] (MODEL.md section 4, closed forms). */
static void seg_uniform(const sb_petal *pt, double xi1, double r1, double xi2, double r2,
                        double n_xi, double n_r, double pg, acc *a)
{
    if (pg == 0.0) return;
    double len = hypot(xi2 - xi1, r2 - r1);
    if (len <= 0.0) return;
    double z = pt->zeta, sz = sin(z);
    double Ir = len * (r1 + r2) / 2.0;
    double Ixr = len * (2 * xi1 * r1 + xi1 * r2 + xi2 * r1 + 2 * xi2 * r2) / 6.0;
    double Irr = len * (r1 * r1 + r1 * r2 + r2 * r2) / 3.0;
    double xc = pt->mp.xi_cg, rc = pt->mp.r_cg;
    a->F_xi += -pg * n_xi * 2.0 * z * Ir;
    a->F_r += -pg * n_r * 2.0 * sz * Ir;
    a->M +=
        -pg * n_r * 2.0 * sz * (xc * Ir - Ixr) - pg * n_xi * (2.0 * sz * Irr - 2.0 * z * rc * Ir);
}

/* Load density of a surface element at (xi, r) with normal*ds = (nds_xi, nds_r), gauge pg. */
static void elem(const sb_petal *pt, double xi, double r, double nds_xi, double nds_r, double pg,
                 acc *a)
{
    double z = pt->zeta, sz = sin(z);
    a->F_xi += -pg * nds_xi * 2.0 * z * r;
    a->F_r += -pg * nds_r * 2.0 * sz * r;
    a->M += -pg * nds_r * 2.0 * sz * (pt->mp.xi_cg - xi) * r -
            pg * nds_xi * (2.0 * sz * r * r - 2.0 * z * pt->mp.r_cg * r);
}

/* ---- the gap flow under the petal (MODEL.md 3.3) ---- */

int sb_train_regular_count(double M1, double alpha, double gamma, int cap)
{
    double M = M1;
    for (int k = 0; k < cap; k++) {
        double tmax, bmax;
        if (M <= 1.0 || sb_gas_theta_max(M, gamma, &tmax, &bmax) != SB_OK || alpha >= tmax)
            return k;
        sb_oblique_shock os;
        if (sb_gas_oblique_shock(M, alpha, gamma, 0, &os) != SB_OK) return k;
        M = os.M2;
    }
    return cap;
}

/* theta_max(M) = alpha solved for M > 1 by bisection (|dM| < 1e-12); theta_max rises with M. */
static double mach_of_theta_max(double alpha, double gamma)
{
    double lo = 1.0, hi = 50.0;
    for (int i = 0; i < 60; i++) {
        double mid = 0.5 * (lo + hi), t, b;
        if (sb_gas_theta_max(mid, gamma, &t, &b) != SB_OK || t < alpha)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

static double normal_shock_p_ratio(double M, double gamma)
{
    sb_normal_shock ns;
    return (M > 1.0 && sb_gas_normal_shock(M, gamma, &ns) == SB_OK) ? ns.p2_p1 : 1.0;
}

static double total_pressure(double M, double p, double gamma)
{
    sb_isentropic is;
    return sb_gas_isentropic(M, gamma, &is) == SB_OK ? p / is.p_p0 : p;
}

/* Cell cap used internally: the design's cap, at most SB_TRAIN_MAX. */
static int cell_cap(int max_cells)
{
    return max_cells < 1 ? 1 : (max_cells > SB_TRAIN_MAX ? SB_TRAIN_MAX : max_cells);
}

/* Subsonic total-pressure distribution with a sonic exit: A/A* = h(s)/h_e. */
static void set_subsonic(sb_gap_flow *g, sb_regime r, double p0)
{
    g->regime = r;
    g->continuous = 1;
    g->p0 = p0;
}

int sb_gap_solve(double M1, double p1, double gamma, double h_in, double h_e, double Lw,
                 sb_gap_venting venting, int started, int n_regular, int max_cells, int detached,
                 sb_gap_flow *g)
{
    g->ncells = 0;
    g->continuous = 0;
    g->M1 = M1;
    g->p1 = p1;
    g->h_in = h_in;
    g->h_e = h_e;
    g->Lw = Lw;
    g->alpha = atan2(h_in - h_e, Lw);
    g->x_end = Lw;
    g->x_mr = -1.0;
    g->reflections = 0;
    g->p0_exit = total_pressure(M1, p1, gamma);
    g->x_cap = 2.0 * Lw;
    g->s_mr = Lw;
    g->p_mr = p1;
    g->M_last = g->M_term = M1;
    g->margin_min = 1.0;
    g->p0 = p1;
    double alpha = g->alpha;
    if (h_in <= 0.0) {
        g->regime = (h_e <= 0.0) ? SB_REGIME_NO_GAP : SB_REGIME_DIVERGING;
        return SB_OK;
    }
    if (alpha <= 0.0) {
        g->regime = SB_REGIME_DIVERGING;
        return SB_OK;
    }
    double ta = tan(alpha);
    int closed = h_e <= 0.0;
    if (closed) g->x_end = fmin(Lw, h_in / ta);
    double p02 = stagnation_pressure(M1, gamma, p1);
    if (venting == SB_VENT_NONE) {
        if (closed) {
            /* sealed dead-end cavity: stagnation pressure to the closure point */
            g->regime = SB_REGIME_CLOSED;
            g->ncells = 1;
            g->xb[0] = 0.0;
            g->xb[1] = g->x_end;
            g->pc[0] = p02;
            return SB_OK;
        }
        if (detached) {
            set_subsonic(g, SB_REGIME_DETACHED, p02);
            return SB_OK;
        }
        if (!started) {
            set_subsonic(g, SB_REGIME_UNSTARTED, p02);
            return SB_OK;
        }
    } else if (detached) {
        if (closed) {
            /* closed with alpha > theta_max: normal-shock pressure held to the closure point */
            g->regime = SB_REGIME_CLOSED;
            g->ncells = 1;
            g->xb[0] = 0.0;
            g->xb[1] = g->x_end;
            g->pc[0] = p1 * normal_shock_p_ratio(M1, gamma);
            return SB_OK;
        }
        set_subsonic(g, SB_REGIME_DETACHED, p02);
        return SB_OK;
    }

    /* Attached: the regular train. Odd shocks leave the face (flow parallel to the axis),
     * even shocks leave the projectile (flow parallel to the face). Face cells: the face
     * between successive arrivals of even shocks carries the pressure behind the odd shock
     * that leaves there. */
    int cap = cell_cap(max_cells);
    double x_end = g->x_end;
    /* Cell-count test, continuous in the state: the first cell (face front end to the first
     * return of the reflected shock) times the cap against the face length. */
    int quasi1d = 0;
    if (n_regular >= 2) {
        sb_oblique_shock o1, o2;
        if (sb_gas_oblique_shock(M1, alpha, gamma, 0, &o1) == SB_OK &&
            sb_gas_oblique_shock(o1.M2, alpha, gamma, 0, &o2) == SB_OK) {
            double xp1 = h_in / tan(o1.beta), tb = tan(o2.beta - alpha);
            double x_first = (h_in + xp1 * tb) / (tb + ta);
            g->x_cap = cap * x_first;
            quasi1d = g->x_cap < x_end;
        }
    }
    double M = M1, p = p1, M_prev = M1;
    double xf = 0.0; /* origin of the current odd shock on the face */
    int nshock = 0;
    g->xb[0] = 0.0;
    for (; !quasi1d;) {
        if (g->ncells >= SB_TRAIN_MAX - 1) {
            /* array full (cells shrinking toward a closure point): the last cell's pressure
             * is held to the end */
            g->xb[g->ncells] = x_end;
            break;
        }
        /* odd shock from the face at xf */
        double hf = h_in - xf * ta;
        if (nshock >= n_regular) {
            /* Mach reflection at xf: subsonic, normal-shock pressure held to the end */
            g->M_last = M_prev;
            g->M_term = M;
            g->pc[g->ncells] = p * normal_shock_p_ratio(M, gamma);
            g->xb[++g->ncells] = x_end;
            g->x_mr = xf;
            g->regime = SB_REGIME_MACH_REFLECTION;
            g->reflections = nshock > 0 ? nshock - 1 : 0;
            sb_normal_shock ns;
            if (M > 1.0 && sb_gas_normal_shock(M, gamma, &ns) == SB_OK)
                g->p0_exit = total_pressure(M, p, gamma) * ns.p02_p01;
            return SB_OK;
        }
        sb_oblique_shock os;
        if (sb_gas_oblique_shock(M, alpha, gamma, 0, &os) != SB_OK) {
            /* beyond theta_max while the frozen flags say regular (just past an event) */
            double tm, bm;
            sb_gas_theta_max(M, gamma, &tm, &bm);
            sb_gas_oblique_shock(M, tm, gamma, 0, &os);
            os.theta_max = tm;
        }
        g->margin_min = fmin(g->margin_min, os.theta_max - alpha);
        nshock++;
        double Ma = os.M2, pa = p * os.p2_p1;
        double xp = xf + hf / tan(os.beta); /* impingement on the projectile */
        if (xp >= x_end) {
            g->pc[g->ncells] = pa;
            g->xb[++g->ncells] = x_end;
            M = Ma;
            p = pa;
            break;
        }
        /* even shock from the projectile at xp */
        if (nshock >= n_regular) {
            /* Mach reflection at the projectile: stem across the gap at xp */
            g->M_last = M;
            g->M_term = Ma;
            g->pc[g->ncells] = pa;
            g->xb[++g->ncells] = xp;
            g->pc[g->ncells] = pa * normal_shock_p_ratio(Ma, gamma);
            g->xb[++g->ncells] = x_end;
            g->x_mr = xp;
            g->regime = SB_REGIME_MACH_REFLECTION;
            g->reflections = nshock - 1;
            sb_normal_shock ns;
            if (Ma > 1.0 && sb_gas_normal_shock(Ma, gamma, &ns) == SB_OK)
                g->p0_exit = total_pressure(Ma, pa, gamma) * ns.p02_p01;
            return SB_OK;
        }
        sb_oblique_shock os2;
        if (sb_gas_oblique_shock(Ma, alpha, gamma, 0, &os2) != SB_OK) {
            double tm, bm;
            sb_gas_theta_max(Ma, gamma, &tm, &bm);
            sb_gas_oblique_shock(Ma, tm, gamma, 0, &os2);
            os2.theta_max = tm;
        }
        g->margin_min = fmin(g->margin_min, os2.theta_max - alpha);
        nshock++;
        double tb = tan(os2.beta - alpha);
        double xf2 = (h_in + xp * tb) / (tb + ta); /* arrival on the face */
        g->pc[g->ncells] = pa;
        if (xf2 >= x_end) {
            g->xb[++g->ncells] = x_end;
            M = os2.M2;
            p = pa * os2.p2_p1;
            break;
        }
        g->xb[++g->ncells] = xf2;
        M_prev = Ma;
        M = os2.M2;
        p = pa * os2.p2_p1;
        xf = xf2;
    }
    if (quasi1d) {
        /* Quasi-1-D limit of the train (thin gap): the weak-wave train in a converging channel
         * tends to isentropic area-change compression, dA/A = sqrt(M^2-1) dnu with a turn of
         * 2 alpha per cell (see README). The train ends where theta_max(M) = alpha, in the
         * normal-shock pressure of the Mach-reflection rule, held to the end. */
        g->regime = SB_REGIME_QUASI1D;
        g->continuous = 1;
        g->ncells = 0;
        double tmax1, b1;
        sb_gas_theta_max(M1, gamma, &tmax1, &b1);
        double Mmr = mach_of_theta_max(alpha, gamma);
        sb_isentropic i1, imr;
        sb_gas_isentropic(M1, gamma, &i1);
        sb_gas_isentropic(Mmr, gamma, &imr);
        /* position where A/A* has fallen to that of Mmr: h(s)/h_in = (A/A*)(Mmr)/(A/A*)(M1) */
        double hr = imr.A_Astar / i1.A_Astar;
        g->s_mr = fmin(x_end, (h_in - hr * h_in) / ta);
        g->p_mr = p1 * (imr.p_p0 / i1.p_p0) * normal_shock_p_ratio(Mmr, gamma);
        g->x_mr = g->s_mr < x_end ? g->s_mr : -1.0;
        g->reflections = (int)fmin(1e9, 2.0 * x_end / fmax(g->x_cap / cap, 1e-300));
        g->p0_exit = total_pressure(M1, p1, gamma);
        if (g->x_mr >= 0) {
            sb_normal_shock ns;
            if (sb_gas_normal_shock(Mmr, gamma, &ns) == SB_OK) g->p0_exit *= ns.p02_p01;
        }
        return SB_OK;
    }
    g->regime = SB_REGIME_ATTACHED;
    g->reflections = nshock > 0 ? nshock - 1 : 0;
    g->p0_exit = total_pressure(M, p, gamma);
    return SB_OK;
}

double sb_gap_pressure_at(const sb_gap_flow *g, double gamma, double s)
{
    if (s > g->x_end) return g->p1; /* buried beyond the closure point: no load */
    if (g->continuous) {
        if (g->regime == SB_REGIME_QUASI1D) {
            if (s >= g->s_mr) return g->p_mr;
            double ta = tan(g->alpha);
            double h = g->h_in - s * ta;
            sb_isentropic i1, is;
            sb_gas_isentropic(g->M1, gamma, &i1);
            double M;
            if (sb_gas_area_mach_inverse(fmax(1.0, i1.A_Astar * h / g->h_in), gamma, 1, &M) !=
                SB_OK)
                M = 1.0;
            sb_gas_isentropic(M, gamma, &is);
            return g->p1 * is.p_p0 / i1.p_p0;
        }
        /* subsonic with a sonic exit: A/A* = h(s)/h_e */
        double h = g->h_in - s * tan(g->alpha);
        double ratio = g->h_e > 0.0 ? h / g->h_e : 1.0;
        double M;
        if (ratio <= 1.0 || sb_gas_area_mach_inverse(ratio, gamma, 0, &M) != SB_OK) M = 1.0;
        sb_isentropic is;
        sb_gas_isentropic(M, gamma, &is);
        return g->p0 * is.p_p0;
    }
    if (g->ncells <= 0) return g->p1;
    int lo = 0, hi = g->ncells - 1;
    while (lo < hi) {
        int mid = (lo + hi + 1) / 2;
        if (g->xb[mid] <= s)
            lo = mid;
        else
            hi = mid - 1;
    }
    return g->pc[lo];
}

/* ---- integration of the inner face and the cavity ---- */

/* Inner face piece [xi1, xi2] (xi1 < xi2) at r_p under the gap pressure: cells in closed form,
 * continuous distributions by quadrature. s = xi - xi_w0. */
static void inner_load(const sb_aero_ctx *c, const sb_gap_flow *g, double xi1, double xi2, acc *a)
{
    const sb_petal *pt = c->petal;
    double rp = pt->r_p, pinf = c->p_inf;
    double s1 = xi1 - pt->xi_w0, s2 = fmin(xi2 - pt->xi_w0, g->x_end);
    if (s2 <= s1) return;
    if (!g->continuous) {
        for (int k = 0; k < g->ncells; k++) {
            double a1 = fmax(s1, g->xb[k]), a2 = fmin(s2, g->xb[k + 1]);
            if (a2 <= a1) continue;
            /* inner face traversed rearward->forward in the clockwise outline: normal (0,-1) */
            seg_uniform(pt, pt->xi_w0 + a2, rp, pt->xi_w0 + a1, rp, 0.0, -1.0, g->pc[k] - pinf, a);
        }
        return;
    }
    /* split at the Mach-reflection point of the quasi-1-D distribution (a kink) */
    double cuts[3] = {s1, s2, s2};
    int nseg = 1;
    if (g->regime == SB_REGIME_QUASI1D && g->s_mr > s1 && g->s_mr < s2) {
        cuts[1] = g->s_mr;
        nseg = 2;
    }
    for (int sgi = 0; sgi < nseg; sgi++) {
        double lo = cuts[sgi], hi = cuts[sgi + 1];
        double hp = (hi - lo) / QUAD_PANELS;
        for (int k = 0; k < QUAD_PANELS; k++) {
            double mid = lo + (k + 0.5) * hp;
            for (int q = 0; q < 4; q++) {
                double s = mid + 0.5 * hp * GL_X[q];
                double w = 0.5 * hp * GL_W[q];
                double pg = sb_gap_pressure_at(g, c->gamma, s) - pinf;
                /* element of the inner face: normal (0,-1), ds = w */
                elem(pt, pt->xi_w0 + s, rp, 0.0, -w, pg, a);
            }
        }
    }
}

/* Cavity face r = r_p + h sin(pi (xi - xi_c)/l), traversed from xi_c + l to xi_c (clockwise
 * outline). pchamber < 0: it carries the gap pressure at each point (no holes). */
static void cavity_load(const sb_aero_ctx *c, const sb_gap_flow *g, double pchamber, acc *a)
{
    const sb_petal *pt = c->petal;
    double xc = pt->xi_c, l = pt->cav_l, h = pt->cav_h;
    double hp = l / QUAD_PANELS;
    for (int k = 0; k < QUAD_PANELS; k++) {
        double mid = xc + (k + 0.5) * hp;
        for (int q = 0; q < 4; q++) {
            double xi = mid + 0.5 * hp * GL_X[q];
            double w = 0.5 * hp * GL_W[q];
            double ph = M_PI * (xi - xc) / l;
            double r = pt->r_p + h * sin(ph);
            double drdxi = h * M_PI / l * cos(ph);
            /* traversal dxi = -w, dr = -drdxi w; normal*ds = (-dr, dxi) */
            double nds_xi = drdxi * w, nds_r = -w;
            double p = pchamber >= 0.0
                           ? pchamber
                           : (g ? sb_gap_pressure_at(g, c->gamma, xi - pt->xi_w0) : c->p_inf);
            elem(pt, xi, r, nds_xi, nds_r, p - c->p_inf, a);
        }
    }
}

/* ---- poses and clearances ---- */

double sb_point_clearance(const sb_petal *p, const sb_pose *s, double xi, double r)
{
    double xb = p->mp.xi_cg - xi, zb = r - p->mp.r_cg;
    return s->z + xb * sin(s->theta) + zb * cos(s->theta) - p->r_p;
}

static void gap_heights(const sb_aero_ctx *c, const sb_pose *s, double *h_in, double *h_e)
{
    const sb_petal *p = c->petal;
    *h_in = sb_point_clearance(p, s, p->xi_w0, p->r_p);
    *h_e = sb_point_clearance(p, s, p->xi_heel, p->r_p);
}

static int gap_solve_pose(const sb_aero_ctx *c, const sb_pose *s, const wind *w,
                          const sb_aero_mode *m, sb_gap_flow *g)
{
    const sb_design *d = c->design;
    double h_in, h_e;
    gap_heights(c, s, &h_in, &h_e);
    double Lw = c->petal->xi_heel - c->petal->xi_w0;
    return sb_gap_solve(w->M, c->p_inf, c->gamma, h_in, h_e, Lw, d->model.venting, m->started,
                        m->n_regular, d->model.max_cells, m->detached, g);
}

int sb_aero_loads(const sb_aero_ctx *c, const sb_pose *s, const sb_aero_mode *m, sb_loads *out)
{
    const sb_petal *pt = c->petal;
    const sb_design *d = c->design;
    wind w;
    relative_wind(c, s, &w);
    acc a = {0, 0, 0};
    double pch = chamber_pressure(c, &w);

    /* the gap flow (needed by the inner face and an open cavity) */
    sb_gap_flow *g = NULL;
    sb_gap_flow gbuf;
    double h_in, h_e;
    gap_heights(c, s, &h_in, &h_e);
    memset(out, 0, sizeof *out);
    out->regime = SB_REGIME_OFF;
    out->x_mr = -1.0;
    /* the gap is a channel only while the inner face faces the projectile (|theta| < 90 deg);
     * beyond, the inner face is an exposed face like any other */
    int face_away = cos(s->theta) <= 0.0;
    if (face_away) {
        out->regime = SB_REGIME_FACE_AWAY;
        out->alpha = 0.0;
    } else if (d->model.windward == SB_WINDWARD_SHOCK_TRAIN) {
        gap_solve_pose(c, s, &w, m, &gbuf);
        g = &gbuf;
        out->regime = g->regime;
        out->reflections = g->reflections;
        out->x_mr = g->x_mr;
        out->alpha = g->alpha;
    } else {
        out->alpha = atan2(h_in - h_e, pt->xi_heel - pt->xi_w0);
    }

    for (int i = 0; i < pt->nfaces; i++) {
        const sb_face *f = &pt->faces[i];
        switch (f->kind) {
        case SB_FACE_CHAMBER:
            seg_uniform(pt, f->xi1, f->r1, f->xi2, f->r2, f->n_xi, f->n_r, pch - c->p_inf, &a);
            break;
        case SB_FACE_EXPOSED: {
            double delta = asin(fmax(-1.0, fmin(1.0, -(f->n_xi * w.w_xi + f->n_r * w.w_r))));
            double p = exposed_pressure(c, w.M, delta);
            seg_uniform(pt, f->xi1, f->r1, f->xi2, f->r2, f->n_xi, f->n_r, p - c->p_inf, &a);
            break;
        }
        case SB_FACE_WINDWARD:
            if (face_away) {
                double delta = asin(fmax(-1.0, fmin(1.0, -(f->n_xi * w.w_xi + f->n_r * w.w_r))));
                double p = exposed_pressure(c, w.M, delta);
                seg_uniform(pt, f->xi1, f->r1, f->xi2, f->r2, f->n_xi, f->n_r, p - c->p_inf, &a);
            } else if (g) {
                double before = a.F_r;
                inner_load(c, g, fmin(f->xi1, f->xi2), fmax(f->xi1, f->xi2), &a);
                out->F_windward += a.F_r - before;
            } else if (d->model.expansion && out->alpha < 0.0) {
                /* no gap model but an expansion setting: diverging inner face expands */
                double p = expansion_pressure(w.M, c->p_inf, c->gamma, -out->alpha);
                seg_uniform(pt, f->xi1, f->r1, f->xi2, f->r2, f->n_xi, f->n_r, p - c->p_inf, &a);
            }
            break;
        case SB_FACE_CAVITY:
            if (pt->cav_pressurised)
                cavity_load(c, NULL, pch, &a);
            else if (g && !face_away)
                cavity_load(c, g, -1.0, &a);
            break;
        case SB_FACE_VENTED:
        default:
            break;
        }
    }
    /* section axes -> body axes (x_b = -xi) -> frame F */
    double Fxb = -a.F_xi, Fzb = a.F_r;
    double ct = cos(s->theta), st = sin(s->theta);
    out->Fx = Fxb * ct - Fzb * st;
    out->Fz = Fxb * st + Fzb * ct;
    out->My = a.M;
    out->M_rel = w.M;
    out->theta_rel = w.theta_rel;
    out->h_in = h_in;
    out->h_e = h_e;
    if (!isfinite(out->Fx) || !isfinite(out->Fz) || !isfinite(out->My)) return SB_ERR_SOLVER;
    return SB_OK;
}

/* ---- mode flags and events ---- */

static double kantrowitz_ratio(double M1, double gamma)
{
    /* self-starting contraction h_e/h_in: (A*)/A(M1) / (p02/p01)(M1) */
    sb_isentropic is;
    sb_normal_shock ns;
    if (M1 <= 1.0 || sb_gas_isentropic(M1, gamma, &is) != SB_OK ||
        sb_gas_normal_shock(M1, gamma, &ns) != SB_OK)
        return 1.0;
    return (1.0 / is.A_Astar) / ns.p02_p01;
}

/* Sealed gap: mass-flow margin of a started inlet, p0_exit h_e - p01 h_in A* / A(M1). */
static double massflow_margin(const sb_gap_flow *g, double gamma)
{
    sb_isentropic is;
    sb_gas_isentropic(g->M1, gamma, &is);
    double p01 = total_pressure(g->M1, g->p1, gamma);
    return (g->p0_exit * g->h_e - p01 * g->h_in / is.A_Astar) / (p01 * g->Lw);
}

void sb_aero_classify(const sb_aero_ctx *c, const sb_pose *s, const sb_aero_mode *prev,
                      sb_aero_mode *out)
{
    wind w;
    relative_wind(c, s, &w);
    double h_in, h_e;
    gap_heights(c, s, &h_in, &h_e);
    double Lw = c->petal->xi_heel - c->petal->xi_w0;
    double alpha = atan2(h_in - h_e, Lw);
    double tmax = 0.0, bmax;
    int ok = w.M > 1.0 && sb_gas_theta_max(w.M, c->gamma, &tmax, &bmax) == SB_OK;
    out->detached = !ok || alpha >= tmax;
    int cap = 2 * cell_cap(c->design->model.max_cells) + 2;
    out->n_regular = alpha > 0.0 ? sb_train_regular_count(w.M, alpha, c->gamma, cap) : cap;
    if (c->design->model.venting == SB_VENT_NONE) {
        if (prev) {
            out->started = prev->started;
        } else {
            out->started = 0; /* the seated, closed gap starts as a dead-end cavity */
        }
        if (h_in > 0.0 && h_e > 0.0 && !out->detached) {
            if (!out->started && h_e / h_in > kantrowitz_ratio(w.M, c->gamma)) out->started = 1;
            if (out->started) {
                sb_aero_mode tmp = *out;
                sb_gap_flow g;
                sb_gap_solve(w.M, c->p_inf, c->gamma, h_in, h_e, Lw, SB_VENT_NONE, 1, tmp.n_regular,
                             c->design->model.max_cells, 0, &g);
                if (massflow_margin(&g, c->gamma) < 0.0) out->started = 0;
            }
        }
    } else {
        out->started = 1;
    }
}

void sb_aero_events(const sb_aero_ctx *c, const sb_pose *s, const sb_aero_mode *m, double *g)
{
    for (int i = 0; i < SB_AERO_NEVENTS; i++)
        g[i] = 1.0;
    g[7] = cos(s->theta);
    if (c->design->model.windward != SB_WINDWARD_SHOCK_TRAIN || g[7] <= 0.0) return;
    wind w;
    relative_wind(c, s, &w);
    double h_in, h_e;
    gap_heights(c, s, &h_in, &h_e);
    double Lw = c->petal->xi_heel - c->petal->xi_w0;
    double alpha = atan2(h_in - h_e, Lw);
    double scale = c->petal->xi_heel; /* lengths scaled by the petal length */
    g[0] = h_in / scale;
    g[1] = (h_in - h_e) / scale;
    double tmax, bmax;
    if (w.M > 1.0 && sb_gas_theta_max(w.M, c->gamma, &tmax, &bmax) == SB_OK) g[2] = tmax - alpha;
    sb_gap_flow gf;
    if (h_in > 0.0 && alpha > 0.0) {
        sb_gap_solve(w.M, c->p_inf, c->gamma, h_in, h_e, Lw, c->design->model.venting, m->started,
                     m->n_regular, c->design->model.max_cells, m->detached, &gf);
        if (c->design->model.venting == SB_VENT_NONE && h_e > 0.0 && !m->detached) {
            if (m->started)
                g[5] = massflow_margin(&gf, c->gamma);
            else
                g[5] = h_e / h_in - kantrowitz_ratio(w.M, c->gamma);
        }
        if (gf.regime == SB_REGIME_MACH_REFLECTION) {
            /* the train ends in a Mach reflection on the face: margins of its last regular
             * shock (count drops when it reaches 0) and of the terminal one (count rises) */
            double tm;
            g[4] = (gf.M_term > 1.0 && sb_gas_theta_max(gf.M_term, c->gamma, &tm, &bmax) == SB_OK)
                       ? tm - alpha
                       : -1.0;
        }
        /* every shock the frozen count treats as regular must stay below theta_max: the
         * smallest margin reaching 0 drops the count (also catches a stale count) */
        if (gf.regime == SB_REGIME_ATTACHED || gf.regime == SB_REGIME_MACH_REFLECTION)
            g[3] = gf.margin_min;
        if (gf.regime == SB_REGIME_QUASI1D || gf.regime == SB_REGIME_ATTACHED ||
            gf.regime == SB_REGIME_MACH_REFLECTION)
            g[6] = (gf.x_cap - gf.x_end) / scale;
    }
}
