#!/bin/sh
# The onset view's safe limit and rare-event curve (src/tui/views/onset.c),
# in `rattle snapshot onset`: the sigma_safe..sigma_hop band is drawn, the
# AMS rate curve reaches rates far below what the brute-force sweep can
# show, and the sentence's numbers are those of the CLI for the same
# settings, computed independently here: sigma_safe of `rattle safe --grid
# 8192 --threads 1` for A -> B, and the A escape rate of `rattle hop --rare`
# at the snapshot's sigma (10^k = 1 / rate).
cd "$(dirname "$0")/../.." || exit 2
. tests/cli/lib.sh
SUITE=cli-hop-onset

SIG=0.008
"$RATTLE" snapshot onset --out "$TMPD/snap.txt" --sigma $SIG --size 120x40 --impacts 2000 \
    2>"$TMPD/err"
st=$?
check "snapshot onset exits 0" [ "$st" -eq 0 ]
# the band: a run of shaded cells in the plot rows
nband=$(grep -c '░░░░░' "$TMPD/snap.txt")
check "the sigma_safe..sigma_hop band is shaded ($nband rows)" [ "$nband" -ge 5 ]
# the rare curve: dots on the rows at rates <= 1e-10, which no brute-force
# point or bound of 4 x 50000 impacts reaches (3/N = 1.5e-5, strokes a few
# decades below at most)
ncurve=$(awk '/^hop rate per impact/ { top = 1 } /mean residence/ { top = 0 }
    top && /^ *1e-(1[0-9]|[2-9][0-9])┤/ { low = 1 }
    top && low && /[⠁-⣿]/ { n++ } END { print n + 0 }' "$TMPD/snap.txt")
check "the rate curve reaches rates <= 1e-10 ($ncurve rows)" [ "$ncurve" -ge 2 ]

line=$(grep 'hopping impossible below' "$TMPD/snap.txt")
check "the sentence is shown" [ -n "$line" ]
v_safe=$(printf '%s\n' "$line" | sed -n 's/.*below σ = \([0-9.e+-]*\) (certified).*/\1/p')
v_k=$(printf '%s\n' "$line" | sed -n 's/.*one hop per 10^\([0-9.]*\) impacts at σ = \([0-9.e+-]*\).*/\1/p')
v_s=$(printf '%s\n' "$line" | sed -n 's/.*impacts at σ = \([0-9.e+-]*\).*/\1/p')

"$RATTLE" safe --grid 8192 --threads 1 --time-limit 200 --json >"$TMPD/safe.json" 2>/dev/null
c_safe=$(jq -r '.pairs[] | select(.from == "A") | .sigma_safe' "$TMPD/safe.json" |
    awk '{ printf "%.3g", $1 }')
check "sigma_safe in the sentence ($v_safe) is rattle safe's ($c_safe)" \
    [ -n "$v_safe" ] && [ "$v_safe" = "$c_safe" ]
"$RATTLE" hop --rare --sigma $SIG --seeds 1 --impacts 1000 --json >"$TMPD/hop.json" 2>/dev/null
c_k=$(jq -r '.runs[0].escape_rate.A' "$TMPD/hop.json" | awk '{ printf "%.1f", -log($1) / log(10) }')
check "10^k in the sentence ($v_k at sigma $v_s) is rattle hop --rare's ($c_k)" \
    [ -n "$v_k" ] && [ "$v_k" = "$c_k" ] && [ "$v_s" = "$SIG" ]
finish
