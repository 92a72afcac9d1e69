/* mpi_campaign.c: a campaign over the ranks of an MPI job (`mpirun -n N sabot campaign FILE
 * --out DIR`; sb_mpi_launched and sb_campaign_run_mpi, public: campaign.h, in a library built
 * with MPI). Every rank parses the campaign; the tasks of sb_campaign_run (baselines,
 * optimisation starts, parameter points, Pareto phases) are dealt round-robin by index, and each
 * evaluation runs the kernel once, on one rank. Every rank holds the same in-memory journal
 * (journal.c): rank 0 reads DIR/journal.jsonl (--resume) and broadcasts its records. In round k
 * (one per phase of the run, campaign_impl.h: samples and starts, polishes, re-evaluations and
 * bounded Pareto runs, sensitivities) every rank runs the phases before k answered from the
 * journal and the tasks of phase k dealt to it (sbi_camp_run with a task filter and no
 * outputs); the records it computed travel as packed bytes (sbi_journal_take_outbox; MPI_Send /
 * MPI_Recv) to rank 0, which merges them in rank order and broadcasts the merged bytes, so every
 * rank's journal stays the same. In a last round rank 0 appends the new records to
 * DIR/journal.jsonl and runs the whole campaign answered from it, writing the outputs exactly as
 * a threaded run does. An uncertainty study's tasks (its rows, UQ_CHUNK at a time) are dealt the
 * same way and each row travels as one record (jrow). No file is shared between ranks.
 * Built only when CMake finds MPI (SABOT_HAVE_MPI). Depends on campaign.h, campaign_impl.h
 * (sbi_camp_run, the journal), fsutil.h, status.h and MPI. */
#include "sabot/campaign.h"

#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "campaign/campaign_impl.h"
#include "core/fsutil.h"
#include "sabot/status.h"

#define TAG_RECORDS 7
#define CHUNK (1 << 30)       /* MPI counts are ints: bytes move in chunks below INT_MAX */
#define IDLE_POLL_NS 2000000L /* a waiting rank looks every 2 ms whether the others are there */

typedef struct deal {
    int rank, size;
    int round; /* the phases before it: every task (answered from the journal); its own: dealt;
                  the later ones: none */
} deal;

static int keep_task(int phase, size_t index, void *ud)
{
    const deal *d = ud;
    int mine = (int)(index % (size_t)d->size) == d->rank;
    if (phase < d->round) return 1;
    return phase == d->round && mine;
}

int sb_mpi_launched(void)
{
    static const char *const vars[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK",
                                       "MPI_LOCALNRANKS", NULL};
    for (int i = 0; vars[i]; i++)
        if (getenv(vars[i])) return 1;
    return 0;
}

/* Waits until every rank is here, asleep: a blocking collective polls (Open MPI spins a core
 * at 100 % while it waits), which on a machine with as many ranks as cores takes the core
 * from the ranks still computing. A non-blocking barrier tested every 2 ms costs nothing. */
static void idle_barrier(void)
{
    MPI_Request req;
    MPI_Ibarrier(MPI_COMM_WORLD, &req);
    const struct timespec nap = {0, IDLE_POLL_NS};
    for (;;) {
        int done = 0;
        MPI_Test(&req, &done, MPI_STATUS_IGNORE);
        if (done) return;
        nanosleep(&nap, NULL);
    }
}

/* The same status on every rank: the lowest (errors are negative). The ranks first meet at
 * an idle barrier, so the early ones sleep instead of spinning in the reduction. */
