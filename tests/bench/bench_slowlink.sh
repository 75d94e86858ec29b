#!/bin/sh
# bench_slowlink.sh: the explorer behind an emulated slow link; figures, not tests.
#   The link: tests/bench/slowlink/relay.c (built here into build/slowlink)
#   runs rattle on its own pty and carries its output at a fixed byte rate,
#   reading the pty no faster, so rattle's writes block as behind a slow
#   SSH line.  256 kbit/s = 32000 bytes/s.
#   key-to-screen   send-keys ] / [ then poll capture-pane until the status
#                   line shows the new alpha; median and max of 20, after
#                   10 s of the noisy orbit flat out (the case that filled
#                   the link: sigma 0.035), 100x30 and 160x48 dashboards.
#                   Target < 150 ms.
#   floor           the same for a key echoed by cat behind its own relay,
#                   in the same tmux, pressed right after each rattle key:
#                   tmux, the relays and the polling without rattle.
#   rattle's share  the median of the paired differences (each rattle press
#                   minus the cat press after it): on a shared machine the
#                   load moves both alike, so this is the figure to compare.
#   carried         bytes / s the relay carried over the whole run (<= the
#                   link rate by construction; near it means the link was full).
# The load average is printed with every run (uptime): on a busy machine the
# absolute times grow with it.
cd "$(dirname "$0")/../.." || exit 2
command -v tmux >/dev/null 2>&1 || { echo "bench_slowlink: tmux missing"; exit 0; }
RATTLE=${RATTLE:-./rattle}
[ -x "$RATTLE" ] || { echo "bench_slowlink: $RATTLE missing"; exit 0; }
CC=${CC:-cc}
mkdir -p build
if [ ! -x build/slowlink ] || [ tests/bench/slowlink/relay.c -nt build/slowlink ]; then
    $CC -O2 -o build/slowlink tests/bench/slowlink/relay.c || { echo "bench_slowlink: relay does not build"; exit 0; }
fi
RATE=${SLOWLINK_RATE:-32000}
SOCK="rattle-slow-$$"
TMPB=$(mktemp -d)
tm() { tmux -L "$SOCK" "$@"; }
trap 'tm kill-server >/dev/null 2>&1; rm -rf "$TMPB"' EXIT
ENVS="TERM=xterm-256color LANG=C.UTF-8 LC_ALL=C.UTF-8"
now_ms() { date +%s%3N; }
cap() { tm capture-pane -p -t "$1"; }
wait_for() {
    _end=$(($(date +%s) + ${3:-15}))
    while :; do
        cap "$1" | grep -q -e "$2" && return 0
        [ "$(date +%s)" -ge "$_end" ] && return 1
    done
}
load() { uptime | sed 's/.*load average: //; s/,.*//'; }
report() { printf '  %-52s %10s %-6s %s\n' "$1" "$2" "$3" "$4"; }
median() { sort -n | awk '{ a[NR] = $1 } END { if (NR % 2) print a[(NR + 1) / 2]; else print (a[NR / 2] + a[NR / 2 + 1]) / 2 }'; }

echo "bench_slowlink (link $((RATE * 8 / 1000)) kbit/s = $RATE bytes/s, tmux $(tmux -V | cut -d' ' -f2))"
run() { # W H label rattle-options
    w=$1 h=$2 label=$3
    shift 3
    tm new-session -d -s slow -x "$w" -y "$h" \
        "env $ENVS RELAY_LOG=$TMPB/log build/slowlink $RATE $RATTLE $*"
    if ! wait_for slow 'α=1.985 ' 30; then
        report "$label" "-" "" "the screen never showed the status line"
        tm kill-session -t slow
        return
    fi
    tm new-session -d -s floor -x 100 -y 30 "build/slowlink $RATE cat"
    sleep 10
    : > "$TMPB/lat"
    : > "$TMPB/cat"
    : > "$TMPB/diff"
    i=0
    while [ $i -lt 20 ]; do
        if [ $((i % 2)) -eq 0 ]; then k=']'; want='α=1.986 '; else k='['; want='α=1.985 '; fi
        t0=$(now_ms)
        tm send-keys -t slow "$k"
        wait_for slow "$want" 10 || echo "  ($label: no change seen in 10 s)"
        t1=$(now_ms)
        sleep 0.15
        c=$(printf '%s' abcdefghijklmnopqrst | cut -c $((i + 1)))
        t2=$(now_ms)
        tm send-keys -t floor "$c"
        wait_for floor "$c" 5
        t3=$(now_ms)
        echo $((t1 - t0)) >> "$TMPB/lat"
        echo $((t3 - t2)) >> "$TMPB/cat"
        echo $((t1 - t0 - (t3 - t2))) >> "$TMPB/diff"
        sleep 0.15
        i=$((i + 1))
    done
    tm kill-session -t floor
    tm send-keys -t slow q
    sleep 1
    tm kill-session -t slow 2>/dev/null
    report "key-to-screen, $label (median of 20)" "$(median < "$TMPB/lat")" "ms" "target < 150 ms; load $(load)"
    report "  ... max" "$(sort -n "$TMPB/lat" | tail -n 1)" "ms" ""
    report "  ... floor: cat pressed after each (median)" "$(median < "$TMPB/cat")" "ms" ""
    report "  ... rattle's share (median of the differences)" "$(median < "$TMPB/diff")" "ms" "the figure to compare"
    if [ -s "$TMPB/log" ]; then
        report "carried, $label" "$(awk '{ printf "%.1f", $1 / $2 / 1000 }' "$TMPB/log")" "kB/s" "link $((RATE / 1000)) kB/s"
    fi
}
run 100 30 "100x30, sigma 0.035 flat out" --sigma 0.035
run 160 48 "160x48, sigma 0.035 flat out" --sigma 0.035
run 100 30 "100x30, Fig. 6c pace (sigma 0.01, 2k/s)" --sigma 0.01 --speed 2000
run 160 48 "160x48, Fig. 6c pace (sigma 0.01, 2k/s)" --sigma 0.01 --speed 2000
