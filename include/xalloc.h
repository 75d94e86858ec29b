/* xalloc: the one checked allocation wrapper (STYLE.md habit 10).
 *
 * xmalloc/xcalloc/xrealloc never return NULL: a failed or zero-size request
 * is a fatal error.  Before exiting (status 70) they call the hook installed
 * with xalloc_set_fatal_hook, so the explorer can restore the terminal first,
 * then print one line on stderr.  xstrdup copies a string the same way.
 * Thread-safe: the hook is set once at start-up, before threads exist.
 */
#ifndef RATTLE_XALLOC_H
#define RATTLE_XALLOC_H

#include <stddef.h>

void *xmalloc(size_t size);
void *xcalloc(size_t count, size_t size);
void *xrealloc(void *ptr, size_t size);
char *xstrdup(const char *s);

/* hook: called once, before the fatal message, on the failing thread. */
void xalloc_set_fatal_hook(void (*hook)(void));

/* Prints "rattle: <msg>" on stderr after calling the fatal hook, exits 70. */
void xfatal(const char *msg) __attribute__((noreturn));

#endif
