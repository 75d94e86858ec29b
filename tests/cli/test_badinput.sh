#!/bin/sh
# Bad input to every command, as one table: each row must exit with status
# 2, print exactly one line on stderr containing every needle (the option,
# the value, what is allowed), and leave stdout empty -- and leave no file
# in the output directory.  The expected messages follow the contract in
# cli.h (checked by eye against the option tables, not copied from runs).
# A selection is repeated under build/asan/rattle (ASan + UBSan) if built.
#
# Table rows: NEEDLES|ARG|ARG|...|   (every row ends with '|'; an empty last
# argument is written '||').  A first argument env:VAR=VALUE sets VAR.
# {O} in an argument is the output directory (emptied before each row).
cd "$(dirname "$0")/../.." || exit 2
SUITE=cli-badinput
. tests/cli/lib.sh
set -f # needles and arguments are literal words, never globs

BIN=$RATTLE
ROWS=0
O="$TMPD/o"
mkdir -p "$O"

# bad "needle needle ..." ARGS...
bad() {
    needles=$1
    shift
    ROWS=$((ROWS + 1))
    # the output directory is emptied only when a row left something in it
    # (the check below runs in the shell: no process per row)
    leftover "$O" && { rm -rf "$O"; mkdir -p "$O"; }
    envset=""
    case $1 in env:*) envset=${1#env:}; shift ;; esac
    # {O} -> the output directory
    n=$#
    i=0
    while [ $i -lt $n ]; do
        a=$1
        shift
        case $a in *"{O}"*) a="$O${a#*\{O\}}" ;; esac
        set -- "$@" "$a"
        i=$((i + 1))
    done
    # the explorer rows under a timeout, in case one reached the terminal
    if [ -n "$envset" ]; then
        env "$envset" timeout 20 "$BIN" "$@" >"$TMPD/out" 2>"$TMPD/err" </dev/null
    else
        case $1 in
        explore | -*) timeout 20 "$BIN" "$@" >"$TMPD/out" 2>"$TMPD/err" </dev/null ;;
        *) "$BIN" "$@" >"$TMPD/out" 2>"$TMPD/err" </dev/null ;;
        esac
    fi
    st=$?
    why=""
    [ "$st" -eq 2 ] || why="$why status=$st"
    [ -s "$TMPD/out" ] && why="$why stdout-not-empty"
    leftover "$O" && why="$why files-left"
    nl=0
    msg=""
    while IFS= read -r line; do
        nl=$((nl + 1))
        msg=$line
    done <"$TMPD/err"
    [ "$nl" -eq 1 ] || why="$why stderr-lines=$nl"
    for w in $needles; do
        case $msg in
        *"$w"*) ;;
        *) why="$why no-'$w'" ;;
        esac
    done
    if [ -z "$why" ]; then
        pass "${BIN#./} $* -> 2"
    else
        fail "${BIN#./} $* ->$why: $msg"
    fi
}

