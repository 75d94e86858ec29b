#!/bin/sh
# The core subcommands: rattle orbit, flow, attractors, lyap (and --version,
# --help).  Output formats, reproducibility, physical consistency (walls
# against the sign of v, the gap, the paper's attractors A and B, the area
# identity of the Lyapunov spectrum).  A few cases are repeated under
# build/asan/rattle (ASan + UBSan) when it is built.  Only POSIX sh and awk
# are needed; the JSON is also parsed with python3 when it is installed.
cd "$(dirname "$0")/../.." || exit 2
SUITE=cli-core
. tests/cli/lib.sh
py3_fast

if [ ! -x "$RATTLE" ]; then
    fail "$RATTLE not built (run make)"
    finish
    exit 1
fi
R=$RATTLE
T=$TMPD
HAVE_PY=0
command -v python3 >/dev/null 2>&1 && HAVE_PY=1

# runs "$@" with stdout to $T/out, stderr to $T/err; status in $ST
run() {
    "$@" >"$T/out" 2>"$T/err"
    ST=$?
}
# the value of a top-level JSON key (a number) in file $2
jnum() { sed -n "s/.*\"$1\":\([^,}]*\).*/\1/p" "$2"; }
# the two numbers of the first "lyapunov":[a,b] in file $1, space separated
jlyap() { sed -n 's/.*"lyapunov":\[\([^]]*\)\].*/\1/p' "$1" | head -n 1 | tr ',' ' '; }
json_ok() { # json_ok FILE: parses as JSON (python3), or skipped
    if [ "$HAVE_PY" -eq 1 ]; then
        python3 -c 'import json,sys; json.load(sys.stdin)' <"$1" 2>/dev/null
    else
        return "$SKIP_STATUS"
    fi
}

# --- version and help ------------------------------------------------------
run "$R" --version
check "--version: status 0, 'rattle N.N.N'" \
    sh -c '[ '"$ST"' -eq 0 ] && grep -Eq "^rattle [0-9]+\.[0-9]+\.[0-9]+$" "$1"' sh "$T/out"
for cmd in orbit flow attractors lyap; do
    for h in --help -h; do
        run "$R" $cmd $h
        check "$cmd $h: status 0, usage on stdout, stderr empty" \
            sh -c '[ '"$ST"' -eq 0 ] && grep -q "^usage: rattle '"$cmd"'" "$1" &&
                   grep -q "Example" "$1" && grep -q -- "--alpha" "$1" && [ ! -s "$2" ]' \
            sh "$T/out" "$T/err"
    done
done
run "$R" orbit --help
check "orbit --help lists --impacts and --transient with defaults" \
    sh -c 'grep -q -- "--impacts N .*(1000)" "$1" && grep -q -- "--transient N .*(0)" "$1"' sh "$T/out"
run "$R" flow --help
check "flow --help lists --per-period with its default and range" \
    grep -q -- "--per-period K .*(200), 1 .. 1e6" "$T/out"
run "$R" attractors --help
check "attractors --help lists --samples --vmin --vmax --max-impacts --json" \
    sh -c 'for o in "--samples N .*(400)" "--vmin V .*(-3)" "--vmax V .*(3)" \
           "--max-impacts N .*(20000)" "--json"; do grep -q -- "$o" "$1" || exit 1; done' sh "$T/out"
run "$R" lyap --help
check "lyap --help lists --series --every --impacts --transient --json" \
    sh -c 'for o in "--series" "--every K .*(100)" "--impacts N .*(100000)" \
           "--transient N .*(1000)" "--json"; do grep -q -- "$o" "$1" || exit 1; done' sh "$T/out"

# --- orbit ------------------------------------------------------------------
run "$R" orbit --transient 100 --impacts 250
check "orbit: status 0, stderr empty" sh -c "[ $ST -eq 0 ] && [ ! -s '$T/err' ]"
check "orbit: header n,tau,tau_mod,v,wall,alpha_eff,stuck" \
    sh -c '[ "$(head -n 1 "$1")" = "n,tau,tau_mod,v,wall,alpha_eff,stuck" ]' sh "$T/out"
