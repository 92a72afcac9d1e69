/* plot_design.c: the petal's meridian section drawn to scale on the projectile (plot.h
 * sb_plot_design): the faces of sb_petal_build() coloured by kind, the cavity as
 * r = r_p + d(xi), the web under a bore-rider ring, the projectile surface at r_p, the bore at
 * R_b, the CG and the heel; and, for a design with a launch section, the launch loads
 * (out_dir/launch): the axial stress along the petal at peak base pressure, the allowed stress,
 * the grooves, the zone the wall check leaves out and the governing station (launch.h).
 * Depends on geometry.h, launch.h, units.h. */
#include "sabot/plot.h"

#include <math.h>
#include <plplot.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/fsutil.h"
#include "sabot/geometry.h"
#include "sabot/launch.h"
#include "sabot/units.h"
#include "core/numloc.h"

#define M_TO_MM 1e3
#define FIG_W 1000
#define FIG_H 600
#define LEGEND_COLUMNS 2
#define XLABEL_SPACE 0.09 /* page fraction under the axis for the tick and axis labels */
#define FACE_WIDTH 3.0
#define CAVITY_POINTS 97

/* Colours of the face kinds (colour map 0 indices beyond the run colours). */
enum {
    COL_SOLID = SB_COL_SCRATCH, /* petal material */
    COL_PROJ,                   /* projectile */
    COL_WEB,                    /* web under the ring */
};

static const struct {
    const char *name;
    int colour;
} face_style[] = {
    [SB_FACE_CHAMBER] = {"chamber face (stagnation pressure)", SB_COL_RUN + 1},
    [SB_FACE_EXPOSED] = {"exposed face (inclination to the wind)", SB_COL_RUN + 0},
    [SB_FACE_WINDWARD] = {"windward inner face (gap flow)", SB_COL_RUN + 2},
    [SB_FACE_VENTED] = {"vented face (p_inf)", SB_COL_RUN + 4},
    [SB_FACE_CAVITY] = {"cavity d = h sin(πs/l)", SB_COL_RUN + 3},
};
#define NKINDS ((int)(sizeof face_style / sizeof face_style[0]))

typedef struct design_fig {
    const sb_design *d;
    const sb_petal *p;
} design_fig;

/* Over 80 lines: one drawing sequence (faces, cavity, web, labels, dimensions) on one set of
 * PLplot state; each step is a few calls and reads top to bottom. */
