#!/bin/sh
# Runs every test suite, several at a time, and prints, last, the total line
# "N passed, N failed, N skipped".  Each suite prints its own
# "<suite>: N passed, N failed[, N skipped]" line; a suite that crashes
# before printing one counts as one failure.  With CI=true a skipped check
# fails the run: a CI machine must have every tool (.ci/run installs them).
#
#   sh tests/run.sh [NAME...]     only the suites whose names contain a NAME
#   TEST_JOBS=N                   suites run at once (default: cores + 1; the
#                                 tmux suites mostly wait on the screen)
#
# Suites (logs in build/test-logs/NAME.txt):
#   unit        build/test_unit             (all unit tests, -O2)
#   unit-asan   build/asan/test_unit        (ASan + UBSan)
#   unit-tsan   build/tsan/test_unit        (ThreadSanitizer: tests named *thread*, *engine*, *job*)
#   unit-clang  build/clang/test_unit       (built by clang -Werror, when clang is installed;
#                                           the core, canvas and hop tests)
#   cli-*       tests/cli/test_*.sh against ./rattle and build/asan/rattle
#   tui-*       tests/tui/test_*.sh: the explorer in a detached tmux
#   golden      tests/golden/test_golden.sh: screens against tests/golden/*.txt
#   screenshots tests/screenshots.sh --check: screenshots/*.txt regenerated and compared
cd "$(dirname "$0")/.." || exit 2
log=build/test-logs
mkdir -p "$log"

export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0
export TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1

# --one NAME COMMAND...: run one suite into $log/NAME.txt, its exit status
# into $log/NAME.status, its wall time in seconds into $log/NAME.time
if [ "${1:-}" = --one ]; then
    name=$2; shift 2
    t0=$(date +%s)
    "$@" >"$log/$name.txt" 2>&1
    echo $? >"$log/$name.status"
    t=$(($(date +%s) - t0))
    echo "$t" >"$log/$name.time"
    line=$(grep -E '[0-9]+ passed, [0-9]+ failed' "$log/$name.txt" | tail -n 1)
    echo "  done $name (${t} s): ${line:-no summary line}"
    exit 0
fi

CLANG=${CLANG-$(command -v clang 2>/dev/null)}
jobs=${TEST_JOBS:-$(( $(nproc 2>/dev/null || echo 2) + 1 ))}

# the suites, the slowest first so that the parallel run ends early
list=$log/suites.txt
: >"$list"
add() { echo "$*" >>"$list"; }
[ -f tests/tui/test_explorer.sh ] && add "tui-explorer sh tests/tui/test_explorer.sh"
add "unit-asan build/asan/test_unit"
# the clang tree's point is its warnings (it is built with -Werror); of its
# unit tests, the numerical core, the canvas and the hop tracker run (the
# compiler-sensitive arithmetic and formatting), to keep make test short
if [ -n "${CLANG:-}" ]; then add "unit-clang build/clang/test_unit test_core test_canvas test_hop"; fi
add "unit build/test_unit"
for t in tests/tui/test_*.sh; do
    [ -f "$t" ] || continue
    case "$t" in */test_explorer.sh) continue ;; esac
    n=$(basename "$t" .sh | sed 's/^test_//; s/_/-/g'); add "tui-$n sh $t"
done
add "unit-tsan build/tsan/test_unit thread engine job"
add "golden sh tests/golden/test_golden.sh"
add "screenshots sh tests/screenshots.sh --check"
for t in tests/cli/test_*.sh; do
    [ -f "$t" ] || continue
    n=$(basename "$t" .sh | sed 's/^test_//; s/_/-/g'); add "cli-$n sh $t"
done
if [ $# -gt 0 ]; then
    for want in "$@"; do grep -F -- "$want" "$list" | cut -d' ' -f1; done | sort -u >"$list.want"
    awk 'NR == FNR { w[$1] = 1; next } ($1 in w)' "$list.want" "$list" >"$list.new"
    mv "$list.new" "$list"
fi

for name in $(cut -d' ' -f1 "$list"); do rm -f "$log/$name.txt" "$log/$name.status" "$log/$name.time"; done
echo "running $(wc -l <"$list") suites, $jobs at a time (logs in $log/)"
t0=$(date +%s)
xargs -P "$jobs" -L 1 sh tests/run.sh --one <"$list"
wall=$(($(date +%s) - t0))

total_pass=0
total_fail=0
total_skip=0
for name in $(cut -d' ' -f1 "$list"); do
    out="$log/$name.txt"
    status=$(cat "$log/$name.status" 2>/dev/null || echo 1)
    echo "== $name ($(cat "$log/$name.time" 2>/dev/null || echo ?) s)"
    grep -v '^ok ' "$out" 2>/dev/null | tail -n 40
    line=$(grep -E '[0-9]+ passed, [0-9]+ failed' "$out" 2>/dev/null | tail -n 1)
    if [ -z "$line" ]; then
        echo "$name: crashed (status $status) before reporting; see $out"
        total_fail=$((total_fail + 1))
        continue
    fi
    p=$(echo "$line" | grep -oE '[0-9]+ passed' | grep -oE '[0-9]+')
    f=$(echo "$line" | grep -oE '[0-9]+ failed' | grep -oE '[0-9]+')
    s=$(echo "$line" | grep -oE '[0-9]+ skipped' | grep -oE '[0-9]+')
    s=${s:-0}
    # a non-zero status with no failure counted: a crash after the summary,
    # or (CI=true) skips, which are counted below
    if [ "$status" -ne 0 ] && [ "$f" -eq 0 ] && ! { [ "${CI:-}" = true ] && [ "$s" -gt 0 ]; }; then f=1; fi
    total_pass=$((total_pass + p))
    total_fail=$((total_fail + f))
    total_skip=$((total_skip + s))
done
if [ -z "${CLANG:-}" ] && [ $# -eq 0 ]; then
    echo "== unit-clang"
    echo "skip clang is not installed (sudo apt-get install clang): no clang build"
    total_skip=$((total_skip + 1))
fi
echo
echo "suites: ${wall} s wall"
echo "$total_pass passed, $total_fail failed, $total_skip skipped"
[ "$total_fail" -eq 0 ] || exit 1
if [ "$total_skip" -gt 0 ] && [ "${CI:-}" = true ]; then
    echo "CI=true: $total_skip checks were skipped; a CI machine must have every tool (.ci/run installs them)"
    exit 1
fi
exit 0
