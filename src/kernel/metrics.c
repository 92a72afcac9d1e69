/* metrics.c: what a run leaves: the output samples (state, clearances, loads and contact
 * forces), the running maxima, the metrics at the end of a run (docs/model.md section 7), the
 * metrics by name, the interpolated state at a downrange distance and sb_result_free.
 * The launch-load metrics (sbi_metrics_launch) are launch.c's check of the built petal.
 * Depends on run_impl.h (run_ctx, tracker), dynamics.c (pose, contact forces, right-hand side),
 * events.c (event functions and their state), launch.h, units.h. */
#include "kernel/run_impl.h"
#include "sabot/launch.h"
#include "sabot/units.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- samples and the end of a run ---- */

int sbi_metrics_push_sample(sb_result *res, const sb_sample *s)
{
    /* the capacity follows from nsamples: 1024, then doubled when full (a power of two) */
    size_t n = res->nsamples;
    if (n == 0 || (n >= 1024 && (n & (n - 1)) == 0)) {
        size_t nc = n ? 2 * n : 1024;
        sb_sample *ns = realloc(res->samples, nc * sizeof *ns);
        if (!ns) return -1;
        res->samples = ns;
    }
    res->samples[res->nsamples++] = *s;
    return 0;
}

/* d/dt of a section point's clearance: its radial velocity in F (the surface is fixed). */
static double point_clearance_rate(const sb_petal *p, const kin *k, double q, double xi, double rr)
{
    double xb = p->mp.xi_cg - xi, zb = rr - p->mp.r_cg;
    return k->s.vz + q * (xb * k->ct - zb * k->st);
}

void sbi_metrics_make_sample(run_ctx *r, double t, const double *y, sb_sample *smp, kin *kout)
{
    double dy[NEQ];
    eval_out eo;
    kin local;
    kin *kp = kout ? kout : &local;
    sbi_dyn_kin_of(r, y, kp);
    const kin k = *kp;
    const sb_pose s = k.s;
    memset(smp, 0, sizeof *smp);
    if (r->sample_loads) {
        long saved = r->rhs_evals;
        if (sbi_dyn_eval_rhs(r, y, dy, &eo) != 0) memset(&eo, 0, sizeof eo);
        r->rhs_evals = saved; /* samples are not solver work */
    } else {
        /* metrics only (sb_run_metrics): no aerodynamic loads in the samples, only what the
         * metrics read (state, clearances, contact forces) */
        memset(&eo, 0, sizeof eo);
        eo.L.regime = SB_REGIME_OFF;
        double Fz = 0.0, My = 0.0;
        sbi_dyn_contact_forces(r, &k, y[2], eo.Fc, &Fz, &My);
        if (r->pinned && sbi_dyn_pivot_reaction(r, y, &eo.R) != 0) eo.R = 0.0;
    }
    smp->t = t;
    smp->downrange = r->aero.V * t;
    smp->x = s.x;
    smp->z = s.z;
    smp->theta = s.theta;
    smp->u = k.u;
    smp->w = k.w;
    smp->q = y[2];
    smp->vx = s.vx;
    sbi_events_clearances(r, &k, &smp->heel_clearance, &smp->front_clearance, &smp->min_clearance);
    const sb_petal *p = &r->petal;
    smp->heel_clearance_rate =
        point_clearance_rate(p, &k, y[2], p->pt_xi[SB_POINT_HEEL], p->pt_r[SB_POINT_HEEL]);
    smp->front_clearance_rate =
        point_clearance_rate(p, &k, y[2], p->pt_xi[SB_POINT_FRONT], p->pt_r[SB_POINT_FRONT]);
    smp->Fx = eo.Fx;
    smp->Fz = eo.Fz;
    smp->My = eo.My;
    smp->pinned = r->pinned;
    smp->pivot_reaction = r->pinned ? eo.R : 0.0;
    smp->contact_force = eo.Fc[0] + eo.Fc[1] + (r->pinned ? fmax(eo.R, 0.0) : 0.0);
    smp->regime = eo.L.regime;
    smp->reflections = eo.L.reflections;
}