static void draw_design(sb_fig *f, void *vctx)
{
    const design_fig *c = vctx;
    const sb_design *d = c->d;
    const sb_petal *p = c->p;
    const sb_geometry *g = &d->geom;
    double r_p = g->r_p * M_TO_MM, R_b = g->R_b * M_TO_MM, L = g->L * M_TO_MM;

    plscol0(COL_SOLID, 214, 226, 240);
    plscol0(COL_PROJ, 200, 200, 200);
    plscol0a(COL_WEB, 214, 226, 240, 0.6);

    int has_kind[NKINDS] = {0};
    for (int i = 0; i < p->nfaces; i++)
        if ((int)p->faces[i].kind >= 0 && (int)p->faces[i].kind < NKINDS)
            has_kind[p->faces[i].kind] = 1;
    int web = g->leading_edge == SB_LE_RING && g->xi_ls > 0.0 && g->web_fraction > 0.0;

    sb_legend lg;
    sb_legend_init(&lg);
    for (int k = 0; k < NKINDS; k++)
        if (has_kind[k])
            sb_legend_line(&lg, face_style[k].name, face_style[k].colour, 1, FACE_WIDTH);
    sb_legend_box(&lg, "petal section", COL_SOLID);
    char webtext[96];
    if (web) {
        char frac[32];
        sb_plot_format(frac, sizeof frac, g->web_fraction, 2);
        snprintf(webtext, sizeof webtext, "web (%s of the volume it spans)", frac);
        sb_legend_box(&lg, webtext, COL_WEB);
    }
    sb_legend_box(&lg, "projectile", COL_PROJ);
    sb_legend_line(&lg, "projectile surface r_p", SB_COL_FG, 1, 1.5);
    sb_legend_line(&lg, "bore R_b", SB_COL_FG, 2, 1.0);
    sb_legend_symbol(&lg, "centre of gravity (CG)", SB_COL_FG, "●", 0.8);
    sb_legend_symbol(&lg, "heel (contact point)", SB_COL_RUN + 1, "▲", 0.8);

    /* window: the petal with a margin, the projectile from its axis up */
    double x0 = -0.08 * L, x1 = 1.08 * L, y0 = 0.0, y1 = R_b + 0.25 * (R_b - r_p) + 1.0;
    /* the section on top, the legend in two columns below the x-axis label */
    double bottom = 0.04 + sb_legend_height_frac(&lg, LEGEND_COLUMNS) + XLABEL_SPACE;
    plvpas(0.09, 0.97, bottom, 0.86, (y1 - y0) / (x1 - x0));
    plwind(x0, x1, y0, y1);

    /* projectile below r_p */
    PLFLT px[4] = {x0, x1, x1, x0}, py[4] = {y0, y0, r_p, r_p};
    plcol0(COL_PROJ);
    plfill(4, px, py);
    /* the petal's solid, less the cavity */
    PLFLT vx[SB_MAX_VERTS + CAVITY_POINTS], vy[SB_MAX_VERTS + CAVITY_POINTS];
    int nv = 0;
    for (int i = 0; i < p->nverts; i++) {
        vx[nv] = p->vxi[i] * M_TO_MM;
        vy[nv++] = p->vr[i] * M_TO_MM;
    }
    plcol0(COL_SOLID);
    plfill(nv, vx, vy);
    if (web) {
        double a = g->xi_ls * M_TO_MM, rs = g->r_s * M_TO_MM;
        PLFLT wx[4] = {0.0, a, a, 0.0}, wy[4] = {r_p, r_p, rs, rs};
        plcol0(COL_WEB);
        plfill(4, wx, wy);
        plcol0(SB_COL_GREY);
        plpsty(3);
        plfill(4, wx, wy);
        plpsty(0);
    }
    if (p->has_cavity) { /* the cavity is not material: paint it as background */
        PLFLT cx[CAVITY_POINTS], cy[CAVITY_POINTS];
        for (int i = 0; i < CAVITY_POINTS; i++) {
            double xi = p->xi_c + p->cav_l * i / (CAVITY_POINTS - 1);
            cx[i] = xi * M_TO_MM;
            cy[i] = (g->r_p + sb_cavity_depth(p, xi)) * M_TO_MM;
        }
        plcol0(SB_COL_BG);
        plfill(CAVITY_POINTS, cx, cy);
    }

    sb_fig_axes(f);
    /* projectile surface and bore */
    PLFLT lx[2] = {x0, x1}, ly[2] = {r_p, r_p};
    plcol0(SB_COL_FG);
    plwidth(1.5);
    plline(2, lx, ly);
    ly[0] = ly[1] = R_b;
    pllsty(2);
    plwidth(1.0);
    plline(2, lx, ly);
    pllsty(1);

    /* faces by kind, with their labels at their midpoints (outside the section) */
    plwidth(FACE_WIDTH);
    for (int i = 0; i < p->nfaces; i++) {
        const sb_face *fc = &p->faces[i];
        int k = (int)fc->kind;
        plcol0(k >= 0 && k < NKINDS ? face_style[k].colour : SB_COL_FG);
        if (fc->kind == SB_FACE_CAVITY) {
            PLFLT cx[CAVITY_POINTS], cy[CAVITY_POINTS];
            for (int j = 0; j < CAVITY_POINTS; j++) {
                double xi = fc->xi1 + (fc->xi2 - fc->xi1) * j / (CAVITY_POINTS - 1);
                cx[j] = xi * M_TO_MM;
                cy[j] = (g->r_p + sb_cavity_depth(p, xi)) * M_TO_MM;
            }
            plline(CAVITY_POINTS, cx, cy);
        } else {
            PLFLT fx[2] = {fc->xi1 * M_TO_MM, fc->xi2 * M_TO_MM};
            PLFLT fy[2] = {fc->r1 * M_TO_MM, fc->r2 * M_TO_MM};
            plline(2, fx, fy);
        }
    }
    plwidth(1.0);

    /* CG and heel */
    PLFLT cgx = p->mp.xi_cg * M_TO_MM, cgy = p->mp.r_cg * M_TO_MM;
    plcol0(SB_COL_FG);
    sb_fig_char(1.3);
    plstring(1, &cgx, &cgy, "●");
    sb_fig_char(0.9);
    char text[160];
    snprintf(text, sizeof text, "  CG (%.2f, %.2f) mm", cgx, cgy);
    plptex(cgx, cgy, 1.0, 0.0, 0.0, text);
    sb_fig_note(f, text + 2);
    PLFLT hx = p->pt_xi[SB_POINT_HEEL] * M_TO_MM, hy = p->pt_r[SB_POINT_HEEL] * M_TO_MM;
    plcol0(SB_COL_RUN + 1);
    sb_fig_char(1.3);
    plstring(1, &hx, &hy, "▲");
    sb_fig_char(0.9);
    plcol0(SB_COL_FG);
    plptex(hx, hy - 0.09 * (R_b - 0.0), 1.0, 0.0, 0.5, "heel");
    sb_fig_note(f, "heel");
    plptex(0.5 * (x0 + x1), 0.45 * r_p, 1.0, 0.0, 0.5, "projectile");
    sb_fig_char(1.0);

    char name[SB_NAME_MAX + 64], sub[320];
    snprintf(name, sizeof name, "Petal section of %s, to scale", d->name[0] ? d->name : "design");
    sb_fig_label(f, "ξ, rearward from the leading edge (mm)", "r, radius (mm)", "");
    char esc[700];
    sb_plot_escape(esc, sizeof esc, name);
    sb_fig_char(1.15);
    plmtex("t", 2.4, 0.5, 0.5, esc);
    sb_fig_char(1.0);
    snprintf(f->title, sizeof f->title, "%s", name);
    /* in the units of every figure (plot_quantity.c), plain numbers: "mass 1100 g" */
    sb_plot_quantity qm, qi, ql;
    sb_plot_quantity_of("mass_kg", NULL, &qm);
    sb_plot_quantity_of("Iyy_kg_m2", NULL, &qi);
    sb_plot_quantity_of("r_cg_m", NULL, &ql);
    char tm[48], ti[48], tr[48], tb[48], tl[48];
    sb_plot_quantity_text(&qm, p->mp.mass, 3, tm, sizeof tm);
    sb_plot_quantity_text(&qi, p->mp.Iyy, 3, ti, sizeof ti);
    sb_plot_quantity_text(&ql, g->r_p, 3, tr, sizeof tr);
    sb_plot_quantity_text(&ql, g->R_b, 3, tb, sizeof tb);
    sb_plot_quantity_text(&ql, g->L, 3, tl, sizeof tl);
    snprintf(sub, sizeof sub, "mass %s, I_yy %s, r_p %s, R_b %s, L %s", tm, ti, tr, tb, tl);
    sb_plot_escape(esc, sizeof esc, sub);
    plmtex("t", 0.9, 0.5, 0.5, esc);
    sb_fig_note(f, sub);
    sb_legend_draw_below(f, &lg, LEGEND_COLUMNS);
}

