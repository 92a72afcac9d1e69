/* csvread.h: a small reader for the CSV tables sabot itself writes (trajectory.csv,
 * history.csv, pareto.csv, baselines.csv): one header row naming the columns, then one row per
 * record, fields separated by commas, optionally double-quoted ("" inside quotes is a quote),
 * LF or CRLF line ends; blank lines are skipped; and the JSON summaries read back the same way.
 * Depends on sabot/status.h, core/fsutil.h (the capped reader) and jansson.
 * The whole file is read into memory; every field is kept as text and converted on request, so
 * a column may hold numbers or words (regime, status, design). */
#ifndef SB_CSVREAD_H
#define SB_CSVREAD_H

#include <jansson.h>
#include <stddef.h>

#include "sabot/status.h"

typedef struct sb_csv sb_csv;

/* Reads path. A row with a different number of fields than the header, an unterminated quote
 * or a file without a header row fails with SB_ERR_INPUT and "FILE:LINE: what is wrong" in err;
 * a file that cannot be opened fails with SB_ERR_IO. On success *out owns the table; free it
 * with sb_csv_free(). A table with a header and no rows is valid (sb_csv_nrows() == 0). */
int sb_csv_read(const char *path, sb_csv **out, char *err, size_t errlen);
void sb_csv_free(sb_csv *csv);

const char *sb_csv_path(const sb_csv *csv);
size_t sb_csv_nrows(const sb_csv *csv);
size_t sb_csv_ncols(const sb_csv *csv);
const char *sb_csv_colname(const sb_csv *csv, size_t col);

/* Index of the column named name, or -1 when there is none. */
int sb_csv_find(const sb_csv *csv, const char *name);
/* Same, failing with SB_ERR_INPUT and "FILE: missing column 'name' (columns: ...)". */
int sb_csv_require(const sb_csv *csv, const char *name, int *col, char *err, size_t errlen);

/* The field text (never NULL; "" for an empty field). row < nrows, col < ncols. */
const char *sb_csv_text(const sb_csv *csv, size_t row, int col);
/* The 1-based line number of a row in the file (for messages). */
int sb_csv_line(const sb_csv *csv, size_t row);

/* The field as a finite number: SB_OK, or SB_ERR_INPUT when it is empty, not a number in full
 * (strtod) or not finite ("nan", "inf", "null"...). Nothing is written to err: the caller
 * decides whether a missing value is an error. */
int sb_csv_number(const sb_csv *csv, size_t row, int col, double *v);
/* Same, failing with "FILE:LINE: column 'NAME': 'TEXT' is not a finite number". */
int sb_csv_number_req(const sb_csv *csv, size_t row, int col, double *v, char *err, size_t errlen);

/* A JSON file read back (a run's or a study's summary.json), through sb_read_file: NULL with
 * the reason in err when it cannot be read (a FIFO, a device, a file over SB_INPUT_MAX_BYTES)
 * or parsed ("PATH:LINE: invalid JSON: ..."). */
json_t *sbi_load_json_file(const char *path, char *err, size_t errlen);

#endif
