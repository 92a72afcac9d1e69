/* events.c: what happens between the steps of a run: the event functions of the contact
 * points, the separation level and the flow (docs/model.md section 6), the seated start, the
 * contact and separation state the metrics follow (contact intervals, the mode-contact flags, the
 * last upward crossing of the separation level) and the resync at output times.
 * Depends on run_impl.h (run_ctx, tracker), dynamics.c (the pose), rk4.c (the seated step),
 * aero.h (sb_aero_events, sb_aero_classify, sb_point_clearance). */
#include "kernel/run_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* The first step of a run, from the seated state, as a fraction of an output interval. */
#define SEATED_STEP_FRACTION 1e-3

/* Lowest point of the whole petal above the projectile: the outline's vertices and the contact
 * points (the web's foot of a lift petal lies below the ring's outline); the cavity lies above
 * the inner face. st, ct: sin and cos of the pose's pitch. sb_point_clearance_sc's formula on
 * the offsets sbi_run_setup keeps (r->low_xb, r->low_zb), the same value without a call a point. */
static double min_clearance_sc(const run_ctx *r, const sb_pose *s, double st, double ct)
{
    double mc = INFINITY, z = s->z, rp = r->petal.r_p;
    for (int i = 0; i < r->nlow; i++) {
        double c = z + r->low_xb[i] * st + r->low_zb[i] * ct - rp;
        if (c < mc) mc = c;
    }
    return mc;
}

void sbi_events_lowest(const run_ctx *r, const kin *k, double q, double *lowest, double *rate)
{
    double mc = INFINITY, z = k->s.z, rp = r->petal.r_p, st = k->st, ct = k->ct;
    int im = 0;
    for (int i = 0; i < r->nlow; i++) {
        double c = z + r->low_xb[i] * st + r->low_zb[i] * ct - rp;
        if (c < mc) {
            mc = c;
            im = i;
        }
    }
    *lowest = mc;
    *rate = k->s.vz + q * (r->low_xb[im] * ct - r->low_zb[im] * st);
}

void sbi_events_clearances(const run_ctx *r, const kin *k, double *heel, double *front,
                           double *lowest)
{
    const sb_petal *p = &r->petal;
    const sb_pose *s = &k->s;
    double st = k->st, ct = k->ct;
    *heel = sb_point_clearance_sc(p, s, st, ct, p->pt_xi[SB_POINT_HEEL], p->pt_r[SB_POINT_HEEL]);
    *front = sb_point_clearance_sc(p, s, st, ct, p->pt_xi[SB_POINT_FRONT], p->pt_r[SB_POINT_FRONT]);
    *lowest = min_clearance_sc(r, s, st, ct);
}

/* The contact and separation event functions from the clearances: scaled by the petal length.
 * A pinned heel (mode heel) is in contact, whatever the round-off of its clearance. */
static void contact_events(const run_ctx *r, double heel, double front, double lowest, double *g)
{
    double L = r->petal.xi_heel;
    g[EV_HEEL] = r->pinned ? -1.0 : heel / L;
    g[EV_FRONT] = front / L;
    g[EV_SEP] = (lowest - r->d->run.separation_clearance) / L;
}

/* The event functions at state y: the clearances of the contact points and the margin above the
 * separation level, scaled by the petal length, then the flow's (sb_aero_events). */
void sbi_events_eval(run_ctx *r, const double *y, double *g)
{
    kin k;
    sbi_dyn_kin_of(r, y, &k);
    double heel, front, lowest;
    sbi_events_clearances(r, &k, &heel, &front, &lowest);
    contact_events(r, heel, front, lowest, g);
    /* the pivot's reaction while pinned, scaled by m V^2 / L (falling through 0: the release) */
    g[EV_PIVOT] = 1.0;
    if (r->pinned) {
        double R = 0.0;
        (void)sbi_dyn_pivot_reaction(r, y, &R);
        g[EV_PIVOT] = R * r->petal.xi_heel / (r->petal.mp.mass * r->aero.V * r->aero.V);
    }
    /* the lowest point's clearance rate while separated (rising through 0: a local minimum) */
    g[EV_LOWRATE] = 1.0;
    if (r->separated) {
        double lo, rate;
        sbi_events_lowest(r, &k, y[2], &lo, &rate);
        g[EV_LOWRATE] = rate / r->aero.V;
    }
    sb_aero_events_sc(&r->aero, &k.s, k.st, k.ct, &r->amode, g + EV_AERO);
}

