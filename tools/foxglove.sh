#!/usr/bin/env bash
# foxglove.sh: watch a live run in Foxglove. Starts the LCM -> Foxglove
# WebSocket bridge (tools/foxglove_bridge/bridge.py) inside the private network
# namespace next to the daemons, runs CMD there too, and makes the bridge
# reachable from the host at ws://localhost:PORT: a socat relay carries the
# WebSocket over a Unix socket out of the namespace, so LCM multicast still
# never leaves it. In Foxglove: Open connection -> Foxglove WebSocket ->
# ws://localhost:PORT, then import the layout tools/foxglove_bridge/cpobu-layout.json.
#
# usage: tools/foxglove.sh [--port PORT] [--record FILE.mcap] [CMD ARG...]
#   e.g. tools/foxglove.sh tools/demo.sh --duration 60
#   --port    host port of the WebSocket (default 8765)
#   --record  also write what is bridged to an MCAP file
#   Without CMD the bridge runs until Ctrl-C (start the run yourself in the
#   same namespace). Exit status: CMD's, or the bridge's without CMD.
set -uo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
PORT=8765 RECORD=""
die() { echo "foxglove.sh: $*" >&2; exit 2; }
need() { [ $# -ge 2 ] || die "$1 needs a value"; }
while [ $# -gt 0 ]; do
  case "$1" in
    --port) need "$@"; PORT=$2; shift 2 ;;
    --record) need "$@"; RECORD=$2; shift 2 ;;
    -h|--help) sed -n '2,/^[^#]/{/^#/p}' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    --) shift; break ;;
    -*) die "unknown option '$1' (see --help)" ;;
    *) break ;;
  esac
done
[[ "$PORT" =~ ^[0-9]+$ ]] && [ "$PORT" -ge 1 ] && [ "$PORT" -le 65535 ] || die "--port must be 1..65535"
PY=${CPOBU_HOME:-$HOME/.cache/cpobu}/venv/bin/python
export CPOBU_BUILD_DIR=${CPOBU_BUILD_DIR:-$ROOT/build}

if [ "${CPOBU_NETNS:-}" != 1 ] && [ ! -d "$CPOBU_BUILD_DIR/lcmtypes/python/cp" ]; then
  # A fresh clone: set up and build on the host (the namespace has no network).
  "$ROOT/tools/setup.sh" --quiet || die "setup failed"
  if [ ! -d "$CPOBU_BUILD_DIR/lcmtypes/python/cp" ]; then
    echo "foxglove.sh: building (log: $CPOBU_BUILD_DIR.build.log)"
    { cmake -S "$ROOT" -B "$CPOBU_BUILD_DIR" -G Ninja && cmake --build "$CPOBU_BUILD_DIR" -j 2 --target cp_lcmtypes_py; } \
      >"$CPOBU_BUILD_DIR.build.log" 2>&1 || die "build failed (log: $CPOBU_BUILD_DIR.build.log)"
  fi
fi
[ -x "$PY" ] || die "$PY missing: run tools/setup.sh"
command -v socat >/dev/null || die "socat missing: run tools/setup.sh"
[ -d "$CPOBU_BUILD_DIR/lcmtypes/python/cp" ] || die "no LCM Python types in $CPOBU_BUILD_DIR: build first"

if [ "${CPOBU_NETNS:-}" != 1 ]; then
  # On the host: the relay's host end, then this script again inside the namespace.
  SOCK_DIR=$(mktemp -d /tmp/cpobu-foxglove.XXXXXX) || die "mktemp failed"
  SOCK=$SOCK_DIR/ws.sock
  socat "TCP-LISTEN:$PORT,bind=127.0.0.1,reuseaddr,fork" "UNIX-CONNECT:$SOCK" 2>"$SOCK_DIR/relay.log" &
  RELAY=$!
  sleep 0.2
  kill -0 $RELAY 2>/dev/null || { cat "$SOCK_DIR/relay.log" >&2; rm -rf "$SOCK_DIR"; die "cannot listen on 127.0.0.1:$PORT (in use? try --port)"; }
  echo "foxglove.sh: Foxglove -> Open connection -> ws://localhost:$PORT (layout: $ROOT/tools/foxglove_bridge/cpobu-layout.json)"
  CPOBU_FOXGLOVE_SOCK=$SOCK "$ROOT/tools/netns.sh" "$0" --port "$PORT" ${RECORD:+--record "$RECORD"} "$@"
  rc=$?
  kill $RELAY 2>/dev/null; wait $RELAY 2>/dev/null
  rm -rf "$SOCK_DIR"
  exit $rc
fi

# Inside the namespace: the bridge, the relay's namespace end, then CMD.
LOG_DIR=$(mktemp -d /tmp/cpobu-foxglove-ns.XXXXXX) || die "mktemp failed"
"$PY" "$ROOT/tools/foxglove_bridge/bridge.py" --port "$PORT" --port-file "$LOG_DIR/port" \
  ${RECORD:+--record "$RECORD"} &
BRIDGE=$!
RELAY=""
cleanup() {
  [ -n "$RELAY" ] && kill $RELAY 2>/dev/null
  kill -INT $BRIDGE 2>/dev/null; wait $BRIDGE 2>/dev/null
  rm -rf "$LOG_DIR"
}
trap 'cleanup; exit 130' INT TERM
for _ in $(seq 100); do [ -s "$LOG_DIR/port" ] || ! kill -0 $BRIDGE 2>/dev/null && break; sleep 0.1; done
[ -s "$LOG_DIR/port" ] || { cleanup; die "the bridge did not start (message above)"; }
if [ -n "${CPOBU_FOXGLOVE_SOCK:-}" ]; then
  socat "UNIX-LISTEN:$CPOBU_FOXGLOVE_SOCK,fork" "TCP:127.0.0.1:$PORT" &
  RELAY=$!
fi
if [ $# -gt 0 ]; then
  "$@"; rc=$?
else
  wait $BRIDGE; rc=$?
fi
cleanup
trap - INT TERM
exit $rc
