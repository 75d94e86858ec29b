# Shared helpers for the shell test suites (sourced, not run).
# Each check prints "ok"/"FAIL"/"skip"; finish prints
# "<suite>: N passed, N failed, N skipped".
#
# A check that cannot run because a tool is missing (python3, tmux, an ASan
# build) is reported with skip, never as a pass: locally a skip is shown and
# counted; with CI=true a skip fails the suite (and make test), because a CI
# machine is expected to have every tool (.ci/run installs them).
RATTLE=${RATTLE:-./rattle}
ASAN_RATTLE=${ASAN_RATTLE:-build/asan/rattle}
T_PASS=0
T_FAIL=0
T_SKIP=0
TMPD=$(mktemp -d)
trap 'rm -rf "$TMPD"' EXIT

# the status a check's command returns when it could not run (automake's 77)
SKIP_STATUS=77

# py3_fast: the directory of the python3 interpreter itself first on PATH,
# so that every python3 of the suite (in sh -c strings too) runs it
# directly rather than through a version manager's shim (a pyenv shim
# costs about 0.5 CPU-s per call); the suites that run python3 call it
# once.  A pyenv shim is resolved as pyenv resolves it, without a process:
# PYENV_VERSION, else the nearest .python-version from here up, else
# PYENV_ROOT/version; a version that is not an installed directory
# (an alias, a prefix, "system") is asked of python3 itself.  Without
# python3, or when python3 is the interpreter: nothing.
py3_fast() {
    _py=$(command -v python3 2>/dev/null) || return 0
    _pd=
    case $_py in
    */shims/python3)
        _root=${_py%/shims/python3}
        _v=${PYENV_VERSION:-}
        if [ -z "$_v" ]; then
            _d=$PWD
            while :; do
                if [ -f "$_d/.python-version" ]; then
                    read -r _v _ <"$_d/.python-version"
                    break
                fi
                [ -n "$_d" ] && [ "$_d" != / ] || break
                _d=${_d%/*}
            done
        fi
        [ -n "$_v" ] || { [ -f "$_root/version" ] && read -r _v _ <"$_root/version"; }
        _v=${_v%%:*}
        [ -n "$_v" ] && [ -x "$_root/versions/$_v/bin/python3" ] && _pd=$_root/versions/$_v/bin
        ;;
    esac
    [ -n "$_pd" ] ||
        _pd=$(python3 -c 'import os, sys; print(os.path.dirname(os.path.realpath(sys.executable)))' 2>/dev/null)
    [ -n "$_pd" ] && [ -x "$_pd/python3" ] && [ "$_pd" != "$(dirname "$_py")" ] || return 0
    PATH=$_pd:$PATH
    export PATH
}

pass() { T_PASS=$((T_PASS + 1)); echo "ok   $1"; }
fail() { T_FAIL=$((T_FAIL + 1)); echo "FAIL $1"; }
skip() { T_SKIP=$((T_SKIP + 1)); echo "skip $1"; }
check() { # check "description" command...   (passes when command succeeds;
          # skipped when it returns $SKIP_STATUS)
    d=$1; shift
    "$@"
    _st=$?
    if [ "$_st" -eq 0 ]; then pass "$d"
    elif [ "$_st" -eq "$SKIP_STATUS" ]; then skip "$d"
    else fail "$d"; fi
}
finish() {
    echo "${SUITE:-shell}: $T_PASS passed, $T_FAIL failed, $T_SKIP skipped"
    [ "$T_FAIL" -eq 0 ] || return 1
    if [ "$T_SKIP" -gt 0 ] && [ "${CI:-}" = true ]; then
        echo "${SUITE:-shell}: CI=true and $T_SKIP checks skipped: install what they need (see .ci/run)"
        return 1
    fi
    return 0
}
