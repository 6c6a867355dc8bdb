#!/usr/bin/env bash
# detector.sh: the detector benchmark. Builds cp-bench-detect
# if needed and runs it: per-stage latency (pre/forward/post, median and p95)
# at the default input for single frames and batches of 4 next to the raw
# Net::forward time; fps of the cp-detect engine for the ego plus three
# helper streams; small-pedestrian recall vs time for tiling settings (the
# generated COCO set stays in --out for cp-eval). Extra arguments go to
# cp-bench-detect (e.g. --model yolov8-fall, --runs 50, --only stages).
# Output: plain lines and one "JSON {...}" line. Not run by CI.
#
# usage: tools/bench/detector.sh [--quick] [cp-bench-detect args...]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=${CPOBU_BUILD_DIR:-$ROOT/build}
ARGS=()
for a in "$@"; do
  case "$a" in
    -h|--help) sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    --quick) ARGS+=(--runs 10 --seconds 4 --per-height 6) ;;
    *) ARGS+=("$a") ;;
  esac
done
if [ ! -x "$BUILD/bin/cp-bench-detect" ]; then
  cmake -S "$ROOT" -B "$BUILD" -G Ninja >/dev/null
  cmake --build "$BUILD" --target cp-bench-detect >/dev/null
fi
echo "# $(date -u +%FT%TZ) $(uname -n) $(nproc) cpu(s), load $(cut -d' ' -f1-3 /proc/loadavg)"
exec "$BUILD/bin/cp-bench-detect" "${ARGS[@]+"${ARGS[@]}"}"
