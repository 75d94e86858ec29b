#!/bin/sh
# `rattle bifurcation`: CSV shape, thread-count independence, the paper's
# period-5 window and chaos, --summary, --follow, progress, bad input.
cd "$(dirname "$0")/../.." || exit 2
SUITE=cli-bifurcation
. tests/cli/lib.sh

B="$RATTLE bifurcation"
SMALL="--columns 24 --transient 300 --points 40 --quiet"

# help
$B --help >"$TMPD/help" 2>"$TMPD/help.err"
check "--help exits 0" test $? -eq 0
check "--help shows usage" grep -q '^usage: rattle bifurcation' "$TMPD/help"
check "--help names every option" sh -c "for o in alpha-min alpha-max columns transient points threads quiet summary follow sigma; do grep -q -- \"--\$o\" '$TMPD/help' || exit 1; done"

# CSV shape
$B $SMALL --threads 1 >"$TMPD/t1.csv" 2>"$TMPD/t1.err"
check "small run exits 0" test $? -eq 0
check "header alpha,tau_mod,v,wall" test "$(head -n 1 "$TMPD/t1.csv")" = "alpha,tau_mod,v,wall"
check "one row per recorded point (24 x 40)" test "$(tail -n +2 "$TMPD/t1.csv" | wc -l)" -eq 960
check "first column at alpha-min, last at alpha-max" sh -c \
    "sed -n 2p '$TMPD/t1.csv' | grep -q '^1.5,' && tail -n 1 '$TMPD/t1.csv' | grep -q '^2.5,'"
check "tau_mod in [0, 2pi), wall 0 or -1" awk -F, 'NR > 1 && ($2 < 0 || $2 >= 6.2832 || ($4 != 0 && $4 != -1)) { bad = 1 } END { exit bad }' "$TMPD/t1.csv"
check "--quiet: nothing on stderr" test ! -s "$TMPD/t1.err"

# thread-count independence (also with noise)
$B $SMALL --threads 2 >"$TMPD/t2.csv" 2>/dev/null
check "1 and 2 threads: identical output" cmp -s "$TMPD/t1.csv" "$TMPD/t2.csv"
$B $SMALL --sigma 0.01 --seed 3 --threads 1 >"$TMPD/n1.csv" 2>/dev/null
$B $SMALL --sigma 0.01 --seed 3 --threads 2 >"$TMPD/n2.csv" 2>/dev/null
check "with noise too" cmp -s "$TMPD/n1.csv" "$TMPD/n2.csv"
check "noise changes the diagram" sh -c "! cmp -s '$TMPD/t1.csv' '$TMPD/n1.csv'"

# the paper's scenario: period 5 (one forcing period) at 1.985, chaos at 1.95
out=$($B --alpha-min 1.985 --alpha-max 1.985 --columns 1 --summary --quiet)
check "summary header" test "$(echo "$out" | head -n 1)" = "alpha,period_impacts,period_forcing"
check "alpha 1.985: 5 impacts per period, m = 1" test "$(echo "$out" | tail -n 1)" = "1.985,5,1"
out=$($B --alpha-min 1.95 --alpha-max 1.95 --columns 1 --summary --quiet | tail -n 1)
check "alpha 1.95: not periodic" test "$out" = "1.95,0,0"
n=$($B --alpha-min 1.985 --alpha-max 1.985 --columns 1 --quiet | tail -n +2 | cut -d, -f2 | cut -c1-8 | sort -u | wc -l)
check "alpha 1.985: five distinct phases" test "$n" -eq 5

# following the attractor
$B --follow-down --alpha-min 1.965 --alpha-max 1.985 --columns 5 --transient 500 --points 50 --summary --quiet >"$TMPD/f.csv"
check "--follow-down stays on the period-5 orbit" sh -c "test \$(grep -c ',5,1\$' '$TMPD/f.csv') -eq 5"
$B --follow --columns 8 --transient 100 --points 10 --quiet >/dev/null
check "--follow runs" test $? -eq 0

# progress on stderr (not a terminal here: plain lines)
$B --columns 8 --transient 100 --points 10 >/dev/null 2>"$TMPD/p.err"
check "progress on stderr without --quiet" grep -q '^bifurcation: 8/8' "$TMPD/p.err"

# bad input: exit 2, one line on stderr, nothing on stdout
bad() {
    d=$1; shift
    $B "$@" >"$TMPD/bad.out" 2>"$TMPD/bad.err"
    st=$?
    if [ $st -eq 2 ] && [ ! -s "$TMPD/bad.out" ] && [ "$(wc -l <"$TMPD/bad.err")" -eq 1 ]; then
        pass "bad input: $d"
    else
        fail "bad input: $d (status $st)"
    fi
}
bad "--columns 0" --columns 0
bad "--columns abc" --columns abc
bad "--points 0" --points 0
bad "--transient -1" --transient -1
bad "--threads 257" --threads 257
bad "--alpha-max below --alpha-min" --alpha-min 2 --alpha-max 1.9
bad "--alpha-min -1" --alpha-min -1
bad "--alpha (not used here)" --alpha 2
bad "--sigma 1" --sigma 1
bad "--r 1" --r 1
bad "--cycle-tol 0" --cycle-tol 0
bad "too many points" --columns 100000 --points 1000
bad "unknown option" --bogus
bad "missing value" --columns
bad "stray argument" extra

# the sanitizer build, if present
if [ -x "$ASAN_RATTLE" ]; then
    $ASAN_RATTLE bifurcation --columns 6 --transient 100 --points 20 --threads 2 --quiet >"$TMPD/a.csv" 2>"$TMPD/a.err"
    st=$?
    check "ASan build runs clean" sh -c "test $st -eq 0 && test ! -s '$TMPD/a.err'"
    $RATTLE bifurcation --columns 6 --transient 100 --points 20 --quiet >"$TMPD/p.csv"
    check "ASan build: same output" cmp -s "$TMPD/a.csv" "$TMPD/p.csv"
fi

finish