static int agree(int st)
{
    idle_barrier();
    int all = st;
    MPI_Allreduce(&st, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    return all;
}

static int chunk_of(size_t rest)
{
    return rest > (size_t)CHUNK ? CHUNK : (int)rest;
}

/* Broadcasts rank 0's bytes (*buf, *len) to every rank (the others' *buf is replaced). */
static void bcast_bytes(char **buf, size_t *len, int rank)
{
    unsigned long long n = *len;
    MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
    if (rank != 0) {
        free(*buf);
        *buf = malloc((size_t)n + 1);
        if (!*buf) MPI_Abort(MPI_COMM_WORLD, 1);
        *len = (size_t)n;
    }
    for (size_t off = 0; off < (size_t)n;) {
        int c = chunk_of((size_t)n - off);
        MPI_Bcast(*buf + off, c, MPI_BYTE, 0, MPI_COMM_WORLD);
        off += (size_t)c;
    }
}

/* Rank 0 gathers every rank's packed records (mine, len bytes), in rank order, into *all. */
static void gather_bytes(const char *mine, size_t len, char **all, size_t *alen, int rank, int size)
{
    unsigned long long n = len;
    unsigned long long *lens = rank == 0 ? calloc((size_t)size, sizeof *lens) : NULL;
    if (rank == 0 && !lens) {
        MPI_Abort(MPI_COMM_WORLD, 1);
        return; /* MPI_Abort does not return */
    }
    MPI_Gather(&n, 1, MPI_UNSIGNED_LONG_LONG, lens, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
    *all = NULL;
    *alen = 0;
    if (rank != 0) {
        for (size_t off = 0; off < len;) {
            int c = chunk_of(len - off);
            MPI_Send(mine + off, c, MPI_BYTE, 0, TAG_RECORDS, MPI_COMM_WORLD);
            off += (size_t)c;
        }
        return;
    }
    size_t total = 0;
    for (int r = 0; r < size; r++)
        total += (size_t)lens[r];
    char *b = malloc(total + 1);
    if (!b) {
        free(lens);
        MPI_Abort(MPI_COMM_WORLD, 1);
        return; /* MPI_Abort does not return */
    }
    memcpy(b, mine, len);
    size_t at = len;
    for (int r = 1; r < size; r++) {
        for (size_t off = 0; off < (size_t)lens[r];) {
            int c = chunk_of((size_t)lens[r] - off);
            MPI_Recv(b + at + off, c, MPI_BYTE, r, TAG_RECORDS, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            off += (size_t)c;
        }
        at += (size_t)lens[r];
    }
    free(lens);
    *all = b;
    *alen = at;
}

/* Broadcasts rank 0's bytes and merges them into j on the other ranks (rank 0 has them). */
static int share(journal *j, char *buf, size_t len, int rank, char *err, size_t errlen)
{
    bcast_bytes(&buf, &len, rank);
    int st = rank != 0 ? sbi_journal_merge(j, buf, len, err, errlen) : SB_OK;
    free(buf);
    return agree(st);
}

/* After a round: every rank's new records to rank 0, merged there in rank order (the first
 * answer of a key stands), then the merged bytes to every rank, merged in the same order. */
static int exchange(journal *j, int rank, int size, char *err, size_t errlen)
{
    size_t len = 0, alen = 0;
    char *mine = sbi_journal_take_outbox(j, &len), *all = NULL;
    if (!mine) MPI_Abort(MPI_COMM_WORLD, 1);
    gather_bytes(mine, len, &all, &alen, rank, size);
    free(mine);
    int st = rank == 0 ? sbi_journal_merge(j, all, alen, err, errlen) : SB_OK;
    st = agree(st);
    if (st) {
        free(all);
        return st;
    }
    return share(j, all, alen, rank, err, errlen);
}

/* One round on this rank: the tasks of filter dl, answered from j where it can, new
 * evaluations into j's outbox. A failed study (SB_ERR_SOLVER) or a stop (SB_ERR_INTERRUPTED:
 * Ctrl-C, which mpirun forwards to every rank) is not an error here: what was computed is
 * exchanged, and the final round reports it. */
static int round_run(sb_campaign *c, const sb_campaign_opts *o, journal *j, deal *dl, char *err,
                     size_t errlen)
{
    sb_campaign_opts ro = *o;
    ro.log = NULL;
    camp_hooks h = {.keep = keep_task, .keep_ud = dl, .jr = j, .no_outputs = 1};
    int st = sbi_camp_run(c, "", &ro, &h, err, errlen);
    if (st == SB_ERR_SOLVER || st == SB_ERR_INTERRUPTED) {
        st = SB_OK;
        err[0] = '\0';
    }
    return st;
}

/* The last round, on rank 0: the journal in os's live folder gets the new records (fresh: it
 * is started anew), then the whole campaign runs from j into os, as a threaded run writes it. */
static int final_round(sb_campaign *c, const char *dir, const sb_campaign_opts *o, journal *j,
                       int fresh, sb_outset *os, char *err, size_t errlen)
{
    char jpath[SB_PATH_MAX];
    int st = sb_path_join(jpath, sizeof jpath, sb_outset_live(os), CAMP_JOURNAL_NAME)
                 ? sb_path_too_long(err, errlen, dir, SB_PATH_MAX - 16)
                 : SB_OK;
    if (!st && o->journal) {
        st = sbi_journal_attach(j, jpath, sb_campaign_name(c), sbi_camp_fingerprint(c), fresh, err,
                                errlen);
        if (!st) st = sb_outset_keep(os, CAMP_JOURNAL_NAME, err, errlen);
    }
    if (st) return st;
    sb_campaign_opts fo = *o;
    fo.resume = 1; /* every evaluation is answered from j */
    fo.journal = 1;
    camp_hooks h = {.jr = j, .os = os};
    return sbi_camp_run(c, dir, &fo, &h, err, errlen);
}

/* Rank 0: the output folder of sb_campaign_run (locked and checked: core/outset.h) and, for
 * --resume, its journal into j (*fresh = 0 when it holds lines). */
static int start_journal(sb_campaign *c, const char *dir, const sb_campaign_opts *o, journal *j,
                         int *fresh, sb_outset **os, char *err, size_t errlen)
{
    *fresh = 1;
    int st = sbi_camp_outset_open(c, dir, o, os, err, errlen);
    if (st) return st;
    char jpath[SB_PATH_MAX];
    if (sb_path_join(jpath, sizeof jpath, sb_outset_live(*os), CAMP_JOURNAL_NAME))
        return sb_path_too_long(err, errlen, dir, SB_PATH_MAX - 16);
    if (!o->resume || !sb_path_exists(jpath)) return SB_OK;
    return sbi_journal_load(j, jpath, c, sbi_camp_fingerprint(c), fresh, err, errlen);
}

/* Open MPI with every rank on one node: its ob1 transport (shared memory between the ranks)
 * unless the user chose one (OMPI_MCA_pml). Its default, UCX, spends 0.2 s of every start
 * probing for networks that one node does not use (docs/performance.md). Open MPI sets the
 * sizes in the environment before it starts a rank. */
static void prefer_shared_memory(void)
{
    const char *local = getenv("OMPI_COMM_WORLD_LOCAL_SIZE"), *all = getenv("OMPI_COMM_WORLD_SIZE");
    if (local && all && !strcmp(local, all) && !getenv("OMPI_MCA_pml"))
        setenv("OMPI_MCA_pml", "ob1", 0);
}

int sb_campaign_run_mpi(sb_campaign *c, const char *dir, const sb_campaign_opts *o, int *rank,
                        char *err, size_t errlen)
{
    int inited = 0, size = 1, me = 0;
    MPI_Initialized(&inited);
    if (!inited) {
        prefer_shared_memory();
        MPI_Init(NULL, NULL);
    }
    MPI_Comm_rank(MPI_COMM_WORLD, &me);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    *rank = me;
    err[0] = '\0';
    int fresh = 1;
    journal *j = sbi_journal_new();
    int st = j ? SB_OK : sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    sb_outset *os = NULL; /* rank 0's */
    if (!st && me == 0) st = start_journal(c, dir, o, j, &fresh, &os, err, errlen);
    st = agree(st);
    if (!st) {
        size_t len = 0;
        char *loaded = me == 0 ? sbi_journal_pack_all(j, &len) : calloc(1, 1);
        if (!loaded) MPI_Abort(MPI_COMM_WORLD, 1);
        st = share(j, loaded, len, me, err, errlen);
    }
    if (!st && o->log && me == 0)
        fprintf(o->log, "sabot: %s: %d MPI ranks, %d thread%s each\n", sb_campaign_name(c), size,
                o->jobs, o->jobs == 1 ? "" : "s");
    if (!st) sbi_journal_collect(j);
    deal dl = {.rank = me, .size = size, .round = 0};
    for (int round = 1; round <= CAMP_NPHASES && !st; round++) {
        dl.round = round;
        int rs = round_run(c, o, j, &dl, err, errlen);
        if (rs) fprintf(stderr, "sabot: rank %d: %s\n", me, err);
        st = agree(rs);
        if (!st)
            st = exchange(j, me, size, err, errlen);
        else if (!rs)
            snprintf(err, errlen, "another MPI rank failed (its message is on stderr)");
    }
    if (!st) { /* every rank is here (st was agreed): rank 0's result for all */
        if (me == 0) st = final_round(c, dir, o, j, fresh, os, err, errlen);
        idle_barrier(); /* the others sleep while rank 0 writes the outputs */
        MPI_Bcast(&st, 1, MPI_INT, 0, MPI_COMM_WORLD);
    }
    sbi_journal_close(j);
    sb_outset_close(os);
    if (!inited) MPI_Finalize();
    return st;
}
