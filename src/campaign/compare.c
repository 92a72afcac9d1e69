/* compare.c: the design comparison table (see compare.h).
 * Depends on kernel.h, design.h, fsutil.h (reading a study's summary.json) and jansson. */
#include "sabot/compare.h"
#include "sabot/units.h"

#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/fsutil.h"
#include "core/numloc.h"

#define KG_TO_G 1e3
#define M_TO_MM 1e3
#define S_TO_MS 1e3
#define KGM2_TO_KGMM2 1e6
#define NCOLS 18
#define NVAR_MAX ((size_t)4 * SB_COMPARE_MAX_VARS) /* variable columns of a table */

/* The study variables of the summary.json beside path (its "best" keys), into row. */
static void study_vars(const char *path, sb_compare_row *row)
{
    char dir[SB_PATH_MAX], sp[SB_PATH_MAX + 16], e2[256];
    sb_dirname(path, dir, sizeof dir);
    sb_path_join(sp, sizeof sp, dir, "summary.json");
    if (!sb_path_exists(sp)) return;
    char *text = sb_read_text(sp, e2, sizeof e2);
    json_t *j = text ? json_loads(text, 0, NULL) : NULL;
    free(text);
    json_t *best = json_object_get(j, "best");
    const char *key;
    json_t *v;
    double x;
    json_object_foreach(best, key, v)
    {
        if (row->nvars < SB_COMPARE_MAX_VARS && json_is_number(v) &&
            sb_design_get_number(&row->design, key, &x) == SB_OK)
            snprintf(row->vars[row->nvars++], sizeof row->vars[0], "%s", key);
    }
    json_decref(j);
}

int sb_compare_design(const char *path, double at_downrange, sb_compare_row *row, char *err,
                      size_t errlen)
{
    memset(row, 0, sizeof *row);
    snprintf(row->path, sizeof row->path, "%s", path);
    row->at_downrange = at_downrange;
    sb_design *dp = &row->design;
    int st = sb_design_load(path, dp, err, errlen);
    if (st) return st;
    const sb_design d = *dp;
    snprintf(row->name, sizeof row->name, "%s", d.name);
    study_vars(path, row);
    char e2[512] = "";
    row->coeffs_ok = sb_compute_coeffs(&d, &row->co, e2, sizeof e2) == SB_OK;
    sb_result res;
    memset(&res, 0, sizeof res);
    st = sb_run_metrics(&d, &res, row->err, sizeof row->err);
    row->mp = res.mp;
    if (st == SB_OK && res.nsamples > 0) {
        row->ok = 1;
        row->contact_time = res.contact_time;
        row->contact_distance = res.contact_distance;
        row->in_contact_at_end = res.in_contact_at_end;
        row->separation_reached = res.separation_reached;
        row->separation_distance = res.separation_distance;
        row->max_theta = res.max_theta;
        row->vlost = res.axial_velocity_lost;
        row->final_downrange = res.final_downrange;
        row->launch_computed = res.launch.computed;
        row->strength_margin = res.launch.strength_margin;
        row->strength_governing = res.launch.governing;
        row->setback_g = res.launch.setback_g;
        row->at_clamped = at_downrange < res.final_downrange ? at_downrange : res.final_downrange;
        sb_sample s;
        if (sb_result_at_downrange(&res, at_downrange, &s) == SB_OK) {
            row->z_disp_at = s.z - res.samples[0].z; /* from the seated position */
            row->theta_at = s.theta;
        }
    } else if (st == SB_OK) {
        snprintf(row->err, sizeof row->err, "the run produced no samples");
    }
    if (!row->coeffs_ok && row->ok) {
        int w = snprintf(row->err, sizeof row->err, "coefficients: %.480s", e2);
        (void)w;
    }
    sb_result_free(&res);
    return SB_OK;
}

/* ---- cells ---- */

typedef struct col {
    const char *md;  /* Markdown header, with units */
    const char *csv; /* CSV header / JSON key, units in the name */
} col;

