#!/bin/sh
# rattle basin --tile K/N + rattle merge: three tiles merged give exactly the
# single run's PGM, PPM and CSV (and its JSON but for "seconds"); merge
# refuses tiles that disagree, overlap, leave a gap or are malformed
# (status 2, one line, no stdout, no file left).
cd "$(dirname "$0")/../.." || exit 2
SUITE=cli-merge
. tests/cli/lib.sh
set -f

if [ ! -x "$RATTLE" ]; then
    fail "$RATTLE not built (run make)"
    finish
    exit 1
fi

bad() {
    needles=$1; shift
    rm -rf "$TMPD/o"; mkdir -p "$TMPD/o"
    "$RATTLE" "$@" >"$TMPD/out" 2>"$TMPD/err"
    st=$?
    why=""
    [ "$st" -eq 2 ] || why="$why status=$st"
    [ -s "$TMPD/out" ] && why="$why stdout-not-empty"
    n=$(wc -l <"$TMPD/err")
    [ "$n" -eq 1 ] || why="$why stderr-lines=$n"
    msg=$(head -n 1 "$TMPD/err")
    for w in $needles; do
        case $msg in *"$w"*) ;; *) why="$why no-'$w'" ;; esac
    done
    [ -z "$(ls -A "$TMPD/o")" ] || why="$why files-left"
    if [ -z "$why" ]; then pass "rattle $* -> 2"; else fail "rattle $* ->$why: $msg"; fi
}

G="--width 31 --height 23 --quiet"
T=$TMPD/t
mkdir -p "$T"
$RATTLE basin $G --out "$T/single.pgm" --csv "$T/single.csv" --json >"$T/single.json"
$RATTLE basin $G --out "$T/single.ppm"
for k in 1 2 3; do
    $RATTLE basin $G --tile $k/3 --out "$T/t$k.tile" --threads $((k % 2 + 1))
    check "tile $k/3 written" [ -s "$T/t$k.tile" ]
done
check "tile file starts with its magic line" [ "$(head -n 1 "$T/t1.tile")" = "rattle-basin-tile 1" ]
# tiles in any order
$RATTLE merge "$T/t2.tile" "$T/t3.tile" "$T/t1.tile" --out "$T/merged.pgm" --csv "$T/merged.csv" --json >"$T/merged.json"
check "merge exits 0" [ $? -eq 0 ]
check "merged PGM identical to the single run" cmp -s "$T/single.pgm" "$T/merged.pgm"
check "merged CSV identical to the single run" cmp -s "$T/single.csv" "$T/merged.csv"
$RATTLE merge --out "$T/merged.ppm" "$T/t1.tile" "$T/t2.tile" "$T/t3.tile"
check "merged PPM identical to the single run" cmp -s "$T/single.ppm" "$T/merged.ppm"
sed 's/"seconds":[^}]*}/}/' "$T/single.json" >"$T/s.json"
sed 's/"seconds":[^}]*}/}/' "$T/merged.json" >"$T/m.json"
check "merged JSON identical but for seconds" cmp -s "$T/s.json" "$T/m.json"
check "no temporaries left" sh -c "! ls -A '$T' | grep -q '\.tmp\.'"

# a tiling into 2 of the same grid, and a tile of another grid
$RATTLE basin $G --tile 1/2 --out "$T/h1.tile"
$RATTLE basin --width 31 --height 23 --quiet --alpha 1.99 --tile 2/3 --out "$T/alpha.tile"
$RATTLE basin --width 31 --height 24 --quiet --tile 2/3 --out "$T/grid.tile"
head -n 22 "$T/t2.tile" >"$T/trunc.tile"
sed 's/^0:/9:/' "$T/t2.tile" >"$T/badcell.tile"
echo "hello" >"$T/junk.tile"

O=$TMPD/o
bad "missing 3/3" merge "$T/t1.tile" "$T/t2.tile" --out "$O/x.pgm"
bad "twice" merge "$T/t1.tile" "$T/t2.tile" "$T/t2.tile" "$T/t3.tile" --out "$O/x.pgm"
bad "tile of 2" merge "$T/t1.tile" "$T/h1.tile" --out "$O/x.pgm"
bad "parameters" merge "$T/t1.tile" "$T/alpha.tile" "$T/t3.tile" --out "$O/x.pgm"
bad "grid" merge "$T/t1.tile" "$T/grid.tile" "$T/t3.tile" --out "$O/x.pgm"
bad "trunc.tile not a valid tile" merge "$T/t1.tile" "$T/trunc.tile" "$T/t3.tile" --out "$O/x.pgm"
bad "badcell.tile out of range" merge "$T/t1.tile" "$T/badcell.tile" "$T/t3.tile" --out "$O/x.pgm"
bad "junk.tile not a rattle basin tile" merge "$T/junk.tile" --out "$O/x.pgm"
bad "cannot read" merge "$T/nope.tile" --out "$O/x.pgm"
bad "no tile files" merge --out "$O/x.pgm"
bad "unknown image format" merge "$T/t1.tile" "$T/t2.tile" "$T/t3.tile" --out "$O/x.gif"
bad "--out /nonexistent no such directory" merge "$T/t1.tile" "$T/t2.tile" "$T/t3.tile" --out /nonexistent/x.pgm
bad "--box" merge "$T/t1.tile" "$T/t2.tile" "$T/t3.tile" --box 0
bad "unknown option" merge "$T/t1.tile" --frobnicate
finish
