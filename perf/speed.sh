#!/usr/bin/env bash
# Particle-steps per second of the reefsph scene runner, both schemes, 1 and 2
# threads, on a built-in scene; the median of REPEATS runs of each.
# Usage: perf/speed.sh [SCENE] [END_TIME] [REPEATS]  (from the project root,
# after `cmake --build --preset release`). Writes perf/results/speed-<date>-<commit>.csv.
set -euo pipefail
cd "$(dirname "$0")/.."
scene=${1:-dam-break}
end=${2:-0.05}
repeats=${3:-3}
bin=build/release/apps/reefsph
out=perf/results/speed-$(date -u +%Y%m%d)-$(git describe --always --dirty).csv
mkdir -p perf/results
tmp=$(mktemp -d)
echo "date,commit,machine,scene,scheme,threads,particles,steps,median_wall_s,median_particle_steps_per_s" > "$out"
machine="$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs) x$(nproc)"
for scheme in improved conventional; do
  for threads in 1 2; do
    rates=()
    for r in $(seq "$repeats"); do
      rm -rf "$tmp/run"  # a folder holding a run is refused
      "$bin" run "$scene" --quiet --threads "$threads" --set scheme.name=$scheme --set time.end="$end" \
        --set output.snapshot_interval=0 --out "$tmp/run" > /dev/null
      rates+=("$(/usr/bin/python3 -c "import json;d=json.load(open('$tmp/run/run.json'));t=d['timing'];print(t['wall_seconds'],t['particle_steps_per_second'],d['derived']['particles'],t['steps'])")")
    done
    median=$(printf '%s\n' "${rates[@]}" | sort -k2 -g | sed -n "$(( (repeats + 1) / 2 ))p")
    read -r wall rate n steps <<< "$median"
    echo "$(date -u +%F),$(git describe --always --dirty),$machine,$scene,$scheme,$threads,$n,$steps,$wall,$rate" | tee -a "$out"
  done
done
rm -rf "$tmp"
