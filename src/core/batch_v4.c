/* batch_v4.c: the lockstep batch's vector round on 4 doubles, compiled for
 * AVX2 (without FMA: the same operations as batch_v2.c and map.c, so the
 * same bits); batch.c calls it only where the processor has AVX2. */
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#elif defined(__GNUC__)
#pragma GCC target("avx2")
#endif
#define BATCH_VW 4
#define BATCH_ROUND batch_round_v4
#include "batch_lanes.h"
#if defined(__clang__)
#pragma clang attribute pop
#endif
