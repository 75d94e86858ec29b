/* rng.c: xoshiro256** seeded by splitmix64; see include/rng.h.
 * Written from the algorithm descriptions in Blackman & Vigna (2021) and
 * Steele, Lea & Flood, "Fast splittable pseudorandom number generators"
 * (2014) for splitmix64. */
#include "rng.h"

static uint64_t splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

static inline uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

void rng_seed(struct rng *g, uint64_t seed, uint64_t stream)
{
    /* mix the stream index through one splitmix64 round of its own so that
     * neighbouring (seed, stream) pairs start far apart */
    uint64_t m = stream;
    uint64_t x = seed ^ splitmix64(&m);
    for (int i = 0; i < 4; i++)
        g->s[i] = splitmix64(&x);
    if (!(g->s[0] | g->s[1] | g->s[2] | g->s[3]))
        g->s[0] = 1; /* the all-zero state is the one fixed point */
}

uint64_t rng_next(struct rng *g)
{
    uint64_t *s = g->s;
    uint64_t result = rotl(s[1] * 5, 7) * 9;
    uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
}

double rng_uniform(struct rng *g)
{
    return (double)(rng_next(g) >> 11) * 0x1.0p-53;
}

double rng_symmetric(struct rng *g)
{
    /* k in [0, 2^53): (k + 1/2) 2^-52 - 1 lies in (-1, 1), symmetric */
    uint64_t k = rng_next(g) >> 11;
    return ((double)k + 0.5) * 0x1.0p-52 - 1.0;
}
