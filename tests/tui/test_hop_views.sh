#!/bin/sh
# The explorer: the hop view (8), the onset view (9), the sigma
# ramp (S), the figure presets (F2..F8, g + digit) and the tour (t), in a
# detached tmux on a private socket.  Every wait polls the pane until a
# deadline; no fixed sleep is an assertion.  Run from the repository root.
cd "$(dirname "$0")/../.." || exit 2
SUITE=tui-hop-views
. tests/tui/lib.sh

# threads 1: the onset sweep shares the machine politely.  A 2 x 32 x 32
# basin grid: the worker fills a grid of any size the same way (its cells
# one by one, then "ready"); the default grid (2 x 256 x 256, ~5 CPU-s to
# fill) is seen switched on below, in a paused explorer, where its fill
# waits.
start main 160 48 "$RATTLE --threads 1 --speed 5000 --basin-grid 32"
check "explorer starts" wait_for main 'n=[0-9]'

# ---- hop view ----------------------------------------------------------------
keys main 8 z
check "8 shows the hop view" wait_for main 'basin hopping: residences and hops'
check "hop view shows the counters" wait_all main 30 'hop rate' 'mean residence' 'transient'
check "a basin grid (--basin-grid 32) is filled in the running explorer" \
    wait_for main 'basin grid ready' 120
start dflt 120 40 "$RATTLE --paused"
keys dflt 8 z
check "without --basin-grid the explorer has a grid: the hop view says it is filling" \
    wait_for dflt 'basin grid filling' 30
tm kill-session -t dflt 2>/dev/null
start nogrid 120 40 "$RATTLE --basin-grid 0 --paused"
keys nogrid 8 z
check "--basin-grid 0: the hop view says the grid is off" wait_for nogrid 'basin grid off' 30
tm kill-session -t nogrid 2>/dev/null
check "no hops without noise: rate shown as a 95% bound" wait_for main 'hops 0 .*95%' 30
keys main ':sigma 0.02' Enter
check ":sigma 0.02 gives hops > 0" wait_for main 'hops [1-9]' 40
check "hop view shows the attractor strip" wait_for main 'on: '

# ---- onset view ----------------------------------------------------------------
# (paused: the brute-force sweep, which these checks read, runs, and the
# safe-limit and rare-event job waits; the screenshots suite checks that
# job's results on the onset picture)
keys main ' '
check "space pauses before the onset view" wait_for main 'PAUSED'
keys main 9
check "9 shows the onset view" wait_for main 'hop onset'
check "onset view: the onset marker or the safe-noise sentence" \
    wait_for main 'onset *│|no hop below σ = .* in .* impacts; rate < .* per impact, 95%' 90
check "onset view states the safe-noise sentence" wait_for main 'no hop below σ = .* impacts; rate < .* per impact, 95%' 90

# ---- sigma ramp -------------------------------------------------------------
# (in the time series: the onset view off the screen cancels its safe-limit
# and rare-event job, which the checks of the status line do not need)
keys main 1 ' '
check "1 shows the time series" wait_for main 'time series'
check "space resumes" wait_gone main 'PAUSED' 10
keys main ':sigma 0.001' Enter
check "sigma set to 0.001" wait_for main 'σ=0.001 '
keys main S
check "S shows the ramp in the status line" wait_for main 'RAMP→0.02'
a=$(sigma_of main)
sigma_above() { _b=$(sigma_of main); [ -n "$_b" ] && awk -v a="$1" -v b="$_b" 'BEGIN { exit !(b > a) }'; }
check "sigma rises during the ramp (from $a)" poll 20 sigma_above "$a"
keys main S
check "a second S stops the ramp" wait_gone main 'RAMP→' 10
check "... and says so" wait_for main 'sigma ramp stopped'
keys main S
check "S again starts a new ramp" wait_for main 'RAMP→0.02'
keys main '+'
check "a manual sigma change stops the ramp" wait_gone main 'RAMP→' 10
keys main ':ramp 1e-10 0.03' Enter   # slow enough never to end during the check
check ":ramp RATE CEIL starts a ramp with that ceiling" wait_for main 'RAMP→0\.03\(\+1e-10'
keys main ':ramp off' Enter

# ---- presets -------------------------------------------------------------------
keys main F8
check "F8: alpha 1.95 in the status line" wait_for main 'α=1.95 '
check "F8: its caption" wait_for main 'Fig. 8: the chaotic attractor'
check "F8: sigma 0" wait_for main 'σ=0 '
keys main c
check "the caption goes at the next key" wait_gone main 'Fig\. 8:' 10
keys main F2
check "F2: the bifurcation diagram and its caption" wait_for main 'Fig. 2: τ mod 2π vs α'
check "F2: alpha 1.985" wait_for main 'α=1.985 '
keys main F3
check "F3: phase portrait of A" wait_for main 'Fig. 3a'
keys main F3
check "F3 again: B" wait_for main 'Fig. 3b'
keys main g 6
check "g 6: Fig. 6a at sigma 0.005" wait_all main 10 'σ=0.005 ' 'Fig. 6a'
keys main g 6
check "g 6 again: sigma 0.008" wait_for main 'σ=0.008 '
keys main F6
check "F6 again: sigma 0.01" wait_for main 'σ=0.01 '
keys main F6
check "F6 again: sigma 0.035" wait_for main 'σ=0.035 '
keys main F7
check "F7: Fig. 7a, sigma 0.005, impact section" wait_all main 10 'σ=0.005 ' 'Fig. 7a' 'impact section'
keys main F4
check "F4: Fig. 4 caption" wait_for main 'Fig. 4'
keys main F5
check "F5: Fig. 5 caption" wait_for main 'Fig. 5'

# ---- tour ----------------------------------------------------------------------
keys main t
check "t: tour step 1 is Fig. 2" wait_for main 'tour 1/14  Fig. 2'
keys main t
check "t: tour step 2 is Fig. 3a" wait_for main 'tour 2/14  Fig. 3a'
keys main t t t t t t t t t t
check "t x12: tour step 12 is Fig. 8 with alpha 1.95" wait_all main 10 'tour 12/14  Fig. 8' 'α=1.95 '
keys main '?'
check "help lists the preset keys" wait_for main 'F2-F8'
keys main Escape q
check "quits with status 0" wait_for main 'EXIT=0'

# ---- help text and snapshots ------------------------------------------------------
check "explore --help lists the tour and ramp keys" sh -c "$RATTLE explore --help 2>&1 | grep -q 'tour:' && $RATTLE explore --help 2>&1 | grep -q 'sigma ramp'"
check "snapshot of the hop view has its counters" sh -c "
    $RATTLE snapshot hop --size 100x30 --impacts 20000 --sigma 0.01 --out $TMPD/hop.txt &&
    grep -q 'mean residence' $TMPD/hop.txt && grep -q 'hops [1-9]' $TMPD/hop.txt"
# (the onset view's snapshot, with its sentence's numbers checked against
# rattle safe and rattle hop --rare, is checked in tests/screenshots.sh)

finish