check "orbit: 250 rows after the header" sh -c '[ "$(wc -l <"$1")" -eq 251 ]' sh "$T/out"
check "orbit: n runs 101..350 after --transient 100" \
    awk -F, 'NR > 1 { if ($1 != NR + 99) bad = 1 } END { exit bad || NR != 251 }' "$T/out"
check "orbit: 7 columns, tau_mod in [0, 2pi), tau - tau_mod a multiple of 2pi" \
    awk -F, 'NR > 1 {
        if (NF != 7 || $3 < 0 || $3 >= 6.283185307179586) bad = 1
        k = ($2 - $3) / 6.283185307179586; d = k - int(k + 0.5); if (d < 0) d = -d
        if (d > 1e-9) bad = 1 } END { exit bad }' "$T/out"
check "orbit: wall 0 iff v > 0, wall -1 iff v < 0" \
    awk -F, 'NR > 1 { if (!(($5 == 0 && $4 > 0) || ($5 == -1 && $4 < 0))) bad = 1 } END { exit bad }' "$T/out"
check "orbit: tau increasing, stuck 0 or 1, alpha_eff = alpha without noise" \
    awk -F, 'NR > 1 { if ((NR > 2 && $2 <= prev) || ($7 != 0 && $7 != 1) || $6 != 1.985) bad = 1
        prev = $2 } END { exit bad }' "$T/out"
run "$R" orbit
check "orbit: 1000 rows by default" sh -c '[ "$(wc -l <"$1")" -eq 1001 ]' sh "$T/out"
run "$R" orbit --alpha 1.985 --transient 2000 --impacts 10
check "orbit: on A at alpha 1.985 the impacts repeat after 5 (period 2pi)" \
    awk -F, 'NR > 1 { t[NR] = $3; v[NR] = $4 } END {
        for (i = 2; i <= 6; i++) { d = t[i + 5] - t[i]; e = v[i + 5] - v[i]
            if (d > 1e-9 || d < -1e-9 || e > 1e-9 || e < -1e-9) exit 1 } }' "$T/out"

# reproducibility
"$R" orbit --sigma 0.02 --seed 7 --impacts 300 >"$T/s7a"
"$R" orbit --sigma 0.02 --seed 7 --impacts 300 >"$T/s7b"
"$R" orbit --sigma 0.02 --seed 8 --impacts 300 >"$T/s8"
check "orbit: same seed, same output (sigma 0.02)" cmp -s "$T/s7a" "$T/s7b"
check "orbit: different seed, different output (sigma 0.02)" sh -c '! cmp -s "$1" "$2"' sh "$T/s7a" "$T/s8"
check "orbit: noisy alpha_eff within alpha (1 +- sigma) and not constant" \
    awk -F, 'NR > 1 { if ($6 <= 1.985 * 0.98 || $6 >= 1.985 * 1.02) bad = 1
        if (NR > 2 && $6 != prev) varied = 1; prev = $6 } END { exit bad || !varied }' "$T/s7a"
check "orbit: noisy wall column consistent with v" \
    awk -F, 'NR > 1 { if (!(($5 == 0 && $4 > 0) || ($5 == -1 && $4 < 0))) bad = 1 } END { exit bad }' "$T/s8"
"$R" orbit --seed 1 --impacts 300 >"$T/q1"
"$R" orbit --seed 99 --impacts 300 >"$T/q99"
check "orbit: sigma 0 output independent of the seed" cmp -s "$T/q1" "$T/q99"

# an orbit that ends: with alpha 0 the torque pins the tooth on s = 0 forever
run "$R" orbit --alpha 0 --impacts 1000
check "orbit: stuck forever -> status 1, one line on stderr, rows kept" \
    sh -c '[ '"$ST"' -eq 1 ] && [ "$(wc -l <"$2")" -eq 1 ] && grep -q "stick" "$2" &&
           n=$(wc -l <"$1") && [ "$n" -gt 10 ] && [ "$n" -lt 1001 ]' sh "$T/out" "$T/err"

