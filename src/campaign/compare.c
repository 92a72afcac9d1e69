/* compare.c: the design comparison table (see compare.h), in full or compact (a slide's few
 * columns); its Markdown in the units a person reads (units.h, the figures' table).
 * Depends on kernel.h, design.h, units.h, fsutil.h (reading a study's summary.json) and
 * jansson. */
#include "sabot/compare.h"
#include "sabot/units.h"

#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/fsutil.h"
#include "core/numloc.h"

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

/* A fixed column: its Markdown label (the unit is the quantity's, units.h), its CSV header /
 * JSON key, the quantity whose display unit it shows (NULL: dimensionless) and the decimals
 * of its Markdown cell. */
typedef struct col {
    const char *md;
    const char *csv;
    const char *quantity;
    int decimals;
} col;

static const col cols[NCOLS] = {
    {"design", "design", NULL, 0},
    {"mass", "mass_kg", "mass_kg", 3},
    {"I_yy", "Iyy_kg_m2", "Iyy_kg_m2", 4},
    {"CG xi", "x_cg_m", "x_cg_m", 3},
    {"CG r", "r_cg_m", "r_cg_m", 3},
    {"C_D", "C_D", NULL, 4},
    {"C_L", "C_L", NULL, 4},
    {"C_M", "C_M", NULL, 4},
    {"contact time", "contact_time_s", "contact_time_s", 4},
    {"contact distance", "contact_distance_m", "contact_distance_m", 4},
    {"separation distance", "separation_distance_m", "separation_distance_m", 4},
    {"max pitch", "max_pitch_deg", "max_theta_deg", 2},
    {"CG radial displacement at X", "z_displacement_at_X_m", "z_displacement_m", 3},
    {"pitch at X", "pitch_at_X_deg", "pitch_deg", 3},
    {"axial velocity lost", "axial_velocity_lost_mps", "axial_velocity_lost_mps", 3},
    {"run end", "run_end_m", "final_downrange_m", 3},
    {"strength margin (governs)", "strength_margin", "strength_margin", 4},
    {"setback", "setback_g", "setback_g", 0},
};

/* The display factor of fixed column j (units.h), from the value in its quantity's unit. */
static double col_factor(int j)
{
    if (!cols[j].quantity) return 1.0;
    sb_quantity q;
    sb_quantity_of(cols[j].quantity, NULL, &q);
    return q.factor;
}

/* The Markdown header of fixed column j: "LABEL [UNIT]" (the quantity's display unit). */
static void col_header(int j, double at, char *buf, size_t len)
{
    char label[96];
    if (j == 12 || j == 13)
        snprintf(label, sizeof label, "%s at %g m", j == 12 ? "CG radial displacement" : "pitch",
                 at);
    else
        snprintf(label, sizeof label, "%s", cols[j].md);
    sb_quantity q;
    if (cols[j].quantity) sb_quantity_of(cols[j].quantity, NULL, &q);
    if (cols[j].quantity && q.unit[0])
        snprintf(buf, len, "%s [%s]", label, q.unit);
    else
        snprintf(buf, len, "%s", label);
}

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

/* The header of a variable's column: its key (CSV), "scoop.position [mm]" (md, in the unit
 * units.h gives it); *factor: from the key's unit to that. */
static void var_header(const char *key, int md, char *buf, size_t len, double *factor)
{
    sb_quantity q;
    sb_quantity_of(key, NULL, &q);
    *factor = md ? q.factor : 1.0;
    if (md)
        sb_quantity_header(&q, buf, len);
    else
        snprintf(buf, len, "%s", key);
}

static int cell_fixed(const sb_compare_row *r, int j, int md, char *buf, size_t len);

/* Cell j of row r as text (the design, the variables, then the fixed columns); md: with
 * footnote marks and words where a number is missing. Returns 1 for a number. */
static int cell(const sb_compare_row *r, const layout *L, int j, int md, char *buf, size_t len)
{
    buf[0] = '\0';
    if (j >= 1 && (size_t)j <= L->nv) {
        double v, factor;
        char h[128];
        if (!var_of(&r->design, L->keys[j - 1], &v)) return 0;
        var_header(L->keys[j - 1], md, h, sizeof h, &factor);
        snprintf(buf, len, md ? "%.6g" : "%.10g", v * factor);
        return 1;
    }
    if (j > 0) j -= (int)L->nv;
    return cell_fixed(r, j, md, buf, len);
}

