#!/usr/bin/env bash
# The live Foxglove view end to end, as a user runs it from the host:
# tools/foxglove.sh starts the bridge inside a private namespace beside a short
# live run (tools/run_phase.sh, no detector) and relays its WebSocket to a
# host port; a Foxglove WebSocket client subscribes to the ego camera, the
# cycle reports and a helper's arrived frames, decodes them with the
# advertised schemas, and they must be the run's own frames and cycles (its
# LCM log) byte for byte.
set -uo pipefail
SRC=${CPOBU_SOURCE_DIR:?} BLD=${CPOBU_BUILD_DIR:?}
PY=${CPOBU_HOME:-$HOME/.cache/cpobu}/venv/bin/python
export CPOBU_BUILD_DIR=$BLD
T=$(mktemp -d); FG=""
trap '[ -n "$FG" ] && kill -INT $FG 2>/dev/null; wait 2>/dev/null; rm -rf "$T"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
PORT=$("$PY" -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')

"$SRC/tools/foxglove.sh" --port "$PORT" "$SRC/tools/run_phase.sh" --out "$T/run" --duration 20 --no-detect \
  --scenario "$SRC/tools/scenarios/demo_foggy_n10.json" --quiet >"$T/fg.txt" 2>&1 &
FG=$!
"$PY" "$SRC/test/tools/foxglove_client.py" receive --port "$PORT" --out "$T/received.json" --timeout 45 \
  || { cat "$T/fg.txt"; fail "client"; }
wait $FG; rc=$?; FG=""
cat "$T/fg.txt"
[ $rc = 0 ] || fail "foxglove.sh with the run exited $rc"
grep -q "ws://localhost:$PORT" "$T/fg.txt" || fail "foxglove.sh did not say where to connect"
grep -q 'foxglove-bridge: stopped; [1-9][0-9]* LCM messages bridged, 0 undecodable' "$T/fg.txt" || fail "bridge summary"
"$PY" "$SRC/test/tools/foxglove_client.py" compare "$T/received.json" "$T/run/run.lcmlog" || fail "compare with the log"
# the relay is gone with the run: the port is free again
"$PY" -c "import socket,sys; s=socket.socket(); sys.exit(s.connect_ex(('127.0.0.1', $PORT)) == 0)" \
  || fail "port $PORT still open after the run"
echo "1 passed, 0 failed"
