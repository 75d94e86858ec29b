#!/bin/sh
# make screenshots: regenerates screenshots/ from the real program with
# `rattle snapshot` (headless, deterministic for the seed): every view at
# the paper's parameters and a full dashboard, each as .txt and .svg.
#
#   dashboard            200x60, alpha 1.985, sigma 0.01: the orbit hops between A and B
#   timeseries-*         Fig. 6: time series from A at sigma 0.005, 0.008, 0.01, 0.035
#   section-*            Figs. 7a/b, 8a: impact sections (A at sigma 0.005 and
#                        0.035; the chaotic attractor at alpha 1.95)
#   phase-A, phase-B     Fig. 3a/b: phase portraits of A and B
#   lyapunov-*           Figs. 3c, 7d: exponents of A, and at sigma 0.035
#   bifurcation          Fig. 2, with the continued branches of A and B (stable solid,
#                        unstable dotted, folds and period doublings marked)
#   section-A-sigma0.035-saddle  Fig. 7b against the chaotic saddle's natural measure (m)
#   basins-saddle        the saddle's periodic orbits on the basin boundary (s)
#   basins, basins-zoom  Fig. 4a/b: basins of A and B on s0 = -0.5, and the box at the
#                        edge of a smooth band of B (cursor at v0 0.8, tau0 3.2; x, 8 x -, Enter)
#   basins-sigma0.02     the overlay: section crossings of a noisy orbit, in A (yellow) and B (white)
#   uncertainty          Fig. 5: f(eps) with error bars, the fit and the exponent
#   hop, onset           hop statistics at sigma 0.01; hop rate and
#                        residence against sigma around 0.01
#   dashboard-light-ascii  the projector theme and the ASCII fallback
#
#   sh tests/screenshots.sh           regenerate screenshots/ (make screenshots)
#   sh tests/screenshots.sh --check   a test suite: regenerate every .txt into a
#                                     temporary directory and compare it with
#                                     the committed screenshots/*.txt (a
#                                     snapshot is deterministic for its seed),
#                                     and check what the onset picture claims
#                                     (below: onset_claims)
# After a change that alters a picture on purpose: make screenshots, look at
# `git diff screenshots`, commit.
cd "$(dirname "$0")/.." || exit 2
R=${RATTLE:-./rattle}
OUT=screenshots
CHECK=0
if [ "${1:-}" = --check ]; then
    CHECK=1
    SUITE=screenshots
    . tests/cli/lib.sh
    SEEN=build/test-logs/screenshots
    rm -rf "$SEEN"
    mkdir -p "$SEEN"