static const col cols[NCOLS] = {
    {"design", "design"},
    {"mass [g]", "mass_g"},
    {"I_yy [kg mm^2]", "Iyy_kg_mm2"},
    {"CG xi [mm]", "x_cg_mm"},
    {"CG r [mm]", "r_cg_mm"},
    {"C_D", "C_D"},
    {"C_L", "C_L"},
    {"C_M", "C_M"},
    {"contact time [ms]", "contact_time_ms"},
    {"contact distance [m]", "contact_distance_m"},
    {"separation distance [m]", "separation_distance_m"},
    {"max pitch [deg]", "max_pitch_deg"},
    {"CG radial displacement at X [mm]", "z_displacement_at_X_mm"},
    {"pitch at X [deg]", "pitch_at_X_deg"},
    {"axial velocity lost [m/s]", "axial_velocity_lost_mps"},
    {"run end [m]", "run_end_m"},
    {"strength margin (governs)", "strength_margin"},
    {"setback [g]", "setback_g"},
};

/* The variable columns of a table: every row's study variables, in row order. */
typedef struct layout {
    size_t nv;
    const char *keys[NVAR_MAX];
} layout;

static void layout_of(const sb_compare_row *rows, size_t n, layout *L)
{
    L->nv = 0;
    for (size_t i = 0; i < n; i++)
        for (size_t k = 0; k < rows[i].nvars; k++) {
            size_t j = 0;
            while (j < L->nv && strcmp(L->keys[j], rows[i].vars[k]))
                j++;
            if (j == L->nv && L->nv < NVAR_MAX) L->keys[L->nv++] = rows[i].vars[k];
        }
}

/* A design's value of key, 0 when its section is off (no cavity, no ring, no mass set). */
static int var_of(const sb_design *d, const char *key, double *v)
{
    if (!strncmp(key, "geometry.cavity.", 16) && !d->geom.has_cavity) return 0;
    if (!strncmp(key, "geometry.ring.", 14) && d->geom.leading_edge != SB_LE_RING) return 0;
    if (!strncmp(key, "mass.explicit.", 14) && !d->mass.has_explicit) return 0;
    if (!strcmp(key, "mass.petal_mass_kg") && !(d->mass.petal_mass > 0)) return 0;
    if (!strncmp(key, "launch.", 7) && !d->launch.has_launch) return 0;
    return sb_design_get_number(d, key, v) == SB_OK;
}

/* "scoop.position [mm]" (md) for a design key. */
static void var_header(const char *key, int md, char *buf, size_t len)
{
    if (!md) {
        snprintf(buf, len, "%s", key);
        return;
    }
    const char *k = strncmp(key, "geometry.", 9) ? key : key + 9;
    const char *u = strrchr(k, '_');
    if (u && (!strcmp(u, "_mm") || !strcmp(u, "_deg") || !strcmp(u, "_kg") || !strcmp(u, "_m")))
        snprintf(buf, len, "%.*s [%s]", (int)(u - k), k, u + 1);
    else
        snprintf(buf, len, "%s", k);
}

static int cell_fixed(const sb_compare_row *r, int j, int md, char *buf, size_t len);

/* Cell j of row r as text (the design, the variables, then the fixed columns); md: with
 * footnote marks and words where a number is missing. Returns 1 for a number. */
static int cell(const sb_compare_row *r, const layout *L, int j, int md, char *buf, size_t len)
{
    buf[0] = '\0';
    if (j >= 1 && (size_t)j <= L->nv) {
        double v;
        if (!var_of(&r->design, L->keys[j - 1], &v)) return 0;
        snprintf(buf, len, md ? "%.6g" : "%.10g", v);
        return 1;
    }
    if (j > 0) j -= (int)L->nv;
    return cell_fixed(r, j, md, buf, len);
}

