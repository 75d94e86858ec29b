#!/bin/sh
# Golden screens: the explorer in a detached tmux, driven into a few
# deterministic states, captured with capture-pane and compared line by line
# with the committed screens tests/golden/*.txt (as tmux's own regress suite
# compares capture-pane output with expected text).
#
# Deterministic because nothing depends on timing: every state starts paused
# (--paused; the trajectory advances only with '.', one impact per key),
# background work (attractors, the bifurcation diagram) runs to completion
# before the capture, and the capture is taken once the screen has stopped
# changing.  Text only (capture-pane without -e): colours are not compared.
#
#   sh tests/golden/test_golden.sh                 compare (a test suite)
#   sh tests/golden/test_golden.sh --regenerate    rewrite tests/golden/*.txt
#   make golden                                    the same as --regenerate
#
# When a change to the explorer changes a screen on purpose: make golden,
# look at `git diff tests/golden`, commit.  On a mismatch the screen seen is
# kept in build/test-logs/golden/NAME.txt and the diff is printed.
cd "$(dirname "$0")/../.." || exit 2
SUITE=golden
REGEN=0
[ "${1:-}" = --regenerate ] && REGEN=1
. tests/tui/lib.sh

GOLD=tests/golden
SEEN=build/test-logs/golden
mkdir -p "$SEEN"

# settle NAME PATTERN FILE [SECONDS]: once the pane shows PATTERN (within
# SECONDS, default 30), wait until it stops changing and copy it to FILE;
# status 1 if it never did
settle() {
    wait_for "$1" "$2" "${4:-30}" || return 1
    wait_still "$1" 30 1 || return 1
    cp "$TMPD/still.txt" "$3"
}

# golden NAME PATTERN [SECONDS]: compare the settled screen of session NAME
# (once it shows PATTERN) with $GOLD/NAME.txt
golden() {
    _t0=$(date +%s)
    if ! settle "$1" "$2" "$SEEN/$1.txt" "${3:-30}"; then
        cap "$1" >"$SEEN/$1.txt"
        fail "$1: the screen did not settle on '$2' (see $SEEN/$1.txt)"
        return
    fi
    _t=$(($(date +%s) - _t0))
    [ -z "${MASK:-}" ] || $MASK "$SEEN/$1.txt"
    if [ "$REGEN" -eq 1 ]; then
        if cmp -s "$SEEN/$1.txt" "$GOLD/$1.txt"; then
            echo "unchanged $GOLD/$1.txt"
        else
            cp "$SEEN/$1.txt" "$GOLD/$1.txt"
            echo "wrote     $GOLD/$1.txt"
        fi
        pass "$1: regenerated (${_t} s)"
    elif [ ! -f "$GOLD/$1.txt" ]; then
        fail "$1: no $GOLD/$1.txt (make golden writes it)"
    elif diff -u "$GOLD/$1.txt" "$SEEN/$1.txt" >"$TMPD/diff"; then
        pass "$1: matches $GOLD/$1.txt (${_t} s)"
    else
        fail "$1: differs from $GOLD/$1.txt (- expected, + seen; make golden regenerates)"
        head -n 60 "$TMPD/diff"
    fi
}

# ---- the dashboard at 100x30: two columns, two rows, before the first impact --
start dashboard-100x30 100 30 "$RATTLE --paused"
golden dashboard-100x30 'n=0 .*total=0 '

# ---- the help overlay over it ------------------------------------------------
keys dashboard-100x30 '?'
tm rename-session -t dashboard-100x30 help-100x30
golden help-100x30 'rattle keys'
tm kill-session -t help-100x30

# ---- the impact section maximised, after 40 impacts stepped with '.' ---------
start section-40-impacts 100 30 "$RATTLE --paused"
settle section-40-impacts 'n=0 .*total=0 ' "$TMPD/first.txt"
keys section-40-impacts 2 z
for i in 1 2 3 4; do keys section-40-impacts . . . . . . . . . .; done
golden section-40-impacts 'n=40 .*total=40 '
tm kill-session -t section-40-impacts

# ---- the wide dashboard at 200x60: two panes on top, three below ------------
# The bifurcation diagram (pane 5, bottom right) fills in the background and
# in a paused explorer stops partway, at a point that depends on timing: its
# pane is cut off from the comparison, from its header row down to the
# status line (everything right of column 134, the pane's left edge).
mask_bifurcation() { # FILE
    _h=$(grep -n 'bifurcation diagram' "$1" | head -n 1 | cut -d: -f1)
    _s=$(grep -n '^α=' "$1" | head -n 1 | cut -d: -f1)
    [ -n "$_h" ] && [ -n "$_s" ] || return 0
    LC_ALL=C.UTF-8 sed -E "$((_h + 1)),$((_s - 1))s/^(.{134}).*/\1/" "$1" >"$1.m" && mv "$1.m" "$1"
}
start dashboard-200x60 200 60 "$RATTLE --paused --threads 2"
MASK=mask_bifurcation golden dashboard-200x60 'n=0 .*PAUSED'
tm kill-session -t dashboard-200x60

# ---- below 40x12: the plain message --------------------------------------------
start too-small-30x8 30 8 "$RATTLE --paused"
golden too-small-30x8 'too small'
tm kill-session -t too-small-30x8

finish
