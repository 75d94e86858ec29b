#!/bin/sh
# ab_core.sh [REV] [BATCHES] [IMPACTS]: before/after figures of the impact
# map in the same run.  The core of revision REV (default HEAD~1, "old":
# its map.c, flight.c and model.c with their headers) is compiled into one
# object whose global symbols are renamed old_*, linked beside the working
# tree's ("new"), and ab_core.c times both in alternating batches (BATCHES
# pairs of IMPACTS impacts, default 401 x 5000).  Not part of `make bench`
# (it needs git).
set -e
cd "$(dirname "$0")/../../.."
REV=${1:-HEAD~1}
D=$(mktemp -d)
trap 'rm -rf "$D"' EXIT
mkdir -p "$D/old"
for f in include/map.h include/model.h include/flight.h src/core/map.c src/core/flight.c src/core/model.c; do
    git show "$REV:$f" >"$D/old/$(basename "$f")"
done
# the core's private headers (src/core/*.h), where REV has them
for f in $(git ls-tree --name-only "$REV" src/core/ | grep '\.h$'); do
    git show "$REV:$f" >"$D/old/$(basename "$f")"
done
CC=${CC:-cc}
FL="-std=c17 -O2 -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE"
for f in map flight model; do
    $CC $FL -I"$D/old" -c "$D/old/$f.c" -o "$D/old_$f.o"
done
ld -r "$D/old_map.o" "$D/old_flight.o" "$D/old_model.o" -o "$D/old_core.o"
nm -g --defined-only "$D/old_core.o" | awk '{ print $3, "old_" $3 }' >"$D/syms"
objcopy --redefine-syms="$D/syms" "$D/old_core.o"
$CC $FL -Iinclude src/core/map.c src/core/flight.c src/core/model.c tests/bench/ab/ab_core.c \
    "$D/old_core.o" -o "$D/ab" -lm
echo "impact map, $REV (old) against the working tree (new), $(nproc) cores:"
"$D/ab" "${2:-401}" "${3:-5000}"
