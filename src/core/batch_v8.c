/* batch_v8.c: the lockstep batch's vector round on 8 doubles, compiled for
 * AVX-512F (no contraction into its FMA: the same operations as batch_v2.c
 * and map.c, so the same bits); batch.c calls it only where the processor
 * has AVX-512F. */
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx512f"))), apply_to = function)
#elif defined(__GNUC__)
#pragma GCC target("avx512f")
#endif
#define BATCH_VW 8
#define BATCH_ROUND batch_round_v8
#include "batch_lanes.h"
#if defined(__clang__)
#pragma clang attribute pop
#endif
