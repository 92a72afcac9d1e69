/* mpi_campaign.c: a campaign over the ranks of an MPI job (see mpi_campaign.h). The kernel
 * runs only inside sb_campaign_run, on tasks the filter deals to this rank; results move as
 * journal lines (rank-private journals in a temporary folder), so rank 0's last round is an
 * ordinary `--resume` of the whole campaign, answered entirely from the merged journal.
 * Depends on campaign.h, fsutil.h, sb_status.h and MPI. */
#define _GNU_SOURCE /* mkdtemp, nftw */
#include "campaign/mpi_campaign.h"

#include <ftw.h>
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "core/fsutil.h"
#include "sabot/status.h"

#define JOURNAL_NAME "journal.jsonl"
#define MPI_ERR_MAX 1024

typedef struct deal {
    int rank, size;
    int all_phase1; /* round 2: every phase-1 task (answered from the journal) */
    int phase2;     /* 0: no phase-2 task; 1: dealt */
} deal;

static int keep_task(int phase, size_t index, void *ud)
{
    const deal *d = ud;
    int mine = (int)(index % (size_t)d->size) == d->rank;
    if (phase == 1) return d->all_phase1 || mine;
    return d->phase2 && mine;
}

int sb_mpi_launched(void)
{
    static const char *const vars[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK",
                                       "MPI_LOCALNRANKS", NULL};
    for (int i = 0; vars[i]; i++)
        if (getenv(vars[i])) return 1;
    return 0;
}

static int rm_entry(const char *p, const struct stat *sb, int flag, struct FTW *ftw)
{
    (void)sb;
    (void)flag;
    (void)ftw;
    return remove(p);
}

/* The whole file as a string (*len bytes); "" when it does not exist. NULL: out of memory. */
static char *slurp(const char *path, size_t *len)
{
    *len = 0;
    FILE *f = fopen(path, "rb");
    if (!f) return calloc(1, 1);
    size_t cap = 1 << 16;
    char *b = malloc(cap);
    size_t n;
    while (b && (n = fread(b + *len, 1, cap - *len - 1, f)) > 0) {
        *len += n;
        if (cap - *len - 1 == 0) {
            char *nb = realloc(b, cap * 2);
            if (!nb) {
                free(b);
                b = NULL;
                break;
            }
            b = nb;
            cap *= 2;
        }
    }
    fclose(f);
    if (b) b[*len] = '\0';
    return b;
}

static int write_text(const char *path, const char *text, size_t len, char *err, size_t errlen)
{
    FILE *f = fopen(path, "wb");
    if (!f) return sb_fail(err, errlen, SB_ERR_IO, "%s: cannot write", path);
    size_t w = fwrite(text, 1, len, f);
    if (fclose(f) != 0 || w != len)
        return sb_fail(err, errlen, SB_ERR_IO, "%s: write failed", path);
    return SB_OK;
}

