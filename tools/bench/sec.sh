#!/usr/bin/env bash
# sec.sh: the security benchmark (docs/security.md): ECDSA P-256 sign and
# verify p50/p99, learning a certificate, the fragment-manifest hash, bytes
# added per packet and OpenSSL's allocations per sign and verify. Builds
# build/ if needed; prints the table and writes the CSV to --out (default
# runs/bench/sec.csv).
# usage: tools/bench/sec.sh [--n N] [--out FILE]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
OUT=$ROOT/runs/bench/sec.csv
N=5000
while [ $# -gt 0 ]; do
  case "$1" in
    --n) N=${2:?--n needs a number}; shift 2 ;;
    --out) OUT=${2:?--out needs a file}; shift 2 ;;
    -h|--help) sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "sec.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
if [ ! -f "$ROOT/build/build.ninja" ]; then
  cmake -S "$ROOT" -B "$ROOT/build" -G Ninja -DWERROR=ON >/dev/null
fi
cmake --build "$ROOT/build" --target sec-bench >/dev/null
mkdir -p "$(dirname "$OUT")"
echo "# $(date -u +%FT%TZ) on $(nproc) cores ($(uname -m)); load: $(cut -d' ' -f1-3 /proc/loadavg); $(openssl version 2>/dev/null || echo OpenSSL)"
"$ROOT/build/bin/sec-bench" --n "$N" --csv "$OUT"
echo "# CSV: $OUT"
