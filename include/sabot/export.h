/* export.h: SB_API, the mark of every function of the library's public interface. The
 * libraries are compiled with hidden visibility (-fvisibility=hidden), so a shared library
 * exports the functions declared with SB_API in include/sabot/ and nothing else
 * (scripts/check-symbols.sh lists what escapes); in a static build the mark changes nothing.
 * Depends on nothing.
 * Arguments: the rule status.h states for every header (no NULL pointer unless allowed; err
 * NULL or errlen 0 not written, errlen 1 the NUL only; NaN numbers refused; C-locale numbers). */
#ifndef SB_EXPORT_H
#define SB_EXPORT_H

#if defined(__GNUC__) || defined(__clang__)
#define SB_API __attribute__((visibility("default")))
#else
#define SB_API
#endif

#endif
