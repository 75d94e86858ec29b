#!/bin/sh
# rattle basin: outputs (JSON shape, PGM/PPM, CSV), thread independence,
# the whole-or-nothing files, and bad input (status 2, one line on stderr,
# nothing on stdout, no file left behind).  Small grids only.
# A selection is repeated under build/asan/rattle (ASan + UBSan) if built.
cd "$(dirname "$0")/../.." || exit 2
SUITE=cli-basin
. tests/cli/lib.sh
py3_fast
set -f

if [ ! -x "$RATTLE" ]; then
    fail "$RATTLE not built (run make)"
    finish
    exit 1
fi

# leftovers "dir": no file other than the expected ones (no temporaries)
no_temp() { ! ls -A "$1" | grep -q '\.tmp\.'; }

# bad BIN "needle ..." ARGS...: status 2, empty stdout, one stderr line with
# every needle, and the output directory left empty
bad() {
    bin=$1; needles=$2; shift 2
    rm -rf "$TMPD/o"; mkdir -p "$TMPD/o"
    "$bin" "$@" >"$TMPD/out" 2>"$TMPD/err"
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
    [ -z "$(ls -A "$TMPD/o")" ] || why="$why files-left:$(ls -A "$TMPD/o" | tr '\n' ' ')"
    if [ -z "$why" ]; then pass "${bin#./} $* -> 2"; else fail "${bin#./} $* ->$why: $msg"; fi
}

G="--width 30 --height 24 --quiet"
O=$TMPD/o

# --- JSON summary: the exact shape -----------------------------------------------
mkdir -p "$O"
$RATTLE basin $G --json >"$TMPD/j1" 2>"$TMPD/e1"
check "basin --json exits 0" [ $? -eq 0 ]
check "basin --quiet prints nothing on stderr" [ ! -s "$TMPD/e1" ]
check "basin --json is one line" [ "$(wc -l <"$TMPD/j1")" -eq 1 ]
check "basin --json has the issue's keys in order" \
    grep -Eq '^\{"params":\{"alpha":[^}]*\},"grid":\{"width":30,"height":24,"v0":\[-3,3\],"tau0":\[0,6\.28[0-9]*\],"s0":-0\.5\},"fractions":\{"A":[0-9.e-]+,"B":[0-9.e-]+,.*"unresolved":[0-9.e-]+\},"entropy":\{"basin":[0-9.e-]+,"boundary":[0-9.e-]+\},"impacts":[0-9]+,"seconds":[0-9.e-]+\}$' "$TMPD/j1"
if command -v python3 >/dev/null 2>&1; then
    check "basin --json parses, fractions sum to 1" python3 -c '
import json,sys
d=json.load(open(sys.argv[1]))
s=sum(d["fractions"].values())
assert abs(s-1)<1e-12, s
assert 0.3<d["fractions"]["A"]<0.8, d
assert d["impacts"]>30*24*10
assert 0<=d["entropy"]["basin"]<=d["entropy"]["boundary"]<=0.7
' "$TMPD/j1"
else
    skip "python3 missing: basin --json parse"
fi
# no output option: the JSON summary by default
$RATTLE basin $G >"$TMPD/j0" 2>/dev/null
check "basin without outputs prints the summary" [ -s "$TMPD/j0" ]
sed 's/"seconds":[^}]*}/}/' "$TMPD/j1" >"$TMPD/j1s"
sed 's/"seconds":[^}]*}/}/' "$TMPD/j0" >"$TMPD/j0s"
check "default output equals --json (but seconds)" cmp -s "$TMPD/j1s" "$TMPD/j0s"

# --- progress on stderr: plain lines when not a tty ---------------------------------
$RATTLE basin --width 30 --height 24 --json >/dev/null 2>"$TMPD/e2"
check "progress: plain lines on a non-tty stderr" grep -q '^basin: 720/720 (100.0%)' "$TMPD/e2"

# --- images and CSV ----------------------------------------------------------------------
$RATTLE basin $G --out "$O/m.pgm" --csv "$O/m.csv" --threads 1
check "pgm written" [ -s "$O/m.pgm" ]
check "pgm header" sh -c "head -c 15 '$O/m.pgm' | od -c | head -1 | grep -q 'P   5  \\\\n   3   0       2   4  \\\\n   2   5   5'"
check "pgm size = header + 30*24" [ "$(wc -c <"$O/m.pgm")" -eq $((13 + 720)) ]
check "csv header" [ "$(head -n 1 "$O/m.csv")" = "v0,tau0,label,impacts" ]
check "csv one line per cell" [ "$(wc -l <"$O/m.csv")" -eq 721 ]
check "csv labels are names" sh -c "tail -n +2 '$O/m.csv' | cut -d, -f3 | sort -u | grep -qx A"
check "no temporaries left" no_temp "$O"
$RATTLE basin $G --out "$O/m.ppm" --threads 2
check "ppm size = header + 3*30*24" [ "$(wc -c <"$O/m.ppm")" -eq $((13 + 2160)) ]
$RATTLE basin $G --csv "$O/m2.csv" --threads 2
check "1 thread and 2 threads: identical CSV" cmp -s "$O/m.csv" "$O/m2.csv"
$RATTLE basin $G --csv - >"$TMPD/stdout.csv"
check "--csv - writes to stdout" cmp -s "$O/m.csv" "$TMPD/stdout.csv"
# overwriting an existing file replaces it whole
echo old >"$O/m3.csv"
$RATTLE basin $G --csv "$O/m3.csv"
check "overwrite replaces the file" cmp -s "$O/m.csv" "$O/m3.csv"

