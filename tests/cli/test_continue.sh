#!/bin/sh
# rattle continue, saddle, crisis: output shapes (CSV header, JSON keys),
# the located fold as the extreme parameter of its branch, stability
# changing at the fold, the error contract (exit 2, one line on stderr,
# nothing on stdout).  The JSON is parsed with python3 when it is installed.
cd "$(dirname "$0")/../.." || exit 2
SUITE=cli-continue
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
run() {
    "$@" >"$T/out" 2>"$T/err"
    ST=$?
}
bad() { # bad "description" args...: exit 2, one stderr line, empty stdout
    d=$1; shift
    run "$R" "$@"
    if [ "$ST" -eq 2 ] && [ ! -s "$T/out" ] && [ "$(wc -l <"$T/err")" -eq 1 ]; then
        pass "$d"
    else
        fail "$d (status $ST, $(wc -l <"$T/err") stderr lines)"
    fi
}

# --- help -------------------------------------------------------------------
run "$R" continue --help
check "continue --help exits 0 and names the events" sh -c \
    "[ $ST -eq 0 ] && grep -q period_doubling '$T/out' && grep -q grazing '$T/out'"
run "$R" saddle --help
check "saddle --help exits 0" [ "$ST" -eq 0 ]
run "$R" crisis --help
check "crisis --help exits 0" [ "$ST" -eq 0 ]
run "$R" --help
check "rattle --help lists continue, saddle, crisis" sh -c \
    "grep -q '^  continue' '$T/out' && grep -q '^  saddle' '$T/out' && grep -q '^  crisis' '$T/out'"

# --- CSV ---------------------------------------------------------------------
run "$R" continue --from A --param alpha --to 1.9
check "continue A to 1.9 exits 0" [ "$ST" -eq 0 ]
check "CSV header" sh -c "head -n 1 '$T/out' | grep -qx 'segment,param,q,m,stable,mu1_re,mu1_im,mu2_re,mu2_im,min_v,min_gap,tau_1,v_1,tau_2,v_2,tau_3,v_3,tau_4,v_4,tau_5,v_5'"
check "CSV rows have 21 fields" sh -c "awk -F, 'NR > 1 && NF != 21 { bad = 1 } END { exit bad || NR < 10 }' '$T/out'"
check "a fold is reported on stderr" grep -q '^rattle continue: fold at alpha = ' "$T/err"
check "the segment says why it stopped" grep -q 'segment 0 (q = 5) stopped: window' "$T/err"
check "stable rows and unstable rows" sh -c \
    "awk -F, 'NR > 1 { s[\$5]++ } END { exit !(s[0] > 0 && s[1] > 0) }' '$T/out'"
fold=$(sed -n 's/^rattle continue: fold at alpha = \([0-9.]*\) .*/\1/p' "$T/err" | head -n 1)
check "the fold is the smallest alpha of the branch" sh -c \
    "awk -F, -v f='$fold' 'NR > 1 && \$2 < f - 1e-12 { bad = 1 } END { exit bad }' '$T/out'"
check "no impact velocity is zero (the wall is the sign of v)" sh -c \
    "awk -F, 'NR > 1 { for (i = 13; i <= 21; i += 2) if (\$i == 0) bad = 1 } END { exit bad }' '$T/out'"

# --- JSON --------------------------------------------------------------------
run "$R" continue --from A --to 2.0 --json
check "continue --json exits 0" [ "$ST" -eq 0 ]
if [ "$HAVE_PY" -eq 1 ]; then
    check "JSON shape: params, branch, events with type/param/multipliers" python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
assert set(["params", "branch", "events"]) <= set(d)
assert d["params"]["alpha"] == 1.985
types = [e["type"] for e in d["events"]]
assert "period_doubling" in types, types
for e in d["events"]:
    assert e["type"] in ("fold", "period_doubling", "neimark_sacker", "grazing", "sticking")
    assert isinstance(e["param"], float) and len(e["multipliers"]) == 2
pd = [e for e in d["events"] if e["type"] == "period_doubling"][0]
assert abs(min(m[0] for m in pd["multipliers"]) + 1) < 1e-6
q = set(p["q"] for p in d["branch"])
assert q >= {5, 10}, q   # the doubled branch after the switch
' "$T/out"
fi

# --- other starts and parameters ---------------------------------------------
run "$R" continue --from IC --to 1.97
check "continue --from IC exits 0" [ "$ST" -eq 0 ]
run "$R" continue --from B --param r --to 0.96 --json
check "continue in r exits 0" [ "$ST" -eq 0 ]
if [ "$HAVE_PY" -eq 1 ]; then
    check "continued in r: params move towards 0.96" python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
