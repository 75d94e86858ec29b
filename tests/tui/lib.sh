# Shared helpers for the explorer's tmux tests (sourced, not run, from the
# repository root after SUITE is set).  The explorer runs in a detached tmux
# on a private socket; keys go in with send-keys, the screen comes back with
# capture-pane.  Every wait polls the pane until a deadline: no fixed sleep
# is an assertion.  Without tmux the whole suite is one skipped check (which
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
BRAILLE=$(printf '\342[\240-\243]') # UTF-8 lead bytes of U+2800..U+28FF
HALF=$(printf '\342\226[\200\204]')  # UTF-8 of U+2580 or U+2584
POLL=${POLL:-0.1}                     # seconds between two looks at the pane

# start NAME W H COMMAND: a session whose pane runs COMMAND, then reports
# its exit status as EXIT=N and leaves a shell (to check the terminal is usable).
start() {
    tm new-session -d -s "$1" -x "$2" -y "$3" \
        "env $ENVS sh -c 'trap \"\" INT; $4; echo EXIT=\$?; exec env PS1=\"\$ \" sh'"
    tm set-option -s exit-empty off 2>/dev/null
}
cap() { tm capture-pane -p -t "$1" 2>/dev/null; }
# wait_for NAME PATTERN [SECONDS]: the pane shows PATTERN (grep -e), default 15 s
wait_for() {
    _end=$(($(date +%s) + ${3:-15}))
    while :; do
        cap "$1" | LC_ALL=C grep -q -e "$2" && return 0
        [ "$(date +%s)" -ge "$_end" ] && return 1
        sleep "$POLL"
    done
}
# wait_gone NAME PATTERN [SECONDS]: the pane no longer shows PATTERN
wait_gone() {
    _end=$(($(date +%s) + ${3:-15}))
    while :; do
        cap "$1" | LC_ALL=C grep -q -e "$2" || return 0
        [ "$(date +%s)" -ge "$_end" ] && return 1
        sleep "$POLL"
    done
}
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
count_of() { cap "$1" | grep -o 'n=[0-9]*' | head -n 1; }
epoch_of() { cap "$1" | grep -o 'epoch=[0-9]*' | head -n 1; }
sigma_of() { cap "$1" | grep -o 'σ=[0-9.e-]*' | tail -n 1 | cut -d= -f2; }
