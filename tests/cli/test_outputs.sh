#!/bin/sh
# Where output goes: regular files whole or not at all, devices, FIFOs,
# symlinks and stdout written through; /dev/full reported (status 1, one
# line naming what could not be written), --help and --version included;
# every stop signal (HUP INT TERM QUIT) during basin, uncertainty and
# snapshot gives status 128+N and leaves no temporary; the man page passes
# man --warnings; the completions come from the same tables as --help.
# The expectations are the rules of outfile.h and cli.h, checked with
# stat/test/cmp, never against the program's own earlier output.
cd "$(dirname "$0")/../.." || exit 2
SUITE=cli-outputs
. tests/cli/lib.sh
py3_fast

if [ ! -x "$RATTLE" ]; then
    fail "$RATTLE not built (run make)"
    finish
    exit 1
fi
R=$(cd "$(dirname "$RATTLE")" && pwd)/$(basename "$RATTLE")
D="$TMPD/d"
mkdir -p "$D"
G="basin --width 6 --height 5 --quiet --max-impacts 2000 --attr-samples 40"
no_temp() { ! ls -A "$1" | grep -q '\.tmp\.'; }
# missing_opts DOC PREFIX SUFFIX ROFF HELP: the options of a --help text
# (its lines "  --NAME ...") whose PREFIX NAME SUFFIX is not in the file DOC,
# every '-' of PREFIX NAME written '\-' when ROFF is 1, space-separated
# (one awk pass: no process per option)
missing_opts() {
    awk -v pre="$2" -v suf="$3" -v roff="$4" '
        FNR == NR { doc = doc $0 "\n"; next }
        match($0, /^  --[a-z0-9-]*/) {
            w = pre substr($0, 5, RLENGTH - 4)
            if (roff) { n = split(w, q, "-"); w = q[1]; for (i = 2; i <= n; i++) w = w "\\-" q[i] }
            if (!index(doc, w suf)) m = m " " substr($0, 5, RLENGTH - 4)
        }
        END { printf "%s", m }' "$1" "$5"
}
one_line() { [ "$(wc -l <"$1")" -eq 1 ]; }

# --- /dev/full: "no space", status 1, one line ---------------------------------------
full_case() { # full_case NAME ARGS...
    name=$1; shift
    "$R" "$@" >/dev/full 2>"$TMPD/e"
    st=$?
    # (hop and uncertainty also print their notes on stderr: one line says it)
    if [ $st -eq 1 ] && [ "$(grep -c 'cannot write.*No space' "$TMPD/e")" -eq 1 ] &&
        [ "$(grep -c 'No space' "$TMPD/e")" -eq 1 ]; then
        pass "/dev/full: $name -> status 1, one 'cannot write ... No space' line"
    else
        fail "/dev/full: $name -> status $st: $(head -c 300 "$TMPD/e")"
    fi
}
full_case "--help" --help
full_case "--version" --version
full_case "orbit --help" orbit --help
full_case "basin -h" basin -h
full_case "orbit" orbit --impacts 2000
full_case "lyap --json" lyap --impacts 100 --json
full_case "hop --json" hop --sigma 0.01 --seeds 1 --impacts 100 --json --quiet
full_case "uncertainty --json" uncertainty --samples 5 --json --quiet --attr-samples 40 --max-impacts 2000
full_case "attractors" attractors --samples 20
full_case "bifurcation" bifurcation --columns 20 --points 50 --quiet
full_case "manpage" manpage
full_case "completion bash" completion bash
full_case "snapshot --out -" snapshot time --impacts 100 --out -
full_case "basin --json" $G --json

# --- a device node: written through, stays a device ----------------------------------
# copies of /dev/null (1,3) and /dev/full (1,7) made with mknod in a private
# directory (never the real /dev nodes); needs root, else reported skipped.
if mknod "$D/null" c 1 3 2>/dev/null && mknod "$D/full" c 1 7 2>/dev/null; then
    "$R" $G --csv "$D/null" 2>"$TMPD/e"
    st=$?
    check "device copy of /dev/null: status 0" [ $st -eq 0 ]
    check "device copy of /dev/null: still a character device" [ -c "$D/null" ]
    "$R" $G --csv "$D/full" 2>"$TMPD/e"
    st=$?
    check "device copy of /dev/full: status 1, one line naming --csv or the file" \
        sh -c '[ '$st' -eq 1 ] && [ "$(wc -l <"$1")" -eq 1 ] && grep -q "No space" "$1"' sh "$TMPD/e"
    check "device copy of /dev/full: still a character device" [ -c "$D/full" ]
    "$R" snapshot time --impacts 100 --out "$D/null" --format txt 2>"$TMPD/e"
    st=$?
    check "snapshot to a device: status 0, still a device" sh -c '[ "$1" -eq 0 ] && [ -c "$2" ]' sh "$st" "$D/null"
    check "devices: no temporary left" no_temp "$D"
    rm -f "$D/null" "$D/full"