# --- flow -------------------------------------------------------------------
"$R" orbit --impacts 300 >"$T/orb"
run "$R" flow --impacts 300
check "flow: status 0, header tau,s,v" \
    sh -c '[ '"$ST"' -eq 0 ] && [ "$(head -n 1 "$1")" = "tau,s,v" ]' sh "$T/out"
check "flow: every s within [-1, 0] (up to 1e-12)" \
    awk -F, 'NR > 1 { if (NF != 3 || $2 < -1 - 1e-12 || $2 > 1e-12) bad = 1 } END { exit bad || NR < 1000 }' "$T/out"
check "flow: tau non-decreasing, steps at most 2pi/200" \
    awk -F, 'NR > 2 { d = $1 - prev; if (d < 0 || d > 6.283185307179586 / 200 + 1e-9) bad = 1 }
        NR > 1 { prev = $1 } END { exit bad }' "$T/out"
check "flow: starts at the initial condition (tau0 1, s0 -0.5, v0 0.5)" \
    sh -c '[ "$(sed -n 2p "$1")" = "1,-0.5,0.5" ]' sh "$T/out"
awk -F, 'NR > 1 && (($2 == "0" && $3 > 0) || ($2 == "-1" && $3 < 0)) { print $1 "," $2 "," $3 }' \
    "$T/out" >"$T/flow_imp"
awk -F, 'NR > 1 { print $2 "," $5 "," $4 }' "$T/orb" >"$T/orb_imp"
check "flow: its impact rows (s exactly 0 or -1) are the orbit's 300 impacts, digit for digit" \
    cmp -s "$T/flow_imp" "$T/orb_imp"
check "flow: each impact reopens with the reset velocity -r v" \
    awk -F, 'NR > 1 { if (wall != "" && $1 == tau) { if ($2 != wall) bad = 1
            e = $3 + 0.95 * v; if (e > 1e-12 || e < -1e-12) bad = 1; n++ }
        wall = ""; if (($2 == "0" && $3 > 0) || ($2 == "-1" && $3 < 0)) { wall = $2; tau = $1; v = $3 } }
        END { exit bad || n != 299 }' "$T/out"
run "$R" flow --transient 2000 --impacts 5 --per-period 1000
check "flow: one period of A: ~1000 samples between tau and tau + 2pi" \
    awk -F, 'NR == 2 { t0 = $1 } NR > 1 { t1 = $1; n++ } END {
        d = t1 - t0 - 6.283185307179586; if (d < 0) d = -d; exit d > 1e-9 || n < 1000 || n > 1012 }' "$T/out"
# a sticking phase: alpha 0.12, r 0.5; flight 22 starts with chatter and contact on s = 0
"$R" orbit --alpha 0.12 --r 0.5 --impacts 22 >"$T/st_orb"
run "$R" flow --alpha 0.12 --r 0.5 --transient 21 --impacts 1 --per-period 100
check "flow: sticking: the orbit's flight 22 sticks, the flow sits at s = 0, v = 0" \
    sh -c 'tail -n 1 "$1" | grep -q ",1$" &&
           [ "$(grep -c "^[^,]*,0,0$" "$2")" -ge 5 ]' sh "$T/st_orb" "$T/out"
