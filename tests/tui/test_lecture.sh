#!/bin/sh
# The lecture, as a lecturer gives it: the Fig. 6 presets at their
# watchable pace, hops showing within a stated time; the tour ending on
# the answer (views 8 and 9); help that pages at 80x24 and that q closes;
# without colour, letters where colour carried the meaning; Greek captions
# in UTF-8 and spelt out in ASCII.  In a detached tmux on a private socket
# (tests/tui/lib.sh); every wait polls until a deadline, and the deadlines
# are generous: the times are printed, not asserted (speed belongs to
# make bench).  Run from the repository root (tests/run.sh does).
cd "$(dirname "$0")/../.." || exit 2
SUITE=tui-lecture
. tests/tui/lib.sh

UTF="TERM=xterm-256color LANG=C.UTF-8 LC_ALL=C.UTF-8"
start() { # NAME W H ENV OPTIONS (the environment varies here, so not lib.sh's start)
    tm new-session -d -s "$1" -x "$2" -y "$3" \
        "env $4 sh -c '$RATTLE --basin-grid 0 $5; echo EXIT=\$?; exec sleep 600'"
    tm set-option -s exit-empty off 2>/dev/null
}
gone() { wait_gone "$@"; } # NAME PATTERN [SECONDS]: the pane stops showing PATTERN
now_ds() { echo $(($(date +%s%N) / 100000000)); } # tenths of a second
secs() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", (b - a) / 10 }'; }

# ---- help at 80x24: pages, q closes it, the last line says where the keys are ----
start help 80 24 "$UTF" "--paused"
wait_for help 'n=[0-9]' >/dev/null
keys help '?'
check "? shows the help at 80x24" wait_for help 'rattle keys'
check "... with a page count (it scrolls)" wait_for help 'lines 1-[0-9]* of [0-9]'
keys help NPage
check "PgDn shows the next page" shows help 'lines [2-9][0-9]*-'
keys help End
check "End shows the last line: where the keys are documented" \
    wait_for help 'Also listed by: rattle explore --help'
keys help q
check "q in help closes the help" gone help 'rattle keys'
check "... and does not quit" sh -c "sleep 0.5; ! tmux -L $SOCK capture-pane -p -t help | grep -q 'EXIT='"
keys help q
check "q then quits (status 0)" wait_for help 'EXIT=0'
tm kill-session -t help

start help30 100 30 "$UTF" "--paused"
wait_for help30 'n=[0-9]' >/dev/null
keys help30 F1
check "F1 shows the help at 100x30, fitting the screen" wait_for help30 'lines 1-[0-9]* of'
tm kill-session -t help30

# ---- Fig. 6 at the lecture's pace: hops within a stated time ----------------------
start fig6 120 36 "$UTF" ""
wait_for fig6 'n=[0-9]' >/dev/null
keys fig6 F6
check "F6: sigma 0.005" wait_for fig6 'σ=0.005 '
check "... at 2k impacts/s" wait_for fig6 'speed=2k/s'
check "... Greek caption with the hint how to go flat out" wait_for fig6 'Fig. 6a: τ_n from A at σ 0.005'
check "... the hint: :speed max" wait_for fig6 'max flat out'
check "status shows the initial condition and the totals" wait_for fig6 'v0=0.5 τ0=1 n=[0-9]* total=[0-9]'
keys fig6 F6
t0=$(now_ds)
check "F6 again: sigma 0.008" wait_for fig6 'σ=0.008 '
check "... at 5k impacts/s" wait_for fig6 'speed=5k/s'
if wait_for fig6 'hops=[1-9]' 120; then
    t1=$(now_ds)
    pass "sigma 0.008: a hop within 120 s (seen after $(secs "$t0" "$t1") s)"
    echo "lecture: sigma 0.008 at 5k/s: first hop on screen $(secs "$t0" "$t1") s after F6"
else
    fail "sigma 0.008: no hop within 120 s"
fi
keys fig6 F6
t0=$(now_ds)
check "F6 a third time: sigma 0.010" wait_for fig6 'σ=0.01 '
check "... at 2k impacts/s" wait_for fig6 'speed=2k/s'
if wait_for fig6 'hops=[1-9]' 120; then
    t1=$(now_ds)
    pass "sigma 0.010: a hop within 120 s (seen after $(secs "$t0" "$t1") s)"
    echo "lecture: sigma 0.010 at 2k/s: first hop on screen $(secs "$t0" "$t1") s after F6"
else
    fail "sigma 0.010: no hop within 120 s"
fi
keys fig6 q
check "the lecture session quits with 0" wait_for fig6 'EXIT=0'
tm kill-session -t fig6

# ---- no colour: the residence as letters --------------------------------------------
start nc 120 36 "$UTF NO_COLOR=1" ""
wait_for nc 'n=[0-9]' >/dev/null
keys nc F6 F6 F6
check "NO_COLOR: the time series carries a letter strip of the residence" wait_for nc '^on *[AB~?]'
check "... with both A and B once the orbit hops" wait_for nc '^on.*A.*B|^on.*B.*A' 120
check "... and the header says what the letters mean" wait_for nc 'letters: attractor, ~ transient'
keys nc 8
check "NO_COLOR: the hop view's strip is letters too" wait_for nc '^ on: [AB~]'
keys nc q
tm kill-session -t nc

# ---- the tour ends on the answer ------------------------------------------------------
start tour 120 36 "$UTF" "--paused"
wait_for tour 'n=[0-9]' >/dev/null
i=0
while [ $i -lt 13 ]; do keys tour t; i=$((i + 1)); done
check "tour step 13: the hop statistics (view 8)" wait_for tour 'tour 13/14  The answer, 1/2'
check "... showing view 8" wait_for tour 'basin hopping: residences and hops'
keys tour t
check "tour step 14: the onset (view 9)" wait_for tour 'tour 14/14  The answer, 2/2'
check "... showing view 9" wait_for tour 'hop onset'
keys tour q
tm kill-session -t tour

# ---- the sigma ramp in wall-clock time, plotted against sigma -----------------------------
start ramp 120 36 "$UTF" "--speed 2000"
wait_for ramp 'n=[0-9]' >/dev/null
keys ramp ':ramp 10s' Enter
t0=$(now_ds)
check ":ramp 10s: the time series turns to sigma (tau_n and the cumulative hops)" \
    wait_for ramp 'hops \(cumulative\)'
check "... its x axis is sigma, 0 .. 0.02" wait_for ramp '0.010 .*0.015'
if wait_for ramp 'σ=0.02 ' 60; then
    t1=$(now_ds)
    pass "the ramp reached 0.02 in about 10 s of wall clock ($(secs "$t0" "$t1") s)"
else
    fail "the ramp did not reach 0.02 within 60 s"
fi
check "... and counted hops on the way" wait_for ramp 'hops=[1-9]'
keys ramp q
tm kill-session -t ramp

# ---- ASCII: captions spelt out ----------------------------------------------------------
start asc 120 36 "TERM=xterm-256color LANG=C LC_ALL=C" ""
wait_for asc 'n=[0-9]' >/dev/null
keys asc F6
check "ASCII: the caption says tau_n and sigma" wait_for asc 'Fig. 6a: tau_n from A at sigma 0.005'
keys asc q
tm kill-session -t asc

finish
