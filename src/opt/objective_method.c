/* objective_method.c: the method section of an objective file (see objective.h, sb_method):
 * the strategy (sample-polish or starts) and its defaults, the NLopt algorithm checked through
 * optimizer.h (sb_algo_check, sb_algo_properties), the stopping criteria, the refining
 * session, the sensitivity step; and the pareto section. Read with core/keytable.h; located
 * errors as every parser.
 * Depends on objective_impl.h, keytable.h, yamlutil.h, optimizer.h. */
#include "opt/objective_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/keytable.h"
#include "core/yamlutil.h"
#include "sabot/optimizer.h"

#define DEFAULT_PARETO_POINTS 5
/* The sample-polish defaults, measured on the shipped designs and the check problem of
 * tests/cli_check.sh (docs/optimizer.md): 20 sample points per variable (at least 20), 4
 * polishes by Nelder-Mead (inside AUGLAG with constraints), 80 evaluations each from a first
 * step of 10 % of each range, then a refining LN_COBYLA session of half that. */
#define DEFAULT_POLISHER "LN_NELDERMEAD"
#define DEFAULT_POLISH 4
#define DEFAULT_SAMPLE_PER_VAR 20
#define DEFAULT_SAMPLE_MIN 20
#define DEFAULT_POLISH_MAXEVAL 80
#define DEFAULT_POLISH_XTOL 1e-6
#define DEFAULT_POLISH_STEP 0.1
#define DEFAULT_SENSITIVITY_STEP 0.01
#define DEFAULT_REFINE "LN_COBYLA"

/* method: the strategy, the NLopt algorithm and its stopping criteria */
static const char *const strategy_words[] = {"sample-polish", "starts", NULL};
static const sb_key method_keys[] = {
    SB_KEY_STRING("algorithm", sb_method, algorithm, 0,
                  "NLopt algorithm name (default " DEFAULT_POLISHER ")"),
    SB_KEY_STRING("local_algorithm", sb_method, local_algorithm, 0,
                  "local optimizer of AUGLAG and MLSL"),
    SB_KEY_INT("maxeval", sb_method, maxeval, 0, 1e8, 0, "evaluations per start, 0 = none"),
    SB_KEY_REAL("maxtime_s", sb_method, maxtime, 1.0, 0, INFINITY, 0, "time per start, 0 = none"),
    SB_KEY_REAL("xtol_rel", sb_method, xtol_rel, 1.0, 0, 1, 0, "relative x tolerance"),
    SB_KEY_REAL("ftol_rel", sb_method, ftol_rel, 1.0, 0, 1, 0, "relative f tolerance"),
    SB_KEY_REAL("initial_step", sb_method, initial_step, 1.0, 0, 1, 0,
                "first step, a fraction of each range"),
    SB_KEY_LONG("seed", sb_method, seed, 0, 2147483647.0, 0, "random seed"),
    SB_KEY_INT("starts", sb_method, starts, 1, 1000, 0,
               "strategy starts: starts (k >= 1 from seeded points)"),
    SB_KEY_ENUM("strategy", sb_method, strategy, strategy_words, 0,
                "sample-polish (a global sample, then local polishes) or starts"),
    SB_KEY_INT("sample_points", sb_method, sample_points, 2, 100000, 0,
               "sample-polish: points of the global sample (the initial point among them)"),
    SB_KEY_INT("polish", sb_method, polish, 1, 1000, 0,
               "sample-polish: local searches from the best distinct sample points"),
    SB_KEY_REAL("sensitivity_step", sb_method, sensitivity_step, 1.0, 1e-6, 0.25, 0,
                "finite-difference step of the sensitivities, a fraction of each range"),
    SB_KEY_STRING("refine_algorithm", sb_method, refine_algorithm, 0,
                  "a refining session after each start (none: off)"),
    SB_KEY_INT("refine_maxeval", sb_method, refine_maxeval, 1, 1e8, 0,
               "evaluations of the refining session"),
};
enum {
    METHOD_KEY_MAXEVAL = 2,
    METHOD_KEY_MAXTIME,
    METHOD_KEY_XTOL,
    METHOD_KEY_FTOL,
    METHOD_KEY_STEP,
    METHOD_KEY_STARTS = 8,
    METHOD_KEY_STRATEGY,
    METHOD_KEY_SAMPLE,
    METHOD_KEY_POLISH,
    METHOD_KEY_SENS,
    METHOD_KEY_REFINE,
    METHOD_KEY_REFINE_MAXEVAL
};
static const sb_keytable method_table = {method_keys, SB_NKEYS(method_keys), NULL};

