/* objective_method.c: the method section of an objective file (see objective.h, sb_method):
 * the strategy (sample-polish or starts) and its defaults, the NLopt algorithm checked through
 * optimizer.h (sb_algo_check, sb_algo_properties), the stopping criteria, the refining
 * session, the sensitivity step; and the pareto section (its bounds, the metrics of the front,
 * checked against the recorded ones, their scales and the hypervolume's reference point), read
 * last, once every recorded metric is known. Read with core/keytable.h; located errors as every
 * parser.
 * Depends on objective_impl.h, keytable.h, yamlutil.h, kernel.h, optimizer.h. */
#include "opt/objective_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/keytable.h"
#include "core/yamlutil.h"
#include "sabot/kernel.h" /* sb_metric_reachable */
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

/* pareto: {points, metrics, scales, reference} (the lists read by hand) */
static const char *const pareto_lists[] = {"metrics", "scales", "reference", NULL};
static const sb_key pareto_keys[] = {
    SB_KEY_INT("points", sb_method, pareto_points, 1, 100, 0,
               "bounds of sabot pareto (3 metrics: per metric, at most 10)"),
};
static const sb_keytable pareto_table = {pareto_keys, SB_NKEYS(pareto_keys), pareto_lists};
#define PARETO_GRID_MAX 10 /* points of a 3-metric front: points x points bounded runs */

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
    return SB_OK;
}

/* ---- pareto ---- */

/* The recorded metrics a front may name, for messages: every name, or with several cases
 * those of the first case without their @CASE. */
static void front_metric_list(const sb_objective *o, char *buf, size_t len)
{
    size_t w = 0;
    buf[0] = '\0';
    const char *c0 = o->ncases > 1 ? o->cases[0].name : NULL;
    for (size_t i = 0; i < o->nmetrics && w < len; i++) {
        const char *m = o->mnames[i], *at = strchr(m, '@');
        if (c0 && (!at || strcmp(at + 1, c0))) continue;
        int n = at ? (int)(at - m) : (int)strlen(m);
        int k = snprintf(buf + w, len - w, "%s%.*s", w ? ", " : "", n, m);
        w += k > 0 ? (size_t)k : 0;
    }
}

/* pareto.metrics[i] = name is a recorded metric, or a located reason why not. */
static int check_front_metric(const sb_objective *o, sb_ynode n, const char *field,
                              const char *name, char *err, size_t errlen)
{
    if (sb_objective_metric_index(o, name) >= 0) return SB_OK;
    char list[2048], cases[OBJ_MAX_CASES * (CASE_NAME_MAX + 2)] = "", base[SB_PARETO_NAME_MAX];
    front_metric_list(o, list, sizeof list);
    for (size_t c = 0; c < o->ncases; c++)
        snprintf(cases + strlen(cases), sizeof cases - strlen(cases), "%s%s", c ? ", " : "",
                 o->cases[c].name);
    const char *at = strchr(name, '@');
    snprintf(base, sizeof base, "%.*s", at ? (int)(at - name) : (int)strlen(name), name);
    char with0[SB_PARETO_NAME_MAX + CASE_NAME_MAX + 2];
    snprintf(with0, sizeof with0, "%s@%s", base, o->cases[0].name);
    int base_known = o->ncases == 1 ? sb_objective_metric_index(o, base) >= 0
                                    : sb_objective_metric_index(o, with0) >= 0;
    if (at && o->ncases == 1 && base_known)
        return sb_yerr(n, field, err, errlen,
                       "'%s': this objective has one case, its metrics carry no @CASE "
                       "(allowed: %s)",
                       name, base);
    if (at && base_known)
        return sb_yerr(n, field, err, errlen,
                       "unknown case '%s' in '%s' (allowed: %s@CASE, CASE "
                       "one of %s)",
                       at + 1, name, base, cases);
    if (!at && base_known)
        return sb_yerr(n, field, err, errlen,
                       "'%s' is recorded per case in this objective (allowed: %s@CASE, CASE one "
                       "of %s)",
                       name, name, cases);
    return sb_yerr(n, field, err, errlen, "unknown metric '%s' (allowed: %s%s%s)", name, list,
                   o->ncases > 1 ? ", each as METRIC@CASE, CASE one of " : "",
                   o->ncases > 1 ? cases : "");
}

/* pareto.KEY: a list of want entries (0: the metrics, 2 or 3). */
static int front_list(sb_ynode p, const char *key, size_t want, sb_ynode *seq, char *err,
                      size_t errlen)
{
    char f[64];
    snprintf(f, sizeof f, "pareto.%s", key);
    *seq = sb_ymap_get(p, key);
    if (!sb_ynode_is_seq(*seq))
        return sb_yerr(*seq, f, err, errlen, "expected a list [...], found %s",
                       sb_ynode_kind(*seq));
    size_t n = sb_yseq_len(*seq);
    if (want == 0 && (n < 2 || n > SB_PARETO_MAX_METRICS))
        return sb_yerr(*seq, f, err, errlen,
                       "%zu metric%s (allowed: 2 or 3 metrics, e.g. [separation_distance_m, "
                       "max_theta_to_separation_deg])",
                       n, n == 1 ? "" : "s");
    if (want && n != want)
        return sb_yerr(*seq, f, err, errlen, "%zu values for %zu metrics (allowed: one per metric)",
                       n, want);
    return SB_OK;
}

