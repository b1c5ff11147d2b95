#!/bin/sh
# Fuzz scene parsing and validation (fuzz/scene_fuzzer.cpp: any way out but
# InputError, a crash, a hang or a sanitizer report is a bug) for SECONDS
# (default 600) on one core. Builds the `fuzz` preset (clang, libFuzzer,
# AddressSanitizer, UndefinedBehaviorSanitizer) in build/fuzz; seeds the
# corpus in build/fuzz/corpus with every scene file of the repository and
# the bad-scene corpus, and gives libFuzzer the scene keys as a dictionary.
# A failing input is written to build/fuzz/crash-* (rerun it with
# build/fuzz/fuzz/scene_fuzzer FILE).
#
# Usage: scripts/fuzz.sh [SECONDS]
set -eu
cd "$(dirname "$0")/.."
seconds=${1:-600}
cmake --preset fuzz > /dev/null
cmake --build build/fuzz --target scene_fuzzer
corpus=build/fuzz/corpus
mkdir -p "$corpus"
cp scenes/*.toml tests/scenes/*.toml perf/scenes/*.toml tests/bad-scenes/*.toml "$corpus"/
# Every key and section name of the scene reference, as TOML fragments.
dict=build/fuzz/scene.dict
{
  sed -n 's/^| `\([a-z_0-9]*\)`.*/"\1 = "/p' docs/scenes.md | sort -u
  sed -n 's/^## `\[\{1,2\}\([a-z_.]*\)\]\{1,2\}`.*/"[\1]"/p' docs/scenes.md | sort -u
  printf '%s\n' '"\x0a---\x0a"' '"[[walls.line]]"' '"[[water]]"' '"[[gauges.point]]"' '"= \"auto\""' '"nan"' '"inf"' \
    '"1e308"' '"-0.0"' '"[[0.0, 0.0], [1.0, 0.0]]"'
} > "$dict"
exec build/fuzz/fuzz/scene_fuzzer -max_total_time="$seconds" -max_len=65536 -timeout=10 -rss_limit_mb=4096 \
  -print_final_stats=1 -dict="$dict" -artifact_prefix=build/fuzz/ "$corpus"