check "flow: sticking: all s within the gap, last row = the orbit's impact 22" \
    sh -c 'awk -F, "NR > 1 && (\$2 < -1 - 1e-12 || \$2 > 1e-12) { exit 1 }" "$2" &&
           [ "$(tail -n 1 "$1" | awk -F, "{ print \$2 \",\" \$5 \",\" \$4 }")" = "$(tail -n 1 "$2")" ]' \
    sh "$T/st_orb" "$T/out"
"$R" flow --sigma 0.03 --seed 5 --impacts 200 >"$T/fa"
"$R" flow --sigma 0.03 --seed 5 --impacts 200 >"$T/fb"
check "flow: same seed, same output (sigma 0.03)" cmp -s "$T/fa" "$T/fb"
check "flow: noisy flights stay within the gap" \
    awk -F, 'NR > 1 { if ($2 < -1 - 1e-12 || $2 > 1e-12) bad = 1 } END { exit bad }' "$T/fa"
run "$R" flow --alpha 0 --impacts 1000
check "flow: stuck forever -> status 1, one stderr line" \
    sh -c '[ '"$ST"' -eq 1 ] && [ "$(wc -l <"$1")" -eq 1 ]' sh "$T/err"

# --- attractors ---------------------------------------------------------------
run "$R" attractors --json
cp "$T/out" "$T/attr.json"
check "attractors --json: status 0, one line" \
    sh -c '[ '"$ST"' -eq 0 ] && [ "$(wc -l <"$1")" -eq 1 ]' sh "$T/attr.json"
if [ "$HAVE_PY" -eq 1 ]; then
    check "attractors --json parses (python3)" json_ok "$T/attr.json"
    check "attractors --json (python3): A and B, q 5, m 1, five impacts, lambdas < 0, sum of fractions 1" \
        python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
a = d["attractors"]
assert [x["label"] for x in a] == ["A", "B"], a
for x in a:
    assert x["kind"] == "periodic" and x["period_impacts"] == 5 and x["period_forcing"] == 1
    assert len(x["impacts"]) == 5 and len(x["floquet"]) == 2
    assert all(0 <= p["tau"] < 6.283185307179586 and p["wall"] in (0, -1) and
               (p["v"] > 0) == (p["wall"] == 0) for p in x["impacts"])
    assert all(l < 0 for l in x["lyapunov"])
    assert all(abs(complex(m["re"], m["im"])) < 1 for m in x["floquet"])
assert abs(sum(x["basin_fraction"] for x in a) + d["unresolved_fraction"] - 1) < 1e-12
assert d["samples"] == 400 and d["params"]["alpha"] == 1.985
' "$T/attr.json"
else
    skip "python3 missing: attractors --json parse and checks (the awk checks below still run)"
fi
# the same essentials without python
awk '{
    n = split($0, part, /\{"label":/)
    if (n != 3) exit 1
    for (i = 2; i <= n; i++) {
        p = part[i]
        lab = substr(p, 1, 3)
        if (lab != "\"" substr("AB", i - 1, 1) "\"") exit 2
        if (p !~ /"kind":"periodic","period_impacts":5,"period_forcing":1,/) exit 3
        if (!match(p, /"lyapunov":\[[^]]*\]/)) exit 4
        l = substr(p, RSTART + 12, RLENGTH - 13); split(l, ll, ",")
        if (!(ll[1] + 0 < 0 && ll[2] + 0 < 0)) exit 5
        if (!match(p, /"basin_fraction":[-+0-9.eE]+/)) exit 6
        f += substr(p, RSTART + 17, RLENGTH - 17)
        m = split(p, imp, /"wall":/)
        if (m != 6) exit 7
    }
    if (!match($0, /"unresolved_fraction":[-+0-9.eE]+/)) exit 8
    f += substr($0, RSTART + 22, RLENGTH - 22)
    if (f < 1 - 1e-9 || f > 1 + 1e-9) exit 9
    if ($0 !~ /^\{"params":\{"alpha":1.98/ || $0 !~ /"samples":400,"attractors":\[/) exit 10
}' "$T/attr.json"
ST=$?
check "attractors --json (awk): exactly A and B, period 5/1, both lambdas < 0, fractions sum to 1 (code $ST)" \
    [ "$ST" -eq 0 ]
run "$R" attractors
check "attractors (text): a row for A and for B, periodic 5 1" \
    sh -c '[ '"$ST"' -eq 0 ] && grep -Eq "^A +periodic +5 +1 " "$1" && grep -Eq "^B +periodic +5 +1 " "$1" &&
           grep -q "^unresolved" "$1"' sh "$T/out"
"$R" attractors --json --samples 100 --seed 3 >"$T/a3"
"$R" attractors --json --samples 100 --seed 3 >"$T/a3b"
check "attractors: same seed, same output" cmp -s "$T/a3" "$T/a3b"
run "$R" attractors --alpha 1.95 --samples 20 --json
check "attractors at alpha 1.95: one chaotic attractor, lambda1 > 0, empty impacts/floquet" \
    sh -c '[ '"$ST"' -eq 0 ] && grep -q "\"label\":\"chaotic\",\"kind\":\"chaotic\"" "$1" &&
           grep -q "\"impacts\":\[\],\"floquet\":\[\]" "$1" &&
           [ "$(grep -o "\"label\"" "$1" | wc -l)" -eq 1 ]' sh "$T/out"
set -- $(jlyap "$T/out")
check "attractors at alpha 1.95: chaotic lambda1 > 0 > lambda2 ($1, $2)" \
    awk -v a="$1" -v b="$2" 'BEGIN { exit !(a > 0 && b < 0) }'
check "attractors at alpha 1.95: JSON parses" json_ok "$T/out"

# --- lyap ---------------------------------------------------------------------
# At a periodic orbit (q = 5) with N a multiple of 5 the telescoping boundary
# term (1/N) ln|v_first/v_last| vanishes and the identity holds to rounding.
run "$R" lyap --alpha 1.985 --json
cp "$T/out" "$T/lp.json"
check "lyap --json at 1.985: status 0, parses" sh -c "[ $ST -eq 0 ]" && json_ok "$T/lp.json"
check "lyap --json: keys in the documented order" \
    grep -Eq '^\{"params":\{.*\},"impacts":100000,"lyapunov":\[[^]]*\],"sum":[^,]*,"identity":[^,]*,"sticking_term":[^,]*,"mean_flight":[^,]*,"sticking":[0-9]+\}$' \
    "$T/lp.json"
set -- $(jlyap "$T/lp.json")
s=$(jnum sum "$T/lp.json")
id=$(jnum identity "$T/lp.json")
mf=$(jnum mean_flight "$T/lp.json")
check "lyap at 1.985 (A): both exponents negative ($1, $2)" \
    awk -v a="$1" -v b="$2" 'BEGIN { exit !(a < 0 && b < 0) }'
check "lyap at 1.985: sum = lambda1 + lambda2 and = identity to 1e-6 relative ($s, $id)" \
    awk -v a="$1" -v b="$2" -v s="$s" -v i="$id" 'BEGIN { d = s - i; if (d < 0) d = -d
        e = s - a - b; if (e < 0) e = -e; exit !(d <= 1e-6 * (i < 0 ? -i : i) && e < 1e-15) }'
check "lyap at 1.985: mean flight = 2pi/5 on A ($mf)" \
    awk -v m="$mf" 'BEGIN { d = m - 6.283185307179586 / 5; exit !(d < 1e-9 && d > -1e-9) }'

# At the chaotic attractor the boundary term is O(1/N): check the identity
# exactly with it, taking v_T and v_{T+N} from rattle orbit.
N=200000
TR=1000
run "$R" lyap --alpha 1.95 --json --impacts $N --transient $TR
cp "$T/out" "$T/lc.json"
set -- $(jlyap "$T/lc.json")
s=$(jnum sum "$T/lc.json")
id=$(jnum identity "$T/lc.json")
mf=$(jnum mean_flight "$T/lc.json")
check "lyap at 1.95 (chaotic): lambda1 > 0 > lambda2 ($1, $2)" \
    awk -v a="$1" -v b="$2" 'BEGIN { exit !(a > 0 && b < 0) }'
"$R" orbit --alpha 1.95 --transient $((TR - 1)) --impacts 1 | tail -n 1 >"$T/vfirst"
"$R" orbit --alpha 1.95 --transient $((TR + N - 1)) --impacts 1 | tail -n 1 >"$T/vlast"
v1=$(cut -d, -f4 "$T/vfirst"); t1=$(cut -d, -f2 "$T/vfirst")
v2=$(cut -d, -f4 "$T/vlast"); t2=$(cut -d, -f2 "$T/vlast")
check "lyap at 1.95: sum - (1/N) ln|v_T/v_T+N| = identity to 1e-6 relative ($s, $id)" \
    awk -v s="$s" -v i="$id" -v a="$v1" -v b="$v2" -v n=$N 'BEGIN {
        if (a < 0) a = -a; if (b < 0) b = -b
        d = s - log(a / b) / n - i; if (d < 0) d = -d; exit !(d <= 1e-6 * (i < 0 ? -i : i)) }'
check "lyap at 1.95: mean flight = (tau_T+N - tau_T) / N ($mf)" \
    awk -v m="$mf" -v a="$t1" -v b="$t2" -v n=$N 'BEGIN { d = m - (b - a) / n; exit !(d < 1e-9 && d > -1e-9) }'

run "$R" lyap --alpha 1.95 --series --impacts 5000 --every 250 --transient 500
check "lyap --series: header and 20 rows n = 250, 500, ..., 5000" \
    awk -F, 'NR == 1 { if ($0 != "n,lambda1,lambda2") exit 1; next } { if ($1 != 250 * (NR - 1) || NF != 3) exit 1 }
        END { exit NR != 21 }' "$T/out"
tail -n 1 "$T/out" | cut -d, -f2,3 >"$T/series_last"
"$R" lyap --alpha 1.95 --json --impacts 5000 --transient 500 >"$T/sj"
set -- $(jlyap "$T/sj")
# the CSV has %.17g, the JSON the shortest text of the same double: equal as doubles
check "lyap --series: last row = the --json exponents, the same doubles" \
    awk -F, -v a="$1" -v b="$2" '{ exit !($1 == a + 0 && $2 == b + 0) }' "$T/series_last"
run "$R" lyap --impacts 5000
check "lyap (text): lambda1, lambda2, sum, identity, mean_flight, sticking" \
    sh -c '[ '"$ST"' -eq 0 ] && for k in lambda1 lambda2 sum identity mean_flight sticking; do
           grep -q "^$k " "$1" || exit 1; done' sh "$T/out"
"$R" lyap --sigma 0.02 --seed 4 --impacts 20000 --json >"$T/n1"
"$R" lyap --sigma 0.02 --seed 4 --impacts 20000 --json >"$T/n2"
check "lyap with noise: same seed, same output" cmp -s "$T/n1" "$T/n2"
check "lyap with noise: JSON parses, sigma in params" \
    sh -c 'grep -q "\"sigma\":0.02" "$1"' sh "$T/n1"
run "$R" lyap --alpha 0 --impacts 1000 --json
check "lyap: stuck forever -> status 1, one stderr line, no JSON" \
    sh -c '[ '"$ST"' -eq 1 ] && [ "$(wc -l <"$2")" -eq 1 ] && [ ! -s "$1" ]' sh "$T/out" "$T/err"

# --- sticking, release, grazing ---------------------------------------------------
# A sticking orbit is a periodic attractor (multipliers 0); a release is
# always followed by a real flight; no arrival points away from its wall.
STK="--alpha 2.5 --beta 0.5 --gamma 0.3 --r 0.5"
for set in "$STK" "--alpha 3 --beta 0.5 --gamma 0.3 --r 0.5"; do
    run "$R" orbit $set --impacts 3000
    check "orbit $set: status 0, tau strictly increasing, no v = 0 row, sticking phases" \
        awk -F, -v st="$ST" 'NR > 1 { if (NR > 2 && $2 <= p) bad = 1; if ($4 == 0) bad = 1
            p = $2; s += $7 } END { exit bad || st != 0 || s < 50 }' "$T/out"
    run "$R" attractors $set --samples 100 --json
    cp "$T/out" "$T/stk.json"
    check "attractors $set --json: one periodic attractor A, \"sticking\":true, multipliers 0, no unresolved" \
        sh -c 'grep -q "^{.*\"attractors\":\[{\"label\":\"A\",\"kind\":\"periodic\",.*\"floquet\":\[{\"re\":0,\"im\":0},{\"re\":0,\"im\":0}\],\"sticking\":true,\"lyapunov\":\[null,null\],\"basin_fraction\":1,[^]]*\],\"unresolved_fraction\":0," "$1"' \
        sh "$T/stk.json"
    check "attractors $set --json parses" json_ok "$T/stk.json"
