#!/bin/sh
# The explorer driven as a person would, in a detached tmux on a private
# socket (STYLE.md habit 13): keys sent with send-keys, the screen read
# with capture-pane.  Every wait polls the pane until a deadline; no fixed
# sleep is an assertion.  Run from the repository root (tests/run.sh does).
cd "$(dirname "$0")/../.." || exit 2
SUITE=tui-explorer
. tests/tui/lib.sh

# ---- starts and draws braille -------------------------------------------
start main 160 48 "./rattle --speed 2000 --basin-grid 0"
check "starts and draws braille plots" wait_for main "$BRAILLE"
check "status line shows the paper's alpha" wait_for main 'α=1.985 '
check "status line shows n=<count>" wait_for main 'n=[0-9]'
check "dashboard shows several views" shows main 'time series' 'impact section'

# ---- ] nudges alpha ------------------------------------------------------
keys main ']'
check "] changes alpha 1.985 -> 1.986 in the status line" wait_for main 'α=1.986 '
check "the nudge starts a new epoch" wait_for main 'epoch=1'
keys main '['
check "[ brings it back to 1.985" wait_for main 'α=1.985 '

# ---- space pauses -------------------------------------------------------
keys main ' '
if wait_for main 'PAUSED'; then
    a=$(count_of main)
    sleep 0.5
    b=$(count_of main)
    if [ -n "$a" ] && [ "$a" = "$b" ]; then pass "space pauses: $a stays"; else fail "space pauses: '$a' then '$b'"; fi
else
    fail "space pauses: PAUSED not shown"
fi
a=$(count_of main)
keys main '.'
check "'.' steps one impact while paused ($a)" wait_gone main " $a " 10
keys main ' '
resumed() { lacks main PAUSED || { sleep 1; lacks main PAUSED; }; }
check "space resumes" resumed

# ---- typed values -------------------------------------------------------
keys main ':alpha 1.95' Enter
check "typed :alpha 1.95 is applied" wait_for main 'α=1.95 '
keys main ':sigma 0.008' Enter
check "typed :sigma 0.008 is applied" wait_for main 'σ=0.008 '
keys main ':alpha oops' Enter
check "a bad value gives a message" wait_for main "alpha 'oops': not a number"
check "... and is not applied" wait_for main 'α=1.95 '
keys main ':seed 7' Enter
check "typed :seed 7 is applied" wait_for main 'seed=7 '
keys main ':ic -0.5 0.3 1.0' Enter
check "typed :ic is accepted" wait_for main ':ic -0.5 0.3 1.0'

# ---- help overlay ---------------------------------------------------------
keys main '?'
check "? shows the help overlay" wait_for main 'rattle keys'
keys main Escape
check "any key closes it" wait_gone main 'rattle keys' 10

# ---- views: Tab, z, digits ------------------------------------------------
keys main 'z'
check "z maximises the focused view" wait_gone main 'impact section' 10
keys main Tab
check "Tab shows the next view" wait_for main 'impact section'
keys main '5'
check "5 selects the bifurcation diagram" wait_for main 'bifurcation diagram'
check "... which fills in" wait_for main 'zoom 0' 30
keys main 'z'

# ---- snapshot key ----------------------------------------------------------
tm kill-session -t main
# (no basin grid: the snapshot key and the resizes do not read it)
start snap 120 40 "./rattle --snapshot-dir $TMPD --paused --basin-grid 0"
wait_for snap 'n=' >/dev/null
keys snap 'p'
check "p saves a snapshot and shows its name" wait_for snap 'snapshot saved: .*rattle-snap-1'
check "... as .txt, .ans and .svg" sh -c "test -s $TMPD/rattle-snap-1.txt && test -s $TMPD/rattle-snap-1.ans && test -s $TMPD/rattle-snap-1.svg"
keys snap ' '
check "paused start resumes with space" wait_for snap 'speed=max'

# ---- resize ----------------------------------------------------------------
tm resize-window -t snap -x 40 -y 12
check "resize to 40x12 keeps drawing" wait_for snap "$BRAILLE"
check "... with the status line" wait_for snap 'n=[0-9]'
check "... not 'too small'" lacks snap 'too small'
tm resize-window -t snap -x 30 -y 8
check "below 40x12: a plain message" wait_for snap 'terminal too small'
tm resize-window -t snap -x 200 -y 60
check "resize to 200x60 keeps drawing" wait_for snap "$BRAILLE"
check "... as a 3-column dashboard" wait_for snap 'bifurcation diagram'
check "... full width" sh -c "tmux -L $SOCK capture-pane -p -t snap | awk 'length > 150 { found = 1 } END { exit !found }'"

# ---- q exits 0, the shell is usable ------------------------------------------
keys snap 'q'
check "q exits with status 0" wait_for snap 'EXIT=0'
keys snap 'echo READY$((40+2))' Enter
check "the shell is usable afterwards (echo on, line mode)" wait_for snap 'READY42'
check "... and typed text is echoed" wait_for snap 'echo READY\$\(\(40\+2\)\)'

# ---- signals restore the terminal ----------------------------------------------
start sig 100 30 "./rattle --speed 2000 --basin-grid 0"
wait_for sig 'n=[0-9]' >/dev/null
keys sig C-c
check "Ctrl-C ends it (status 130)" wait_for sig 'EXIT=130'
keys sig 'echo CTRLC$((1+1))' Enter
check "... and the shell is usable" wait_for sig 'CTRLC2'
tm kill-session -t sig

