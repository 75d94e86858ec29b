# Shared helpers for the explorer's tmux tests (sourced, not run, from the
# repository root after SUITE is set).  The explorer runs in a detached tmux
# on a private socket; keys go in with send-keys, the screen comes back with
# capture-pane, and waits ask the tmux server to search its screen (shows).
# Every wait polls the pane until a deadline: no fixed sleep is an
# assertion.  Without tmux the whole suite is one skipped check (which
# fails under CI=true, see tests/cli/lib.sh).
. tests/cli/lib.sh

if ! command -v tmux >/dev/null 2>&1; then
    skip "tmux is not installed (sudo apt-get install tmux): ${SUITE:-tui} not run"
    finish
    exit $?
fi

SOCK="rattle-${SUITE:-tui}-$$"
tm() { tmux -L "$SOCK" "$@"; }
# On exit: the CPU seconds of the tmux server and of the panes it reaped (the
# explorers under test are its children, not ours) go to
# build/test-logs/cpu-SUITE.txt, so that a test run's CPU time can be told;
# the server is kept alive between sessions (exit-empty off) for that.
tui_cleanup() {
    _pid=$(tm display-message -p '#{pid}' 2>/dev/null)
    for _s in $(tm list-sessions -F '#{session_name}' 2>/dev/null); do
        tm kill-session -t "$_s" >/dev/null 2>&1
    done
    sleep 0.2
    if [ -n "$_pid" ] && [ -r "/proc/$_pid/stat" ] && [ -d build/test-logs ]; then
        sed 's/.*) //' "/proc/$_pid/stat" | awk -v hz="$(getconf CLK_TCK)" \
            '{ printf "%.2f\n", ($12 + $13 + $14 + $15) / hz }' >"build/test-logs/cpu-${SUITE:-tui}.txt"
    fi
    tm kill-server >/dev/null 2>&1
    rm -rf "$TMPD"
}
trap tui_cleanup EXIT
ENVS="TERM=xterm-256color LANG=C.UTF-8 LC_ALL=C.UTF-8"
BRAILLE="[$(LC_ALL=C awk 'BEGIN { for (c = 128; c < 192; c++) for (l = 160; l < 164; l++)
    printf "%c%c%c", 226, l, c }')]" # any of U+2800..U+28FF (UTF-8 E2 A0-A3 80-BF)
HALF='[▀▄]'                           # U+2580 or U+2584
POLL=${POLL:-0.1}           # seconds between two looks at the pane, the first 20 times
POLL_SLOW=${POLL_SLOW:-0.3} # then (a long wait: a hop, a diagram filling in)

# start NAME W H COMMAND: a session whose pane runs COMMAND, then reports
# its exit status as EXIT=N and leaves a shell (to check the terminal is usable).
start() {
    tm new-session -d -s "$1" -x "$2" -y "$3" \
        "env $ENVS sh -c 'trap \"\" INT; $4; echo EXIT=\$?; exec env PS1=\"\$ \" sh'"
    tm set-option -s exit-empty off 2>/dev/null
}
cap() { tm capture-pane -p -t "$1" 2>/dev/null; }
# shows NAME ERE...: some line of the visible pane matches each extended
# regular expression (UTF-8 aware: . is one character).  The tmux server
# searches its own screen (the format #{C/r:ERE}), one client call for all
# the patterns and no grep: a poll is two processes, not four.  In a
# pattern # must be written ## and } as #} (tmux's format syntax).
shows() {
    _sn=$1
    shift
    _sf=
    for _sp in "$@"; do _sf="$_sf #{C/r:$_sp}"; done
    _sr=$(tm display-message -p -t "$_sn" "$_sf" 2>/dev/null) || return 1
    [ -n "$_sr" ] || return 1
    case "$_sr " in *" 0 "*) return 1 ;; esac
    return 0
}
# lacks NAME ERE: no line of the pane matches ERE (or the pane is gone)
lacks() { ! shows "$@"; }
# poll SECONDS COMMAND...: runs COMMAND until it succeeds (status 0) or
# SECONDS have passed (status 1); the clock is read every 8th try only
poll() {
    _pe=
    _pi=0
    _ps=$1
    shift
    while :; do
        "$@" && return 0
        [ -n "$_pe" ] || _pe=$(($(date +%s) + _ps))
        _pi=$((_pi + 1))
        if [ $((_pi % 8)) -eq 0 ] && [ "$(date +%s)" -ge "$_pe" ]; then return 1; fi
        if [ "$_pi" -le 20 ]; then sleep "$POLL"; else sleep "$POLL_SLOW"; fi
    done
}
# wait_for NAME ERE [SECONDS]: the pane shows ERE, within SECONDS (default 15)
wait_for() { poll "${3:-15}" shows "$1" "$2"; }
# wait_all NAME SECONDS ERE...: the pane shows every ERE at the same time
wait_all() {
    _wn=$1 _ws=$2
    shift 2
    poll "$_ws" shows "$_wn" "$@"
}
# wait_gone NAME ERE [SECONDS]: the pane no longer shows ERE
wait_gone() { poll "${3:-15}" lacks "$1" "$2"; }
# wait_still NAME SECONDS [QUIET]: the pane stops changing: two captures
# QUIET seconds apart (default 1) are equal, within SECONDS.  The settled
# screen is left in $TMPD/still.txt.
wait_still() {
    _end=$(($(date +%s) + $2))
    cap "$1" >"$TMPD/still.txt"
    while :; do
        sleep "${3:-1}"
        cap "$1" >"$TMPD/still.new"
        if cmp -s "$TMPD/still.txt" "$TMPD/still.new"; then return 0; fi
        mv "$TMPD/still.new" "$TMPD/still.txt"
        [ "$(date +%s)" -ge "$_end" ] && return 1
    done
}
keys() { tm send-keys -t "$@"; }
# fields of the status line
count_of() { cap "$1" | awk 'match($0, /n=[0-9]*/) { print substr($0, RSTART, RLENGTH); exit }'; }
epoch_of() { cap "$1" | awk 'match($0, /epoch=[0-9]*/) { print substr($0, RSTART, RLENGTH); exit }'; }
sigma_of() { # the last sigma on the screen (the status line's)
    cap "$1" | awk '{ while (match($0, /σ=[0-9.e-]*/)) { v = substr($0, RSTART + length("σ="), RLENGTH - length("σ="))
        $0 = substr($0, RSTART + RLENGTH) } } END { print v }'
}
