#!/bin/sh
# A run stopped part-way, then resumed: the CTest fixtures of the restart
# equivalence tests (test_mpi_equivalence compares the result with the
# uninterrupted one-process run).
#
# Usage: stop_and_resume.sh MODE DIR "RESUME COMMAND" RUN COMMAND...
#   MODE exit4:   RUN COMMAND stops by itself (--stop-after-steps, or a
#                 time.end the resume extends) and must exit 4, or 0 with
#                 MODE exit0;
#   MODE sigterm: RUN COMMAND is sent SIGTERM once the run proper has
#                 written five rows of DIR/diagnostics.csv and must exit 4.
# Then RESUME COMMAND (run by sh) must exit 0.
set -u
mode=$1 dir=$2 resume=$3
shift 3
rm -rf "$dir"
case $mode in
  exit4|exit0)
    "$@"
    rc=$?
    want=4
    [ "$mode" = exit0 ] && want=0
    if [ $rc -ne $want ]; then echo "stop_and_resume: the run exited $rc, not $want" >&2; exit 1; fi ;;
  sigterm)
    "$@" &
    pid=$!
    i=0
    while [ "$(cat "$dir/diagnostics.csv" 2>/dev/null | wc -l)" -lt 6 ]; do
      i=$((i + 1))
      if [ $i -gt 2400 ] || ! kill -0 $pid 2>/dev/null; then
        echo "stop_and_resume: the run never reached its fifth row (or ended first)" >&2
        kill $pid 2>/dev/null
        exit 1
      fi
      sleep 0.05
    done
    kill -TERM $pid
    wait $pid
    rc=$?
    if [ $rc -ne 4 ]; then echo "stop_and_resume: after SIGTERM the run exited $rc, not 4" >&2; exit 1; fi ;;
  *) echo "stop_and_resume: unknown mode $mode" >&2; exit 2 ;;
esac
grep -q '"status": "stopped"' "$dir/run.json" || [ "$mode" = exit0 ] || {
  echo "stop_and_resume: run.json does not say stopped" >&2
  exit 1
}
sh -c "$resume"
rc=$?
if [ $rc -ne 0 ]; then echo "stop_and_resume: the resume exited $rc" >&2; exit 1; fi
