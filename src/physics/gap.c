/* gap.c: the gap flow under the petal (docs/model.md section 6): the names of its regimes, the
 * viscous limit h_v, the regimes decided before the train (no gap, diverging, closed, blocked,
 * detached, unstarted), the regular oblique-shock train with its terminal Mach reflection (its
 * points from the train table of train_table.c where it serves, shock by shock elsewhere), the
 * quasi-1-D limit beyond the cell cap, the pressure along the inner face, and the sealed gap's
 * start tests (Kantrowitz ratio, mass-flow margin). Apart from sb_gap_threshold (of the design),
 * functions of sb_gap_in and sb_gap_flow alone: no pose, no petal.
 * Depends on aero_impl.h (sbi_faces_stagnation_pressure of faces.c, the train table), aero.h
 * (sb_gap_in, sb_gap_flow), design.h, gasdyn.h. */
#include "physics/aero_impl.h"

#include <math.h>

#include "sabot/gasdyn.h"
#include "physics/pow_exact.h"

static const char *const regime_names[SB_REGIME_COUNT] = {
    "off",      "no-gap",    "diverging", "attached",  "mach-reflection", "quasi-1d",
    "detached", "unstarted", "closed",    "far-field", "blocked"};

const char *sb_regime_name(sb_regime r)
{
    return (r >= 0 && r < SB_REGIME_COUNT) ? regime_names[r] : "unknown";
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

/* ---- the gap flow under the petal (docs/model.md s6) ---- */

int sb_train_regular_count(double M1, double alpha, double gamma, int cap)
{
    double M = M1;
    for (int k = 0; k < cap; k++) {
        double tmax, bmax;
        if (M <= 1.0 || sb_gas_theta_max(M, gamma, &tmax, &bmax) != SB_OK || alpha >= tmax)
            return k;
        sb_oblique_shock os;
        if (sb_gas_oblique_shock_static(M, alpha, gamma, &os) != SB_OK) return k;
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
    return (M > 1.0 && sb_gas_normal_shock_static(M, gamma, &ns) == SB_OK) ? ns.p2_p1 : 1.0;
}

/* Isentropic total pressure of a flow (M, p): p (1 + (g-1)/2 M^2)^(g/(g-1)), one pow. */
static double total_pressure(double M, double p, double gamma)
{
    return p * pow_exact(1.0 + 0.5 * (gamma - 1.0) * M * M, gamma / (gamma - 1.0));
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
    double tmax;
    if (M <= 1.0 || sb_gas_theta_max(M, gamma, &tmax, NULL) != SB_OK) return -alpha;
    return tmax - alpha;
}

/* One point of the reflection train: position along the face from its front end, and the flow
 * arriving there (Mach, static pressure), with its margin (set only where the train needs its
 * value: the first point, and the two points about a Mach stem) and whether it reflects
 * regularly. */
typedef struct train_point {
    double x, M, p, m;
    int regular;
} train_point;

/* The margin of a train point after the first, from its Mach number. */
static void point_margin(train_point *k, double alpha, double gamma)
{
    k->m = reflection_margin(k->M, alpha, gamma);
}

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
int sbi_gap_regime_before_train(const sb_gap_in *in, sb_gap_flow *g)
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
    g->p0_exit = NAN; /* set by sb_gap_solve */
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
    double ta = (h_in - h_e) / Lw; /* tan(alpha) */
    int closed = h_e <= 0.0;
    if (closed) g->x_end = fmin(Lw, h_in / ta);
    if (in->venting == SB_VENT_NONE) {
        /* sealed: a closed gap is a dead-end cavity at the stagnation pressure to the closure
         * point, the limit h_e -> 0+ of the unstarted flow (the caller fades both out with the
         * viscous weight); an unstarted inlet the subsonic flow with a sonic exit */
        if (closed) {
            set_uniform(g, SB_REGIME_CLOSED, sbi_faces_stagnation_pressure(M1, gamma, p1));
            return 1;
        }
        if (!in->started) {
            set_subsonic(g, SB_REGIME_UNSTARTED, sbi_faces_stagnation_pressure(M1, gamma, p1));
            return 1;
        }
    }
    /* laterally vented (and a started sealed inlet): the train, whose first reflection's
     * irregularity (detachment) is the Mach stem's limit at the front end */
    return 0;
}

/* Cell-count test of the attached train, continuous in the state: the first cell (face front
 * end to the first return of the reflected shock) times the cap against the face length. Sets
 * g->x_cap and st (the turn alpha and the first two shocks, which the train then reuses);
 * returns 1 when the train needs more cells than the cap (the quasi-1-D limit). Used by the
 * loads and by the event function alike, so that the two agree bit for bit. */
int sbi_gap_train_beyond_cap(const sb_gap_in *in, sb_gap_flow *g, gap_train_start *st)
{
    /* the turn alpha from the channel's rise and length: no trigonometric call */
    double dh = in->h_in - in->h_e, r = sqrt(dh * dh + in->Lw * in->Lw);
    st->turn = (sb_gas_turn){g->alpha, dh / r, in->Lw / r, dh / in->Lw};
    double ta = st->turn.tan_t;
    int cap = cell_cap(in->max_cells);
    st->ti.n_ok = 0;
    if (in->train_table &&
        sbi_train_table_lookup(in->table, in->M1, g->alpha, in->gamma, &st->ti) >= 3) {
        /* the first two shocks are regular with margins above the guard: the first cell's end,
         * point 3, from the table */
        st->ok1 = st->ok2 = 1;
        g->x_cap = cap * in->h_in / ta * train_table_value(&st->ti, 3, TT_XI);
        return g->x_cap < g->x_end;
    }
    st->ok1 = sb_gas_oblique_weak_turn(in->M1, in->gamma, &st->turn, &st->o1) == SB_OK &&
              st->o1.tan_theta_max >= ta;
    st->ok2 = st->ok1 && st->o1.M2 > 1.0 &&
              sb_gas_oblique_weak_turn(st->o1.M2, in->gamma, &st->turn, &st->o2) == SB_OK &&
              st->o2.tan_theta_max >= ta;
    if (!st->ok2) return 0;
    double xp1 = in->h_in / st->o1.tan_beta, tb = st->o2.tan_beta_rel;
    double x_first = (in->h_in + xp1 * tb) / (tb + ta);
    g->x_cap = cap * x_first;
    return g->x_cap < g->x_end;
}

int sbi_gap_train_surely_within_cap(const sb_gap_in *in, sb_gap_flow *g)
{
    double ttm, tbm;
    if (!(in->M1 > 1.0) || sb_gas_tan_theta_max(in->M1, in->gamma, &ttm, &tbm) != SB_OK) return 0;
    /* the first cell is longer than the first shock's footprint on the projectile, h_in /
     * tan(beta_1), and beta_1 <= beta_max(M1) */
    double lo = cell_cap(in->max_cells) * in->h_in / tbm;
    if (!(lo >= g->x_end)) return 0;
    g->x_cap = lo;
    return 1;
}

/* Quasi-1-D limit of the train (thin gap; the cell cap g->x_cap set): the weak-wave train in a
 * converging channel tends to isentropic area-change compression, dA/A = sqrt(M^2-1) dnu with a
 * turn of 2 alpha per cell. The train ends where theta_max(M) = alpha, in the normal-shock
 * pressure of the Mach-reflection rule, held to the end. */
static void quasi1d_limit(const sb_gap_in *in, sb_gap_flow *g, int cap)
{
    const double M1 = in->M1, p1 = in->p1, gamma = in->gamma;
    const double h_in = in->h_in, alpha = g->alpha, ta = tan(alpha);
    double x_end = g->x_end;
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
    if (in->skip_totals) return;
    g->p0_exit = total_pressure(M1, p1, gamma);
    if (g->x_mr >= 0) {
        sb_normal_shock ns;
        if (sb_gas_normal_shock(Mmr, gamma, &ns) == SB_OK) g->p0_exit *= ns.p02_p01;
    }
}

/* The train's fixed data: the inlet, the channel and the turn alpha. */
typedef struct train_ctx {
    double h_in, alpha, ta, gamma, x_end;
    const sb_gas_turn *turn;
} train_ctx;

/* The point after prev (index k) of the regular train, where the shock os leaving prev reaches
 * the opposite wall, and the flow behind it arriving there; *on receives the shock leaving the
 * new point (known: already solved, in *on) and its regular flag is set by the tangent test
 * tan alpha <= tan theta_max(M). */
static train_point next_point(const train_point *prev, int k, const sb_oblique_weak *os,
                              const train_ctx *tc, int known, sb_oblique_weak *on)
{
    train_point next;
    if (k % 2 == 1) {
        double hf = tc->h_in - prev->x * tc->ta; /* odd: from the face, in axis-parallel flow */
        next.x = prev->x + hf / os->tan_beta;
    } else {
        double tb = os->tan_beta_rel; /* even: from the projectile, flow along the face */
        next.x = (tc->h_in + prev->x * tb) / (tb + tc->ta);
    }
    next.M = os->M2;
    next.p = prev->p * os->p2_p1;
    next.m = NAN;
    next.regular = known ? known > 0
                         : next.M > 1.0 &&
                               sb_gas_oblique_weak_turn(next.M, tc->gamma, tc->turn, on) == SB_OK &&
                               on->tan_theta_max >= tc->ta;
    return next;
}

/* The Mach stem between the regular point prev and the irregular next, at the fraction s =
 * m_prev / (m_prev - m_next) of their margins, with the blended normal-shock pressure behind
 * it. Returns 1 when it stands before the end of the face (the train ends in it). */
static int mach_stem(const sb_gap_in *in, const train_ctx *tc, train_point *prev, train_point *next,
                     int k, sb_gap_flow *g)
{
    double gamma = tc->gamma;
    if (isnan(prev->m)) point_margin(prev, tc->alpha, gamma);
    if (isnan(next->m)) point_margin(next, tc->alpha, gamma);
    double sfr = fmin(1.0, fmax(0.0, prev->m / (prev->m - next->m)));
    double x_mr = prev->x + sfr * (next->x - prev->x);
    if (!(x_mr < tc->x_end)) {
        if (!in->skip_totals) g->p0_exit = total_pressure(next->M, next->p, gamma);
        return 0;
    }
    g->xb[g->ncells] = x_mr;
    g->pc[g->ncells++] =
        (1.0 - sfr) * stem_pressure(prev, gamma) + sfr * stem_pressure(next, gamma);
    g->xb[g->ncells] = tc->x_end;
    g->x_mr = x_mr;
    g->s_stem = sfr;
    g->regime = SB_REGIME_MACH_REFLECTION;
    g->reflections = k - 1;
    if (!in->skip_totals)
        g->p0_exit =
            (1.0 - sfr) * stem_total_pressure(prev, gamma) + sfr * stem_total_pressure(next, gamma);
    return 1;
}

/* Point k of the train from the table: its position and pressure; its Mach number and margin
 * (NAN until table_point_flow) only where they are needed. Points before ti->n_ok are regular
 * (their margins at all 16 nodes are at least the guard). */
static train_point table_point(const train_interp *ti, int k, const train_ctx *tc, double p1)
{
    double xi, pr;
    train_table_xp(ti, k, &xi, &pr);
    train_point pt = {tc->h_in / tc->ta * xi, NAN, p1 * pr, NAN, 1};
    return pt;
}

static void table_point_flow(const train_interp *ti, int k, train_point *pt)
{
    pt->M = train_table_value(ti, k, TT_M);
    pt->m = train_table_value(ti, k, TT_MG);
}

/* The attached train from its start st: points k = 1, 2, ... alternate face (odd) / projectile
 * (even) from the face's front end. Odd shocks leave the face into flow parallel to the axis;
 * even shocks leave the projectile into flow parallel to the face. The face between successive
 * odd points carries the pressure behind the odd shock that leaves the first of them. Each
 * shock is solved once: the one leaving a point is solved with the point (its theta_max test). */
static void attached_train(const sb_gap_in *in, const gap_train_start *st, sb_gap_flow *g)
{
    const double gamma = in->gamma;
    train_ctx tc = {in->h_in, g->alpha, st->turn.tan_t, gamma, g->x_end, &st->turn};
    /* the first point's regularity is the cell-cap test's (tangents, as the classifier's); its
     * margin only where a Mach stem needs it */
    train_point prev = {0.0, in->M1, in->p1, NAN, st->ok1};
    g->xb[0] = 0.0;
    if (!prev.regular) {
        /* detached (alpha > theta_max(M1)): the normal-shock pressure of the inlet flow to the
         * heel or the closure point, the Mach stem's limit s -> 0 at the front end, so the loads
         * pass continuously through detachment (docs/model.md s6) */
        g->regime = SB_REGIME_DETACHED;
        g->x_mr = 0.0;
        g->s_stem = 0.0;
        g->pc[0] = stem_pressure(&prev, gamma);
        g->xb[1] = g->x_end;
        g->ncells = 1;
        if (!in->skip_totals) g->p0_exit = stem_total_pressure(&prev, gamma);
        return;
    }
    /* points 2 .. n_tab from the table (0: none), the rest shock by shock */
    const int n_tab = st->ti.n_ok >= 3 ? st->ti.n_ok : 0;
    sb_oblique_weak os, on;
    if (!n_tab) os = st->o1;
    int k = 1; /* index of prev */
    for (;;) {
        train_point next;
        if (k < n_tab) {
            next = table_point(&st->ti, k + 1, &tc, in->p1);
            if (k + 1 == n_tab) { /* the last point from the table: its own regularity test */
                table_point_flow(&st->ti, k + 1, &next);
                next.regular = next.m >= 0.0;
            }
        } else {
            /* prev is regular: the shock leaving it reaches the opposite wall at the next point */
            int known = 0; /* the second shock is solved by the cell-cap test */
            if (k == 1 && st->ok1 && !n_tab) {
                on = st->o2;
                known = st->ok2 ? 1 : -1;
            }
            /* beyond the table's points, the shocks one by one from the last of them */
            if (k == n_tab && (!(prev.M > 1.0) ||
                               sb_gas_oblique_weak_turn(prev.M, gamma, &st->turn, &os) != SB_OK))
                break;
            next = next_point(&prev, k, &os, &tc, known, &on);
        }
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
        if (!next.regular) {
            if (isnan(prev.M)) table_point_flow(&st->ti, k, &prev); /* a table point */
            if (mach_stem(in, &tc, &prev, &next, k, g)) return;
            break;
        }
        if (next.x >= g->x_end) {
            if (!in->skip_totals) {
                if (isnan(next.M)) table_point_flow(&st->ti, k + 1, &next);
                g->p0_exit = total_pressure(next.M, next.p, gamma);
            }
            break;
        }
        prev = next;
        if (k >= n_tab) os = on;
        k++;
    }
    g->xb[g->ncells] = g->x_end;
    g->regime = SB_REGIME_ATTACHED;
    g->reflections = k - 1;
}

int sb_gap_solve(const sb_gap_in *in, sb_gap_flow *g)
{
    if (sbi_gap_regime_before_train(in, g)) {
        if (!in->skip_totals) g->p0_exit = total_pressure(in->M1, in->p1, in->gamma);
        return SB_OK;
    }
    gap_train_start st;
    if (sbi_gap_train_beyond_cap(in, g, &st))
        quasi1d_limit(in, g, cell_cap(in->max_cells));
    else
        attached_train(in, &st, g);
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

/* ---- the sealed gap's start tests ---- */

double sbi_gap_kantrowitz_ratio(double M1, double gamma)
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
double sbi_gap_massflow_margin(const sb_gap_flow *g, double gamma)
{
    sb_isentropic is;
    sb_gas_isentropic(g->M1, gamma, &is);
    double p01 = total_pressure(g->M1, g->p1, gamma);
    return (g->p0_exit * g->h_e - p01 * g->h_in / is.A_Astar) / (p01 * g->Lw);
}
