/* nlopt_algos.c: what the project knows about NLopt's algorithms (the private table of
 * optimizer_impl.h: sb_algo, sb_algo_lookup, sb_algo_local; optimizer.h: sb_algo_name,
 * sb_algo_properties, sb_algo_check):
 * the derivative-free names (for suggestions and "allowed" lists), which are global or run a
 * local optimizer, whether NLopt takes nonlinear inequality constraints for one (a probe asks
 * NLopt itself), the checks of an objective file's method section, and the names of
 * algorithms and results. With optimizer.c (the driver), the one file that includes nlopt.h.
 * Depends on optimizer.h, optimizer_impl.h, util.h (sb_starts_with), yamlutil.h (sb_suggest) and
 * NLopt 2.7. */
#include "sabot/optimizer.h"

#include <nlopt.h>
#include <stdio.h>
#include <string.h>

#include "core/util.h"     /* sb_starts_with */
#include "core/yamlutil.h" /* sb_suggest */
#include "opt/optimizer_impl.h"

static void probe_constraint(unsigned m, double *result, unsigned n, const double *x, double *grad,
                             void *data)
{
    (void)n;
    (void)x;
    (void)grad;
    (void)data;
    for (unsigned i = 0; i < m; i++)
        result[i] = 0;
}

/* Derivative-free NLopt names, for suggestions and "allowed" lists. */
static void algo_names(const char **names, size_t cap, char *list, size_t listlen)
{
    size_t n = 0, used = 0;
    list[0] = '\0';
    for (int a = 0; a < NLOPT_NUM_ALGORITHMS && n + 1 < cap; a++) {
        const char *s = nlopt_algorithm_to_string((nlopt_algorithm)a);
        if (!s || s[1] == 'D') continue; /* LD_*, GD_* */
        names[n++] = s;
        int w = snprintf(list + used, listlen - used, "%s%s", used ? ", " : "", s);
        if (w > 0 && (size_t)w < listlen - used) used += (size_t)w;
    }
    names[n] = NULL;
}

const char *sb_algo_name(size_t i)
{
    for (int a = 0; a < NLOPT_NUM_ALGORITHMS; a++) {
        const char *s = nlopt_algorithm_to_string((nlopt_algorithm)a);
        if (!s || s[1] == 'D') continue; /* LD_*, GD_* */
        if (i-- == 0) return s;
    }
    return NULL;
}

int sb_algo_properties(const char *name, unsigned *props, char *msg, size_t msglen)
{
    sb_algo a;
    *props = 0;
    int st = sb_algo_lookup(name, &a, msg, msglen);
    if (st != SB_OK) return st;
    *props = (a.uses_local ? (unsigned)SB_ALGO_USES_LOCAL : 0u) |
             (a.global ? (unsigned)SB_ALGO_GLOBAL : 0u) |
             (a.constraints ? (unsigned)SB_ALGO_CONSTRAINTS : 0u);
    return SB_OK;
}

int sb_algo_lookup(const char *name, sb_algo *a, char *msg, size_t msglen)
{
    const char *names[NLOPT_NUM_ALGORITHMS + 1];
    char list[2048];
    algo_names(names, NLOPT_NUM_ALGORITHMS + 1, list, sizeof list);
    int alg = (int)nlopt_algorithm_from_string(name);
    if (alg < 0) {
        const char *s = sb_suggest(name, names);
        if (s)
            return sb_fail(msg, msglen, SB_ERR_INPUT,
                           "unknown NLopt algorithm '%s', did you mean '%s'? (allowed: %s)", name,
                           s, list);
        return sb_fail(msg, msglen, SB_ERR_INPUT, "unknown NLopt algorithm '%s' (allowed: %s)",
                       name, list);
    }
    memset(a, 0, sizeof *a);
    a->alg = alg;
    a->gradient = name[1] == 'D' && (name[0] == 'L' || name[0] == 'G');
    if (a->gradient)
        return sb_fail(msg, msglen, SB_ERR_INPUT,
                       "%s needs gradients, which the trajectory kernel does not provide "
                       "(allowed: derivative-free algorithms: %s)",
                       name, list);
    a->global = sb_starts_with(name, "GN_") || sb_starts_with(name, "G_");
    a->uses_local = strstr(name, "AUGLAG") != NULL || strstr(name, "MLSL") != NULL;
    /* NLopt refuses inequality constraints for algorithms that cannot take them: ask it */
    nlopt_opt probe = nlopt_create((nlopt_algorithm)alg, 2);
    if (probe) {
        double tol[1] = {0};
        a->constraints =
            nlopt_add_inequality_mconstraint(probe, 1, probe_constraint, NULL, tol) >= 0;
        nlopt_destroy(probe);
    }
    return SB_OK;
}

int sb_algo_local(const char *name, const sb_algo *a, const char *local, sb_algo *l, char *msg,
                  size_t msglen)
{
    if (!a->uses_local)
        return sb_fail(msg, msglen, SB_ERR_INPUT,
                       "'%s': only AUGLAG and MLSL use a local optimizer, %s does not "
                       "(allowed: leave it out)",
                       local, name);
    int st = sb_algo_lookup(local, l, msg, msglen);
    if (st) return st;
    if (l->uses_local)
        return sb_fail(msg, msglen, SB_ERR_INPUT,
                       "'%s' itself needs a local optimizer (allowed: LN_* or GN_* other "
                       "than AUGLAG and MLSL)",
                       local);
    if (strstr(name, "MLSL") && l->global)
        return sb_fail(msg, msglen, SB_ERR_INPUT,
                       "MLSL runs local searches: '%s' is global (allowed: LN_*)", local);
    return SB_OK;
}

int sb_algo_check(const char *name, const char *local, int maxeval, double maxtime, double xtol_rel,
                  double ftol_rel, const char **field, char *msg, size_t msglen)
{
    sb_algo a, l;
    *field = "algorithm";
    int st = sb_algo_lookup(name, &a, msg, msglen);
    if (st) return st;
    if (local && *local) {
        *field = "local_algorithm";
        st = sb_algo_local(name, &a, local, &l, msg, msglen);
        if (st) return st;
    }
    *field = "maxeval";
    if (a.global && maxeval <= 0 && maxtime <= 0)
        return sb_fail(msg, msglen, SB_ERR_INPUT,
                       "%s is a global algorithm and needs a stopping budget (allowed: "
                       "maxeval >= 1 or maxtime_s > 0)",
                       name);
    if (maxeval <= 0 && maxtime <= 0 && xtol_rel <= 0 && ftol_rel <= 0)
        return sb_fail(msg, msglen, SB_ERR_INPUT,
                       "no stopping criterion (allowed: maxeval, maxtime_s, xtol_rel, ftol_rel)");
    return SB_OK;
}

const char *sbi_opt_algo_name(int alg)
{
    return nlopt_algorithm_to_string((nlopt_algorithm)alg);
}

const char *sb_optimizer_result_name(int result)
{
    return result ? nlopt_result_to_string((nlopt_result)result) : NULL;
}