/* pareto: {points} */
static const sb_key pareto_keys[] = {
    SB_KEY_INT("points", sb_method, pareto_points, 1, 100, 0, "bounds of sabot pareto"),
};
static const sb_keytable pareto_table = {pareto_keys, SB_NKEYS(pareto_keys), NULL};

/* The strategy (given, or: starts when the file gives starts or a global algorithm, else
 * sample-polish) and its fields; the sample's default size. */
static int check_strategy(sb_objective *o, sb_ynode m, const unsigned char *present, char *err,
                          size_t errlen)
{
    sb_method *me = &o->method;
    unsigned a;
    char msg[2600];
    int global =
        sb_algo_properties(me->algorithm, &a, msg, sizeof msg) == SB_OK && (a & SB_ALGO_GLOBAL);
    if (!present[METHOD_KEY_STRATEGY])
        me->strategy =
            present[METHOD_KEY_STARTS] || global ? SB_STRATEGY_STARTS : SB_STRATEGY_SAMPLE_POLISH;
    if (me->strategy == SB_STRATEGY_STARTS) {
        const int only_sp[] = {METHOD_KEY_SAMPLE, METHOD_KEY_POLISH};
        for (int i = 0; i < 2; i++)
            if (present[only_sp[i]]) {
                char f[64];
                snprintf(f, sizeof f, "method.%s", method_keys[only_sp[i]].path);
                return sb_yerr(sb_ymap_get(m, method_keys[only_sp[i]].path), f, err, errlen,
                               "%s belongs to strategy sample-polish (allowed: starts)",
                               method_keys[only_sp[i]].path);
            }
        return SB_OK;
    }
    if (present[METHOD_KEY_STARTS])
        return sb_yerr(sb_ymap_get(m, "starts"), "method.starts", err, errlen,
                       "starts belongs to strategy starts (allowed: polish, the local searches "
                       "of sample-polish)");
    if (global)
        return sb_yerr(sb_ymap_get(m, "algorithm"), "method.algorithm", err, errlen,
                       "%s is a global algorithm: sample-polish polishes with a local one "
                       "(allowed: LN_COBYLA, LN_BOBYQA, LN_SBPLX, ..., or strategy: starts)",
                       me->algorithm);
    if (!present[METHOD_KEY_SAMPLE])
        me->sample_points =
            (int)fmax(DEFAULT_SAMPLE_MIN, DEFAULT_SAMPLE_PER_VAR * (double)o->nvars);
    if (!present[METHOD_KEY_MAXEVAL] && !present[METHOD_KEY_MAXTIME] && !present[METHOD_KEY_XTOL] &&
        !present[METHOD_KEY_FTOL]) {
        me->maxeval = DEFAULT_POLISH_MAXEVAL;
        me->xtol_rel = DEFAULT_POLISH_XTOL;
    }
    if (!present[METHOD_KEY_STEP]) me->initial_step = DEFAULT_POLISH_STEP;
    if (me->polish > me->sample_points)
        return sb_yerr(sb_ymap_get(m, "polish"), "method.polish", err, errlen,
                       "%d polishes from %d sample points (allowed: polish <= sample_points)",
                       me->polish, me->sample_points);
    return SB_OK;
}

/* The refining session: given (none: off), or LN_COBYLA by default when the algorithm cannot
 * take the constraints itself (it runs inside AUGLAG, whose answer lies near, not on, the
 * active constraints). */
