#!/usr/bin/env bash
# The OBUs' and the emulator's deadline accounting, live in a private network
# namespace: the ego and three helpers (test/obu/faults/faults_n4.json) with
# cp-chemu, cp-world and the logger (no detector: test_timing_detect covers
# it), three times: on the machine as it is, with a CPU hog on both cores,
# and with a deadline the decision cannot meet (misses must be counted).
# check_timing_live.py then holds every ego cycle's miss flag and counters to
# its own timings, the decision p99 to the deadline, the beacon period jitter
# and cp-chemu's subframe slips to bounds a noisy 2-core machine keeps.
set -uo pipefail
SRC=${CPOBU_SOURCE_DIR:?run through ctest} BLD=${CPOBU_BUILD_DIR:?run through ctest}
SECONDS_RUN=${CP_TIMING_SECONDS:-15}
PY=${CPOBU_HOME:-$HOME/.cache/cpobu}/venv/bin/python
OUT=$(mktemp -d /tmp/cpobu-timing.XXXXXX)
[ "${CP_TIMING_KEEP:-0}" = 1 ] && echo "run folder: $OUT" || trap 'rm -rf "$OUT"' EXIT
export CPOBU_BUILD_DIR=$BLD
. "$SRC/test/timing/cpu_hog.sh"
rc=0
for phase in idle hog tight; do
  extra=()
  [ "$phase" = hog ] && hog_start $((SECONDS_RUN + 30))
  # tight: a 150 us deadline (solver budget 50 us), below the decision's own
  # time (p50 ~250 us here), so the accounting is checked on real misses
  [ "$phase" = tight ] && extra=(--obu-set deadline_us=150 --obu-set solver_budget_us=50)
  "$SRC/tools/netns.sh" "$SRC/tools/run_phase.sh" --out "$OUT/$phase" --duration "$SECONDS_RUN" \
    --scenario "$SRC/test/obu/faults/faults_n4.json" --seed 1 --no-detect --quiet "${extra[@]}"
  prc=$?
  hog_stop
  [ $prc -eq 0 ] || { echo "timing_live: run_phase.sh exited $prc ($phase)"; rc=1; }
  "$PY" "$SRC/test/timing/check_timing_live.py" "$OUT/$phase" --phase "$phase" || rc=1
  if [ $rc -ne 0 ]; then
    for f in "$OUT/$phase"/logs/*.log; do echo "--- $(basename "$f") (tail)"; tail -3 "$f"; done
  fi
done
exit $rc
