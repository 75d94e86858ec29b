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

# --- hostile tiles: every value is checked with the command line's rules ------------
# each is tile 2/3 with one line changed; merged with the good 1/3 and 3/3 it
# must be refused (status 2, one line naming the tile, no file written)
ESC=$(printf '\033')
BEL=$(printf '\007')
hostile() { # hostile NAME NEEDLES SED-EXPRESSION
    sed "$3" "$T/t2.tile" >"$T/h-$1.tile"
    bad "h-$1.tile not a valid tile $2" merge "$T/t1.tile" "$T/h-$1.tile" "$T/t3.tile" --out "$O/x.pgm" --csv "$O/x.csv" --json
}
hostile json-label label 's/^attractor A /attractor A","x":{"y /'
hostile csv-label label 's/^attractor A /attractor A,evil /'
hostile esc-label label "s/^attractor A /attractor A$ESC[31m /"
hostile bel-label label "s/^attractor A /attractor A$BEL /"
hostile dup-label label 's/^attractor B /attractor A /'
hostile id-quote id 's/^\(attractor A q=[^ ]*\) /\1"x /'
hostile id-esc id "s/^\(attractor A q=[^ ]*\) /\1$ESC /"
hostile code-2p32 "cell out of range" 's/^0:/4294967296:/'
hostile code-nattr "cell out of range" 's/^0:/2:/'
hostile code-minus5 "cell out of range" 's/^0:/-5:/'
hostile impacts-2p31 "cell out of range" 's/^\([0-9-]*\):[0-9]*/\1:2147483648/'
hostile impacts-neg "cell" 's/^\([0-9-]*\):[0-9]*/\1:-1/'
hostile cell-blank "cell" 's/^\([0-9-]*\):/ \1:/'
hostile seed-neg attr_seed 's/^attr_seed .*/attr_seed -1/'
hostile seed-2p64 attr_seed 's/^attr_seed .*/attr_seed 18446744073709551616/'
hostile samples-huge attr_samples 's/^attr_samples .*/attr_samples 1e300/'
hostile samples-float attr_samples 's/^attr_samples .*/attr_samples 400.5/'
hostile alpha-neg alpha 's/^alpha .*/alpha -5/'
hostile alpha-nan alpha 's/^alpha .*/alpha nan/'
hostile r-7 "bad r" 's/^r .*/r 7/'
hostile beta-0 beta 's/^beta .*/beta 0/'
hostile width-float width 's/^width .*/width 31.0/'
hostile width-huge width 's/^width .*/width 1e300/'
hostile height-blank height 's/^height .*/height  23/'
hostile tile-float "tile K N" 's/^tile .*/tile 1.5 2/'
hostile tile-extra "wrong number" 's/^tile .*/tile 2 3 4/'
hostile v0-inverted v0 's/^v0 .*/v0 3 -3/'
hostile s0-out s0 's/^s0 .*/s0 0.5/'
hostile max-impacts-0 max_impacts 's/^max_impacts .*/max_impacts 0/'
hostile seconds-neg seconds 's/^seconds .*/seconds -1/'
hostile attractors-17 "attractor count" 's/^attractors .*/attractors 17/'
# a tile claiming a huge grid with few rows is refused without the memory of the grid
sed 's/^width .*/width 20000/; s/^height .*/height 2000/' "$T/t2.tile" >"$T/h-huge.tile"
bad "h-huge.tile not a valid tile" merge "$T/h-huge.tile" --out "$O/x.pgm"
finish
