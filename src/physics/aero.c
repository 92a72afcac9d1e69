/* aero.c: aerodynamic loads on a petal (docs/model.md sections 5-7).
 * Depends on geometry.h (the faces), gasdyn.h (shocks, expansions, area-Mach) and design.h.
 *
 * Each face of the section carries one pressure model: chamber faces the normal-shock
 * stagnation pressure scaled by cos^2 of the relative-wind angle, exposed faces a pressure by
 * their inclination to the relative wind (tangent wedge, Newtonian blend, p_inf or
 * Prandtl-Meyer), the inner face the gap flow under the petal (oblique-shock train with a
 * terminal Mach reflection, detached subsonic flow, closed and sealed gaps), vented faces p_inf.
 * Forces are integrated over the 120 deg sector in closed form for straight faces with uniform
 * pressure and by composite Gauss-Legendre quadrature otherwise. All loads are relative to
 * p_inf. The relative wind is the one at the CG (the q x r term is left out, docs/model.md s5). */
#include "sabot/aero.h"
#include "sabot/units.h"

#include <math.h>
#include <string.h>

#include "sabot/gasdyn.h"

static const char *const regime_names[SB_REGIME_COUNT] = {
    "off",      "no-gap",    "diverging", "attached",  "mach-reflection", "quasi-1d",
    "detached", "unstarted", "closed",    "face-away", "blocked"};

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
 * 4 points a panel (docs/model.md section 7): the quasi-1-D distribution integrates to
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
    c->h_v = sb_gap_threshold(d);
    return SB_OK;
}

/* Sutherland's law for air (White, Viscous Fluid Flow): mu = mu_ref (T/T_ref)^1.5 (T_ref + S)/(T +
 * S). */
#define SUTHERLAND_MU_REF 1.716e-5 /* Pa s at T_ref */
#define SUTHERLAND_T_REF 273.15    /* K */
#define SUTHERLAND_S 110.4         /* K */
/* Turbulent flat-plate boundary-layer thickness, delta/x = 0.37 Re_x^(-1/5) (1/7-power law,
 * Schlichting). */
#define BL_TURB_COEFF 0.37
#define BL_TURB_EXP (-0.2)

