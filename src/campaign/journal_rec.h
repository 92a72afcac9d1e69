/* journal_rec.h: the journal's record (one finished evaluation, as a journal line holds it)
 * and table, shared by journal_table.c (the records and their hash table), journal.c (the
 * file), journal_read.c (the file's lines read back and checked) and journal_pack.c (the byte
 * form of records that MPI ranks exchange). Private to src/campaign/.
 * Depends on campaign_impl.h and pthreads. */
#ifndef SB_JOURNAL_REC_H
#define SB_JOURNAL_REC_H

#include "campaign/campaign_impl.h"

struct json_t; /* jansson's (journal_read.c) */

#define JOURNAL_FORMAT "sabot-campaign-journal" /* the header line's "journal" */
#define JOURNAL_VERSION 1
/* the end of every refusal of a journal: how to go on */
#define JOURNAL_REFUSED "(allowed: rerun without --resume, with --force)"
#define JOURNAL_DAMAGED "the journal is damaged " JOURNAL_REFUSED
#define JOURNAL_MISMATCH "the journal does not match this campaign " JOURNAL_REFUSED

#define NOT_ARRAY SIZE_MAX    /* a line whose field is not an array: it never matches */
#define JOURNAL_NBUCKETS 4096 /* of the hash table */

/* One finished evaluation, as a journal line holds it. */
typedef struct jrec {
    struct jrec *next; /* hash chain */
    const char *study;
    int task, index;
    int status; /* sb_eval_status */
    int has_objective;
    double objective;
    double time_s; /* the evaluation's wall-clock time (0 in journals written before it) */
    int x_exact;   /* every x was %.17g text that reads back to itself */
    size_t nx, nm, nrc, ng;
    double *x, *metrics, *margins;
    int *reached;
    const char *reason;
    int line;        /* its line in the journal file (0: not read from it) */
    atomic_int used; /* a replay of this run was answered from it */
} jrec;

struct journal {
    int fd;             /* -1: not attached to a file */
    pthread_mutex_t mu; /* the file, the outbox and the sync clock */
    double last_sync;   /* sb_clock_now() of the last fsync claimed (JOURNAL_SYNC_S) */
    int unsynced;       /* lines written since that fsync was claimed */
    jrec **tab;
    jrec **order; /* every record, in insertion order */
    size_t n, cap;
    size_t nloaded; /* records already in the file */
    atomic_size_t replayed;
    /* the file as sbi_journal_load found it: its path, the bytes of its whole lines and the
     * torn last line after them (cut when attaching, put back by a refusal) */
    char path[SB_PATH_MAX];
    int from_file;
    size_t whole;
    char *torn_text;
    size_t torn;
    int torn_line;
    /* set by the first replay that finds the journal does not match the run (bad_msg says
     * where and how): from then on nothing is replayed or written */
    atomic_int bad;
    char bad_msg[SB_PATH_MAX + 1024];
    int collect;
    char *out;
    size_t outlen, outcap;
};

static inline size_t jrec_len(size_t n)
{
    return n == NOT_ARRAY ? 0 : n;
}

/* journal_table.c: a record in one block (arrays and strings after the struct); NULL when out
 * of memory. */
jrec *sbi_journal_rec_alloc(const char *study, size_t slen, size_t nx, size_t nm, size_t nrc,
                            size_t ng, const char *reason, size_t rlen);
/* Takes r; the first answer of a key stands (a later one is dropped). */
int sbi_journal_insert(journal *j, jrec *r);
/* journal.c: takes r, a record computed elsewhere (another MPI rank): dropped when its key is
 * known (the first answer stands), else its line written to j's file (when attached) and r
 * inserted. */
int sbi_journal_put(journal *j, jrec *r, char *err, size_t errlen);
/* The record of a key (NULL: none). */
jrec *sbi_journal_find(const journal *j, const char *study, int task, int index);
/* Appends n bytes of data to the growing buffer *buf (*len bytes, *cap allocated, kept
 * NUL-terminated). */
int sbi_journal_append_bytes(char **buf, size_t *len, size_t *cap, const void *data, size_t n);
/* Appends the packed form of r to the buffer (journal_pack.c). */
int sbi_journal_pack_record(char **buf, size_t *len, size_t *cap, const jrec *r);
/* The packed record at *off of buf (len bytes), *off moved past it (journal_pack.c); NULL for a
 * damaged buffer (*bad set) or when out of memory. */
jrec *sbi_journal_unpack_record(const char *buf, size_t len, size_t *off, int *bad);
/* journal_read.c: the record of the journal line o (line lineno of path), every field checked
 * against what the writer writes and the campaign c (its studies): NULL with the line's
 * located error in err (SB_ERR_INPUT in *st; SB_ERR_NOMEM when out of memory). */
jrec *sbi_journal_read_record(const struct json_t *o, const sb_campaign *c, const char *path,
                              int lineno, int *st, char *err, size_t errlen);
/* line 1 of path: the header of the campaign with fingerprint fp (SB_OK) or the error. */
int sbi_journal_read_header(const struct json_t *o, const char *path, uint64_t fp, char *err,
                            size_t errlen);

#endif
