#!/bin/sh
# cp-detect's deadline accounting, live in a private network namespace (run
# via tools/netns.sh): the daemon in its real-time configuration (horizon
# band, a whole frame every 5th frame of a source) takes the ego and three
# helpers at 10 Hz each (timing_publish.py; no ego cycle reports here, so
# every helper is fused: fuse_granted_only=0), twice: on the machine as it is,
# then with a CPU hog on both cores (stress-ng, or two spinning processes
# where it is missing). After each run it is stopped with SIGTERM and its
# final counters are checked against what the listener saw: every frame
# detected, dropped or pending, every output's stale flags, ages and late
# count exact, round robin fair, and the helper frame to FUSED p95 under a
# generous bound (BOUND_IDLE_MS / BOUND_HOG_MS).
set -u
: "${CPOBU_BUILD_DIR:?run through ctest}" "${CPOBU_SOURCE_DIR:?run through ctest}"
[ "${CPOBU_NETNS:-}" = 1 ] || { echo "timing_detect.sh: must run inside tools/netns.sh" >&2; exit 3; }
CACHE=${CPOBU_HOME:-$HOME/.cache/cpobu}
PY=$CACHE/venv/bin/python
SECONDS_RUN=${CP_TIMING_SECONDS:-12}
MAX_AGE_MS=300 DEADLINE_MS=150
BOUND_IDLE_MS=${CP_TIMING_BOUND_IDLE_MS:-3000} BOUND_HOG_MS=${CP_TIMING_BOUND_HOG_MS:-6000}
# Receive buffers as large as the kernel allows here, so a starved reader
# loses as little as possible (losses are counted by the checker).
CP_TIMING_LCM_URL="udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304"
export CP_TIMING_LCM_URL
TMP=$(mktemp -d /tmp/cp-detect-timing.XXXXXX)
trap 'rm -rf "$TMP"' EXIT
fail=0

. "$CPOBU_SOURCE_DIR/test/timing/cpu_hog.sh"

phase() {   # phase NAME BOUND_MS
  log=$TMP/$1.log
  "$CPOBU_BUILD_DIR/bin/cp-detect" --ego-id 1 --set band=1 --set full_every=5 --set stats_every_s=0 \
    --set "lcm_url=$CP_TIMING_LCM_URL" --set fuse_granted_only=0 --set fuse_max_age_ms=$MAX_AGE_MS --set deadline_ms=$DEADLINE_MS 2>"$log" &
  pid=$!
  i=0
  until grep -q 'detecting CAM_1' "$log" 2>/dev/null; do
    i=$((i + 1))
    if [ $i -gt 300 ] || ! kill -0 $pid 2>/dev/null; then
      cat "$log"; echo "timing_detect: cp-detect did not start"; kill $pid 2>/dev/null; return 1
    fi
    sleep 0.1
  done
  [ "$1" = hog ] && hog_start $((SECONDS_RUN + 10))
  "$PY" "$CPOBU_SOURCE_DIR/test/detector/timing_publish.py" run "$CACHE/testdata" "$SECONDS_RUN" "$TMP/$1.json"
  prc=$?
  hog_stop
  kill -TERM $pid
  wait $pid
  drc=$?
  grep 'final\|band mode' "$log"
  [ $prc -eq 0 ] || { echo "timing_detect: $1: publisher exit $prc"; return 1; }
  [ $drc -eq 0 ] || { echo "timing_detect: $1: cp-detect exit $drc"; return 1; }
  echo "timing_detect: $1 phase:"
  "$PY" "$CPOBU_SOURCE_DIR/test/detector/timing_publish.py" check "$TMP/$1.json" "$log" $MAX_AGE_MS $DEADLINE_MS "$2"
}

phase idle "$BOUND_IDLE_MS" || fail=1
phase hog "$BOUND_HOG_MS" || fail=1
[ $fail -eq 0 ] && echo "timing_detect: 2 phases passed" || echo "timing_detect: failed"
exit $fail