# --- an interrupted run leaves no file -----------------------------------------------------
rm -rf "$O"; mkdir -p "$O"
$RATTLE basin --width 400 --height 400 --quiet --out "$O/big.pgm" 2>"$TMPD/eint" &
pid=$!
sleep 0.25 # well into the work (the handlers are set at start-up; "says so" below proves they ran)
kill -INT $pid 2>/dev/null
wait $pid
st=$?
check "SIGINT: status 130" [ "$st" -eq 130 ]
check "SIGINT: no file, no temporary" [ -z "$(ls -A "$O")" ]
check "SIGINT: says so" grep -q 'interrupted' "$TMPD/eint"

# --- bad input ---------------------------------------------------------------------------------
for B in "$RATTLE" "$ASAN_RATTLE"; do
    [ -x "$B" ] || continue
    bad "$B" "--width 0" basin --width 0 --out "$O/x.pgm"
    bad "$B" "--height 99999" basin --height 99999 --out "$O/x.pgm"
    bad "$B" "too many cells" basin --width 20000 --height 20000 --out "$O/x.pgm"
    bad "$B" "--v0 3:-3 inverted" basin --v0 3:-3 --out "$O/x.pgm"
    bad "$B" "--v0 1:1 empty" basin --v0 1:1 --out "$O/x.pgm"
    bad "$B" "--tau0 abc" basin --tau0 abc --out "$O/x.pgm"
    bad "$B" "--v0 nan:1" basin --v0 nan:1 --out "$O/x.pgm"
    bad "$B" "--tile 3/2" basin --tile 3/2 --out "$O/x.tile"
    bad "$B" "--tile 0/4" basin --tile 0/4 --out "$O/x.tile"
    bad "$B" "--tile a/b" basin --tile a/b --out "$O/x.tile"
    bad "$B" "--tile 1/" basin --tile 1/ --out "$O/x.tile"
    bad "$B" "--tile 1/30 rows" basin --height 20 --tile 1/30 --out "$O/x.tile"
    bad "$B" "--tile --out" basin --tile 1/2
    bad "$B" "unknown image format" basin --width 4 --height 4 --out "$O/x.png"
    bad "$B" "--out /nonexistent no such directory" basin --width 4 --height 4 --out /nonexistent/dir/x.pgm
    bad "$B" "--csv /nonexistent no such directory" basin --width 4 --height 4 --csv /nonexistent/x.csv
    bad "$B" "--box 9 larger" basin --width 8 --height 8 --box 9 --json
    bad "$B" "--threads -1" basin --threads -1 --json
    bad "$B" "--sigma" basin --sigma 0.01 --json
    bad "$B" "--alpha" basin --alpha x --json
    bad "$B" "unknown option" basin --bogus
    bad "$B" "stdout" basin --csv - --json
    bad "$B" "unexpected argument" basin stray
    bad "$B" "--exact --memo" basin --width 4 --height 4 --exact --memo --json
done
# the unwritable path fails before any work: fast even for a big grid
t0=$(date +%s)
$RATTLE basin --out /nonexistent/big.pgm 2>/dev/null
t1=$(date +%s)
check "unwritable path fails at once" [ $((t1 - t0)) -le 2 ]

# --- --exact (the default) and --memo ---------------------------------------------------------
G2="--width 40 --height 40 --quiet"
$RATTLE basin $G2 --csv "$O/d.csv"
$RATTLE basin $G2 --exact --csv "$O/e.csv"
check "--exact is the default: identical CSV" cmp -s "$O/d.csv" "$O/e.csv"
$RATTLE basin $G2 --memo --csv "$O/me1.csv" --threads 1
$RATTLE basin $G2 --memo --csv "$O/me2.csv" --threads 2
check "--memo: 1 thread and 2 threads identical" cmp -s "$O/me1.csv" "$O/me2.csv"
# the coarsest lattice (every 16th row and column) is exact under --memo too;
# the rest differs from the exact map in a few percent of the cells at most
n=$(paste -d, "$O/d.csv" "$O/me1.csv" | awk -F, 'NR > 1 && $3 != $7 { n++ } END { print n + 0 }')
l=$(paste -d, "$O/d.csv" "$O/me1.csv" | awk -F, 'NR > 1 { k = NR - 2; i = k % 40; j = int(k / 40) }
    NR > 1 && i % 16 == 0 && j % 16 == 0 && ($3 != $7 || $4 != $8) { n++ } END { print n + 0 }')
check "--memo: lattice cells exact ($l differ), others close ($n of 1600 differ)" [ "$l" -eq 0 ] && [ "$n" -le 80 ]
$RATTLE basin --width 40 --height 40 --quiet --memo --tile 2/3 --out "$O/tm.tile"
$RATTLE basin --width 40 --height 40 --quiet --tile 2/3 --out "$O/te.tile"
check "--memo: a tile is exact" sh -c "grep -v seconds '$O/tm.tile' >'$O/tm.x'; grep -v seconds '$O/te.tile' >'$O/te.x'; cmp -s '$O/tm.x' '$O/te.x'"

# --- ASan run of a small grid -------------------------------------------------------------------
if [ -x "$ASAN_RATTLE" ]; then
    $ASAN_RATTLE basin --width 12 --height 10 --quiet --out "$O/a.ppm" --csv "$O/a.csv" --json >"$TMPD/ja" 2>"$TMPD/ea"
    st=$?
    check "asan basin runs clean (status 0, stderr empty)" sh -c '[ "$1" -eq 0 ] && [ ! -s "$2" ]' sh "$st" "$TMPD/ea"
    $RATTLE basin --width 12 --height 10 --quiet --csv "$O/p.csv"
    check "asan and plain builds agree" cmp -s "$O/a.csv" "$O/p.csv"
fi
finish
