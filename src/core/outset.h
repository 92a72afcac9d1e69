/* outset.h: an output folder that one command owns at a time and that changes all at once.
 *
 * A command's outputs in DIR are its set: the files and folders it wrote, listed in the
 * manifest DIR/.sabot-outputs. Anything else in DIR is not sabot's and is left alone, even
 * under a name sabot writes (a user's own best.yaml; so also the results of a sabot older than
 * the manifest, which are to be moved away by hand).
 *
 * sb_outset_open():
 *   - locks DIR: flock on DIR/.sabot-lock, held until sb_outset_close or the process ends, so a
 *     second command on the same folder is refused with the holder's pid;
 *   - removes what a killed command left beside DIR (PARENT/.NAME.sabot-new.PID), moving back
 *     into DIR anything there that was not sabot's;
 *   - refuses (SB_ERR_INPUT, one line naming the entries): a DIR inside another set (a folder
 *     above it holds a set's manifest; adding may go into a folder its set lists); a set of an
 *     earlier run unless SB_OUT_FORCE or SB_OUT_RESUME; entries that are not sabot's unless
 *     SB_OUT_FORCE (resume keeps them); and even then a folder that is not sabot's (it cannot
 *     be carried over) or a file that is not sabot's under a name the command writes; under
 *     SB_OUT_FORCE and SB_OUT_RESUME, an entry of a folder of the set, at any level, that the
 *     manifest of its level does not list (replacing the set would delete it); under
 *     SB_OUT_RESUME, a set of another command, or only entries that are not sabot's (nothing
 *     to resume). A refused open leaves DIR as it was;
 *   - makes the staging folder PARENT/.NAME.sabot-new.PID, where the new set is written.
 * sb_outset_commit() writes the manifest (and one in each folder of the set that has none,
 * listing what it holds, so that what is put there later is known for not sabot's), hard-links into
 * the staging folder what stays (the entries that are not sabot's, the lock, and what the command
 * kept live in DIR, such as a campaign's journal) and swaps the two folders with one rename(2)
 * (renameat2 RENAME_EXCHANGE), then removes the old set. A kill at any moment leaves DIR holding
 * the old set or the new one, never a mix; what it leaves beside DIR the next command on DIR
 * removes.
 *
 * Depends on status.h, fsutil.h; Linux renameat2 (without it, or on a file system that lacks
 * RENAME_EXCHANGE: two renames, and a kill between them leaves DIR missing, which the next
 * sb_outset_open on DIR restores from PARENT/.NAME.sabot-old.PID). */
#ifndef SB_CORE_OUTSET_H
#define SB_CORE_OUTSET_H

#include <stddef.h>

#include "sabot/status.h"

typedef enum {
    SB_OUT_NEW = 0,    /* refuse a folder that holds a set already */
    SB_OUT_FORCE = 1,  /* replace sabot's set, write beside what is not sabot's */
    SB_OUT_RESUME = 2, /* continue the set in place (a campaign's journal) */
    /* add to DIR's set (figures into a run's or an optimisation's folder): the entries of the
     * set that the command does not write again are carried into the new one; DIR's entries
     * are sabot's also when DIR has no manifest but the set of its parent lists it (a study's
     * folder in a campaign's) */
    SB_OUT_ADD = 3,       /* and refuse what is not sabot's */
    SB_OUT_ADD_FORCE = 4, /* and write beside what is not sabot's */
} sb_out_mode;

typedef struct sb_outset sb_outset;

/* The manifest and the lock, in DIR. */
#define SB_OUTSET_MANIFEST ".sabot-outputs"
#define SB_OUTSET_LOCK ".sabot-lock"

/* Opens dir (created with its parents if missing) for `sabot command`, which writes the names
 * (NULL-terminated; fnmatch patterns such as "front-*.yaml"). adopt (NULL-terminated, or
 * NULL): names that SB_OUT_RESUME takes for sabot's although no manifest lists them (a journal
 * put there by hand, whose header the caller checks). */
int sb_outset_open(const char *dir, const char *command, sb_out_mode mode, const char *const *names,
                   const char *const *adopt, sb_outset **out, char *err, size_t errlen);
/* The folder to write the new set into (the staging folder). */
const char *sb_outset_stage(const sb_outset *o);
/* The folder for a file that must outlive a kill (a campaign's journal): DIR itself, or the
 * staging folder when the run replaces an earlier set (SB_OUT_FORCE over a set), so that the
 * old set stays whole until the commit. */
const char *sb_outset_live(const sb_outset *o);
/* Entry `name` of sb_outset_live(o) belongs to the new set (a no-op when live is the staging
 * folder): DIR's manifest lists it from now on, so that a command killed before its commit
 * leaves it as sabot's (a campaign's journal, which --resume continues). */
int sb_outset_keep(sb_outset *o, const char *name, char *err, size_t errlen);
/* A message about a file of the staging folder names it where it was going: every
 * occurrence of the staging folder's path in msg becomes DIR as given. */
void sb_outset_tell(const sb_outset *o, char *msg, size_t len);
/* Makes the staged set DIR's (see above). SB_ERR_IO with the reason on failure: DIR then holds
 * the old set. */
int sb_outset_commit(sb_outset *o, char *err, size_t errlen);
/* The commit of a writer whose files went into the staging folder with status rc (what the
 * library's writers of output sets do): on SB_OK extra (NULL: none) adds more files there
 * (called with the staging folder and ud), then sb_outset_commit; a failure's message in err
 * told (sb_outset_tell). The first failure, or SB_OK. */
int sb_outset_finish(sb_outset *o, int rc,
                     int (*extra)(const char *dir, void *ud, char *err, size_t errlen), void *ud,
                     char *err, size_t errlen);
/* Releases the lock and frees o; a staging folder not committed is removed, and a DIR that
 * sb_outset_open created and that holds nothing is removed. NULL is fine. */
void sb_outset_close(sb_outset *o);

/* 1 when dir holds a set of sabot's (a manifest listing entries, or sabot's file names). */
int sb_outset_dir_has_set(const char *dir);

/* Puts folder b in a's place: one rename with exchange (b then holds what a held), or with
 * exchange 0, as on a file system without RENAME_EXCHANGE, a to its sibling .NAME.sabot-old.PID
 * and b to a. old receives where a's former content now is. Exposed for the tests of the
 * fallback. */
int sb_outset_swap(const char *a, const char *b, int exchange, char *old, size_t oldlen, char *err,
                   size_t errlen);

#endif