else
    echo "skip device nodes: mknod not permitted (not root)"
fi

# --- a FIFO: written through, not replaced --------------------------------------------
mkfifo "$D/fifo"
cat "$D/fifo" >"$TMPD/fromfifo" &
reader=$!
"$R" $G --csv "$D/fifo" 2>"$TMPD/e"
st=$?
wait $reader
check "FIFO: status 0" [ $st -eq 0 ]
check "FIFO: still a FIFO" [ -p "$D/fifo" ]
"$R" $G --csv - >"$TMPD/direct" 2>/dev/null
check "FIFO: the reader got the CSV (same bytes as --csv -)" cmp -s "$TMPD/fromfifo" "$TMPD/direct"
check "FIFO: header first" sh -c 'head -n 1 "$1" | grep -qx "v0,tau0,label,impacts"' sh "$TMPD/fromfifo"
rm -f "$D/fifo"

# --- a symlink: followed, the link kept, its target written -----------------------------
mkdir -p "$D/real"
ln -s real/cells.csv "$D/link.csv"
"$R" $G --csv "$D/link.csv" 2>/dev/null
check "symlink: the link is still a link" [ -L "$D/link.csv" ]
check "symlink: its (new) target holds the CSV" cmp -s "$D/real/cells.csv" "$TMPD/direct"
echo old >"$D/real/cells.csv"
"$R" $G --csv "$D/link.csv" 2>/dev/null
check "symlink: an existing target is replaced whole" cmp -s "$D/real/cells.csv" "$TMPD/direct"
check "symlink: no temporary in the target's directory or beside the link" \
    sh -c '! ls -A "$1" "$1/real" | grep -q "\.tmp\."' sh "$D"
ln -s real/x.ppm "$D/l.ppm"
"$R" basin --out "$D/l.ppm" --csv "$D/real/x.ppm" >"$TMPD/o" 2>"$TMPD/e"
st=$?
check "a link and its target given to --out and --csv: status 2, 'same file', nothing written" \
    sh -c '[ '$st' -eq 2 ] && grep -q "same file" "$1" && [ ! -s "$2" ] && [ ! -e "$3/real/x.ppm" ]' \
    sh "$TMPD/e" "$TMPD/o" "$D"
rm -rf "$D/real" "$D/link.csv" "$D/l.ppm"

# --- regular files: new ones get 0666 & ~umask, replaced ones keep their mode ---------------
(umask 022; "$R" $G --csv "$D/new.csv" 2>/dev/null)
check "new file: mode 644 under umask 022" [ "$(stat -c %a "$D/new.csv")" = 644 ]
chmod 600 "$D/new.csv"
"$R" $G --csv "$D/new.csv" 2>/dev/null
check "replaced file: keeps mode 600" [ "$(stat -c %a "$D/new.csv")" = 600 ]
rm -f "$D/new.csv"

# --- snapshot --out -: the picture on stdout ---------------------------------------------
"$R" snapshot time --impacts 500 --size 60x20 --ascii --out - >"$TMPD/snap.txt" 2>/dev/null
"$R" snapshot time --impacts 500 --size 60x20 --ascii --out "$D/snap.txt" 2>/dev/null
check "snapshot --out -: the same bytes as the .txt file" cmp -s "$TMPD/snap.txt" "$D/snap.txt"
"$R" snapshot time --impacts 500 --size 60x20 --out - --format svg 2>/dev/null | head -c 200 >"$TMPD/snap.svg"
check "snapshot --out - --format svg: an SVG" grep -q '<svg' "$TMPD/snap.svg"
rm -f "$D/snap.txt"