assert d["continued"] == "r"
ps = [p["param"] for p in d["branch"]]
assert max(ps) > 0.955 and min(ps) >= 0.95 - 1e-12, (min(ps), max(ps))
' "$T/out"
fi
# a low-velocity grazing (A continued down in r): located as a tangency, with
# its error bound, residual and tangency point; the orbit reported is the last
# one resolved on the branch, and no branch point lies past the grazing
run "$R" continue --from A --param r --to 0.3 --no-switch --json
check "continue A in r to 0.3 exits 0" [ "$ST" -eq 0 ]
check "the grazing is reported on stderr with its error bound" \
    grep -q '^rattle continue: grazing at r = 0\.55967876[0-9]* (+- [0-9.]*e-1[0-9])' "$T/err"
if [ "$HAVE_PY" -eq 1 ]; then
    check "grazing event: bracket < 1e-9, residual, tangency at the slow impact" python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
assert d["segments"][0]["stop"] == "grazing", d["segments"][0]
g = [e for e in d["events"] if e["type"] == "grazing"]
assert len(g) == 1, g
e = g[0]
assert e["bracket"] < 1e-9 and 0 <= e["residual"] < 1e-11, e
assert len(e["multipliers"]) == 2
lam, lo = e["param"], e["orbit_param"]
assert 0 < lo - lam < 1e-5, (lam, lo)        # just past the last resolved orbit
ps = [p["param"] for p in d["branch"] if p["segment"] == 0]
assert min(ps) >= lo - 1e-15, (min(ps), lo)   # nothing resolved past the grazing
slow = min(e["impacts"], key=lambda x: abs(x["v"]))
assert abs(slow["v"]) < 1e-5 and slow["wall"] == e["tangency"]["wall"], slow
assert abs(slow["tau"] - e["tangency"]["phase"]) < 1e-5, (slow, e["tangency"])
' "$T/out"
fi
run "$R" continue --help
check "continue --help documents the grazing fields" sh -c \
    "grep -q residual '$T/out' && grep -q tangency '$T/out' && grep -q orbit_param '$T/out'"

run "$R" continue --from C --to 1.9
check "no attractor C at 1.985: exit 1" [ "$ST" -eq 1 ]

# --- bad input ---------------------------------------------------------------
bad "continue without --to" continue --from A
bad "continue --param delta" continue --param delta --to 1
bad "continue --from Z" continue --from Z --to 1.9
bad "continue --step 0" continue --to 1.9 --step 0
bad "continue --max-step below --step" continue --to 1.9 --step 0.01 --max-step 0.001
bad "continue stray argument" continue --to 1.9 extra
bad "saddle with a crisis option" saddle --eps-min 1e-5
bad "saddle --capture above --far" saddle --capture 0.1 --far 0.01
bad "crisis --to above --alpha" crisis --to 2.5

# --- saddle ------------------------------------------------------------------
run "$R" saddle --samples 300 --quiet --json
check "saddle --json exits 0" [ "$ST" -eq 0 ]
if [ "$HAVE_PY" -eq 1 ]; then
    check "saddle: kappa > 0, lambda1 > 0 > lambda2, KG D1 in (1, 2)" python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
assert d["kappa"] > 0 and d["kappa_err"] < d["kappa"]
l1, l2 = d["lambda"]
assert l1 > 0 > l2
assert abs(l1 + l2 - d["lambda_sum_identity"]) < 5e-3
assert 1 < d["kg"]["D1"] < 2
' "$T/out"
fi
run "$R" saddle --alpha 1.95 --samples 10 --quiet --max-impacts 1000
check "saddle without a periodic attractor: exit 1" [ "$ST" -eq 1 ]

# --- crisis (a small run: the shape, and the fold the same as continue's) ----
run "$R" crisis --quiet --samples 20 --eps-count 3 --eps-min 1e-6 --eps-max 1e-4 \
    --lam-runs 2 --lam-impacts 20000 --json
check "crisis --json exits 0" [ "$ST" -eq 0 ]
if [ "$HAVE_PY" -eq 1 ]; then
    check "crisis: fold = continue's fold, offsets on both sides of it" python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
f = d["fold"]["alpha"]
assert abs(f - float(sys.argv[2])) < 1e-11, (f, sys.argv[2])
assert all(x["alpha"] > f for x in d["lifetimes"]) and len(d["lifetimes"]) == 3
assert all(x["alpha"] < f for x in d["laminar"]) and len(d["laminar"]) == 3
assert all(x["mean"] > 0 for x in d["lifetimes"] + d["laminar"])
assert d["fit"] is not None and d["laminar_fit"] is not None
' "$T/out" "$fold"
fi

# --- the explorer's branches view, headless ----------------------------------
run "$R" snapshot branches --out "$T/br.txt" --size 100x30 --impacts 100
check "snapshot branches exits 0" [ "$ST" -eq 0 ]
check "branches view: title, A and B in the legend" sh -c \
    "grep -q 'continued branches' '$T/br.txt' && grep -q -- '─ A' '$T/br.txt' && grep -q -- '─ B' '$T/br.txt'"
check "branches view: the two folds and a period doubling are marked" sh -c \
    "[ \$(grep -o 'F' '$T/br.txt' | wc -l) -ge 3 ] && grep -q 'PD' '$T/br.txt'"

finish
