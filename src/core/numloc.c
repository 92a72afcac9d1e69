/* numloc.c: a thread's numbers in the C locale for the length of a call (numloc.h).
 * Depends on numloc.h, POSIX 2008 locales, <langinfo.h>. */
#include "core/numloc.h"

#include <langinfo.h>
#include <string.h>

void sbi_numloc_enter(sbi_numloc *l)
{
    l->prev = (locale_t)0;
    l->own = (locale_t)0;
    const char *point = nl_langinfo(RADIXCHAR), *sep = nl_langinfo(THOUSEP);
    if (point && strcmp(point, ".") == 0 && (!sep || !*sep)) return; /* already C-like */
    locale_t base = duplocale(uselocale((locale_t)0));
    if (base == (locale_t)0) return;
    locale_t own = newlocale(LC_NUMERIC_MASK, "C", base); /* consumes base on success */
    if (own == (locale_t)0) {
        freelocale(base);
        return;
    }
    l->own = own;
    l->prev = uselocale(own);
}

void sbi_numloc_leave(sbi_numloc *l)
{
    if (l->own == (locale_t)0) return;
    uselocale(l->prev);
    freelocale(l->own);
    l->own = (locale_t)0;
}
