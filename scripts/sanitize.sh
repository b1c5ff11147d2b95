#!/bin/sh
# The test suite under AddressSanitizer and UndefinedBehaviorSanitizer: the
# `debug` preset (GCC, -fsanitize=address,undefined, -O1: ASan's usual
# level; at -O0 the first physics tests passed their 900 s timeout, at -O1
# Gauges.StillWaterReadsZero takes 206 to 278 s against 13 s in the release
# build) in build/debug. The preset scales every test's time limit by 10
# (REEFSPH_TEST_TIMEOUT_SCALE): at the release limits the longer physics
# tests stop on time, not on a fault.
# By default the unit, physics and MPI tests (`-LE slow`); with --all the
# long physics runs too (hours). Any sanitizer report fails the test
# that produced it: UBSan is made to stop at its first report
# (halt_on_error), ASan stops at its first error by itself. LeakSanitizer is
# off: Open MPI's own start-up allocations are reported as leaks at exit.
#
# Usage: scripts/sanitize.sh [--all] [further ctest arguments]
set -eu
cd "$(dirname "$0")/.."
labels="-LE slow"
if [ "${1:-}" = "--all" ]; then
  labels=""
  shift
fi
cmake --preset debug > /dev/null
cmake --build --preset debug
export ASAN_OPTIONS="detect_leaks=0:abort_on_error=1:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:${UBSAN_OPTIONS:-}"
# shellcheck disable=SC2086
exec ctest --preset debug $labels --timeout 3600 "$@"