/* The same status on every rank: the lowest (errors are negative). */
static int agree(int st)
{
    int all = st;
    MPI_Allreduce(&st, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    return all;
}

/* Broadcasts rank 0's buffer (*buf, *len) to every rank (others' *buf is replaced). */
static int bcast_text(char **buf, size_t *len, int rank)
{
    unsigned long long n = *len;
    MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
    if (rank != 0) {
        free(*buf);
        *buf = malloc((size_t)n + 1);
        if (!*buf) MPI_Abort(MPI_COMM_WORLD, 1);
        (*buf)[n] = '\0';
        *len = (size_t)n;
    }
    /* in chunks below INT_MAX */
    for (size_t off = 0; off < (size_t)n;) {
        int chunk = (size_t)n - off > (1u << 30) ? (1 << 30) : (int)((size_t)n - off);
        MPI_Bcast(*buf + off, chunk, MPI_CHAR, 0, MPI_COMM_WORLD);
        off += (size_t)chunk;
    }
    return SB_OK;
}

/* Gathers every rank's new journal lines (mine, len bytes) to rank 0 and appends them, in
 * rank order, to *journal there (header first when it is empty). */
static int gather_lines(const char *mine, size_t len, const char *header, size_t hlen,
                        char **journal, size_t *jlen, int rank, int size)
{
    unsigned long long n = len;
    unsigned long long *lens = rank == 0 ? calloc((size_t)size, sizeof *lens) : NULL;
    if (rank == 0 && !lens) MPI_Abort(MPI_COMM_WORLD, 1);
    MPI_Gather(&n, 1, MPI_UNSIGNED_LONG_LONG, lens, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
    if (rank != 0) {
        for (size_t off = 0; off < len;) {
            int chunk = len - off > (1u << 30) ? (1 << 30) : (int)(len - off);
            MPI_Send(mine + off, chunk, MPI_CHAR, 0, 7, MPI_COMM_WORLD);
            off += (size_t)chunk;
        }
        return SB_OK;
    }
    size_t total = *jlen + (*jlen ? 0 : hlen);
    for (int r = 0; r < size; r++)
        total += (size_t)lens[r];
    char *nj = realloc(*journal, total + 1);
    if (!nj) MPI_Abort(MPI_COMM_WORLD, 1);
    size_t at = *jlen;
    if (at == 0) {
        memcpy(nj, header, hlen);
        at = hlen;
    }
    memcpy(nj + at, mine, len);
    at += len;
    for (int r = 1; r < size; r++) {
        for (size_t off = 0; off < (size_t)lens[r];) {
            int chunk =
                (size_t)lens[r] - off > (1u << 30) ? (1 << 30) : (int)((size_t)lens[r] - off);
            MPI_Recv(nj + at + off, chunk, MPI_CHAR, r, 7, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            off += (size_t)chunk;
        }
        at += (size_t)lens[r];
    }
    nj[at] = '\0';
    *journal = nj;
    *jlen = at;
    free(lens);
    return SB_OK;
}

/* One round on this rank: the campaign with filter dl, in the private folder, resumed from
 * journal (when not empty). *fresh / *flen: the journal lines this round added; *header the
 * journal's first line. A failed study (SB_ERR_SOLVER) or a stop (SB_ERR_INTERRUPTED: Ctrl-C,
 * which mpirun forwards to every rank) is not an error here: what was computed is in the
 * journal, and the final round reports it (an interrupted run leaves DIR/journal.jsonl with
 * every finished evaluation, for --resume). */
static int round_run(sb_campaign *c, const char *pdir, const sb_campaign_opts *o, deal *dl,
                     const char *journal, size_t jlen, char **fresh, size_t *flen, char **header,
                     size_t *hlen, char *err, size_t errlen)
{
    char jpath[SB_PATH_MAX + 32];
    nftw(pdir, rm_entry, 16, FTW_DEPTH | FTW_PHYS);
    int st = sb_mkdir_p(pdir, err, errlen);
    sb_path_join(jpath, sizeof jpath, pdir, JOURNAL_NAME);
    if (!st && jlen) st = write_text(jpath, journal, jlen, err, errlen);
    if (st) return st;
    sb_campaign_opts ro = *o;
    ro.resume = jlen > 0;
    ro.force = 1;
    ro.journal = 1;
    ro.flat = o->flat;
    ro.log = NULL;
    sb_campaign_set_task_filter(c, keep_task, dl);
    st = sb_campaign_run(c, pdir, &ro, err, errlen);
    sb_campaign_set_task_filter(c, NULL, NULL);
    if (st == SB_ERR_SOLVER || st == SB_ERR_INTERRUPTED) {
        st = SB_OK;
        err[0] = '\0';
    }
    if (st) return st;
    size_t n;
    char *all = slurp(jpath, &n);
    if (!all) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    size_t skip = jlen;
    const char *nl = strchr(all, '\n');
    size_t h = nl ? (size_t)(nl - all) + 1 : n;
    if (skip == 0) skip = h; /* a fresh journal: its header line */
    if (skip > n) skip = n;
    *header = malloc(h + 1);
    *fresh = malloc(n - skip + 1);
    if (!*header || !*fresh) {
        free(all);
        return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    }
    memcpy(*header, all, h);
    (*header)[h] = '\0';
    *hlen = h;
    memcpy(*fresh, all + skip, n - skip);
    (*fresh)[n - skip] = '\0';
    *flen = n - skip;
    free(all);
    return SB_OK;
}

int sb_mpi_campaign_run(sb_campaign *c, const char *dir, const sb_campaign_opts *o, int *rank,
                        char *err, size_t errlen)
{
    int inited = 0, size = 1, me = 0;
    MPI_Initialized(&inited);
    if (!inited) MPI_Init(NULL, NULL);
    MPI_Comm_rank(MPI_COMM_WORLD, &me);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    *rank = me;
    err[0] = '\0';
    int st = SB_OK;
    char *journal = NULL;
    size_t jlen = 0;
    /* rank 0: the folder check of sb_campaign_run, and the journal to resume from */
    if (me == 0) {
        if (sb_dir_has_results(dir) && !o->force && !o->resume)
            st = sb_fail(err, errlen, SB_ERR_INPUT,
                         "%s holds results of an earlier run (allowed: --force to overwrite "
                         "them%s, or another --out)",
                         dir, o->journal ? ", --resume to continue it" : "");
        char jpath[SB_PATH_MAX + 32];
        sb_path_join(jpath, sizeof jpath, dir, JOURNAL_NAME);
        journal = o->resume ? slurp(jpath, &jlen) : calloc(1, 1);
        if (!journal) st = sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    } else {
        journal = calloc(1, 1);
    }
    st = agree(st);
    if (st) goto done;
    bcast_text(&journal, &jlen, me);
    if (o->log && me == 0)
        fprintf(o->log, "sabot: %s: %d MPI ranks, %d thread%s each\n", sb_campaign_name(c), size,
                o->jobs, o->jobs == 1 ? "" : "s");

    const char *tmp = getenv("TMPDIR");
    char pdir[SB_PATH_MAX];
    snprintf(pdir, sizeof pdir, "%s/sabot-mpi-XXXXXX", tmp && *tmp ? tmp : "/tmp");
    int have_tmp = mkdtemp(pdir) != NULL;
    st = agree(have_tmp ? SB_OK : sb_fail(err, errlen, SB_ERR_IO, "%s: cannot create", pdir));
    if (st) goto done;
    char rdir[SB_PATH_MAX + 16];
    snprintf(rdir, sizeof rdir, "%s/run", pdir);
    deal dl = {.rank = me, .size = size, .all_phase1 = 0, .phase2 = 0};
    for (int round = 1; round <= 2 && !st; round++) {
        dl.all_phase1 = round == 2;
        dl.phase2 = round == 2;
        char *fresh = NULL, *header = NULL;
        size_t flen = 0, hlen = 0;
        int rs =
            round_run(c, rdir, o, &dl, journal, jlen, &fresh, &flen, &header, &hlen, err, errlen);
        if (rs) fprintf(stderr, "sabot: rank %d: %s\n", me, err);
        st = agree(rs);
        if (!st) {
            gather_lines(fresh, flen, header, hlen, &journal, &jlen, me, size);
            bcast_text(&journal, &jlen, me);
        } else if (!rs) {
            snprintf(err, errlen, "another MPI rank failed (its message is on stderr)");
        }
        free(fresh);
        free(header);
    }
    nftw(pdir, rm_entry, 16, FTW_DEPTH | FTW_PHYS);
    if (st) goto done;
    /* round 3: rank 0 replays everything into dir, as a threaded run writes it */
    if (me == 0) {
        char jpath[SB_PATH_MAX + 32];
        st = sb_mkdir_p(dir, err, errlen);
        sb_path_join(jpath, sizeof jpath, dir, JOURNAL_NAME);
        if (!st) st = write_text(jpath, journal, jlen, err, errlen);
        if (!st) {
            sb_campaign_opts fo = *o;
            fo.resume = 1;
            fo.journal = 1;
            st = sb_campaign_run(c, dir, &fo, err, errlen);
            if (!o->journal) remove(jpath);
        }
    }
    MPI_Bcast(&st, 1, MPI_INT, 0, MPI_COMM_WORLD);
done:
    free(journal);
    if (!inited) MPI_Finalize();
    return st;
}
