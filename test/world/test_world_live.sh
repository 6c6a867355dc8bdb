#!/usr/bin/env bash
# cp-world live mode in the project's network namespace (run via netns.sh):
# 2 s at 10 Hz with cameras at 5 Hz, an LCM subscriber in the same namespace
# counts CAM_/GT_/VEH_STATE_ traffic and checks it.
set -uo pipefail
BIN=$1
PY=$HOME/.cache/cpobu/venv/bin/python
HERE=$(cd "$(dirname "$0")" && pwd)
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
[ -x "$PY" ] || { echo "FAIL: $PY missing (tools/setup.sh)"; exit 1; }
cat > "$T/s.json" <<'J'
{"format": "cpobu-scenario", "version": 1, "name": "live", "duration_s": 2, "rate_hz": 10, "camera_hz": 5,
 "camera_defaults": {"width": 160, "height": 120},
 "vehicles": [{"id": 0, "role": "ego", "speed_mps": 5, "camera": true},
              {"id": 1, "role": "helper", "lane": 1, "s_m": 10, "speed_mps": 5, "camera": true},
              {"id": 2, "role": "background", "lane": 0, "s_m": 20, "speed_mps": 5}],
 "pedestrians": [{"id": 0, "path": [[30, -5]]}]}
J
"$PY" "$HERE/live_listen.py" "$T/ready" 8 > "$T/listen" 2>&1 &
lp=$!
for _ in $(seq 50); do [ -f "$T/ready" ] && break; sleep 0.1; done
[ -f "$T/ready" ] || { cat "$T/listen"; echo "FAIL: listener not ready"; exit 1; }
start=$(date +%s.%N)
"$BIN" --scenario "$T/s.json" --live 2>"$T/live" || { cat "$T/live"; echo "FAIL: cp-world live"; exit 1; }
wall=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
wait $lp; rc=$?
cat "$T/listen"; grep "live done" "$T/live"
[ $rc -eq 0 ] || { echo "FAIL: listener checks"; exit 1; }
grep -q "cams {0: 10, 1: 10} gts {0: 10, 1: 10} states {0: 20, 1: 20, 2: 20} roles {0: 1, 1: 0, 2: 2}" "$T/listen" \
  || { echo "FAIL: expected 10 frames + truths per camera, 20 states per vehicle"; exit 1; }
# 20 ticks at 10 Hz: 1.9 s of periods; generous margins for a loaded 2-core machine
awk -v w="$wall" 'BEGIN { exit !(w >= 1.8 && w < 6.0) }' || { echo "FAIL: wall time $wall s"; exit 1; }
echo "ok: live in the namespace, wall $wall s"
echo "1 passed, 0 failed"
