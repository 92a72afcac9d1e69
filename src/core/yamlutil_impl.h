/* yamlutil_impl.h: what the two files of the YAML layer share beyond yamlutil.h: the length of
 * a dotted field name and the helpers that build the words of a message. Not installed: only
 * src/core/yamlutil.c, src/core/yaml_get.c and the key-table engine's values
 * (src/core/keytable_value.c) include it.
 * Depends on yamlutil.h. */
#ifndef SB_CORE_YAMLUTIL_IMPL_H
#define SB_CORE_YAMLUTIL_IMPL_H

#include <stddef.h>

#include "core/yamlutil.h"

/* Longest dotted field name built for a message. */
#define SB_FIELD_MAX 256

/* ctx.key, or key alone when ctx is empty. */
void sbi_yutil_join_field(char *buf, size_t len, const char *ctx, const char *key);
/* "a, b, c" into buf (words NULL-terminated; cut at a whole word when buf is full). */
void sbi_yutil_list_words(char *buf, size_t len, const char *const *words);

#endif