double sb_gap_threshold(const sb_design *d)
{
    if (d->model.gap_threshold != SB_AUTO) return d->model.gap_threshold;
    double T = d->flight.T_inf, R = d->flight.R_gas, g = d->flight.gamma;
    double rho = d->flight.p_inf / (R * T), V = d->flight.mach * sqrt(g * R * T);
    double mu = SUTHERLAND_MU_REF * pow(T / SUTHERLAND_T_REF, 1.5) *
                (SUTHERLAND_T_REF + SUTHERLAND_S) / (T + SUTHERLAND_S);
    double L = d->geom.L;
    double Re = rho * V * L / mu;
    return BL_TURB_COEFF * L * pow(Re, BL_TURB_EXP);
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
    if (fabs(w->theta_rel) >= SB_PI / 2) return c->p_inf;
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

/* Exposed face at inclination delta (rad) to a wind of Mach M: docs/model.md s5. */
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
 * pressure pg, revolved over [-zeta, zeta] (docs/model.md section 7, closed forms). */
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

/* ---- the gap flow under the petal (docs/model.md s6) ---- */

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

/* Margin of a regular reflection in a flow of Mach M: theta_max(M) - alpha; -alpha at M <= 1
 * (theta_max -> 0 as M -> 1, so the margin is continuous in M). */
static double reflection_margin(double M, double alpha, double gamma)
{
    double tmax, bmax;
    if (M <= 1.0 || sb_gas_theta_max(M, gamma, &tmax, &bmax) != SB_OK) return -alpha;
    return tmax - alpha;
}

/* One point of the reflection train: position along the face from its front end, and the flow
 * arriving there (Mach, static pressure), with its margin. */
typedef struct train_point {
    double x, M, p, m;
} train_point;

/* The pressure behind the Mach stem from the flow arriving at a point: normal shock. */
static double stem_pressure(const train_point *k, double gamma)
{
    return k->p * normal_shock_p_ratio(k->M, gamma);
}

static double stem_total_pressure(const train_point *k, double gamma)
{
    sb_normal_shock ns;
    double p0 = total_pressure(k->M, k->p, gamma);
    return (k->M > 1.0 && sb_gas_normal_shock(k->M, gamma, &ns) == SB_OK) ? p0 * ns.p02_p01 : p0;
}

/* Uniform pressure from the front end to the end of the face (or the closure point). */
static void set_uniform(sb_gap_flow *g, sb_regime r, double p)
{
    g->regime = r;
    g->ncells = 1;
    g->xb[0] = 0.0;
    g->xb[1] = g->x_end;
    g->pc[0] = p;
}

/* The regimes decided before any shock of the train is solved (no gap, diverging, sealed or
 * closed, blocked, detached, unstarted): fills g and returns 1; otherwise fills the common
 * fields and returns 0 (the attached train follows). */
static int gap_regime_before_train(const sb_gap_in *in, sb_gap_flow *g)
{
    const double M1 = in->M1, p1 = in->p1, gamma = in->gamma;
    const double h_in = in->h_in, h_e = in->h_e, Lw = in->Lw;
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
    g->s_stem = -1.0;
    g->reflections = 0;
    g->p0_exit = total_pressure(M1, p1, gamma);
    g->x_cap = 2.0 * Lw;
    g->s_mr = Lw;
    g->p_mr = p1;
    g->p0 = p1;
    double alpha = g->alpha;
    if (h_in <= 0.0) {
        g->regime = (h_e <= 0.0) ? SB_REGIME_NO_GAP : SB_REGIME_DIVERGING;
        return 1;
    }
    if (alpha <= 0.0) {
        g->regime = SB_REGIME_DIVERGING;
        return 1;
    }
    double ta = tan(alpha);
    int closed = h_e <= 0.0;
    if (closed) g->x_end = fmin(Lw, h_in / ta);
    if (in->venting == SB_VENT_NONE && closed) {
        /* sealed dead-end cavity: stagnation pressure to the closure point (it needs no
         * supersonic core, so the viscous limit does not apply) */
        set_uniform(g, SB_REGIME_CLOSED, stagnation_pressure(M1, gamma, p1));
        return 1;
    }
    if (h_in < in->h_v) {
        /* viscous limit: a gap thinner than the boundary layer has no supersonic core; the
         * slots between the petals vent it (docs/model.md, the viscous limit) */
        g->regime = SB_REGIME_BLOCKED;
        return 1;
    }
    if (in->venting == SB_VENT_NONE) {
        if (in->detached) {
            set_subsonic(g, SB_REGIME_DETACHED, stagnation_pressure(M1, gamma, p1));
            return 1;
        }
        if (!in->started) {
            set_subsonic(g, SB_REGIME_UNSTARTED, stagnation_pressure(M1, gamma, p1));
            return 1;
        }
    } else if (in->detached) {
        if (closed) {
            /* closed with alpha > theta_max: normal-shock pressure held to the closure point */
            set_uniform(g, SB_REGIME_CLOSED, p1 * normal_shock_p_ratio(M1, gamma));
            return 1;
        }
        set_subsonic(g, SB_REGIME_DETACHED, stagnation_pressure(M1, gamma, p1));
        return 1;
    }
    return 0;
}

/* Cell-count test of the attached train, continuous in the state: the first cell (face front
 * end to the first return of the reflected shock) times the cap against the face length. Sets
 * g->x_cap; returns 1 when the train needs more cells than the cap (the quasi-1-D limit). Used
 * by the loads and by the event function alike, so that the two agree bit for bit. */
static int train_beyond_cap(const sb_gap_in *in, sb_gap_flow *g)
{
    double alpha = g->alpha, ta = tan(alpha);
    int cap = cell_cap(in->max_cells);
    sb_oblique_shock o1, o2;
    if (sb_gas_oblique_shock(in->M1, alpha, in->gamma, 0, &o1) != SB_OK ||
        sb_gas_oblique_shock(o1.M2, alpha, in->gamma, 0, &o2) != SB_OK)
        return 0;
    double xp1 = in->h_in / tan(o1.beta), tb = tan(o2.beta - alpha);
    double x_first = (in->h_in + xp1 * tb) / (tb + ta);
    g->x_cap = cap * x_first;
    return g->x_cap < g->x_end;
}

int sb_gap_solve(const sb_gap_in *in, sb_gap_flow *g)
{
    if (gap_regime_before_train(in, g)) return SB_OK;
    const double M1 = in->M1, p1 = in->p1, gamma = in->gamma;
    const double h_in = in->h_in, alpha = g->alpha, ta = tan(alpha);
    int cap = cell_cap(in->max_cells);
    double x_end = g->x_end;
    /* Attached: the regular train. Points k = 1, 2, ... alternate face (odd) / projectile (even)
     * from the face's front end. Odd shocks leave the face into flow parallel to the axis; even
     * shocks leave the projectile into flow parallel to the face. The face between successive
     * odd points carries the pressure behind the odd shock that leaves the first of them. */
    int quasi1d = train_beyond_cap(in, g);
    if (quasi1d) {
        /* Quasi-1-D limit of the train (thin gap): the weak-wave train in a converging channel
         * tends to isentropic area-change compression, dA/A = sqrt(M^2-1) dnu with a turn of
         * 2 alpha per cell. The train ends where theta_max(M) = alpha, in the normal-shock
         * pressure of the Mach-reflection rule, held to the end. */
        g->regime = SB_REGIME_QUASI1D;
        g->continuous = 1;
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

    train_point prev = {0.0, M1, p1, reflection_margin(M1, alpha, gamma)};
    g->xb[0] = 0.0;
    if (prev.m < 0.0) {
        /* the frozen flag says attached just past the detachment point (within a step): the
         * stem stands at the front end, the continuous limit of s -> 0 */
        g->regime = SB_REGIME_MACH_REFLECTION;
        g->x_mr = 0.0;
        g->s_stem = 0.0;
        g->pc[0] = stem_pressure(&prev, gamma);
        g->xb[1] = x_end;
        g->ncells = 1;
        g->p0_exit = stem_total_pressure(&prev, gamma);
        return SB_OK;
    }
    int k = 1; /* index of prev */
    for (;;) {
        /* prev is regular: the shock leaving it reaches the opposite wall at the next point */
        sb_oblique_shock os;
        sb_gas_oblique_shock(prev.M, alpha, gamma, 0, &os);
        train_point next;
        if (k % 2 == 1) {
            double hf = h_in - prev.x * ta; /* odd: from the face, in axis-parallel flow */
            next.x = prev.x + hf / tan(os.beta);
        } else {
            double tb = tan(os.beta - alpha); /* even: from the projectile, flow along the face */
            next.x = (h_in + prev.x * tb) / (tb + ta);
        }
        next.M = os.M2;
        next.p = prev.p * os.p2_p1;
        next.m = reflection_margin(next.M, alpha, gamma);
        if (k % 2 == 1) {
            /* a new face cell starts at the odd point prev, behind its shock */
            if (g->ncells >= SB_TRAIN_MAX - 1) {
                /* array full (cells shrinking toward a closure point): the last cell's
                 * pressure is held to the end */
                break;
            }
            if (k > 1) g->xb[g->ncells] = prev.x;
            g->pc[g->ncells++] = next.p;
        }
        if (next.m < 0.0) {
            /* the reflection at next cannot be regular: the Mach stem stands between prev and
             * next at the fraction s of the margins, with the blended normal-shock pressure */
            double sfr = prev.m / (prev.m - next.m);
            double x_mr = prev.x + sfr * (next.x - prev.x);
            if (x_mr < x_end) {
                g->xb[g->ncells] = x_mr;
                g->pc[g->ncells++] =
                    (1.0 - sfr) * stem_pressure(&prev, gamma) + sfr * stem_pressure(&next, gamma);
                g->xb[g->ncells] = x_end;
                g->x_mr = x_mr;
                g->s_stem = sfr;
                g->regime = SB_REGIME_MACH_REFLECTION;
                g->reflections = k - 1;
                g->p0_exit = (1.0 - sfr) * stem_total_pressure(&prev, gamma) +
                             sfr * stem_total_pressure(&next, gamma);
                return SB_OK;
            }
            g->p0_exit = total_pressure(next.M, next.p, gamma);
            break;
        }
        if (next.x >= x_end) {
            g->p0_exit = total_pressure(next.M, next.p, gamma);
            break;
        }
        prev = next;
        k++;
    }
    g->xb[g->ncells] = x_end;
    g->regime = SB_REGIME_ATTACHED;
    g->reflections = k - 1;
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
            double ph = SB_PI * (xi - xc) / l;
            double r = pt->r_p + h * sin(ph);
            double drdxi = h * SB_PI / l * cos(ph);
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

/* The gap's inputs at a pose. */
static void gap_input(const sb_aero_ctx *c, const sb_pose *s, const wind *w, const sb_aero_mode *m,
                      sb_gap_in *in)
{
    const sb_design *d = c->design;
    gap_heights(c, s, &in->h_in, &in->h_e);
    in->M1 = w->M;
    in->p1 = c->p_inf;
    in->gamma = c->gamma;
    in->Lw = c->petal->xi_heel - c->petal->xi_w0;
    in->h_v = c->h_v;
    in->venting = d->model.venting;
    in->started = m->started;
    in->detached = m->detached;
    in->max_cells = d->model.max_cells;
}

static int gap_solve_pose(const sb_aero_ctx *c, const sb_pose *s, const wind *w,
                          const sb_aero_mode *m, sb_gap_flow *g)
{
    sb_gap_in in;
    gap_input(c, s, w, m, &in);
    return sb_gap_solve(&in, g);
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
    if (c->design->model.venting == SB_VENT_NONE) {
        /* the seated, closed gap starts as a dead-end cavity; afterwards the flag keeps its
         * hysteresis */
        out->started = prev ? prev->started : 0;
        if (h_in > 0.0 && h_e > 0.0 && !out->detached) {
            if (!out->started && h_e / h_in > kantrowitz_ratio(w.M, c->gamma)) out->started = 1;
            if (out->started) {
                sb_aero_mode tmp = *out;
                sb_gap_in in;
                sb_gap_flow g;
                gap_input(c, s, &w, &tmp, &in);
                in.h_v = 0.0; /* the mass-flow test is of the inviscid channel */
                sb_gap_solve(&in, &g);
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
    g[SB_AEV_FACE_AWAY] = cos(s->theta);
    if (c->design->model.windward != SB_WINDWARD_SHOCK_TRAIN || g[SB_AEV_FACE_AWAY] <= 0.0) return;
    wind w;
    relative_wind(c, s, &w);
    sb_gap_in in;
    gap_input(c, s, &w, m, &in);
    double alpha = atan2(in.h_in - in.h_e, in.Lw);
    double scale = c->petal->xi_heel; /* lengths scaled by the petal length */
    g[SB_AEV_GAP_OPEN] = in.h_in / scale;
    g[SB_AEV_CONVERGENCE] = (in.h_in - in.h_e) / scale;
    g[SB_AEV_VISCOUS] = (in.h_in - in.h_v) / scale;
    double tmax, bmax;
    if (w.M > 1.0 && sb_gas_theta_max(w.M, c->gamma, &tmax, &bmax) == SB_OK)
        g[SB_AEV_DETACH] = tmax - alpha;
    if (in.h_in > 0.0 && alpha > 0.0) {
        /* only the regime and the cell-cap test: the events need no shock train */
        sb_gap_flow gf;
        if (!gap_regime_before_train(&in, &gf)) {
            gf.regime = train_beyond_cap(&in, &gf) ? SB_REGIME_QUASI1D : SB_REGIME_ATTACHED;
        }
        if (c->design->model.venting == SB_VENT_NONE && in.h_e > 0.0 && !m->detached) {
            if (m->started) {
                /* the mass-flow test is of the inviscid channel, as in sb_aero_classify */
                sb_gap_in inv = in;
                sb_gap_flow gi;
                inv.h_v = 0.0;
                sb_gap_solve(&inv, &gi);
                g[SB_AEV_SEALED] = massflow_margin(&gi, c->gamma);
            } else
                g[SB_AEV_SEALED] = in.h_e / in.h_in - kantrowitz_ratio(w.M, c->gamma);
        }
        if (gf.regime == SB_REGIME_QUASI1D || gf.regime == SB_REGIME_ATTACHED ||
            gf.regime == SB_REGIME_MACH_REFLECTION)
            g[SB_AEV_CELL_CAP] = (gf.x_cap - gf.x_end) / scale;
    }
}
