#!/bin/sh
# Runs every test suite and prints, last, the total line "N passed, N failed".
# Each suite prints its own "<suite>: N passed, N failed" line; a suite that
# crashes before printing one counts as one failure.
#
# Suites:
#   unit        build/test_unit             (all unit tests, -O2)
#   unit-asan   build/asan/test_unit        (ASan + UBSan)
#   unit-tsan   build/tsan/test_unit        (ThreadSanitizer: tests named *thread*, *engine*, *job*)
#   cli         tests/cli/*.sh against ./rattle and build/asan/rattle
#   tui         tests/tui/*.sh: the explorer in a detached tmux
cd "$(dirname "$0")/.." || exit 2
total_pass=0
total_fail=0
log=build/test-logs
mkdir -p "$log"

run_suite() {
    name=$1; shift
    out="$log/$name.txt"
    echo "== $name"
    "$@" >"$out" 2>&1
    status=$?
    grep -v '^ok ' "$out" | tail -n 40
    line=$(grep -E '[0-9]+ passed, [0-9]+ failed' "$out" | tail -n 1)
    if [ -z "$line" ]; then
        echo "$name: crashed (status $status) before reporting; see $out"
        total_fail=$((total_fail + 1))
        return
    fi
    p=$(echo "$line" | grep -oE '[0-9]+ passed' | grep -oE '[0-9]+')
    f=$(echo "$line" | grep -oE '[0-9]+ failed' | grep -oE '[0-9]+')
    if [ "$status" -ne 0 ] && [ "$f" -eq 0 ]; then f=1; fi
    total_pass=$((total_pass + p))
    total_fail=$((total_fail + f))
}

export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0
export TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1

run_suite unit      build/test_unit
run_suite unit-asan build/asan/test_unit
run_suite unit-tsan build/tsan/test_unit thread engine job
for t in tests/cli/*.sh tests/tui/*.sh; do
    [ -f "$t" ] || continue
    case "$t" in */lib.sh) continue ;; esac
    run_suite "$(basename "$(dirname "$t")")-$(basename "$t" .sh)" sh "$t"
done
echo
echo "$total_pass passed, $total_fail failed"
[ "$total_fail" -eq 0 ]
