#!/usr/bin/env bash
# Every project script answers an unknown flag or a missing file with a
# one-line error and a non-zero exit.
set -uo pipefail
SRC=${CPOBU_SOURCE_DIR:?}
pass=0 failc=0
check() { # expected-nonzero description cmd...
  local what=$1; shift
  local err; err=$("$@" 2>&1 >/dev/null); local rc=$?
  local lines; lines=$(printf '%s' "$err" | grep -c . || true)
  if [ $rc -ne 0 ] && [ "$lines" -ge 1 ]; then pass=$((pass+1)); else
    failc=$((failc+1)); echo "FAIL: $what (rc=$rc, stderr: $err)"; fi
}
check "setup.sh unknown flag" "$SRC/tools/setup.sh" --bogus
check "test.sh unknown flag" "$SRC/tools/test.sh" --bogus
check "test.sh bad leg" "$SRC/tools/test.sh" --leg nope
check "netns.sh no command" "$SRC/tools/netns.sh"
check "netns.sh unknown flag" "$SRC/tools/netns.sh" --bogus
check "replay.sh missing file" "$SRC/tools/replay.sh" /no/such.lcmlog
check "replay.sh unknown flag" "$SRC/tools/replay.sh" --bogus
check "lcm-spy.sh unknown flag" "$SRC/tools/lcm-spy.sh" --bogus
check "lcm-echo missing file" "$SRC/tools/lcm-echo" /no/such.lcmlog
check "lcm-echo bad regex" "$SRC/tools/lcm-echo" -c '(' /dev/null
[ -x "$SRC/tools/demo.sh" ] && check "demo.sh unknown flag" "$SRC/tools/demo.sh" --bogus
[ -x "$SRC/tools/demo.sh" ] && check "demo.sh missing scenario" "$SRC/tools/demo.sh" --scenario /no/such.json
check "demo.sh missing experiment folder" "$SRC/tools/demo.sh" --experiment /no/such/dir
check "foxglove.sh unknown flag" "$SRC/tools/foxglove.sh" --bogus
check "foxglove.sh bad port" "$SRC/tools/foxglove.sh" --port 70000
check "lcm2mcap missing file" "$SRC/tools/lcm2mcap" /no/such.lcmlog
check "lcm2mcap unknown flag" "$SRC/tools/lcm2mcap" --bogus /dev/null
check "make_report no summary" "${CPOBU_HOME:-$HOME/.cache/cpobu}/venv/bin/python" "$SRC/tools/report/make_report.py" /no/such/run
echo "$pass passed, $failc failed"
[ $failc -eq 0 ]