done
run "$R" basin $STK --width 20 --height 20 --quiet --json
check "basin $STK: every cell on the sticking attractor A (no unresolved cell)" \
    sh -c '[ '"$ST"' -eq 0 ] && grep -q "\"fractions\":{\"A\":1,\"unresolved\":0}" "$1"' sh "$T/out"
run "$R" snapshot dashboard --out "$T/dash.txt" $STK --impacts 3000 --ascii
check "snapshot dashboard $STK: the explorer labels the orbit A" \
    sh -c '[ '"$ST"' -eq 0 ] && grep -q "label=A" "$1"' sh "$T/dash.txt"
run "$R" attractors --samples 100 --json
check "attractors at the paper's parameters: \"sticking\":false on A and B" \
    sh -c '[ "$(grep -o "\"sticking\":false" "$1" | wc -l)" -eq 2 ]' sh "$T/out"
run "$R" orbit --v0 2.8899999999999997 --tau0 0.24085543677521745 --impacts 3000
check "orbit: a release at the paper's parameters does not freeze the orbit" \
    awk -F, -v st="$ST" 'NR > 2 { if ($2 <= p) bad = 1 } NR > 1 { p = $2 } END { exit bad || st != 0 || NR != 3001 }' "$T/out"
run "$R" orbit --s0 -0.5 --v0 1.3344549762402445 --tau0 1 --impacts 50
check "orbit: a grazing within the tolerance is a touch: v >= 0 at s = 0, v <= 0 at s = -1, tau increasing" \
    awk -F, 'NR > 1 { if (($5 == 0 && $4 < 0) || ($5 == -1 && $4 > 0)) bad = 1
        if (NR > 2 && $2 <= p) bad = 1; p = $2 } END { exit bad }' "$T/out"