# --- stop signals: 128 + N, no temporary, no partial file ------------------------------------
# env --default-signal undoes the shell's ignoring of INT and QUIT in
# background jobs, as for a command started from a terminal.
ulimit -c 0 2>/dev/null
sig_case() { # sig_case SIGNAL NUMBER NAME ARGS...   (ARGS write into $S)
    sig=$1 num=$2 name=$3
    shift 3
    S="$TMPD/sig"
    rm -rf "$S"; mkdir -p "$S"
    # shellcheck disable=SC2086
    env --default-signal=INT,QUIT "$R" "$@" >/dev/null 2>"$TMPD/esig" &
    pid=$!
    sleep 0.25 # well into the work: the handlers are set at start-up
    kill -s "$sig" $pid 2>/dev/null
    wait $pid
    st=$?
    if [ $st -eq $((128 + num)) ] && [ -z "$(ls -A "$S")" ]; then
        pass "$name: SIG$sig -> status $st, no file, no temporary"
    else
        fail "$name: SIG$sig -> status $st (want $((128 + num))), left: $(ls -A "$S" | tr '\n' ' ')"
    fi
}
for s in "HUP 1" "INT 2" "QUIT 3" "TERM 15"; do
    set -- $s
    sig_case $1 $2 basin basin --width 500 --height 500 --quiet --out "$TMPD/sig/b.pgm" --csv "$TMPD/sig/b.csv"
    sig_case $1 $2 uncertainty uncertainty --samples 100000 --quiet --csv "$TMPD/sig/u.csv"
    sig_case $1 $2 snapshot snapshot dashboard --size 400x200 --impacts 3000000 --out "$TMPD/sig/s.svg"
done
sig_case TERM 15 "basin --tile" basin --width 500 --height 500 --quiet --tile 1/2 --out "$TMPD/sig/t.txt"
check "basin: the interruption is said on stderr" grep -q interrupted "$TMPD/esig"

# a signal while the snapshot is being written: held until the file is whole
S="$TMPD/sig"
rm -rf "$S"; mkdir -p "$S"
"$R" snapshot time --size 1000x400 --impacts 500 --out "$S/big.svg" 2>/dev/null &
pid=$!
# has_tmp DIR: some entry of DIR (dotfiles too) has "tmp" in its name (a
# glob in the shell: the wait below starts no process but its sleeps)
has_tmp() {
    for _f in "$1"/* "$1"/.[!.]* "$1"/..?*; do
        case ${_f##*/} in *tmp*) [ -e "$_f" ] && return 0 ;; esac
    done
    return 1
}
i=0
while [ $i -lt 2000 ] && ! has_tmp "$S" && kill -0 $pid 2>/dev/null; do
    sleep 0.005; i=$((i + 1))
done
kill -TERM $pid 2>/dev/null
wait $pid
st=$?
check "TERM during the snapshot's export: status 143 or 0, no temporary" \
    sh -c '{ [ '$st' -eq 143 ] || [ '$st' -eq 0 ]; } && ! ls -A "$1" | grep -q tmp' sh "$S"
check "TERM during the snapshot's export: the file is absent or whole" \
    sh -c '[ ! -e "$1" ] || tail -c 10 "$1" | grep -q "</svg>"' sh "$S/big.svg"

# --- the man page and the completions ------------------------------------------------------
"$R" manpage >"$TMPD/rattle.1"
check "manpage: status 0" [ $? -eq 0 ]
if command -v man >/dev/null 2>&1; then
    MANWIDTH=80 man --warnings -l "$TMPD/rattle.1" >"$TMPD/man.txt" 2>"$TMPD/man.err"
    check "man --warnings -l: no warning" sh -c '[ ! -s "$1" ]' sh "$TMPD/man.err"
    [ -s "$TMPD/man.err" ] && head -5 "$TMPD/man.err"
elif command -v groff >/dev/null 2>&1; then
    groff -ww -man -Tutf8 "$TMPD/rattle.1" >"$TMPD/man.txt" 2>"$TMPD/man.err"
    check "groff -ww: no warning" sh -c '[ ! -s "$1" ]' sh "$TMPD/man.err"
else
    echo "skip man page lint: neither man nor groff"
fi
for c in orbit flow attractors lyap snapshot basin uncertainty merge hop bifurcation continue saddle crisis safe; do
    check "manpage: a section for $c" grep -q "^\.SS \"rattle $c" "$TMPD/rattle.1"
    # every option of --help is in the man page and in both completions
    # (in roff every '-' of an option is written \-)
    "$R" $c --help >"$TMPD/help-$c"
    missing=$(missing_opts "$TMPD/rattle.1" -- "" 1 "$TMPD/help-$c")
    check "manpage: every --help option of $c$missing" [ -z "$missing" ]
done
check "manpage: the explorer's keys (from the ? table)" grep -q 'sigma ramp' "$TMPD/rattle.1"
check "manpage: ENVIRONMENT names RATTLE_FPS, RATTLE_THEME, RATTLE_ASCII, NO_COLOR" \
    sh -c 'for v in RATTLE_FPS RATTLE_THEME RATTLE_ASCII NO_COLOR; do grep -q "^\.B $v" "$1" || exit 1; done' sh "$TMPD/rattle.1"