/* The value of fixed column j in its quantity's file unit (kernel.h gives SI, angles in rad);
 * 0 when the row has none (buf says why). */
static int fixed_value(const sb_compare_row *r, int j, double *v, char *buf, size_t len)
{
    if (j <= 4) {
        if (!(r->mp.mass > 0)) return snprintf(buf, len, "n/a"), 0;
        *v = j == 1 ? r->mp.mass : j == 2 ? r->mp.Iyy : j == 3 ? r->mp.xi_cg : r->mp.r_cg;
        return 1;
    }
    if (j <= 7) {
        if (!r->coeffs_ok) return snprintf(buf, len, "n/a"), 0;
        *v = j == 5 ? r->co.CD : j == 6 ? r->co.CL : r->co.CM;
        return 1;
    }
    if (!r->ok) return snprintf(buf, len, j == 8 ? "run failed" : "n/a"), 0;
    if (j == 10 && !r->separation_reached) return snprintf(buf, len, "not reached"), 0;
    if (j >= 16 && !r->launch_computed) return snprintf(buf, len, "not computed"), 0;
    const double by_col[] = {
        [8] = r->contact_time,
        [9] = r->contact_distance,
        [10] = r->separation_distance,
        [11] = r->max_theta * SB_DEG_PER_RAD,
        [12] = r->z_disp_at,
        [13] = r->theta_at * SB_DEG_PER_RAD,
        [14] = r->vlost,
        [15] = r->final_downrange,
        [16] = r->strength_margin,
        [17] = r->setback_g,
    };
    *v = by_col[j];
    return 1;
}

/* Cell j of the fixed columns (cols[]). */
static int cell_fixed(const sb_compare_row *r, int j, int md, char *buf, size_t len)
{
    if (j == 0) {
        snprintf(buf, len, "%s", r->name);
        return 0;
    }
    double v;
    if (!fixed_value(r, j, &v, buf, len)) return 0;
    if (!md) { /* CSV: the file unit (SI, angles in deg), every digit that counts */
        snprintf(buf, len, "%.10g", v);
        return 1;
    }
    v *= col_factor(j);
    {
        int n = snprintf(buf, len, "%.*f", cols[j].decimals, v);
        const char *mark = "";
        if (md && j == 8 && r->in_contact_at_end) mark = " (b)";
        if (md && (j == 12 || j == 13) && r->at_clamped < r->at_downrange) mark = " (c)";
        if (md && j == 16) mark = r->strength_governing ? " (wall)" : " (grooves)";
        if (n >= 0 && (size_t)n < len) snprintf(buf + n, len - (size_t)n, "%s", mark);
    }
    return 1;
}

/* The header of column j (the design, the variables, the fixed columns). */
static void header(const layout *L, int j, int md, double at, char *buf, size_t len)
{
    if (j >= 1 && (size_t)j <= L->nv) {
        double factor;
        var_header(L->keys[j - 1], md, buf, len, &factor);
        return;
    }
    if (j > 0) j -= (int)L->nv;
    if (md)
        col_header(j, at, buf, len);
    else
        snprintf(buf, len, "%s", cols[j].csv);
}

/* The characters of UTF-8 text s (a unit's "²" is one). */
static size_t width(const char *s)
{
    size_t n = 0;
    for (; *s; s++)
        n += ((unsigned char)*s & 0xC0) != 0x80;
    return n;
}

/* " TEXT |", TEXT padded to w characters (right: aligned right). */
static void put_cell(FILE *f, const char *text, size_t w, int right)
{
    size_t pad = w > width(text) ? w - width(text) : 0;
    fputc(' ', f);
    if (!right) fputs(text, f);
    for (size_t i = 0; i < pad; i++)
        fputc(' ', f);
    if (right) fputs(text, f);
    fputs(" |", f);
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
        w[j] = width(hdr[j]);
        if (w[j] < 3) w[j] = 3;
    }
    char buf[256];
    for (size_t i = 0; i < n; i++)
        for (int j = 0; j < nc; j++) {
            cell(&rows[i], &L, j, 1, buf, sizeof buf);
            if (width(buf) > w[j]) w[j] = width(buf);
        }
    fputc('|', f);
    for (int j = 0; j < nc; j++)
        put_cell(f, hdr[j], w[j], 0);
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
            put_cell(f, buf, w[j], j != 0 && num);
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

