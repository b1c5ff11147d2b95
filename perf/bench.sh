#!/usr/bin/env bash
# Google Benchmark runs recorded with the machine, commit and date:
# bench_core (each pair pass, the cell sort, the kernel) and bench_step (a
# whole step of each scheme, peak FLOP/s, the triad), medians of REPEATS.
# Usage: perf/bench.sh [FILTER] (from the project root; the release build)
# Environment: REPEATS (default 3), BUILD (default build/release).
# Writes perf/results/bench-DATE-COMMIT-{core,step}.json and prints the
# table perf/bench_table.py makes of them.
set -euo pipefail
filter=${1:-.}
repeats=${REPEATS:-3}
build=${BUILD:-build/release}
commit=$(git rev-parse --short HEAD)$(git diff --quiet HEAD -- core parallel apps bench || echo -dirty)
date=$(date -u +%Y%m%d)
cpu=$(lscpu | sed -n 's/^Model name: *//p' | head -1)
out=perf/results/bench-$date-$commit
for prog in core step; do
  OMP_WAIT_POLICY=passive "$build/bench/bench_$prog" --benchmark_filter="$filter" \
    --benchmark_repetitions="$repeats" --benchmark_report_aggregates_only=true \
    --benchmark_context=commit="$commit" --benchmark_context=cpu="$cpu" --benchmark_context=date="$date" \
    --benchmark_out="$out-$prog.json" --benchmark_out_format=json > /dev/null
done
/usr/bin/python3 perf/bench_table.py "$out-core.json" "$out-step.json"
