/* mpi_campaign.c: a campaign over the ranks of an MPI job (`mpirun -n N sabot campaign FILE
 * --out DIR`; sb_mpi_launched and sb_campaign_run_mpi, public: campaign.h, in a library built
 * with MPI). Every rank parses the campaign; the tasks of sb_campaign_run (baselines,
 * optimisation starts, parameter points, Pareto phases) are dealt round-robin by index, and each
 * evaluation runs the kernel once, on one rank. Every rank holds the same in-memory journal
 * (journal.c): rank 0 opens DIR/journal.jsonl as a threaded run does (--resume: reads it) and
 * broadcasts its records. In round k (one per phase of the run, campaign_impl.h: samples and
 * starts, polishes, re-evaluations and bounded Pareto runs, sensitivities) every rank runs the
 * phases before k answered from the journal and the tasks of phase k dealt to it (sbi_camp_run
 * with a task filter and no outputs), on a thread of its own; meanwhile the calling thread sends
 * the records it computed, every 2 ms, as packed bytes (sbi_journal_take_outbox; MPI_Send /
 * MPI_Recv) to rank 0, which writes each one to DIR/journal.jsonl as it arrives (its own too):
 * a kill of any rank loses only the evaluations in progress, and --resume, with or without MPI,
 * continues. After the round rank 0 merges the round's records in rank order and broadcasts
 * the merged bytes, so every rank's journal stays the same. In a last round rank 0 runs the
 * whole campaign answered from DIR's journal, writing the outputs exactly as a threaded run
 * does. A signal (mpirun sends SIGTERM to every rank on Ctrl-C) stops every rank's work as it
 * stops a threaded run's; the rounds end at once, and rank 0 writes what was done. An
 * uncertainty study's tasks (its rows, UQ_CHUNK at a time) are dealt the same way and each row
 * travels as one record (jrow). No file is shared between ranks.
 * Built only when CMake finds MPI (SABOT_HAVE_MPI). Depends on campaign.h, campaign_impl.h
 * (sbi_camp_run, the journal), fsutil.h, status.h, pthreads and MPI. */
#include "sabot/campaign.h"

#include <limits.h>
#include <mpi.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "campaign/campaign_impl.h"
#include "core/fsutil.h"
#include "core/numloc.h"
#include "sabot/status.h"

#define TAG_RECORDS 7
#define TAG_BATCH 8           /* a batch's head: its length, and whether its rank's round is over */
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

/* After a round that failed on some rank (every rank calls it, as agree): the message of the
 * lowest failing rank, "rank K: ...", into err on every rank, so that rank 0 returns it to its
 * caller (the library prints nothing itself). rs: this rank's own status of the round. */
static void share_failure(int rs, int me, char *err, size_t errlen)
{
    int who = rs ? me : INT_MAX, first = who;
    MPI_Allreduce(&who, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    if (first == INT_MAX) return; /* cannot be: the agreed status is some rank's */
    char msg[1024] = "";
    if (me == first) snprintf(msg, sizeof msg, "rank %d: %s", me, errlen ? err : "");
    MPI_Bcast(msg, (int)sizeof msg, MPI_CHAR, first, MPI_COMM_WORLD);
    if (errlen) snprintf(err, errlen, "%s", msg);
}

/* Out of memory while the ranks exchange records: the job cannot go on in step (MPI_Abort
 * ends every rank; it does not return). */
__attribute__((noreturn)) static void abort_job(void)
{
    MPI_Abort(MPI_COMM_WORLD, 1);
    abort();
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
        if (!*buf) abort_job();
        *len = (size_t)n;
    }
    for (size_t off = 0; off < (size_t)n;) {
        int c = chunk_of((size_t)n - off);
        MPI_Bcast(*buf + off, c, MPI_BYTE, 0, MPI_COMM_WORLD);
        off += (size_t)c;
    }
}

/* Broadcasts rank 0's bytes and merges them into j on the other ranks (rank 0 has them). */
static int share(journal *j, char *buf, size_t len, int rank, char *err, size_t errlen)
{
    bcast_bytes(&buf, &len, rank);
    int st = rank != 0 ? sbi_journal_merge(j, buf, len, err, errlen) : SB_OK;
    free(buf);
    return agree(st);
}

/* ---- a round, its records streamed to rank 0 as they finish ---- */

/* Rank 0's side of the records of a round: each rank's packed bytes (rank order: the merge
 * after the round), the ranks that said they are done, and the journal file where every record
 * goes as it arrives (NULL without one) with the first error writing it. */
typedef struct stream {
    int rank, size;
    journal *file;
    char **buf;
    size_t *len, *cap;
    int ndone;
    int st;
    char err[512];
} stream;

