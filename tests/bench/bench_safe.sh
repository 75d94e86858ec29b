#!/bin/sh
# bench_safe.sh: the default `rattle safe` run as a user types it, at the
# paper's parameters: `rattle safe --json --threads 2` (both pairs, 50 s
# limit shared by the pairs, grids 4096 .. 32768, 2 controls).  Prints its
# wall seconds, the CPU seconds it used (user + sys of the child: on a
# shared machine the wall time says little alone), the load average when
# it started, and per pair the bracket, its ratio sigma_safe / sigma_hop
# and why it stopped.  Target: both ratios >= 0.7 in under 60 s on 2 cores.
# Figures, not tests.
cd "$(dirname "$0")/../.." || exit 2
RATTLE=${RATTLE:-./rattle}
[ -x "$RATTLE" ] || { echo "bench_safe: $RATTLE missing"; exit 0; }
TMPB=$(mktemp -d)
trap 'rm -rf "$TMPB"' EXIT
report() { printf '  %-52s %10s %-6s %s\n' "$1" "$2" "$3" "$4"; }
load=$(cut -d' ' -f1 /proc/loadavg 2>/dev/null || echo "?")
t0=$(date +%s.%N)
# the shell's `times` after the child: its user and sys CPU seconds
( "$RATTLE" safe --json --threads 2 --quiet >"$TMPB/out.json" 2>"$TMPB/err"; times >"$TMPB/times" )
t1=$(date +%s.%N)
wall=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }')
cpu=$(awk 'NR == 2 { n = split($0, f, /[ \t]+/); s = 0
    for (i = 1; i <= n; i++) { x = f[i]; m = x; sub(/m.*/, "", m); sub(/^[0-9]+m/, "", x); sub(/s$/, "", x)
        s += 60 * m + x }
    printf "%.1f", s }' "$TMPB/times")
report "rattle safe --json --threads 2 (paper, both pairs)" "$wall" "s" \
    "$cpu CPU-s, load average $load at the start (target: < 60 s, ratios >= 0.7)"
tr '{' '\n' <"$TMPB/out.json" | grep '"from":' | awk '{
    f = $0; sub(/.*"from":"/, "", f); sub(/".*/, "", f)
    t = $0; sub(/.*"to":"/, "", t); sub(/".*/, "", t)
    lo = $0; sub(/.*"sigma_safe":/, "", lo); sub(/,.*/, "", lo)
    hi = $0; sub(/.*"sigma_hop":/, "", hi); sub(/,.*/, "", hi)
    g = $0; sub(/.*"certificate_grid":/, "", g); sub(/,.*/, "", g)
    st = $0; sub(/.*"stop":"/, "", st); sub(/".*/, "", st)
    printf "  %-52s %10.3f %-6s [%.3g, %.3g], certificate grid %s, stop %s\n",
        "safe " f "->" t " ratio sigma_safe / sigma_hop", lo / hi, "", lo, hi, g, st }'
