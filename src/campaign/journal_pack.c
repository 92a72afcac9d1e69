/* journal_pack.c: the packed byte form of journal records, in which MPI ranks exchange them
 * (mpi_campaign.c): a fixed head (task, index, status, flags, the journal line it was read
 * from, array lengths, objective), the
 * arrays (doubles, then reached as int32) and the study and reason bytes, record after
 * record, in native byte order (every rank runs the same build). journal_add packs each new
 * record into the outbox of a collecting journal; sbi_journal_unpack_record reads one back
 * (for sbi_journal_merge, journal.c). A leaf: it calls nothing of journal.c.
 * Depends on campaign_impl.h, journal_rec.h. */
#include "campaign/campaign_impl.h"
#include "campaign/journal_rec.h"

#include <assert.h>
#include <stdlib.h>
#include <string.h>

/* The fixed part of a packed record; x, metrics, margins (doubles), reached (int32), the
 * study and the reason (bytes) follow. */
typedef struct pack_head {
    int32_t task, index, status, has_objective, x_exact, line;
    uint32_t study_len, reason_len;
    uint64_t nx, nm, nrc, ng; /* UINT64_MAX: not an array */
    double objective, time_s;
} pack_head;

static uint64_t to_u64(size_t n)
{
    return n == NOT_ARRAY ? UINT64_MAX : (uint64_t)n;
}

int sbi_journal_pack_record(char **buf, size_t *len, size_t *cap, const jrec *r)
{
    pack_head h;
    memset(&h, 0, sizeof h); /* no uninitialised padding on the wire */
    h.task = r->task;
    h.index = r->index;
    h.status = r->status;
    h.has_objective = r->has_objective;
    h.x_exact = r->x_exact;
    h.line = r->line;
    h.study_len = (uint32_t)strlen(r->study);
    h.reason_len = (uint32_t)strlen(r->reason);
    h.nx = to_u64(r->nx);
    h.nm = to_u64(r->nm);
    h.nrc = to_u64(r->nrc);
    h.ng = to_u64(r->ng);
    h.objective = r->objective;
    h.time_s = r->time_s;
    int st = sbi_journal_append_bytes(buf, len, cap, &h, sizeof h);
    if (!st) st = sbi_journal_append_bytes(buf, len, cap, r->x, jrec_len(r->nx) * sizeof(double));
    if (!st)
        st = sbi_journal_append_bytes(buf, len, cap, r->metrics, jrec_len(r->nm) * sizeof(double));
    if (!st)
        st = sbi_journal_append_bytes(buf, len, cap, r->margins, jrec_len(r->ng) * sizeof(double));
    for (size_t i = 0; i < jrec_len(r->nrc) && !st; i++) {
        int32_t v = r->reached[i];
        st = sbi_journal_append_bytes(buf, len, cap, &v, sizeof v);
    }
    if (!st) st = sbi_journal_append_bytes(buf, len, cap, r->study, h.study_len);
    if (!st) st = sbi_journal_append_bytes(buf, len, cap, r->reason, h.reason_len);
    return st;
}

/* The record at *off of buf (len bytes); NULL for a damaged buffer (*bad) or no memory. */
jrec *sbi_journal_unpack_record(const char *buf, size_t len, size_t *off, int *bad)
{
    pack_head h;
    assert(buf && *off <= len); /* len - *off below must not wrap */
    *bad = 1;
    if (len - *off < sizeof h) return NULL;
    memcpy(&h, buf + *off, sizeof h);
    size_t c[4] = {0, 0, 0, 0}, n[4];
    const uint64_t in[4] = {h.nx, h.nm, h.nrc, h.ng};
    size_t rest = len - *off - sizeof h;
    for (int k = 0; k < 4; k++) {
        n[k] = in[k] == UINT64_MAX ? NOT_ARRAY : (size_t)in[k];
        if (in[k] != UINT64_MAX && in[k] > rest / sizeof(double)) return NULL;
        c[k] = jrec_len(n[k]);
    }
    size_t need = (c[0] + c[1] + c[3]) * sizeof(double) + c[2] * sizeof(int32_t) +
                  (size_t)h.study_len + (size_t)h.reason_len;
    if (need > rest) return NULL;
    const char *p = buf + *off + sizeof h;
    const char *arrays = p, *strings = p + need - h.study_len - h.reason_len;
    *bad = 0;
    jrec *r = sbi_journal_rec_alloc(strings, h.study_len, n[0], n[1], n[2], n[3],
                                    strings + h.study_len, h.reason_len);
    if (!r) return NULL;
    memcpy(r->x, arrays, c[0] * sizeof(double));
    memcpy(r->metrics, arrays + c[0] * sizeof(double), c[1] * sizeof(double));
    memcpy(r->margins, arrays + (c[0] + c[1]) * sizeof(double), c[3] * sizeof(double));
    const char *rp = arrays + (c[0] + c[1] + c[3]) * sizeof(double);
    for (size_t i = 0; i < c[2]; i++) {
        int32_t v;
        memcpy(&v, rp + i * sizeof v, sizeof v);
        r->reached[i] = v;
    }
    r->task = h.task;
    r->index = h.index;
    r->status = h.status;
    r->has_objective = h.has_objective;
    r->x_exact = h.x_exact;
    r->line = h.line;
    r->objective = h.objective;
    r->time_s = h.time_s;
    *off += sizeof h + need;
    return r;
}

void sbi_journal_collect(journal *j)
{
    j->collect = 1;
}

char *sbi_journal_take_outbox(journal *j, size_t *len)
{
    pthread_mutex_lock(&j->mu); /* the evaluations of a round go on adding */
    char *b = j->out ? j->out : calloc(1, 1);
    *len = b ? j->outlen : 0;
    if (b) {
        j->out = NULL;
        j->outlen = j->outcap = 0;
    }
    pthread_mutex_unlock(&j->mu);
    return b;
}

char *sbi_journal_pack_all(const journal *j, size_t *len)
{
    char *buf = NULL;
    size_t cap = 0;
    *len = 0;
    for (size_t i = 0; i < j->n; i++)
        if (sbi_journal_pack_record(&buf, len, &cap, j->order[i]) != SB_OK) {
            free(buf);
            return NULL;
        }
    return buf ? buf : calloc(1, 1);
}