/* ---- the launch loads: axial stress along the petal ---- */

typedef struct launch_fig {
    const sb_design *d;
    const sb_launch_in *in;
    const sb_launch_out *lo;
} launch_fig;

/* A band over [a, b] of the x axis, the full height of the window, in colour col. */
static void band(double a, double b, double y0, double y1, int col)
{
    PLFLT bx[4] = {a, b, b, a}, by[4] = {y0, y0, y1, y1};
    plcol0(col);
    plfill(4, bx, by);
}

/* Over 80 lines: one figure's drawing sequence (window, bands, curve, limits, marks, labels),
 * each step a few calls, read top to bottom. */
static void draw_launch(sb_fig *f, void *vctx)
{
    const launch_fig *c = vctx;
    const sb_launch_in *in = c->in;
    const sb_launch_out *lo = c->lo;
    const int n = SB_LAUNCH_NSTATIONS;
    PLFLT x[SB_LAUNCH_NSTATIONS], y[SB_LAUNCH_NSTATIONS];
    double ymax = in->sigma_y / in->SF * SB_MPA_PER_PA, ymin = 0.0;
    for (int k = 0; k < n; k++) {
        x[k] = lo->xi[k] * M_TO_MM;
        y[k] = lo->sigma[k] * SB_MPA_PER_PA;
        ymax = fmax(ymax, y[k]);
        ymin = fmin(ymin, y[k]);
    }
    double L = lo->xi[n - 1] * M_TO_MM, x0 = -0.03 * L, x1 = 1.03 * L;
    double y0 = ymin - 0.05 * (ymax - ymin), y1 = 1.12 * ymax;
    plscol0(COL_SOLID, 214, 226, 240);
    plscol0a(COL_WEB, 200, 200, 200, 0.5);

    sb_legend lg;
    sb_legend_init(&lg);
    sb_legend_line(&lg, "axial stress σ = N/A (compression > 0)", SB_COL_RUN + 0, 1, 2.0);
    sb_legend_line(&lg, "allowed σ_y / SF", SB_COL_RUN + 1, 2, 1.5);
    sb_legend_box(&lg, "grooves carrying the drive", COL_SOLID);
    sb_legend_box(&lg, "rear-face load introduction (not checked)", COL_WEB);
    sb_legend_symbol(&lg, "largest |σ| of the wall check", SB_COL_RUN + 2, "●", 0.9);
    sb_legend_line(&lg, "governing station", SB_COL_FG, 3, 1.0);
    double bottom = 0.04 + sb_legend_height_frac(&lg, LEGEND_COLUMNS) + XLABEL_SPACE;
    plvpor(0.09, 0.97, bottom, 0.8);
    plwind(x0, x1, y0, y1);

    /* the grooves (the cavity's part has no contact) and the zone the check leaves out */
    double g0 = in->xi_g0 * M_TO_MM, g1 = in->xi_g1 * M_TO_MM;
    const sb_geometry *g = &c->d->geom;
    if (g->has_cavity && g->cav_h > 0.0) {
        double c0 = fmax(g0, g->xi_c * M_TO_MM), c1 = fmin(g1, (g->xi_c + g->cav_l) * M_TO_MM);
        if (c0 > g0) band(g0, c0, y0, y1, COL_SOLID);
        if (c1 < g1) band(fmax(c1, g0), g1, y0, y1, COL_SOLID);
        if (!(c1 > c0)) band(g0, g1, y0, y1, COL_SOLID);
    } else {
        band(g0, g1, y0, y1, COL_SOLID);
    }
    band(lo->xi_check_end * M_TO_MM, L, y0, y1, COL_WEB);
    sb_fig_axes(f);

    /* the stress, the allowed stress and zero */
    plcol0(SB_COL_RUN + 0);
    plwidth(2.0);
    plline(n, x, y);
    PLFLT lx[2] = {x0, x1}, ly[2] = {in->sigma_y / in->SF * SB_MPA_PER_PA, 0.0};
    ly[1] = ly[0];
    plcol0(SB_COL_RUN + 1);
    pllsty(2);
    plwidth(1.5);
    plline(2, lx, ly);
    pllsty(1);
    plwidth(1.0);

    /* the wall check's largest stress and the governing station */
    PLFLT wx = lo->xi_wall * M_TO_MM, wy = lo->sigma_max * SB_MPA_PER_PA;
    plcol0(SB_COL_RUN + 2);
    sb_fig_char(1.3);
    plstring(1, &wx, &wy, "●");
    sb_fig_char(0.85);
    char text[256];
    snprintf(text, sizeof text, "|σ| max %.0f MPa at %.2f mm  ", wy, wx);
    plcol0(SB_COL_FG);
    plptex(wx, wy, 1.0, 0.0, 1.0, text);
    sb_fig_note(f, text);
    PLFLT gx[2] = {lo->xi_governing * M_TO_MM, lo->xi_governing * M_TO_MM}, gy[2] = {y0, y1};
    pllsty(3);
    plline(2, gx, gy);
    pllsty(1);
    snprintf(text, sizeof text, " %s governs: margin %.3f",
             lo->governing == SB_LAUNCH_GROOVE_SHEAR ? "groove shear" : "wall stress",
             lo->strength_margin);
    plptex(gx[0], y0 + 0.93 * (y1 - y0), 1.0, 0.0, 0.0, text);
    sb_fig_note(f, text + 1);
    sb_fig_char(1.0);

    char name[SB_NAME_MAX + 64], sub[320], esc[400];
    snprintf(name, sizeof name, "Launch loads of %s at peak base pressure",
             c->d->name[0] ? c->d->name : "design");
    sb_fig_label(f, "ξ, rearward from the leading edge (mm)", "axial stress (MPa)", "");
    sb_plot_escape(esc, sizeof esc, name);
    sb_fig_char(1.15);
    plmtex("t", 4.2, 0.5, 0.5, esc);
    sb_fig_char(0.9);
    sb_plot_quantity qm;
    sb_plot_quantity_of("mass_kg", NULL, &qm);
    char dart[48], sf[32];
    sb_plot_quantity_text(&qm, in->m_d, 3, dart, sizeof dart);
    sb_plot_format(sf, sizeof sf, in->SF, 3);
    snprintf(sub, sizeof sub,
             "p_b %.0f MPa, dart %s, %d petals: setback %.0f km/s² (%.0f × g); σ_y %.0f MPa, "
             "SF %s",
             in->p_b * SB_MPA_PER_PA, dart, in->n, lo->a * 1e-3, lo->a_g,
             in->sigma_y * SB_MPA_PER_PA, sf);
    sb_plot_escape(esc, sizeof esc, sub);
    plmtex("t", 2.5, 0.5, 0.5, esc);
    sb_fig_note(f, sub);
    snprintf(sub, sizeof sub,
             "grooves %.1f mm (f_e %.2g): τ %.0f MPa, allowed %.0f MPa, margin %.3f; wall "
             "margin %.3f",
             lo->l_g * M_TO_MM, in->f_e, lo->tau * SB_MPA_PER_PA,
             in->sigma_y / (sqrt(3.0) * in->SF) * SB_MPA_PER_PA, lo->groove_shear_margin,
             lo->wall_stress_margin);
    sb_plot_escape(esc, sizeof esc, sub);
    plmtex("t", 1.0, 0.5, 0.5, esc);
    sb_fig_note(f, sub);
    sb_fig_char(1.0);
    sb_legend_draw_below(f, &lg, LEGEND_COLUMNS);
}