/* Pieces of a sample interval on which the penetration's interpolant is integrated. */
#define HERMITE_PIECES 64
/* The largest |basis function| of a cubic Hermite interpolant's slopes: s (1 - s)^2 <= 4/27. */
#define HERMITE_SLOPE_BOUND (4.0 / 27.0)

/* The cubic Hermite interpolant on [0, h] of values c0, c1 and rates d0, d1, at s in [0, 1]. */
static double hermite(double c0, double c1, double d0, double d1, double h, double s)
{
    double s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * c0 + (s3 - 2 * s2 + s) * h * d0 + (-2 * s3 + 3 * s2) * c1 +
           (s3 - s2) * h * d1;
}

/* 1 when the interpolant of a point's clearance stays above 0 over the interval: it is at
 * least min(c0, c1) - 4/27 h (|d0| + |d1|). */
static int surely_clear(double c0, double c1, double d0, double d1, double h)
{
    return fmin(c0, c1) > HERMITE_SLOPE_BOUND * h * (fabs(d0) + fabs(d1));
}

/* Over one interval of length h, from the clearances c and rates d of the heel and the front at
 * its two ends (index 0: start, 1: end): the integral of max(0, -min(heel, front)) on the two
 * points' Hermite interpolants, and the lowest interpolated clearance in *low (trapezoidal rule
 * on HERMITE_PIECES pieces, each crossing of zero located linearly). */
static double penetration_area(const double ch[2], const double dh[2], const double cf[2],
                               const double df[2], double h, double *low)
{
    *low = fmin(fmin(ch[0], ch[1]), fmin(cf[0], cf[1]));
    if (surely_clear(ch[0], ch[1], dh[0], dh[1], h) && surely_clear(cf[0], cf[1], df[0], df[1], h))
        return 0.0;
    double area = 0.0, prev = 0.0, step = h / HERMITE_PIECES;
    for (int k = 0; k <= HERMITE_PIECES; k++) {
        double s = (double)k / HERMITE_PIECES;
        double c = fmin(hermite(ch[0], ch[1], dh[0], dh[1], h, s),
                        hermite(cf[0], cf[1], df[0], df[1], h, s));
        double p = -c; /* the penetration, positive below the surface */
        *low = fmin(*low, c);
        if (k > 0) {
            if (prev >= 0.0 && p >= 0.0)
                area += 0.5 * (prev + p) * step;
            else if (prev > 0.0 || p > 0.0)
                area += 0.5 * fmax(prev, p) * step * fmax(prev, p) / (fabs(prev) + fabs(p));
        }
        prev = p;
    }
    return area;
}

void sbi_metrics_track_sample(run_ctx *r, sb_result *res, const sb_sample *smp)
{
    if (fabs(smp->theta) > res->max_theta) res->max_theta = fabs(smp->theta);
    if (smp->contact_force > res->peak_contact_force) res->peak_contact_force = smp->contact_force;
    double low = fmin(smp->heel_clearance, smp->front_clearance);
    if (r->tracked && smp->t > r->track_t) {
        const double ch[2] = {r->track_c[0], smp->heel_clearance};
        const double dh[2] = {r->track_d[0], smp->heel_clearance_rate};
        const double cf[2] = {r->track_c[1], smp->front_clearance};
        const double df[2] = {r->track_d[1], smp->front_clearance_rate};
        res->penetration_integral += penetration_area(ch, dh, cf, df, smp->t - r->track_t, &low);
    }
    if (low < res->min_contact_clearance) res->min_contact_clearance = low;
    r->track_t = smp->t;
    r->track_c[0] = smp->heel_clearance;
    r->track_c[1] = smp->front_clearance;
    r->track_d[0] = smp->heel_clearance_rate;
    r->track_d[1] = smp->front_clearance_rate;
    r->tracked = 1;
}

