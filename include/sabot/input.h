/* input.h: what the library reads as the user wrote it, for a front end that reads the same
 * way: the one reading of number text (the numbers of design, objective, campaign and
 * uncertainty files, and the command line's), and where a YAML input file sets a field (so a
 * message about a value can name its line). Depends on status.h; the implementation
 * (src/core/util.c, src/core/yamlutil.c) on libyaml.
 * Arguments: the rule status.h states for every header (no NULL pointer unless allowed; err
 * NULL or errlen 0 not written, errlen 1 the NUL only; NaN numbers refused; C-locale numbers). */
#ifndef SB_INPUT_H
#define SB_INPUT_H

#include "status.h"
#include "export.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What is wrong with a number's text (SB_NUM_OK: nothing). */
typedef enum {
    SB_NUM_OK = 0,
    SB_NUM_NOT_NUMBER,   /* empty, letters (a unit, hex), misplaced signs or points */
    SB_NUM_NONFINITE,    /* inf, .inf, nan, Infinity, ... */
    SB_NUM_OVERFLOW,     /* beyond a double: 1e999 */
    SB_NUM_LEADING_ZERO, /* 010, -07.5 */
} sb_num_status;

/* Reads s as the files' numbers are read: the whole of s is [+-]? (D+ [. D*] | . D+)
 * [(e|E) [+-]? D+] with D a decimal digit, the integer part without a leading zero ("010":
 * YAML 1.1 reads it as the octal 8, others as 10; "0", "0.5" and "0e3" are fine), and the value
 * finite. SB_NUM_OK with the value in *v, or what is wrong (*v then unchanged). s NULL is
 * SB_NUM_NOT_NUMBER. */
SB_API sb_num_status sb_parse_number(const char *s, double *v);
/* What is wrong, for messages ("'S' " + this): "is not a number", "is not a finite number
 * (allowed: finite)", ...; "" for SB_NUM_OK. A string literal: not to be freed. */
SB_API const char *sb_number_problem(sb_num_status st);

/* Where the YAML file path sets field, a dotted path of mapping keys ("run.max_steps",
 * "model.gap_venting"): the 1-based line and column of its value into *line and *col, or, when
 * the file lacks the key, of the deepest of its sections that the file has (the document itself
 * when it has none of them). SB_OK; on a file that cannot be read or parsed its status with the
 * message in err (NULL allowed) and *line = *col = 0. */
SB_API int sb_yaml_locate(const char *path, const char *field, int *line, int *col, char *err,
                          size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
