#!/bin/sh
# --transient N (explore, snapshot): the first N impacts of each epoch are
# kept out of the statistics.  Checked against what the physics says, at the
# paper's parameters (alpha 1.985, beta 0.1, r 0.95) and sigma 0, where the
# orbit from the default initial condition settles on attractor A:
#   - A is period-1 in forcing time with five impacts per period (MODEL.md),
#     so <flight time> = 2 pi / 5 and the area identity gives
#     l1 + l2 = 2 ln r - 2 pi beta / 5; its multipliers are a complex pair,
#     so l1 = l2 = (2 ln r - 2 pi beta / 5) / 2 = -0.114125 (closed form).
#     With --transient 5000 the status line's estimates are within 1e-3 of
#     it; with --transient 0 the chaotic transient is in them and the two
#     differ by more than 0.01.
#   - The impact section of A is five points: with --transient 5000 the plot
#     holds at most 10 marked cells (a point may straddle two); with
#     --transient 0 the transient's cloud is there too (more than 50).
#   - The Lyapunov view's header says where the estimates start.
cd "$(dirname "$0")/../.." || exit 2
SUITE=cli-transient
. tests/cli/lib.sh

if [ ! -x "$RATTLE" ]; then
    fail "$RATTLE not built (run make)"
    finish
    exit 1
fi
CLOSED=$(awk 'BEGIN { printf "%.6f", (2 * log(0.95) - 2 * 3.14159265358979 * 0.1 / 5) / 2 }')

snap() { # snap VIEW TRANSIENT -> $TMPD/VIEW-TRANSIENT.txt
    "$RATTLE" snapshot "$1" --size 80x24 --ascii --transient "$2" --out "$TMPD/$1-$2.txt"
}
# the status line's l1= and l2=
lyap_of() { sed -n 's/.* l1=\([-0-9.e+]*\) l2=\([-0-9.e+]*\) .*/\1 \2/p' "$1" | head -n 1; }
# marked cells of the plot: the rows between the header and the tau axis,
# right of the v axis, the zero line's dashes left out
marks() {
    awk 'NR > 2 && /^ *[-+0-9.]*[|+]/ && !/^ *\+\+/ {
             sub(/^ *[-+0-9.]*[|+]/, ""); gsub(/- /, "  "); n += gsub(/[.:*#]/, "")
         }
         /^ *\+\+/ { exit }
         END { print n + 0 }' "$1"
}

check "snapshot lyapunov --transient 0 runs" snap lyapunov 0
check "snapshot lyapunov --transient 5000 runs" snap lyapunov 5000
check "snapshot section --transient 0 runs" snap section 0
check "snapshot section --transient 5000 runs" snap section 5000

set -- $(lyap_of "$TMPD/lyapunov-5000.txt")
l1=${1:-nan} l2=${2:-nan}
check "--transient 5000: l1 = $l1, l2 = $l2 within 1e-3 of the closed form $CLOSED" \
    awk -v a="$l1" -v b="$l2" -v c="$CLOSED" \
    'BEGIN { d1 = a - c; d2 = b - c; exit !(d1 < 1e-3 && d1 > -1e-3 && d2 < 1e-3 && d2 > -1e-3) }'
set -- $(lyap_of "$TMPD/lyapunov-0.txt")
z1=${1:-nan} z2=${2:-nan}
check "--transient 0: the transient is in the estimates (l1 = $z1, l2 = $z2 differ by > 0.01)" \
    awk -v a="$z1" -v b="$z2" 'BEGIN { exit !(a - b > 0.01) }'
check "--transient 5000: the Lyapunov header says the estimates start at impact 5001" \
    grep -q 'from impact 5001 (transient 5000 out)' "$TMPD/lyapunov-5000.txt"
check "--transient 0: the Lyapunov header names no transient" \
    sh -c "! grep -q 'transient' '$TMPD/lyapunov-0.txt'"

m5=$(marks "$TMPD/section-5000.txt")
m0=$(marks "$TMPD/section-0.txt")
check "--transient 5000: the section is A's five points ($m5 marked cells, <= 10)" \
    sh -c "[ '$m5' -ge 5 ] && [ '$m5' -le 10 ]"
check "--transient 0: the section holds the transient's cloud too ($m0 marked cells, > 50)" \
    sh -c "[ '$m0' -gt 50 ]"

# the explorer takes the option (checked before the terminal is needed)
check "explore --transient 0 --help exits 0" sh -c "'$RATTLE' explore --transient 0 --help >/dev/null"
check "explore --help lists --transient" sh -c "'$RATTLE' explore --help | grep -q -- '--transient N'"
finish
