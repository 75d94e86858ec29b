# Shared helpers for the shell test suites (sourced, not run).
# Each check prints "ok"/"FAIL"; finish prints "<suite>: N passed, N failed".
RATTLE=${RATTLE:-./rattle}
ASAN_RATTLE=${ASAN_RATTLE:-build/asan/rattle}
T_PASS=0
T_FAIL=0
TMPD=$(mktemp -d)
trap 'rm -rf "$TMPD"' EXIT

pass() { T_PASS=$((T_PASS + 1)); echo "ok   $1"; }
fail() { T_FAIL=$((T_FAIL + 1)); echo "FAIL $1"; }
check() { # check "description" command...   (passes when command succeeds)
    d=$1; shift
    if "$@"; then pass "$d"; else fail "$d"; fi
}
finish() {
    echo "${SUITE:-shell}: $T_PASS passed, $T_FAIL failed"
    [ "$T_FAIL" -eq 0 ]
}