/* The launch figure of d on its built petal p, when d has a launch section. */
static int render_launch(sb_figset *fs, const sb_design *d, const sb_petal *p, const char *base,
                         char *err, size_t errlen)
{
    char name[SB_NAME_MAX + 16];
    snprintf(name, sizeof name, "%s-launch", base);
    if (!d->launch.has_launch) return SB_OK;
    sb_launch_in in;
    sb_launch_out *lo = malloc(sizeof *lo);
    if (!lo) return sb_fail(err, errlen, SB_ERR_NOMEM, "out of memory");
    sb_launch_from_design(d, p, &in);
    char msg[512];
    int st = sb_launch_check(p, &in, lo, msg, sizeof msg);
    if (st != SB_OK)
        st = sb_fail(err, errlen, st, "%s: %s", d->source[0] ? d->source : d->name, msg);
    launch_fig c = {d, &in, lo};
    if (st == SB_OK) st = sb_figset_render(fs, name, FIG_W, FIG_H, draw_launch, &c, err, errlen);
    free(lo);
    return st;
}

void sb_plot_design_basename(const sb_design *d, char *buf, size_t n)
{
    if (n == 0) return;
    const char *name = d->name[0] ? d->name : "design";
    size_t k = 0;
    for (; name[k] && k + 1 < n; k++) {
        char ch = name[k];
        int keep = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                   (ch >= '0' && ch <= '9') || ch == '-' || ch == '_' || (ch == '.' && k > 0);
        buf[k] = keep ? ch : '_';
    }
    buf[k] = '\0';
}