start term 100 30 "./rattle --speed 2000 --basin-grid 0"
wait_for term 'n=[0-9]' >/dev/null
ppid=$(tm list-panes -t term -F '#{pane_pid}')
rpid=$(ps -o pid= --ppid "$ppid" 2>/dev/null | head -n 1 | tr -d ' ')
if [ -n "$rpid" ]; then
    # the pane runs sh -c, whose child is env -> rattle (env execs)
    kill -TERM "$rpid" 2>/dev/null
    check "SIGTERM ends it (status 143)" wait_for term 'EXIT=143'
    keys term 'echo TERM$((2+2))' Enter
    check "... and the shell is usable" wait_for term 'TERM4'
else
    fail "SIGTERM: could not find the explorer's pid"
fi
tm kill-session -t term

start segv 100 30 "ulimit -c 0; ./rattle --speed 2000 --basin-grid 0"
wait_for segv 'n=[0-9]' >/dev/null
ppid=$(tm list-panes -t segv -F '#{pane_pid}')
rpid=$(ps -o pid= --ppid "$ppid" 2>/dev/null | head -n 1 | tr -d ' ')
if [ -n "$rpid" ]; then
    kill -SEGV "$rpid" 2>/dev/null
    check "a crash signal (SIGSEGV) ends it (status 139)" wait_for segv 'EXIT=139'
    keys segv 'echo SEGV$((3+3))' Enter
    check "... and the terminal was restored (shell usable)" wait_for segv 'SEGV6'
else
    fail "SIGSEGV: could not find the explorer's pid"
fi
tm kill-session -t segv

# ---- ASCII mode -------------------------------------------------------------------
start ascii 120 40 "./rattle --ascii --speed 2000 --basin-grid 0"
wait_for ascii 'n=[0-9]' >/dev/null
check "--ascii draws" wait_for ascii 'alpha=1.985'
check "--ascii: no byte above 127 on the screen" sh -c "
    tmux -L $SOCK capture-pane -p -t ascii > $TMPD/ascii.txt
    [ \$(LC_ALL=C tr -d '\n\040-\176' < $TMPD/ascii.txt | wc -c) -eq 0 ]"
keys ascii q
check "--ascii quits with 0" wait_for ascii 'EXIT=0'
tm kill-session -t ascii

start cloc 100 30 "LANG=C LC_ALL=C ./rattle --speed 2000 --basin-grid 0"
check "a non-UTF-8 locale falls back to ASCII" wait_for cloc 'alpha=1.985'
check "... with no byte above 127" sh -c "
    tmux -L $SOCK capture-pane -p -t cloc > $TMPD/cloc.txt
    [ \$(LC_ALL=C tr -d '\n\040-\176' < $TMPD/cloc.txt | wc -c) -eq 0 ]"
keys cloc q
tm kill-session -t cloc

# (paced, no basin grid: these two check the start-up and exit of a colour mode)
start nocolor 100 30 "NO_COLOR=1 ./rattle --frames 20 --speed 2000 --basin-grid 0"
check "NO_COLOR runs and exits 0" wait_for nocolor 'EXIT=0'
tm kill-session -t nocolor

start light 100 30 "./rattle --theme light --frames 20 --speed 2000 --basin-grid 0"
check "--theme light runs and exits 0" wait_for light 'EXIT=0'
tm kill-session -t light

# ---- snapshots -------------------------------------------------------------------
check "snapshot .txt has the view's title" sh -c "
    $RATTLE snapshot timeseries --size 100x30 --impacts 2000 --out $TMPD/ts.txt &&
    grep -q 'time series' $TMPD/ts.txt && grep -q 'n=2000' $TMPD/ts.txt"
check "snapshot .svg starts with <svg" sh -c "
    $RATTLE snapshot dashboard --size 120x40 --impacts 2000 --out $TMPD/d.svg &&
    head -c 200 $TMPD/d.svg | grep -q '<svg'"
check "snapshot is deterministic" sh -c "
    $RATTLE snapshot section --size 80x24 --sigma 0.02 --seed 3 --out $TMPD/a.txt &&
    $RATTLE snapshot section --size 80x24 --sigma 0.02 --seed 3 --out $TMPD/b.txt &&
    cmp -s $TMPD/a.txt $TMPD/b.txt"
check "snapshot: unknown view is exit 2" sh -c "$RATTLE snapshot nosuch --out $TMPD/x.txt 2>/dev/null; [ \$? -eq 2 ] && [ ! -e $TMPD/x.txt ]"

# ---- the explorer under ASan + UBSan ------------------------------------------------
if [ -x "$ASAN_RATTLE" ]; then
    # paced at 40000 impacts/s: the 60 frames (>= 3 s at the 20 fps cap)
    # still see the 65536-impact ring wrap; a 2 x 16 x 16 basin grid, whose
    # worker runs and finishes within them (a default one would run all
    # through them, never to its end)
    start asan 160 48 "ASAN_OPTIONS=detect_leaks=1 $ASAN_RATTLE --frames 60 --speed 40000 --basin-grid 16"
    check "explorer under ASan/UBSan (--frames 60) exits 0" wait_for asan 'EXIT=0' 90
    tm kill-session -t asan 2>/dev/null
    start asan2 120 40 "ASAN_OPTIONS=detect_leaks=1 $ASAN_RATTLE --frames 40 --sigma 0.03 --fps 60"
    keys asan2 ']' ':alpha 1.95' Enter Tab z '5' 'x' Right Enter ' ' '.' 'c' 'r' 'n' '<' '>' '?' Escape
    check "ASan explorer with keys exits 0" wait_for asan2 'EXIT=0' 90
    tm kill-session -t asan2 2>/dev/null
else
    fail "ASan explorer: $ASAN_RATTLE missing (make build/asan/rattle)"
fi

finish
