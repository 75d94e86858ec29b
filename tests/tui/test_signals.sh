#!/bin/sh
# Every signal that ends the explorer leaves the terminal as it found it:
# the alternate screen off, the cursor shown, keypad transmit mode off
# (both DECCKM and DECKPAM), mouse reporting off, and the status 128 + the
# signal number.  tmux itself is the independent witness: its pane flags
# (#{alternate_on}, #{cursor_flag}, #{keypad_cursor_flag}, #{keypad_flag},
# #{mouse_*_flag}) are what the terminal was last told, whatever rattle
# believes.  Also Ctrl-Z and fg: after fg the keypad is back on, so the
# first Up arrow nudges v0 and does not arrive as '[' (which would lower
# alpha).  With tests/tui/lib.sh: a private tmux socket; every wait polls
# until a deadline.  Run from the repository root (tests/run.sh does).
cd "$(dirname "$0")/../.." || exit 2
SUITE=tui-signals
. tests/tui/lib.sh

# the terminal state tmux holds for the pane, as "alt cursor ckm kpam mouse"
FLAGS='#{alternate_on} #{cursor_flag} #{keypad_cursor_flag} #{keypad_flag} #{mouse_any_flag}#{mouse_button_flag}#{mouse_standard_flag}#{mouse_sgr_flag}'
flags() { tm display-message -p -t "$1" "$FLAGS"; }
flags_are() { # NAME PATTERN  (PATTERN: a case pattern)
    # shellcheck disable=SC2254
    case "$(flags "$1")" in $2) return 0 ;; esac
    return 1
}
wait_flags() { poll "${3:-10}" flags_are "$1" "$2"; } # NAME PATTERN [SECONDS]
RUNNING="1 0 1 1 *1*" # alternate screen, cursor hidden, keypad on, some mouse reporting on
RESTORED="0 1 0 0 0000"
explorer_pid() { # the pane runs sh -c; its child is rattle (env execs it)
    ps -o pid= --ppid "$(tm list-panes -t "$1" -F '#{pane_pid}')" 2>/dev/null | head -n 1 | tr -d ' '
}
# (no basin grid: its worker would compute all through the case, and the
# terminal's restoration does not depend on it; the engine's thread runs,
# so a signal can still land on a thread other than the main one)
start() { # NAME: the explorer in a pane that reports its status afterwards
    tm new-session -d -s "$1" -x 100 -y 30 \
        "env $ENVS sh -c 'ulimit -c 0; trap \"\" INT QUIT; $RATTLE --speed 2000 --basin-grid 0; echo EXIT=\$?; exec sleep 600'"
    tm set-option -s exit-empty off 2>/dev/null # the server outlives each case's session
    wait_for "$1" 'n=[0-9]' >/dev/null
}

# one signal: how it is sent (kill NAME, or send-keys KEY), its number
one() { # SIGNAME NUMBER [KEY]
    s=sig$1
    start "$s"
    if ! wait_flags "$s" "$RUNNING" 5; then
        fail "SIG$1: the explorer did not set the terminal up as expected ($(flags "$s"))"
        tm kill-session -t "$s"
        return
    fi
    if [ -n "$3" ]; then
        tm send-keys -t "$s" "$3"
    else
        pid=$(explorer_pid "$s")
        [ -n "$pid" ] && kill -"$1" "$pid"
    fi
    check "SIG$1: exit status $((128 + $2))" wait_for "$s" "EXIT=$((128 + $2))"
    if wait_flags "$s" "$RESTORED" 5; then
        pass "SIG$1: terminal restored (alternate screen off, cursor on, keypad off, mouse off)"
    else
        fail "SIG$1: terminal left as '$(flags "$s")', want '$RESTORED' (alt cursor ckm kpam mouse)"
    fi
    tm kill-session -t "$s"
}

one INT 2 C-c
one QUIT 3 'C-\'
one HUP 1
one TERM 15
one USR1 10
one USR2 12
one ALRM 14
one SEGV 11
one ABRT 6
one BUS 7
one FPE 8

# ---- Ctrl-Z, fg: the keypad is back on, Up is Up ----------------------------------
if command -v bash >/dev/null 2>&1; then
    tm new-session -d -s tstp -x 100 -y 30 "env $ENVS PS1='$ ' bash --norc --noprofile -i"
    sleep 0.5
    tm send-keys -t tstp "$RATTLE --paused" Enter
    wait_for tstp 'n=[0-9]' >/dev/null
    wait_flags tstp "$RUNNING" 5
    tm send-keys -t tstp C-z
    check "Ctrl-Z stops it" wait_for tstp 'Stopped'
    if wait_flags tstp "$RESTORED" 5; then
        pass "Ctrl-Z: the terminal is given back (alternate screen, keypad, mouse off)"
    else
        fail "Ctrl-Z: terminal left as '$(flags tstp)'"
    fi
    tm send-keys -t tstp 'fg' Enter
    check "fg: the explorer is back" wait_for tstp 'α=1.985 '
    if wait_flags tstp "$RUNNING" 5; then
        pass "fg: keypad transmit and mouse back on"
    else
        fail "fg: terminal is '$(flags tstp)', want '$RUNNING'"
    fi
    tm send-keys -t tstp Up
    check "fg: the first Up nudges v0 (0.5 -> 0.55)" wait_for tstp 'v0=0.55 '
    check "... and does not lower alpha" wait_for tstp 'α=1.985 ' 2
    tm send-keys -t tstp q
    tm send-keys -t tstp 'echo STATUS=$?' Enter
    check "q after fg exits 0" wait_for tstp 'STATUS=0'
    check "... terminal restored" wait_flags tstp "$RESTORED" 5
    tm kill-session -t tstp
else
    skip "Ctrl-Z test needs bash (job control)"
fi

finish