void sbi_metrics_finish(run_ctx *r, double t, const double *y, tracker *tk, sb_result *res)
{
    double g[NEV];
    sbi_events_eval(r, y, g);
    if (tk->t_contact_on >= 0.0) res->contact_time += t - tk->t_contact_on;
    /* at the end: in contact only if a point is below the surface now (in mode contact its
     * force then pushes); separated only if the lowest point is above the level now, and then
     * since the last upward crossing */
    int below[SB_NPOINTS], sep_above;
    sbi_events_state_of(g, below, &sep_above);
    res->in_contact_at_end = below[SB_POINT_HEEL] || below[SB_POINT_FRONT];
    res->separation_reached = sep_above && tk->sep_above;
    res->contact_distance = res->contact_time * r->aero.V;
    res->separation_time = res->separation_reached ? tk->t_sep : 0.0;
    res->separation_distance = res->separation_reached ? tk->t_sep * r->aero.V : 0.0;
    res->final_time = t;
    res->final_downrange = t * r->aero.V;
    sb_pose s;
    sbi_dyn_pose_of(r, y, &s, NULL, NULL);
    res->axial_velocity_lost = -s.vx;
    res->rhs_evals = r->rhs_evals;
    /* pitch up to the separation point: what the petal does while it can still touch the dart */
    res->max_theta_to_sep = 0.0;
    for (size_t i = 0; i < res->nsamples; i++) {
        const sb_sample *smp = &res->samples[i];
        if (res->separation_reached && smp->t > res->separation_time) break;
        res->max_theta_to_sep = fmax(res->max_theta_to_sep, fabs(smp->theta));
    }
    /* and the pitch at the separation time itself (interpolated between its samples), so that
     * the metric does not jump by a sample's pitch increment when t_sep crosses a sample time */
    sb_sample at;
    if (res->separation_reached &&
        sb_result_at_downrange(res, res->separation_distance, &at) == SB_OK)
        res->max_theta_to_sep = fmax(res->max_theta_to_sep, fabs(at.theta));
    /* mode heel: a pin that never released held to the end */
    if (res->pivot_started && !res->pivot_released) res->pinned_time = t;
    /* the re-approach after separation: the lowest local minimum of the lowest point's
     * clearance since the last upward crossing (sbi_events_reapproach), or the clearance at the end
     * when it is lower (a petal still approaching, or one that never came back) */
    kin k;
    sbi_dyn_kin_of(r, y, &k);
    sbi_events_lowest(r, &k, y[2], &res->final_lowest_clearance, &res->final_lowest_rate);
    res->min_clearance_after_sep = NAN;
    res->reapproach_time = res->reapproach_distance = NAN;
    res->approaching_at_end = 0;
    if (res->separation_reached) {
        double m = tk->reap_min, tm = tk->t_reap;
        if (!(m <= res->final_lowest_clearance)) {
            m = res->final_lowest_clearance;
            tm = t;
        }
        res->min_clearance_after_sep = m;
        res->reapproach_time = tm;
        res->reapproach_distance = tm * r->aero.V;
        res->approaching_at_end =
            res->final_lowest_clearance < SB_APPROACH_MULTIPLE * r->d->run.separation_clearance &&
            res->final_lowest_rate < 0.0;
    }
}

double sb_sample_kinetic_energy(const sb_result *res, const sb_sample *s)
{
    /* u, w are the body-axis components of the CG velocity: |v|^2 = u^2 + w^2 */
    return 0.5 * res->mp.mass * (s->u * s->u + s->w * s->w) + 0.5 * res->mp.Iyy * s->q * s->q;
}

void sb_result_free(sb_result *res)
{
    if (!res) return;
    free(res->samples);
    res->samples = NULL;
    res->nsamples = 0;
}

/* ---- metrics by name ---- */

