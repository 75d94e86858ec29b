#!/bin/sh
# bench_tui.sh: the explorer on a real (tmux) terminal; figures, not tests.
#   key-to-screen latency   send-keys ] / [ then poll capture-pane until the
#                           status line shows the new alpha; median of 20
#                           (includes tmux's own capture round trip, ~ a
#                           few ms).  Target <= 50 ms.
#   CPU while paused        utime + stime of the rattle process from
#                           /proc/PID/stat over 5 s of an idle paused
#                           screen.  Target <= 1%.
#   terminal bytes / s      tmux pipe-pane counts every byte rattle writes
#                           to its pty over 5 s on a 160x48 dashboard at the
#                           default 20 fps, while the time series scrolls.
#                           Target <= 150 KB/s.
cd "$(dirname "$0")/../.." || exit 2
command -v tmux >/dev/null 2>&1 || { echo "bench_tui: tmux missing"; exit 0; }
[ -x ./rattle ] || { echo "bench_tui: ./rattle missing"; exit 0; }
SOCK="rattle-bench-$$"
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
report() { printf '  %-44s %12s %-10s %s\n' "$1" "$2" "$3" "$4"; }
median() { sort -n | awk '{ a[NR] = $1 } END { if (NR % 2) print a[(NR + 1) / 2]; else print (a[NR / 2] + a[NR / 2 + 1]) / 2 }'; }
rattle_pid() { # the pane runs env, which execs rattle
    tm list-panes -t "$1" -F '#{pane_pid}'
}
cpu_ticks() { awk '{ print $14 + $15 }' "/proc/$1/stat"; }

echo "bench_tui (tmux $(tmux -V | cut -d' ' -f2), 160x48)"

# ---- key-to-screen latency --------------------------------------------------
tm new-session -d -s lat -x 160 -y 48 "env $ENVS ./rattle"
wait_for lat 'α=1.985 ' >/dev/null
: > "$TMPB/lat"
i=0
while [ $i -lt 20 ]; do
    if [ $((i % 2)) -eq 0 ]; then k=']'; want='α=1.986 '; else k='['; want='α=1.985 '; fi
    t0=$(now_ms)
    tm send-keys -t lat "$k"
    wait_for lat "$want" 5 || { echo "  latency: no change seen"; break; }
    t1=$(now_ms)
    echo $((t1 - t0)) >> "$TMPB/lat"
    i=$((i + 1))
done
report "key-to-screen latency (median of 20)" "$(median < "$TMPB/lat")" "ms" "target <= 50 ms"
report "key-to-screen latency (max)" "$(sort -n "$TMPB/lat" | tail -n 1)" "ms" ""
tm kill-session -t lat
# the floor: the same measurement against `cat` echoing the key (tmux's own
# send-keys -> pty -> screen -> capture-pane path, no rattle)
tm new-session -d -s floor -x 160 -y 48 "cat"
: > "$TMPB/floor"
for k in a b c d e f g h i j k l; do
    t0=$(now_ms)
    tm send-keys -t floor "$k"
    wait_for floor "$k" 5
    t1=$(now_ms)
    echo $((t1 - t0)) >> "$TMPB/floor"
done
tm kill-session -t floor
lat=$(median < "$TMPB/lat")
floor=$(median < "$TMPB/floor")
report "  tmux floor (cat echoing a key, median)" "$floor" "ms" "same method, no rattle"
report "key-to-screen latency minus the floor" "$(awk -v a="$lat" -v b="$floor" 'BEGIN { print a - b }')" "ms" "rattle's own share"

# ---- CPU while paused ------------------------------------------------------------
tm new-session -d -s idle -x 160 -y 48 "env $ENVS ./rattle"
wait_for idle 'n=[0-9]' >/dev/null
tm send-keys -t idle ' '
wait_for idle 'PAUSED' >/dev/null
sleep 1
pid=$(rattle_pid idle)
hz=$(getconf CLK_TCK)
c0=$(cpu_ticks "$pid"); t0=$(now_ms)
sleep 5
c1=$(cpu_ticks "$pid"); t1=$(now_ms)
pct=$(awk -v c=$((c1 - c0)) -v hz="$hz" -v ms=$((t1 - t0)) 'BEGIN { printf "%.2f", 100 * c / hz / (ms / 1000) }')
report "CPU while paused, idle screen" "$pct" "%" "target <= 1% ($((c1 - c0)) ticks in $((t1 - t0)) ms)"
c0=$(cpu_ticks "$pid"); t0=$(now_ms)
sleep 3
c1=$(cpu_ticks "$pid"); t1=$(now_ms)
tm send-keys -t idle ' '
wait_for idle 'speed=max' >/dev/null
c2=$(cpu_ticks "$pid"); t2=$(now_ms)
sleep 3
c3=$(cpu_ticks "$pid"); t3=$(now_ms)
pct=$(awk -v c=$((c3 - c2)) -v hz="$hz" -v ms=$((t3 - t2)) 'BEGIN { printf "%.0f", 100 * c / hz / (ms / 1000) }')
report "CPU running flat out (engine + UI)" "$pct" "%" "of one core"
tm kill-session -t idle

# ---- terminal bytes per second --------------------------------------------------------
bytes_run() { # label, extra options
    tm new-session -d -s bytes -x 160 -y 48 "env $ENVS ./rattle $2"
    wait_for bytes 'n=[0-9]' >/dev/null
    sleep 1
    : > "$TMPB/pty"
    tm pipe-pane -t bytes -o "cat >> $TMPB/pty"
    t0=$(now_ms)
    sleep 5
    tm pipe-pane -t bytes
    t1=$(now_ms)
    b=$(wc -c < "$TMPB/pty")
    kbs=$(awk -v b="$b" -v ms=$((t1 - t0)) 'BEGIN { printf "%.1f", b / 1024 / (ms / 1000) }')
    report "bytes/s, 160x48 dashboard, $1" "$kbs" "KB/s" "target <= 150 KB/s"
    tm kill-session -t bytes
}
bytes_run "sigma 0, flat out" ""
bytes_run "sigma 0.01, 2000 impacts/s" "--sigma 0.01 --speed 2000"
bytes_run "sigma 0.035, flat out" "--sigma 0.035"
bytes_run "sigma 0.035, 2000 impacts/s" "--sigma 0.035 --speed 2000"
bytes_run "sigma 0.035, flat out, no cap" "--sigma 0.035 --max-rate 0"
