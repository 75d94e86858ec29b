/* xalloc.c: checked allocation; see include/xalloc.h. */
#include "xalloc.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void (*fatal_hook)(void);

void xalloc_set_fatal_hook(void (*hook)(void)) { fatal_hook = hook; }

void xfatal(const char *msg)
{
    if (fatal_hook)
        fatal_hook();
    fprintf(stderr, "rattle: %s\n", msg);
    exit(70);
}

void *xmalloc(size_t size)
{
    if (size == 0)
        xfatal("internal error: zero-size allocation");
    void *p = malloc(size);
    if (!p)
        xfatal("out of memory");
    return p;
}

void *xcalloc(size_t count, size_t size)
{
    if (count == 0 || size == 0)
        xfatal("internal error: zero-size allocation");
    if (count > SIZE_MAX / size)
        xfatal("out of memory (allocation size overflows)");
    void *p = calloc(count, size);
    if (!p)
        xfatal("out of memory");
    return p;
}

void *xrealloc(void *ptr, size_t size)
{
    if (size == 0)
        xfatal("internal error: zero-size allocation");
    void *p = realloc(ptr, size);
    if (!p)
        xfatal("out of memory");
    return p;
}

char *xstrdup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *p = xmalloc(n);
    memcpy(p, s, n);
    return p;
}
