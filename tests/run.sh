#!/bin/sh
# Runs every test suite, several at a time, and prints, last, the total line
# "N passed, N failed, N skipped".  Each suite prints its own
# "<suite>: N passed, N failed[, N skipped]" line; a suite that crashes
# before printing one counts as one failure.  With CI=true a skipped check
# fails the run: a CI machine must have every tool (.ci/run installs them).
#
#   sh tests/run.sh [NAME...]     run the suites (only those whose names
#                                 contain a NAME) against the built trees
#   TEST_JOBS=N                   suites run at once (default: cores + 1; the
#                                 tmux suites mostly wait on the screen)
#   sh tests/run.sh --makefile [NAME...]
#                                 print a make fragment with one phony target
#                                 per suite (suite-NAME) that depends on the
#                                 binaries the suite runs, and test-suites
#                                 over all of them: make test uses it so that
#                                 each suite starts as soon as its binaries
#                                 are linked, while the other trees compile
#   sh tests/run.sh --summary     the summary of the last --makefile selection
#
# Suites (logs in build/test-logs/NAME.txt):
#   unit-K      build/test_unit             (all unit tests, -O2)
#   unit-asan-K build/asan/test_unit        (ASan + UBSan, built by clang -Werror when
#                                           clang is installed, else by cc)
#   unit-tsan-K build/tsan/test_unit        (ThreadSanitizer: the TEST_THREADS cases)
#               (K = 1, 2: each tree's cases in two shards, test_unit --shard K/2)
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
# into $log/NAME.status, its start (seconds since the epoch) into
# $log/NAME.start and its wall time in seconds into $log/NAME.time
if [ "${1:-}" = --one ]; then
    name=$2; shift 2
    t0=$(date +%s)
    echo "$t0" >"$log/$name.start"
    # with GNU time installed, the suite's CPU seconds (user + system of it
    # and its children; the tmux suites add their server's in cpu-NAME.txt)
    if [ -x /usr/bin/time ]; then
        /usr/bin/time -f '%U %S' -o "$log/$name.cpu" "$@" >"$log/$name.txt" 2>&1
    else
        "$@" >"$log/$name.txt" 2>&1
    fi
    echo $? >"$log/$name.status"
    t=$(($(date +%s) - t0))
    echo "$t" >"$log/$name.time"
    line=$(grep -E '[0-9]+ passed, [0-9]+ failed' "$log/$name.txt" | tail -n 1)
    echo "  done $name (${t} s): ${line:-no summary line}"
    exit 0
fi

CLANG=${CLANG-$(command -v clang 2>/dev/null)}
jobs=${TEST_JOBS:-$(( $(nproc 2>/dev/null || echo 2) + 1 ))}

mode=run
case ${1:-} in
--makefile) mode=makefile; shift ;;
--summary) mode=summary; shift ;;
esac

list=$log/suites.txt
needs=$log/suites.needs
if [ "$mode" != summary ]; then
# the suites, in the order they should start (the longest first, so that
# the parallel run ends early): add NAME NEEDS COMMAND..., NEEDS being the
# binaries the suite runs, comma-separated
: >"$list"
: >"$needs"
add() {
    n=$1 d=$2
    shift 2
    echo "$n $*" >>"$list"
    echo "$n $d" >>"$needs"
}
PLAIN=./rattle
BOTH=./rattle,build/asan/rattle
# each unit tree as two shards (test_unit --shard K/2) that run at once, so
# that the last tree to link does not leave a core idle at the end
for k in 1 2; do add unit-asan-$k build/asan/test_unit build/asan/test_unit --shard $k/2; done
[ -f tests/tui/test_explorer.sh ] && add tui-explorer "$BOTH" sh tests/tui/test_explorer.sh
for k in 1 2; do add unit-$k build/test_unit build/test_unit --shard $k/2; done
for t in tests/tui/test_*.sh; do
    [ -f "$t" ] || continue
    case "$t" in */test_explorer.sh) continue ;; esac
    n=$(basename "$t" .sh | sed 's/^test_//; s/_/-/g'); add "tui-$n" "$PLAIN" sh "$t"
done
add screenshots "$PLAIN" sh tests/screenshots.sh --check
add golden "$PLAIN" sh tests/golden/test_golden.sh
for t in tests/cli/test_*.sh; do
    [ -f "$t" ] || continue
    n=$(basename "$t" .sh | sed 's/^test_//; s/_/-/g')
    case $n in
    fuzz) add "cli-$n" "$BOTH,build/asan/fuzz_tile,build/asan/fuzz_prompt" sh "$t" ;;
    *) add "cli-$n" "$BOTH" sh "$t" ;;
    esac
