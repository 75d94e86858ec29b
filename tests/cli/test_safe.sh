#!/bin/sh
# rattle safe and rattle orbit --replay: the witnesses of both pairs checked
# by a checker independent of the code that built them (awk over the
# replayed CSV against `rattle attractors --json`): the replay reproduces
# every row, |u| <= sigma_hop, row 0 is a point of X's cycle, the noiseless
# continuation ends on Y's cycle.  Three deliberately broken witnesses must
# each fail the checker.  Bad input: exit 2, one stderr line, no stdout.
cd "$(dirname "$0")/../.." || exit 2
. tests/cli/lib.sh
SUITE=cli-safe

bad() {
    "$RATTLE" "$@" >"$TMPD/out" 2>"$TMPD/err"
    st=$?
    n=$(wc -l <"$TMPD/err")
    if [ "$st" -eq 2 ] && [ "$n" -eq 1 ] && [ ! -s "$TMPD/out" ]; then
        pass "bad input: $*"
    else
        fail "bad input: $* (status $st, $n stderr lines, $(wc -c <"$TMPD/out") stdout bytes)"
        sed 's/^/    /' "$TMPD/err"
    fi
}
bad safe --grid 10
bad safe --grid x
bad safe --controls 0
bad safe --time-limit 0
bad safe --target 1.5
bad safe --witness-dir /nonexistent/dir
bad safe --alpha 1.9:1.8:4
bad safe --alpha 1.9:2.0:1
bad safe --grid 1024 --grid-start 2048
bad orbit --replay /nonexistent/file.csv
printf 'a,b\n' >"$TMPD/junk.csv"
bad orbit --replay "$TMPD/junk.csv"

# the cycle points of attractor $1 as lines "phase v" (from attractors --json)
"$RATTLE" attractors --json >"$TMPD/attr.json"
cycle_of() {
    tr '{' '\n' <"$TMPD/attr.json" | awk -v L="\"label\":\"$1\"" '
        index($0, L) { on = 1; next }
        /"label":/ { on = 0 }
        on && /"tau":/ { gsub(/[",:a-z}\]]+/, " "); print $1, $2 }'
}
cycle_of A >"$TMPD/cyc-A"
cycle_of B >"$TMPD/cyc-B"
check "attractors A and B have 5 cycle points each" \
    test "$(wc -l <"$TMPD/cyc-A")" -eq 5 -a "$(wc -l <"$TMPD/cyc-B")" -eq 5

# check_witness FILE X Y SIGMA: 0 if the witness is sound
check_witness() {
    f=$1; x=$2; y=$3; s=$4
    rows=$(($(wc -l <"$f") - 1))
    "$RATTLE" orbit --replay "$f" --impacts 6000 >"$TMPD/rep.csv" 2>"$TMPD/rep.err" || {
        echo "    replay failed: $(cat "$TMPD/rep.err")"; return 1; }
    head -n $((rows + 1)) "$TMPD/rep.csv" | cmp -s - "$f" || { echo "    replay differs"; return 1; }
    awk -F, -v s="$s" -v a=1.985 'NR > 2 { u = $6 / a - 1; if (u < 0) u = -u;
        if (u > s * (1 + 1e-9)) { print "    |u| = " u " > " s " at row " $1; bad = 1 } }
        END { exit bad }' "$f" || return 1
    awk -F, -v cyc="$TMPD/cyc-$x" 'BEGIN { while ((getline l < cyc) > 0) { split(l, q, " ");
            n++; P[n] = q[1]; V[n] = q[2] } }
        NR == 2 { for (i = 1; i <= n; i++) { dp = $3 - P[i]; dv = $4 - V[i];
            if (dp < 0) dp = -dp; if (dv < 0) dv = -dv; if (dp < 1e-9 && dv < 1e-9) ok = 1 } }
        END { if (!ok) print "    row 0 is not on the cycle"; exit !ok }' "$f" || return 1
    tail -n 10 "$TMPD/rep.csv" | awk -F, -v cyc="$TMPD/cyc-$y" '
        BEGIN { while ((getline l < cyc) > 0) { split(l, q, " "); n++; P[n] = q[1]; V[n] = q[2] } }
        { ok = 0; for (i = 1; i <= n; i++) { dp = $3 - P[i]; dv = $4 - V[i];
            if (dp < 0) dp = -dp; if (dv < 0) dv = -dv; if (dp < 1e-6 && dv < 1e-6) ok = 1 }
          if (!ok) bad = 1 }
        END { if (bad) print "    the continuation does not end on the target cycle"; exit bad }' || return 1
    return 0
}

