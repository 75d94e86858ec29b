/* benchlib.h: benchmark registration for `make bench` (figures, not tests).
 * BENCH(name) { ... } registers a benchmark; tests/bench/main.c runs them
 * (all, or those whose name contains an argument) in file order.  Each
 * prints its own figures with bench_report.  Helpers: bench_now() in
 * seconds, bench_median() of an array (sorts it). */
#ifndef RATTLE_BENCHLIB_H
#define RATTLE_BENCHLIB_H

typedef void (*bench_fn)(void);
void bench_register(const char *name, bench_fn fn, const char *file);
double bench_now(void);
double bench_median(double *x, int n);
/* prints "  name: value unit   (note)" */
void bench_report(const char *name, double value, const char *unit, const char *note);

#define BENCH(name)                                                          \
    static void name(void);                                                  \
    __attribute__((constructor)) static void bench_reg_##name(void)          \
    {                                                                        \
        bench_register(#name, name, __FILE__);                               \
    }                                                                        \
    static void name(void)

#endif
