#!/bin/sh
# The basin map (6) and the uncertainty plot (7) driven in a detached tmux on
# a private socket, as a person would: keys with send-keys, the screen read
# with capture-pane.  Every wait polls the pane until a deadline; no fixed
# sleep is an assertion.  Small panes (96x30: one view at a time) keep the
# background jobs short on a shared machine.  Run from the repository root.
cd "$(dirname "$0")/../.." || exit 2
SUITE=tui-basins
. tests/tui/lib.sh

# ---- 6: the basin map --------------------------------------------------------------
start main 96 30 "./rattle --threads 2 --speed 2000 --basin-grid 0"
check "the explorer starts" wait_for main 'n=[0-9]'
keys main '6'
check "6 shows the basin view" wait_for main 'basins of attraction'
check "... with a half-block picture (U+2580 / U+2584)" wait_for main "$HALF" 30
check "... and a progress indicator" wait_for main '[0-9]x[0-9]* [0-9][0-9]?[0-9]?%'
check "... that reaches 100%" wait_for main '[0-9]x[0-9]* 100%' 90
check "... with the fractions of A and B" shows main 'A  *[0-9.]*%' 'B  *[0-9.]*%'
check "the whole section is shown" wait_for main 'v₀ -3\.\.3'

# ---- zoom box by keys ------------------------------------------------------------------
# the first 70 bytes of the line under the last axis corner: the x labels
xlabels() { cap main | LC_ALL=C awk 'p { l = $0 } { p = index($0, "└") > 0; if (p) l = $0 }
    END { print substr(l, 1, 70) }'; }
xlabels_changed() { _l=$(xlabels); [ -n "$_l" ] && [ "$_l" != "$xl0" ]; }
xl0=$(xlabels)
keys main 'x'
check "x opens the zoom box" wait_for main 'box \(Enter zooms\)'
keys main '-' '-' Right Enter
check "Enter zooms: zoom 1" wait_for main 'zoom 1'
check "... the v0 range shown changed" wait_gone main 'v₀ -3\.\.3'
check "... the x axis labels changed" poll 15 xlabels_changed
check "... and the box is recomputed to 100%" wait_for main '[0-9]x[0-9]* 100%' 90
keys main 'u'
check "u goes back to the whole section" wait_for main 'v₀ -3\.\.3'

# ---- the cursor and Enter ----------------------------------------------------------------
e0=$(epoch_of main)
keys main Up Up Right
keys main Enter
check "Enter starts the trajectory at the cursor (message)" wait_for main 'start at s0=-0.5 v0='
check "... in a new epoch (after $e0)" wait_gone main "$e0( |\$)" 15
check "the overlay counts the crossings of the new epoch" wait_for main 'epoch [1-9][0-9]*: [1-9]'
keys main 'o'
check "o turns the overlay off" wait_for main 'overlay \(o\) off'

# ---- 7: the uncertainty plot -------------------------------------------------------------
keys main '7'
check "7 shows the uncertainty plot" wait_for main 'uncertainty exponent'
check "... with progress" wait_for main 'N=[0-9]*  [0-9]*%'
check "... and eventually an exponent with its bootstrap error" \
    wait_for main 'ϖ = [0-9.-]* ± [0-9.]* \(fit\) ± [0-9.]* \(bootstrap\)' 120
keys main 'q'
check "q exits with status 0" wait_for main 'EXIT=0'
tm kill-session -t main

# ---- ASCII mode ---------------------------------------------------------------------
start ascii 96 30 "./rattle --ascii --threads 2 --speed 2000 --basin-grid 0"
wait_for ascii 'n=[0-9]' >/dev/null
keys ascii '6'
check "--ascii: the basin view draws to 100%" wait_for ascii '[0-9]x[0-9]* 100%' 90
check "--ascii: the map uses the fallback glyphs" wait_for ascii '[#=][#=][#=]'
check "--ascii: no byte above 127 on the screen" sh -c "
    tmux -L $SOCK capture-pane -p -t ascii > $TMPD/ascii.txt
    [ \$(LC_ALL=C tr -d '\n\040-\176' < $TMPD/ascii.txt | wc -c) -eq 0 ]"
keys ascii '7'
check "--ascii: the uncertainty plot shows the exponent" wait_for ascii 'exponent = [0-9.-]*' 120
check "--ascii: still no byte above 127" sh -c "
    tmux -L $SOCK capture-pane -p -t ascii > $TMPD/ascii7.txt
    [ \$(LC_ALL=C tr -d '\n\040-\176' < $TMPD/ascii7.txt | wc -c) -eq 0 ]"
keys ascii 'q'
check "--ascii quits with 0" wait_for ascii 'EXIT=0'
tm kill-session -t ascii

finish
