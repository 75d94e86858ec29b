#!/bin/sh
# Bounded random-mutation runs of the two fuzz targets (tests/fuzz) under
# ASan + UBSan + float-cast-overflow: the basin tile parser, seeded with a
# real tile written by rattle basin, and the explorer's ':' prompt parser.
# A fixed number of mutated inputs from a fixed seed, so that every machine
# runs the same inputs and a failure reproduces (FUZZ_SECONDS=N runs for N
# seconds instead); any sanitizer report or abort fails.  Coverage-guided
# runs: make fuzz-libfuzzer, then build/libfuzzer/fuzz_tile CORPUS_DIR.
cd "$(dirname "$0")/../.." || exit 2
SUITE=cli-fuzz
. tests/cli/lib.sh
FUZZ_TILE_RUNS=${FUZZ_TILE_RUNS:-100000}
FUZZ_PROMPT_RUNS=${FUZZ_PROMPT_RUNS:-500000}
# the bound: -n RUNS, or -t SECONDS when FUZZ_SECONDS is set
bound() { if [ -n "${FUZZ_SECONDS:-}" ]; then echo "-t $FUZZ_SECONDS"; else echo "-n $1"; fi; }
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
for t in tile prompt; do
    if [ ! -x build/asan/fuzz_$t ]; then
        fail "build/asan/fuzz_$t not built (make build/asan/fuzz_$t)"
    fi
done
if [ -x "$RATTLE" ]; then
    "$RATTLE" basin --width 9 --height 7 --quiet --tile 2/3 --attr-samples 60 \
        --max-impacts 3000 --out "$TMPD/seed.tile" 2>/dev/null
fi
if [ -x build/asan/fuzz_tile ]; then
    timeout 120 build/asan/fuzz_tile $(bound "$FUZZ_TILE_RUNS") -s 1 ${RATTLE:+"$TMPD/seed.tile"} >"$TMPD/out" 2>&1
    st=$?
    if [ $st -eq 0 ]; then pass "tile parser: $(cat "$TMPD/out")"; else fail "tile parser: status $st"; tail -n 30 "$TMPD/out"; fi
fi
if [ -x build/asan/fuzz_prompt ]; then
    timeout 120 build/asan/fuzz_prompt $(bound "$FUZZ_PROMPT_RUNS") -s 1 >"$TMPD/out" 2>&1
    st=$?
    if [ $st -eq 0 ]; then pass "prompt parser: $(cat "$TMPD/out")"; else fail "prompt parser: status $st"; tail -n 30 "$TMPD/out"; fi
fi
finish