static const char *const metric_names[] = {"contact_time_s",
                                           "contact_distance_m",
                                           "separation_distance_m",
                                           "separation_time_s",
                                           "max_theta_deg",
                                           "max_theta_to_separation_deg",
                                           "final_downrange_m",
                                           "axial_velocity_lost_mps",
                                           "contact_impulse_Ns",
                                           "peak_contact_force_N",
                                           "penetration_integral_m_s",
                                           "min_contact_clearance_m",
                                           "min_clearance_after_separation_m",
                                           "reapproach_distance_m",
                                           "approaching_at_end",
                                           "mass_kg",
                                           "Iyy_kg_m2",
                                           "x_cg_m",
                                           "r_cg_m",
                                           "groove_shear_margin",
                                           "wall_stress_margin",
                                           "strength_margin",
                                           "strength_governing",
                                           "strength_station_m",
                                           "groove_shear_MPa",
                                           "wall_stress_MPa",
                                           "setback_mps2",
                                           "setback_g",
                                           NULL};

const char *const *sb_metric_names(void)
{
    return metric_names;
}

/* name is the metric or the metric with a case suffix (METRIC@CASE) */
static int names_metric(const char *name, const char *metric)
{
    size_t n = strlen(metric);
    return !strncmp(name, metric, n) && (name[n] == '\0' || name[n] == '@');
}

int sb_metric_reachable(const char *name)
{
    return !strncmp(name, "separation_", strlen("separation_")) ||
           names_metric(name, "min_clearance_after_separation_m") ||
           names_metric(name, "reapproach_distance_m");
}

/* The launch metrics by name: 1 and *v for one of them (NaN when not computed), else 0. */
static int launch_metric(const sb_result *res, const char *name, double *v)
{
    const double nan = NAN;
    int on = res->launch.computed;
    if (!strcmp(name, "groove_shear_margin"))
        *v = res->launch.groove_shear_margin;
    else if (!strcmp(name, "wall_stress_margin"))
        *v = res->launch.wall_stress_margin;
    else if (!strcmp(name, "strength_margin"))
        *v = res->launch.strength_margin;
    else if (!strcmp(name, "strength_governing"))
        *v = on ? (double)res->launch.governing : nan;
    else if (!strcmp(name, "strength_station_m"))
        *v = res->launch.xi_governing;
    else if (!strcmp(name, "groove_shear_MPa"))
        *v = res->launch.tau * SB_MPA_PER_PA;
    else if (!strcmp(name, "wall_stress_MPa"))
        *v = res->launch.sigma_max * SB_MPA_PER_PA;
    else if (!strcmp(name, "setback_mps2"))
        *v = res->launch.setback;
    else if (!strcmp(name, "setback_g"))
        *v = res->launch.setback_g;
    else
        return 0;
    if (!on) *v = nan;
    return 1;
}

int sbi_metrics_launch(const sb_design *d, const sb_petal *p, sb_result *res, char *err,
                       size_t errlen)
{
    const double nan = NAN;
    res->launch.computed = 0;
    res->launch.groove_shear_margin = res->launch.wall_stress_margin = nan;
    res->launch.strength_margin = res->launch.xi_governing = nan;
    res->launch.tau = res->launch.sigma_max = res->launch.setback = res->launch.setback_g = nan;
    res->launch.governing = 0;
    if (!d->launch.has_launch) return SB_OK;
    sb_launch_in in;
    sb_launch_out *out = malloc(sizeof *out);
    if (!out) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    sb_launch_from_design(d, p, &in);
    int rc = sb_launch_check(p, &in, out, err, errlen);
    if (rc == SB_OK) {
        res->launch.computed = 1;
        res->launch.groove_shear_margin = out->groove_shear_margin;
        res->launch.wall_stress_margin = out->wall_stress_margin;
        res->launch.strength_margin = out->strength_margin;
        res->launch.governing = (int)out->governing;
        res->launch.xi_governing = out->xi_governing;
        res->launch.tau = out->tau;
        res->launch.sigma_max = out->sigma_max;
        res->launch.setback = out->a;
        res->launch.setback_g = out->a_g;
    }
    free(out);
    return rc;
}

