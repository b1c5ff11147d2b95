#!/bin/sh
# Thread scaling against what the machine allows: one thread alone, two
# threads, and two one-thread processes at once (two independent runs, the
# ceiling two busy cores reach), interleaved REPEATS times; delta-plus on the
# reef tank, no snapshots. Prints one line per run with its particle-steps
# per second (run.json's timing.particle_steps_per_second).
#
# Usage (from the project root, after `cmake --build --preset release`):
#   perf/thread_scaling.sh [DP] [END] [REPEATS] [BINARY]
# DP default 0.0025 (287,714 particles), END 0.008 s (160 steps), REPEATS 3.
set -eu
dp=${1:-0.0025}
end=${2:-0.008}
repeats=${3:-3}
bin=${4:-$(pwd)/build/release/apps/reefsph}
export OMP_WAIT_POLICY=passive
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
rate() { /usr/bin/python3 -c "import json; print(json.load(open('$1/run.json'))['timing']['particle_steps_per_second'])"; }
run() {  # run THREADS DIR
  "$bin" run reef-tank --quiet --force --threads "$1" --out "$2" --set particles.dp="$dp" --set settle.time=0.002 \
    --set time.end="$end" --set output.snapshot_interval=0 > /dev/null
}
echo "# $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs) x$(nproc), $("$bin" --version), $(date -u +%Y-%m-%d), dp = $dp m"
for r in $(seq "$repeats"); do
  run 1 "$work/one"
  echo "one_thread $(rate "$work/one")"
  run 2 "$work/two"
  echo "two_threads $(rate "$work/two")"
  run 1 "$work/a" &
  a=$!
  run 1 "$work/b"
  wait "$a"
  echo "two_processes $(rate "$work/a") $(rate "$work/b")"
done