N=200000
run "$R" lyap $STK --json --impacts $N
s=$(jnum sum "$T/out"); id=$(jnum identity "$T/out"); k=$(jnum sticking "$T/out")
st=$(jnum sticking_term "$T/out")
check "lyap $STK: with $k sticking steps the sum matches the identity with its sticking term ($s, $id, term $st)" \
    awk -v s="$s" -v i="$id" -v k="$k" -v t="$st" -v n=$N 'BEGIN { d = s - i; if (d < 0) d = -d
        exit !(k > 1000 && t > 0.1 && d < 20 / n) }'
run "$R" lyap $STK --impacts 5000
check "lyap $STK (text): says the sticking steps are left out" \
    sh -c 'grep -q "^sticking_term " "$1" && grep -q "^note .*left out" "$1"' sh "$T/out"

# --- under ASan + UBSan ---------------------------------------------------------
A=$ASAN_RATTLE
if [ -x "$A" ]; then
    for c in "orbit --impacts 200 --sigma 0.02" "flow --impacts 50" \
        "flow --alpha 0.12 --r 0.5 --transient 21 --impacts 3" \
        "attractors --samples 60 --json" "attractors --alpha 1.95 --samples 4 --max-impacts 3000" \
        "lyap --impacts 20000 --json" "lyap --series --impacts 2000 --sigma 0.05" "orbit --help"; do
        run "$A" $c
        check "asan: rattle $c: status 0, no sanitizer report" \
            sh -c '[ '"$ST"' -eq 0 ] && [ -s "$1" ] && ! grep -q "Sanitizer\|runtime error" "$2"' \
            sh "$T/out" "$T/err"
    done
    run "$A" orbit --alpha 0 --impacts 1000
    check "asan: orbit that ends early: status 1, no sanitizer report" \
        sh -c '[ '"$ST"' -eq 1 ] && ! grep -q "Sanitizer\|runtime error" "$1"' sh "$T/err"
    "$A" orbit --sigma 0.02 --seed 7 --impacts 300 >"$T/s7asan"
    check "asan: same trajectory as the -O2 build, bit for bit" cmp -s "$T/s7a" "$T/s7asan"
else
    skip "$A not built: ASan cases (make build/asan/rattle)"
fi

finish