static int plot_design_in_c(const sb_design *d, const char *out_dir, int formats, char *err,
                            size_t errlen)
{
    sb_petal p;
    char msg[512];
    int st = sb_petal_build(d, &p, msg, sizeof msg);
    if (st != SB_OK)
        return sb_fail(err, errlen, SB_ERR_INPUT, "%s: %s", d->source[0] ? d->source : d->name,
                       msg);
    if ((st = sb_mkdir_p(out_dir, err, errlen)) != SB_OK) return st;
    design_fig c = {d, &p};
    sb_figset fs;
    sb_figset_init(&fs, out_dir, formats);
    char base[SB_NAME_MAX], name[SB_NAME_MAX + 16];
    sb_plot_design_basename(d, base, sizeof base);
    snprintf(name, sizeof name, "%s-design", base);
    st = sb_figset_render(&fs, name, FIG_W, FIG_H, draw_design, &c, err, errlen);
    if (st == SB_OK) st = render_launch(&fs, d, &p, base, err, errlen);
    if (st == SB_OK) st = sb_figset_commit(&fs, err, errlen);
    if (st != SB_OK) sb_figset_abort(&fs);
    return st;
}

int sb_plot_design(const sb_design *d, const char *out_dir, int formats, char *err, size_t errlen)
{
    SBI_IN_C_NUMBERS(int, plot_design_in_c(d, out_dir, formats, err, errlen));
}