check "manpage: EXIT STATUS and the tile file format" \
    sh -c 'grep -q "^\.SH EXIT STATUS" "$1" && grep -q "rattle\\\\-basin\\\\-tile 1" "$1"' sh "$TMPD/rattle.1"

"$R" completion bash >"$TMPD/rattle.bash"
check "completion bash: bash -n" bash -n "$TMPD/rattle.bash"
comp() { # comp WORDS...: the completions bash offers for the last word
    bash -c '. "$1"; shift; COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1)); _rattle; printf "%s\n" "${COMPREPLY[@]}"' \
        sh "$TMPD/rattle.bash" "$@"
}
check "completion bash: commands" sh -c '[ "$(comp_out=$("$@"); echo "$comp_out" | grep -c "^basin$")" -eq 1 ]' sh \
    bash -c '. "$1"; COMP_WORDS=(rattle ba); COMP_CWORD=1; _rattle; printf "%s\n" "${COMPREPLY[@]}"' sh "$TMPD/rattle.bash"
check "completion bash: basin --t offers --tau0 --threads --tile" \
    sh -c '[ "$(bash -c ". \"\$1\"; COMP_WORDS=(rattle basin --t); COMP_CWORD=2; _rattle; printf \"%s\\n\" \"\${COMPREPLY[@]}\"" sh "$1" | sort | tr "\n" " ")" = "--tau0 --threads --tile " ]' sh "$TMPD/rattle.bash"
check "completion bash: --theme values" \
    sh -c '[ "$(bash -c ". \"\$1\"; COMP_WORDS=(rattle --theme \"\"); COMP_CWORD=2; _rattle; printf \"%s\\n\" \"\${COMPREPLY[@]}\"" sh "$1" | tr "\n" " ")" = "dark light " ]' sh "$TMPD/rattle.bash"
missing=""
for c in orbit flow attractors lyap snapshot basin uncertainty merge hop bifurcation continue saddle crisis safe explore; do
    [ -f "$TMPD/help-$c" ] || "$R" $c --help >"$TMPD/help-$c"
    for o in $(missing_opts "$TMPD/rattle.bash" -- "" 0 "$TMPD/help-$c"); do missing="$missing $c:$o"; done
done
check "completion bash: every --help option$missing" [ -z "$missing" ]
"$R" completion zsh >"$TMPD/_rattle"
check "completion zsh: starts with #compdef rattle" sh -c 'head -n 1 "$1" | grep -qx "#compdef rattle"' sh "$TMPD/_rattle"
if command -v zsh >/dev/null 2>&1; then
    check "completion zsh: zsh -n" zsh -n "$TMPD/_rattle"
else
    echo "skip zsh -n: zsh not installed"
fi
missing=$(missing_opts "$TMPD/_rattle" "'--" "[" 0 "$TMPD/help-basin")
check "completion zsh: every basin option$missing" [ -z "$missing" ]

# --- the environment of the explorer is documented where its options are ------------------------
"$R" explore --help >"$TMPD/h"
check "explore --help: RATTLE_FPS, RATTLE_THEME, RATTLE_ASCII and NO_COLOR" \
    sh -c 'for v in RATTLE_FPS RATTLE_THEME RATTLE_ASCII NO_COLOR; do grep -q "$v" "$1" || exit 1; done' sh "$TMPD/h"
check "explore --help: the key list of the ? overlay" grep -q 'sigma ramp' "$TMPD/h"

# --- JSON numbers: the shortest text that reads back as the same double ---------------------
"$R" lyap --impacts 200 --json >"$TMPD/j"
check "JSON: alpha 1.985, beta 0.1, r 0.95 (shortest round trip)" \
    grep -q '"params":{"alpha":1.985,"beta":0.1,"gamma":0.1,"r":0.95,' "$TMPD/j"
if command -v python3 >/dev/null 2>&1; then
    check "JSON: every number is the shortest round-trip text (python repr)" python3 -c '
import json, re, sys
text = open(sys.argv[1]).read()
for tok in re.findall(r"(?<=[:,\[])-?[0-9][0-9.eE+-]*", text):
    x = float(tok)
    if x != int(x) or "e" in tok or "." in tok:
        r = repr(x)
        # same digits: the shortest repr and the printed text read back alike and are as short
        if float(tok) != float(r) or len(tok.replace("e-0", "e-").replace("e+", "e")) > len(r.replace("e-0", "e-").replace("e+", "e")):
            sys.exit("not shortest: %s (repr %s)" % (tok, r))
' "$TMPD/j"
fi
finish