/* Appends n bytes to rank r's buffer of the round. */
static void stream_keep_bytes(stream *s, int r, const char *b, size_t n)
{
    if (s->len[r] + n + 1 > s->cap[r]) {
        size_t cap = 2 * (s->len[r] + n + 1);
        char *g = realloc(s->buf[r], cap);
        if (!g) abort_job();
        s->buf[r] = g;
        s->cap[r] = cap;
    }
    memcpy(s->buf[r] + s->len[r], b, n);
    s->len[r] += n;
}

/* Rank r's new records (n bytes) on rank 0: into the journal file at once, and kept for the
 * exchange after the round. */
static void stream_keep(stream *s, int r, const char *b, size_t n)
{
    if (n == 0) return;
    if (s->file && !s->st) s->st = sbi_journal_merge(s->file, b, n, s->err, sizeof s->err);
    stream_keep_bytes(s, r, b, n);
}

/* A rank other than 0: its records (n bytes; last: the round is over on this rank) to rank 0,
 * a head (length, last) and the bytes in chunks. */
static void send_batch(const char *b, size_t n, int last)
{
    unsigned long long head[2] = {n, (unsigned long long)last};
    MPI_Send(head, 2, MPI_UNSIGNED_LONG_LONG, 0, TAG_BATCH, MPI_COMM_WORLD);
    for (size_t off = 0; off < n;) {
        int c = chunk_of(n - off);
        MPI_Send(b + off, c, MPI_BYTE, 0, TAG_RECORDS, MPI_COMM_WORLD);
        off += (size_t)c;
    }
}

