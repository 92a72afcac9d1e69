/* run.c: TEMPORARY stub of the trajectory kernel (kernel.h); replaced by the real kernel. */
#include <string.h>
#include "kernel.h"
int sb_run(const sb_design *d, sb_result *res, char *err, size_t errlen)
{ (void)d; memset(res, 0, sizeof *res); return sb_fail(err, errlen, SB_ERR_SOLVER, "kernel not built yet"); }
void sb_result_free(sb_result *res) { (void)res; }
int sb_result_metric(const sb_result *res, const char *name, double *value, int *reached)
{ (void)res; (void)name; (void)value; (void)reached; return SB_ERR_INPUT; }
static const char *const names[] = {NULL};
const char *const *sb_metric_names(void) { return names; }
int sb_result_at_downrange(const sb_result *res, double x, sb_sample *out) { (void)res; (void)x; (void)out; return SB_ERR_INPUT; }
json_t *sb_result_summary_json(const sb_design *d, const sb_result *res) { (void)d; (void)res; return json_object(); }
int sb_result_write_csv(const sb_result *res, FILE *f) { (void)res; (void)f; return SB_ERR_IO; }
int sb_compute_coeffs(const sb_design *d, sb_coeffs *c, char *err, size_t errlen) { (void)d; (void)c; return sb_fail(err, errlen, SB_ERR_SOLVER, "kernel not built yet"); }
const char *sb_regime_name(sb_regime r) { (void)r; return "?"; }
