/* rng: the seedable noise generator.
 *
 * Generator: xoshiro256** (Blackman and Vigna, "Scrambled linear
 * pseudorandom number generators", 2018/2021), 256 bits of state, period
 * 2^256 - 1, 64-bit output.  Seeding: the four state words are the first
 * four outputs of splitmix64 started at a 64-bit mix of (seed, stream), so
 * one (seed, stream) pair is one sequence on every machine (only integer
 * arithmetic: bit-for-bit portable).  Independent streams: each stream
 * index gives an unrelated 256-bit starting point; a job that gives work
 * item i the stream i gets the same numbers whatever the thread count.
 *
 * Noise variable: rng_symmetric returns p uniform on the OPEN interval
 * (-1, 1) (2^53 equally spaced values, symmetric about 0), as MODEL.md's
 * alpha -> alpha (1 + sigma p) requires.
 */
#ifndef RATTLE_RNG_H
#define RATTLE_RNG_H

#include <stdint.h>

struct rng {
    uint64_t s[4];
};

void rng_seed(struct rng *g, uint64_t seed, uint64_t stream);
uint64_t rng_next(struct rng *g);
/* uniform on [0, 1), 53 bits */
double rng_uniform(struct rng *g);
/* uniform on (-1, 1) */
double rng_symmetric(struct rng *g);

#endif
