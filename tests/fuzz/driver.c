/* driver.c: a bounded random-mutation run of a fuzz target (fuzz.h), for
 * builds without libFuzzer and for `make test`:
 *
 *     fuzz_tile [-t SECONDS] [-n RUNS] [-s SEED] [FILE...]
 *
 * Inputs: the target's fuzz_seeds and the FILEs given; each run picks one,
 * applies 1..8 random mutations (bit flips, byte insertions and deletions,
 * chunk copies, a number-like token replaced by a hostile one: huge, tiny,
 * negative, NaN, with blanks, past 2^32 or 2^63 ...) and calls the target.
 * A bug shows as a sanitizer report or abort (non-zero exit).  Deterministic
 * for a seed; prints the number of runs.  Not a coverage-guided fuzzer:
 * libFuzzer (tests/fuzz/README in the Makefile: make fuzz-libfuzzer) is. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fuzz.h"

#define MAX_INPUT 65536
#define MAX_SEEDS 64

static uint64_t rng_state = 0x9e3779b97f4a7c15ull;

static uint64_t rnd(void) /* splitmix64 */
{
    uint64_t z = (rng_state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

static size_t below(size_t n) { return n ? (size_t)(rnd() % n) : 0; }

static const char *const hostile[] = {
    "4294967296", "-1", "1e300", "-1e300", "1e-999", "nan", "inf", "-0", "0x1p3",
    "99999999999999999999", "9223372036854775808", "-9223372036854775809", " 1", "1 ",
    "2147483648", "1.5", "", "A", "AA", "\"", "\x1b[31m", "\x07", ",", ":", "\n", " ",
    "-4", "-5", "16", "127", "-128", "20000", "20001", "0", "1e9", "A\",\"x\":{\"y",
};

/* Mutates buf[0..*len) in place (capacity MAX_INPUT). */
static void mutate(unsigned char *buf, size_t *len)
{
    int k = 1 + (int)below(8);
    for (int i = 0; i < k; i++) {
        size_t n = *len;
        switch (below(6)) {
        case 0: /* flip a bit */
            if (n)
                buf[below(n)] ^= (unsigned char)(1u << below(8));
            break;
        case 1: /* insert a byte */
            if (n < MAX_INPUT) {
                size_t at = below(n + 1);
                memmove(buf + at + 1, buf + at, n - at);
                buf[at] = (unsigned char)rnd();
                (*len)++;
            }
            break;
        case 2: /* delete a range */
            if (n) {
                size_t at = below(n), m = 1 + below(n - at < 16 ? n - at : 16);
                memmove(buf + at, buf + at + m, n - at - m);
                *len -= m;
            }
            break;
        case 3: /* copy a chunk elsewhere */
            if (n) {
                size_t from = below(n), m = 1 + below(n - from < 64 ? n - from : 64);
                size_t at = below(n + 1);
                if (n + m <= MAX_INPUT) {
                    unsigned char tmp[64];
                    memcpy(tmp, buf + from, m);
                    memmove(buf + at + m, buf + at, n - at);
                    memcpy(buf + at, tmp, m);
                    *len += m;
                }
            }
            break;
        default: { /* replace a token (a run of non-blanks) by a hostile one */
            if (!n)
                break;
            size_t at = below(n);
            while (at > 0 && buf[at - 1] != ' ' && buf[at - 1] != '\n' && buf[at - 1] != ':')
                at--;
            size_t end = at;
            while (end < n && buf[end] != ' ' && buf[end] != '\n' && buf[end] != ':')
                end++;
            const char *h = hostile[below(sizeof hostile / sizeof hostile[0])];
            size_t hl = strlen(h);
            if (n - (end - at) + hl > MAX_INPUT)
                break;
            memmove(buf + at + hl, buf + end, n - end);
            memcpy(buf + at, h, hl);
            *len = n - (end - at) + hl;
            break;
        }
        }
    }
}

static unsigned char *read_file(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return 0;
    unsigned char *b = malloc(MAX_INPUT);
    *len = b ? fread(b, 1, MAX_INPUT, f) : 0;
    fclose(f);
    return b;
}

int main(int argc, char **argv)
{
    double seconds = 3;
    long long runs = -1;
    const unsigned char *seed_data[MAX_SEEDS];
    size_t seed_len[MAX_SEEDS];
    int nseeds = 0, nbuilt = 0;
    unsigned char *owned[MAX_SEEDS];
    for (int i = 0; fuzz_seeds[i] && nseeds < MAX_SEEDS; i++) {
        seed_data[nseeds] = (const unsigned char *)fuzz_seeds[i];
        seed_len[nseeds++] = strlen(fuzz_seeds[i]);
    }
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-t") && i + 1 < argc)
            seconds = atof(argv[++i]);
        else if (!strcmp(argv[i], "-n") && i + 1 < argc)
            runs = atoll(argv[++i]);
        else if (!strcmp(argv[i], "-s") && i + 1 < argc)
            rng_state ^= strtoull(argv[++i], 0, 10) * 0x2545f4914f6cdd1dull;
        else if (nseeds < MAX_SEEDS) {
            size_t len;
            unsigned char *b = read_file(argv[i], &len);
            if (!b) {
                fprintf(stderr, "fuzz: cannot read %s\n", argv[i]);
                return 2;
            }
            owned[nbuilt++] = b;
            seed_data[nseeds] = b;
            seed_len[nseeds++] = len;
        }
    }
    static unsigned char buf[MAX_INPUT];
    clock_t t0 = clock();
    long long done = 0;
    /* the seeds themselves first */
    for (int i = 0; i < nseeds; i++)
        LLVMFuzzerTestOneInput(seed_data[i], seed_len[i]);
    while (runs < 0 ? (double)(clock() - t0) / CLOCKS_PER_SEC < seconds : done < runs) {
        int s = (int)below((size_t)nseeds);
        size_t len = seed_len[s] < MAX_INPUT ? seed_len[s] : MAX_INPUT;
        memcpy(buf, seed_data[s], len);
        mutate(buf, &len);
        LLVMFuzzerTestOneInput(buf, len);
        done++;
    }
    printf("fuzz: %lld mutated inputs, no failure\n", done);
    for (int i = 0; i < nbuilt; i++)
        free(owned[i]);
    return 0;
}