# leftover DIR: true if DIR holds any entry (dotfiles too), by globbing
leftover() {
    set +f
    for f in "$1"/* "$1"/.[!.]* "$1"/..?*; do
        if [ -e "$f" ] || [ -L "$f" ]; then
            set -f
            return 0
        fi
    done
    set -f
    return 1
}

# Runs every row of the table on stdin.
table() {
    while IFS= read -r row; do
        case $row in '' | '#'*) continue ;; esac
        oldifs=$IFS
        IFS='|'
        set -- $row
        IFS=$oldifs
        bad "$@"
    done
}

if [ ! -x "$RATTLE" ]; then
    fail "$RATTLE not built (run make)"
    finish
    exit 1
fi

# --- the common options, on every command that takes them (generated rows) --
common_rows() {
    for cmd in "$@"; do
        cat <<ROWS
alpha abc allowed|$cmd|--alpha|abc|
alpha 1.5x allowed|$cmd|--alpha|1.5x|
alpha 1.5x allowed|$cmd|--alpha=1.5x|
alpha nan allowed|$cmd|--alpha|nan|
alpha NaN allowed|$cmd|--alpha|NaN|
alpha inf allowed|$cmd|--alpha|inf|
alpha -infinity allowed|$cmd|--alpha|-infinity|
alpha allowed|$cmd|--alpha||
alpha -1 allowed|$cmd|--alpha|-1|
alpha 0x allowed|$cmd|--alpha|0x|
alpha 1.9 allowed|$cmd|--alpha| 1.9|
beta 0 allowed|$cmd|--beta|0|
beta -0.1 allowed|$cmd|--beta|-0.1|
beta 1e400 allowed|$cmd|--beta|1e400|
beta 1e-400 close allowed|$cmd|--beta|1e-400|
gamma nan allowed|$cmd|--gamma|nan|
gamma 1e-999 close allowed|$cmd|--gamma|1e-999|
r 0 allowed|$cmd|--r|0|
r 1 allowed|$cmd|--r|1|
r 1.5 allowed|$cmd|--r|1.5|
r -0.5 allowed|$cmd|--r|-0.5|
s0 0.1 allowed|$cmd|--s0|0.1|
s0 -1.5 allowed|$cmd|--s0|-1.5|
s0 -0.5junk allowed|$cmd|--s0|-0.5junk|
seed -1 allowed|$cmd|--seed|-1|
seed 1.5 allowed|$cmd|--seed|1.5|
seed abc allowed|$cmd|--seed|abc|
seed 99999999999999999999999 allowed|$cmd|--seed|99999999999999999999999|
seed 7 allowed|$cmd|--seed| 7|
foo|$cmd|--foo|
foo|$cmd|--foo=3|
-x|$cmd|-x|
extra|$cmd|extra|
alpha|$cmd|--alpha|
ROWS
    done
}
# (through a file, not a pipe: the counters live in this shell)
common_rows orbit flow attractors lyap >"$TMPD/rows"
table <"$TMPD/rows"
common_rows continue saddle crisis safe >"$TMPD/rows"
table <"$TMPD/rows"
common_rows basin uncertainty hop explore snapshot |
    sed 's/|extra|$/|extra|two|/; s/^extra|snapshot|extra|two|$/two|snapshot|one|two|/' >"$TMPD/rows"
table <"$TMPD/rows"

for cmd in orbit flow lyap snapshot explore; do
    table <<ROWS
sigma 1 allowed|$cmd|--sigma|1|
sigma -0.1 allowed|$cmd|--sigma|-0.1|
sigma 2 allowed|$cmd|--sigma|2|
v0 1e999 allowed|$cmd|--v0|1e999|
v0 1,5 allowed|$cmd|--v0|1,5|
tau0 inf allowed|$cmd|--tau0|inf|
tau0 x allowed|$cmd|--tau0|x|
ROWS
done

# --- counts ------------------------------------------------------------------
for cmd in orbit flow lyap; do
    table <<ROWS
impacts -1 allowed|$cmd|--impacts|-1|
impacts 0 allowed|$cmd|--impacts|0|
impacts 1e3 allowed|$cmd|--impacts|1e3|
impacts 10.5 allowed|$cmd|--impacts|10.5|
impacts 2000000000 allowed|$cmd|--impacts|2000000000|
impacts 99999999999999999999 allowed|$cmd|--impacts|99999999999999999999|
impacts 12abc allowed|$cmd|--impacts|12abc|
impacts allowed|$cmd|--impacts||
impacts 10 allowed|$cmd|--impacts| 10|
transient -5 allowed|$cmd|--transient|-5|
transient 1e12 allowed|$cmd|--transient|1e12|
transient 5000000000 allowed|$cmd|--transient|5000000000|
ROWS
done

table <<'ROWS'
# --- orbit, flow, attractors, lyap --------------------------------------------
per-period 0 allowed|flow|--per-period|0|
per-period -3 allowed|flow|--per-period|-3|
per-period 1000001 allowed|flow|--per-period|1000001|
per-period 2.5 allowed|flow|--per-period|2.5|
samples 0 allowed|attractors|--samples|0|
samples -10 allowed|attractors|--samples|-10|
samples 10000001 allowed|attractors|--samples|10000001|
samples abc allowed|attractors|--samples|abc|
max-impacts 0 allowed|attractors|--max-impacts|0|
max-impacts 99 allowed|attractors|--max-impacts|99|
max-impacts 1000000000 allowed|attractors|--max-impacts|1000000000|
vmin nan allowed|attractors|--vmin|nan|
vmax 3x allowed|attractors|--vmax|3x|
vmax 1e7 allowed|attractors|--vmax|1e7|
every 0 allowed|lyap|--series|--every|0|
every -1 allowed|lyap|--series|--every|-1|
vmin vmax allowed|attractors|--vmin|1|--vmax|0|
vmin vmax allowed|attractors|--vmin|3|
vmin vmax allowed|attractors|--vmin|0.5|--vmax|0.5|
sigma 0.1 allowed|attractors|--sigma|0.1|
v0 1|attractors|--v0|1|
tau0 2|attractors|--tau0|2|
json series|lyap|--json|--series|
every 10 allowed|lyap|--every|10|
json|attractors|--json=1|
json|lyap|--json=yes|
# --- basin ---------------------------------------------------------------------
sigma allowed 0|basin|--sigma|0.1|
width 0 allowed|basin|--width|0|
width 20001 allowed|basin|--width|20001|
height abc allowed|basin|--height|abc|
too many cells allowed|basin|--width|20000|--height|20000|
v0 3:-3 inverted allowed|basin|--v0|3:-3|
v0 1:1 empty|basin|--v0|1:1|
v0 nan:1 allowed|basin|--v0|nan:1|
v0 1 range|basin|--v0|1|
v0 -3: range|basin|--v0|-3:|
tau0 abc range|basin|--tau0|abc|
tau0 0:1e10 allowed|basin|--tau0|0:1e10|
tile 3/2 allowed|basin|--tile|3/2|--out|{O}/x.tile|
tile 0/2 allowed|basin|--tile|0/2|--out|{O}/x.tile|
tile 1/0 allowed|basin|--tile|1/0|--out|{O}/x.tile|
tile a/b K/N|basin|--tile|a/b|--out|{O}/x.tile|
tile 1/2/3 K/N|basin|--tile|1/2/3|--out|{O}/x.tile|
tile 1/700 rows|basin|--tile|1/700|--out|{O}/x.tile|
tile out|basin|--tile|1/2|
tile csv json merge|basin|--tile|1/2|--out|{O}/x.tile|--json|
out - file|basin|--tile|1/2|--out|-|
out x.png format .pgm .ppm|basin|--out|{O}/x.png|
out - file|basin|--out|-|
out /nonexistent/x.pgm no such directory|basin|--out|/nonexistent/x.pgm|
csv empty file name|basin|--csv||
csv /tmp directory|basin|--csv|/tmp|
csv - json stdout|basin|--csv|-|--json|
box 0 allowed|basin|--box|0|
box 11 larger allowed|basin|--width|10|--height|10|--box|11|
same file|basin|--out|{O}/same.ppm|--csv|{O}/same.ppm|
max-impacts 0 allowed|basin|--max-impacts|0|
max-impacts 100000001 allowed|basin|--max-impacts|100000001|
attr-samples 0 allowed|basin|--attr-samples|0|
threads 257 allowed|basin|--threads|257|
threads -1 allowed|basin|--threads|-1|
quiet|basin|--quiet=1|
# --- uncertainty ----------------------------------------------------------------
samples 0 allowed|uncertainty|--samples|0|
eps-min 0 allowed|uncertainty|--eps-min|0|
eps-max 2 allowed|uncertainty|--eps-max|2|
eps-min eps-max inverted|uncertainty|--eps-min|0.1|--eps-max|0.01|
eps-count 0 allowed|uncertainty|--eps-count|0|
eps-count 65 allowed|uncertainty|--eps-count|65|
bootstrap -1 allowed|uncertainty|--bootstrap|-1|
csv - json stdout|uncertainty|--csv|-|--json|
csv empty file name|uncertainty|--csv||
csv /nonexistent/u.csv no such directory|uncertainty|--csv|/nonexistent/u.csv|
sigma allowed 0|uncertainty|--sigma|0.1|
v0 2:1 inverted|uncertainty|--v0|2:1|
tau0 x range|uncertainty|--tau0|x|
threads x allowed|uncertainty|--threads|x|
# --- merge -------------------------------------------------------------------------
no tile files|merge|
no tile files|merge|--json|
out x.png format|merge|/etc/hostname|--out|{O}/x.png|
csv - json stdout|merge|/etc/hostname|--csv|-|--json|
box 0 allowed|merge|/etc/hostname|--box|0|
cannot read /nonexistent-tile|merge|/nonexistent-tile|
/etc/hostname not a valid tile|merge|/etc/hostname|
out /etc/hostname is the tile|merge|/etc/hostname|--out|/etc/hostname|
out - file|merge|/etc/hostname|--out|-|
csv /tmp directory|merge|/etc/hostname|--csv|/tmp|
foo|merge|--foo|
# --- hop ---------------------------------------------------------------------------
sigma empty allowed|hop|--sigma||
sigma abc not a number|hop|--sigma|abc|
sigma 0.1:0.2 LO:HI:COUNT|hop|--sigma|0.1:0.2|
sigma 0:0.1:3 (0, 1)|hop|--sigma|0:0.1:3|
sigma 0.2:0.1:3 below|hop|--sigma|0.2:0.1:3|
sigma 0.01:0.1:1 count|hop|--sigma|0.01:0.1:1|
sigma 0.01,,0.02 empty item|hop|--sigma|0.01,,0.02|
sigma 1.5 range allowed|hop|--sigma|1.5|
seeds 0 allowed|hop|--seeds|0|
impacts 0 allowed|hop|--impacts|0|
start X1 allowed|hop|--start|X1|
start allowed|hop|--start||
tol 0 allowed|hop|--tol|0|
tol 2 allowed|hop|--tol|2|
confirm 0 allowed|hop|--confirm|0|
threads 300 allowed|hop|--threads|300|
json|hop|--json=1|
too much work|hop|--seeds|1000|--impacts|10000000000|
default start A no periodic attractor IC|hop|--gamma|10|--impacts|100|--seeds|1|--sigma|0.01|
start B no periodic attractor|hop|--alpha|0.05|--start|B|--impacts|100|--seeds|1|--sigma|0.01|
hop rare|hop|--rare=1|
# --- orbit --replay ------------------------------------------------------------------
replay /nonexistent/r.csv cannot open allowed|orbit|--replay|/nonexistent/r.csv|
replay /etc/hostname not a rattle orbit CSV allowed|orbit|--replay|/etc/hostname|
replay|orbit|--replay|
# --- continue, saddle, crisis ----------------------------------------------------------
to missing allowed|continue|--from|A|
to abc allowed|continue|--to|abc|
to 1e7 allowed|continue|--to|1e7|
param delta allowed alpha beta gamma r|continue|--param|delta|--to|1|
from Z allowed IC|continue|--from|Z|--to|1.9|
from AB allowed IC|continue|--from|AB|--to|1.9|
step 0 allowed|continue|--to|1.9|--step|0|
max-step 1 allowed|continue|--to|1.9|--max-step|1|
max-step step allowed|continue|--to|1.9|--step|0.01|--max-step|0.001|
max-points 1 allowed|continue|--to|1.9|--max-points|1|
transient 99 allowed|continue|--to|1.9|--transient|99|
no-switch|continue|--to|1.9|--no-switch=1|
samples 0 allowed|saddle|--samples|0|
max-impacts 99 allowed|saddle|--max-impacts|99|
far 2 allowed|saddle|--far|2|
capture far allowed|saddle|--capture|0.1|--far|0.01|
vmin vmax allowed|saddle|--vmin|3|
eps-min|saddle|--eps-min|1e-5|
points - file|saddle|--points|-|
points /nonexistent/p.csv no such directory|saddle|--points|/nonexistent/p.csv|
points|crisis|--points|{O}/p.csv|
from Z allowed|crisis|--from|Z|
to alpha allowed|crisis|--to|2.5|
eps-min eps-max allowed|crisis|--eps-min|1e-4|--eps-max|1e-5|
eps-count 2 allowed|crisis|--eps-count|2|
eps-count 33 allowed|crisis|--eps-count|33|
lam-impacts 999 allowed|crisis|--lam-impacts|999|
# --- safe ------------------------------------------------------------------------------
grid 10 allowed|safe|--grid|10|
grid x allowed|safe|--grid|x|
grid-start grid allowed|safe|--grid|1024|--grid-start|2048|
controls 0 allowed|safe|--controls|0|
time-limit 0 allowed|safe|--time-limit|0|
target 1.5 allowed|safe|--target|1.5|
witness-dir /nonexistent no such directory|safe|--witness-dir|/nonexistent|
witness-dir /etc/hostname not a directory|safe|--witness-dir|/etc/hostname|
alpha 1.9:1.8:4 LO:HI:N allowed|safe|--alpha|1.9:1.8:4|
alpha 1.9:2.0:1 LO:HI:N allowed|safe|--alpha|1.9:2.0:1|
alpha 1.9:2.0 LO:HI:N allowed|safe|--alpha|1.9:2.0|
plot LO:HI:N allowed|safe|--plot|{O}/p.txt|
plot p.png format allowed|safe|--alpha|1.98:1.99:2|--plot|{O}/p.png|
plot - allowed|safe|--alpha|1.98:1.99:2|--plot|-|
plot /nonexistent no such directory|safe|--alpha|1.98:1.99:2|--plot|/nonexistent/p.txt|
size 10x5 allowed|safe|--size|10x5|
size 100 allowed|safe|--size|100|
# --- bifurcation ---------------------------------------------------------------------
alpha alpha-min alpha-max|bifurcation|--alpha|2|
alpha-min -1 allowed|bifurcation|--alpha-min|-1|
alpha-max below alpha-min|bifurcation|--alpha-min|2.4|--alpha-max|2.3|
columns 0 allowed|bifurcation|--columns|0|
columns 100001 allowed|bifurcation|--columns|100001|
points 0 allowed|bifurcation|--points|0|
columns points too much|bifurcation|--columns|100000|--points|1000|
follow follow-down choose|bifurcation|--follow|--follow-down|
cycle-tol 0 allowed|bifurcation|--cycle-tol|0|
transient -1 allowed|bifurcation|--transient|-1|
threads 257 allowed|bifurcation|--threads|257|
summary|bifurcation|--summary=yes|
# --- snapshot --------------------------------------------------------------------------
missing VIEW|snapshot|--out|{O}/x.txt|
unknown view nosuch|snapshot|nosuch|--out|{O}/x.txt|
missing out|snapshot|dashboard|
out x.png unknown format|snapshot|dashboard|--out|{O}/x.png|
out /nonexistent/x.txt no such directory|snapshot|dashboard|--out|/nonexistent/x.txt|
out /tmp directory|snapshot|dashboard|--out|/tmp|
size 0x10 allowed|snapshot|dashboard|--size|0x10|--out|{O}/x.txt|
size 10 WxH|snapshot|dashboard|--size|10|--out|{O}/x.txt|
size 2000x10 allowed|snapshot|dashboard|--size|2000x10|--out|{O}/x.txt|
size 10x10 WxH|snapshot|dashboard|--size| 10x10|--out|{O}/x.txt|
theme blue allowed dark light|snapshot|dashboard|--theme|blue|--out|{O}/x.txt|
depth 16 allowed|snapshot|dashboard|--depth|16|--out|{O}/x.txt|
impacts -1 allowed|snapshot|dashboard|--impacts|-1|--out|{O}/x.txt|
format png allowed txt|snapshot|dashboard|--format|png|--out|{O}/x.txt|
transient -1 allowed 0 1000000000|snapshot|lyapunov|--transient|-1|--out|{O}/x.txt|
transient 1e10 allowed 0 1000000000|snapshot|lyapunov|--transient|1e10|--out|{O}/x.txt|
transient 2000000000 allowed|snapshot|section|--transient|2000000000|--out|{O}/x.txt|
transient 5k whole allowed|snapshot|section|--transient|5k|--out|{O}/x.txt|
transient|snapshot|section|--out|{O}/x.txt|--transient|
transient allowed|snapshot|section|--transient||--out|{O}/x.txt|
# --- the explorer (checked before the terminal is touched) ---------------------------
theme blue allowed dark light|explore|--theme|blue|
theme blue allowed|--theme|blue|
fps 0 allowed|explore|--fps|0|
fps 121 allowed|--fps|121|
depth 7 allowed auto|explore|--depth|7|
speed 0 allowed max|explore|--speed|0|
speed fast allowed|explore|--speed|fast|
snapshot-dir /nonexistent no such directory|explore|--snapshot-dir|/nonexistent|
snapshot-dir /etc/hostname not a directory|explore|--snapshot-dir|/etc/hostname|
max-rate -1 allowed|explore|--max-rate|-1|
frames 0 allowed|explore|--frames|0|
transient -1 allowed 0 1000000000|explore|--transient|-1|
basin-grid 1 allowed 0 (no grid) or 2 to 4096|explore|--basin-grid|1|
basin-grid 4097 allowed|explore|--basin-grid|4097|
basin-grid -3 allowed|explore|--basin-grid|-3|
basin-grid 2.5 whole allowed|explore|--basin-grid|2.5|
basin-grid allowed|explore|--basin-grid||
transient 1.5 whole allowed|--transient|1.5|
transient 1000000001 allowed|explore|--transient|1000000001|
fps RATTLE_FPS 500 allowed|env:RATTLE_FPS=500|explore|
theme RATTLE_THEME blue allowed|env:RATTLE_THEME=blue|explore|
fps RATTLE_FPS 20x allowed|env:RATTLE_FPS=20x|
# --- the hidden generators ------------------------------------------------------------
extra|manpage|extra|
foo|manpage|--foo|
missing SHELL bash zsh|completion|
unknown shell fish bash zsh|completion|fish|
zsh|completion|bash|zsh|
# --- the dispatcher ----------------------------------------------------------------------
nosuch|nosuch|
orbits|orbits|--impacts|3|
ROWS

# --- the same under ASan + UBSan (a selection) -------------------------------------------
# The common options are parsed by the one table-driven parser (cli_parse)
# for every command, so their rows run under ASan for one command; the rows
# below add each command's own options and checks.  (An ASan start costs
# about 0.1 CPU-s, eight times a plain one.)
if [ -x "$ASAN_RATTLE" ]; then
    BIN=$ASAN_RATTLE
    common_rows orbit >"$TMPD/rows"
    table <"$TMPD/rows"
    table <<'ROWS'
impacts 99999999999999999999 allowed|orbit|--impacts|99999999999999999999|
per-period 0 allowed|flow|--per-period|0|
vmin vmax allowed|attractors|--vmin|1|--vmax|0|
json series|lyap|--json|--series|
same file|basin|--out|{O}/same.ppm|--csv|{O}/same.ppm|
tile a/b K/N|basin|--tile|a/b|--out|{O}/x.tile|
sigma 0.01,,0.02 empty item|hop|--sigma|0.01,,0.02|
size 10 WxH|snapshot|dashboard|--size|10|--out|{O}/x.txt|
fps RATTLE_FPS 500 allowed|env:RATTLE_FPS=500|explore|
unknown shell fish bash zsh|completion|fish|
max-step step allowed|continue|--to|1.9|--step|0.01|--max-step|0.001|
alpha 1.9:2.0 LO:HI:N allowed|safe|--alpha|1.9:2.0|
plot LO:HI:N allowed|safe|--plot|{O}/p.txt|
plot p.png format allowed|safe|--alpha|1.98:1.99:2|--plot|{O}/p.png|
plot - allowed|safe|--alpha|1.98:1.99:2|--plot|-|
plot /nonexistent no such directory|safe|--alpha|1.98:1.99:2|--plot|/nonexistent/p.txt|
size 10x5 allowed|safe|--size|10x5|
size 100 allowed|safe|--size|100|
replay /etc/hostname not a rattle orbit CSV allowed|orbit|--replay|/etc/hostname|
nosuch|nosuch|
ROWS
else
    skip "$ASAN_RATTLE not built: ASan rows not run (make build/asan/rattle)"
fi
echo "rows run: $ROWS"
finish
