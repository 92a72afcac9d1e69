/* report_units.c: the unit a design review reads each quantity of the report in (report_impl.h
 * sbi_qty_of): units.h's one table (sb_quantity_of, which campaign.md and the figures read
 * too), and a constraint's name (petal_mass_min_kg, peak_contact_force_N_max@contact) read as
 * its quantity's. Depends on report_impl.h and units.h. */
#include <stdio.h>
#include <string.h>

#include "report/report_impl.h"
#include "sabot/units.h"

static int ends_with(const char *s, size_t n, const char *suffix)
{
    size_t k = strlen(suffix);
    return n > k && !memcmp(s + n - k, suffix, k);
}

/* A constraint's bound word before the unit (petal_mass_min_kg) or at the end
 * (peak_contact_force_N_max): the name of its quantity without it, into buf. */
static void strip_bound(const char *s, size_t n, char *buf, size_t len)
{
    snprintf(buf, len, "%.*s", (int)n, s);
    size_t k = strlen(buf);
    if (ends_with(buf, k, "_min") || ends_with(buf, k, "_max")) {
        buf[k - 4] = '\0';
        return;
    }
    char *p = strstr(buf, "_min_");
    if (!p) p = strstr(buf, "_max_");
    if (p) memmove(p, p + 4, strlen(p + 4) + 1);
}

void sbi_qty_of(const char *name, sbi_qty *q)
{
    sb_quantity k;
    sb_quantity_of(name, NULL, &k);
    if (!k.si_unit[0]) { /* a constraint's bound word may hide the unit: petal_mass_min_kg */
        size_t n = strcspn(name, "@");
        char base[256];
        strip_bound(name, n, base, sizeof base);
        if (name[n]) snprintf(base + strlen(base), sizeof base - strlen(base), "%s", name + n);
        sb_quantity b;
        sb_quantity_of(base, NULL, &b);
        if (b.si_unit[0]) {
            snprintf(k.unit, sizeof k.unit, "%s", b.unit);
            k.factor = b.factor;
        }
    }
    snprintf(q->label, sizeof q->label, "%s", k.label);
    snprintf(q->unit, sizeof q->unit, "%s", k.unit);
    q->factor = k.factor;
}

void sbi_qty_head(const sbi_qty *q, char *buf, size_t n)
{
    if (q->unit[0])
        snprintf(buf, n, "%s [%s]", q->label, q->unit);
    else
        snprintf(buf, n, "%s", q->label);
}
