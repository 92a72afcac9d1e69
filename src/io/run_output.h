/* run_output.h: the run summary as a jansson object, for the library's own writers and the
 * tests (the public interface, sabot/output.h, gives it as text). Depends on kernel.h and
 * jansson. */
#ifndef SB_IO_RUN_OUTPUT_H
#define SB_IO_RUN_OUTPUT_H

#include <jansson.h>

#include "sabot/kernel.h"

/* The summary as a JSON object (the keys of summary.json; caller owns the reference). */
json_t *sb_result_summary_json(const sb_design *d, const sb_result *res);

#endif
