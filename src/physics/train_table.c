/* train_table.c: the attached reflection train tabulated over (M1, alpha) (docs/model.md, "The
 * train table"). Every point of a train of turn alpha from an inlet at M1 lies at x_k = (h_in /
 * tan alpha) X_k(M1, alpha), with p_k = p_1 P_k(M1, alpha) and margin m_k(M1, alpha) =
 * theta_max(M_k) - alpha: the train is a function of two variables, scaled by h_in and p_1. A
 * node of the grid holds its train's points (X, P, M, m), solved shock by shock as sb_gap_solve
 * does, up to the first irregular point or TT_POINTS points; a query interpolates them
 * bicubically (Catmull-Rom: C1 across the nodes) over the 4 x 4 nodes about (M1, alpha). A point
 * is interpolated only where, at all 16 nodes, every shock before it has a margin of at least
 * TT_GUARD: near detachment the shock angle goes as the square root of the margin, which a
 * polynomial does not follow, and there gap.c solves the remaining shocks exactly.
 * The nodes live in a table object (aero.h sb_train_table) that a caller creates, shares between
 * threads and frees; a run given none uses the library's default table, created on first use
 * (sb_train_table_default) and freed by sb_train_table_free_default. In a table each node is
 * built on first use, once, and shared by every thread using the table: a node is published by
 * an atomic compare-and-exchange of its pointer, and its content depends on its (M1, alpha)
 * alone, so the results do not depend on the table, on which thread built the node or when. A
 * thread keeps its last lookup: the loads, the event function and the classifier ask for the
 * train of one state in turn.
 * Depends on aero_impl.h (the table's interface), gasdyn.h. */
#include "physics/aero_impl.h"

#include <math.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

#include "sabot/gasdyn.h"

/* The grid: M1 = TT_M0 + i TT_DM, and alpha = TT_A0 exp(j TT_DLA) (rad), geometric: the points
 * lie at distances that scale as 1 / tan(alpha) (a train converges on the closure point
 * h_in / tan(alpha)), so the table holds xi tan(alpha) and steps alpha by a fixed ratio. */
#define TT_M0 1.5
#define TT_DM 0.025
#define TT_NM 341 /* to M1 = 10 */
#define TT_A0 (0.2 * SB_PI / 180.0)
#define TT_DLA 0.01
#define TT_NA 543 /* to alpha = 45.2 deg */
/* The gas the table is for: air (every shipped design). A design of another gamma solves every
 * shock: a table per gamma would make a study that varies gamma build one per run, and a
 * fixed number of them would make the results depend on which gammas came first. */
#define TT_GAMMA SB_GAMMA_AIR

/* A node's train: points k = 2 .. n at v[k - 2] (the inlet, k = 1, is never interpolated), in a
 * block of its own size (most trains at large alpha end after a few points). */
typedef struct tt_node {
    int n;      /* the last point stored (the first irregular one, or TT_POINTS) */
    int n_safe; /* points 2 .. n_safe follow shocks of margin >= TT_GUARD (1: none) */
    double v[][TT_VALUES];
} tt_node;

/* A table: its nodes, NULL until built (calloc'd: untouched pages of the array cost no memory),
 * how many are built and their bytes, and an id no other table of the process had (the
 * thread's last lookup names its table by it, since a freed table's address may come back). */
struct sb_train_table {
    unsigned long id;
    atomic_size_t built, bytes;
    _Atomic(tt_node *) nodes[TT_NM * TT_NA];
};

/* The process-wide state of the tables: the ids given so far and the default table. */
static atomic_ulong table_ids;
static _Atomic(sb_train_table *) default_table;

sb_train_table *sb_train_table_create(void)
{
    /* all bits zero: null node pointers and zero counts (the lock-free atomics of every
     * platform the project builds on), without touching the array's pages */
    sb_train_table *t = calloc(1, sizeof *t);
    if (!t) return NULL;
    t->id = atomic_fetch_add_explicit(&table_ids, 1, memory_order_relaxed) + 1;
    return t;
}

void sb_train_table_free(sb_train_table *t)
{
    if (!t) return;
    for (size_t c = 0; c < (size_t)TT_NM * TT_NA; c++)
        free(atomic_load_explicit(&t->nodes[c], memory_order_acquire));
    free(t);
}

sb_train_table *sb_train_table_default(void)
{
    sb_train_table *t = atomic_load_explicit(&default_table, memory_order_acquire);
    if (t) return t;
    sb_train_table *mine = sb_train_table_create();
    if (!mine) return NULL;
    sb_train_table *expect = NULL;
    if (atomic_compare_exchange_strong_explicit(&default_table, &expect, mine, memory_order_acq_rel,
                                                memory_order_acquire))
        return mine;
    sb_train_table_free(mine); /* another thread published the default first */
    return expect;
}

void sb_train_table_free_default(void)
{
    sb_train_table_free(atomic_exchange_explicit(&default_table, NULL, memory_order_acq_rel));
}

void sb_train_table_stats(const sb_train_table *t, size_t *nodes, size_t *bytes)
{
    if (!t) t = atomic_load_explicit(&default_table, memory_order_acquire);
    if (nodes) *nodes = t ? atomic_load_explicit(&t->built, memory_order_relaxed) : 0;
    if (bytes) *bytes = t ? atomic_load_explicit(&t->bytes, memory_order_relaxed) : 0;
}

/* The train of one node, h_in = 1, p_1 = 1, into v (points 2 .. TT_POINTS at v[k - 2]): the
 * rules of gap.c's next_point, with every point's margin. Sets *n and *n_safe. */