/* The front's metrics: recorded, distinct, each with a scale (pareto.scales or its term) and,
 * when it may be not reached, its term's if_not_reached. */
static int parse_front_metrics(sb_objective *o, sb_ynode p, sb_pareto_spec *ps, char *err,
                               size_t errlen)
{
    sb_ynode seq, sc = sb_ymap_get(p, "scales");
    int st = front_list(p, "metrics", 0, &seq, err, errlen);
    if (st) return st;
    ps->nmetrics = (int)sb_yseq_len(seq);
    ps->named = 1;
    if (sb_ynode_present(sc)) st = front_list(p, "scales", (size_t)ps->nmetrics, &sc, err, errlen);
    for (int i = 0; i < ps->nmetrics && !st; i++) {
        char f[64];
        snprintf(f, sizeof f, "pareto.metrics[%d]", i);
        sb_ynode n = sb_yseq_at(seq, (size_t)i);
        st = sb_ynode_string(n, f, ps->metrics[i], sizeof ps->metrics[i], err, errlen);
        if (!st) st = check_front_metric(o, n, f, ps->metrics[i], err, errlen);
        for (int j = 0; j < i && !st; j++)
            if (!strcmp(ps->metrics[j], ps->metrics[i]))
                st = sb_yerr(n, f, err, errlen,
                             "'%s' is metrics[%d] too (allowed: distinct metrics)", ps->metrics[i],
                             j);
        if (st) break;
        char base[SB_PARETO_NAME_MAX];
        snprintf(base, sizeof base, "%.*s", (int)strcspn(ps->metrics[i], "@"), ps->metrics[i]);
        double ts = 0, nr;
        int has_nr = 0, term = sb_objective_term_for(o, base, &ts, &has_nr, &nr);
        if (sb_metric_reachable(base) && !(term && has_nr))
            return sb_yerr(n, f, err, errlen,
                           "'%s' may be not reached: the front counts its term's if_not_reached "
                           "(allowed: add '%s: {weight: 0, scale: ..., if_not_reached: ...}' to "
                           "objective)",
                           ps->metrics[i], base);
        if (sb_ynode_present(sc)) {
            snprintf(f, sizeof f, "pareto.scales[%d]", i);
            sb_ynode v = sb_yseq_at(sc, (size_t)i);
            st = sb_ynode_number(v, f, &ps->scale[i], err, errlen);
            if (!st && !(ps->scale[i] > 0))
                st = sb_yerr(v, f, err, errlen, "scale %g (allowed: > 0, in the metric's units)",
                             ps->scale[i]);
        } else if (term) {
            ps->scale[i] = ts;
        } else {
            st = sb_yerr(n, f, err, errlen,
                         "'%s' has no scale (allowed: pareto.scales: [...], one per metric, or "
                         "the term '%s: {weight: 0, scale: ...}' in objective)",
                         ps->metrics[i], base);
        }
    }
    return st;
}

int sbi_obj_parse_pareto(sb_objective *o, sb_ynode root, char *err, size_t errlen)
{
    sb_method *me = &o->method;
    sb_pareto_spec *ps = &me->pareto;
    memset(ps, 0, sizeof *ps);
    ps->nmetrics = 2;
    snprintf(ps->metrics[0], sizeof ps->metrics[0], "contact_time_s");
    snprintf(ps->metrics[1], sizeof ps->metrics[1], "separation_distance_m");
    sb_ynode p = sb_ymap_get(root, "pareto");
    if (!sb_ynode_present(p)) return SB_OK;
    if (!sb_ynode_is_map(p)) return sb_yerr(p, "pareto", err, errlen, "expected a map");
    unsigned char present[SB_NKEYS(pareto_keys)];
    int st = sb_keytable_apply(p, &pareto_table, "pareto", me, present, err, errlen);
    if (st) return st;
    if (sb_ynode_present(sb_ymap_get(p, "metrics"))) {
        st = parse_front_metrics(o, p, ps, err, errlen);
    } else if (sb_ynode_present(sb_ymap_get(p, "scales"))) {
        return sb_yerr(sb_ymap_get(p, "scales"), "pareto.scales", err, errlen,
                       "scales without metrics (allowed: give pareto.metrics, or leave the "
                       "default pair to its terms' scales)");
    }
    if (st) return st;
    if (ps->nmetrics == 3 && present[0] && me->pareto_points > PARETO_GRID_MAX)
        return sb_yerr(sb_ymap_get(p, "points"), "pareto.points", err, errlen,
                       "%d points with 3 metrics are %d bounded runs (allowed: 1 .. %d with 3 "
                       "metrics, a grid of points x points)",
                       me->pareto_points, me->pareto_points * me->pareto_points, PARETO_GRID_MAX);
    sb_ynode ref = sb_ymap_get(p, "reference");
    if (!sb_ynode_present(ref)) return SB_OK;
    st = front_list(p, "reference", (size_t)ps->nmetrics, &ref, err, errlen);
    for (int i = 0; i < ps->nmetrics && !st; i++) {
        char f[64];
        snprintf(f, sizeof f, "pareto.reference[%d]", i);
        st = sb_ynode_number(sb_yseq_at(ref, (size_t)i), f, &ps->reference[i], err, errlen);
    }
    ps->has_reference = !st;
    return st;
}
