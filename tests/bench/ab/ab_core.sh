#!/bin/sh
# ab_core.sh [REV] [BATCHES] [IMPACTS]: before/after figures of the impact
# map in the same run.  The map of revision REV (default HEAD~1, "old") is
# compiled beside the working tree's ("new") with its symbols renamed, and
# ab_core.c times both in alternating batches (BATCHES pairs of IMPACTS
# impacts, default 401 x 5000).  Needs flight.c and model.c unchanged
# between the two (checked).  Not part of `make bench` (it needs git).
set -e
cd "$(dirname "$0")/../../.."
REV=${1:-HEAD~1}
D=$(mktemp -d)
trap 'rm -rf "$D"' EXIT
mkdir -p "$D/old/include" "$D/old/src"
for f in include/map.h include/model.h include/flight.h src/core/map.c src/core/flight.c src/core/model.c; do
    git show "$REV:$f" >"$D/old/$(basename "$f")"
done
cmp -s "$D/old/flight.c" src/core/flight.c && cmp -s "$D/old/model.c" src/core/model.c ||
    { echo "ab_core: flight.c or model.c differ from $REV; compare by hand" >&2; exit 2; }
CC=${CC:-cc}
FL="-std=c17 -O2 -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE"
REN="-Dmap_step=old_map_step -Dmap_first_impact=old_map_first_impact \
-Dmap_find_impact=old_map_find_impact -Dmap_jacobian=old_map_jacobian -Dmap_tau=old_map_tau"
$CC $FL -I"$D/old" $REN -c "$D/old/map.c" -o "$D/old_map.o"
$CC $FL -Iinclude src/core/map.c src/core/flight.c src/core/model.c tests/bench/ab/ab_core.c \
    "$D/old_map.o" -o "$D/ab" -lm
echo "impact map, $REV (old) against the working tree (new), $(nproc) cores:"
"$D/ab" "${2:-401}" "${3:-5000}"
