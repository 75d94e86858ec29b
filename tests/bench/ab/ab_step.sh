#!/bin/sh
# ab_step.sh [REV] [BATCHES] [IMPACTS]: before/after figures of the engine's
# per-impact path (engine_step: orbit_advance with the Lyapunov estimate,
# proximity labels, the hop tracker, basin labels, histogram bin) in the
# same run.  REV (default HEAD~1, "old") is built from git archive in a
# temporary directory (or OLD_TREE=dir: an unpacked, built tree of it), its
# library objects linked beside the working tree's with their global
# symbols renamed old_* (objcopy), and ab_step.c times both in interleaved
# batches (default 101 x 5000 impacts per mode).  Not part of `make bench`.
set -e
cd "$(dirname "$0")/../../.."
REV=${1:-HEAD~1}
D=$(mktemp -d)
trap 'rm -rf "$D"' EXIT
unset MAKEFLAGS MFLAGS MAKELEVEL
if [ -n "${OLD_TREE:-}" ]; then
    OLD=$OLD_TREE
else
    OLD=$D/tree
    mkdir -p "$OLD"
    git archive "$REV" | tar -x -C "$OLD"
    make -s -C "$OLD" -j2 ./rattle >"$D/build.log" 2>&1 || { tail "$D/build.log"; exit 1; }
fi
make -s -j2 ./rattle
CC=${CC:-cc}
FL="-std=c17 -O2 -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -D_XOPEN_SOURCE_EXTENDED"
# a tree's library objects, those of its current sources only (a build
# directory may keep objects of files since removed)
objs() { find "$1/build/obj/src" -name '*.o' ! -path '*/src/main.o' ! -path '*/src/tui/*' \
    ! -path '*/src/cli/*' ! -path '*/src/canvas/*' | sort |
    while read -r o; do c=${o#"$1/build/obj/"}; [ -f "$1/${c%.o}.c" ] && echo "$o"; done; }
mkdir -p "$D/old" "$D/new"
i=0
for o in $(objs "$OLD"); do i=$((i + 1)); cp "$o" "$D/old/$i.o"; done
settle() { grep -q hop_grid_settle "$1/include/hop.h" && echo -DHAVE_SETTLE; }
$CC $FL $(settle "$OLD") -I"$OLD/include" -I"$OLD/src/engine" -c tests/bench/ab/ab_step_side.c \
    -o "$D/old/side.o"
$CC $FL $(settle .) -Iinclude -Isrc/engine -c tests/bench/ab/ab_step_side.c -o "$D/new/side.o"
nm --defined-only -g "$D"/old/*.o | awk 'NF == 3 { print $3 " old_" $3 }' | sort -u >"$D/syms"
for o in "$D"/old/*.o; do objcopy --redefine-syms="$D/syms" "$o"; done
$CC $FL tests/bench/ab/ab_step.c "$D"/old/*.o "$D/new/side.o" $(objs .) -o "$D/ab" -lpthread -lm
echo "engine_step, $REV (old) against the working tree (new), $(nproc) cores:"
"$D/ab" "${2:-101}" "${3:-5000}"
