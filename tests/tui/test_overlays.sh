#!/bin/sh
# The continued branches over the bifurcation diagram (5), the continuation
# of the orbit under its cursor, the saddle's measure under the impact
# section (2) and the saddle's orbits on the basin map (6), driven in a
# detached tmux as a person would: keys with send-keys, the screen read
# with capture-pane; every wait polls the pane until a deadline.  Run from
# the repository root.
cd "$(dirname "$0")/../.." || exit 2
SUITE=tui-overlays
. tests/tui/lib.sh

start main 120 40 "./rattle --threads 2 --paused"
check "the explorer starts" wait_for main 'PAUSED'

# ---- 5: the branches ------------------------------------------------------------------
keys main '5' 'z'
check "5 z shows the bifurcation diagram full screen" wait_for main 'bifurcation diagram'
check "... with the continued branches and their legend" wait_for main '─ stable' 90
check "... unstable dotted, events marked" wait_for main '┄ unstable'
check "... the events counted in the header" wait_for main '[0-9][0-9]* events' 90
check "... and named on the plot" wait_for main 'fold'
# the cursor starts at (alpha 1.985, tau pi); four rows down it sits on A's
# impact at tau 2.925 (within the 0.15 the search allows, at any pane height)
keys main Down Down Down Down
keys main Enter
check "Enter continues the orbit under the cursor: A, its period and stability" \
    wait_for main 'continued α=1.985 τ=2.925: q=5 m=1 stable' 60
check "... with A's complex pair of multipliers and exponent" \
    wait_for main 'μ=-0\.5465±0\.1441i \(\|μ\|=0\.5652\), λ=-0\.114125 per impact'
check "the arrows moved the cursor, not the initial condition" wait_for main 'v0=0.5 τ0=1 '
keys main 'b'
check "b turns the branches off" wait_for main 'branches off \(b\)'
keys main 'b'
check "... and on again" wait_gone main 'branches off \(b\)'

# ---- 2: the saddle's measure ----------------------------------------------------------
keys main '2'
check "2 shows the impact section (full screen)" wait_for main 'impact section'
keys main 'm'
check "m computes the saddle's measure: its escape rate and exponent" \
    wait_for main 'saddle: κ=0\.0[0-9]* λ1=0\.[0-9]*' 180

# ---- 6: the saddle's orbits -----------------------------------------------------------
keys main '6'
check "6 shows the basin map" wait_for main 'basins of attraction'
keys main 's'
check "s draws the saddle's periodic orbits" wait_for main 'saddle orbits \(s\) on' 30
check "... found and counted" wait_for main '× [0-9]* orbits, [0-9]* pts' 180
check "... as crosses on the map" sh -c "tmux -L $SOCK capture-pane -p -t main | grep -c '×' | awk '\$1 > 5 {ok=1} END {exit !ok}'"

# ---- help -----------------------------------------------------------------------------
keys main '?'
check "the help opens" wait_for main 'Keys \(everywhere\)'
# page down until the bifurcation view's keys show (at most 6 pages)
help_has() {
    for _i in 1 2 3 4 5 6; do
        shows main "$1" && return 0
        keys main NPage
        sleep 0.3
    done
    shows main "$1"
}
check "the help lists Enter: continue the orbit under the cursor" \
    help_has 'continue the periodic orbit under the cursor'
check "... and b, the branches" help_has 'continued branches on / off'
keys main 'q'
check "q closes the help" wait_gone main 'Keys \(everywhere\)'
keys main 'q'
check "q exits with status 0" wait_for main 'EXIT=0' 30
finish
