#!/bin/sh
# bench_snapshot.sh: `rattle snapshot` of a plain view and of the onset view;
# figures, not tests.  Wall seconds and the CPU seconds of the process
# (user + system, its threads included, from /usr/bin/time or, without it,
# the shell's times of its children).
#   timeseries   --impacts 20000 --sigma 0.01: the orbit and one picture;
#                no view's background job may run for it.  Target ~0.4 s.
#   onset        --size 120x36 --impacts 2000 --sigma 0.01: the sweep, the
#                safe bracket of one pair (grid 8192) and seven AMS points
#                run to their end (src/tui/views/onset.c "Cost").
cd "$(dirname "$0")/../.." || exit 2
[ -x ./rattle ] || { echo "bench_snapshot: ./rattle missing"; exit 0; }
TMPB=$(mktemp -d)
trap 'rm -rf "$TMPB"' EXIT
run() { # label, then the snapshot's arguments
    label=$1
    shift
    t0=$(date +%s.%N)
    if [ -x /usr/bin/time ]; then
        /usr/bin/time -f '%U %S' -o "$TMPB/t" ./rattle snapshot "$@" --out "$TMPB/s.txt" ||
            { echo "bench_snapshot: $label failed"; return; }
        cpu=$(awk '{ printf "%.2f", $1 + $2 }' "$TMPB/t")
    else
        ./rattle snapshot "$@" --out "$TMPB/s.txt" || { echo "bench_snapshot: $label failed"; return; }
        cpu=?
    fi
    t1=$(date +%s.%N)
    echo "$t0 $t1" | awk -v l="$label" -v c="$cpu" '{ printf "snapshot %-11s %6.2f s wall, %s s CPU\n", l, $2 - $1, c }'
}
run timeseries timeseries --impacts 20000 --sigma 0.01
run onset onset --size 120x36 --impacts 2000 --sigma 0.01