static int event_of_point(int i)
{
    return i == SB_POINT_HEEL ? EV_HEEL : EV_FRONT;
}

/* New contact and separation state at time t: contact intervals open and close, the contact
 * flags of mode contact follow, the last upward crossing of the separation level is kept. */
static int set_state(run_ctx *r, tracker *tk, sb_result *res, double t, const int *below,
                     int sep_above)
{
    int was = tk->t_contact_on >= 0.0, now = 0, forces = 0;
    for (int i = 0; i < SB_NPOINTS; i++) {
        if (below[i] && !tk->below[i] && res->contact_point < 0) res->contact_point = i;
        tk->below[i] = below[i];
        int on = sbi_dyn_penalty_on_point(r, i) && below[i];
        forces |= on != r->contact_on[i];
        r->contact_on[i] = on;
        now |= below[i];
    }
    if (!was && now) tk->t_contact_on = t;
    if (was && !now) {
        res->contact_time += t - tk->t_contact_on;
        tk->t_contact_on = -1.0;
    }
    if (sep_above && !tk->sep_above) {
        tk->t_sep = t;
        tk->reap_min = INFINITY; /* the re-approach counts from the last upward crossing */
        tk->t_reap = t;
    }
    tk->sep_above = sep_above;
    r->separated = sep_above;
    return forces;
}

/* The state the event functions g show (a point below: g < 0; separated: g > 0). */
void sbi_events_state_of(const double *g, int *below, int *sep_above)
{
    for (int i = 0; i < SB_NPOINTS; i++)
        below[i] = g[event_of_point(i)] < 0.0;
    *sep_above = g[EV_SEP] > 0.0;
}

/* Apply the flag changes of the events that fired (dir[i] = +1 rising, -1 falling, 0 none)
 * and update the metrics at event time t. At a root the function is ~0, so the side is the
 * event's direction, not the sign of g. Returns 1 when the right-hand side changes there (a
 * flow event, or a penalty contact that starts or ends), 0 when only the metrics' state did (a
 * contact point or the separation level crossed outside mode contact). */
int sbi_events_handle(run_ctx *r, const int *dir, double t, tracker *tk, sb_result *res)
{
    int below[SB_NPOINTS], sep_above = tk->sep_above;
    for (int i = 0; i < SB_NPOINTS; i++) {
        int ev = event_of_point(i);
        below[i] = dir[ev] ? dir[ev] < 0 : tk->below[i];
    }
    if (dir[EV_SEP]) sep_above = dir[EV_SEP] > 0;
    int rhs_changed = set_state(r, tk, res, t, below, sep_above);
    /* flow mode flags; every flow event is a discontinuity of the loads (a change of regime) */
    const int *da = dir + EV_AERO;
    for (int i = 0; i < SB_AERO_NEVENTS; i++)
        rhs_changed |= da[i] != 0;
    if (da[SB_AEV_SEALED]) r->amode.started = da[SB_AEV_SEALED] > 0;
    res->events++;
    return rhs_changed;
}

void sbi_events_release(run_ctx *r, double *y, double t, tracker *tk, sb_result *res)
{
    sbi_dyn_unpin_state(r, y);
    r->pinned = 0;
    res->pivot_released = 1;
    res->pivot_release_time = t;
    res->pivot_release_distance = t * r->aero.V;
    res->pinned_time = t;
    /* the heel leaves the surface (its clearance is 0 and its radial velocity 0 there, and the
     * free body's radial acceleration of the heel is R / m = 0): no longer in contact */
    int below[SB_NPOINTS] = {0, tk->below[SB_POINT_FRONT]};
    set_state(r, tk, res, t, below, tk->sep_above);
}

void sbi_events_reapproach(tracker *tk, double t, double lowest)
{
    if (!tk->sep_above || !(lowest < tk->reap_min)) return;
    tk->reap_min = lowest;
    tk->t_reap = t;
}

/* Mode heel at the seated start: the pin holds only while it pushes (R >= 0) and the heel
 * does not move away from the surface of its own initial velocity; else it releases at t = 0
 * and the run starts from the free body's state (the state of mode cg, bit for bit). */
