#!/bin/sh
# ab_orbit.sh [REV] [BATCHES] [IMPACTS]: before/after figures of the whole
# per-impact path of the core (orbit_advance: the map, the Jacobian, the
# Lyapunov estimate, the phase reduction) in the same run.  The core of
# revision REV (default HEAD~1, "old") is compiled beside the working
# tree's ("new"), its global symbols renamed old_* with objcopy, and
# ab_orbit.c times both in alternating batches (BATCHES pairs of IMPACTS
# impacts, default 401 x 5000).  Unlike ab_core.sh any core file may differ.
# Not part of `make bench` (it needs git and binutils).
set -e
cd "$(dirname "$0")/../../.."
REV=${1:-HEAD~1}
D=$(mktemp -d)
trap 'rm -rf "$D"' EXIT
mkdir -p "$D/old/include" "$D/old/src" "$D/new"
git archive "$REV" include | tar -x -C "$D/old"
CORE="orbit lyap map flight model rng"
for f in $CORE; do git show "$REV:src/core/$f.c" >"$D/old/src/$f.c"; done
# the core's private headers (src/core/*.h), where REV has them
for f in $(git ls-tree --name-only "$REV" src/core/ | grep '\.h$'); do
    git show "$REV:$f" >"$D/old/src/$(basename "$f")"
done
CC=${CC:-cc}
FL="-std=c17 -O2 -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE"
for f in $CORE; do
    $CC $FL -I"$D/old/include" -c "$D/old/src/$f.c" -o "$D/old/$f.o"
    $CC $FL -Iinclude -c "src/core/$f.c" -o "$D/new/$f.o"
done
$CC $FL -I"$D/old/include" -c tests/bench/ab/ab_orbit_side.c -o "$D/old/side.o"
$CC $FL -Iinclude -c tests/bench/ab/ab_orbit_side.c -o "$D/new/side.o"
nm --defined-only -g "$D"/old/*.o | awk 'NF == 3 { print $3 " old_" $3 }' | sort -u >"$D/syms"
for o in "$D"/old/*.o; do objcopy --redefine-syms="$D/syms" "$o"; done
$CC $FL tests/bench/ab/ab_orbit.c "$D"/old/*.o "$D"/new/*.o -o "$D/ab" -lm
echo "orbit_advance, $REV (old) against the working tree (new), $(nproc) cores:"
"$D/ab" "${2:-401}" "${3:-5000}"
