#!/bin/sh
# make bench: the compiled benchmarks (build/bench), then the shell ones
# (tests/bench/*.sh, e.g. timing whole commands).  Figures, not tests.
cd "$(dirname "$0")/../.." || exit 2
echo "rattle benchmarks on $(nproc) cores, $(date -u +%Y-%m-%dT%H:%MZ)"
build/bench "$@"
for s in tests/bench/*.sh; do
    case "$s" in */run.sh) continue ;; esac
    [ -f "$s" ] && sh "$s"
done
