#!/bin/sh
# One cp-detect process perceiving for two vehicles (--ego-id 2,3, the
# bench's helpers sharing object lists), live in a private network
# namespace (run via tools/netns.sh): each vehicle's camera frames give
# object lists on its own OBJECTS_<id> and nothing on the other's
# (live_objects.py); SIGTERM gives a clean stop with one final line per
# vehicle. Bad id lists are refused at start-up with one line and exit 2.
set -u
: "${CPOBU_BUILD_DIR:?run through ctest}" "${CPOBU_SOURCE_DIR:?run through ctest}"
[ "${CPOBU_NETNS:-}" = 1 ] || { echo "live_objects.sh: must run inside tools/netns.sh" >&2; exit 3; }
CACHE=${CPOBU_HOME:-$HOME/.cache/cpobu}
PY=$CACHE/venv/bin/python
LOG=$(mktemp /tmp/cp-detect-objects.XXXXXX)
fail=0
for args in "--ego-id 2,2" "--ego-id 2,x" "--ego-id 2," "--ego-id 1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16,17"; do
  # shellcheck disable=SC2086
  "$CPOBU_BUILD_DIR/bin/cp-detect" $args 2>"$LOG.err"
  rc=$?
  lines=$(wc -l <"$LOG.err")
  if [ $rc -ne 2 ] || [ "$lines" -ne 1 ]; then
    echo "live_objects: cp-detect $args: exit $rc, $lines stderr lines (want 2, 1)"; cat "$LOG.err"; fail=1
  fi
done
rm -f "$LOG.err"
"$CPOBU_BUILD_DIR/bin/cp-detect" --ego-id 2,3 --set publish_objects=true --set stats_every_s=0 2>"$LOG" &
PID=$!
i=0
until grep -q 'detecting CAM_3' "$LOG" 2>/dev/null; do
  i=$((i + 1))
  [ $i -le 300 ] && kill -0 $PID 2>/dev/null || { cat "$LOG"; echo "live_objects: cp-detect did not start"; kill $PID 2>/dev/null; exit 1; }
  sleep 0.1
done
"$PY" "$CPOBU_SOURCE_DIR/test/detector/live_objects.py" "$CACHE/testdata" 30
rc=$?
kill -TERM $PID
wait $PID
drc=$?
cat "$LOG"
[ $rc -eq 0 ] || { echo "live_objects: lists missing or on the wrong channel"; fail=1; }
[ $drc -eq 0 ] || { echo "live_objects: cp-detect exit $drc"; fail=1; }
for v in 2 3; do
  grep -q "final vehicle $v: cam 4 " "$LOG" && grep -q "final vehicle $v: object lists: own frames skipped 0, own lists 4 " "$LOG" \
    || { echo "live_objects: no final lines of vehicle $v with 4 frames and 4 lists"; fail=1; }
done
grep -q 'stopped (signal 15)' "$LOG" || { echo "live_objects: no clean stop"; fail=1; }
rm -f "$LOG"
[ $fail -eq 0 ] && echo "live_objects: 1 passed, 0 failed" || echo "live_objects: 0 passed, 1 failed"
exit $fail
