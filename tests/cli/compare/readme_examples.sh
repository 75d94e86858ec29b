#!/bin/sh
# Compares every command of the README's examples between two builds:
#   sh tests/cli/compare/readme_examples.sh OLD_RATTLE NEW_RATTLE
# stdout byte for byte (files too), except JSON, which is compared as
# values: the same keys in the same order and the same doubles (the one
# intended change is that JSON numbers are now the shortest text that reads
# back as the same double: 1.985, not 1.9850000000000001), with the timing
# field "seconds" left out.  Exit statuses must agree too.  Not part of
# `make test` (it needs a second build).  Prints one line per example and
# "N same, N different".
OLD=$(cd "$(dirname "${1:?usage: readme_examples.sh OLD_RATTLE NEW_RATTLE}")" && pwd)/$(basename "$1")
NEW=$(cd "$(dirname "${2:?usage: readme_examples.sh OLD_RATTLE NEW_RATTLE}")" && pwd)/$(basename "$2")
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
same=0
diff=0

# json_same A B: equal as JSON values, key order kept, "seconds" ignored;
# the expected extra key of the new side (uncertainty's "params") removed.
json_same() {
    python3 - "$1" "$2" <<'PY'
import json, sys
from collections import OrderedDict
def load(p):
    out = []
    for line in open(p):
        line = line.strip()
        if line:
            out.append(json.loads(line, object_pairs_hook=OrderedDict))
    return out
def strip(x):
    if isinstance(x, dict):
        return [(k, strip(v)) for k, v in x.items() if k != "seconds"]
    if isinstance(x, list):
        return [strip(v) for v in x]
    return x
a, b = load(sys.argv[1]), load(sys.argv[2])
for o in b:  # the params block uncertainty gained is the other intended change
    if isinstance(o, dict) and "exponent" in o and "params" in o:
        del o["params"]
sys.exit(0 if strip(a) == strip(b) else 1)
PY
}

# run NAME KIND CMD...: KIND is text or json; {B} in CMD is the binary, {D} a directory
run() {
    name=$1 kind=$2
    shift 2
    for side in old new; do
        bin=$OLD
        [ $side = new ] && bin=$NEW
        d="$W/$side-$name"
        mkdir -p "$d"
        cmd=$(printf '%s\n' "$*" | sed "s|{B}|$bin|g; s|{D}|$d|g")
        (cd "$d" && sh -c "$cmd" >"$d/.stdout" 2>/dev/null; echo $? >"$d/.status")
    done
    o="$W/old-$name" n="$W/new-$name"
    ok=1
    cmp -s "$o/.status" "$n/.status" || ok=0
    if [ $kind = json ]; then
        json_same "$o/.stdout" "$n/.stdout" || ok=0
    else
        cmp -s "$o/.stdout" "$n/.stdout" || ok=0
    fi
    for f in "$o"/*; do # files the example wrote
        [ -e "$f" ] || continue
        b=$(basename "$f")
        case $b in *.json) json_same "$f" "$n/$b" || ok=0 ;; *) cmp -s "$f" "$n/$b" || ok=0 ;; esac
    done
    if [ $ok = 1 ]; then
        same=$((same + 1)); echo "same       $name"
    else
        diff=$((diff + 1)); echo "DIFFERENT  $name"
    fi
}

run version text '{B} --version'
run orbit text '{B} orbit --alpha 1.985 --sigma 0.02 --seed 7 --transient 1000 --impacts 500 > orbit.csv'
run flow text '{B} flow --alpha 1.985 --transient 2000 --impacts 5 --per-period 400 > portrait.csv'
run attractors json '{B} attractors --alpha 1.985 --json'
run attractors-text text '{B} attractors --alpha 1.985'
run lyap-json json '{B} lyap --alpha 1.95 --json'
run lyap-text text '{B} lyap --alpha 1.95'
run lyap-series text '{B} lyap --sigma 0.02 --series --every 1000 > lyap.csv'
run hop text '{B} hop --sigma 0.003:0.04:12 --seeds 5 --impacts 50000 --quiet'
run hop-json json '{B} hop --sigma 0.003:0.04:12 --seeds 5 --impacts 50000 --start B --tol 0.1 --confirm 10 --threads 2 --json --quiet'
run basin json '{B} basin --width 150 --height 150 --v0 -3:3 --tau0 0:6.283185307179586 --s0 -0.5 --out basin.ppm --csv cells.csv --json --box 5 --threads 2 --quiet'
run basin-pgm text '{B} basin --width 90 --height 70 --out basin.pgm --quiet'
run uncertainty text '{B} uncertainty --samples 300 --eps-min 1e-10 --eps-max 1e-2 --eps-count 12 --bootstrap 200 --quiet'
run uncertainty-json json '{B} uncertainty --samples 300 --json --csv u.csv --quiet'
run tiles json 'for k in 1 2 3 4; do {B} basin --width 120 --height 120 --threads 1 --quiet --tile $k/4 --out tile-$k.txt || exit 1; done; {B} merge tile-*.txt --out basin.ppm --csv basin.csv --json > basin.json; rm tile-*.txt'
run bifurcation text '{B} bifurcation > fig2.csv'
run bifurcation-summary text '{B} bifurcation --alpha-min 1.94 --alpha-max 2.0 --columns 600 --summary'
run bifurcation-follow text '{B} bifurcation --follow-down --alpha-min 1.95 --alpha-max 1.985 --quiet'
run snapshot-fig4b text '{B} snapshot basins --v0 0.8 --tau0 3.2 --keys "x--------<Enter>" --out fig4b.svg'
run snapshot-dashboard text '{B} snapshot dashboard --size 120x40 --sigma 0.01 --out d.txt && {B} snapshot time --ascii --theme light --out t.ans'
echo "$same same, $diff different"
[ "$diff" -eq 0 ]
