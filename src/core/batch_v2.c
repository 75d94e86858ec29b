/* batch_v2.c: the lockstep batch's vector round on 2 doubles (SSE2, the
 * baseline x86-64 target); see batch_lanes.h. */
#define BATCH_VW 2
#define BATCH_ROUND batch_round_v2
#include "batch_lanes.h"