static int check_refine(sb_objective *o, sb_ynode m, const unsigned char *present, char *err,
                        size_t errlen)
{
    sb_method *me = &o->method;
    if (present[METHOD_KEY_REFINE] && !strcmp(me->refine_algorithm, "none")) {
        me->refine_algorithm[0] = '\0';
        return SB_OK;
    }
    unsigned a;
    char msg[2600];
    if (!present[METHOD_KEY_REFINE]) {
        int wrapped = sb_algo_properties(me->algorithm, &a, msg, sizeof msg) == SB_OK &&
                      !(a & (SB_ALGO_CONSTRAINTS | SB_ALGO_GLOBAL)) && o->ncons > 0;
        snprintf(me->refine_algorithm, sizeof me->refine_algorithm, "%s",
                 wrapped ? DEFAULT_REFINE : "");
    } else if (sb_algo_properties(me->refine_algorithm, &a, msg, sizeof msg) ||
               (a & (SB_ALGO_GLOBAL | SB_ALGO_USES_LOCAL))) {
        return sb_yerr(sb_ymap_get(m, "refine_algorithm"), "method.refine_algorithm", err, errlen,
                       "%s",
                       a & (SB_ALGO_GLOBAL | SB_ALGO_USES_LOCAL)
                           ? "a local algorithm refines (allowed: LN_COBYLA, LN_BOBYQA, ..., none)"
                           : msg);
    }
    if (!present[METHOD_KEY_REFINE_MAXEVAL])
        me->refine_maxeval = me->maxeval > 0 ? (int)fmax(10, (double)me->maxeval / 2) : 40;
    return SB_OK;
}

int sbi_obj_parse_method(sb_objective *o, sb_ynode root, char *err, size_t errlen)
{
    sb_ynode m = sb_ymap_get(root, "method"); /* optional: every field has its default */
    if (sb_ynode_present(m) && !sb_ynode_is_map(m))
        return sb_yerr(m, "method", err, errlen, "expected a section (a mapping), found %s",
                       sb_ynode_kind(m));
    int st;
    sb_method *me = &o->method;
    memset(me, 0, sizeof *me);
    me->seed = 1;
    me->starts = 1;
    me->pareto_points = DEFAULT_PARETO_POINTS;
    me->polish = DEFAULT_POLISH;
    me->sensitivity_step = DEFAULT_SENSITIVITY_STEP;
    snprintf(me->algorithm, sizeof me->algorithm, "%s", DEFAULT_POLISHER);
    unsigned char present[SB_NKEYS(method_keys)];
    memset(present, 0, sizeof present);
    st = sb_ynode_present(m)
             ? sb_keytable_apply(m, &method_table, "method", me, present, err, errlen)
             : SB_OK;
    if (!st) st = check_strategy(o, m, present, err, errlen);
    if (!st) st = check_refine(o, m, present, err, errlen);
    if (st) return st;
    const char *field = NULL;
    char msg[2600];
    st = sb_algo_check(me->algorithm, me->local_algorithm, me->maxeval, me->maxtime, me->xtol_rel,
                       me->ftol_rel, &field, msg, sizeof msg);
    if (st) {
        sb_ynode at = sb_ymap_get(m, field);
        if (!sb_ynode_present(at)) at = sb_ynode_present(m) ? m : root;
        char f[64];
        snprintf(f, sizeof f, "method.%s", field);
        if (!strcmp(field, "maxeval") && !sb_ynode_present(sb_ymap_get(m, "maxeval")))
            snprintf(f, sizeof f, "method");
        return sb_yerr(at, f, err, errlen, "%s", msg);
    }
    sb_ynode p = sb_ymap_get(root, "pareto");
    if (sb_ynode_present(p)) {
        if (!sb_ynode_is_map(p)) return sb_yerr(p, "pareto", err, errlen, "expected a map");
        st = sb_keytable_apply(p, &pareto_table, "pareto", me, NULL, err, errlen);
        if (st) return st;
    }
    return SB_OK;
}
