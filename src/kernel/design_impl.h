/* design_impl.h: the private model of the design files shared by the files of src/kernel/ that
 * read, write and check them: the key table's row and section types, the table itself
 * (design_keys.c), its helpers, and the validation context the parser hands to the validator.
 * Not installed: nothing outside src/kernel/design*.c includes it.
 * Files: design_keys.c (the X-macro key table, the sections, the table helpers, exact number
 * text, the enum word lists), design_parse.c (the parser), design_write.c (the writer),
 * design.c (defaults, validation, get/set by key path).
 * Depends on design.h. */
#ifndef SB_DESIGN_IMPL_H
#define SB_DESIGN_IMPL_H

#include <stddef.h>

#include "sabot/design.h"

/* ---- the key table (design_keys.c) ---- */

typedef enum {
    K_REAL,  /* double, scaled by scale */
    K_INT,   /* int */
    K_LONG,  /* long */
    K_BOOL,  /* int 0/1 */
    K_ENUM,  /* an enum field, one of words */
    K_STRING /* char[SB_NAME_MAX] */
} key_type;

enum {
    KF_REQUIRED = 1,   /* required whenever its section is present */
    KF_ZERO_UNSET = 2, /* 0 in the struct means "not set": never written, and 0 rejected in files */
    KF_RING_HEIGHT = 4, /* default R_b - r_s (full ring height) */
    KF_AUTO = 8         /* also takes the word `auto`, stored as SB_AUTO (written as auto) */
};

typedef struct design_key {
    const char *path;     /* dotted key path, units in the last word */
    size_t off;           /* offset of the field in sb_design */
    double scale;         /* SI value = file value * scale */
    double def;           /* default, file units (enums: word index; bools: 0/1) */
    double lo, hi;        /* allowed range, file units */
    int lo_open, hi_open; /* 1: the bound itself is excluded */
    unsigned flags;       /* KF_* */
    key_type type;
    const char *const *words; /* K_ENUM */
    const char *doc;          /* comment written beside the key */
} design_key;

/* Sections: a mapping in the file. A flagged section sets (and is written only with) an int
 * flag of the struct: geometry.cavity -> has_cavity, mass.explicit -> has_explicit. */
typedef struct design_section {
    const char *path;
    int required;
    int flagged;
    size_t flag_off;
    const char *doc;
} design_section;

/* Every key of a design file in file order (sbi_dk_nkeys rows, at most DK_MAX_KEYS), and every
 * section in file order. */
#define DK_MAX_KEYS 64
extern const design_key sbi_dk_keys[];
extern const size_t sbi_dk_nkeys;
extern const design_section sbi_dk_sections[];
extern const size_t sbi_dk_nsections;

/* ---- table helpers (design_keys.c) ---- */

static inline double *real_field(sb_design *d, const design_key *k)
{
    return (double *)(void *)((char *)d + k->off);
}

static inline int *int_field(sb_design *d, const design_key *k)
{
    return (int *)(void *)((char *)d + k->off);
}

static inline long *long_field(sb_design *d, const design_key *k)
{
    return (long *)(void *)((char *)d + k->off);
}

/* Read-only views for const designs. */
static inline double real_value(const sb_design *d, const design_key *k)
{
    return *(const double *)(const void *)((const char *)d + k->off);
}

static inline int int_value(const sb_design *d, const design_key *k)
{
    return *(const int *)(const void *)((const char *)d + k->off);
}

static inline long long_value(const sb_design *d, const design_key *k)
{
    return *(const long *)(const void *)((const char *)d + k->off);
}

static inline int is_numeric(const design_key *k)
{
    return k->type == K_REAL || k->type == K_INT || k->type == K_LONG;
}

/* A KF_AUTO key holding SB_AUTO (the word `auto` in a file). */
static inline int holds_auto(const design_key *k, double si)
{
    return (k->flags & KF_AUTO) && si == SB_AUTO;
}

const design_key *sbi_dk_find(const char *path); /* the row of a key path, or NULL */
const char *sbi_dk_leaf(const char *path);       /* the last word of a dotted path */
/* 1 when path's parent section is exactly sec ("" for the top level). */
int sbi_dk_is_child_of(const char *path, const char *sec);
/* The section a key belongs to (NULL for a top-level key). */
const design_section *sbi_dk_section_of(const char *path);
/* A key is active unless it sits in a flagged section whose flag is off. */
int sbi_dk_active(const sb_design *d, const design_key *k);
/* "(0, 180]", "> 0", ">= 100", "any finite number" (" or auto" for a KF_AUTO key). */
void sbi_dk_range_text(char *buf, size_t len, const design_key *k);
int sbi_dk_in_range(double x, const design_key *k); /* SI value x within the key's range */
/* Full ring height R_b - r_s, computed in mm so it is a value a file can hold exactly. */
double sbi_dk_ring_height(double R_b_mm, double r_s_mm);
/* The shortest %.Ng text (N = 1..17) that strtod reads back as exactly x; returns its
 * length. */
size_t sbi_dk_format_exact(char *buf, size_t len, double x);
/* The file value x with x * scale == si bit for bit, the shortest such text (see
 * design_keys.c). */
double sbi_dk_file_value(double si, double scale);

/* ---- validation (design.c) ---- */

typedef struct key_pos {
    int line, col; /* 0 = not from the file */
} key_pos;

typedef struct vctx {
    const char *where;  /* file name or "design 'NAME'" */
    const key_pos *pos; /* per key (index into sbi_dk_keys[]), or NULL */
    char *err;
    size_t errlen;
} vctx;

/* The table's ranges and the relations between fields, in table order; the first failure is
 * reported, at the key's position in pos when known (see sb_design_validate). */
int sbi_dk_validate(const sb_design *d, const vctx *v);

#endif
