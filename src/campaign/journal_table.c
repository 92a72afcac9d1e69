/* journal_table.c: the records of a journal and their hash table, keyed by (study, task,
 * evaluation index), where the first answer of a key stands; and the growing byte buffer the
 * journal's lines and packed records are assembled in. journal.c (the file) and
 * journal_pack.c (the byte form MPI ranks exchange) build on it; it calls neither.
 * Depends on campaign_impl.h (the hash of core/util.h), journal_rec.h. */
#include "campaign/campaign_impl.h"

#include <stdlib.h>
#include <string.h>

#include "campaign/journal_rec.h"

jrec *sbi_journal_rec_alloc(const char *study, size_t slen, size_t nx, size_t nm, size_t nrc,
                            size_t ng, const char *reason, size_t rlen)
{
    size_t nd = jrec_len(nx) + jrec_len(nm) + jrec_len(ng);
    size_t size =
        sizeof(jrec) + nd * sizeof(double) + jrec_len(nrc) * sizeof(int) + slen + rlen + 2;
    jrec *r = calloc(1, size);
    if (!r) return NULL;
    double *d = (double *)(r + 1);
    r->x = d;
    r->metrics = d + jrec_len(nx);
    r->margins = r->metrics + jrec_len(nm);
    r->reached = (int *)(r->margins + jrec_len(ng));
    char *s = (char *)(r->reached + jrec_len(nrc));
    memcpy(s, study, slen);
    s[slen] = '\0';
    memcpy(s + slen + 1, reason, rlen);
    s[slen + 1 + rlen] = '\0';
    r->study = s;
    r->reason = s + slen + 1;
    r->nx = nx;
    r->nm = nm;
    r->nrc = nrc;
    r->ng = ng;
    return r;
}

static size_t bucket(const char *study, int task, int index)
{
    char key[SB_NAME_MAX + 48];
    snprintf(key, sizeof key, "%s\x1f%d\x1f%d", study, task, index);
    return (size_t)(sb_hash(CAMP_HASH_INIT, key) % JOURNAL_NBUCKETS);
}

jrec *sbi_journal_find(const journal *j, const char *study, int task, int index)
{
    for (jrec *e = j->tab[bucket(study, task, index)]; e; e = e->next)
        if (e->task == task && e->index == index && !strcmp(e->study, study)) return e;
    return NULL;
}

int sbi_journal_insert(journal *j, jrec *r)
{
    if (sbi_journal_find(j, r->study, r->task, r->index)) {
        free(r);
        return SB_OK;
    }
    if (j->n == j->cap) {
        size_t cap = j->cap ? 2 * j->cap : 256;
        jrec **o = realloc(j->order, cap * sizeof *o);
        if (!o) {
            free(r);
            return SB_ERR_NOMEM;
        }
        j->order = o;
        j->cap = cap;
    }
    size_t b = bucket(r->study, r->task, r->index);
    r->next = j->tab[b];
    j->tab[b] = r;
    j->order[j->n++] = r;
    return SB_OK;
}

int sbi_journal_append_bytes(char **buf, size_t *len, size_t *cap, const void *data, size_t n)
{
    if (*len + n + 1 > *cap) {
        size_t c = *cap ? *cap : 4096;
        while (c < *len + n + 1)
            c *= 2;
        char *b = realloc(*buf, c);
        if (!b) return SB_ERR_NOMEM;
        *buf = b;
        *cap = c;
    }
    if (n) memcpy(*buf + *len, data, n); /* data may be NULL for an empty array */
    *len += n;
    (*buf)[*len] = '\0';
    return SB_OK;
}
