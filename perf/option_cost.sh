#!/usr/bin/env bash
# Side-by-side cost of scene options: each VARIANT (a name and its --set
# overrides) runs SCENE to END_TIME, interleaved (A B C A B C ...) so that
# machine noise hits all alike; reports the median of REPEATS per variant, as
# particle-steps per second and as wall seconds per simulated second, with
# both ratios to the first variant. One thread unless THREADS is set.
# Usage: perf/option_cost.sh SCENE END_TIME REPEATS 'NAME KEY=VALUE ...' ... (from the project root)
#   e.g. perf/option_cost.sh perf/scenes/standing-wave.toml 0.3 3 'improved' \
#          'delta-plus scheme.name=delta-plus' 'h2 scheme.name=delta-plus particles.h_over_dp=2.0'
# Prints CSV: variant,particles,steps,median_particle_steps_per_s,rate_ratio,median_wall_s_per_sim_s,cost_ratio
# BINARY overrides the binary (default build/release/apps/reefsph).
set -euo pipefail
scene=$1 end=$2 repeats=$3
shift 3
bin=${BINARY:-build/release/apps/reefsph}
threads=${THREADS:-1}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
declare -A rates=() names=()
order=()
for r in $(seq "$repeats"); do
  for v in "$@"; do
    read -r name rest <<< "$v"
    sets=()
    for kv in $rest; do sets+=(--set "$kv"); done
    rm -rf "$tmp/run"  # a folder holding a run is refused; old binaries have no --force
    "$bin" run "$scene" --quiet --threads "$threads" --set time.end="$end" --set output.snapshot_interval=0 \
      "${sets[@]}" --out "$tmp/run" > /dev/null
    rates[$name]+="$(/usr/bin/python3 -c "
import json
d = json.load(open('$tmp/run/run.json'))
t = d['timing']
print(d['derived']['particles'], t['steps'], t['particle_steps_per_second'], t['wall_seconds'] / t['simulated_time'])
");"
    [[ $r == 1 ]] && order+=("$name")
  done
done
echo "variant,particles,steps,median_particle_steps_per_s,rate_ratio,median_wall_s_per_sim_s,cost_ratio"
/usr/bin/python3 - "${order[@]}" <<EOF
import statistics, sys
raw = {$(for n in "${order[@]}"; do echo -n "'$n': '${rates[$n]}',"; done)}
rows = []
for name in sys.argv[1:]:
    runs = [r.split() for r in raw[name].split(';') if r]
    rate = statistics.median(float(r[2]) for r in runs)
    cost = statistics.median(float(r[3]) for r in runs)
    rows.append((name, runs[0][0], runs[0][1], rate, cost))
r0, c0 = rows[0][3], rows[0][4]
for name, n, steps, rate, cost in rows:
    print(f"{name},{n},{steps},{rate:.4g},{rate / r0:.3f},{cost:.4g},{cost / c0:.3f}")
EOF
