#!/bin/sh
# compare_outputs.sh REF: every example command of README.md gives the same
# bytes on a reference build of git ref REF and on the working tree's ./rattle.
# A developer tool for changes that must not change behaviour (a refactor);
# not part of make test.
#
#   sh tests/compare_outputs.sh main        # or any commit, tag or branch
#   KEEP=1 sh tests/compare_outputs.sh REF  # keep the temporary directory
#
# The examples: the lines of README.md's code blocks (fenced ``` blocks and
# blocks indented by four spaces) that start with `rattle ` or `./rattle `,
# with their `\` continuation lines.  Skipped: the explorer (`rattle` with no
# command, `rattle explore`, only options) and synopses that are not runnable
# (with `[`, `|` between alternatives, `...` or `…`).
#
# Each example runs with sh -c in its own empty directory, once per build
# (`rattle` in command position replaced by the build's binary).  Compared:
# the exit status, stdout, and every file the command wrote (byte for byte).
# stderr is compared too, but a difference there is only reported: progress
# lines carry timings.  The reference is built from `git archive REF` in a
# temporary directory with the same make; the working tree's ./rattle is
# rebuilt first (make ./rattle).
set -u
cd "$(dirname "$0")/.." || exit 2
if [ $# -ne 1 ]; then
    echo "usage: sh tests/compare_outputs.sh REF   (a git commit, tag or branch)" >&2
    exit 2
fi
REF=$1
if ! git rev-parse --verify -q "$REF^{commit}" >/dev/null; then
    echo "compare_outputs: '$REF' is not a git commit, tag or branch" >&2
    exit 2
fi
W=$(mktemp -d)
[ -n "${KEEP:-}" ] || trap 'rm -rf "$W"' EXIT
unset MAKEFLAGS MFLAGS MAKELEVEL
JOBS=$(nproc 2>/dev/null || echo 2)

echo "building the working tree's ./rattle"
make -s -j"$JOBS" ./rattle || exit 1
NEW=$(pwd)/rattle
echo "building $REF ($(git rev-parse --short "$REF")) in $W/ref"
mkdir -p "$W/ref"
git archive "$REF" | tar -x -C "$W/ref" || exit 1
make -s -C "$W/ref" -j"$JOBS" ./rattle >"$W/ref-build.log" 2>&1 || {
    tail -n 20 "$W/ref-build.log"; echo "compare_outputs: the reference does not build" >&2; exit 1; }
OLD=$W/ref/rattle

# the examples, one per line, continuation lines joined
awk '
    /^```/ { fenced = !fenced; next }
    {
        line = $0
        if (fenced) code = 1
        else if (line ~ /^    /) { code = 1; sub(/^    /, "", line) }
        else code = 0
        if (!code) { cont = ""; next }
        if (cont != "") { line = cont " " line; cont = "" }
        else if (line !~ /^(\.\/)?rattle( |$)/) next
        sub(/^ +/, "", line)
        if (line ~ /\\$/) { sub(/\\$/, "", line); cont = line; next }
        gsub(/  +/, " ", line)
        print line
    }' README.md >"$W/all.txt"
: >"$W/examples.txt"
nskip=0
while IFS= read -r cmd; do
    second=$(echo "$cmd" | awk '{ print $2 }')
    case "$second" in
    "" | -* | explore) nskip=$((nskip + 1)); echo "skip (explorer): $cmd"; continue ;;
    esac
    case "$cmd" in
    *"["* | *"..."* | *"…"* | *" A|B"*) nskip=$((nskip + 1)); echo "skip (synopsis): $cmd"; continue ;;
    esac
    echo "$cmd" >>"$W/examples.txt"
done <"$W/all.txt"

# run BIN DIR CMD: CMD in the empty directory DIR with `rattle` replaced by BIN
run() {
    mkdir -p "$2/files"
    c=$(printf '%s\n' "$3" | sed -E "s#(^|[|;&(] *)(\./)?rattle( |\$)#\1$1\3#g")
    (cd "$2/files" && sh -c "$c" >../stdout 2>../stderr; echo $? >../status)
}

i=0 nsame=0 ndiff=0 nerr=0
while IFS= read -r cmd; do
    i=$((i + 1))
    d=$W/cases/$i
    run "$OLD" "$d/old" "$cmd"
    run "$NEW" "$d/new" "$cmd"
    bad=""
    cmp -s "$d/old/status" "$d/new/status" ||
        bad="$bad status $(cat "$d/old/status")->$(cat "$d/new/status")"
    cmp -s "$d/old/stdout" "$d/new/stdout" || bad="$bad stdout"
    if ! diff -r "$d/old/files" "$d/new/files" >/dev/null 2>&1; then bad="$bad files"; fi
    if [ -z "$bad" ]; then
        nsame=$((nsame + 1))
        note=""
        cmp -s "$d/old/stderr" "$d/new/stderr" || note=" (stderr differs: timings?)"
        echo "same   $cmd$note"
    else
        ndiff=$((ndiff + 1))
        echo "DIFF   $cmd:$bad"
        diff "$d/old/stdout" "$d/new/stdout" | head -n 10 | sed 's/^/         /'
        diff -r "$d/old/files" "$d/new/files" 2>&1 | head -n 10 | sed 's/^/         /'
    fi
    [ "$(cat "$d/new/status")" -eq 0 ] || nerr=$((nerr + 1))
done <"$W/examples.txt"
echo
echo "$i examples: $nsame identical, $ndiff different ($nskip skipped; $nerr exited non-zero on the working tree)"
[ -n "${KEEP:-}" ] && echo "kept: $W/cases/N/{old,new}/{stdout,stderr,status,files/}"
[ "$ndiff" -eq 0 ]