mkdir -p "$TMPD/w"
"$RATTLE" safe --grid 2048 --time-limit 20 --witness-dir "$TMPD/w" --json --quiet \
    >"$TMPD/safe.json" 2>"$TMPD/safe.err"
check "rattle safe exits 0" test $? -eq 0
check "JSON has the issue's shape" grep -q \
    '^{"params":{.*},"pairs":\[{"from":"A","to":"B","sigma_safe":[^,]*,"sigma_hop":[^,]*,"witness":"[^"]*witness-A-B.csv","witness_impacts":[0-9]*,"grid":2048,"seconds":' \
    "$TMPD/safe.json"
check "JSON has the pair B -> A" grep -q '"from":"B","to":"A"' "$TMPD/safe.json"
hop_of() { tr '{' '\n' <"$TMPD/safe.json" | grep "\"from\":\"$1\"" |
    sed 's/.*"sigma_hop":\([^,]*\),.*/\1/'; }
safe_of() { tr '{' '\n' <"$TMPD/safe.json" | grep "\"from\":\"$1\"" |
    sed 's/.*"sigma_safe":\([^,]*\),.*/\1/'; }
sab=$(hop_of A); sba=$(hop_of B)
check "sigma_hop A->B is a number below 0.01 ($sab)" awk -v s="$sab" 'BEGIN { exit !(s > 0 && s < 0.01) }'
check "sigma_safe <= sigma_hop" awk -v a="$(safe_of A)" -v b="$sab" -v c="$(safe_of B)" -v d="$sba" \
    'BEGIN { exit !(a <= b && c <= d) }'
wab="$TMPD/w/witness-A-B.csv"; wba="$TMPD/w/witness-B-A.csv"
check "witness A->B is sound" check_witness "$wab" A B "$sab"
check "witness B->A is sound" check_witness "$wba" B A "$sba"

# broken on purpose: each must fail the checker
awk -F, -v OFS=, -v s="$sab" 'NR == 5 { $6 = sprintf("%.17g", 1.985 * (1 + 2 * s)) } { print }' \
    "$wab" >"$TMPD/b1.csv"
if check_witness "$TMPD/b1.csv" A B "$sab" >/dev/null; then fail "broken: |u| > sigma_hop passes"
else pass "broken: a flight at 2 sigma_hop is rejected"; fi
# rows 1.. renumbered: replays and ends on B, but does not start on A's cycle
awk -F, -v OFS=, 'NR == 1 { print; next } NR > 2 { $1 = $1 - 1; print }' "$wab" >"$TMPD/b2.csv"
if check_witness "$TMPD/b2.csv" A B "$sab" >/dev/null; then fail "broken: start off X's cycle passes"
else pass "broken: a start off X's cycle is rejected"; fi
# truncated after 2 flights: starts on A, respects sigma, but does not end on B
head -n 4 "$wab" >"$TMPD/b3.csv"
if check_witness "$TMPD/b3.csv" A B "$sab" >/dev/null; then fail "broken: a truncated witness passes"
else pass "broken: a truncated witness (ends on A) is rejected"; fi
# a tampered velocity: the replay itself must refuse it (exit 1)
awk -F, -v OFS=, 'NR == 6 { $4 = $4 + 1e-9 } { print }' "$wab" >"$TMPD/b4.csv"
"$RATTLE" orbit --replay "$TMPD/b4.csv" --impacts 10 >/dev/null 2>"$TMPD/err"
check "replay of a tampered row exits 1 with one message" test $? -eq 1 -a "$(wc -l <"$TMPD/err")" -eq 1

