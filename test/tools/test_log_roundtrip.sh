#!/usr/bin/env bash
# Inside tools/netns.sh: publish 20+20 messages, record them with lcm-logger,
# decode the log with tools/lcm-echo, replay it with tools/replay.sh while a
# live lcm-echo listens. Every message must be seen in each step.
set -euo pipefail
SRC=${CPOBU_SOURCE_DIR:?} BLD=${CPOBU_BUILD_DIR:?}
PY=${CPOBU_HOME:-$HOME/.cache/cpobu}/venv/bin/python
export CPOBU_BUILD_DIR=$BLD
export LCM_DEFAULT_URL="udpm://239.255.76.67:7667?ttl=0"
T=$(mktemp -d); trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$T"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

lcm-logger -f -q "$T/run.lcmlog" & LOGGER=$!
sleep 0.5
"$PY" "$SRC/test/tools/pub_sample.py" 20
sleep 0.5; kill -INT $LOGGER; wait $LOGGER || true
[ -s "$T/run.lcmlog" ] || fail "logger wrote nothing"

"$SRC/tools/lcm-echo" "$T/run.lcmlog" > "$T/echo.txt" 2>/dev/null
n_state=$(grep -c ' VEH_STATE_7 vehicle_state_t vehicle_id=7 ' "$T/echo.txt" || true)
n_ota=$(grep -c ' OTA_TX ota_packet_t src_id=7 .* inner=beacon_t' "$T/echo.txt" || true)
echo "log: $n_state vehicle states, $n_ota OTA packets with an inner beacon"
[ "$n_state" = 20 ] && [ "$n_ota" = 20 ] || { cat "$T/echo.txt"; fail "log decode"; }
grep -q 'seq=19 .*x=190 ' "$T/echo.txt" || fail "content of the last state"

"$SRC/tools/lcm-echo" -c 'VEH_STATE_.*' -t 30 -n 20 > "$T/live.txt" 2>/dev/null & ECHO=$!
# lcm-echo says nothing when it is ready (Python starts slowly on a loaded
# machine): replay until it has its 20 messages and stops, at most 10 times.
for _ in $(seq 10); do
  sleep 1.0
  kill -0 $ECHO 2>/dev/null || break
  "$SRC/tools/replay.sh" "$T/run.lcmlog" --speed 4 >/dev/null 2>&1
done
wait $ECHO || true
n_live=$(grep -c ' VEH_STATE_7 vehicle_state_t ' "$T/live.txt" || true)
echo "replay: $n_live vehicle states received live"
[ "$n_live" = 20 ] || { cat "$T/live.txt"; fail "replay"; }

# bad input to the tools: one line, non-zero
if "$SRC/tools/lcm-echo" /no/such.lcmlog 2>/dev/null; then fail "lcm-echo accepted a missing file"; fi
if "$SRC/tools/replay.sh" --speed x "$T/run.lcmlog" 2>/dev/null; then fail "replay.sh accepted --speed x"; fi
echo "1 passed, 0 failed"
