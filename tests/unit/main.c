/* Runner for the unit tests registered with TEST() (see testlib.h). */
#include "testlib.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

enum { MAX_TESTS = 1024 };

struct test_case {
    const char *name;
    const char *file;
    test_fn fn;
};

static struct test_case cases[MAX_TESTS];
static int n_cases;
static int current_failures;

void test_register(const char *name, test_fn fn, const char *file)
{
    if (n_cases == MAX_TESTS) {
        fprintf(stderr, "testlib: more than %d tests\n", MAX_TESTS);
        exit(2);
    }
    cases[n_cases].name = name;
    cases[n_cases].file = file;
    cases[n_cases].fn = fn;
    n_cases++;
}

int test_fail(const char *file, int line, const char *fmt, ...)
{
    va_list ap;
    fprintf(stdout, "    %s:%d: ", file, line);
    va_start(ap, fmt);
    vfprintf(stdout, fmt, ap);
    va_end(ap);
    fputc('\n', stdout);
    current_failures++;
    return 0;
}

int test_case_failures(void) { return current_failures; }

static int cmp_case(const void *a, const void *b)
{
    const struct test_case *x = a, *y = b;
    int c = strcmp(x->file, y->file);
    return c ? c : strcmp(x->name, y->name);
}

int main(int argc, char **argv)
{
    int passed = 0, failed = 0;
    const char *times = getenv("TEST_TIMES");
    int show_times = times && *times && strcmp(times, "0") != 0;
    qsort(cases, (size_t)n_cases, sizeof cases[0], cmp_case);
    for (int i = 0; i < n_cases; i++) {
        if (argc > 1) {
            int match = 0;
            for (int a = 1; a < argc; a++)
                if (strstr(cases[i].name, argv[a]) || strstr(cases[i].file, argv[a]))
                    match = 1;
            if (!match)
                continue;
        }
        current_failures = 0;
        struct timespec t0, t1;
        clock_gettime(CLOCK_MONOTONIC, &t0);
        cases[i].fn();
        clock_gettime(CLOCK_MONOTONIC, &t1);
        if (show_times)
            printf("%8.3f s ", (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec));
        if (current_failures) {
            printf("FAIL %s (%s)\n", cases[i].name, cases[i].file);
            failed++;
        } else {
            printf("ok   %s\n", cases[i].name);
            passed++;
        }
        fflush(stdout);
    }
    printf("unit: %d passed, %d failed\n", passed, failed);
    return failed ? 1 : 0;
}