void sbi_events_pivot_start(run_ctx *r, double *y, sb_result *res)
{
    if (!r->pinned) return;
    const sb_petal *p = &r->petal;
    double R = 0.0;
    int bad = sbi_dyn_pivot_reaction(r, y, &R) != 0;
    kin k; /* the heel's own radial velocity, before the pin: the free body's */
    double xb = p->mp.xi_cg - p->pt_xi[SB_POINT_HEEL], zb = p->pt_r[SB_POINT_HEEL] - p->mp.r_cg;
    r->pinned = 0;
    sbi_dyn_kin_of(r, r->y0_free, &k);
    double vh = k.s.vz + r->y0_free[2] * (xb * k.ct - zb * k.st);
    if (!bad && R >= 0.0 && vh <= 0.0) {
        r->pinned = 1;
        res->pivot_started = 1;
        return;
    }
    memcpy(y, r->y0_free, sizeof r->y0_free);
    res->pivot_released = 1;
    res->pivot_release_time = res->pivot_release_distance = res->pinned_time = 0.0;
}

/* The seated start: the petal sits on the projectile, so the contact and no-gap event
 * functions start exactly at zero, where neither a root finder nor the metrics can tell on which
 * side the petal goes. The first step is one short RK4 step (1e-3 of an output interval); from
 * its end on no event function is zero, and the state there decides: a point that went below
 * the surface is in contact from t = 0, a petal that lifts off at once has no contact at all.
 * A lifted start (initial.lift_mm > 0 or initial.theta_deg) is not seated: no step, the state at
 * t = 0 decides. Mode heel: the pin holds from t = 0 or released there (sbi_events_pivot_start); a
 * pin whose reaction fell below 0 within the seated step releases at its end. y is advanced in
 * place; returns the time reached (0 on failure of the step). */
double sbi_events_start(run_ctx *r, double *y, tracker *tk, sb_result *res, double *g)
{
    *tk = (tracker){{0, 0}, -1.0, 0, 0.0, INFINITY, 0.0};
    r->separated = 0;
    double t = 0.0;
    if (r->seated) {
        double h = SEATED_STEP_FRACTION * r->d->run.output_interval / r->aero.V, y1[NEQ];
        if (sbi_rk4_step(r, y, h, y1) == 0) {
            memcpy(y, y1, sizeof y1);
            t = h;
        }
    }
    sbi_events_eval(r, y, g);
    int below[SB_NPOINTS], sep_above;
    sbi_events_state_of(g, below, &sep_above);
    set_state(r, tk, res, 0.0, below, sep_above);
    if (r->pinned && g[EV_PIVOT] < 0.0) {
        sbi_events_release(r, y, t, tk, res);
        sbi_events_eval(r, y, g);
    }
    return t;
}

/* Safety net at every output time: a frozen flag or a metric state that no longer matches the
 * state (an event function that crossed zero twice within a step, so no root was seen) is
 * brought in line at this time, so a stale flag lives at most one output interval. smp is the
 * output sample of a state (its clearances give the contact and separation state, the pivot's
 * reaction its release; the flow has no flag without hysteresis since revision 4, so the pose
 * itself is not needed). Returns 0 when nothing changed, else RESYNC_STATE (counted as an event)
 * with RESYNC_RHS when the right-hand side changed too (the solver is then re-initialised). */
int sbi_events_resync(run_ctx *r, double t, const sb_sample *smp, tracker *tk, sb_result *res)
{
    int changed = 0;
    double g[NEV];
    contact_events(r, smp->heel_clearance, smp->front_clearance, smp->min_clearance, g);
    if (r->pinned && smp->pivot_reaction < 0.0)
        changed = RESYNC_STATE | RESYNC_RHS | RESYNC_RELEASE;
    int below[SB_NPOINTS], sep_above;
    sbi_events_state_of(g, below, &sep_above);
    if (below[0] != tk->below[0] || below[1] != tk->below[1] || sep_above != tk->sep_above) {
        changed |= RESYNC_STATE;
        if (set_state(r, tk, res, t, below, sep_above)) changed |= RESYNC_RHS;
    }
    if (changed) res->events++;
    return changed;
}