static void build_train(double M1, double alpha, double gamma, double v[][TT_VALUES], int *n,
                        int *n_safe)
{
    sb_gas_turn turn;
    sb_gas_turn_init(alpha, &turn);
    double ta = turn.tan_t, x = 0.0, M = M1, pr = 1.0;
    *n = 1;
    *n_safe = 1;
    int safe = 1;
    for (int k = 1; k <= TT_POINTS; k++) {
        sb_oblique_weak os;
        int ok = M > 1.0 && sb_gas_oblique_weak_turn(M, gamma, &turn, &os) == SB_OK;
        /* the margin theta_max(M) - alpha from the shock's tan theta_max (-alpha at M <= 1, as
         * gap.c's reflection_margin) */
        double m = ok ? atan(os.tan_theta_max) - alpha : -alpha;
        if (k >= 2) {
            v[k - 2][TT_XI] = x * ta;
            v[k - 2][TT_PR] = pr;
            v[k - 2][TT_M] = M;
            v[k - 2][TT_MG] = m;
        }
        *n = k;
        if (safe) *n_safe = k;
        if (!ok || !(os.tan_theta_max >= ta))
            return; /* point k is irregular: the train ends in its stem */
        if (!(m >= TT_GUARD)) safe = 0;
        if (k % 2 == 1)
            x += (1.0 - x * ta) / os.tan_beta; /* from the face, in axis-parallel flow */
        else
            x = (1.0 + x * os.tan_beta_rel) / (os.tan_beta_rel + ta); /* from the projectile */
        M = os.M2;
        pr *= os.p2_p1;
    }
}

/* Node (i, j), built on first use; NULL only when out of memory (the train is then solved shock
 * by shock). */
static const tt_node *node_at(sb_train_table *t, int i, int j)
{
    _Atomic(tt_node *) *cell = &t->nodes[(size_t)i * TT_NA + j];
    tt_node *nd = atomic_load_explicit(cell, memory_order_acquire);
    if (nd) return nd;
    double v[TT_POINTS - 1][TT_VALUES];
    int n, n_safe;
    build_train(TT_M0 + i * TT_DM, TT_A0 * exp(j * TT_DLA), TT_GAMMA, v, &n, &n_safe);
    size_t bytes = (size_t)(n > 1 ? n - 1 : 0) * sizeof v[0];
    tt_node *mine = malloc(sizeof *mine + bytes);
    if (!mine) return NULL;
    mine->n = n;
    mine->n_safe = n_safe;
    memcpy(mine->v, v, bytes);
    tt_node *expect = NULL;
    if (atomic_compare_exchange_strong_explicit(cell, &expect, mine, memory_order_acq_rel,
                                                memory_order_acquire)) {
        atomic_fetch_add_explicit(&t->built, 1, memory_order_relaxed);
        atomic_fetch_add_explicit(&t->bytes, sizeof *mine + bytes, memory_order_relaxed);
        return mine;
    }
    free(mine); /* another thread published the same node first */
    return expect;
}

/* Catmull-Rom weights of the 4 nodes about u in [0, 1). */
static void cr_weights(double u, double w[4])
{
    double u2 = u * u, u3 = u2 * u;
    w[0] = 0.5 * (-u + 2.0 * u2 - u3);
    w[1] = 0.5 * (2.0 - 5.0 * u2 + 3.0 * u3);
    w[2] = 0.5 * (u + 4.0 * u2 - 3.0 * u3);
    w[3] = 0.5 * (u3 - u2);
}

/* The last lookup of this thread, in the table of id `id` (0: none yet): the solver asks for
 * the train of one state from the loads, the event function and the classifier in turn. */
static _Thread_local struct {
    unsigned long id;
    double M1, alpha, gamma;
    train_interp ti;
} last = {0, 0.0, 0.0, 0.0, {{NULL}, {0.0}, 0}};

static int lookup(sb_train_table *t, double M1, double alpha, double gamma, train_interp *ti);

int sbi_train_table_lookup(sb_train_table *t, double M1, double alpha, double gamma,
                           train_interp *ti)
{
    if (!t) t = sb_train_table_default();
    if (!t) {
        ti->n_ok = 0; /* out of memory: every shock solved */
        return 0;
    }
    if (t->id == last.id && M1 == last.M1 && alpha == last.alpha && gamma == last.gamma) {
        *ti = last.ti;
        return ti->n_ok;
    }
    int n = lookup(t, M1, alpha, gamma, ti);
    last.id = t->id;
    last.M1 = M1;
    last.alpha = alpha;
    last.gamma = gamma;
    last.ti = *ti;
    return n;
}

static int lookup(sb_train_table *t, double M1, double alpha, double gamma, train_interp *ti)
{
    ti->n_ok = 0;
    if (gamma != TT_GAMMA || !(alpha > 0.0)) return 0;
    double fu = (M1 - TT_M0) / TT_DM, fv = log(alpha / TT_A0) / TT_DLA;
    if (!(fu >= 1.0 && fu < TT_NM - 2 && fv >= 1.0 && fv < TT_NA - 2)) return 0;
    int i = (int)fu, j = (int)fv, n_ok = TT_POINTS;
    double wu[4], wv[4];
    cr_weights(fu - i, wu);
    cr_weights(fv - j, wv);
    for (int a = 0; a < 4; a++)
        for (int b = 0; b < 4; b++) {
            const tt_node *nd = node_at(t, i - 1 + a, j - 1 + b);
            if (!nd) return 0;
            if (nd->n_safe < n_ok) n_ok = nd->n_safe;
            ti->node[4 * a + b] = &nd->v[0][0];
            ti->w[4 * a + b] = wu[a] * wv[b];
        }
    ti->n_ok = n_ok;
    return n_ok;
}