/* Cell j of the fixed columns (cols[]). */
static int cell_fixed(const sb_compare_row *r, int j, int md, char *buf, size_t len)
{
    if (j == 0) {
        snprintf(buf, len, "%s", r->name);
        return 0;
    }
    if (j <= 4 && r->mp.mass > 0) {
        double v = j == 1   ? r->mp.mass * KG_TO_G
                   : j == 2 ? r->mp.Iyy * KGM2_TO_KGMM2
                   : j == 3 ? r->mp.xi_cg * M_TO_MM
                            : r->mp.r_cg * M_TO_MM;
        snprintf(buf, len, j == 2 ? "%.4f" : "%.3f", v);
        return 1;
    }
    if (j >= 5 && j <= 7) {
        if (!r->coeffs_ok) {
            snprintf(buf, len, "n/a");
            return 0;
        }
        snprintf(buf, len, "%.4f", j == 5 ? r->co.CD : j == 6 ? r->co.CL : r->co.CM);
        return 1;
    }
    if (j <= 4) {
        snprintf(buf, len, "n/a");
        return 0;
    }
    if (!r->ok) {
        snprintf(buf, len, j == 8 ? "run failed" : "n/a");
        return 0;
    }
    switch (j) {
    case 8:
        snprintf(buf, len, "%.4f%s", r->contact_time * S_TO_MS,
                 md && r->in_contact_at_end ? " (b)" : "");
        return 1;
    case 9:
        snprintf(buf, len, "%.4f", r->contact_distance);
        return 1;
    case 10:
        if (!r->separation_reached) {
            snprintf(buf, len, "not reached");
            return 0;
        }
        snprintf(buf, len, "%.4f", r->separation_distance);
        return 1;
    case 11:
        snprintf(buf, len, "%.2f", r->max_theta * SB_DEG_PER_RAD);
        return 1;
    case 12:
    case 13:
        snprintf(buf, len, "%.3f%s",
                 j == 12 ? r->z_disp_at * M_TO_MM : r->theta_at * SB_DEG_PER_RAD,
                 md && r->at_clamped < r->at_downrange ? " (c)" : "");
        return 1;
    case 14:
        snprintf(buf, len, "%.3f", r->vlost);
        return 1;
    case 15:
        snprintf(buf, len, "%.3f", r->final_downrange);
        return 1;
    case 16:
    case 17:
        if (!r->launch_computed) {
            snprintf(buf, len, "not computed");
            return 0;
        }
        if (j == 17)
            snprintf(buf, len, "%.0f", r->setback_g);
        else if (md)
            snprintf(buf, len, "%.4f (%s)", r->strength_margin,
                     r->strength_governing ? "wall" : "grooves");
        else
            snprintf(buf, len, "%.6g", r->strength_margin);
        return 1;
    }
    return 0;
}

/* The header of column j (the design, the variables, the fixed columns). */
static void header(const layout *L, int j, int md, double at, char *buf, size_t len)
{
    if (j >= 1 && (size_t)j <= L->nv) {
        var_header(L->keys[j - 1], md, buf, len);
        return;
    }
    if (j > 0) j -= (int)L->nv;
    if (md && j == 12)
        snprintf(buf, len, "CG radial displacement at %g m [mm]", at);
    else if (md && j == 13)
        snprintf(buf, len, "pitch at %g m [deg]", at);
    else
        snprintf(buf, len, "%s", md ? cols[j].md : cols[j].csv);
}

