#!/bin/sh
# Bad input to the core subcommands (orbit, flow, attractors, lyap): each
# case must exit with status 2, print exactly one line on stderr naming the
# option and the value (and what is allowed), and leave stdout empty.
# A selection is repeated under build/asan/rattle (ASan + UBSan) if built.
cd "$(dirname "$0")/../.." || exit 2
SUITE=cli-badinput
. tests/cli/lib.sh
set -f # needles and arguments are literal words, never globs

BIN=$RATTLE

# bad "needle needle ..." ARGS...: status 2, empty stdout, one stderr line
# containing every needle.
bad() {
    needles=$1
    shift
    "$BIN" "$@" >"$TMPD/out" 2>"$TMPD/err"
    st=$?
    why=""
    [ "$st" -eq 2 ] || why="$why status=$st"
    [ -s "$TMPD/out" ] && why="$why stdout-not-empty"
    # shell builtins only (this runs a few hundred times)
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

if [ ! -x "$RATTLE" ]; then
    fail "$RATTLE not built (run make)"
    finish
    exit 1
fi

# --- the common options, on every core command --------------------------
for cmd in orbit flow attractors lyap; do
    bad "alpha abc allowed" $cmd --alpha abc
    bad "alpha 1.5x allowed" $cmd --alpha 1.5x
    bad "alpha 1.5x allowed" $cmd --alpha=1.5x
    bad "alpha nan allowed" $cmd --alpha nan
    bad "alpha NaN allowed" $cmd --alpha NaN
    bad "alpha inf allowed" $cmd --alpha inf
    bad "alpha -infinity allowed" $cmd --alpha -infinity
    bad "alpha allowed" $cmd --alpha ""
    bad "alpha -1 allowed" $cmd --alpha -1
    bad "alpha 0x allowed" $cmd --alpha 0x
    bad "beta 0 allowed" $cmd --beta 0
    bad "beta -0.1 allowed" $cmd --beta -0.1
    bad "beta 1e400 allowed" $cmd --beta 1e400
    bad "gamma nan allowed" $cmd --gamma nan
    bad "r 0 allowed" $cmd --r 0
    bad "r 1 allowed" $cmd --r 1
    bad "r 1.5 allowed" $cmd --r 1.5
    bad "r -0.5 allowed" $cmd --r -0.5
    bad "s0 0.1 allowed" $cmd --s0 0.1
    bad "s0 -1.5 allowed" $cmd --s0 -1.5
    bad "s0 -0.5junk allowed" $cmd --s0 -0.5junk
    bad "seed -1 allowed" $cmd --seed -1
    bad "seed 1.5 allowed" $cmd --seed 1.5
    bad "seed abc allowed" $cmd --seed abc
    bad "seed 99999999999999999999999 allowed" $cmd --seed 99999999999999999999999
    bad "foo" $cmd --foo
    bad "foo" $cmd --foo=3
    bad "-x" $cmd -x
    bad "extra" $cmd extra
    bad "alpha" $cmd --alpha
done
for cmd in orbit flow lyap; do
    bad "sigma 1 allowed" $cmd --sigma 1
    bad "sigma -0.1 allowed" $cmd --sigma -0.1
    bad "sigma 2 allowed" $cmd --sigma 2
    bad "v0 1e999 allowed" $cmd --v0 1e999
    bad "v0 1,5 allowed" $cmd --v0 1,5
    bad "tau0 inf allowed" $cmd --tau0 inf
    bad "tau0 x allowed" $cmd --tau0 x
done

# --- counts ------------------------------------------------------------
for cmd in orbit flow lyap; do
    bad "impacts -1 allowed" $cmd --impacts -1
    bad "impacts 0 allowed" $cmd --impacts 0
    bad "impacts 1e3 allowed" $cmd --impacts 1e3
    bad "impacts 10.5 allowed" $cmd --impacts 10.5
    bad "impacts 2000000000 allowed" $cmd --impacts 2000000000
    bad "impacts 99999999999999999999 allowed" $cmd --impacts 99999999999999999999
    bad "impacts 12abc allowed" $cmd --impacts 12abc
    bad "impacts allowed" $cmd --impacts ""
    bad "transient -5 allowed" $cmd --transient -5
    bad "transient 1e12 allowed" $cmd --transient 1e12
    bad "transient 5000000000 allowed" $cmd --transient 5000000000
done
bad "per-period 0 allowed" flow --per-period 0
bad "per-period -3 allowed" flow --per-period -3
bad "per-period 1000001 allowed" flow --per-period 1000001
bad "per-period 2.5 allowed" flow --per-period 2.5
bad "samples 0 allowed" attractors --samples 0
bad "samples -10 allowed" attractors --samples -10
bad "samples 10000001 allowed" attractors --samples 10000001
bad "samples abc allowed" attractors --samples abc
bad "max-impacts 0 allowed" attractors --max-impacts 0
bad "max-impacts 99 allowed" attractors --max-impacts 99
bad "max-impacts 1000000000 allowed" attractors --max-impacts 1000000000
bad "vmin nan allowed" attractors --vmin nan
bad "vmax 3x allowed" attractors --vmax 3x
bad "vmax 1e7 allowed" attractors --vmax 1e7
bad "every 0 allowed" lyap --series --every 0
bad "every -1 allowed" lyap --series --every -1

# --- combinations that make no sense -------------------------------------
bad "vmin vmax allowed" attractors --vmin 1 --vmax 0
bad "vmin vmax allowed" attractors --vmin 3          # equal to the default vmax
bad "vmin vmax allowed" attractors --vmin 0.5 --vmax 0.5
bad "sigma 0.1 allowed" attractors --sigma 0.1
bad "v0 1" attractors --v0 1
bad "tau0 2" attractors --tau0 2
bad "json series" lyap --json --series
bad "every 10 allowed" lyap --every 10
bad "json" attractors --json=1
bad "json" lyap --json=yes

# --- the dispatcher --------------------------------------------------------
bad "nosuch" nosuch
bad "orbits" orbits --impacts 3

# --- the same under ASan + UBSan (a selection) -----------------------------
if [ -x "$ASAN_RATTLE" ]; then
    BIN=$ASAN_RATTLE
    for cmd in orbit flow attractors lyap; do
        bad "alpha 1.5x allowed" $cmd --alpha 1.5x
        bad "r 1 allowed" $cmd --r 1
        bad "seed -1 allowed" $cmd --seed -1
        bad "foo" $cmd --foo
        bad "extra" $cmd extra
        bad "alpha" $cmd --alpha
    done
    bad "impacts 99999999999999999999 allowed" orbit --impacts 99999999999999999999
    bad "per-period 0 allowed" flow --per-period 0
    bad "vmin vmax allowed" attractors --vmin 1 --vmax 0
    bad "json series" lyap --json --series
    bad "nosuch" nosuch
else
    skip "$ASAN_RATTLE not built: ASan cases (make build/asan/rattle)"
fi

finish
