/* discard_metrics.c: the scalar outputs of a discard by name (robust.h): the dart's impulse,
 * force and dispersion proxy, the sabot's contact time, separation and weakest strength
 * margin, and each petal's kernel metrics as petalK.METRIC. Depends on robust.h, kernel.h, units.h.
 */
#include "sabot/robust.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sabot/units.h"

#define MRAD_PER_RAD 1e3

static const char *const dart_names[] = {"dart_impulse_Ns",
                                         "dart_impulse_az0_Ns",
                                         "dart_impulse_az90_Ns",
                                         "dart_impulse_azimuth_deg",
                                         "dart_contact_impulse_Ns",
                                         "dart_gap_impulse_Ns",
                                         "dart_asymmetry",
                                         "dart_peak_force_N",
                                         "dart_peak_force_time_s",
                                         "dart_kick_mps",
                                         "dart_kick_angle_mrad",
                                         "sabot_contact_time_s",
                                         "sabot_separation_distance_m",
                                         "sabot_strength_margin",
                                         NULL};

static size_t count(const char *const *v)
{
    size_t n = 0;
    while (v[n])
        n++;
    return n;
}

char **sb_discard_metric_names(int npetals)
{
    size_t nd = count(dart_names), nm = count(sb_metric_names());
    size_t n = nd + (size_t)npetals * nm;
    char **names = calloc(n + 1, sizeof *names);
    if (!names) return NULL;
    size_t k = 0;
    for (size_t i = 0; i < nd; i++)
        names[k++] = strdup(dart_names[i]);
    for (int p = 0; p < npetals; p++)
        for (size_t i = 0; i < nm; i++) {
            char buf[96];
            snprintf(buf, sizeof buf, "petal%d.%s", p + 1, sb_metric_names()[i]);
            names[k++] = strdup(buf);
        }
    for (size_t i = 0; i < n; i++)
        if (!names[i]) {
            sb_discard_metric_names_free(names);
            return NULL;
        }
    return names;
}

void sb_discard_metric_names_free(char **names)
{
    if (!names) return;
    for (size_t i = 0; names[i]; i++)
        free(names[i]);
    free(names);
}

static double sabot_contact_time(const sb_discard_result *r)
{
    double t = 0.0;
    for (int i = 0; i < r->npetals; i++)
        t = fmax(t, r->petal[i].contact_time);
    return t;
}

static double sabot_separation(const sb_discard_result *r)
{
    double s = 0.0;
    for (int i = 0; i < r->npetals; i++) {
        if (!r->petal[i].separation_reached) return NAN;
        s = fmax(s, r->petal[i].separation_distance);
    }
    return s;
}

/* The weakest petal's launch-load strength margin (kernel.h: sb_result.launch), NaN when a
 * petal's design has no launch section. */
static double sabot_strength(const sb_discard_result *r)
{
    double m = INFINITY;
    for (int i = 0; i < r->npetals; i++) {
        if (!r->petal[i].launch.computed) return NAN;
        m = fmin(m, r->petal[i].launch.strength_margin);
    }
    return r->npetals > 0 ? m : NAN;
}

/* A petalK.METRIC name. */
static int petal_metric(const sb_discard_result *r, const char *name, double *value)
{
    int k = 0, used = 0;
    if (sscanf(name, "petal%d.%n", &k, &used) != 1 || used == 0 || k < 1 || k > r->npetals)
        return SB_ERR_INPUT;
    int reached = 1;
    if (sb_result_metric(&r->petal[k - 1], name + used, value, &reached) != SB_OK)
        return SB_ERR_INPUT;
    if (!reached) *value = NAN;
    return SB_OK;
}

int sb_discard_metric(const sb_discard_result *r, const char *name, double *value)
{
    const double v[] = {r->J,
                        r->J_az0,
                        r->J_az90,
                        r->J_azimuth * SB_DEG_PER_RAD,
                        r->J_contact,
                        r->J_gap,
                        r->J_radial_sum > 0.0 ? r->J / r->J_radial_sum : 0.0,
                        r->F_peak,
                        r->t_peak,
                        r->kick,
                        r->kick_angle * MRAD_PER_RAD,
                        sabot_contact_time(r),
                        sabot_separation(r),
                        sabot_strength(r)};
    for (size_t i = 0; dart_names[i]; i++)
        if (!strcmp(name, dart_names[i])) {
            *value = v[i];
            return SB_OK;
        }
    return petal_metric(r, name, value);
}