# rattle hop --rare: the two fields of the issue, by label, in every run
"$RATTLE" hop --rare --sigma 0.035 --seeds 1 --impacts 20000 --json --quiet >"$TMPD/rare.json" 2>/dev/null
check "hop --rare exits 0" test $? -eq 0
check "hop --rare: escape_rate and escape_rate_ci for A and B" grep -q \
    '"escape_rate":{"A":[0-9.e-]*,"B":[0-9.e-]*},"escape_rate_ci":{"A":\[[0-9.e-]*,[0-9.e-]*\],"B":\[[0-9.e-]*,[0-9.e-]*\]}}' \
    "$TMPD/rare.json"
# the A rate lies inside its interval, and within a factor 2 of the brute-force hop rate
check "hop --rare: A's rate inside its interval, near the hop rate" awk '
    { match($0, /"hop_rate":[0-9.e-]*/); h = substr($0, RSTART + 11, RLENGTH - 11) + 0
      match($0, /"escape_rate":\{"A":[0-9.e-]*/); r = substr($0, RSTART + 19, RLENGTH - 19) + 0
      match($0, /"escape_rate_ci":\{"A":\[[0-9.e-]*,[0-9.e-]*/); c = substr($0, RSTART + 23, RLENGTH - 23)
      split(c, q, ","); exit !(h > 0 && q[1] + 0 <= r && r <= q[2] + 0 && r <= q[2] && r > h / 2 && r < 2 * h) }' "$TMPD/rare.json"
"$RATTLE" hop --rare --sigma 0.035 --seeds 1 --impacts 20000 --quiet >"$TMPD/rare.csv" 2>/dev/null
check "hop --rare CSV has the escape-rate columns" grep -q \
    ',escape_rate_A,escape_rate_A_lo,escape_rate_A_hi,escape_rate_B,escape_rate_B_lo,escape_rate_B_hi$' \
    "$TMPD/rare.csv"


# the chart drawn (--plot), checked against the CSV of the same run by awk,
# not by the program's plot code: every marker glyph (v sigma_safe, ^
# sigma_hop, * rate 1e-6, # rate 1e-9) lies within one row of where the
# y tick labels (log scale, read from the picture) put its CSV value, in the
# left panel for the first pair and the right one for the second, the k-th
# marker column of a panel being the k-th alpha; every sigma_hop is drawn,
# no series has more markers than values, sigma_hop sits above sigma_safe.
cat >"$TMPD/plot.awk" <<'AWK'
BEGIN { FS = ","; G["v"] = 4; G["^"] = 5; G["*"] = 6; G["#"] = 7 }
FNR == NR {
    if (FNR == 1 || $2 == "") next
    key = $2 "->" $3
    if (!(key in P)) { P[key] = ++np; PK[np] = key }
    p = P[key]; na[p]++
    for (c = 4; c <= 7; c++) { V[p, na[p], c] = $c; if ($c != "" && $c > 0) want[p, c]++ }
    next
}
{ L[FNR] = $0; nl = FNR }
END {
    half = 50; axis = 0
    for (r = 3; r <= nl && !axis; r++) if (L[r] ~ /\+-/) axis = r
    if (!axis) { print "    no x axis line"; exit 1 }
    # tick labels at the start of rows: row, log10 value
    for (r = 3; r < axis; r++)
        if (match(L[r], /^ *[0-9][0-9.e-]*\+/)) {
            s = substr(L[r], 1, RLENGTH - 1); gsub(/ /, "", s)
            nt++; TR[nt] = r; TV[nt] = log(s + 0) / log(10)
        }
    if (nt < 2) { print "    fewer than two y tick labels"; exit 1 }
    for (r = 3; r < axis; r++)
        for (c = 1; c <= length(L[r]); c++) {
            ch = substr(L[r], c, 1)
            if (!(ch in G)) continue
            p = c <= half ? 1 : 2
            nm++; MR[nm] = r; MC[nm] = c; MG[nm] = G[ch]; MP[nm] = p
            if (!((p, c) in seen)) { seen[p, c] = 1; cols[p] = cols[p] " " c }
        }
    bad = 0
    for (p = 1; p <= np; p++) {
        n = split(cols[p], cc, " ")
        # sort the marker columns: the k-th is the k-th alpha
        for (i = 1; i <= n; i++) for (j = i + 1; j <= n; j++) if (cc[j] + 0 < cc[i] + 0) { t = cc[i]; cc[i] = cc[j]; cc[j] = t }
        if (n != na[p]) { print "    " PK[p] ": " n " marker columns for " na[p] " alphas"; bad = 1 }
        for (i = 1; i <= n; i++) K[p, cc[i]] = i
    }
    for (m = 1; m <= nm; m++) {
        p = MP[m]; k = K[p, MC[m]]; v = V[p, k, MG[m]]
        got[p, MG[m]]++
        if (v == "" || v <= 0) { print "    marker at row " MR[m] " col " MC[m] " has no value in the CSV"; bad = 1; continue }
        lv = log(v) / log(10)
        pr = TR[1] + (lv - TV[1]) * (TR[nt] - TR[1]) / (TV[nt] - TV[1])
        if (pr - MR[m] > 1 || MR[m] - pr > 1) { print "    " PK[p] " value " v " at row " MR[m] ", ticks put it at " pr; bad = 1 }
    }
    for (p = 1; p <= np; p++) {
        if (got[p, 5] != want[p, 5]) { print "    " PK[p] ": " got[p, 5] " sigma_hop markers, " want[p, 5] " in the CSV"; bad = 1 }
        for (c = 4; c <= 7; c++) if (got[p, c] > want[p, c]) { print "    " PK[p] ": too many markers of column " c; bad = 1 }
        if (want[p, 5] == 0) { print "    " PK[p] ": no sigma_hop in the CSV"; bad = 1 }
    }
    # sigma_hop above sigma_safe in every column holding both
    for (m = 1; m <= nm; m++) for (q = 1; q <= nm; q++)
        if (MC[m] == MC[q] && MG[m] == 5 && MG[q] == 4 && MR[m] >= MR[q]) { print "    sigma_hop not above sigma_safe at col " MC[m]; bad = 1 }
    exit bad
}
AWK
# One chart run (the AMS rate levels make it the suite's most expensive
# command): its CSV on stdout and its picture (--plot) are both checked.
# One thread: the same chart (safe.h and rare.h do not depend on the count)
# for ~15% less CPU than two.
"$RATTLE" safe --alpha 1.98:1.99:2 --grid 1024 --time-limit 8 --threads 1 --quiet \
    --plot "$TMPD/chart.txt" >"$TMPD/chart.csv"
check "safe --plot exits 0 and writes a non-empty text file" \
    test $? -eq 0 -a -s "$TMPD/chart.txt"
check "chart CSV header" test "$(head -n 1 "$TMPD/chart.csv")" = \
    "alpha,from,to,sigma_safe,sigma_hop,sigma_rate_1e-6,sigma_rate_1e-9,witness_impacts,grid,seconds"
check "chart has rows for both alphas" test "$(grep -c '^1\.9[89]' "$TMPD/chart.csv")" -ge 2
check "the plot is text (printable ASCII lines)" sh -c "! LC_ALL=C grep -q '[^ -~]' '$TMPD/chart.txt'"
check "the plot has the title" grep -q '^ *safe-operation chart: ' "$TMPD/chart.txt"
check "the plot has the legend" grep -q \
    '^ *v sigma_safe  ^ sigma_hop  [*] sigma(rate 1e-6)  # sigma(rate 1e-9)  : bracket' \
    "$TMPD/chart.txt"
check "the plot has a panel per pair" grep -q 'A -> B.*B -> A' "$TMPD/chart.txt"
check "the markers sit where the CSV puts them" awk -f "$TMPD/plot.awk" "$TMPD/chart.csv" \
    "$TMPD/chart.txt"
# the checker itself: a sigma_hop marker removed must fail it
awk 'NR > 2 && !done && /\^/ { sub(/\^/, " "); done = 1 } { print }' "$TMPD/chart.txt" \
    >"$TMPD/chart-b.txt"
if awk -f "$TMPD/plot.awk" "$TMPD/chart.csv" "$TMPD/chart-b.txt" >/dev/null; then
    fail "broken: a removed sigma_hop marker passes the plot checker"
else pass "broken: a removed sigma_hop marker fails the plot checker"; fi
bad safe --plot "$TMPD/p.txt"
bad safe --alpha 1.98:1.99:2 --plot "$TMPD/p.png"
bad safe --alpha 1.98:1.99:2 --plot "$TMPD/p.txt" --size 10x5

finish