/* ---- the compact form: a few key metrics, short headers, for a slide ---- */

#define COMPACT_NAME_MAX 24 /* characters of a design's name; longer ones are cut */

static const struct {
    int col;           /* the fixed column (cols[]) */
    const char *label; /* its short header */
    int decimals;
} compact[] = {
    {1, "mass", 1},   {8, "contact", 3}, {10, "sep.", 3},
    {11, "pitch", 1}, {14, "dv", 1},     {16, "margin", 3},
};
#define NCOMPACT (sizeof compact / sizeof compact[0])

/* Compact cell k of row r; 1 for a number. */
static int compact_cell(const sb_compare_row *r, size_t k, char *buf, size_t len)
{
    double v;
    int j = compact[k].col;
    if (!fixed_value(r, j, &v, buf, len)) {
        snprintf(buf, len, "%s",
                 !strcmp(buf, "not reached")  ? "n.r."
                 : !strcmp(buf, "run failed") ? "failed"
                                              : "-");
        return 0;
    }
    snprintf(buf, len, "%.*f%s", compact[k].decimals, v * col_factor(j),
             j == 8 && r->in_contact_at_end ? " (b)" : "");
    return 1;
}

static void write_compact(const sb_compare_row *rows, size_t n, FILE *f)
{
    char hdr[NCOMPACT][48], buf[64], name[4 * COMPACT_NAME_MAX + 1];
    size_t w[NCOMPACT], wn = strlen("design");
    for (size_t k = 0; k < NCOMPACT; k++) {
        sb_quantity q;
        sb_quantity_of(cols[compact[k].col].quantity, NULL, &q);
        snprintf(hdr[k], sizeof hdr[k], q.unit[0] ? "%s [%s]" : "%s", compact[k].label, q.unit);
        w[k] = width(hdr[k]);
    }
    for (size_t i = 0; i < n; i++) {
        size_t ln = width(rows[i].name);
        wn = ln > wn ? (ln < COMPACT_NAME_MAX ? ln : COMPACT_NAME_MAX) : wn;
        for (size_t k = 0; k < NCOMPACT; k++) {
            compact_cell(&rows[i], k, buf, sizeof buf);
            if (width(buf) > w[k]) w[k] = width(buf);
        }
    }
    fputc('|', f);
    put_cell(f, "design", wn, 0);
    for (size_t k = 0; k < NCOMPACT; k++)
        put_cell(f, hdr[k], w[k], 0);
    fprintf(f, "\n|:%.*s-|", (int)wn, "------------------------------");
    for (size_t k = 0; k < NCOMPACT; k++)
        fprintf(f, "-%.*s:|", (int)w[k], "------------------------------");
    fputc('\n', f);
    int any_b = 0;
    for (size_t i = 0; i < n; i++) {
        if (snprintf(name, sizeof name, "%s", rows[i].name) >= (int)sizeof name)
            name[sizeof name - 1] = '\0';     /* cut below to COMPACT_NAME_MAX anyway */
        if (width(name) > COMPACT_NAME_MAX) { /* its first characters, then "..." */
            size_t b = 0;
            for (size_t c = 0; name[b] && c < COMPACT_NAME_MAX - 3; c++)
                do
                    b++;
                while (((unsigned char)name[b] & 0xC0) == 0x80);
            snprintf(name + b, sizeof name - b, "...");
        }
        fputc('|', f);
        put_cell(f, name, wn, 0);
        for (size_t k = 0; k < NCOMPACT; k++) {
            int num = compact_cell(&rows[i], k, buf, sizeof buf);
            put_cell(f, buf, w[k], num);
        }
        fputc('\n', f);
        any_b |= rows[i].ok && rows[i].in_contact_at_end;
    }
    fputs("\nmass: petal; contact: contact time; sep.: separation distance (n.r. not reached);\n"
          "pitch: max pitch; dv: axial velocity lost; margin: launch strength (-: not computed).\n",
          f);
    if (any_b) fputs("(b) still in contact when the run ended: the time so far.\n", f);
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
    else if (fmt == SB_COMPARE_MD_COMPACT)
        write_compact(rows, n, f);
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
