/* Runner for the unit tests registered with TEST() (see testlib.h).
 *
 *   test_unit [--threads] [--shard K/N] [NAME...]
 *     NAME        run only the cases whose name or file contains a NAME
 *     --threads   run only the TEST_THREADS cases (the TSan tree's run)
 *     --shard K/N run only every N-th of the selected cases, from the K-th
 *                 (1 <= K <= N; in the order of file and name): the N shards
 *                 together run each selected case once (make test runs a
 *                 tree's cases as two shards at once)
 *   TEST_TIMES=1  print each case's wall and CPU seconds before its line
 */
#include "testlib.h"

#include <pthread.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

/* Every pthread_create of the test binary goes through here (the link
 * passes -Wl,--wrap=pthread_create, which turns the program's references to
 * pthread_create into __wrap_pthread_create and makes __real_pthread_create
 * the library's, or a sanitizer's, own): the count of threads started. */
int __real_pthread_create(pthread_t *restrict thread, const pthread_attr_t *restrict attr,
                          void *(*fn)(void *), void *restrict arg);
int __wrap_pthread_create(pthread_t *restrict thread, const pthread_attr_t *restrict attr,
                          void *(*fn)(void *), void *restrict arg);

static atomic_int threads_started;

int __wrap_pthread_create(pthread_t *restrict thread, const pthread_attr_t *restrict attr,
                          void *(*fn)(void *), void *restrict arg)
{
    atomic_fetch_add(&threads_started, 1);
    return __real_pthread_create(thread, attr, fn, arg);
}

enum { MAX_TESTS = 1024 };

struct test_case {
    const char *name;
    const char *file;
    test_fn fn;
    int threads;                    /* declared TEST_THREADS */
};

static struct test_case cases[MAX_TESTS];
static int n_cases;
static int current_failures;

void test_register(const char *name, test_fn fn, const char *file, int threads)
{
    if (n_cases == MAX_TESTS) {
        fprintf(stderr, "testlib: more than %d tests\n", MAX_TESTS);
        exit(2);
    }
    cases[n_cases].name = name;
    cases[n_cases].file = file;
    cases[n_cases].fn = fn;
    cases[n_cases].threads = threads;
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

static double seconds(clockid_t clock)
{
    struct timespec t;
    clock_gettime(clock, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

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
    int only_threads = argc > 1 && !strcmp(argv[1], "--threads");
    if (only_threads) {
        argv++;
        argc--;
    }
    int shard = 0, nshards = 1;
    if (argc > 2 && !strcmp(argv[1], "--shard")) {
        char end = 0;
        if (sscanf(argv[2], "%d/%d%c", &shard, &nshards, &end) != 2 || nshards < 1 ||
            shard < 1 || shard > nshards) {
            fprintf(stderr, "test_unit: --shard %s: expected K/N with 1 <= K <= N\n", argv[2]);
            return 2;
        }
        shard--;
        argv += 2;
        argc -= 2;
    }
    int selected = 0;
    /* with one core the jobs' default is one thread: a TEST_THREADS case
     * may then start none */
    int multicore = sysconf(_SC_NPROCESSORS_ONLN) > 1;
    qsort(cases, (size_t)n_cases, sizeof cases[0], cmp_case);
    for (int i = 0; i < n_cases; i++) {
        if (only_threads && !cases[i].threads)
            continue;
        if (argc > 1) {
            int match = 0;
            for (int a = 1; a < argc; a++)
                if (strstr(cases[i].name, argv[a]) || strstr(cases[i].file, argv[a]))
                    match = 1;
            if (!match)
                continue;
        }
        if (selected++ % nshards != shard)
            continue;
        current_failures = 0;
        int threads0 = atomic_load(&threads_started);
        double w0 = seconds(CLOCK_MONOTONIC), c0 = seconds(CLOCK_PROCESS_CPUTIME_ID);
        cases[i].fn();
        double w1 = seconds(CLOCK_MONOTONIC), c1 = seconds(CLOCK_PROCESS_CPUTIME_ID);
        int started = atomic_load(&threads_started) - threads0;
        if (started > 0 && !cases[i].threads)
            test_fail(cases[i].file, 0,
                      "%s started %d thread(s) but is declared TEST, not TEST_THREADS "
                      "(the TSan tree runs only TEST_THREADS cases)",
                      cases[i].name, started);
        if (started == 0 && cases[i].threads && multicore)
            test_fail(cases[i].file, 0,
                      "%s is declared TEST_THREADS but started no thread (declare it TEST)",
                      cases[i].name);
        if (show_times)
            printf("%8.3f s %8.3f cpu ", w1 - w0, c1 - c0);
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
