#!/bin/sh
# rattle uncertainty: the JSON shape, the CSV table, thread independence,
# and bad input (status 2, one line on stderr, no stdout, no file left).
# Few samples only: the exponent itself is tested in tests/unit.
cd "$(dirname "$0")/../.." || exit 2
SUITE=cli-uncertainty
. tests/cli/lib.sh
py3_fast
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

U="--samples 40 --eps-count 4 --eps-min 1e-8 --eps-max 1e-2 --bootstrap 20 --quiet"
$RATTLE uncertainty $U --json --threads 1 >"$TMPD/j1" 2>"$TMPD/e1"
check "uncertainty --json exits 0" [ $? -eq 0 ]
check "--quiet: nothing on stderr" [ ! -s "$TMPD/e1" ]
check "JSON has exactly the documented keys (a params block first)" \
    grep -Eq '^\{"params":\{"alpha":1\.985,"beta":0\.1,"gamma":0\.1,"r":0\.95,"seed":1,"s0":-0\.5,"v0":\[-3,3\],"tau0":\[0,6\.283185307179586\],"max_impacts":20000,"attr_samples":400,"bootstrap":20\},"exponent":[-0-9.e]+,"stderr":[-0-9.e]+,"bootstrap_err":[-0-9.e]+,"eps":\[1e-08,[-0-9.e,]+,0\.01\],"fraction":\[[-0-9.e,]+\],"samples":40\}$' "$TMPD/j1"
$RATTLE uncertainty $U --json --threads 2 >"$TMPD/j2"
check "1 thread and 2 threads: identical JSON" cmp -s "$TMPD/j1" "$TMPD/j2"
if command -v python3 >/dev/null 2>&1; then
    check "JSON parses; 4 eps, fractions in [0,1]" python3 -c '
import json,sys
d=json.load(open(sys.argv[1]))
assert len(d["eps"])==4 and len(d["fraction"])==4
assert all(0<=f<=1 for f in d["fraction"])
assert abs(d["exponent"])<1
' "$TMPD/j1"
else
    skip "python3 missing: uncertainty --json parse"
fi
# the CSV table: on stdout by default
$RATTLE uncertainty $U >"$TMPD/c1"
check "CSV on stdout by default" [ "$(head -n 1 "$TMPD/c1")" = "eps,fraction,uncertain,samples" ]
check "CSV: one line per eps" [ "$(wc -l <"$TMPD/c1")" -eq 5 ]
check "CSV: samples column" sh -c "tail -n +2 '$TMPD/c1' | cut -d, -f4 | sort -u | grep -qx 40"
mkdir -p "$TMPD/f"
$RATTLE uncertainty $U --json --csv "$TMPD/f/u.csv" >"$TMPD/j3"
check "--json with --csv FILE: both" cmp -s "$TMPD/c1" "$TMPD/f/u.csv"
check "  and the same JSON" cmp -s "$TMPD/j1" "$TMPD/j3"
check "no temporaries left" sh -c "! ls -A '$TMPD/f' | grep -q '\.tmp\.'"
# progress lines when stderr is not a tty
$RATTLE uncertainty --samples 10 --eps-count 2 --bootstrap 0 >/dev/null 2>"$TMPD/e4"
check "progress: plain lines" grep -q '^uncertainty: 50/50 (100.0%)' "$TMPD/e4"

O=$TMPD/o
bad "--samples 0" uncertainty --samples 0
bad "--samples 99999999999" uncertainty --samples 99999999999
bad "--eps-count 0" uncertainty --eps-count 0
bad "--eps-count 65" uncertainty --eps-count 65
bad "--eps-min 0" uncertainty --eps-min 0
bad "--eps-max 2" uncertainty --eps-max 2
bad "inverted" uncertainty --eps-min 1e-2 --eps-max 1e-10
bad "--eps-min x" uncertainty --eps-min x
bad "--bootstrap -1" uncertainty --bootstrap -1
bad "--v0 2:1" uncertainty --v0 2:1
bad "--tau0 1:1" uncertainty --tau0 1:1
bad "--threads 999" uncertainty --threads 999
bad "--sigma" uncertainty --sigma 0.1
bad "--csv /nonexistent no such directory" uncertainty --csv /nonexistent/u.csv
bad "stdout" uncertainty --json --csv -
bad "unknown option" uncertainty --nope
bad "unexpected argument" uncertainty extra
finish
