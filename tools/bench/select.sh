#!/usr/bin/env bash
# select.sh: the selector benchmark: latency p50/p99/max of exact and
# GA at N=10/M=3 and N=64/M=8 for the paper and need objectives, GA optimality, heap allocations per solve and
# the workspace size. Builds build/ if needed; prints the table and writes
# the CSV to --out (default runs/bench/select.csv).
# usage: tools/bench/select.sh [--instances N] [--out FILE] [sel-bench flags...]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
OUT=$ROOT/runs/bench/select.csv
ARGS=(--instances 10000)
while [ $# -gt 0 ]; do
  case "$1" in
    --out) OUT=${2:?--out needs a file}; shift 2 ;;
    -h|--help) sed -n '2,6p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) ARGS+=("$1"); shift ;;
  esac
done
if [ ! -x "$ROOT/build/bin/sel-bench" ]; then
  cmake -S "$ROOT" -B "$ROOT/build" -G Ninja -DWERROR=ON >/dev/null
fi
cmake --build "$ROOT/build" --target sel-bench >/dev/null
mkdir -p "$(dirname "$OUT")"
echo "# $(date -u +%FT%TZ) on $(nproc) cores ($(uname -m)); load: $(cut -d' ' -f1-3 /proc/loadavg)"
"$ROOT/build/bin/sel-bench" "${ARGS[@]}" --csv "$OUT"
echo "# CSV: $OUT"
