#!/usr/bin/env bash
# Strong scaling of the reef tank over MPI ranks x OpenMP threads: a fixed
# number of steps of the same scene per combination, the median of REPEATS
# runs, the combinations interleaved so that machine noise hits all alike.
# Usage (from the project root, after `cmake --build --preset release`):
#   perf/scaling.sh [STEPS] [REPEATS] [DP] [COMBOS...]
# STEPS default 200, REPEATS 3, DP 0.0025 (the paper's resolution, 287,714
# particles), COMBOS "RANKSxTHREADS" default 1x1 1x2 2x1 (add more where the
# machine has more cores, e.g. 2x2 4x1 4x2 8x1).
# Writes perf/results/scaling-<date>-<commit>.csv (ranks, threads,
# particles, steps, wall s, particle-steps per s, efficiency against 1x1)
# and the chart .png beside it (perf/plot_scaling.py).
set -euo pipefail
cd "$(dirname "$0")/.."
steps=${1:-200}
repeats=${2:-3}
dp=${3:-0.0025}
shift $(( $# < 3 ? $# : 3 ))
combos=("$@")
[ ${#combos[@]} -eq 0 ] && combos=(1x1 1x2 2x1)
bin=$(pwd)/build/release/apps/reefsph
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
stem=perf/results/scaling-$(date -u +%Y%m%d)-$(git describe --always --dirty)
mkdir -p perf/results
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# dt of the scene at this dp, to turn STEPS into an end time.
dt=$("$bin" check reef-tank --set particles.dp="$dp" | sed -n 's/^dt = //p' | head -1)
end=$(/usr/bin/python3 -c "print(repr($steps * $dt))")
machine="$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs) x$(nproc)"
declare -A rates
for r in $(seq "$repeats"); do
  for c in "${combos[@]}"; do
    ranks=${c%x*}
    threads=${c#*x}
    cores=$(( ranks * threads ))
    policy=active
    [ "$cores" -gt "$(nproc)" ] && policy=passive
    rm -rf "${tmp:?}/$c"  # a folder holding a run is refused; old binaries have no --force
    OMP_WAIT_POLICY=$policy mpirun -np "$ranks" --oversubscribe --bind-to none "$bin" run reef-tank --quiet \
      --threads "$threads" --set particles.dp="$dp" --set time.end="$end" --set settle.time="$dt" \
      --set output.snapshot_interval=0 --set output.diagnostics_interval=1000 --out "$tmp/$c" > /dev/null
    rates[$c]+="$(/usr/bin/python3 -c "
import json; d = json.load(open('$tmp/$c/run.json')); t = d['timing']
print(t['particle_steps_per_second'], t['wall_seconds'], d['derived']['particles'], t['steps'], d['parallel'].get('max_imbalance', 1.0))") "
  done
done
echo "date,commit,machine,ranks,threads,particles,steps,wall_s,particle_steps_per_s,efficiency,max_imbalance" > "$stem.csv"
base=""
for c in "${combos[@]}"; do
  ranks=${c%x*}
  threads=${c#*x}
  # Median by rate of the REPEATS runs (each entry: rate wall n steps imbalance).
  med=$(echo "${rates[$c]}" | xargs -n5 | sort -g | sed -n "$(( (repeats + 1) / 2 ))p")
  read -r rate wall n st imb <<< "$med"
  [ -z "$base" ] && [ "$c" = 1x1 ] && base=$rate
  eff=$(/usr/bin/python3 -c "print('%.3f' % ($rate / (${base:-$rate} * $ranks * $threads)))")
  echo "$(date -u +%F),$(git describe --always --dirty),$machine,$ranks,$threads,$n,$st,$wall,$rate,$eff,$imb" | tee -a "$stem.csv"
done
/usr/bin/python3 perf/plot_scaling.py "$stem.csv" "$stem.png"
echo "chart: $stem.png"
