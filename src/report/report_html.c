/* report_html.c: the HTML pieces of the report (report_impl.h): escaped text, numbers as the
 * tables show them, tables, headings, base64 for the inline figures, ids. Depends on
 * report_impl.h, core/util.h (the escaping) and jansson (the summaries' values). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/util.h"
#include "report/report_impl.h"

void sbi_h_text(FILE *f, const char *s)
{
    sb_xml_text(f, s);
}

void sbi_h_num(FILE *f, double v)
{
    if (!isfinite(v)) {
        fputs("—", f);
        return;
    }
    char buf[64];
    snprintf(buf, sizeof buf, "%.4g", v);
    char *e = strchr(buf, 'e');
    if (!e) {
        /* the minus sign of a number, not a hyphen */
        fputs(buf[0] == '-' ? "&minus;" : "", f);
        fputs(buf[0] == '-' ? buf + 1 : buf, f);
        return;
    }
    *e = '\0';
    int ex = atoi(e + 1);
    fputs(buf[0] == '-' ? "&minus;" : "", f);
    fprintf(f, "%s&thinsp;&times;&thinsp;10<sup>%s%d</sup>", buf[0] == '-' ? buf + 1 : buf,
            ex < 0 ? "&minus;" : "", abs(ex));
}

void sbi_h_table(FILE *f, const char *id, const char *caption, const char *const *heads, int nheads,
                 int num_from)
{
    fputs("<div class=\"tablewrap\"><table", f);
    if (id) {
        fputs(" id=\"", f);
        sbi_h_text(f, id);
        fputs("\"", f);
    }
    fputs(">\n", f);
    if (caption) {
        fputs("<caption>", f);
        sbi_h_text(f, caption);
        fputs("</caption>\n", f);
    }
    fputs("<thead><tr>", f);
    for (int i = 0; i < nheads; i++) {
        fputs(i >= num_from ? "<th class=\"num\">" : "<th>", f);
        sbi_h_text(f, heads[i]);
        fputs("</th>", f);
    }
    fputs("</tr></thead>\n<tbody>\n", f);
}

void sbi_h_table_end(FILE *f)
{
    fputs("</tbody></table></div>\n", f);
}

void sbi_h_td(FILE *f, const char *text)
{
    fputs("<td>", f);
    sbi_h_text(f, text);
    fputs("</td>", f);
}

void sbi_h_td_num(FILE *f, double v)
{
    fputs("<td class=\"num\">", f);
    sbi_h_num(f, v);
    fputs("</td>", f);
}

void sbi_h_heading(FILE *f, int level, const char *id, const char *text)
{
    level = level < 1 ? 1 : level > 6 ? 6 : level;
    fprintf(f, "<h%d", level);
    if (id) {
        fputs(" id=\"", f);
        sbi_h_text(f, id);
        fputs("\"", f);
    }
    fputs(">", f);
    sbi_h_text(f, text);
    fprintf(f, "</h%d>\n", level);
}

void sbi_h_note(FILE *f, const char *text)
{
    fputs("<p class=\"note\">", f);
    sbi_h_text(f, text);
    fputs("</p>\n", f);
}

void sbi_h_base64(FILE *f, const unsigned char *p, size_t n)
{
    static const char tab[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    size_t i = 0;
    for (; i + 2 < n; i += 3) {
        unsigned v = (unsigned)p[i] << 16 | (unsigned)p[i + 1] << 8 | p[i + 2];
        fputc(tab[v >> 18], f);
        fputc(tab[(v >> 12) & 63], f);
        fputc(tab[(v >> 6) & 63], f);
        fputc(tab[v & 63], f);
    }
    if (i < n) {
        unsigned v = (unsigned)p[i] << 16 | (i + 1 < n ? (unsigned)p[i + 1] << 8 : 0U);
        fputc(tab[v >> 18], f);
        fputc(tab[(v >> 12) & 63], f);
        fputc(i + 1 < n ? tab[(v >> 6) & 63] : '=', f);
        fputc('=', f);
    }
}

void sbi_h_id(char *dst, size_t n, const char *prefix, const char *name)
{
    snprintf(dst, n, "%s%s%s", prefix ? prefix : "", prefix && prefix[0] ? "-" : "", name);
    for (char *p = dst; *p; p++)
        if (!((*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') || (*p >= '0' && *p <= '9') ||
              *p == '-' || *p == '_'))
            *p = '-';
}

double sbi_jnum(const json_t *o, const char *key)
{
    const json_t *v = o ? json_object_get(o, key) : NULL;
    return json_is_number(v) ? json_number_value(v) : NAN;
}

const char *sbi_jstr(const json_t *o, const char *key)
{
    const json_t *v = o ? json_object_get(o, key) : NULL;
    return json_is_string(v) ? json_string_value(v) : "";
}
