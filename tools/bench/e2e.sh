#!/usr/bin/env bash
# e2e.sh: the live end-to-end benchmark. Runs the demo scenario
# once with the emulated channel, sampling every daemon's resident memory,
# then reports frame-capture-to-fused latency per stage, the ego's decision
# time and memory over the run (tools/bench/e2e_report.py).
#
# usage: tools/bench/e2e.sh [--duration S (default 600)] [--out DIR] [--seed N]
#          [--detect-set KEY=VALUE]...
# cp-detect runs its real-time configuration (horizon band, a whole-frame
# pass every 5th frame of a source); --detect-set overrides it, e.g.
# --detect-set band=0 for the whole frame every time.
set -uo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
DURATION=600 OUT=$ROOT/runs/bench-e2e SEED=1
DETECT_SETS=(--detect-set band=1 --detect-set full_every=5)
while [ $# -gt 0 ]; do
  case "$1" in
    --duration) DURATION=${2:?}; shift 2 ;;
    --out) OUT=${2:?}; shift 2 ;;
    --seed) SEED=${2:?}; shift 2 ;;
    --detect-set) DETECT_SETS+=(--detect-set "${2:?}"); shift 2 ;;
    -h|--help) sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "e2e.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
[[ "$DURATION" =~ ^[0-9]+$ ]] && [ "$DURATION" -ge 10 ] || { echo "e2e.sh: --duration must be >= 10 s" >&2; exit 2; }
"$ROOT/tools/setup.sh" --quiet || exit 1
cmake -S "$ROOT" -B "$ROOT/build" -G Ninja >/dev/null && cmake --build "$ROOT/build" -j 2 >/dev/null || { echo "e2e.sh: build failed" >&2; exit 1; }
rm -rf "$OUT"
"$ROOT/tools/netns.sh" "$ROOT/tools/run_phase.sh" --out "$OUT" --duration "$DURATION" --seed "$SEED" \
  --scenario "$ROOT/tools/scenarios/demo_foggy_n10.json" --detect-set eval_every=1 --detect-set fuse_max_age_ms=2500 "${DETECT_SETS[@]}" --rss-every 10 || exit 1
CPOBU_BUILD_DIR=$ROOT/build "${CPOBU_HOME:-$HOME/.cache/cpobu}/venv/bin/python" "$ROOT/tools/bench/e2e_report.py" "$OUT"
