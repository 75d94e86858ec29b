/* testlib.h: a minimal unit-test harness for rattle.
 *
 * Each test file defines cases with TEST(name) { ... }; cases register
 * themselves at load time (a gcc/clang constructor), so adding a file under
 * tests/unit/ is all it takes.  tests/unit/main.c runs them, optionally
 * filtered by a substring given on the command line, and ends with the line
 * "unit: N passed, N failed" counting test CASES (a case fails if any of its
 * checks fails).  Checks never abort the case: every failed check is printed
 * with file, line and the values involved, so one run shows all breakage.
 * A REQUIRE is a precondition of what follows (a pointer, a count to index
 * with): when it fails, the case ends there.
 *
 * A case that starts threads (itself, or through a job, the engine or a
 * view) is declared TEST_THREADS(name) instead of TEST(name).  The
 * ThreadSanitizer tree runs only those (`test_unit --threads`): TSan checks
 * data races, which a single-threaded case cannot have.  The runner counts
 * the threads each case starts (the test binaries are linked with
 * -Wl,--wrap=pthread_create, see main.c), and a TEST case that starts one
 * fails, naming TEST_THREADS, so a threaded case cannot silently stay out of
 * the TSan run.  A TEST_THREADS case that starts none fails too where this
 * machine has more than one core (there the jobs' default is more than one
 * thread), so the flag does not spend TSan time on single-threaded work.
 */
#ifndef RATTLE_TESTLIB_H
#define RATTLE_TESTLIB_H

#include <math.h>
#include <stdio.h>

typedef void (*test_fn)(void);

/* threads: 1 for a TEST_THREADS case */
void test_register(const char *name, test_fn fn, const char *file, int threads);
/* Records a failed check in the running case; returns 0 so it can be used in
 * expressions.  fmt describes the failure. */
int test_fail(const char *file, int line, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* Number of failed checks so far in the running case. */
int test_case_failures(void);

/* TEST_SANITIZED is 1 in a tree built with a sanitizer (ASan, UBSan with
 * ASan, TSan).  There every case runs, but a large randomized comparison
 * draws TEST_SAMPLE(n) = n / 10 cases instead of n: the sanitizer checks
 * memory, undefined behaviour and races on the same code paths, and the full
 * sample, which carries the statistical claim, runs in the plain tree. */
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define TEST_SANITIZED 1
#endif
#endif
#ifndef TEST_SANITIZED
#define TEST_SANITIZED 0
#endif
#define TEST_SAMPLE(n) (TEST_SANITIZED ? ((n) / 10 > 0 ? (n) / 10 : 1) : (n))

/* TEST_TSAN is 1 in the ThreadSanitizer tree.  A threaded case that repeats
 * one threaded path over several sizes or glyph modes runs it once there:
 * the races are the path's, and the repetitions (which check the drawing)
 * run in the plain and ASan trees. */
#if defined(__SANITIZE_THREAD__)
#define TEST_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define TEST_TSAN 1
#endif
#endif
#ifndef TEST_TSAN
#define TEST_TSAN 0
#endif

#define TEST_CASE_(name, threads)                                           \
    static void name(void);                                                 \
    __attribute__((constructor)) static void test_reg_##name(void)          \
    {                                                                       \
        test_register(#name, name, __FILE__, threads);                      \
    }                                                                       \
    static void name(void)
#define TEST(name) TEST_CASE_(name, 0)
#define TEST_THREADS(name) TEST_CASE_(name, 1)

#define CHECK(cond)                                                         \
    ((cond) ? 1 : test_fail(__FILE__, __LINE__, "CHECK(%s)", #cond))

/* Fails and ENDS the running case (returns from the function it is in, so
 * use it in the TEST body) when cond is false.  What the case allocated is
 * not freed then: the case has failed anyway. */
#define REQUIRE(cond)                                                       \
    do {                                                                    \
        if (!(cond)) {                                                      \
            test_fail(__FILE__, __LINE__, "REQUIRE(%s)", #cond);            \
            return;                                                         \
        }                                                                   \
    } while (0)

#define CHECK_MSG(cond, ...)                                                \
    ((cond) ? 1 : test_fail(__FILE__, __LINE__, __VA_ARGS__))

/* |a - b| <= tol, and neither is NaN. */
#define CHECK_NEAR(a, b, tol)                                               \
    do {                                                                    \
        double check_a_ = (a), check_b_ = (b), check_t_ = (tol);            \
        if (!(fabs(check_a_ - check_b_) <= check_t_))                       \
            test_fail(__FILE__, __LINE__,                                   \
                      "CHECK_NEAR(%s, %s, %s): %.17g vs %.17g (diff %.3g)", \
                      #a, #b, #tol, check_a_, check_b_,                     \
                      fabs(check_a_ - check_b_));                           \
    } while (0)

#define CHECK_INT(a, b)                                                     \
    do {                                                                    \
        long long check_a_ = (long long)(a), check_b_ = (long long)(b);     \
        if (check_a_ != check_b_)                                           \
            test_fail(__FILE__, __LINE__, "CHECK_INT(%s, %s): %lld vs %lld",\
                      #a, #b, check_a_, check_b_);                          \
    } while (0)

#endif
