/* outset_impl.h: what the two files of output sets share (not installed): outset.c (open,
 * check, lock, commit, close) and outset_tree.c (manifests, trees beside DIR, the swap).
 * Depends on outset.h. */
#ifndef SB_CORE_OUTSET_IMPL_H
#define SB_CORE_OUTSET_IMPL_H

#include <stddef.h>
#include <sys/stat.h>

#include "core/fsutil.h"
#include "core/outset.h"

#define STAGE_TAG ".sabot-new."        /* PARENT/.NAME.sabot-new.PID: a staging folder */
#define OLD_TAG ".sabot-old."          /* PARENT/.NAME.sabot-old.PID: a two-rename swap's */
#define ENTRY_PATH (SB_PATH_MAX + 256) /* a folder and one entry name */

/* A list of names (owned copies). */
typedef struct strlist {
    char **v;
    size_t n, cap;
} strlist;
int sbi_ot_list_add(strlist *l, const char *s); /* 0, or -1 without memory */
int sbi_ot_list_has(const strlist *l, const char *s);
void sbi_ot_list_free(strlist *l);

/* A manifest: none, a staging folder's (everything there is sabot's), or a set's. */
typedef enum { MF_NONE, MF_STAGING, MF_SET } mf_kind;
mf_kind sbi_ot_read_manifest(const char *dir, strlist *names);
/* The command of dir's set ("set COMMAND") into buf; 0, or -1 when there is none. */
int sbi_ot_manifest_command(const char *dir, char *buf, size_t len);
/* The manifest of a set at dir (names: the set), written atomically. */
int sbi_ot_write_manifest(const char *dir, const char *command, const strlist *set, char *err,
                          size_t errlen);
/* The manifest, its temporary, the lock. */
int sbi_ot_is_control(const char *n);
int sbi_ot_entry_stat(const char *dir, const char *name, struct stat *st); /* lstat of dir/name */
/* dir's entries but the control files: sabot's (its manifest's) and the others; 0 or -1. */
int sbi_ot_classify(const char *dir, strlist *ours, strlist *theirs);

/* A copy of the tree src at dst made of hard links (folders made anew); 0 or -1 (errno). */
int sbi_ot_link_tree(const char *src, const char *dst);
/* Removes a tree (not following links); 0 or -1. */
int sbi_ot_remove_tree(const char *path);
/* A tree of ours beside DIR: what in it is not sabot's goes back into dir when dir lacks it,
 * the rest is removed. */
void sbi_ot_retire_tree(const char *tree, const char *dir);
/* What killed commands left beside DIR (PARENT/.BASE.sabot-new.PID, .sabot-old.PID): each
 * retired into dir (sbi_ot_retire_tree). */
void sbi_ot_retire_beside(const char *parent, const char *base, const char *dir);
/* DIR (at dir) missing after a two-rename swap cut between its renames: its set, left at
 * PARENT/.BASE.sabot-old.PID, back in place. */
void sbi_ot_restore_beside(const char *parent, const char *base, const char *dir);
/* 1 when the lock of an old set beside DIR (PARENT/.BASE.sabot-old.PID/.sabot-lock) is held:
 * a command is between the two renames of the swap without RENAME_EXCHANGE, and DIR is its;
 * the holder's pid into pid ("" when unknown). */
int sbi_ot_beside_held(const char *parent, const char *base, char *pid, size_t len);
/* Removes dir's .sabot-outputs.tmp.PID files (a kill while its manifest was written). */
void sbi_ot_remove_manifest_tmp(const char *dir);
/* PARENT/.NAME + tag + PID for path. */
int sbi_ot_beside_path(char *buf, size_t len, const char *path, const char *tag);

void sbi_ot_fsync_dir(const char *path);
/* 1 when name matches one of the fnmatch patterns (NULL-terminated, or NULL). */
int sbi_ot_matches(const char *name, const char *const *names);

#endif