fi
mkdir -p "$OUT"
status=0
# compare NAME: the regenerated $SEEN/NAME.txt against $OUT/NAME.txt
compare() {
    if [ ! -f "$OUT/$1.txt" ]; then
        fail "$1.txt: not in $OUT/ (make screenshots writes it)"
    elif diff -u "$OUT/$1.txt" "$SEEN/$1.txt" >"$SEEN/$1.diff"; then
        rm -f "$SEEN/$1.diff"
        pass "$1.txt: same as $OUT/$1.txt"
    else
        fail "$1.txt differs from $OUT/$1.txt (- committed, + now; make screenshots regenerates)"
        head -n 30 "$SEEN/$1.diff"
    fi
}
shot() { # name view size impacts [options]
    name=$1 view=$2 size=$3 n=$4
    shift 4
    if [ "$CHECK" -eq 1 ]; then
        if $R snapshot "$view" --size "$size" --impacts "$n" --out "$SEEN/$name.txt" "$@"; then
            compare "$name"
        else
            fail "$name.txt: rattle snapshot failed"
        fi
        return
    fi
    for ext in txt svg; do
        if ! $R snapshot "$view" --size "$size" --impacts "$n" --out "$OUT/$name.$ext" "$@"; then
            echo "screenshots: $name.$ext failed" >&2
            status=1
        fi
    done
    echo "  $OUT/$name.{txt,svg}"
}
[ "$CHECK" -eq 1 ] || echo "regenerating $OUT/"
# B is reached from this initial condition (on the section s0 -0.5)
B_IC="--s0 -0.5 --v0 -0.3 --tau0 0.5"
shot dashboard dashboard 200x60 20000 --sigma 0.01
shot dashboard-160x48 dashboard 160x48 20000 --sigma 0.01
shot timeseries-sigma0.005 timeseries 120x30 20000 --sigma 0.005
shot timeseries-sigma0.008 timeseries 120x30 20000 --sigma 0.008
shot timeseries-sigma0.010 timeseries 120x30 20000 --sigma 0.01
shot timeseries-sigma0.035 timeseries 120x30 20000 --sigma 0.035
shot section-A-sigma0.005 section 100x36 50000 --sigma 0.005
shot section-A-sigma0.035 section 100x36 50000 --sigma 0.035
shot section-chaotic-alpha1.95 section 100x36 50000 --alpha 1.95
shot section-A-sigma0.035-saddle section 100x36 50000 --sigma 0.035 --keys m
shot phase-A phase 100x36 5000
shot phase-B phase 100x36 5000 $B_IC
shot lyapunov-A lyapunov 100x30 20000
shot lyapunov-sigma0.035 lyapunov 100x30 20000 --sigma 0.035
shot bifurcation bifurcation 160x48 1000
shot basins basins 160x48 20000
shot basins-zoom basins 160x48 20000 --v0 0.8 --tau0 3.2 --keys 'x--------<Enter>'
shot basins-sigma0.02 basins 160x48 50000 --sigma 0.02
shot basins-saddle basins 160x48 20000 --keys s
shot uncertainty uncertainty 120x36 2000
shot hop hop 120x36 50000 --sigma 0.01
shot onset onset 120x36 2000 --sigma 0.01 --threads 1 # the same picture, ~10% less CPU
shot dashboard-light dashboard 160x48 20000 --theme light --sigma 0.01
# onset_claims FILE SIGMA: the onset view's safe limit and rare-event curve
# (src/tui/views/onset.c) in the regenerated onset picture, which is the
# suite's most expensive snapshot (the view's safe bracket and AMS points),
# so its claims are checked here on the same run: the sigma_safe..sigma_hop
# band is drawn, the AMS rate curve reaches rates far below what the
# brute-force sweep can show, and the sentence's numbers are those of the
# CLI for the same settings, computed independently here: sigma_safe of
# `rattle safe --grid 8192 --threads 1` for A -> B, and the A escape rate
# of `rattle hop --rare` at the snapshot's sigma (10^k = 1 / rate).
same() { [ -n "$1" ] && [ "$1" = "$2" ]; } # same A B: A is not empty and equals B
onset_claims() {
    f=$1 sig=$2
    # the band: a run of shaded cells in the plot rows
    nband=$(grep -c '░░░░░' "$f")
    check "onset: the sigma_safe..sigma_hop band is shaded ($nband rows)" [ "$nband" -ge 5 ]
    # the rare curve: dots on the rows at rates <= 1e-10, which no brute-force
    # point or bound of 4 x 50000 impacts reaches (3/N = 1.5e-5, strokes a few
    # decades below at most)
    ncurve=$(awk '/^hop rate per impact/ { top = 1 } /mean residence/ { top = 0 }
        top && /^ *1e-(1[0-9]|[2-9][0-9])┤/ { low = 1 }
        top && low && /[⠁-⣿]/ { n++ } END { print n + 0 }' "$f")
    check "onset: the rate curve reaches rates <= 1e-10 ($ncurve rows)" [ "$ncurve" -ge 2 ]
    line=$(grep 'hopping impossible below' "$f")
    check "onset: the sentence is shown" [ -n "$line" ]
    v_safe=$(printf '%s\n' "$line" | sed -n 's/.*below σ = \([0-9.e+-]*\) (certified).*/\1/p')
    v_k=$(printf '%s\n' "$line" | sed -n 's/.*one hop per 10^\([0-9.]*\) impacts at σ = \([0-9.e+-]*\).*/\1/p')
    v_s=$(printf '%s\n' "$line" | sed -n 's/.*impacts at σ = \([0-9.e+-]*\).*/\1/p')
    $R safe --grid 8192 --threads 1 --time-limit 200 --json >"$TMPD/safe.json" 2>/dev/null
    c_safe=$(tr '{' '\n' <"$TMPD/safe.json" | grep '"from":"A"' |
        sed -n 's/.*"sigma_safe":\([^,]*\),.*/\1/p' | awk '{ printf "%.3g", $1 }')
    check "onset: sigma_safe in the sentence ($v_safe) is rattle safe's ($c_safe)" \
        same "$v_safe" "$c_safe"
    $R hop --rare --sigma "$sig" --seeds 1 --impacts 1000 --json >"$TMPD/hop.json" 2>/dev/null
    c_k=$(sed -n 's/.*"escape_rate":{"A":\([^,}]*\).*/\1/p' "$TMPD/hop.json" | head -n 1 |
        awk '{ printf "%.1f", -log($1) / log(10) }')
    check "onset: 10^k in the sentence ($v_k at sigma $v_s) is rattle hop --rare's ($c_k)" \
        same "$v_k $v_s" "$c_k $sig"
}
if [ "$CHECK" -eq 1 ]; then
    if [ -s "$SEEN/onset.txt" ]; then
        onset_claims "$SEEN/onset.txt" 0.01
    else
        fail "onset: no regenerated onset.txt to check the claims on"
    fi
    if $R snapshot dashboard --size 120x40 --impacts 20000 --ascii --out "$SEEN/dashboard-ascii.txt"; then
        compare dashboard-ascii
    else
        fail "dashboard-ascii.txt: rattle snapshot failed"
    fi
    finish
    exit $?
fi
$R snapshot dashboard --size 120x40 --impacts 20000 --ascii --out "$OUT/dashboard-ascii.txt" || status=1
echo "  $OUT/dashboard-ascii.txt"
exit $status
