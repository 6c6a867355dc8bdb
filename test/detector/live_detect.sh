#!/bin/sh
# Live cp-detect in a private network namespace (run via tools/netns.sh):
# starts the daemon on ego 1, publishes camera, helper and ground-truth
# frames plus malformed messages over udpm (live_publish.py), checks that
# detections, fused objects and evaluations come back, then stops the daemon
# with SIGTERM and checks a clean exit and the counters in its final log.
set -u
: "${CPOBU_BUILD_DIR:?run through ctest}" "${CPOBU_SOURCE_DIR:?run through ctest}"
[ "${CPOBU_NETNS:-}" = 1 ] || { echo "live_detect.sh: must run inside tools/netns.sh" >&2; exit 3; }
CACHE=${CPOBU_HOME:-$HOME/.cache/cpobu}
PY=$CACHE/venv/bin/python
LOG=$(mktemp /tmp/cp-detect-live.XXXXXX)
fail=0
# Bad start-up input: one line on stderr, exit 2, no crash.
for args in "--ego-id 1 --model /nonexistent/x.cfg" "--ego-id 1 --model nosuchmodel" "--ego-id x" \
            "--ego-id 1 --set tile_rows=99" "--ego-id 1 --set log_level=loud" "--model yolov3-tiny"; do
  # shellcheck disable=SC2086
  "$CPOBU_BUILD_DIR/bin/cp-detect" $args 2>"$LOG.err"
  rc=$?
  lines=$(wc -l <"$LOG.err")
  if [ $rc -ne 2 ] || [ "$lines" -ne 1 ]; then
    echo "live_detect: cp-detect $args: exit $rc, $lines stderr lines (want 2, 1)"; cat "$LOG.err"; fail=1
  fi
done
rm -f "$LOG.err"
"$CPOBU_BUILD_DIR/bin/cp-detect" --ego-id 1 --set eval_every=1 --set stats_every_s=0 2>"$LOG" &
PID=$!
# Publish only once the daemon has subscribed (model loaded).
i=0
until grep -q 'detecting CAM_1' "$LOG" 2>/dev/null; do
  i=$((i + 1))
  [ $i -le 200 ] && kill -0 $PID 2>/dev/null || { cat "$LOG"; echo "live_detect: cp-detect did not start"; kill $PID 2>/dev/null; exit 1; }
  sleep 0.1
done
"$PY" "$CPOBU_SOURCE_DIR/test/detector/live_publish.py" "$CACHE/testdata" 30
rc=$?
kill -TERM $PID
wait $PID
drc=$?
cat "$LOG"
[ $rc -eq 0 ] || { echo "live_detect: outputs missing"; fail=1; }
[ $drc -eq 0 ] || { echo "live_detect: cp-detect exit $drc"; fail=1; }
grep -q 'final: .*bad_msg 2 bad_jpeg 1' "$LOG" || { echo "live_detect: malformed input not counted as expected"; fail=1; }
grep -q 'stopped (signal 15)' "$LOG" || { echo "live_detect: no clean stop"; fail=1; }
rm -f "$LOG"
[ $fail -eq 0 ] && echo "live_detect: 1 passed, 0 failed" || echo "live_detect: 0 passed, 1 failed"
exit $fail
