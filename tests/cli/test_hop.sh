#!/bin/sh
# rattle hop: bad input (exit 2, one line on stderr, nothing on stdout),
# output formats, thread-count independence, the rule-of-three sentence.
cd "$(dirname "$0")/../.." || exit 2
. tests/cli/lib.sh
py3_fast
SUITE=cli-hop

# bad ARGS...: exit status 2, exactly one stderr line, empty stdout
bad() {
    "$RATTLE" hop "$@" >"$TMPD/out" 2>"$TMPD/err"
    st=$?
    n=$(wc -l <"$TMPD/err")
    if [ "$st" -eq 2 ] && [ "$n" -eq 1 ] && [ ! -s "$TMPD/out" ]; then
        pass "bad input: $*"
    else
        fail "bad input: $* (status $st, $n stderr lines, $(wc -c <"$TMPD/out") stdout bytes)"
        sed 's/^/    /' "$TMPD/err"
    fi
}

bad --sigma 0.01,,0.02
bad --sigma ,0.01
bad --sigma 0.01,
bad --sigma ''
bad --sigma 0.04:0.003:5          # inverted range
bad --sigma a:b:c
bad --sigma 0.003:0.04:0          # count 0
bad --sigma 0.003:0.04:1
bad --sigma 0.003:0.04:x
bad --sigma 0.003:0.04:5:6
bad --sigma 0.003:0.04
bad --sigma 0:0.04:5              # log range from 0
bad --sigma 0.01:1.5:4
bad --sigma 1
bad --sigma 1.5
bad --sigma -0.01
bad --sigma 0.01,nan
bad --sigma 0.01,0.02x
bad --sigma 0.003:0.04:100000     # absurd count
bad --seeds 0
bad --seeds -3
bad --seeds 99999999
bad --impacts 0
bad --impacts 1e5
bad --impacts 100000000000        # absurd
bad --seeds 10000 --impacts 10000000000 --sigma 0.01,0.02
bad --start C                     # no attractor C at alpha 1.985
bad --start B --alpha 1.97        # only A exists there
bad --start x1
bad --tol 0
bad --tol 2
bad --tol abc
bad --confirm 0
bad --threads -1
bad --alpha x
bad --bogus
bad stray

# the no-A message names the attractors found
"$RATTLE" hop --start B --alpha 1.97 --sigma 0.01 >/dev/null 2>"$TMPD/err"
check "missing attractor is named" grep -q "no periodic attractor B at alpha 1.97 (found: A)" "$TMPD/err"

# sigma 0: no hop, all time on A, the rule-of-three sentence
"$RATTLE" hop --sigma 0 --seeds 2 --impacts 3000 --quiet >"$TMPD/csv0" 2>"$TMPD/err0"
check "sigma 0 exits 0" test $? -eq 0
check "CSV header" grep -q '^sigma,seeds,impacts,hops,hop_rate,hop_rate_upper95,' "$TMPD/csv0"
check "sigma 0: no hop, all time on A" \
    awk -F, 'NR == 2 { ok = ($4 == 0 && $13 == 1 && $15 == 0) } END { exit !ok }' "$TMPD/csv0"
check "rule of three stated" grep -q "no hop in 6000 impacts (2 seeds x 3000); hop rate < 0.0005 per impact (95%, rule of three)" "$TMPD/err0"
check "rule stated" grep -q "rule: tol 0.1, confirm/leave after 10 impacts" "$TMPD/err0"

# list and range
"$RATTLE" hop --sigma 0.003:0.04:4 --seeds 1 --impacts 500 --quiet >"$TMPD/r" 2>/dev/null
check "range gives 4 rows, log spaced" \
    awk -F, 'NR > 1 { s[NR - 1] = $1 } END { exit !(NR == 5 && s[1] == 0.003 && s[4] == 0.04 && s[2] > 0.0070 && s[2] < 0.0072) }' "$TMPD/r"

# 1 and 2 threads: identical output
"$RATTLE" hop --sigma 0.008,0.03 --seeds 3 --impacts 4000 --threads 1 --quiet >"$TMPD/t1" 2>/dev/null
"$RATTLE" hop --sigma 0.008,0.03 --seeds 3 --impacts 4000 --threads 2 --quiet >"$TMPD/t2" 2>/dev/null
check "same output on 1 and 2 threads" cmp -s "$TMPD/t1" "$TMPD/t2"

# JSON: shape and onset
"$RATTLE" hop --sigma 0.003,0.05 --seeds 2 --impacts 5000 --json --quiet >"$TMPD/j" 2>"$TMPD/je"
check "json exits 0" test $? -eq 0
if command -v python3 >/dev/null 2>&1; then
    check "json shape and onset" python3 - "$TMPD/j" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
assert set(d) >= {"params", "runs", "onset_sigma"}, d.keys()
r = d["runs"]
assert [x["sigma"] for x in r] == [0.003, 0.05]
for x in r:
    for k in ("seeds", "impacts", "hops", "hop_rate", "hop_rate_upper95", "residence_mean",
              "time_fraction", "lyapunov_max"):
        assert k in x, k
    assert set(x["residence_mean"]) >= {"A", "B"}
    assert set(x["time_fraction"]) >= {"A", "B", "transient"}
    tf = x["time_fraction"]
    assert abs(tf["A"] + tf["B"] + tf["transient"] - 1) < 1e-12
assert r[0]["hops"] == 0 and r[0]["residence_mean"]["A"] is None
assert r[1]["hops"] > 0 and r[1]["lyapunov_max"] > 0
assert d["onset_sigma"] == 0.05
assert d["params"]["tol"] == 0.1 and d["params"]["confirm"] == 10
EOF
else
    skip "python3 missing: hop --json parse (the grep below still runs)"
    check "json braces (no python3)" grep -q '"onset_sigma":0.05' "$TMPD/j"
fi
"$RATTLE" hop --sigma 0.002 --seeds 1 --impacts 200 --json --quiet >"$TMPD/jn" 2>/dev/null
check "no hop: onset_sigma null" grep -q '"onset_sigma":null' "$TMPD/jn"

# onset sentence in text mode
"$RATTLE" hop --sigma 0.003,0.05 --seeds 1 --impacts 5000 --quiet >/dev/null 2>"$TMPD/oe"
check "onset sentence" grep -q "no hop below sigma = 0.05 in 5000 impacts" "$TMPD/oe"

# help goes to stdout, exit 0
"$RATTLE" hop --help >"$TMPD/h" 2>&1
check "help" grep -q "usage: rattle hop" "$TMPD/h"

# the sanitizer build on a small sweep
if [ -x "$ASAN_RATTLE" ]; then
    "$ASAN_RATTLE" hop --sigma 0.01,0.04 --seeds 2 --impacts 2000 --threads 2 --quiet >"$TMPD/a" 2>"$TMPD/ae"
    check "asan build runs clean" test $? -eq 0
    check "asan output equals plain" cmp -s "$TMPD/a" "$(
        "$RATTLE" hop --sigma 0.01,0.04 --seeds 2 --impacts 2000 --threads 2 --quiet >"$TMPD/p" 2>/dev/null; echo "$TMPD/p")"
fi
finish
