#!/bin/sh
# make install / make uninstall into a temporary DESTDIR: the binary, the man
# page and the bash and zsh completions land where PREFIX says, the installed
# binary runs (--version), the installed page renders (man -l), and
# uninstall leaves no file behind.
#
# The man page and the completions come from `rattle manpage` and `rattle
# completion bash|zsh`.  If this build of rattle lacks them, the real install
# is a skipped check (a failure under CI=true), and the Makefile's install
# and uninstall rules are still exercised, with a small stand-in program
# that prints a fixed page and fixed completions, in a copy of the Makefile.
cd "$(dirname "$0")/../.." || exit 2
SUITE=cli-install
. tests/cli/lib.sh

# make from a test run by make: no inherited job server or flags
unset MAKEFLAGS MFLAGS MAKELEVEL
T=$TMPD

# installed_ok ROOT PREFIX BINARY: the four files, mode, --version, man -l
installed_ok() {
    root=$1 prefix=$2
    check "$3: binary at PREFIX/bin, executable" test -x "$root$prefix/bin/rattle"
    check "$3: man page at PREFIX/share/man/man1/rattle.1" test -s "$root$prefix/share/man/man1/rattle.1"
    check "$3: bash completion at PREFIX/share/bash-completion/completions/rattle" \
        test -s "$root$prefix/share/bash-completion/completions/rattle"
    check "$3: zsh completion at PREFIX/share/zsh/site-functions/_rattle" \
        test -s "$root$prefix/share/zsh/site-functions/_rattle"
    check "$3: the installed binary's --version" \
        sh -c '"$1" --version | grep -Eq "^rattle [0-9]+\.[0-9]+\.[0-9]+$"' sh "$root$prefix/bin/rattle"
    if command -v man >/dev/null 2>&1; then
        check "$3: man -l renders the installed page (NAME, rattle)" sh -c '
            MANWIDTH=80 man -l "$1" 2>"$2" >"$2.txt" && grep -q "NAME" "$2.txt" && grep -q "rattle" "$2.txt"' \
            sh "$root$prefix/share/man/man1/rattle.1" "$T/man.err"
    else
        skip "$3: man is not installed (sudo apt-get install man-db): man -l not run"
    fi
    check "$3: nothing outside DESTDIR/PREFIX" sh -c '
        [ -z "$(find "$1" -type f | grep -v "^$1$2/")" ]' sh "$root" "$prefix"
}

# ---- the real program ----------------------------------------------------------
# (absent: "unknown command"; present but failing: a failure below, not a skip)
if ! ./rattle manpage 2>&1 >/dev/null | grep -q 'unknown command' &&
   ! ./rattle completion bash 2>&1 >/dev/null | grep -q 'unknown command'; then
    D=$T/root
    if make --no-print-directory -s install DESTDIR="$D" PREFIX=/usr >"$T/inst.log" 2>&1; then
        pass "make install DESTDIR=... PREFIX=/usr: status 0"
    else
        fail "make install DESTDIR=... PREFIX=/usr: $(tail -n 3 "$T/inst.log")"
    fi
    installed_ok "$D" /usr "rattle"
    check "the installed page is the one rattle manpage prints" \
        sh -c './rattle manpage | cmp -s - "$1"' sh "$D/usr/share/man/man1/rattle.1"
    make --no-print-directory -s uninstall DESTDIR="$D" PREFIX=/usr >"$T/un.log" 2>&1
    check "make uninstall: status 0, no file left" sh -c '[ -z "$(find "$1" -type f)" ]' sh "$D"
else
    skip "./rattle has no 'manpage' / 'completion bash|zsh' subcommands yet: real install not tested"
fi

# ---- the Makefile's rules, with a stand-in program ------------------------------
S=$T/stand
mkdir -p "$S"
cp Makefile "$S/Makefile"
cat >"$S/rattle" <<'STAND'
#!/bin/sh
case "$1 $2" in
"--version ") echo "rattle 0.0.0" ;;
"manpage ") printf '.TH RATTLE 1\n.SH NAME\nrattle \\- stand-in\n' ;;
"completion bash") echo "complete -W 'orbit flow' rattle" ;;
"completion zsh") printf '#compdef rattle\n_arguments "1: :(orbit flow)"\n' ;;
*) exit 2 ;;
esac
STAND
chmod 755 "$S/rattle"
# make must not try to rebuild the stand-in: no sources in the copy
D=$T/sroot
if make --no-print-directory -s -C "$S" install DESTDIR="$D" >"$T/sinst.log" 2>&1; then
    pass "stand-in: make install DESTDIR=... (default PREFIX): status 0"
else
    fail "stand-in: make install: $(tail -n 3 "$T/sinst.log")"
fi
installed_ok "$D" /usr/local "stand-in"
check "stand-in: the page installed is build/rattle.1, mode 644" \
    sh -c '[ "$(stat -c %a "$1")" = 644 ] && cmp -s "$1" "$2"' sh \
    "$D/usr/local/share/man/man1/rattle.1" "$S/build/rattle.1"
check "stand-in: the binary is mode 755" sh -c '[ "$(stat -c %a "$1")" = 755 ]' sh "$D/usr/local/bin/rattle"
make --no-print-directory -s -C "$S" uninstall DESTDIR="$D" >"$T/sun.log" 2>&1
check "stand-in: make uninstall leaves no file" sh -c '[ -z "$(find "$1" -type f)" ]' sh "$D"
D2=$T/sroot2
make --no-print-directory -s -C "$S" install DESTDIR="$D2" PREFIX=/opt/r >/dev/null 2>&1
check "stand-in: PREFIX=/opt/r puts everything under /opt/r" \
    sh -c '[ "$(find "$1" -type f | wc -l)" -eq 4 ] && [ -z "$(find "$1" -type f | grep -v "^$1/opt/r/")" ]' sh "$D2"
make --no-print-directory -s -C "$S" uninstall DESTDIR="$D2" PREFIX=/opt/r >/dev/null 2>&1
check "stand-in: uninstall with the same PREFIX leaves no file" sh -c '[ -z "$(find "$1" -type f)" ]' sh "$D2"

finish
