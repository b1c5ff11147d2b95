#!/usr/bin/env bash
# Side-by-side speed of several reefsph binaries on one scene: runs are
# interleaved (A B C A B C ...) so that machine noise hits all alike, and the
# median of REPEATS is reported per binary, scheme and thread count.
# Usage: perf/compare.sh SCENE END_TIME REPEATS BINARY... (from the project root)
# Environment: SCHEMES (default "improved conventional"), THREADS (default
# "1 2"), SETS (more --set KEY=VALUE arguments for every run, space separated).
# Prints CSV: binary,scheme,threads,particles,steps,median_particle_steps_per_s
set -euo pipefail
scene=$1 end=$2 repeats=$3
shift 3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "binary,scheme,threads,particles,steps,median_particle_steps_per_s"
sets=()
for kv in ${SETS:-}; do sets+=(--set "$kv"); done
for scheme in ${SCHEMES:-improved conventional}; do
  for threads in ${THREADS:-1 2}; do
    declare -A rates=()
    for r in $(seq "$repeats"); do
      for bin in "$@"; do
        rm -rf "$tmp/run"  # a folder holding a run is refused; old binaries have no --force
        "$bin" run "$scene" --quiet --threads "$threads" --set scheme.name=$scheme --set time.end="$end" \
          --set output.snapshot_interval=0 "${sets[@]}" --out "$tmp/run" > /dev/null
        rates[$bin]+="$(/usr/bin/python3 -c "import json;d=json.load(open('$tmp/run/run.json'));t=d['timing'];print(d['derived']['particles'],t['steps'],t['particle_steps_per_second'])");"
      done
    done
    for bin in "$@"; do
      echo -n "$bin,$scheme,$threads,"
      echo "${rates[$bin]}" | tr ';' '\n' | sed '/^$/d' | sort -k3 -g | sed -n "$(( (repeats + 1) / 2 ))p" | tr ' ' ','
    done
    unset rates
  done
done
