#!/usr/bin/env bash
# sec.sh: the security benchmark (docs/security.md): ECDSA P-256 sign and
# verify p50/p99, learning a certificate, the fragment-manifest hash, bytes
# added per packet and OpenSSL's allocations per sign and verify. Builds
# build/ if needed; prints the table and writes the CSV to --out (default
# runs/bench/sec.csv).
# With --live S it also runs the demo scenario live twice for S seconds, with
# security on and off (same seed), and compares bytes and slots per packet,
# the ego's decision time, rejections and capture-to-fused latency
# (tools/bench/sec_live_report.py); the ego's decision time under 1,000
# verifications/s comes from bench-sec-ego.
# usage: tools/bench/sec.sh [--n N] [--out FILE] [--ego-seconds S] [--live S]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
OUT=$ROOT/runs/bench/sec.csv
N=5000 LIVE=0 EGO_S=60
while [ $# -gt 0 ]; do
  case "$1" in
    --n) N=${2:?--n needs a number}; shift 2 ;;
    --out) OUT=${2:?--out needs a file}; shift 2 ;;
    --live) LIVE=${2:?--live needs seconds}; shift 2 ;;
    --ego-seconds) EGO_S=${2:?--ego-seconds needs seconds}; shift 2 ;;
    -h|--help) sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "sec.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
if [ ! -f "$ROOT/build/build.ninja" ]; then
  cmake -S "$ROOT" -B "$ROOT/build" -G Ninja -DWERROR=ON >/dev/null
fi
cmake --build "$ROOT/build" --target sec-bench bench-sec-ego >/dev/null
mkdir -p "$(dirname "$OUT")"
echo "# $(date -u +%FT%TZ) on $(nproc) cores ($(uname -m)); load: $(cut -d' ' -f1-3 /proc/loadavg); $(openssl version 2>/dev/null || echo OpenSSL)"
"$ROOT/build/bin/sec-bench" --n "$N" --csv "$OUT"
echo "# CSV: $OUT"
"$ROOT/build/bin/bench-sec-ego" --seconds "$EGO_S"
if [ "$LIVE" -gt 0 ]; then
  cmake --build "$ROOT/build" -j 2 >/dev/null || { echo "sec.sh: build failed" >&2; exit 1; }
  LD=$(dirname "$OUT")/sec-live
  rm -rf "$LD"
  for mode in on off; do
    "$ROOT/tools/netns.sh" "$ROOT/tools/run_phase.sh" --out "$LD/$mode" --duration "$LIVE" --seed 1 --quiet \
      --scenario "$ROOT/tools/scenarios/demo_foggy_n10.json" --security "$mode" \
      --detect-set eval_every=1 --detect-set fuse_max_age_ms=2500 || { echo "sec.sh: live run ($mode) failed" >&2; exit 1; }
  done
  CPOBU_BUILD_DIR=$ROOT/build "${CPOBU_HOME:-$HOME/.cache/cpobu}/venv/bin/python" \
    "$ROOT/tools/bench/sec_live_report.py" "$LD/on" "$LD/off"
fi