int sb_result_metric(const sb_result *res, const char *name, double *value, int *reached)
{
    int ok = 1;
    double v = 0.0;
    if (!strcmp(name, "contact_time_s"))
        v = res->contact_time;
    else if (!strcmp(name, "contact_distance_m"))
        v = res->contact_distance;
    else if (!strcmp(name, "separation_distance_m")) {
        v = res->separation_distance;
        ok = res->separation_reached;
    } else if (!strcmp(name, "separation_time_s")) {
        v = res->separation_time;
        ok = res->separation_reached;
    } else if (!strcmp(name, "max_theta_deg"))
        v = res->max_theta * SB_DEG_PER_RAD;
    else if (!strcmp(name, "max_theta_to_separation_deg"))
        v = res->max_theta_to_sep * SB_DEG_PER_RAD;
    else if (!strcmp(name, "final_downrange_m"))
        v = res->final_downrange;
    else if (!strcmp(name, "axial_velocity_lost_mps"))
        v = res->axial_velocity_lost;
    else if (!strcmp(name, "contact_impulse_Ns"))
        v = res->contact_impulse;
    else if (!strcmp(name, "peak_contact_force_N"))
        v = res->peak_contact_force;
    else if (!strcmp(name, "penetration_integral_m_s"))
        v = res->penetration_integral;
    else if (!strcmp(name, "min_contact_clearance_m"))
        v = res->min_contact_clearance;
    else if (!strcmp(name, "min_clearance_after_separation_m")) {
        v = res->min_clearance_after_sep;
        ok = res->separation_reached;
    } else if (!strcmp(name, "reapproach_distance_m")) {
        v = res->reapproach_distance;
        ok = res->separation_reached;
    } else if (!strcmp(name, "approaching_at_end"))
        v = res->approaching_at_end;
    else if (!strcmp(name, "mass_kg"))
        v = res->mp.mass;
    else if (!strcmp(name, "Iyy_kg_m2"))
        v = res->mp.Iyy;
    else if (!strcmp(name, "x_cg_m"))
        v = res->mp.xi_cg;
    else if (!strcmp(name, "r_cg_m"))
        v = res->mp.r_cg;
    else if (launch_metric(res, name, &v))
        ok = res->launch.computed;
    else
        return SB_ERR_INPUT;
    *value = v;
    if (reached) *reached = ok;
    return SB_OK;
}

/* ---- the state at a downrange distance ---- */

int sb_result_at_downrange(const sb_result *res, double downrange, sb_sample *out)
{
    if (!res->nsamples || isnan(downrange)) return SB_ERR_INPUT;
    const sb_sample *s = res->samples;
    size_t n = res->nsamples;
    if (downrange <= s[0].downrange) {
        *out = s[0];
        return SB_OK;
    }
    if (downrange >= s[n - 1].downrange) {
        *out = s[n - 1];
        return SB_OK;
    }
    size_t lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (s[mid].downrange <= downrange)
            lo = mid;
        else
            hi = mid;
    }
    double f = (downrange - s[lo].downrange) / (s[hi].downrange - s[lo].downrange);
    *out = s[lo];
#define LERP(fld) (out->fld = s[lo].fld + f * (s[hi].fld - s[lo].fld))
    LERP(t);
    LERP(downrange);
    LERP(x);
    LERP(z);
    LERP(theta);
    LERP(u);
    LERP(w);
    LERP(q);
    LERP(vx);
    LERP(heel_clearance);
    LERP(front_clearance);
    LERP(min_clearance);
    LERP(heel_clearance_rate);
    LERP(front_clearance_rate);
    LERP(Fx);
    LERP(Fz);
    LERP(My);
    LERP(contact_force);
#undef LERP
    return SB_OK;
}