static void write_md(const sb_compare_row *rows, size_t n, FILE *f)
{
    layout L;
    layout_of(rows, n, &L);
    int nc = NCOLS + (int)L.nv;
    char hdr[NCOLS + NVAR_MAX][128];
    size_t w[NCOLS + NVAR_MAX];
    double at = n ? rows[0].at_downrange : 0;
    for (int j = 0; j < nc; j++) {
        header(&L, j, 1, at, hdr[j], sizeof hdr[j]);
        w[j] = strlen(hdr[j]);
        if (w[j] < 3) w[j] = 3;
    }
    char buf[256];
    for (size_t i = 0; i < n; i++)
        for (int j = 0; j < nc; j++) {
            cell(&rows[i], &L, j, 1, buf, sizeof buf);
            if (strlen(buf) > w[j]) w[j] = strlen(buf);
        }
    fputc('|', f);
    for (int j = 0; j < nc; j++)
        fprintf(f, " %-*s |", (int)w[j], hdr[j]);
    fputs("\n|", f);
    for (int j = 0; j < nc; j++) {
        fputc(j == 0 ? ':' : '-', f);
        for (size_t k = 0; k < w[j]; k++)
            fputc('-', f);
        fputs(j == 0 ? "-|" : ":|", f);
    }
    fputc('\n', f);
    int any_b = 0, any_c = 0, any_fail = 0;
    for (size_t i = 0; i < n; i++) {
        fputc('|', f);
        for (int j = 0; j < nc; j++) {
            int num = cell(&rows[i], &L, j, 1, buf, sizeof buf);
            if (j == 0 || !num)
                fprintf(f, " %-*s |", (int)w[j], buf);
            else
                fprintf(f, " %*s |", (int)w[j], buf);
        }
        fputc('\n', f);
        any_b |= rows[i].ok && rows[i].in_contact_at_end;
        any_c |= rows[i].ok && rows[i].at_clamped < rows[i].at_downrange;
        any_fail |= !rows[i].ok || !rows[i].coeffs_ok;
    }
    fprintf(f, "\nC_D, C_L, C_M: seated, zero incidence; S_ref = pi R_b^2 (bore cross-section), "
               "L_ref = L (petal length), moment about the CG, positive nose-up.\n");
    fprintf(f, "Each design runs with its own run settings (mode, end of run); CG radial "
               "displacement is measured from the seated position.\n");
    if (any_b) fprintf(f, "(b) still in contact when the run ended: the time so far.\n");
    if (any_c)
        fprintf(f, "(c) the run ended before %g m: the value at its end (run end column).\n", at);
    if (any_fail)
        for (size_t i = 0; i < n; i++)
            if (!rows[i].ok || !rows[i].coeffs_ok)
                fprintf(f, "%s: %s\n", rows[i].name, rows[i].err);
}

static void csv_field(FILE *f, const char *s)
{
    if (!strpbrk(s, ",\"\n")) {
        fputs(s, f);
        return;
    }
    fputc('"', f);
    for (const char *p = s; *p; p++) {
        if (*p == '"') fputc('"', f);
        fputc(*p == '\n' ? ' ' : *p, f);
    }
    fputc('"', f);
}

static void write_csv(const sb_compare_row *rows, size_t n, FILE *f)
{
    layout L;
    layout_of(rows, n, &L);
    int nc = NCOLS + (int)L.nv;
    char buf[256];
    for (int j = 0; j < nc; j++) {
        header(&L, j, 0, 0, buf, sizeof buf);
        fprintf(f, "%s%s", j ? "," : "", buf);
    }
    fprintf(f, ",at_downrange_m,in_contact_at_end,separation_reached,error\n");
    for (size_t i = 0; i < n; i++) {
        for (int j = 0; j < nc; j++) {
            int number = cell(&rows[i], &L, j, 0, buf, sizeof buf);
            if (j) fputc(',', f);
            if (number || j == 0) csv_field(f, buf); /* a word in a numeric column: empty */
        }
        fprintf(f, ",%g,%d,", rows[i].at_downrange, rows[i].in_contact_at_end);
        if (rows[i].ok) fprintf(f, "%d", rows[i].separation_reached);
        fputc(',', f);
        csv_field(f, rows[i].err);
        fputc('\n', f);
    }
}

static json_t *num(double v)
{
    return isfinite(v) ? json_real(v) : json_null();
}