/* Rank 0: every batch that has arrived; returns how many. */
static int receive_batches(stream *s)
{
    int got = 0;
    for (;;) {
        int flag = 0;
        MPI_Status ms;
        MPI_Iprobe(MPI_ANY_SOURCE, TAG_BATCH, MPI_COMM_WORLD, &flag, &ms);
        if (!flag) return got;
        int src = ms.MPI_SOURCE;
        unsigned long long head[2];
        MPI_Recv(head, 2, MPI_UNSIGNED_LONG_LONG, src, TAG_BATCH, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE);
        size_t n = (size_t)head[0];
        char *b = malloc(n + 1);
        if (!b) abort_job();
        for (size_t off = 0; off < n;) {
            int c = chunk_of(n - off);
            MPI_Recv(b + off, c, MPI_BYTE, src, TAG_RECORDS, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            off += (size_t)c;
        }
        stream_keep(s, src, b, n);
        free(b);
        if (head[1]) s->ndone++;
        got++;
    }
}

/* One round's work on a thread of its own, so that the calling thread (the one MPI was
 * initialised on) moves the records meanwhile. */
typedef struct round_job {
    sb_campaign *c;
    const sb_campaign_opts *o;
    journal *j;
    deal *dl;
    char *err;
    size_t errlen;
    int status;
    atomic_int done;
} round_job;

/* One round on this rank: the tasks of filter dl, answered from j where it can, new
 * evaluations into j's outbox. A failed study (SB_ERR_SOLVER) or a stop (SB_ERR_INTERRUPTED:
 * a signal; mpirun sends SIGTERM to every rank on Ctrl-C) is not an error here: what was
 * computed is exchanged, and the final round reports it. */
static void *round_main(void *arg)
{
    round_job *rj = arg;
    sb_campaign_opts ro = *rj->o;
    ro.log = NULL;
    camp_hooks h = {.keep = keep_task, .keep_ud = rj->dl, .jr = rj->j, .no_outputs = 1};
    int st = sbi_camp_run(rj->c, "", &ro, &h, rj->err, rj->errlen);
    if (st == SB_ERR_SOLVER || st == SB_ERR_INTERRUPTED) {
        st = SB_OK;
        rj->err[0] = '\0';
    }
    rj->status = st;
    atomic_store(&rj->done, 1);
    return NULL;
}

/* Round dl->round on this rank while its records travel: every IDLE_POLL_NS the new ones go to
 * rank 0 (the others) or into the journal file (rank 0: its own and what has arrived), so a
 * kill of any rank loses only the evaluations in progress. Each rank ends with a last batch;
 * rank 0 returns when its round is over and every rank's last batch is in. Without a thread
 * (threads 0: MPI without MPI_THREAD_FUNNELED) the round runs first and its records follow. */
static int stream_round(sb_campaign *c, const sb_campaign_opts *o, journal *j, deal *dl, stream *s,
                        int threads, char *err, size_t errlen)
{
    round_job rj = {.c = c, .o = o, .j = j, .dl = dl, .err = err, .errlen = errlen};
    atomic_init(&rj.done, 0);
    pthread_t th;
    int running = threads && pthread_create(&th, NULL, round_main, &rj) == 0;
    if (!running) round_main(&rj);
    const struct timespec nap = {0, IDLE_POLL_NS};
    for (;;) {
        int over = atomic_load(&rj.done); /* before the outbox is taken: nothing comes after */
        if (over && running) {
            pthread_join(th, NULL);
            running = 0;
        }
        size_t n = 0;
        char *mine = sbi_journal_take_outbox(j, &n);
        if (!mine) abort_job();
        int got = 0;
        if (s->rank != 0) {
            if (n || over) send_batch(mine, n, over);
        } else {
            stream_keep(s, 0, mine, n);
            got = receive_batches(s);
        }
        free(mine);
        if (over && (s->rank != 0 || s->ndone == s->size - 1)) break;
        if (!got) nanosleep(&nap, NULL);
    }
    return rj.status;
}

/* After a round: rank 0 merges the round's records in rank order (the first answer of a key
 * stands) and sends the merged bytes to every rank, merged there in the same order. */
static int exchange(journal *j, stream *s, char *err, size_t errlen)
{
    size_t alen = 0;
    char *all = NULL;
    int st = SB_OK;
    if (s->rank == 0) {
        for (int r = 0; r < s->size; r++)
            alen += s->len[r];
        all = malloc(alen + 1);
        if (!all) abort_job();
        size_t at = 0;
        for (int r = 0; r < s->size; r++) {
            if (s->len[r]) memcpy(all + at, s->buf[r], s->len[r]);
            at += s->len[r];
            s->len[r] = 0; /* the next round's start */
        }
        s->ndone = 0;
        st = sbi_journal_merge(j, all, alen, err, errlen);
    } else {
        all = calloc(1, 1);
        if (!all) abort_job();
    }
    st = agree(st);
    if (st) {
        free(all);
        return st;
    }
    return share(j, all, alen, s->rank, err, errlen);
}

/* The last round, on rank 0: the whole campaign runs from j (rank 0's journal of DIR, which
 * holds every record, or the in-memory one without a journal) into os, as a threaded run
 * writes it. After a signal to any rank (stopped) it answers from j only: what was done is
 * written, each evaluation the signal cut short ends interrupted, as in a threaded run. */
static int final_round(sb_campaign *c, const char *dir, const sb_campaign_opts *o, journal *j,
                       int stopped, sb_outset *os, char *err, size_t errlen)
{
    sb_campaign_opts fo = *o;
    fo.resume = 1;               /* every evaluation is answered from j */
    if (stopped) fo.stop = NULL; /* the stop flag would skip the answered ones too */
    camp_hooks h = {.jr = j, .os = os, .replay_only = stopped};
    return sbi_camp_run(c, dir, &fo, &h, err, errlen);
}

/* Every rank runs the same campaign (its files' texts: the fingerprint), or none starts: a rank
 * started with other files would evaluate other points and be taken for an edited journal.
 * Before anything is written; the message of the first rank that differs, on every rank. */
static int same_campaign(const sb_campaign *c, int me, char *err, size_t errlen)
{
    unsigned long long fp = sbi_camp_fingerprint(c), fp0 = fp;
    MPI_Bcast(&fp0, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
    int st = fp == fp0 ? SB_OK
                       : sb_fail(err, errlen, SB_ERR_INPUT,
                                 "%s: error: this rank's campaign is not rank 0's (fingerprint "
                                 "%016llx, rank 0's %016llx: a campaign, objective or design "
                                 "file differs) (allowed: every rank started with the same "
                                 "files)",
                                 c->path, fp, fp0);
    int all = agree(st);
    if (all) share_failure(st, me, err, errlen);
    return all;
}

/* Rank 0: the output folder of sb_campaign_run (locked and checked: core/outset.h) and its
 * journal *file, opened as a threaded run opens it (--resume: read; appended to from now on). */
static int start_journal(sb_campaign *c, const char *dir, const sb_campaign_opts *o, journal **file,
                         sb_outset **os, char *err, size_t errlen)
{
    int st = sbi_camp_outset_open(c, dir, o, os, err, errlen);
    if (st || !o->journal) return st;
    st = sbi_journal_open(sb_outset_live(*os), c, sbi_camp_fingerprint(c), o->resume, file, err,
                          errlen);
    if (!st) st = sb_outset_keep(*os, CAMP_JOURNAL_NAME, err, errlen);
    return st;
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

/* Initialises MPI unless the caller has; 1 when the calling thread may make MPI calls while
 * another thread computes (MPI_THREAD_FUNNELED on the main thread, or more). */
static int init_mpi(int *inited)
{
    int provided = MPI_THREAD_SINGLE, is_main = 0;
    MPI_Initialized(inited);
    if (!*inited) {
        prefer_shared_memory();
        MPI_Init_thread(NULL, NULL, MPI_THREAD_FUNNELED, &provided);
    } else {
        MPI_Query_thread(&provided);
    }
    MPI_Is_thread_main(&is_main);
    return provided >= MPI_THREAD_SERIALIZED || (provided == MPI_THREAD_FUNNELED && is_main);
}

/* Rank 0's buffers of a round's records (stream); SB_ERR_NOMEM when out of memory. */
static int stream_init(stream *s, int rank, int size, journal *file)
{
    memset(s, 0, sizeof *s);
    s->rank = rank;
    s->size = size;
    s->file = file;
    if (rank != 0) return SB_OK;
    s->buf = calloc((size_t)size, sizeof *s->buf);
    s->len = calloc((size_t)size, sizeof *s->len);
    s->cap = calloc((size_t)size, sizeof *s->cap);
    return s->buf && s->len && s->cap ? SB_OK : SB_ERR_NOMEM;
}

static void stream_clear(stream *s)
{
    for (int r = 0; s->buf && r < s->size; r++)
        free(s->buf[r]);
    free(s->buf);
    free(s->len);
    free(s->cap);
}

static int campaign_run_mpi_in_c(sb_campaign *c, const char *dir, const sb_campaign_opts *o,
                                 int *rank, char *err, size_t errlen)
{
    int inited = 0, size = 1, me = 0;
    int threads = init_mpi(&inited);
    MPI_Comm_rank(MPI_COMM_WORLD, &me);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    *rank = me;
    if (errlen) err[0] = '\0';
    journal *j = sbi_journal_new(), *file = NULL; /* file: rank 0's journal of DIR */
    int st = j ? SB_OK : sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    st = agree(st);
    if (!st) st = same_campaign(c, me, err, errlen);
    sb_outset *os = NULL; /* rank 0's */
    if (!st && me == 0) st = start_journal(c, dir, o, &file, &os, err, errlen);
    stream s;
    if (stream_init(&s, me, size, file) && !st)
        st = sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    st = agree(st);
    if (!st) { /* what DIR's journal holds (--resume), on every rank */
        size_t len = 0;
        char *loaded = file ? sbi_journal_pack_all(file, &len) : calloc(1, 1);
        if (!loaded) abort_job();
        if (me == 0) st = sbi_journal_merge(j, loaded, len, err, errlen);
        st = agree(st);
        if (!st)
            st = share(j, loaded, len, me, err, errlen);
        else
            free(loaded);
    }
    if (!st && o->log && me == 0)
        fprintf(o->log, "sabot: %s: %d MPI ranks, %d thread%s each\n", sb_campaign_name(c), size,
                o->jobs, o->jobs == 1 ? "" : "s");
    if (!st) sbi_journal_collect(j);
    deal dl = {.rank = me, .size = size, .round = 0};
    for (int round = 1; round <= CAMP_NPHASES && !st; round++) {
        dl.round = round;
        int rs = stream_round(c, o, j, &dl, &s, threads, err, errlen);
        if (!rs && s.st) rs = sb_fail(err, errlen, s.st, "%s", s.err); /* rank 0's file */
        st = agree(rs);
        if (!st)
            st = exchange(j, &s, err, errlen);
        else
            share_failure(rs, me, err, errlen);
    }
    if (st) { /* agreed: a rank whose copy of the journal did not match the run refuses it */
        int bad = sbi_journal_mismatched(j), any = bad;
        MPI_Allreduce(&bad, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
        /* rank 0's file as the load found it (what the rounds streamed cut, a torn last line
         * restored), as a threaded run's refusal leaves it (sbi_journal_verdict) */
        if (any && file) st = sbi_journal_put_back(file, err, errlen) ? SB_ERR_IO : st;
    }
    if (!st) { /* every rank is here (st was agreed): rank 0's result for all */
        int stopped = o->stop && atomic_load(o->stop), any = stopped;
        MPI_Allreduce(&stopped, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
        if (me == 0) st = final_round(c, dir, o, file ? file : j, any, os, err, errlen);
        idle_barrier(); /* the others sleep while rank 0 writes the outputs */
        MPI_Bcast(&st, 1, MPI_INT, 0, MPI_COMM_WORLD);
    }
    stream_clear(&s);
    sbi_journal_close(file);
    sbi_journal_close(j);
    sb_outset_close(os);
    if (!inited) MPI_Finalize();
    return st;
}

int sb_campaign_run_mpi(sb_campaign *c, const char *dir, const sb_campaign_opts *o, int *rank,
                        char *err, size_t errlen)
{
    SBI_IN_C_NUMBERS(int, campaign_run_mpi_in_c(c, dir, o, rank, err, errlen));
}