done

# the TSan tree last: make starts compiling a tree when it reaches the
# first suite that needs it, and links none before it has started every
# object it reached, so the ASan tree's suites start sooner this way
for k in 1 2; do add unit-tsan-$k build/tsan/test_unit build/tsan/test_unit --threads --shard $k/2; done

# Start order: the longest suites first (their CPU seconds from make test,
# build/test-logs/NAME.cpu), so that none starts late and holds up the end,
# then the rest in the order added.  make test has built the plain tree
# before, so its suites come first (the lecture's mostly waits on tmux and
# overlaps the other trees' compiles); the order is also the one make
# builds the other trees in: ASan, then TSan.
first="tui-lecture unit-1 unit-2 screenshots unit-asan-1 unit-asan-2 cli-safe tui-explorer"
awk -v first="$first" 'BEGIN { n = split(first, f, " "); for (i = 1; i <= n; i++) rank[f[i]] = i }
    { line[NR] = $0; name[NR] = $1 }
    END { for (i = 1; i <= n; i++) for (k = 1; k <= NR; k++) if (name[k] == f[i]) print line[k]
          for (k = 1; k <= NR; k++) if (!(name[k] in rank)) print line[k] }' "$list" >"$list.new"
mv "$list.new" "$list"

if [ $# -gt 0 ]; then
    for want in "$@"; do grep -F -- "$want" "$list" | cut -d' ' -f1; done | sort -u >"$list.want"
    awk 'NR == FNR { w[$1] = 1; next } ($1 in w)' "$list.want" "$list" >"$list.new"
    mv "$list.new" "$list"
fi
filtered=$#
fi # the list (--summary reads the one --makefile wrote)

# summary: every suite's line, the failures' logs, the total; exit 1 on a
# failure (or, with CI=true, on a skipped check)
summary() {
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
    if [ -z "${CLANG:-}" ] && [ "$filtered" -eq 0 ]; then
        echo "== clang"
        echo "skip clang is not installed (sudo apt-get install clang): the ASan tree was built by cc, no clang build"
        total_skip=$((total_skip + 1))
    fi
    echo
    if [ "$mode" = summary ]; then
        echo "builds and suites: ${wall} s wall"
    else
        echo "suites: ${wall} s wall"
    fi
    echo "$total_pass passed, $total_fail failed, $total_skip skipped"
    [ "$total_fail" -eq 0 ] || return 1
    if [ "$total_skip" -gt 0 ] && [ "${CI:-}" = true ]; then
        echo "CI=true: $total_skip checks were skipped; a CI machine must have every tool (.ci/run installs them)"
        return 1
    fi
    return 0
}

if [ "$mode" = summary ]; then
    filtered=$(cat "$log/suites.filtered" 2>/dev/null || echo 0)
    t0=$(cat "$log/suites.start" 2>/dev/null || date +%s)
    wall=$(($(date +%s) - t0))
    summary
    exit $?
fi

for name in $(cut -d' ' -f1 "$list"); do rm -f "$log/$name.txt" "$log/$name.status" "$log/$name.time" "$log/$name.start"; done

if [ "$mode" = makefile ]; then
    # the clean-up above runs now, not when make starts each suite: a suite
    # whose binaries fail to build leaves no log, and the summary counts it
    echo "# generated by tests/run.sh --makefile: one target per suite"
    printf '.PHONY: test-suites'
    for name in $(cut -d' ' -f1 "$list"); do printf ' suite-%s' "$name"; done
    echo
    printf 'test-suites:'
    for name in $(cut -d' ' -f1 "$list"); do printf ' suite-%s' "$name"; done
    echo
    while read -r name cmd; do
        d=$(awk -v n="$name" '$1 == n { print $2 }' "$needs" | tr ',' ' ')
        echo "suite-$name: $d"
        printf '\t@sh tests/run.sh --one %s %s\n' "$name" "$cmd"
    done <"$list"
    echo "$filtered" >"$log/suites.filtered"
    date +%s >"$log/suites.start"
    exit 0
fi

echo "running $(wc -l <"$list") suites, $jobs at a time (logs in $log/)"
t0=$(date +%s)
xargs -P "$jobs" -L 1 sh tests/run.sh --one <"$list"
wall=$(($(date +%s) - t0))
summary