static void write_json(const sb_compare_row *rows, size_t n, FILE *f)
{
    json_t *a = json_array();
    for (size_t i = 0; i < n; i++) {
        const sb_compare_row *r = &rows[i];
        json_t *o = json_object();
        json_object_set_new(o, "design", json_string(r->name));
        json_object_set_new(o, "path", json_string(r->path));
        json_object_set_new(o, "ok", json_boolean(r->ok));
        if (r->err[0]) json_object_set_new(o, "error", json_string(r->err));
        layout L;
        layout_of(rows, n, &L);
        json_t *vars = json_object();
        for (size_t k = 0; k < L.nv; k++) {
            double v;
            json_object_set_new(vars, L.keys[k],
                                var_of(&r->design, L.keys[k], &v) ? json_real(v) : json_null());
        }
        json_object_set_new(o, "variables", vars);
        json_object_set_new(o, "mass_kg", num(r->mp.mass));
        json_object_set_new(o, "Iyy_kg_m2", num(r->mp.Iyy));
        json_object_set_new(o, "x_cg_m", num(r->mp.xi_cg));
        json_object_set_new(o, "r_cg_m", num(r->mp.r_cg));
        if (r->coeffs_ok) {
            json_object_set_new(o, "C_D", num(r->co.CD));
            json_object_set_new(o, "C_L", num(r->co.CL));
            json_object_set_new(o, "C_M", num(r->co.CM));
            json_object_set_new(o, "S_ref_m2", num(r->co.S_ref));
            json_object_set_new(o, "L_ref_m", num(r->co.L_ref));
        }
        if (r->ok) {
            json_object_set_new(o, "contact_time_s", num(r->contact_time));
            json_object_set_new(o, "contact_distance_m", num(r->contact_distance));
            json_object_set_new(o, "in_contact_at_end", json_boolean(r->in_contact_at_end));
            json_object_set_new(o, "separation_reached", json_boolean(r->separation_reached));
            json_object_set_new(o, "separation_distance_m",
                                r->separation_reached ? num(r->separation_distance) : json_null());
            json_object_set_new(o, "max_pitch_deg", num(r->max_theta * SB_DEG_PER_RAD));
            json_object_set_new(o, "at_downrange_m", num(r->at_downrange));
            json_object_set_new(o, "at_downrange_used_m", num(r->at_clamped));
            json_object_set_new(o, "z_displacement_at_m", num(r->z_disp_at));
            json_object_set_new(o, "pitch_at_deg", num(r->theta_at * SB_DEG_PER_RAD));
            json_object_set_new(o, "axial_velocity_lost_mps", num(r->vlost));
            json_object_set_new(o, "run_end_m", num(r->final_downrange));
            json_object_set_new(o, "launch_computed", json_boolean(r->launch_computed));
            int on = r->launch_computed;
            json_object_set_new(o, "strength_margin", on ? num(r->strength_margin) : json_null());
            json_object_set_new(
                o, "strength_governing",
                on ? json_string(r->strength_governing ? "wall_stress" : "groove_shear")
                   : json_null());
            json_object_set_new(o, "setback_g", on ? num(r->setback_g) : json_null());
        }
        json_array_append_new(a, o);
    }
    json_dumpf(a, f, JSON_INDENT(2) | JSON_REAL_PRECISION(10));
    fputc('\n', f);
    json_decref(a);
}

static int compare_write_in_c(const sb_compare_row *rows, size_t n, sb_compare_format fmt, FILE *f)
{
    if (fmt == SB_COMPARE_MD)
        write_md(rows, n, f);
    else if (fmt == SB_COMPARE_CSV)
        write_csv(rows, n, f);
    else
        write_json(rows, n, f);
    return ferror(f) ? SB_ERR_IO : SB_OK;
}

int sb_compare_write(const sb_compare_row *rows, size_t n, sb_compare_format fmt, FILE *f)
{
    SBI_IN_C_NUMBERS(int, compare_write_in_c(rows, n, fmt, f));
}
